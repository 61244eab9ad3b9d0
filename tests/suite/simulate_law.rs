//! The augmented aircraft flown in the nonlinear simulator (issue #17, closed loop): a pitch
//! damper u = K y + r (Durham ch. 12) with a first-order actuator closed around the 6-DOF
//! equations of the A-4 and the F-16.
//!
//! * A small elevator doublet (the pilot's reference r) must approach the response of the
//!   LINEAR closed loop — `control::close_loop` around the full linearization at the same
//!   trim — to second order in the amplitude (as `simulate_aircraft.rs` does open loop):
//!   halving the amplitude halves the difference divided by the amplitude.
//! * The damper acts: the short-period decay rate measured on the nonlinear q history
//!   is the real part of the linear closed-loop root, and differs from the open loop's.
//! * Rate and position limits: the actuator ramps at its rate limit, and the entries and
//!   exits are reported at the times worked out by hand below.

use crate::common::{repo_path, run};
use nalgebra::{DMatrix, DVector};
use phugoid::aircraft;
use phugoid::control::saturation::LimitKind;
use phugoid::control::{Actuator, ActuatorLimits, Feedback, Law, close_loop};
use phugoid::dynamics::{self, NonlinearModel};
use phugoid::simulate::nonlinear::{NonlinearVehicle, flat_earth_start};
use phugoid::simulate::{
    self, ControlSchedule, Dopri5Options, InputSignal, Integrator, LawRun, NonlinearLaw, Shape,
    TimeResponse,
};
use phugoid::state_space::StateSpace;
use phugoid::transfer::OutputContext;
use phugoid::trim::linearize::linearize;
use phugoid::trim::{self, Trim, TrimSpec};
use phugoid::units::{FOOT, UnitSystem};

fn model(file: &str) -> NonlinearModel {
    aircraft::load(&repo_path(file)).unwrap().nonlinear.unwrap()
}

fn a4() -> (NonlinearModel, Trim) {
    let m = model("aircraft/a4-skyhawk.toml");
    let r = m.reference.as_ref().unwrap();
    let t = trim::trim(&m, &TrimSpec::level(r.airspeed_m_s, r.altitude_m)).unwrap();
    (m, t)
}

fn f16() -> (NonlinearModel, Trim) {
    let m = model("aircraft/f16.toml");
    // As in simulate_aircraft.rs: inside a cell of every table.
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 5_000.0 * FOOT)).unwrap();
    (m, t)
}

/// elevator += k q through an actuator 1/(τ s + 1) with `limits`.
fn damper(k: f64, tau: f64, limits: ActuatorLimits) -> Law {
    Law {
        feedback: vec![Feedback {
            input: "elevator".into(),
            output: "q".into(),
            gain: k,
            filter: None,
        }],
        actuators: vec![Actuator {
            input: "elevator".into(),
            time_constant: tau,
            limits,
        }],
        interconnects: vec![],
    }
}

/// A DOPRI5 run in SI at `dt`, elevator `shape` of `amplitude` rad at 1 s, with `law`
/// closed (or open loop).
fn fly(
    m: &NonlinearModel,
    t: &Trim,
    law: Option<&Law>,
    amplitude: f64,
    shape: Shape,
    duration: f64,
    dt: f64,
) -> TimeResponse {
    let v = NonlinearVehicle::new(m);
    let (ic, mut o) = flat_earth_start(m, &t.state).unwrap();
    o.duration_s = duration;
    o.output_interval_s = dt;
    o.ground_altitude_m = None;
    o.units = UnitSystem::Si;
    o.integrator = Integrator::Dopri5(Dopri5Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..Default::default()
    });
    let mut schedule = ControlSchedule::constant(&t.controls);
    schedule.signals.push(InputSignal {
        control: m.control_by_name("elevator").unwrap(),
        amplitude,
        start_s: 1.0,
        shape,
    });
    let names: Vec<String> = m.controls.iter().map(|c| c.name.clone()).collect();
    let nl = law.map(|l| {
        let pilot = Some(PILOT_X_M);
        NonlinearLaw::with_pilot(std::slice::from_ref(l), &names, UnitSystem::Si, pilot).unwrap()
    });
    let run = nl.as_ref().map(|law| LawRun {
        law,
        reference: &ic,
    });
    let r = simulate::simulate_closed_loop(&v, &ic, &schedule, run, &o).unwrap();
    assert!(r.termination.reached_end(), "{:?}", r.termination);
    r
}

