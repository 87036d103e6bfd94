// Scratch prototype (not committed): tracking controller feasibility.
use nalgebra::{Matrix3, Vector3};
use ttas::frames::{CraneConfig, ShipMotionSource, SineExcitation};
use ttas::geometry::Crane;
use ttas::metrics::SwingMeter;
use ttas::ode::OdeSystem;
use ttas::swing::*;

fn rk4<S: OdeSystem<f64, 7>>(s: &S, t: f64, y: &WinchState<f64>, h: f64) -> WinchState<f64> {
    let mut k1 = WinchState::zeros();
    let mut k2 = k1;
    let mut k3 = k1;
    let mut k4 = k1;
    s.rhs(t, y, &mut k1).unwrap();
    s.rhs(t + h / 2.0, &(y + k1 * (h / 2.0)), &mut k2).unwrap();
    s.rhs(t + h / 2.0, &(y + k2 * (h / 2.0)), &mut k3).unwrap();
    s.rhs(t + h, &(y + k3 * h), &mut k4).unwrap();
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

fn run(cond: u8, l: f64, control: bool, mass_est: f64, kp: f64, kd: f64, lead: f64, init: (f64, f64)) -> (f64, f64, f64, f64, f64, f64) {
    let ship = SineExcitation::<f64>::paper_condition(cond).unwrap();
    let model = SwingModel::new(Crane::paper(), CraneConfig::paper(), SwingParams::paper(), HoistProfile::constant(l).unwrap(), ship);
    let mut sys = SwingWithWinches { model, winch: WinchParams::new(0.1, 2000.0).unwrap(), command: [0.0; 3] };
    let mut y = WinchState::zeros();
    y[0] = init.0; y[1] = init.1;
    let h = 1e-3;
    let mut meter = SwingMeter::new();
    let mut prev_f: Option<Vector3<f64>> = None;
    let (mut minfr, mut mint, mut maxt) = (1e9f64, 1e9f64, 0f64);
    for k in 0..3000 {
        let t = k as f64 * 0.02;
        // measure
        let q = SwingState::new(y[0], y[1], y[2], y[3]);
        let out = sys.model.evaluate(t, &q, &[y[4], y[5], y[6]]).unwrap();
        if control {
            let kin = sys.model.crane_kinematics(t);
            let (u, et, ep) = rope_basis(q[0], q[1]);
            let m = mass_est;
            // desired relative accel: PD on relative displacement l*(u + z)
            let rel = (u + Vector3::z()) * l; // horizontal-ish offset from plumb
            let relv = (et * q[2] + ep * q[3]) * l;
            let a_des = -rel * kp - relv * kd;
            let f = (kin.jib_head.acceleration + a_des) * m; // force needed beyond gravity/rope
            let f_perp = f - u * f.dot(&u);
            let f_cmd = match prev_f { Some(p) => f_perp + (f_perp - p) * lead, None => f_perp };
            prev_f = Some(f_perp);
            let e = Matrix3::from_columns(&[out.lines[0].direction, out.lines[1].direction, out.lines[2].direction]);
            let inv = e.try_inverse().unwrap();
            let hdir = -u;
            let a = inv * f_cmd;
            let b = inv * hdir;
            let mut s = f64::MIN;
            for i in 0..3 { s = s.max((10.0 - a[i]) / b[i]); }
            let tt = a + b * s;
            sys.command = [tt[0].clamp(5.0, 150.0), tt[1].clamp(5.0, 150.0), tt[2].clamp(5.0, 150.0)];
        }
        for j in 0..20 { y = rk4(&sys, t + j as f64 * h, &y, h); }
        let t1 = t + 0.02;
        if t1 > 30.0 - 1e-9 {
            let q = SwingState::new(y[0], y[1], y[2], y[3]);
            let out = sys.model.evaluate(t1, &q, &[y[4], y[5], y[6]]).unwrap();
            let d = out.crane.jib_head.position;
            meter.push(y[0], y[1], out.payload.position.x - d.x, out.payload.position.y - d.y);
            minfr = minfr.min(out.hoist_tension);
            for i in 0..3 { mint = mint.min(y[4+i]); maxt = maxt.max(y[4+i]); }
        }
    }
    let s = meter.summary().unwrap();
    (s.theta_amplitude, s.psi_amplitude, s.extent, minfr, mint, maxt)
}

fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (kp, kd, lead) = (args[0], args[1], args[2]);
    for cond in 1..=3u8 { for l in [0.6, 1.2, 1.8] { for init in [(0.0, 0.0), (5f64.to_radians(), 3f64.to_radians())] {
        let w = run(cond, l, false, 25.0, 0.0, 0.0, 0.0, init);
        let mut worst = (100f64, 100f64, 100f64);
        for me in [25.0, 20.0, 30.0] {
            let c = run(cond, l, true, me, kp, kd, lead, init);
            let r = (100.0*(1.0-c.0/w.0), 100.0*(1.0-c.1/w.1), 100.0*(1.0-c.2/w.2));
            if me == 25.0 { print!("c{cond} l{l} init{:.2}: w=({:.4},{:.4},{:.4}) exact red=({:.1},{:.1},{:.1}) FR>={:.0} T in [{:.1},{:.1}]", init.0, w.0, w.1, w.2, r.0, r.1, r.2, c.3, c.4, c.5); }
            worst = (worst.0.min(r.0), worst.1.min(r.1), worst.2.min(r.2));
        }
        println!("  worst±20%=({:.1},{:.1},{:.1})", worst.0, worst.1, worst.2);
    }}}
}
