//! Control laws as data (`[control_law.NAME]`, `--law`): the example laws of the bundled
//! aircraft reproduce Durham §12.2.1–12.2.4, each printed number checked, and each law-file
//! mistake is a located input error.

use nalgebra::Complex;
use phugoid::control::{self, laws_in_file};
use phugoid::state_space::StateSpace;
use phugoid::{aircraft, eigen, flight_condition, transfer};

use crate::common::{repo_path, run};

/// The models of `file` with the named laws of the file closed in order.
fn closed(file: &str, laws: &[&str]) -> Vec<StateSpace> {
    let path = repo_path(file);
    let a = aircraft::load(&path).unwrap();
    let prepared = flight_condition::prepare_models(&a, &Default::default()).unwrap();
    let v = prepared
        .airspeed_m_s
        .map(|v| a.units.value_from_si(v, phugoid::units::Dimension::Speed));
    let ctx = transfer::output_context(&a, a.units, v, None);
    let all = laws_in_file(&path).unwrap();
    let mut models = prepared.models;
    for name in laws {
        let law = &all.iter().find(|l| &l.name == name).unwrap().law;
        models = control::close_loops(&models, law, &ctx).unwrap();
    }
    models
}

/// Eigenvalues sorted by real part, then imaginary part.
fn roots(ss: &StateSpace) -> Vec<Complex<f64>> {
    let mut r = eigen::eigenvalues(&ss.a).unwrap();
    r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    r
}

fn near(r: &[Complex<f64>], re: f64, im: f64, tol: f64) -> bool {
    r.iter()
        .any(|z| (z.re - re).abs() <= tol && (z.im - im).abs() <= tol)
}

#[test]
fn the_a4_pitch_damper_law_is_the_inline_feedback() {
    let by_law = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--law",
        "pitch_damper",
        "--format",
        "csv",
    ]);
    let inline = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--feedback",
        "elevator = 0.222*q",
        "--format",
        "csv",
    ]);
    assert_eq!(by_law.0, 0, "{}", by_law.2);
    assert_eq!(by_law.1, inline.1);
    assert!(
        by_law
            .2
            .contains("note: law `pitch_damper` (pitch damper, Durham §12.2.2"),
        "{}",
        by_law.2
    );
    assert!(by_law.2.contains("u = K y + r"), "{}", by_law.2);
}

#[test]
fn phugoid_speed_loop_of_section_12_2_3() {
    // Inner loop δ_T = −k_v u (MATLAB's negative feedback; −k_v in u = K y + r).
    // k_v = 0.0108: "roots on the real axis at −0.185 and −0.050".
    let m = closed("aircraft/a4-skyhawk.toml", &["speed_loop"]);
    let r = roots(&m[0]);
    assert!(near(&r, -0.185, 0.0, 5e-4), "{r:?}");
    assert!(near(&r, -0.050, 0.0, 5e-4), "{r:?}");
    // Eq. 12.33's denominator, s⁴ + 2.573 s³ + 11.28 s² + 2.543 s + 0.09928: ours is
    // d(s) + k_v n_u(s) exactly; the s¹ coefficient is 2.5396 (0.0108 × 219.8 + 0.1652), 0.14 %
    // below the printed 2.543 — no k_v that rounds to 0.0108 gives 2.573 and 2.543 together,
    // so the book's gain carried more digits than it prints (0.01082 gives 2.543 and 2.574).
    let a4 = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let ctx = transfer::output_context(&a4, a4.units, None, None);
    let g = transfer::output(&m[0], "gamma", &ctx).unwrap();
    let thr = m[0]
        .inputs
        .iter()
        .position(|s| s.name == "throttle")
        .unwrap();
    let set = transfer::transfer_functions(&m[0], &[thr], &[g], &Default::default()).unwrap();
    let tf = &set.functions[0];
    let p = &tf.denominator;
    let printed = [1.0, 2.573, 11.28, 2.543, 0.09928];
    for (k, (ours, book)) in p.iter().zip(printed).enumerate() {
        let tol = if k == 3 { 2e-3 } else { 6e-4 };
        assert!(
            ((ours - book) / book).abs() < tol,
            "s^{}: {ours} vs {book}",
            4 - k
        );
    }
    assert!((p[3] - 2.5396).abs() < 1e-4, "{p:?}");
    // γ/γ_e numerator (γ in degrees): 0.3712 s² + 0.5421 s + 3.624.
    let deg = 180.0 / std::f64::consts::PI;
    let num: Vec<f64> = tf.numerator.iter().map(|c| c * deg).collect();
    let n = num.len();
    for (ours, book) in num[n - 3..].iter().zip([0.3712, 0.5421, 3.624]) {
        assert!((ours - book).abs() <= 1e-3 * book.abs().max(1.0), "{num:?}");
    }
}