/// The pilot station of the `nz_pilot` laws, ahead of the c.g. (m), in both the linear and
/// the nonlinear loops.
const PILOT_X_M: f64 = 5.0;

fn ctx(t: &Trim) -> OutputContext {
    OutputContext {
        airspeed: Some(t.airspeed_m_s),
        g: 9.80665,
        gamma_ref_rad: 0.0,
        pilot_x: Some(PILOT_X_M),
        speed_unit: "m/s".into(),
        alpha_ref_rad: 0.0,
        curved_reference: None,
    }
}

/// T with x_s = T x: the body-axis (u, w) of the full linearization turned by the trim's α
/// into the trim's stability axes, where w_s/V is the perturbation of α exactly (the derived
/// outputs α, γ, n_z read a w state so: in body axes they would miss the −w₀ Δu/V² term).
fn to_stability(t: &Trim, n: usize) -> DMatrix<f64> {
    let (s, c) = t.state[dynamics::W].atan2(t.state[dynamics::U]).sin_cos();
    let mut tm = DMatrix::<f64>::identity(n, n);
    let (u, w) = (dynamics::U, dynamics::W);
    tm[(u, u)] = c;
    tm[(u, w)] = s;
    tm[(w, u)] = -s;
    tm[(w, w)] = c;
    tm
}

/// The linear closed loop: `law` around the full linearization at the trim (SI), its
/// (u, w) in the trim's stability axes ([`to_stability`]).
fn linear_loop(m: &NonlinearModel, t: &Trim, law: &Law) -> StateSpace {
    let mut full = linearize(m, &t.state, &t.controls).unwrap().full;
    let n = full.a.nrows();
    let tm = to_stability(t, n);
    let back = tm.transpose();
    assert!(full.outputs.is_empty());
    full.a = &tm * &full.a * &back;
    full.b = &tm * &full.b;
    close_loop(&full, law, &ctx(t)).unwrap()
}

/// (Δα, Δq, Δelevator) of the linear closed loop `cl` for the doublet of `amplitude` at
/// 1 s (0.5 s per half) on the elevator reference, by the exact zero-order hold of each
/// output interval (Van Loan), at `times` (equally spaced).
fn linear_doublet(
    m: &NonlinearModel,
    t: &Trim,
    cl: &StateSpace,
    amplitude: f64,
    times: &[f64],
) -> Vec<[f64; 3]> {
    let ie = m.control_by_name("elevator").unwrap();
    let act = cl
        .states
        .iter()
        .position(|s| s.name == "elevator_actuator")
        .unwrap();
    let n = cl.a.nrows();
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
    let h = times[1] - times[0];
    let mut aug = DMatrix::<f64>::zeros(n + 1, n + 1);
    aug.view_mut((0, 0), (n, n)).copy_from(&cl.a);
    aug.view_mut((0, n), (n, 1)).copy_from(&cl.b.column(ie));
    let e = (aug * h).exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma: DVector<f64> = e.view((0, n), (n, 1)).column(0).into_owned();
    let mut x = DVector::<f64>::zeros(n);
    let mut out = vec![[0.0; 3]];
    let back = to_stability(t, dynamics::N_RIGID).transpose();
    for k in 1..times.len() {
        assert!((times[k] - times[k - 1] - h).abs() < 1e-9);
        x = &phi * x + &gamma * input(0.5 * (times[k - 1] + times[k]));
        let body = &back * x.rows(0, dynamics::N_RIGID);
        let alpha = (u0 * body[dynamics::W] - w0 * body[dynamics::U]) / v2;
        out.push([alpha, x[dynamics::Q], x[act]]);
    }
    out
}

