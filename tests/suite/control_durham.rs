//! The augmented aircraft of Durham §12.2, in his convention u = K y + r (positive
//! feedback, Figure 12.3), each sign checked against the printed roots.

use phugoid::control::{self, Feedback, Law, parse_feedback};
use phugoid::modes;
use phugoid::state_space::StateSpace;
use phugoid::transfer::{self, Options, OutputContext};

use crate::common::{repo_path, run};

fn ctx() -> OutputContext {
    crate::common::imperial_ctx()
}

fn short_period() -> StateSpace {
    crate::common::a4_short_period()
}

fn law(text: &str) -> Law {
    Law {
        feedback: parse_feedback(text).unwrap(),
        actuators: vec![],
        interconnects: vec![],
    }
}

#[test]
fn pitch_damper_on_the_short_period_approximation() {
    // §12.2.2: k_q = 0.222 gives λ_SP = −2.59 ± j2.55, ζ_SP = 0.72 (sic), and the closed loop
    // q/δ_LS = (−12.85 s − 11.27)/(s² + 5.189 s + 13.22), q_ss = 0.852 δ_LS.
    // In u = K y + r these are the roots of K = +0.222 (δe = δ_LS + 0.222 q): with b =
    // M_δe/I_yy < 0 a positive gain damps. The printed law "δe = δ_LS − 0.222 q" has the
    // wrong sign: K = −0.222 gives s² − 0.516 s + 8.22, an unstable short period.
    let cl = control::close_loop(&short_period(), &law("elevator = 0.222*q"), &ctx()).unwrap();
    let m = modes::analyze(&cl).unwrap();
    let sp = &m.modes[0];
    assert!(
        (sp.eigenvalue.re + 2.59).abs() <= 5e-3,
        "{:?}",
        sp.eigenvalue
    );
    assert!((sp.eigenvalue.im.abs() - 2.55).abs() <= 5e-3);
    // ζ of the printed roots is 2.59/|−2.59 ± j2.55| = 0.713 (ours 0.7136); the printed
    // "ζ = 0.72" does not follow from them.
    assert!((sp.metrics.zeta.unwrap() - 0.7136).abs() <= 5e-4);
    let q = transfer::output(&cl, "q", &ctx()).unwrap();
    let set = transfer::transfer_functions(&cl, &[0], &[q], &Options::default()).unwrap();
    let f = &set.functions[0];
    // From the printed matrices d(s) = s² + 5.1897 s + 13.2255: the book truncates to
    // 5.189 and 13.22, so one unit of the last printed digit, not half.
    for (ours, (printed, unit)) in
        set.denominator
            .iter()
            .zip([(1.0, 0.0), (5.189, 1e-3), (13.22, 1e-2)])
    {
        assert!(
            (ours - printed).abs() <= unit + 1e-12,
            "{ours} vs {printed}"
        );
    }
    for (ours, (printed, half)) in f.numerator.iter().zip([(-12.85, 5e-3), (-11.27, 5e-3)]) {
        assert!((ours - printed).abs() <= half, "{ours} vs {printed}");
    }
    assert!(
        (f.dc_gain.unwrap() + 0.852).abs() <= 5e-4,
        "{:?}",
        f.dc_gain
    );
    // The printed sign: unstable.
    let wrong = control::close_loop(&short_period(), &law("elevator = -0.222*q"), &ctx()).unwrap();
    let w = modes::analyze(&wrong).unwrap();
    assert!(w.modes[0].eigenvalue.re > 0.0);
    let d = transfer::transfer_functions(
        &wrong,
        &[0],
        &transfer::state_outputs(&wrong),
        &Options::default(),
    )
    .unwrap()
    .denominator;
    assert!(
        (d[1] + 0.516).abs() < 5e-3 && (d[2] - 8.22).abs() < 5e-3,
        "{d:?}"
    );
}

