//! The existing nonlinear models in the 6-DOF simulator: `NonlinearModel::body_loads` gives
//! the forces and moments of `NonlinearModel::evaluate`, the simulator's flat-Earth
//! quaternion equations reproduce the accelerations of Durham's 12-state equations
//! (eqs. 7.2–7.3), and the Stevens & Lewis F-16 trimmed at 502 ft/s stays trimmed for 60 s.

use crate::common::repo_path;
use phugoid::aero::AirData;
use phugoid::aircraft;
use phugoid::dynamics::{self, NonlinearModel};
use phugoid::kinematics::{Euler321, EulerParameters, Vec3};
use phugoid::simulate::integrate::OdeSystem;
use phugoid::simulate::nonlinear::{NonlinearVehicle, flat_earth_start};
use phugoid::simulate::{self, Integrator, RigidBodySystem, Rk4Options};
use phugoid::trim::{self, TrimSpec};
use phugoid::units::FOOT;

fn f16() -> NonlinearModel {
    aircraft::load(&repo_path("aircraft/f16.toml"))
        .unwrap()
        .nonlinear
        .unwrap()
}

/// A trimmed F-16 state with rates, sideslip and bank added (not a steady state).
fn disturbed_state(m: &NonlinearModel) -> (Vec<f64>, Vec<f64>) {
    let t = trim::trim(m, &TrimSpec::level(502.0 * FOOT, 0.0)).unwrap();
    let mut x = t.state.clone();
    x[dynamics::V] += 8.0;
    x[dynamics::W] += 3.0;
    x[dynamics::P] = 0.3;
    x[dynamics::Q] = -0.1;
    x[dynamics::R] = 0.05;
    x[dynamics::PHI] = 0.4;
    x[dynamics::PSI] = 1.0;
    x[dynamics::ALT] = 1500.0;
    (x, t.controls)
}

#[test]
#[allow(clippy::needless_range_loop)] // parallel arrays indexed by axis
fn body_loads_give_the_accelerations_of_evaluate() {
    let m = f16();
    let (x, u) = disturbed_state(&m);
    let e = m.evaluate(&x, &u).unwrap();
    let air = m.atmosphere.air(x[dynamics::ALT]).unwrap();
    let ad = AirData {
        airspeed_m_s: e.airspeed_m_s,
        alpha_rad: e.alpha_rad,
        beta_rad: e.beta_rad,
        alpha_dot_rad_s: 0.0,
        p: x[dynamics::P],
        q: x[dynamics::Q],
        r: x[dynamics::R],
        mach: e.mach,
        altitude_m: x[dynamics::ALT],
        qbar_pa: e.qbar_pa,
        density_kg_m3: air.density_kg_m3,
        span_m: 0.0,
        chord_m: 0.0,
    };
    let mut rates = vec![0.0; m.n_states() - dynamics::N_RIGID];
    let l = m
        .body_loads(&ad, &u, &x[dynamics::N_RIGID..], &mut rates)
        .unwrap();
    // Durham eqs. 7.2 and 7.3 written out here from the loads.
    let b = &m.body;
    let (uu, vv, ww, p, q, r) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let (phi, th) = (x[dynamics::PHI], x[dynamics::THETA]);
    let g = b.gravity_m_s2;
    let acc = [
        l.force_n[0] / b.mass_kg - g * th.sin() + r * vv - q * ww,
        l.force_n[1] / b.mass_kg + g * phi.sin() * th.cos() + p * ww - r * uu,
        l.force_n[2] / b.mass_kg + g * phi.cos() * th.cos() + q * uu - p * vv,
    ];
    for i in 0..3 {
        assert!(
            (acc[i] - e.xdot[i]).abs() <= 1e-12 * (1.0 + e.xdot[i].abs()),
            "{i}: {} vs {}",
            acc[i],
            e.xdot[i]
        );
    }
    let hx = b.ixx_kg_m2 * p - b.ixz_kg_m2 * r + m.engine_momentum_kg_m2_s;
    let (hy, hz) = (b.iyy_kg_m2 * q, -b.ixz_kg_m2 * p + b.izz_kg_m2 * r);
    let mm = [
        l.moment_n_m[0] - (q * hz - r * hy),
        l.moment_n_m[1] - (r * hx - p * hz),
        l.moment_n_m[2] - (p * hy - q * hx),
    ];
    let d = b.ixx_kg_m2 * b.izz_kg_m2 - b.ixz_kg_m2 * b.ixz_kg_m2;
    let wdot = [
        (b.izz_kg_m2 * mm[0] + b.ixz_kg_m2 * mm[2]) / d,
        mm[1] / b.iyy_kg_m2,
        (b.ixz_kg_m2 * mm[0] + b.ixx_kg_m2 * mm[2]) / d,
    ];
    for i in 0..3 {
        assert!((wdot[i] - e.xdot[3 + i]).abs() <= 1e-12 * (1.0 + e.xdot[3 + i].abs()));
    }
    assert_eq!(rates[0], e.xdot[dynamics::N_RIGID]);
}