/// max |nonlinear − linear closed loop| / amplitude in α, q and the elevator.
fn relative_difference(
    m: &NonlinearModel,
    t: &Trim,
    law: &Law,
    amplitude: f64,
    duration: f64,
) -> [f64; 3] {
    let r = fly(
        m,
        t,
        Some(law),
        amplitude,
        Shape::Doublet { width_s: 0.5 },
        duration,
        0.05,
    );
    let lin = linear_doublet(m, t, &linear_loop(m, t, law), amplitude, &r.time_s);
    let alpha = &r.channel("alpha_deg").unwrap().values;
    let q = &r
        .channel("bodyAngularRateWrtEi_deg_s_Pitch")
        .unwrap()
        .values;
    let de = &r.channel("elevator_deg").unwrap().values;
    let ie = m.control_by_name("elevator").unwrap();
    let mut worst = [0.0f64; 3];
    for k in 0..r.len() {
        let d = [
            alpha[k].to_radians() - t.alpha_rad - lin[k][0],
            q[k].to_radians() - lin[k][1],
            de[k].to_radians() - t.controls[ie] - lin[k][2],
        ];
        for i in 0..3 {
            worst[i] = worst[i].max(d[i].abs() / amplitude);
        }
    }
    worst
}

/// The ratio of the relative differences at `amplitude` and half of it, per signal.
fn second_order(
    m: &NonlinearModel,
    t: &Trim,
    law: &Law,
    amplitude: f64,
    duration: f64,
) -> [f64; 3] {
    let big = relative_difference(m, t, law, amplitude, duration);
    let small = relative_difference(m, t, law, amplitude / 2.0, duration);
    let mut ratio = [0.0; 3];
    for i in 0..3 {
        ratio[i] = big[i] / small[i];
        println!(
            "signal {i}: |Δ|/A = {:.3e} at {:.2} deg, {:.3e} at half (ratio {:.3})",
            big[i],
            amplitude.to_degrees(),
            small[i],
            ratio[i]
        );
        // Second order in the amplitude: the relative difference halves with it.
        assert!((1.9..2.1).contains(&ratio[i]), "{i}: ratio {}", ratio[i]);
        // And small: the closed loop of the linearization is the nonlinear closed loop's
        // first-order part (a 0.5° doublet departs by under 2 % of its own size).
        assert!(big[i] < 0.02, "{i}: {}", big[i]);
    }
    ratio
}

#[test]
fn a4_pitch_damper_doublet_matches_the_linear_closed_loop_to_second_order() {
    let (m, t) = a4();
    let law = damper(0.222, 0.05, ActuatorLimits::default());
    second_order(&m, &t, &law, 0.5f64.to_radians(), 10.0);
}

#[test]
fn f16_pitch_damper_doublet_matches_the_linear_closed_loop_to_second_order() {
    let (m, t) = f16();
    let law = damper(0.222, 0.05, ActuatorLimits::default());
    second_order(&m, &t, &law, 0.5f64.to_radians(), 6.0);
}

/// The dominant oscillatory root of q over [from, to] s, by Prony's method: the samples
/// of a damped sinusoid plus a constant (the phugoid, 60 times slower, is locally one)
/// obey q[k+2] = a₁ q[k+1] + a₂ q[k] + c; the least-squares (a₁, a₂, c) give the roots
/// z of z² − a₁ z − a₂ and s = ln z / h.
fn prony(r: &TimeResponse, from: f64, to: f64, step: usize) -> nalgebra::Complex<f64> {
    let q = &r
        .channel("bodyAngularRateWrtEi_deg_s_Pitch")
        .unwrap()
        .values;
    let t = &r.time_s;
    let samples: Vec<f64> = (0..q.len())
        .filter(|&k| t[k] >= from - 1e-9 && t[k] <= to + 1e-9 && k % step == 0)
        .map(|k| q[k])
        .collect();
    let h = (t[1] - t[0]) * step as f64;
    let rows = samples.len() - 2;
    let a = DMatrix::from_fn(rows, 3, |i, j| match j {
        0 => samples[i + 1],
        1 => samples[i],
        _ => 1.0,
    });
    let b = DVector::from_fn(rows, |i, _| samples[i + 2]);
    let x = a.svd(true, true).solve(&b, 1e-14).unwrap();
    let (a1, a2) = (x[0], x[1]);
    let disc = nalgebra::Complex::new(a1 * a1 + 4.0 * a2, 0.0).sqrt();
    let z = (nalgebra::Complex::new(a1, 0.0) + disc) / 2.0;
    let z = if z.im < 0.0 { z.conj() } else { z };
    z.ln() / h
}