#[test]
fn pitch_damper_on_the_full_a4_equals_a_plus_b_k_c() {
    // The assembled closed loop against A + b_δe k e_qᵀ formed by hand.
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let long = phugoid::flight_condition::prepare_models(&a4, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let cl = control::close_loop(&long, &law("elevator = 0.222*q"), &ctx()).unwrap();
    let e = long
        .inputs
        .iter()
        .position(|s| s.name == "elevator")
        .unwrap();
    let q = long.states.iter().position(|s| s.name == "q").unwrap();
    let mut by_hand = long.a.clone();
    for i in 0..long.n_states() {
        by_hand[(i, q)] += long.b[(i, e)] * 0.222;
    }
    assert!((&cl.a - &by_hand).norm() <= 1e-12 * by_hand.norm());
    assert_eq!(cl.b, long.b);
    // Ours on the full model (the book checks only the approximation): short period
    // −2.593 ± 2.513j, ζ = 0.718.
    let m = modes::analyze(&cl).unwrap();
    assert!((m.modes[0].metrics.zeta.unwrap() - 0.718).abs() < 5e-4);
}

#[test]
fn m2f2_roll_rate_to_the_aileron_rudder_interconnect() {
    // §12.2.4: δ_r = −0.423 δ_a ganged (δ_ARI), and roll-rate feedback k_ARI = 0.240 gives
    // spiral −0.428, roll −2.47, Dutch roll −0.7 ± j2.56.
    let m2 = phugoid::aircraft::load(&repo_path("aircraft/m2-f2.toml")).unwrap();
    let lat = phugoid::flight_condition::prepare_models(&m2, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let ari = transfer::with_combined_input(
        &lat,
        "ari",
        &[("aileron".to_string(), 1.0), ("rudder".to_string(), -0.423)],
    )
    .unwrap();
    let roots = |k: f64| {
        let l = Law {
            feedback: vec![Feedback {
                input: "ari".into(),
                output: "p".into(),
                gain: k,
                filter: None,
            }],
            actuators: vec![],
            interconnects: vec![],
        };
        let cl = control::close_loop(&ari, &l, &ctx()).unwrap();
        let mut r = phugoid::eigen::eigenvalues(&cl.a).unwrap();
        r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        r
    };
    // MATLAB's rlocus draws 1 + k G = 0 (negative feedback), so in u = K y + r the gain
    // is K = −0.240; K = +0.240 puts two roots in the right half-plane.
    assert!(roots(0.240).iter().any(|r| r.re > 0.0));
    // Ours at K = −0.240: roll −2.4778, Dutch roll −0.6996 ± j2.5643, spiral −0.4267. The
    // printed roll −2.47 and spiral −0.428 are within the spread that the gain's own
    // rounding (0.2395 to 0.2405) gives plus a unit of the printed digit (the book
    // truncates, as in §12.2.2); the Dutch roll to half a unit.
    let (lo, mid, hi) = (roots(-0.2395), roots(-0.240), roots(-0.2405));
    let printed = [(-2.47, 0.0), (-0.7, -2.56), (-0.7, 2.56), (-0.428, 0.0)];
    for k in 0..4 {
        let (re, im) = printed[k];
        let unit = if re == -0.7 { 0.05 } else { 0.01 };
        let low = lo[k].re.min(hi[k].re) - unit;
        let high = lo[k].re.max(hi[k].re) + unit;
        assert!(low <= re && re <= high, "{k}: {mid:?}");
        assert!((mid[k].im - im).abs() <= 5e-3, "{mid:?}");
    }
    assert!((mid[0].re + 2.4778).abs() < 5e-5 && (mid[3].re + 0.4267).abs() < 5e-5);
}

#[test]
fn cli_feedback_on_modes_and_bad_laws() {
    let (code, out, err) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--feedback",
        "elevator = 0.222*q",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "note: closed loop, u = K y + r (Durham's positive feedback): elevator += 0.222 q"
        ),
        "{err}"
    );
    let sp = out.lines().find(|l| l.contains("short period")).unwrap();
    assert!(sp.contains("-2.59"), "{sp}");
    for (args, msg) in [
        (vec!["--feedback", "elevon = 0.2*q"], "names input `elevon`"),
        (vec!["--feedback", "elevator = 0.2*qq"], "output `qq`"),
        (
            vec!["--feedback", "elevator 0.2*q"],
            "expected INPUT = GAIN*OUTPUT",
        ),
        (
            vec!["--actuator", "elevator=-1s"],
            "time constant -1 must be positive",
        ),
    ] {
        let mut a = vec!["modes", "aircraft/a4-skyhawk.toml"];
        a.extend(args);
        let (code, _, err) = run(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(msg), "{a:?}: {err}");
    }
}

#[test]
fn an_algebraic_loop_is_a_located_error() {
    // n_z has feedthrough from the elevator (its lift): δe = r + (1/D) n_z makes the loop
    // equations singular.
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let long = phugoid::flight_condition::prepare_models(&a4, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let c = transfer::output_context(&a4, a4.units, None, None);
    let nz = transfer::output(&long, "nz", &c).unwrap();
    let e = long
        .inputs
        .iter()
        .position(|s| s.name == "elevator")
        .unwrap();
    let l = Law {
        feedback: vec![Feedback {
            input: "elevator".into(),
            output: "nz".into(),
            gain: 1.0 / nz.d[e],
            filter: None,
        }],
        actuators: vec![],
        interconnects: vec![],
    };
    let err = control::close_loop(&long, &l, &c).unwrap_err();
    assert!(err.to_string().contains("algebraic loop"), "{err}");
    // With an actuator in the loop it closes.
    let mut with_act = l.clone();
    with_act.actuators.push(control::Actuator {
        input: "elevator".into(),
        time_constant: 0.05,
        limits: Default::default(),
    });
    let cl = control::close_loop(&long, &with_act, &c).unwrap();
    assert_eq!(cl.states.last().unwrap().name, "elevator_actuator");
}

#[test]
fn flying_qualities_of_the_augmented_a4() {
    // §12.2.2: the unaugmented ζ_SP = 0.357 sits 0.007 above the Level 1 floor 0.35 (Class
    // IV, Category A); with the pitch damper it is 0.718, well inside 0.35–1.30.
    let zeta = |extra: &[&str]| {
        let mut a = vec![
            "flying-qualities",
            "aircraft/a4-skyhawk.toml",
            "--class",
            "IV",
            "--phase",
            "GA",
            "--format",
            "csv",
        ];
        a.extend_from_slice(extra);
        let (code, out, err) = run(&a);
        assert_eq!(code, 0, "{err}");
        let row = out
            .lines()
            .find(|l| l.contains(",zeta_sp,"))
            .unwrap()
            .to_string();
        let cols: Vec<&str> = row.split(',').collect();
        (cols[3].parse::<f64>().unwrap(), cols[8].to_string())
    };
    let (open, level_open) = zeta(&[]);
    let (closed, level_closed) = zeta(&["--feedback", "elevator=0.222*q"]);
    assert!((open - 0.3571).abs() < 5e-4 && level_open == "1");
    assert!(
        (closed - 0.7180).abs() < 5e-4 && level_closed == "1",
        "{closed}"
    );
}
