//! Low-order equivalent systems (issue #21): the bare airframe is its own equivalent
//! system, a short period behind a lag and a delay gives back the delay, the A-4 with its
//! pitch damper against an independent scipy fit, and the bad inputs.

use nalgebra::Complex;
use phugoid::control::{self, Actuator, Filter, Law};
use phugoid::error::{Classify, ErrorKind};
use phugoid::flight_condition::{ModelOptions, prepare_models};
use phugoid::modes::{self, ModeKind, Root};
use phugoid::quality::equivalent::{self, LoesError, Options, setup};
use phugoid::state_space::StateSpace;
use phugoid::transfer::{self, OutputContext, TransferFunction, poly};
use phugoid::units::UnitSystem;

use crate::common::repo_path;

/// The A-4's longitudinal model in SI and its output context.
fn a4() -> (StateSpace, OutputContext) {
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let si = ModelOptions {
        units: Some(UnitSystem::Si),
        ..ModelOptions::default()
    };
    let prepared = prepare_models(&a4, &si).unwrap();
    let ctx = transfer::output_context(&a4, UnitSystem::Si, prepared.airspeed_m_s, None);
    (prepared.models[0].clone(), ctx)
}

/// The A-4 with Durham's pitch damper (k_q = 0.222, §12.2.2) and a 20 rad/s actuator.
fn a4_damped() -> (StateSpace, OutputContext) {
    let (ss, ctx) = a4();
    let law = Law {
        feedback: control::parse_feedback("elevator = 0.222*q").unwrap(),
        actuators: vec![Actuator {
            input: "elevator".into(),
            time_constant: 0.05,
            limits: Default::default(),
        }],
        interconnects: Vec::new(),
    };
    let closed = control::close_loops(&[ss], &law, &ctx).unwrap();
    (closed[0].clone(), ctx)
}

fn short_period(ss: &StateSpace) -> (f64, f64) {
    let a = modes::analyze(ss).unwrap();
    let m = a
        .modes
        .iter()
        .find(|m| m.kind == ModeKind::ShortPeriod)
        .unwrap();
    (m.metrics.wn.unwrap(), m.metrics.zeta.unwrap())
}

#[test]
fn the_bare_airframe_is_its_own_equivalent_system() {
    let (ss, ctx) = a4();
    let opts = Options::default();
    let t = equivalent::pitch_targets(&ss, "elevator", &ctx, false, &opts).unwrap();
    let fit = equivalent::fit_pitch(&t, &opts).unwrap();
    let (wn, zeta) = short_period(&ss);
    let p = &fit.parameters;
    assert!((p.wn_sp - wn).abs() <= 1e-6 * wn, "{} vs {wn}", p.wn_sp);
    assert!((p.zeta_sp - zeta).abs() <= 1e-6, "{} vs {zeta}", p.zeta_sp);
    assert!(p.tau_theta_s.abs() <= 1e-6, "{}", p.tau_theta_s);
    assert!(fit.mismatch <= 1e-9, "{}", fit.mismatch);
    // 1/T_θ2 is the zero of q/δ_e that is not at the origin or 1/T_θ1 (s + 0.8109).
    let (q, _, _) = setup::pitch_functions(&ss, "elevator", &ctx, false).unwrap();
    let z = q.zeros.iter().map(|z| -z.re).fold(0.0, f64::max);
    assert!(
        (p.one_over_t_theta2 - z).abs() <= 1e-6 * z,
        "{} vs {z}",
        p.one_over_t_theta2
    );
    assert!(fit.stop.converged());
}

/// q/δ of `f` in series with a first-order lag 1/(T s + 1) and an order-`n` Padé delay.
fn with_lag_and_delay(f: &TransferFunction, lag: f64, delay: f64, n: usize) -> TransferFunction {
    let pade = Filter::delay(delay, n);
    let mut g = f.clone();
    let roots = |p: &[f64]| -> Vec<Root> {
        poly::roots(p)
            .unwrap()
            .into_iter()
            .map(Root::from)
            .collect()
    };
    g.zeros.extend(roots(&pade.num));
    g.poles.extend(roots(&pade.den));
    g.poles.push(Root::from(Complex::new(-1.0 / lag, 0.0)));
    g.gain *= pade.num[0] / pade.den[0] / lag;
    g
}