/// The longitudinal block (u, w, q, θ) of the full linearization at the trim, SI.
fn longitudinal(m: &NonlinearModel, t: &Trim) -> StateSpace {
    let lin = linearize(m, &t.state, &t.controls).unwrap();
    phugoid::trim::linearize::blocks(m, &lin.full).longitudinal
}

/// The short-period root of the longitudinal loop `cl` (the complex root of largest
/// imaginary part).
fn short_period(cl: &StateSpace) -> nalgebra::Complex<f64> {
    phugoid::eigen::eigenvalues(&cl.a)
        .unwrap()
        .into_iter()
        .max_by(|a, b| a.im.total_cmp(&b.im))
        .unwrap()
}

#[test]
fn the_damper_damps_the_short_period_by_the_linear_closed_loop_root() {
    // open loop short period s = −1.169 ± 3.058i (ζ 0.357); with elevator += 0.222 q
    // and a 0.05 s actuator s = −3.019 ± 2.623i (ζ 0.755) — `phugoid modes --feedback` on
    // the same linearization. After a 1° elevator pulse of 0.2 s at 1 s, the free q history
    // from 1.6 s on (the actuator root at −16 1/s has decayed by e^−6.5) is the short
    // period plus a phugoid 60 times slower: Prony's method on the nonlinear run recovers
    // the linear root.
    let (m, t) = a4();
    let law = damper(0.222, 0.05, ActuatorLimits::default());
    let long = longitudinal(&m, &t);
    let open_root = short_period(&long);
    let closed_root = short_period(&close_loop(&long, &law, &ctx(&t)).unwrap());
    let pulse = Shape::Pulse { width_s: 0.2 };
    let mut measured = Vec::new();
    for (label, l, root, to) in [
        ("open", None, open_root, 4.0),
        ("closed", Some(&law), closed_root, 2.8),
    ] {
        let r = fly(&m, &t, l, 1f64.to_radians(), pulse.clone(), 4.0, 0.005);
        let s = prony(&r, 1.6, to, 4);
        println!("{label}: linear root {root:.4}, from the nonlinear run {s:.4}");
        // 2 % of the root (measured: open 0.2 %, −1.1696 ± 3.0640i; closed 1.3 %,
        // −2.985 ± 2.663i): the window also holds the phugoid's curvature and, closed loop,
        // the tail of the actuator root, which a constant term does not model.
        assert!(
            (s - root).norm() < 0.02 * root.norm(),
            "{label}: {s} vs {root}"
        );
        measured.push(s);
    }
    // The law acts: the decay rate is 2.6 times the open loop's, ζ 0.36 → 0.75.
    let zeta = |s: nalgebra::Complex<f64>| -s.re / s.norm();
    assert!(measured[1].re < 2.0 * measured[0].re, "{measured:?}");
    assert!(
        zeta(measured[0]) < 0.4 && zeta(measured[1]) > 0.7,
        "{measured:?}"
    );
}

