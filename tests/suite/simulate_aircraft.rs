//! Flying the aircraft models (issue #17): Durham's A-4 derivative model (with its α̇ terms)
//! and the Stevens & Lewis F-16 in the 6-DOF simulator, from a trim, with shaped control
//! inputs. The nonlinear response to a small elevator doublet must approach the linear
//! response of the same model linearized at the same trim to second order in the amplitude: halving the amplitude cuts
//! the difference, divided by the amplitude, by 2 (the error itself by 4).

use crate::common::repo_path;
use phugoid::aircraft;
use phugoid::dynamics::{self, NonlinearModel};
use phugoid::kinematics::{EulerParameters, Vec3};
use phugoid::simulate::integrate::OdeSystem;
use phugoid::simulate::nonlinear::{NonlinearVehicle, flat_earth_start};
use phugoid::simulate::{
    self, ControlSchedule, Dopri5Options, InputSignal, Integrator, RigidBodySystem, Shape,
    TimeResponse,
};
use phugoid::trim::linearize::linearize;
use phugoid::trim::{self, Trim, TrimSpec};
use phugoid::units::{FOOT, UnitSystem};

fn model(file: &str) -> NonlinearModel {
    aircraft::load(&repo_path(file)).unwrap().nonlinear.unwrap()
}

fn a4() -> NonlinearModel {
    model("aircraft/a4-skyhawk.toml")
}

#[test]
fn the_a4_uses_alpha_dot_and_the_simulator_matches_the_12_state_equations() {
    // Durham's A-4 has C_Lα̇ and C_mα̇: the simulator solves α̇ by iteration and must give
    // the accelerations of `NonlinearModel::evaluate`, which iterates eq. 7.9a on its own
    // 12-state equations.
    let m = a4();
    assert!(m.aero.uses_alpha_dot());
    let r = m.reference.as_ref().unwrap();
    let t = trim::trim(&m, &TrimSpec::level(r.airspeed_m_s, r.altitude_m)).unwrap();
    let mut x = t.state.clone();
    x[dynamics::W] += 6.0;
    x[dynamics::V] += 4.0;
    x[dynamics::Q] = 0.05;
    x[dynamics::P] = -0.2;
    x[dynamics::PHI] = 0.3;
    let e = m.evaluate(&x, &t.controls).unwrap();
    assert!(e.alpha_dot_rad_s.abs() > 1e-3, "{}", e.alpha_dot_rad_s);
    let v = NonlinearVehicle::new(&m);
    let (ic, o) = flat_earth_start(&m, &x).unwrap();
    let sys = RigidBodySystem::new(&v, o.earth, &o.atmosphere, o.wind, &t.controls, None).unwrap();
    let s = sys.initial_state(&ic).unwrap();
    let mut ds = vec![0.0; s.len()];
    sys.derivative(0.0, &s, &mut ds).unwrap();
    let t_bn = EulerParameters::new(s[6], s[7], s[8], s[9]).to_dcm();
    let w = Vec3::new(s[10], s[11], s[12]);
    let vb = t_bn * Vec3::new(s[3], s[4], s[5]);
    let ub_dot = t_bn * Vec3::new(ds[3], ds[4], ds[5]) - w.cross(&vb);
    for i in 0..3 {
        assert!(
            (ub_dot[i] - e.xdot[i]).abs() < 1e-9 * (1.0 + e.xdot[i].abs()),
            "{i}: {} vs {}",
            ub_dot[i],
            e.xdot[i]
        );
        assert!(
            (ds[10 + i] - e.xdot[3 + i]).abs() < 1e-11 * (1.0 + e.xdot[3 + i].abs()),
            "{i}: {} vs {}",
            ds[10 + i],
            e.xdot[3 + i]
        );
    }
    // And the α̇ the snapshot reports is eq. 7.9a's.
    let snap = sys.snapshot(0.0, &s).unwrap();
    assert!(
        (snap.air.alpha_dot_rad_s - e.alpha_dot_rad_s).abs() < 1e-10,
        "{} vs {}",
        snap.air.alpha_dot_rad_s,
        e.alpha_dot_rad_s
    );
}

/// The trim of `m` at (V, h) and a DOPRI5 run of `duration` s at 0.05 s with an elevator
/// doublet of `amplitude` rad at 1 s, 0.5 s per half.
fn doublet_run(m: &NonlinearModel, t: &Trim, amplitude: f64, duration: f64) -> TimeResponse {
    let elevator = m.control_by_name("elevator").unwrap();
    let v = NonlinearVehicle::new(m);
    let (ic, mut o) = flat_earth_start(m, &t.state).unwrap();
    o.duration_s = duration;
    o.output_interval_s = 0.05;
    o.ground_altitude_m = None;
    o.units = UnitSystem::Si;
    o.integrator = Integrator::Dopri5(Dopri5Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..Default::default()
    });
    let mut schedule = ControlSchedule::constant(&t.controls);
    schedule.signals.push(InputSignal {
        control: elevator,
        amplitude,
        start_s: 1.0,
        shape: Shape::Doublet { width_s: 0.5 },
    });
    let r = simulate::simulate_inputs(&v, &ic, &schedule, &o).unwrap();
    assert!(r.termination.reached_end(), "{:?}", r.termination);
    r
}

