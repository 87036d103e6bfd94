//! A long-format RAO table with many headings, shared by `tests/it/reliability.rs` and
//! `benches/waves.rs` (the loader's cost in the number of headings).

/// `n` headings on the circle, two frequencies, six DOFs; the amplitude grows with the heading
/// (so a wrong heading shows in a look-up).
pub fn many_headings_csv(n: usize) -> String {
    let mut s = String::from("omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad\n");
    for j in 0..n {
        let h = 360.0 * j as f64 / n as f64;
        for w in [0.5, 1.0] {
            for (dof, unit) in [
                ("surge", "m/m"),
                ("sway", "m/m"),
                ("heave", "m/m"),
                ("roll", "deg/m"),
                ("pitch", "deg/m"),
                ("yaw", "deg/m"),
            ] {
                s.push_str(&format!("{w},{h},{dof},{},{unit},0\n", 1.0 + h / 360.0));
            }
        }
    }
    s
}