#[test]
fn a_rate_limited_actuator_ramps_and_reports_its_limits_at_the_times_worked_by_hand() {
    // Actuator only (no feedback), τ = 0.05 s, rate limit R = 20°/s, a 5° doublet at 1 s
    // (0.5 s per half) on the reference. The command jumps by A = 5°: the lag would go at
    // A/τ = 100°/s > R, so the actuator ramps at R until the remaining distance is R τ = 1°:
    //   enter at 1.000 s, leave at 1 + (A − Rτ)/R = 1.200 s;
    // then x → cmd exponentially, 1° e^(−0.3/0.05) = 0.0025° short at 1.5 s, when the
    // command jumps by −2A: enter at 1.500 s, leave after (2A − 0.0025° − Rτ)/R =
    // 0.44988 s, at 1.94988 s; at 2 s the actuator is 1° e^(−0.05012/0.05) = 0.36700° above
    // the command (−5°), which returns to 0: enter at 2.000 s, leave after
    // (5° − 0.36700° − 1°)/R = 0.18165 s, at 2.18165 s.
    let (m, t) = a4();
    let rate = 20f64.to_radians();
    let law = Law {
        feedback: vec![],
        ..damper(
            0.0,
            0.05,
            ActuatorLimits {
                position: None,
                rate: Some(rate),
            },
        )
    };
    let dt = 0.001;
    let r = fly(
        &m,
        &t,
        Some(&law),
        5f64.to_radians(),
        Shape::Doublet { width_s: 0.5 },
        3.0,
        dt,
    );
    let expected = [
        (1.0, true),
        (1.2, false),
        (1.5, true),
        (1.94988, false),
        (2.0, true),
        (2.18165, false),
    ];
    println!("{:?}", r.saturation);
    assert_eq!(r.saturation.len(), expected.len(), "{:?}", r.saturation);
    for (e, (time, entered)) in r.saturation.iter().zip(expected) {
        assert_eq!(e.limit, LimitKind::Rate);
        assert_eq!(e.entered, entered);
        assert_eq!(e.element, "elevator_actuator");
        assert_eq!(e.value, rate);
        // Reported at the first output time on the new side: within one interval.
        assert!(
            e.time >= time - 1e-9 && e.time <= time + dt + 1e-9,
            "{e:?} vs {time}"
        );
    }
    // On the ramp the deflection moves at exactly R: 1.1 s is 0.1 s after the jump.
    let de = &r.channel("elevator_deg").unwrap().values;
    let k = |time: f64| (time / dt).round() as usize;
    let trim_deg = t.controls[m.control_by_name("elevator").unwrap()].to_degrees();
    assert!((de[k(1.1)] - trim_deg - 2.0).abs() < 1e-6, "{}", de[k(1.1)]);
    // Never faster than R anywhere (finite differences at 1 ms).
    let fastest = de
        .windows(2)
        .map(|w| (w[1] - w[0]).abs() / dt)
        .fold(0.0, f64::max);
    assert!(fastest <= 20.0 + 1e-6, "{fastest}");
    // The warnings say it too.
    assert!(
        r.warnings
            .iter()
            .any(|w| w.message.contains("elevator_actuator left its rate limit")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn a_position_limit_holds_the_surface_and_the_damper_still_acts() {
    // The pitch damper with the elevator stopped at trim ± 2°: an 8° doublet drives the
    // command past both stops; the surface never passes them, and each stop is entered
    // and left (the command turns back).
    let (m, t) = a4();
    let ie = m.control_by_name("elevator").unwrap();
    let (lo, hi) = (
        t.controls[ie] - 2f64.to_radians(),
        t.controls[ie] + 2f64.to_radians(),
    );
    let law = damper(
        0.222,
        0.05,
        ActuatorLimits {
            position: Some((lo, hi)),
            rate: Some(60f64.to_radians()),
        },
    );
    let r = fly(
        &m,
        &t,
        Some(&law),
        8f64.to_radians(),
        Shape::Doublet { width_s: 0.5 },
        6.0,
        0.01,
    );
    let de = &r.channel("elevator_deg").unwrap().values;
    let cmd = &r.channel("elevator_cmd_deg").unwrap().values;
    for (d, c) in de.iter().zip(cmd) {
        assert!(
            d.to_radians() <= hi + 1e-12 && d.to_radians() >= lo - 1e-12,
            "{d}"
        );
        let _ = c;
    }
    let cmd_max = cmd.iter().copied().fold(f64::MIN, f64::max);
    assert!(cmd_max.to_radians() > hi + 3f64.to_radians(), "{cmd_max}");
    let kinds: Vec<(LimitKind, bool)> = r.saturation.iter().map(|e| (e.limit, e.entered)).collect();
    println!("{:?}", r.saturation);
    for want in [
        (LimitKind::PositionMax, true),
        (LimitKind::PositionMax, false),
        (LimitKind::PositionMin, true),
        (LimitKind::PositionMin, false),
    ] {
        assert!(kinds.contains(&want), "{want:?} not in {kinds:?}");
    }
    // The stop is reached about 2° / 60°/s = 0.033 s after the command jumps at 1 s (the
    // rate limit ramps the surface): the PositionMax entry is the first output after that.
    let first = r
        .saturation
        .iter()
        .find(|e| e.limit == LimitKind::PositionMax && e.entered)
        .unwrap();
    assert!((first.time - (1.0 + 2.0 / 60.0)).abs() < 0.011, "{first:?}");
}

#[test]
fn cli_flies_the_damper_and_reports_saturation() {
    let (code, out, err) = run(&[
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator=doublet(5deg, at=1s, width=0.5s)",
        "--feedback",
        "elevator = 0.222*q",
        "--actuator",
        "elevator=0.05s,rate=20deg/s",
        "--duration",
        "3s",
        "--dt",
        "0.05s",
        "--no-ground",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: elevator_actuator reached its rate limit (20 deg/s) at t = 1 s"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let sat = v["saturation"].as_array().unwrap();
    assert_eq!(sat[0]["limit"], "rate");
    assert_eq!(sat[0]["entered"], true);
    assert_eq!(sat[0]["time"], 1.0);
    let names: Vec<&str> = v["signals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"elevator_cmd_deg"), "{names:?}");
}

/// `--law pitch_damper --actuator …` flies the same airplane as the inline damper with that
/// actuator (the actuator is closed first, at the surface); it used to be refused as an
/// actuator outside the damper's loop.
#[test]
fn cli_flies_a_named_law_through_an_actuator_flag() {
    let fly = |law: &[&str]| {
        let mut args = vec![
            "simulate",
            "aircraft/a4-skyhawk.toml",
            "--input",
            "elevator=doublet(2deg, at=0.5s, width=0.5s)",
            "--actuator",
            "elevator=0.05s,rate=20deg/s",
            "--duration",
            "2s",
            "--dt",
            "0.1s",
            "--no-ground",
            "--format",
            "csv",
        ];
        args.extend_from_slice(law);
        run(&args)
    };
    let named = fly(&["--law", "pitch_damper"]);
    let inline = fly(&["--feedback", "elevator = 0.222*q"]);
    assert_eq!(named.0, 0, "{}", named.2);
    assert_eq!(named.1.lines().count(), 22);
    // The same closed loop: the time histories agree to rounding.
    for (a, b) in named.1.lines().zip(inline.1.lines()).skip(1) {
        for (x, y) in a.split(',').zip(b.split(',')) {
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{a}\n{b}");
        }
    }
}

#[test]
fn cli_refuses_a_law_with_an_unknown_output_or_input() {
    for (law, name) in [
        ("elevator = 0.222*qq", "qq"),
        ("elevatr = 0.222*q", "elevatr"),
    ] {
        let (code, _, err) = run(&[
            "simulate",
            "aircraft/a4-skyhawk.toml",
            "--feedback",
            law,
            "--duration",
            "1s",
        ]);
        assert_eq!(code, 2, "{law}: {err}");
        assert!(err.contains(&format!("`{name}`")), "{err}");
    }
    // An output the nonlinear run does not measure (nor, without a pilot station, the
    // linear models the law is first checked on).
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--feedback",
        "elevator = 0.1*nz_pilot",
        "--actuator",
        "elevator=0.05s",
        "--duration",
        "1s",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`nz_pilot`"), "{err}");
    // An actuator limit that is not one.
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--feedback",
        "elevator = 0.222*q",
        "--actuator",
        "elevator=0.05s,rate=-1deg/s",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("rate limit must be positive"), "{err}");
    // Stops that exclude the trim deflection (−0.071°).
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--actuator",
        "elevator=0.05s,min=1deg,max=5deg",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("outside its actuator's stops"), "{err}");
    // An actuator outside an earlier law's loop (the file's damper, then a law with its own
    // actuator on the elevator; an --actuator flag is closed first, at the surface).
    let file = std::env::temp_dir().join(format!("phugoid-outer-sim-{}.toml", std::process::id()));
    std::fs::write(
        &file,
        "[control_law.outer]\nfeedback = [\"elevator = 0.01*theta\"]\n\
         [control_law.outer.actuator.elevator]\ntime_constant = 0.05\n",
    )
    .unwrap();
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--law",
        "pitch_damper",
        "--law",
        file.to_str().unwrap(),
    ]);
    std::fs::remove_file(&file).unwrap();
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("law `outer`") && err.contains("puts an actuator on `elevator`"),
        "{err}"
    );
    // A rigid-body vehicle has no law to close.
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/nesc/sphere.toml",
        "--feedback",
        "elevator = 0.222*q",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--feedback"), "{err}");
}

/// `simulate --plot`: one panel per signal (the defaults and the control given an --input,
/// or --signals), written atomically; too many panels or the input file as the figure are
/// refused (exit 2) and nothing is written.
#[test]
fn cli_plots_the_run() {
    let dir = std::env::temp_dir().join(format!("phugoid-simplot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("run.svg");
    let base = [
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator=doublet(2deg, at=0.5s, width=0.5s)",
        "--duration",
        "2s",
        "--no-ground",
        "--plot",
    ];
    let mut args = base.to_vec();
    args.push(svg.to_str().unwrap());
    let (code, _, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    for name in [
        "altitudeMsl_ft",
        "alpha_deg",
        "eulerAngle_deg_Pitch",
        "bodyAngularRateWrtEi_deg_s_Pitch",
        "elevator_deg",
    ] {
        assert!(text.contains(name), "{name} missing");
    }
    // --signals chooses the panels.
    let mut chosen = args.clone();
    chosen.extend(["--signals", "alpha_deg,nz"]);
    let (code, _, err) = run(&chosen);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    // SVG text elements hold their text on a line of its own.
    assert!(text.lines().any(|l| l.trim() == "nz"), "nz missing");
    assert!(text.contains("alpha_deg"));
    assert!(!text.contains("altitudeMsl_ft"));
    // Too many panels, and the aircraft file as the figure.
    let header = run(&[
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--duration",
        "0.1s",
        "--format",
        "csv",
    ])
    .1;
    let all = header.lines().next().unwrap().replace("time_s,", "");
    let mut many = args.clone();
    many.extend(["--signals", &all]);
    let (code, _, err) = run(&many);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("at most 16"), "{err}");
    let mut over = base.to_vec();
    over.push("aircraft/a4-skyhawk.toml");
    let before = std::fs::read(crate::common::repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let (code, _, _) = run(&over);
    assert_eq!(code, 2);
    assert_eq!(
        std::fs::read(crate::common::repo_path("aircraft/a4-skyhawk.toml")).unwrap(),
        before
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// elevator += k n_z through an actuator 1/(τ s + 1): the normal-acceleration loop of the
/// g-command family, measured as the accelerometer's specific force at the c.g.
fn load_factor_law(k: f64, tau: f64) -> Law {
    load_factor_law_at("nz", k, tau)
}

/// [`load_factor_law`] measuring `output` (`nz` or `nz_pilot`).
fn load_factor_law_at(output: &str, k: f64, tau: f64) -> Law {
    Law {
        feedback: vec![Feedback {
            input: "elevator".into(),
            output: output.into(),
            gain: k,
            filter: None,
        }],
        ..damper(0.0, tau, ActuatorLimits::default())
    }
}

#[test]
fn load_factor_feedback_matches_the_linear_closed_loop_to_second_order() {
    // The linear models' n_z = (V q − ẇ)/g − sin γ θ (with its D term from Z_δe) is the
    // linearization of the simulator's −F_z/(m g₀): with 0.05 rad/g on the A-4 and F-16
    // elevators (through a 0.05 s actuator) the nonlinear closed loop approaches the linear
    // one to second order. The loop moves the short period (A-4: −1.169 ± 3.058i open loop),
    // so a law that ignored n_z would leave a first-order difference.
    let law = load_factor_law(0.05, 0.05);
    let (m, t) = a4();
    let cl = linear_loop(&m, &t, &law);
    let open = linear_loop(&m, &t, &damper(0.0, 0.05, ActuatorLimits::default()));
    let (sp, sp0) = (short_period(&cl), short_period(&open));
    assert!((sp - sp0).norm() > 0.3, "{sp} vs {sp0}");
    second_order(&m, &t, &law, 0.5f64.to_radians(), 10.0);
    let (m, t) = f16();
    second_order(&m, &t, &law, 0.5f64.to_radians(), 6.0);
}

#[test]
fn pilot_load_factor_feedback_matches_the_linear_closed_loop_to_second_order() {
    // n_z at a station 5 m ahead of the c.g., n_z + x_p q̇/g₀, fed back as the c.g. loop
    // above: the linear models' nz_pilot = Δn_z + x_p q̇/g is its linearization. The
    // pitch-acceleration term moves the short period away from the c.g. loop's, so a
    // simulator that dropped it (or took q̇ with the wrong sign) would part at first order.
    let at_pilot = load_factor_law_at("nz_pilot", 0.05, 0.05);
    let at_cg = load_factor_law(0.05, 0.05);
    let (m, t) = a4();
    let (sp, sp_cg) = (
        short_period(&linear_loop(&m, &t, &at_pilot)),
        short_period(&linear_loop(&m, &t, &at_cg)),
    );
    println!("A-4 short period: {sp:.4} at the pilot, {sp_cg:.4} at the c.g.");
    assert!((sp - sp_cg).norm() > 0.1, "{sp} vs {sp_cg}");
    second_order(&m, &t, &at_pilot, 0.5f64.to_radians(), 10.0);
    let (m, t) = f16();
    second_order(&m, &t, &at_pilot, 0.5f64.to_radians(), 6.0);
}

#[test]
fn cli_flies_nz_pilot_at_a_pilot_station_and_refuses_a_station_without_a_law() {
    let a4 = repo_path("aircraft/a4-skyhawk.toml");
    let a4 = a4.to_str().unwrap();
    let law = [
        "simulate",
        a4,
        "--feedback",
        "elevator = 0.05*nz_pilot",
        "--actuator",
        "elevator=0.05s",
        "--input",
        "elevator=doublet(0.5deg, at=0.2s, width=0.3s)",
        "--duration",
        "1s",
        "--no-ground",
        "--format",
        "csv",
    ];
    let mut with_station = law.to_vec();
    with_station.extend(["--pilot-x", "15ft"]);
    let (code, out, err) = run(&with_station);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().count() > 10, "{out}");
    // Without the station, named; a station without a law is not ignored.
    let (code, _, err) = run(&law);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("`nz_pilot`") && err.contains("pilot station"),
        "{err}"
    );
    let (code, _, err) = run(&["simulate", a4, "--pilot-x", "15ft", "--duration", "1s"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--pilot-x"), "{err}");
    let sphere = repo_path("aircraft/nesc/sphere.toml");
    let args = ["simulate", sphere.to_str().unwrap(), "--pilot-x", "1m"];
    let (code, _, err) = run(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--pilot-x apply to aircraft"), "{err}");
}

#[test]
fn load_factor_feedback_without_an_actuator_is_refused_as_an_algebraic_loop() {
    let a4 = repo_path("aircraft/a4-skyhawk.toml");
    let (code, _, err) = run(&[
        "simulate",
        a4.to_str().unwrap(),
        "--feedback",
        "elevator = 0.05*nz",
        "--duration",
        "1s",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("algebraic loop") && err.contains("--actuator elevator=0.05s"),
        "{err}"
    );
}
