//! What the closed loop reports at every controller sample ([`Sample`]): the payload model's
//! outputs ([`crate::swing::SwingOutput`]) with the tensions, the commands and the statics
//! margin.

use nalgebra::Vector3;

use crate::scalar::Scalar;
use crate::swing::SwingState;

/// The state of the run at one controller sample.
///
/// # Example
/// See [`simulate`](super::simulate).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample<T: Scalar> {
    /// Time \[s\].
    pub t: T,
    /// `[θ, ψ, θ̇, ψ̇]` \[rad, rad/s\].
    pub swing: SwingState<T>,
    /// Payload position \[m\] (inertial).
    pub payload: Vector3<T>,
    /// Payload velocity \[m/s\] (inertial).
    pub payload_velocity: Vector3<T>,
    /// Jib head position \[m\] (inertial).
    pub jib_head: Vector3<T>,
    /// Hoist tension `F_R` \[N\].
    pub hoist_tension: T,
    /// Hoist length \[m\].
    pub hoist_length: T,
    /// Tagline lengths `L_i` \[m\].
    pub lengths: [T; 3],
    /// Tagline length rates `L̇_i` \[m/s\].
    pub rates: [T; 3],
    /// Actual tensions `T_i` \[N\]: the winch states ([`Actuators::Winch`](super::Actuators::Winch)), the commands
    /// themselves ([`Actuators::Ideal`](super::Actuators::Ideal)), the lines' stretch tensions
    /// ([`Actuators::Elastic`](super::Actuators::Elastic)).
    pub tensions: [T; 3],
    /// Commanded tensions \[N\]: held for the interval starting here
    /// ([`LawEvaluation::Sampled`](super::LawEvaluation::Sampled)), the law's output at this instant
    /// ([`LawEvaluation::Continuous`](super::LawEvaluation::Continuous)).
    pub commands: [T; 3],
    /// Largest margin to the statics feasibility interval at this state \[N\] (the slack to the
    /// nearest bound at the best along-rope share; negative: not statically holdable within the
    /// bounds); `None` where the geometry is degenerate.
    pub margin: Option<T>,
    /// The elastic taglines' paid-out (unstretched) lengths `s_i` \[m\]
    /// ([`Actuators::Elastic`](super::Actuators::Elastic)); `None` with other actuators.
    // A missing `Option` field reads as `None`: samples written before the field read back.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub pay_out: Option<[T; 3]>,
}

impl<T: Scalar> Sample<T> {
    /// A sample of zeros (no margin): the value before a plant has one.
    pub(super) fn zeros() -> Self {
        let z = Vector3::zeros();
        Self {
            t: T::zero(),
            swing: SwingState::zeros(),
            payload: z,
            payload_velocity: z,
            jib_head: z,
            hoist_tension: T::zero(),
            hoist_length: T::zero(),
            lengths: [T::zero(); 3],
            rates: [T::zero(); 3],
            tensions: [T::zero(); 3],
            commands: [T::zero(); 3],
            margin: None,
            pay_out: None,
        }
    }
}