#[test]
fn a_lag_and_a_delay_come_back_as_the_equivalent_delay() {
    let (ss, ctx) = a4();
    let (q, _, phugoid) = setup::pitch_functions(&ss, "elevator", &ctx, false).unwrap();
    let (wn, zeta) = short_period(&ss);
    let lag = 0.02;
    let opts = Options::default();
    let mut first: Option<equivalent::PitchParameters> = None;
    for delay in [0.02, 0.05, 0.1] {
        let g = with_lag_and_delay(&q, lag, delay, 4);
        let t = setup::targets(&g, None, &phugoid, &opts).unwrap();
        let fit = equivalent::fit_pitch(&t, &opts).unwrap();
        let p = fit.parameters.clone();
        eprintln!("delay {delay}: {} M = {:.3e}", p.describe(), fit.mismatch);
        // Hand calculation: the lag 1/(Ts + 1) is a delay T to relative order (ωT)² (its
        // phase −atan(ωT) = −ωT(1 − (ωT)²/3 …), its gain −10 log₁₀(1 + (ωT)²) dB), so the
        // equivalent delay is delay + T within 2 T (ω_max T)² = 1.6e-3 s over 0.1–10 rad/s,
        // and ω_sp, ζ_sp move by less than (ω_max T)²/2 = 2 %.
        let tol_tau = 2.0 * lag * (10.0 * lag).powi(2);
        assert!(
            (p.tau_theta_s - (delay + lag)).abs() <= tol_tau,
            "{delay}: {}",
            p.tau_theta_s
        );
        assert!((p.wn_sp - wn).abs() <= 0.02 * wn, "{delay}: {}", p.wn_sp);
        assert!(
            (p.zeta_sp - zeta).abs() <= 0.02 * zeta,
            "{delay}: {}",
            p.zeta_sp
        );
        // A pure delay changes the phase only, by exactly ωd: the fit moves τ by d and
        // nothing else (to the phase error of the order-4 Padé, below 1e-9 rad at ωd = 1).
        if let Some(f) = &first {
            let shift = p.tau_theta_s - f.tau_theta_s - (delay - 0.02);
            assert!(shift.abs() <= 1e-7, "{delay}: delay shift off by {shift:e}");
            assert!((p.wn_sp - f.wn_sp).abs() <= 1e-7 * wn, "{delay}");
            assert!((p.zeta_sp - f.zeta_sp).abs() <= 1e-7, "{delay}");
            assert!((p.k_theta / f.k_theta - 1.0).abs() <= 1e-7, "{delay}");
        } else {
            first = Some(p);
        }
    }
}

/// tests/crosscheck/loes.py: the same cost minimized by scipy.optimize.least_squares (trf,
/// tolerances 1e-15) on the closed loop built there with numpy; printed to 10 significant
/// digits, compared to 1e-4 relative (the acceptance of issue #21).
#[test]
fn the_damped_a4_agrees_with_scipy() {
    let (ss, ctx) = a4_damped();
    let opts = Options::default();
    let t = equivalent::pitch_targets(&ss, "elevator", &ctx, true, &opts).unwrap();
    let fit = equivalent::fit_pitch(&t, &opts).unwrap();
    let p = &fit.parameters;
    let scipy = [
        ("wn_sp", p.wn_sp, 4.256260159),
        ("zeta_sp", p.zeta_sp, 0.7436234592),
        ("k_theta", p.k_theta, -15.97676011),
        ("one_over_t_theta2", p.one_over_t_theta2, 0.9192336706),
        ("tau_theta_s", p.tau_theta_s, 0.06309711874),
        ("k_n", p.k_n.unwrap(), -207.3450166),
        ("tau_n_s", p.tau_n_s.unwrap(), 0.07514641414),
        ("mismatch_q", fit.mismatch_q, 5.813285987),
        ("mismatch_nz", fit.mismatch_nz.unwrap(), 10.19400272),
        ("mismatch", fit.mismatch, 16.00728871),
    ];
    for (name, ours, theirs) in scipy {
        let rel = (ours - theirs).abs() / theirs.abs();
        assert!(
            rel <= 1e-4,
            "{name}: ours {ours}, scipy {theirs} (relative {rel:.1e})"
        );
    }
    assert!(fit.stop.converged());
    // M = 16 > 10: the n_z/δ of the A-4 keeps the lift of the elevator (zeros at −11.3 and
    // +10.1), which K_n/(s² + …) cannot follow: the fit says so.
    assert!(
        fit.warnings.iter().any(|w| w.contains("above 10")),
        "{:?}",
        fit.warnings
    );
}