#[test]
fn phugoid_speed_loop_first_gain_and_the_misprinted_pair() {
    // k_v = 6.09e−3: the book prints −0.060 ± j0.066 with ζ = 0.727, ω_n = 0.0962. Ours:
    // −0.0692 ± j0.0669, ζ 0.7185, ω_n 0.09625. The book's own ζ and ω_n are those of a real
    // part near −0.070 (√(1 − (0.066/0.0962)²) = 0.727), so the printed −0.060 is the
    // misprint; ω_n and the imaginary part agree to the printed digit.
    let a4 = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let prepared = flight_condition::prepare_models(&a4, &Default::default()).unwrap();
    let ctx = transfer::output_context(&a4, a4.units, None, None);
    let law = control::Law {
        feedback: control::parse_feedback("throttle = -6.09e-3*u").unwrap(),
        ..Default::default()
    };
    let m = control::close_loops(&prepared.models, &law, &ctx).unwrap();
    let ph = roots(&m[0])
        .into_iter()
        .find(|z| z.re > -0.5 && z.im > 0.0)
        .unwrap();
    assert!((ph.norm() - 0.0962).abs() < 5e-5, "{ph}");
    assert!((ph.im - 0.066).abs() < 1e-3, "{ph}");
    assert!((ph.re + 0.0692).abs() < 1e-4, "{ph}");
    assert!(
        (ph.re + 0.060).abs() > 5e-3,
        "the printed real part would be ours: {ph}"
    );
    let zeta = -ph.re / ph.norm();
    assert!((zeta - 0.7185).abs() < 5e-4, "{zeta}");
}

#[test]
fn thrust_only_flight_path_controller_of_section_12_2_3() {
    // Inner speed loop, then the PI outer loop on γ (k_ve = 0.0555/deg, k_vi = 0.00222/deg):
    // "The phugoid is at −0.099 ± j0.102. The root due to the PI filter is at −0.0358", the
    // short period ("Dutch roll" in the text, a slip) −1.17 ± j3.06.
    let m = closed("aircraft/a4-skyhawk.toml", &["speed_loop", "flight_path"]);
    let r = roots(&m[0]);
    assert_eq!(r.len(), 5, "four airframe states and the PI integrator");
    assert!(near(&r, -1.17, 3.06, 5e-3), "{r:?}");
    let pi = r.iter().find(|z| z.im == 0.0).unwrap();
    // The printed gains' rounding (k_v 0.01075–0.01085, k_ve ±0.00005, k_vi ±0.000005)
    // spans −0.0357 to −0.0362 for the PI root and −0.0982 to −0.0993 for the phugoid's
    // real part: both printed values lie inside.
    assert!((pi.re + 0.0358).abs() < 5e-4, "{pi}");
    let ph = r.iter().find(|z| z.re > -0.5 && z.im > 0.0).unwrap();
    assert!((ph.re + 0.099).abs() < 1e-3, "{ph}");
    // The imaginary part is 0.1054 (0.1046–0.1062 over the gains' rounding), 3 % above the
    // printed 0.102: the only printed number of this design we cannot reach from its printed
    // gains (docs/validation.md).
    assert!((ph.im - 0.1054).abs() < 5e-4, "{ph}");
    assert!((ph.im - 0.102).abs() < 5e-3, "{ph}");
    // The law's printed "k_v = 5.08" is not the gain of these roots: with k_v = 5.08 per
    // ft/s a real root goes to about −104.
    assert_eq!(m[0].states.last().unwrap().name, "gamma_pi");
    // The PI root is named after its element; the short period and phugoid keep their names.
    let names: Vec<String> = phugoid::modes::analyze(&m[0])
        .unwrap()
        .modes
        .iter()
        .map(|md| md.name())
        .collect();
    assert_eq!(names, ["short period", "phugoid", "law element (gamma_pi)"]);
}

