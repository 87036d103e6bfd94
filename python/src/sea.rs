//! The sea: every wave spectrum of the crate ([`ttas::waves`]: Pierson–Moskowitz, JONSWAP,
//! TMA, Ochi–Hubble, Torsethaugen) evaluated over numpy arrays of frequencies, in rad/s
//! (`S(ω)` [m²·s/rad]) or Hz (`S_f(f) = 2π S(2πf)` [m²/Hz], the trait's `density_hz`), and
//! the seeded irregular sea ([`ttas::waves::discretise`]) returned as arrays.
//!
//! Each value is the crate's own (`WaveSpectrum::density` per element, the GIL released);
//! a NaN frequency is refused (naming its index), never returned as a NaN density.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use ttas::waves::{
    discretise, DepthFunction, Discretisation, Jonswap, Normalisation, OchiHubble, OchiHubbleSpec,
    PiersonMoskowitz, SeaOptions, SpectralMoments, Tma, Torsethaugen, WaveSpectrum,
};

use crate::errors;

/// One of the crate's spectra.
#[derive(Debug, Clone, Copy)]
enum AnySpectrum {
    Pm(PiersonMoskowitz<f64>),
    Jonswap(Jonswap<f64>),
    Tma(Tma<f64>),
    OchiHubble(OchiHubble<f64>),
    Torsethaugen(Torsethaugen<f64>),
}

impl AnySpectrum {
    fn as_dyn(&self) -> &(dyn WaveSpectrum<f64> + Sync) {
        match self {
            Self::Pm(s) => s,
            Self::Jonswap(s) => s,
            Self::Tma(s) => s,
            Self::OchiHubble(s) => s,
            Self::Torsethaugen(s) => s,
        }
    }
}

fn norm(name: &str) -> PyResult<Normalisation> {
    match name {
        "exact" => Ok(Normalisation::Exact),
        "dnv" => Ok(Normalisation::Dnv),
        other => Err(errors::value_error(format!(
            "parameter `normalisation` must be \"exact\" or \"dnv\", got {other:?}"
        ))),
    }
}

fn param(e: ttas::ParamError) -> PyErr {
    errors::value_error(e.to_string())
}

/// A wave spectrum of the crate (see the Python class `ttas.Spectrum`).
#[pyclass(module = "ttas._ttas", name = "Spectrum", frozen)]
pub struct PySpectrum {
    s: AnySpectrum,
    name: &'static str,
}

#[pymethods]
impl PySpectrum {
    /// Pierson–Moskowitz (DNV's two-parameter form).
    #[staticmethod]
    fn pierson_moskowitz(hs: f64, tp: f64) -> PyResult<Self> {
        Ok(Self {
            s: AnySpectrum::Pm(PiersonMoskowitz::new(hs, tp).map_err(param)?),
            name: "pierson_moskowitz",
        })
    }

    /// JONSWAP.
    #[staticmethod]
    #[pyo3(signature = (hs, tp, gamma=3.3, sigma_a=0.07, sigma_b=0.09, normalisation="exact"))]
    fn jonswap(
        hs: f64,
        tp: f64,
        gamma: f64,
        sigma_a: f64,
        sigma_b: f64,
        normalisation: &str,
    ) -> PyResult<Self> {
        let s = Jonswap::with_widths(hs, tp, gamma, sigma_a, sigma_b, norm(normalisation)?)
            .map_err(param)?;
        Ok(Self {
            s: AnySpectrum::Jonswap(s),
            name: "jonswap",
        })
    }

    /// TMA (JONSWAP in finite depth).
    #[staticmethod]
    #[pyo3(signature = (hs, tp, depth, gamma=3.3, depth_function="exact", normalisation="exact", g=None))]
    fn tma(
        hs: f64,
        tp: f64,
        depth: f64,
        gamma: f64,
        depth_function: &str,
        normalisation: &str,
        g: Option<f64>,
    ) -> PyResult<Self> {
        let df = match depth_function {
            "exact" => DepthFunction::Exact,
            "thompson_vincent" => DepthFunction::ThompsonVincent,
            other => {
                return Err(errors::value_error(format!(
                    "parameter `depth_function` must be \"exact\" or \"thompson_vincent\", got {other:?}"
                )))
            }
        };
        let mut s = Tma::new(hs, tp, gamma, depth, df, norm(normalisation)?).map_err(param)?;
        if let Some(g) = g {
            s = s.with_gravity(g).map_err(param)?;
        }
        Ok(Self {
            s: AnySpectrum::Tma(s),
            name: "tma",
        })
    }

    /// Ochi–Hubble (six parameters, two peaks; peak frequencies in rad/s).
    #[staticmethod]
    fn ochi_hubble(
        hs1: f64,
        wp1: f64,
        lambda1: f64,
        hs2: f64,
        wp2: f64,
        lambda2: f64,
    ) -> PyResult<Self> {
        let s = OchiHubble::new(OchiHubbleSpec {
            hs1,
            wp1,
            lambda1,
            hs2,
            wp2,
            lambda2,
        })
        .map_err(param)?;
        Ok(Self {
            s: AnySpectrum::OchiHubble(s),
            name: "ochi_hubble",
        })
    }

    /// Torsethaugen (double-peaked, DNV-RP-C205).
    #[staticmethod]
    #[pyo3(signature = (hs, tp, normalisation="exact", g=None))]
    fn torsethaugen(hs: f64, tp: f64, normalisation: &str, g: Option<f64>) -> PyResult<Self> {
        let mut s = Torsethaugen::new(hs, tp, norm(normalisation)?).map_err(param)?;
        if let Some(g) = g {
            s = s.with_gravity(g).map_err(param)?;
        }
        Ok(Self {
            s: AnySpectrum::Torsethaugen(s),
            name: "torsethaugen",
        })
    }

