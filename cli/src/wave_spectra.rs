//! `ttas wave-spectra`: prints Hs, Tp, Tz, m0 of every spectrum of `ttas::waves` at one sea state,
//! writes the spectra and 10 minutes of synthesised roll and pitch of the sample barge (heading
//! 135°, `roll_5pct_critical`, 200 components, seed 1146) to CSV files and SVG plots.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- wave-spectra --hs 2.5 --tp 8 --gamma 3.3 --out out/wave_spectra
//! ```

use std::path::PathBuf;

use plotters::prelude::*;
use ttas::ship::ShipMotionSource;
use ttas::ship::VesselMotion;
use ttas::waves::{
    discretise, peak_frequency, DepthFunction, Discretisation, Jonswap, Normalisation, OchiHubble,
    OchiHubbleSpec, PiersonMoskowitz, RaoTable, ResponseModel, SeaOptions, SpectralMoments, Tma,
    Torsethaugen, WaveSpectrum,
};

use crate::csv_out::write_table;
use crate::error::{create_parent, CliError};
use crate::plot::figure;

/// `ttas wave-spectra`: the command line.
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "Every wave spectrum at one sea state; 10 min of the sample barge's roll and pitch",
    after_help = "Writes PREFIX_spectra.csv/.svg and PREFIX_motion.csv/.svg."
)]
pub struct Args {
    /// Significant wave height [m].
    #[arg(long, value_name = "M", default_value_t = 2.5, allow_negative_numbers = true, value_parser = crate::args::positive)]
    hs: f64,
    /// Peak period [s].
    #[arg(long, value_name = "S", default_value_t = 8.0, allow_negative_numbers = true, value_parser = crate::args::positive)]
    tp: f64,
    /// JONSWAP peak enhancement.
    #[arg(long, value_name = "G", default_value_t = 3.3, allow_negative_numbers = true, value_parser = crate::args::positive)]
    gamma: f64,
    /// Water depth of the TMA spectrum [m].
    #[arg(long, value_name = "M", default_value_t = 15.0, allow_negative_numbers = true, value_parser = crate::args::positive)]
    depth: f64,
    /// Output path prefix.
    #[arg(long, value_name = "PREFIX", default_value = "out/wave_spectra")]
    out: PathBuf,
}

/// Prints the table and writes the CSVs and figures.
pub fn run(cfg: Args) -> Result<(), CliError> {
    spectra_and_motion(&cfg)
}