#[test]
fn m2f2_interconnect_law_equals_the_ganged_input() {
    // [control_law.ari]: δ_r = −0.423 δ_a geared from the aileron command, roll-rate
    // feedback −0.240 on it (Durham §12.2.4): spiral −0.428, roll −2.47, Dutch roll
    // −0.7 ± j2.56 (the precision check is in control_durham.rs; here the law file must
    // give the same closed loop as the ganged input of `--combine`).
    let m = closed("aircraft/m2-f2.toml", &["ari"]);
    let r = roots(&m[0]);
    let expect = [
        (-2.4778, 0.0),
        (-0.6996, -2.5643),
        (-0.6996, 2.5643),
        (-0.4267, 0.0),
    ];
    for (z, (re, im)) in r.iter().zip(expect) {
        assert!(
            (z.re - re).abs() < 5e-5 && (z.im - im).abs() < 5e-5,
            "{r:?}"
        );
    }
}

#[test]
fn m2f2_sideslip_to_rudder_roots_and_the_printed_gain() {
    // "A gain of 18.8 yielded a roll mode at −0.488, spiral mode of −0.254, and Dutch roll
    // roots at −0.859 ± 8.32 ... damping is 0.103." Those four roots are reproduced, each to
    // the printed digit, by one gain, |k| = 11.88 deg/deg (δ_r = −11.88 β in u = K y + r);
    // the printed 18.8 gives roll −0.622, spiral −0.143, Dutch roll −0.954 ± j10.23.
    let m = closed("aircraft/m2-f2.toml", &["sideslip_to_rudder"]);
    let r = roots(&m[0]);
    assert!(near(&r, -0.488, 0.0, 1e-3), "{r:?}");
    assert!(near(&r, -0.254, 0.0, 1e-3), "{r:?}");
    assert!(near(&r, -0.859, 8.32, 5e-3), "{r:?}");
    let dr = r.iter().find(|z| z.im > 1.0).unwrap();
    assert!((-dr.re / dr.norm() - 0.103).abs() < 5e-4, "{dr}");
    let m2 = aircraft::load(&repo_path("aircraft/m2-f2.toml")).unwrap();
    let prepared = flight_condition::prepare_models(&m2, &Default::default()).unwrap();
    let ctx = transfer::output_context(&m2, m2.units, None, None);
    let printed = control::Law {
        feedback: control::parse_feedback("rudder = -18.8*beta").unwrap(),
        ..Default::default()
    };
    let at_printed = roots(&control::close_loops(&prepared.models, &printed, &ctx).unwrap()[0]);
    assert!(near(&at_printed, -0.954, 10.23, 5e-3), "{at_printed:?}");
    assert!(!near(&at_printed, -0.488, 0.0, 0.05), "{at_printed:?}");
}

