//! [`simulate`]: a whole run of the point-mass model under a law, observed at every controller
//! sample — a thin driver on the one engine ([`Plant::run`]).

use super::config::SimConfig;
use super::plant::{intervals, Plant};
use super::report::{SimError, SimReport};
use super::sample::Sample;
use crate::control::TensionLaw;
use crate::scalar::Scalar;
use crate::ship::ShipMotionSource;
use crate::swing::{SwingModel, SwingState};

/// Runs `model` under `law` from the swing state `initial` for `config.duration()` (rounded to
/// the nearest whole number of controller samples), calling `observer` at every controller
/// sample (including `t = 0` and the end).
///
/// # Errors
/// [`SimError`] for a non-finite initial state, a model that cannot be evaluated at a sample,
/// or an integrator failure. Slack rope and singular coordinates end the run normally with
/// the corresponding [`StopReason`](super::StopReason).
///
/// # Example
/// ```
/// use ttas::control::NoControl;
/// use ttas::crane::CraneConfig;
/// use ttas::ship::SineExcitation;
/// use ttas::crane::Crane;
/// use ttas::simulation::{simulate, SimConfig, StopReason};
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// use ttas::payload::Payload;
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let mut max_theta = 0.0_f64;
/// let report = simulate(&model, &mut NoControl, SwingState::zeros(),
///                       &SimConfig::paper(5.0)?, &mut |s: &ttas::simulation::Sample<f64>| {
///     max_theta = max_theta.max(s.swing[0].abs());
/// })?;
/// assert_eq!(report.stop, StopReason::Finished);
/// assert!(max_theta > 1e-3 && max_theta < 0.1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate<T, S, L, O>(
    model: &SwingModel<T, S>,
    law: &mut L,
    initial: SwingState<T>,
    config: &SimConfig<T>,
    observer: &mut O,
) -> Result<SimReport<T>, SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    L: TensionLaw<T> + ?Sized,
    O: FnMut(&Sample<T>) + ?Sized,
{
    // Borrow the ship motion (a `&S` is a motion source too): nothing is cloned or allocated.
    let mut plant = Plant::new(model.borrowed(), initial, config)?;
    plant.run(law, intervals(config), observer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::NoControl;
    use crate::simulation::{Integrator, SimConfig};

    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::swing::HoistProfile;
    use nalgebra::SVector;

    #[test]
    fn rk4_and_dopri5_runs_agree() {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(1).unwrap(),
        );
        let mut last = [SVector::<f64, 4>::zeros(); 2];
        for (i, integ) in [
            Integrator::Rk4 { step: 1e-3 },
            Integrator::Dopri5 {
                rtol: 1e-10,
                atol: 1e-12,
            },
        ]
        .into_iter()
        .enumerate()
        {
            let cfg = SimConfig::paper(10.0)
                .unwrap()
                .with_integrator(integ)
                .unwrap();
            simulate(
                &model,
                &mut NoControl,
                SwingState::zeros(),
                &cfg,
                &mut |s: &Sample<f64>| {
                    last[i] = s.swing;
                },
            )
            .unwrap();
        }
        // RK4 at 1 ms: global error ~ (ωh)⁴ ≈ 3e-10 relative for ω ≈ 3 rad/s.
        assert!((last[0] - last[1]).amax() < 1e-8, "{:?}", last);
    }
}