/// The linear response (Δα, Δq) of the full model linearized at the trim (all 12 rigid-body
/// states, altitude included, and any engine states: `trim::linearize::linearize`, the
/// Jacobians behind the models `transfer --trim` analyses) to the same doublet, by the
/// exact zero-order-hold discretization of each piece (the doublet is piecewise constant),
/// at the run's output times. Δα = (u₀Δw − w₀Δu)/V² (Durham app. A).
fn linear_doublet(m: &NonlinearModel, t: &Trim, amplitude: f64, times: &[f64]) -> Vec<[f64; 2]> {
    let full = linearize(m, &t.state, &t.controls).unwrap().full;
    let ie = m.control_by_name("elevator").unwrap();
    let n = full.a.nrows();
    let (u0, w0) = (t.state[dynamics::U], t.state[dynamics::W]);
    let v2 = u0 * u0 + w0 * w0;
    let input = |time: f64| {
        if (1.0..1.5).contains(&time) {
            amplitude
        } else if (1.5..2.0).contains(&time) {
            -amplitude
        } else {
            0.0
        }
    };
    // Van Loan: exp([[A, b], [0, 0]] h) holds Φ = exp(A h) and Γ = ∫ exp(A s) ds b.
    let h = times[1] - times[0];
    let mut m_aug = nalgebra::DMatrix::<f64>::zeros(n + 1, n + 1);
    m_aug.view_mut((0, 0), (n, n)).copy_from(&full.a);
    m_aug.view_mut((0, n), (n, 1)).copy_from(&full.b.column(ie));
    let e = (m_aug * h).exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma: nalgebra::DVector<f64> = e.view((0, n), (n, 1)).column(0).into_owned();
    let mut x = nalgebra::DVector::<f64>::zeros(n);
    let mut out = vec![[0.0; 2]];
    for k in 1..times.len() {
        assert!((times[k] - times[k - 1] - h).abs() < 1e-9);
        let u = input(0.5 * (times[k - 1] + times[k]));
        x = &phi * x + &gamma * u;
        let alpha = (u0 * x[dynamics::W] - w0 * x[dynamics::U]) / v2;
        out.push([alpha, x[dynamics::Q]]);
    }
    out
}

/// max over the run of |nonlinear − linear| in α (rad) and q (rad/s), divided by the
/// amplitude.
fn relative_difference(m: &NonlinearModel, t: &Trim, amplitude: f64, duration: f64) -> [f64; 2] {
    let r = doublet_run(m, t, amplitude, duration);
    let lin = linear_doublet(m, t, amplitude, &r.time_s);
    let alpha = &r.channel("alpha_deg").unwrap().values;
    let q = &r
        .channel("bodyAngularRateWrtEi_deg_s_Pitch")
        .unwrap()
        .values;
    let mut worst = [0.0f64; 2];
    for k in 0..r.len() {
        let da = alpha[k].to_radians() - t.alpha_rad - lin[k][0];
        let dq = q[k].to_radians() - lin[k][1];
        worst[0] = worst[0].max(da.abs() / amplitude);
        worst[1] = worst[1].max(dq.abs() / amplitude);
    }
    worst
}

fn check_second_order(m: &NonlinearModel, t: &Trim, amplitude: f64, duration: f64) -> [f64; 2] {
    let big = relative_difference(m, t, amplitude, duration);
    let small = relative_difference(m, t, amplitude / 2.0, duration);
    for i in 0..2 {
        let ratio = big[i] / small[i];
        println!(
            "amplitude {:.3} deg: |Δ|/A = {:.3e} → {:.3e} at half the amplitude (ratio {ratio:.3})",
            amplitude.to_degrees(),
            big[i],
            small[i]
        );
        // Second order: the relative difference halves with the amplitude (the absolute
        // error falls 4×); 1.9–2.1 leaves room for the third-order term (measured: A-4
        // 2.000, F-16 1.97 and 1.95). Against the 4-state longitudinal block instead of the
        // full model the ratio is 0.6 for the F-16: that block omits the altitude (density
        // and thrust lapse), worth 0.7 % of the α response 2 s after the doublet.
        assert!((1.9..2.1).contains(&ratio), "{i}: ratio {ratio}");
    }
    big
}

#[test]
fn a4_elevator_doublet_matches_the_linear_response_to_second_order() {
    let m = a4();
    let r = m.reference.as_ref().unwrap();
    let t = trim::trim(&m, &TrimSpec::level(r.airspeed_m_s, r.altitude_m)).unwrap();
    let big = check_second_order(&m, &t, 0.5f64.to_radians(), 10.0);
    // Small: a 0.5° doublet departs from the linear model by under 2 % of its own size.
    assert!(big[0] < 0.02 && big[1] < 0.02, "{big:?}");
}

#[test]
fn f16_elevator_doublet_matches_the_linear_response_to_second_order() {
    let m = model("aircraft/f16.toml");
    // 5000 ft and α ≈ 2.9°: inside a cell of every table (the tables interpolate linearly,
    // so at a breakpoint the response would not be smooth in the amplitude).
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 5_000.0 * FOOT)).unwrap();
    println!("F-16 trim alpha {} deg", t.alpha_rad.to_degrees());
    check_second_order(&m, &t, 0.5f64.to_radians(), 6.0);
}

#[test]
fn a_large_doublet_parts_from_the_linear_response() {
    // 8° of elevator on the A-4: the relative difference is many times that of 0.5°.
    let m = a4();
    let r = m.reference.as_ref().unwrap();
    let t = trim::trim(&m, &TrimSpec::level(r.airspeed_m_s, r.altitude_m)).unwrap();
    let small = relative_difference(&m, &t, 0.5f64.to_radians(), 10.0);
    let large = relative_difference(&m, &t, 8f64.to_radians(), 10.0);
    println!("relative difference 0.5°: {small:?}, 8°: {large:?}");
    assert!(large[0] > 8.0 * small[0], "{large:?} vs {small:?}");
}