#[test]
fn simulator_flat_earth_equations_agree_with_the_12_state_equations() {
    let m = f16();
    let (x, u) = disturbed_state(&m);
    let e = m.evaluate(&x, &u).unwrap();
    let v = NonlinearVehicle::new(&m);
    let (ic, o) = flat_earth_start(&m, &x).unwrap();
    let sys = RigidBodySystem::new(&v, o.earth, &o.atmosphere, o.wind, &u, None).unwrap();
    let s = sys.initial_state(&ic).unwrap();
    let mut ds = vec![0.0; s.len()];
    sys.derivative(0.0, &s, &mut ds).unwrap();
    // Body-axis velocity rates from the inertial (NED) acceleration: u̇_B = T_{B,N} v̇_N − ω × v_B.
    let q = EulerParameters::new(s[6], s[7], s[8], s[9]);
    let t_bn = q.to_dcm();
    let w = Vec3::new(s[10], s[11], s[12]);
    let vb = t_bn * Vec3::new(s[3], s[4], s[5]);
    let ub_dot = t_bn * Vec3::new(ds[3], ds[4], ds[5]) - w.cross(&vb);
    for i in 0..3 {
        assert!((vb[i] - x[i]).abs() < 1e-12 * 200.0);
        assert!(
            (ub_dot[i] - e.xdot[i]).abs() < 1e-9,
            "{i}: {} vs {}",
            ub_dot[i],
            e.xdot[i]
        );
        assert!((ds[10 + i] - e.xdot[3 + i]).abs() < 1e-12, "{i}");
    }
    // Euler angles from the quaternion and their rates from q̇ (eq. 4.6 against eq. 7.4).
    let a = Euler321::from_dcm(&t_bn);
    assert!((a.x - x[dynamics::PHI]).abs() < 1e-12 && (a.z - x[dynamics::PSI]).abs() < 1e-12);
    let qd = q.rates(&w);
    let omega_back = q.angular_velocity(&qd);
    assert!((omega_back - w).amax() < 1e-15);
    // Position rates: NED velocity (eq. 7.5), altitude rate = −ḋown.
    assert!((ds[0] - e.xdot[dynamics::NORTH]).abs() < 1e-9);
    assert!((ds[1] - e.xdot[dynamics::EAST]).abs() < 1e-9);
    assert!((-ds[2] - e.xdot[dynamics::ALT]).abs() < 1e-9);
    assert_eq!(ds[13], e.xdot[dynamics::N_RIGID]);
}

#[test]
fn f16_trim_at_502_ft_s_holds_for_60_s_on_the_flat_earth() {
    let m = f16();
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).unwrap();
    let v = NonlinearVehicle::new(&m);
    let (ic, mut o) = flat_earth_start(&m, &t.state).unwrap();
    o.duration_s = 60.0;
    o.output_interval_s = 1.0;
    o.ground_altitude_m = None;
    o.units = phugoid::units::UnitSystem::Imperial;
    o.integrator = Integrator::Rk4(Rk4Options {
        step_s: 0.01,
        ..Default::default()
    });
    let r = simulate::simulate(&v, &ic, &t.controls, &o).unwrap();
    assert!(r.termination.reached_end(), "{:?}", r.termination);
    let worst = |name: &str, reference: f64| {
        r.channel(name)
            .unwrap()
            .values
            .iter()
            .map(|v| (v - reference).abs())
            .fold(0.0, f64::max)
    };
    let dv = worst("trueAirspeed_nmi_h", 502.0 * FOOT * 3600.0 / 1852.0) * 1852.0 / 3600.0 / FOOT;
    let dh = worst("altitudeMsl_ft", 0.0);
    let dalpha = worst("alpha_deg", t.alpha_rad.to_degrees());
    let dtheta = worst("eulerAngle_deg_Pitch", t.pitch_rad.to_degrees());
    println!(
        "F-16 502 ft/s, 60 s RK4 0.01 s: |ΔV| ≤ {dv:.2e} ft/s, |Δh| ≤ {dh:.2e} ft, |Δα| ≤ {dalpha:.2e} deg, |Δθ| ≤ {dtheta:.2e} deg"
    );
    // The trim residuals are ~1e-10 (Stevens & Lewis Table 3.6-3 reproduced in tests/trim_f16.rs):
    // 60 s later the state is still the trim to these bounds.
    assert!(dv < 1e-4, "{dv}");
    assert!(dh < 1e-3, "{dh}");
    assert!(dalpha < 1e-5 && dtheta < 1e-5, "{dalpha} {dtheta}");
    // It did fly: 60 s at 502 ft/s due north (ψ = 0, γ = 0).
    let north = r.channel("nedPosition_ft_North").unwrap().values[60];
    assert!((north - 502.0 * 60.0).abs() < 1e-6, "{north}");
    assert_eq!(r.stats.unwrap().steps, 6000);
}