/// The overlay draws the fit with the gain signs the fit chose: each fitted point's gain and
/// phase differ from the high-order response's by that point's residual, which for this fit
/// (M = 5.8 and 10.2) is a few dB and degrees — it drew q/δe's fit 180° away (K_θ < 0) with
/// jumps at ±180° before the fix (found by looking at the figure, 2026-12-16).
#[test]
fn the_overlay_uses_the_fitted_gain_signs() {
    let (ss, ctx) = a4_damped();
    let opts = Options::default();
    let t = equivalent::pitch_targets(&ss, "elevator", &ctx, true, &opts).unwrap();
    let fit = equivalent::fit_pitch(&t, &opts).unwrap();
    assert!(fit.parameters.k_theta < 0.0);
    let curves = equivalent::overlay(&t, &fit);
    assert_eq!(curves.len(), 2);
    // Mean square of the differences is the mismatch (20/n Σ[ΔG² + k ΔΦ²]) per response.
    for (c, m) in curves
        .iter()
        .zip([fit.mismatch_q, fit.mismatch_nz.unwrap()])
    {
        let n = c[0].len() as f64;
        let cost: f64 = (0..c[0].len())
            .map(|i| {
                let (dg, dp) = (c[0][i] - c[2][i], c[1][i] - c[3][i]);
                dg * dg + fit.phase_weight * dp * dp
            })
            .sum::<f64>()
            * 20.0
            / n;
        assert!((cost - m).abs() <= 1e-9 * m, "{cost} against {m}");
        let worst = (0..c[1].len())
            .map(|i| (c[1][i] - c[3][i]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 30.0,
            "the fitted phase is {worst} deg from the high order's"
        );
    }
}

#[test]
fn an_input_that_does_not_reach_q_is_named() {
    let (mut ss, ctx) = a4();
    ss.b.column_mut(0).fill(0.0); // throttle moves nothing
    let opts = Options::default();
    let e = equivalent::pitch_targets(&ss, "throttle", &ctx, false, &opts).unwrap_err();
    assert!(matches!(e, LoesError::NoPath { .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "no path from throttle to q: throttle moves no state"
    );
    assert_eq!(e.kind(), ErrorKind::Input);
}

#[test]
fn a_band_without_the_short_period_is_refused() {
    let (ss, ctx) = a4();
    let opts = Options {
        freq_min: 50.0,
        freq_max: 100.0,
        ..Options::default()
    };
    let e = equivalent::pitch_targets(&ss, "elevator", &ctx, false, &opts).unwrap_err();
    assert!(matches!(e, LoesError::Band(_)), "{e}");
    assert_eq!(e.kind(), ErrorKind::Input);
    assert!(
        e.to_string().contains("holds no short-period dynamics"),
        "{e}"
    );
}

#[test]
fn a_fit_that_hits_its_cap_reports_the_best_point() {
    let (ss, ctx) = a4_damped();
    let opts = Options {
        max_iterations: 1,
        ..Options::default()
    };
    let t = equivalent::pitch_targets(&ss, "elevator", &ctx, true, &opts).unwrap();
    let e = equivalent::fit_pitch(&t, &opts).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Analysis);
    let LoesError::NotConverged { fit } = &e else {
        panic!("{e}")
    };
    assert!(fit.mismatch.is_finite());
    assert!(e.to_string().contains("best point wn_sp = "), "{e}");
}

/// The command line: the CSV of `equivalent-system` is the library's fit, and the errors
/// exit with their kinds (2 input, 1 analysis).
#[test]
fn the_equivalent_system_command() {
    use crate::common::run;
    let damped = [
        "--feedback",
        "elevator=0.222*q",
        "--actuator",
        "elevator=0.05s",
    ];
    let mut args = vec!["equivalent-system", "aircraft/a4-skyhawk.toml"];
    args.extend(damped);
    args.extend(["--fit", "q,nz", "--format", "csv"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: mismatch 16.007"), "{err}");
    let value = |q: &str| -> f64 {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{q},")))
            .unwrap();
        line.split(',').nth(2).unwrap().parse().unwrap()
    };
    assert_eq!(
        out.lines().next().unwrap(),
        "quantity,unit,value,fixed,mismatch_rise_plus_10pct,mismatch_rise_minus_10pct"
    );
    // The numbers of the_damped_a4_agrees_with_scipy (scipy to 1e-4 relative).
    for (q, scipy) in [
        ("wn_sp", 4.256260159),
        ("tau_theta_s", 0.06309711874),
        ("mismatch", 16.00728871),
    ] {
        assert!((value(q) / scipy - 1.0).abs() <= 1e-4, "{q}: {}", value(q));
    }
    // A band without the short period: input error, exit 2.
    let (code, _, err) = run(&[
        "equivalent-system",
        "aircraft/a4-skyhawk.toml",
        "--freq-min",
        "50",
        "--freq-max",
        "100",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("holds no short-period dynamics of q/elevator"),
        "{err}"
    );
    // The iteration cap: exit 1 with the best point and its mismatch.
    let mut args = vec![
        "equivalent-system",
        "aircraft/a4-skyhawk.toml",
        "--max-iterations",
        "1",
    ];
    args.extend(damped);
    let (code, out, err) = run(&args);
    assert_eq!((code, out.as_str()), (1, ""));
    assert!(
        err.contains("did not converge in 1 iterations: best point wn_sp = "),
        "{err}"
    );
    assert!(err.contains("with mismatch "), "{err}");
    // 1/T_θ2 held at the airframe's q/δe zero, 0.8109 1/s.
    let mut args = vec![
        "equivalent-system",
        "aircraft/a4-skyhawk.toml",
        "--fix-t-theta2",
    ];
    args.extend(damped);
    args.extend(["--format", "csv"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let row = out
        .lines()
        .find(|l| l.starts_with("one_over_t_theta2,"))
        .unwrap();
    let cells: Vec<&str> = row.split(',').collect();
    assert_eq!(cells[3], "yes");
    assert!(
        (cells[2].parse::<f64>().unwrap() - 0.8109287822).abs() <= 1e-9,
        "{row}"
    );
    assert_eq!(cells[4], "", "a held parameter has no sensitivity");
    // An input that is not there.
    let (code, _, err) = run(&[
        "equivalent-system",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "aileron",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("no model has a pitch rate state q and the input \"aileron\""),
        "{err}"
    );
}

/// `flying-qualities` of the augmented A-4 grades the fitted short period and the
/// equivalent delay (3.5.3), not the eigenvalues.
#[test]
fn flying_qualities_of_the_augmented_aircraft_use_the_equivalent_system() {
    use crate::common::run;
    let (code, out, err) = run(&[
        "flying-qualities",
        "aircraft/a4-skyhawk.toml",
        "--class",
        "IV",
        "--phase",
        "GA",
        "--feedback",
        "elevator=0.222*q",
        "--actuator",
        "elevator=0.05s",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let (ss, ctx) = a4_damped();
    let opts = Options::default();
    let t = equivalent::pitch_targets(&ss, "elevator", &ctx, false, &opts).unwrap();
    let fit = equivalent::fit_pitch(&t, &opts).unwrap();
    let row = |q: &str| -> Vec<String> {
        let line = out
            .lines()
            .find(|l| l.split(',').nth(1) == Some(q))
            .unwrap();
        line.split(',').map(str::to_string).collect()
    };
    let measured = |q: &str| row(q)[3].parse::<f64>().unwrap();
    assert!((measured("zeta_sp") - fit.parameters.zeta_sp).abs() <= 1e-12);
    assert!((measured("wn_sp") - fit.parameters.wn_sp).abs() <= 1e-12);
    assert!((measured("tau_e") - fit.parameters.tau_theta_s).abs() <= 1e-12);
    // 0.046 s ≤ 0.10 s: Level 1 of Table XV.
    assert_eq!(row("tau_e")[8], "1");
    // The eigenvalues of the closed loop say ζ = 0.755; the fit 0.715.
    let (_, zeta) = short_period(&ss);
    assert!((zeta - 0.7549).abs() <= 5e-5, "{zeta}");
}

/// A law on the lateral model alone (a yaw damper) leaves the pitch response bare: no
/// equivalent system is fitted, and the 3.5.3 delay row is not applicable (it was graded
/// with the τ ≈ 3e-17 s of a fit to the bare airframe).
#[test]
fn a_yaw_damper_alone_calls_for_no_pitch_equivalent_system() {
    use crate::common::run;
    let fq = |extra: &[&str]| {
        let mut args = vec![
            "flying-qualities",
            "aircraft/a4-skyhawk.toml",
            "--class",
            "IV",
            "--phase",
            "GA",
            "--format",
            "csv",
        ];
        args.extend_from_slice(extra);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        out
    };
    let rows = |out: &str, q: &str| -> String {
        out.lines()
            .find(|l| l.split(',').nth(1) == Some(q))
            .unwrap()
            .to_string()
    };
    let tau_row = |out: &str| rows(out, "tau_e");
    let damped = fq(&["--feedback", "rudder=-0.5*r"]);
    assert!(
        tau_row(&damped).contains(",not applicable,"),
        "{}",
        tau_row(&damped)
    );
    let bare = fq(&[]);
    for q in ["wn_sp", "zeta_sp"] {
        assert_eq!(rows(&damped, q), rows(&bare, q));
    }
}

/// `--plot`: the high-order and fitted magnitude and phase of q and n_z, the band between.
#[test]
fn the_overlay_figure() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("loes.svg");
    let (code, _, err) = crate::common::run(&[
        "equivalent-system",
        "aircraft/a4-skyhawk.toml",
        "--feedback",
        "elevator=0.222*q",
        "--actuator",
        "elevator=0.05s",
        "--fit",
        "q,nz",
        "--plot",
        file.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&file).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG parses as XML");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == "text")
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    for needle in [
        "q/elevator: magnitude (mismatch 5.813)",
        "nz/elevator: magnitude (mismatch 10.194)",
        "q/elevator: phase",
        "high-order model",
        "mismatch (difference)",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(needle)),
            "{needle:?} not in {texts:#?}"
        );
    }
    // Two shaded bands per response (magnitude and phase).
    let polygons = doc
        .descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == "polygon")
        .count();
    assert!(polygons >= 4, "{polygons} polygons");
}