#[test]
fn roll_damper_time_constant_and_time_to_bank() {
    // §12.2.1 on the roll-mode approximation I_xx ṗ = L_p p + L_δa δ_a (eq. 12.19) of the
    // A-4: τ_r = 0.55 s printed ("its roll-mode time constant is 0.55 s"). With δ_a = k_p p + r
    // (eq. 12.26) the closed loop has τ_aug = −1/(a + b k_p) and p_ss,aug = b/(a + b k_p)
    // (eqs. 12.23–12.28), and the bank angle after t_spec (eq. 12.27/12.29) is smaller for
    // every damping gain: feedback buys a faster response by giving up roll rate.
    let m = closed("aircraft/a4-skyhawk.toml", &[]);
    let lat = &m[1];
    let (p, ail) = (
        lat.states.iter().position(|s| s.name == "p").unwrap(),
        lat.inputs.iter().position(|s| s.name == "aileron").unwrap(),
    );
    let (a, b) = (lat.a[(p, p)], lat.b[(p, ail)]);
    let tau_r = -1.0 / a;
    assert!((tau_r - 0.55).abs() < 0.05, "τ_r {tau_r}");
    let k_p = -0.1; // [control_law.roll_damper]
    let sp = phugoid::state_space::StateSpace {
        name: "roll".into(),
        states: vec![lat.states[p].clone()],
        inputs: vec![lat.inputs[ail].clone()],
        a: nalgebra::DMatrix::from_element(1, 1, a),
        b: nalgebra::DMatrix::from_element(1, 1, b),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let all = laws_in_file(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let law = &all.iter().find(|l| l.name == "roll_damper").unwrap().law;
    assert_eq!(law.feedback[0].gain, k_p);
    let a4 = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let ctx = transfer::output_context(&a4, a4.units, None, None);
    let cl = control::close_loop(&sp, law, &ctx).unwrap();
    let tau_aug = -1.0 / cl.a[(0, 0)];
    assert!((tau_aug - (-1.0 / (a + b * k_p))).abs() < 1e-12);
    assert!(tau_aug < tau_r);
    let p_ss = |a: f64| -b / a; // unit step: x_ss = −b/a (eq. 12.22)
    let (pss, pss_aug) = (p_ss(a), p_ss(cl.a[(0, 0)]));
    assert!((pss_aug - b / -(a + b * k_p)).abs() < 1e-12 && pss_aug.abs() < pss.abs());
    let bank = |pss: f64, tau: f64, t: f64| pss * tau * (t / tau - 1.0 + (-t / tau).exp());
    for t in [0.5, 1.0, 1.7, 3.0] {
        assert!(bank(pss_aug, tau_aug, t).abs() < bank(pss, tau_r, t).abs());
    }
    // The whole-airframe law damps the A-4's roll mode too.
    let full = closed("aircraft/a4-skyhawk.toml", &["roll_damper"]);
    let roll = |ss: &StateSpace| {
        roots(ss)
            .into_iter()
            .filter(|z| z.im == 0.0)
            .map(|z| z.re)
            .fold(f64::INFINITY, f64::min)
    };
    assert!(
        roll(&full[1]) < roll(&lat.clone()) - 0.5,
        "{}",
        roll(&full[1])
    );
}

#[test]
fn a_pade_delay_in_the_loop_converges_to_the_true_delay() {
    // ẋ = −x + u, u = k x(t − T) + r: the characteristic equation s + 1 − k e^(−sT) = 0 is
    // transcendental; for k = −2, T = 0.1 s its real root (Newton, below) is near −3.98.
    // The closed loop with `delay(T, N)` in the path has a root converging to it as the
    // Padé order N grows (error O((sT)^(2N+1))).
    let (k, t) = (-2.0, 0.1);
    let mut s = -4.0f64;
    for _ in 0..50 {
        let f = s + 1.0 - k * (-s * t).exp();
        let df = 1.0 + k * t * (-s * t).exp();
        s -= f / df;
    }
    assert!((s + 1.0 - k * (-s * t).exp()).abs() < 1e-14);
    let plant = StateSpace {
        name: "plant".into(),
        states: vec![phugoid::state_space::Signal::new("x", "1")],
        inputs: vec![phugoid::state_space::Signal::new("u", "1")],
        a: nalgebra::DMatrix::from_element(1, 1, -1.0),
        b: nalgebra::DMatrix::from_element(1, 1, 1.0),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let a4 = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let ctx = transfer::output_context(&a4, a4.units, None, None);
    let mut errors = Vec::new();
    for order in [1, 2, 3, 5] {
        let law = control::Law {
            feedback: control::parse_feedback(&format!("u = {k}*x*delay({t}s, {order})")).unwrap(),
            ..Default::default()
        };
        let cl = control::close_loop(&plant, &law, &ctx).unwrap();
        assert_eq!(cl.n_states(), 1 + order);
        let err = roots(&cl)
            .iter()
            .map(|z| (z - Complex::new(s, 0.0)).norm())
            .fold(f64::INFINITY, f64::min);
        errors.push(err);
    }
    assert!(errors.windows(2).all(|w| w[1] < w[0] / 10.0), "{errors:?}");
    assert!(errors[3] < 1e-9, "{errors:?}");
}

#[test]
fn law_files_and_their_mistakes() {
    let dir = std::env::temp_dir().join(format!("phugoid-laws-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("laws.toml");
    std::fs::write(
        &file,
        "[control_law.damper]\nconvention = \"u = -K y + r\"\nfeedback = [\"elevator = -0.222*q\"]\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    // A law file in the negative convention gives the same closed loop as the aircraft's law.
    let inline = run(&["modes", "aircraft/a4-skyhawk.toml", "--law", "pitch_damper"]);
    for spec in [f.to_string(), format!("{f}#damper")] {
        let (code, out, err) = run(&["modes", "aircraft/a4-skyhawk.toml", "--law", &spec]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(out, inline.1);
        assert!(err.contains("written u = -K y + r: gains negated"), "{err}");
    }
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[control_law.damper]\nfeedback = [\"elevator = 0.222*q\"]\n[control_law.damper.actuator.elevator]\ntime_constant = 0.05\nmin = \"10deg\"\nmax = \"-10deg\"\n",
    )
    .unwrap();
    let b = bad.to_str().unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["--law".into(), "pitch_dampr".into()],
            "did you mean `pitch_damper`?",
        ),
        (vec!["--law".into(), b.into()], "bad.toml:5:7"),
        (vec!["--law".into(), format!("{f}#nope")], "laws: damper"),
        (
            vec!["--law".into(), "ari".into()],
            "has no control law `ari`",
        ),
    ];
    for (args, needle) in cases {
        let mut a = vec!["modes", "aircraft/a4-skyhawk.toml"];
        a.extend(args.iter().map(String::as_str));
        let (code, _, err) = run(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(needle), "{a:?}: {err}");
    }
    // A law naming an input the model lacks: the law's name is in the message.
    let wrong = dir.join("wrong.toml");
    std::fs::write(&wrong, "[control_law.x]\nfeedback = [\"elevon = 0.1*q\"]\n").unwrap();
    let (code, _, err) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--law",
        wrong.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("law `x`") && err.contains("elevon"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn closed_loop_step_with_actuator_limits_reports_each_saturation() {
    // The pitch damper with a 0.05 s elevator actuator limited to ±2° and 20°/s: a −5°
    // reference step ramps the elevator at the rate limit (20°/s) for 0.1 s and then holds
    // it at −2°; both limits are reported with their times, on stderr and in the JSON.
    let dir = std::env::temp_dir().join(format!("phugoid-sat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let law = dir.join("lim.toml");
    std::fs::write(
        &law,
        "[control_law.damper]\nfeedback = [\"elevator = 0.222*q\"]\n\
         [control_law.damper.actuator.elevator]\ntime_constant = \"0.05s\"\n\
         min = \"-2deg\"\nmax = \"2deg\"\nrate_limit = \"20deg/s\"\n",
    )
    .unwrap();
    let args = |format: &'static str| {
        vec![
            "transfer".to_string(),
            "aircraft/a4-skyhawk.toml".into(),
            "--law".into(),
            law.to_str().unwrap().into(),
            "--response".into(),
            "step".into(),
            "--input".into(),
            "elevator".into(),
            "--output".into(),
            "elevator_actuator".into(),
            "--amplitude".into(),
            "-5deg".into(),
            "--duration".into(),
            "1s".into(),
            "--dt".into(),
            "0.01s".into(),
            "--format".into(),
            format.into(),
        ]
    };
    let a = args("csv");
    let (code, out, err) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("elevator_actuator reaches its rate limit"),
        "{err}"
    );
    assert!(
        err.contains("elevator_actuator reaches its minimum position (-2.000000 deg)"),
        "{err}"
    );
    // The limits in the degrees they were given in, not in radians.
    assert!(err.contains("its rate limit (20.000000 deg/s)"), "{err}");
    assert!(
        err.contains("elevator actuator 1/(0.05 s + 1), position -2..2 deg, rate ±20 deg/s"),
        "{err}"
    );
    let value = |t: &str| -> f64 {
        out.lines()
            .find(|l| l.starts_with(&format!("{t},")))
            .unwrap()
            .rsplit(',')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    // On the rate limit: −20°/s × t.
    assert!((value("0.05") + 1.0f64.to_radians()).abs() < 1e-9, "{out}");
    // At the stop.
    assert_eq!(value("0.5"), -2.0f64.to_radians());
    let a = args("json");
    let (_, out, _) = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let ev = doc["models"][0]["saturation_events"].as_array().unwrap();
    assert_eq!(ev[0]["limit"], "rate");
    assert_eq!(ev[1]["limit"], "rate");
    assert_eq!(ev[1]["entered"], false);
    assert_eq!(ev[2]["limit"], "position_min");
    let t_stop = ev[2]["time"].as_f64().unwrap();
    assert!((t_stop - 0.1).abs() < 2e-3, "{t_stop}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `--actuator` sits at the surface, inside every loop: `--law pitch_damper --actuator
/// elevator=0.05s` is the inline damper with the same actuator, whose roots numpy gives for
/// [A B_δe; 0.222/τ·C_q −1/τ] built from the printed linearization (`linearize --format
/// json`; tests/crosscheck could rebuild it in five lines). It used to be closed after the
/// damper, filtering the pilot's reference only: the short period stayed the damper's and the
/// actuator root sat alone at −20.
#[test]
fn an_actuator_flag_is_inside_the_laws_it_is_given_with() {
    let with_law = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--law",
        "pitch_damper",
        "--actuator",
        "elevator=0.05s",
        "--format",
        "csv",
    ]);
    let inline = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--feedback",
        "elevator=0.222*q",
        "--actuator",
        "elevator=0.05s",
        "--format",
        "csv",
    ]);
    assert_eq!(with_law.0, 0, "{}", with_law.2);
    // The same closed loop, built in two steps: equal to the last bits or nearly.
    let cells = |text: &str| -> Vec<String> {
        text.lines()
            .flat_map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>())
            .collect()
    };
    let (a, b) = (cells(&with_law.1), cells(&inline.1));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(x), Ok(y)) => assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} {y}"),
            _ => assert_eq!(x, y),
        }
    }
    assert!(
        with_law.2.contains("note: --actuator: ") && with_law.2.contains("elevator actuator"),
        "{}",
        with_law.2
    );
    let root = |name: &str| -> (f64, f64) {
        let row = with_law.1.lines().find(|l| l.contains(name)).unwrap();
        let cells: Vec<&str> = row.split(',').collect();
        (cells[3].parse().unwrap(), cells[4].parse().unwrap())
    };
    let (s, _) = root("elevator_actuator");
    assert!((s + 16.301607595868614).abs() < 1e-9, "{s}");
    let (s, w) = root("short period");
    assert!((s + 3.018988726592143).abs() < 1e-9, "{s}");
    assert!((w - 2.623011832288212).abs() < 1e-9, "{w}");

    // A later law's own actuator on an input an earlier law feeds would act on the earlier
    // law's reference: refused, in the linear commands as in `simulate`.
    let dir = std::env::temp_dir().join(format!("phugoid-outer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("outer.toml");
    std::fs::write(
        &file,
        "[control_law.outer]\nfeedback = [\"elevator = 0.01*theta\"]\n\
         [control_law.outer.actuator.elevator]\ntime_constant = 0.05\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    for command in ["modes", "transfer"] {
        let (code, out, err) = run(&[
            command,
            "aircraft/a4-skyhawk.toml",
            "--law",
            "pitch_damper",
            "--law",
            f,
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty());
        assert!(
            err.contains("law `outer`") && err.contains("puts an actuator on `elevator`"),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--law ari --actuator aileron=0.05s` on the M2-F2: the actuator is closed first and the
/// law's interconnect gears the aileron command before it, so the closed loop is that of one
/// law holding the ARI paths and the actuator (commands geared, then actuated).
#[test]
fn an_actuator_flag_under_an_interconnect_law_is_the_single_law() {
    let dir = std::env::temp_dir().join(format!("phugoid-ari-act-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("ari.toml");
    std::fs::write(
        &file,
        "[control_law.ari_actuated]\nfeedback = [\"aileron = -0.240*p\"]\n\
         interconnect = [\"rudder = -0.423*aileron\"]\n\
         [control_law.ari_actuated.actuator.aileron]\ntime_constant = 0.05\n",
    )
    .unwrap();
    let csv = |args: &[&str]| {
        let mut all = vec!["modes", "aircraft/m2-f2.toml", "--format", "csv"];
        all.extend_from_slice(args);
        let (code, out, err) = run(&all);
        assert_eq!(code, 0, "{err}");
        out
    };
    let one = csv(&["--law", file.to_str().unwrap()]);
    let two = csv(&["--law", "ari", "--actuator", "aileron=0.05s"]);
    let numbers = |text: &str| -> Vec<f64> {
        text.lines()
            .skip(1)
            .flat_map(|l| {
                l.split(',')
                    .filter_map(|c| c.parse::<f64>().ok())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let (a, b) = (numbers(&one), numbers(&two));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 20);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{x} {y}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