/// A spectrum and its name in the table, the CSV and the plot.
type NamedSpectrum = (&'static str, Box<dyn WaveSpectrum<f64>>);

/// Builds every spectrum of the table.
fn spectra(cfg: &Args) -> Result<Vec<NamedSpectrum>, ttas::waves::WaveError> {
    let wp = 2.0 * std::f64::consts::PI / cfg.tp;
    Ok(vec![
        (
            "Pierson-Moskowitz",
            Box::new(PiersonMoskowitz::new(cfg.hs, cfg.tp)?),
        ),
        (
            "JONSWAP exact",
            Box::new(Jonswap::new(
                cfg.hs,
                cfg.tp,
                cfg.gamma,
                Normalisation::Exact,
            )?),
        ),
        (
            "JONSWAP DNV A_g",
            Box::new(Jonswap::new(cfg.hs, cfg.tp, cfg.gamma, Normalisation::Dnv)?),
        ),
        (
            "TMA exact",
            Box::new(Tma::new(
                cfg.hs,
                cfg.tp,
                cfg.gamma,
                cfg.depth,
                DepthFunction::Exact,
                Normalisation::Exact,
            )?),
        ),
        (
            "Ochi-Hubble",
            Box::new(OchiHubble::new(OchiHubbleSpec {
                hs1: cfg.hs * 0.8,
                wp1: wp,
                lambda1: 3.0,
                hs2: cfg.hs * 0.6,
                wp2: 1.6 * wp,
                lambda2: 1.5,
            })?),
        ),
        (
            "Torsethaugen DNV",
            Box::new(Torsethaugen::new(cfg.hs, cfg.tp, Normalisation::Dnv)?),
        ),
    ])
}

fn spectra_and_motion(cfg: &Args) -> Result<(), CliError> {
    let spectra = spectra(cfg).map_err(ttas::Error::from)?;
    println!(
        "Sea state Hs = {} m, Tp = {} s, gamma = {}, TMA depth = {} m",
        cfg.hs, cfg.tp, cfg.gamma, cfg.depth
    );
    println!(
        "{:<20} {:>8} {:>8} {:>8} {:>8} {:>10}",
        "spectrum", "Hm0 [m]", "Tp [s]", "Tz [s]", "Tm01 [s]", "m0 [m2]"
    );
    for (name, s) in &spectra {
        let m = SpectralMoments::of(s.as_ref(), f64::INFINITY);
        let tp = 2.0 * std::f64::consts::PI / peak_frequency(s.as_ref());
        println!(
            "{name:<20} {:>8.4} {:>8.3} {:>8.3} {:>8.3} {:>10.5}",
            m.hs(),
            tp,
            m.tz(),
            m.tm01(),
            m.m0
        );
    }
    create_parent(&cfg.out)?;
    let path = |suffix: &str| {
        let mut p = cfg.out.clone().into_os_string();
        p.push(suffix);
        PathBuf::from(p)
    };

    // Spectra CSV + SVG
    let ws: Vec<f64> = (1..=600).map(|i| 0.005 * i as f64).collect();
    let header: Vec<&str> = std::iter::once("omega_rad_s")
        .chain(spectra.iter().map(|(name, _)| *name))
        .collect();
    let rows = ws.iter().map(|w| {
        std::iter::once(format!("{w:.4}"))
            .chain(
                spectra
                    .iter()
                    .map(|(_, s)| format!("{:.6e}", s.density(*w))),
            )
            .collect::<Vec<_>>()
    });
    write_table(&path("_spectra.csv"), &header.join(","), rows)?;
    let ymax = spectra
        .iter()
        .flat_map(|(_, s)| ws.iter().map(|w| s.density(*w)))
        .fold(0.0_f64, f64::max);
    figure(&path("_spectra.svg"), |file| {
        let root = SVGBackend::new(file, (900, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..3.0, 0.0..ymax * 1.05)?;
        chart
            .configure_mesh()
            .x_desc("omega [rad/s]")
            .y_desc("S [m2 s/rad]")
            .draw()?;
        for (i, (name, s)) in spectra.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    ws.iter().map(|w| (*w, s.density(*w))),
                    color,
                ))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    })?;

    // 10 min of roll and pitch of the sample barge at heading 135° (the documented case when
    // the defaults are used; otherwise the same recipe with the command-line sea state).
    let vessel = barge_motion(cfg).map_err(ttas::Error::from)?;
    let dt = 0.1;
    let samples: Vec<(f64, f64, f64)> = (0..=6000)
        .map(|k| {
            let t = k as f64 * dt;
            let m = vessel.ship_motion(t);
            // paper frame: θ1y = roll, θ1x = −pitch
            (t, m.angle.y.to_degrees(), (-m.angle.x).to_degrees())
        })
        .collect();
    let rows = samples
        .iter()
        .map(|(t, r, p)| [format!("{t:.2}"), format!("{r:.6}"), format!("{p:.6}")]);
    write_table(&path("_motion.csv"), "t_s,roll_deg,pitch_deg", rows)?;
    let amax = samples
        .iter()
        .map(|s| s.1.abs().max(s.2.abs()))
        .fold(0.0_f64, f64::max);
    figure(&path("_motion.svg"), |file| {
        let root = SVGBackend::new(file, (900, 400)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..600.0, -amax * 1.1..amax * 1.1)?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc("angle [deg]")
            .draw()?;
        chart
            .draw_series(LineSeries::new(samples.iter().map(|s| (s.0, s.1)), BLUE))?
            .label("roll (paper theta1y)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(LineSeries::new(samples.iter().map(|s| (s.0, s.2)), RED))?
            .label("pitch (paper -theta1x)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    })?;
    let std = |f: fn(&(f64, f64, f64)) -> f64| {
        let n = samples.len() as f64;
        let m = samples.iter().map(f).sum::<f64>() / n;
        (samples.iter().map(|s| (f(s) - m).powi(2)).sum::<f64>() / n).sqrt()
    };
    println!(
        "\nSample barge, heading 135°, roll_5pct_critical, 200 components, seed {}:",
        VesselMotion::<f64>::PAPER_IRREGULAR_SEED
    );
    println!(
        "  10 min record: roll std {:.3}°, pitch std {:.3}°",
        std(|s| s.1),
        std(|s| s.2)
    );
    println!("wrote {}_{{spectra,motion}}.{{csv,svg}}", cfg.out.display());
    Ok(())
}

/// The sample barge at heading 135° in the command line's JONSWAP sea (200 components, the
/// paper's seed).
fn barge_motion(cfg: &Args) -> Result<VesselMotion<f64>, ttas::waves::WaveError> {
    let table = RaoTable::<f64>::sample_barge()?;
    let (lo, hi) = table.frequency_range();
    let spec = Jonswap::new(cfg.hs, cfg.tp, cfg.gamma, Normalisation::Exact)?;
    let sea = discretise(
        &spec,
        Discretisation::EqualDeltaOmega {
            n: 200,
            omega_min: lo,
            omega_max: hi,
            jitter: true,
        },
        &SeaOptions::long_crested(
            135f64.to_radians(),
            VesselMotion::<f64>::PAPER_IRREGULAR_SEED,
        ),
    )?;
    VesselMotion::new(&sea, &table, table.reference_point())
}