    /// The spectrum's kind.
    #[getter]
    fn kind(&self) -> &'static str {
        self.name
    }

    /// `S(ω)` [m²·s/rad] at each angular frequency of `omega` [rad/s] (1-D, float64);
    /// `hz=True`: `S_f(f)` [m²/Hz] at each frequency [Hz].
    #[pyo3(signature = (x, hz=false))]
    fn density<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        hz: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let input = x.as_array();
        if let Some((i, _)) = input.iter().enumerate().find(|(_, v)| v.is_nan()) {
            return Err(errors::value_error(format!(
                "frequency [{i}] (flat index) is NaN"
            )));
        }
        let s = self.s;
        let values: Vec<f64> = match input.as_slice() {
            Some(slice) => py.detach(|| eval(s.as_dyn(), slice, hz)),
            None => {
                let owned: Vec<f64> = input.iter().copied().collect();
                py.detach(|| eval(s.as_dyn(), &owned, hz))
            }
        };
        Ok(PyArray1::from_vec(py, values))
    }

    /// `(m0, Hs, Tm01, Tz, Te)` of the spectrum (the crate's `SpectralMoments`, no cutoff).
    fn moments(&self) -> (f64, f64, f64, f64, f64) {
        let m = SpectralMoments::of(self.s.as_dyn(), f64::INFINITY);
        (m.m0, m.hs(), m.tm01(), m.tz(), m.te())
    }

    /// The peak frequency [rad/s].
    fn peak_frequency(&self) -> f64 {
        ttas::waves::peak_frequency(self.s.as_dyn())
    }

    /// A seeded long-crested irregular sea of this spectrum: `n` components on `[omega_min,
    /// omega_max]` rad/s (`method` `"equal_delta_omega"` or `"equal_energy"`), heading [rad],
    /// depth [m] (`inf`: deep water). Returns `(omega, amplitude, phase, wavenumber)` arrays.
    #[pyo3(signature = (n, omega_min, omega_max, seed, heading=0.0, method="equal_delta_omega", jitter=false, rayleigh=false, depth=f64::INFINITY))]
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn sea<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        omega_min: f64,
        omega_max: f64,
        seed: u64,
        heading: f64,
        method: &str,
        jitter: bool,
        rayleigh: bool,
        depth: f64,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let method = match method {
            "equal_delta_omega" => Discretisation::EqualDeltaOmega {
                n,
                omega_min,
                omega_max,
                jitter,
            },
            "equal_energy" => Discretisation::EqualEnergy {
                n,
                omega_min,
                omega_max,
            },
            other => {
                return Err(errors::value_error(format!(
                    "parameter `method` must be \"equal_delta_omega\" or \"equal_energy\", got {other:?}"
                )))
            }
        };
        let mut options = SeaOptions::long_crested(heading, seed);
        options.rayleigh_amplitudes = rayleigh;
        options.depth = depth;
        let sea = discretise(self.s.as_dyn(), method, &options).map_err(param)?;
        let c = sea.components();
        let col = |f: fn(&ttas::waves::SeaComponent<f64>) -> f64| {
            PyArray1::from_vec(py, c.iter().map(f).collect())
        };
        Ok((
            col(|c| c.omega),
            col(|c| c.amplitude),
            col(|c| c.phase),
            col(|c| c.wavenumber),
        ))
    }

    fn __repr__(&self) -> String {
        format!("Spectrum.{}({:?})", self.name, self.s)
    }
}

fn eval(s: &(dyn WaveSpectrum<f64> + Sync), x: &[f64], hz: bool) -> Vec<f64> {
    if hz {
        x.iter().map(|&f| s.density_hz(f)).collect()
    } else {
        x.iter().map(|&w| s.density(w)).collect()
    }
}

/// The elevation of the sea `(omega, amplitude, phase, wavenumber, heading)` at times `t` [s]
/// at the origin (the crate's `Sea::elevation`).
#[pyfunction]
pub fn sea_elevation<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    amplitude: PyReadonlyArray1<'py, f64>,
    phase: PyReadonlyArray1<'py, f64>,
    wavenumber: PyReadonlyArray1<'py, f64>,
    heading: f64,
    t: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = |a: &PyReadonlyArray1<'py, f64>| a.as_array().iter().copied().collect::<Vec<f64>>();
    let (omega, amplitude, phase, wavenumber) =
        (v(&omega), v(&amplitude), v(&phase), v(&wavenumber));
    let n = omega.len();
    for (name, a) in [
        ("amplitude", &amplitude),
        ("phase", &phase),
        ("wavenumber", &wavenumber),
    ] {
        if a.len() != n {
            return Err(errors::value_error(format!(
                "`{name}` has {} entries, `omega` {n}",
                a.len()
            )));
        }
    }
    let comps: Vec<ttas::waves::SeaComponent<f64>> = (0..n)
        .map(|i| ttas::waves::SeaComponent {
            omega: omega[i],
            amplitude: amplitude[i],
            phase: phase[i],
            heading,
            wavenumber: wavenumber[i],
        })
        .collect();
    let sea = ttas::waves::Sea::from_components(comps).map_err(param)?;
    let times = v(&t);
    if let Some(i) = times.iter().position(|x| !x.is_finite()) {
        return Err(errors::value_error(format!("time [{i}] is not finite")));
    }
    let eta: Vec<f64> = py.detach(|| times.iter().map(|&t| sea.elevation(t).value).collect());
    Ok(PyArray1::from_vec(py, eta))
}
