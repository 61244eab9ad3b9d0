//! Lateral-directional low-order equivalent systems (issue #21): the bare A-4 is its own
//! equivalent system, an aileron actuator comes back as the equivalent roll delay, the A-4
//! with a washed-out yaw damper against an independent scipy fit, and the bad inputs.

use nalgebra::Complex;
use phugoid::control::{self, Actuator, Law};
use phugoid::error::{Classify, ErrorKind};
use phugoid::flight_condition::{ModelOptions, prepare_models};
use phugoid::modes::{self, ModeKind};
use phugoid::quality::equivalent::{self, LoesError, Options, lateral};
use phugoid::state_space::StateSpace;
use phugoid::transfer::{self, OutputContext};
use phugoid::units::UnitSystem;

use crate::common::repo_path;

/// The A-4's lateral model in SI and its output context.
fn a4() -> (StateSpace, OutputContext) {
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let si = ModelOptions {
        units: Some(UnitSystem::Si),
        ..ModelOptions::default()
    };
    let prepared = prepare_models(&a4, &si).unwrap();
    let ctx = transfer::output_context(&a4, UnitSystem::Si, prepared.airspeed_m_s, None);
    let lat = prepared
        .models
        .iter()
        .find(|m| m.name == "lateral")
        .unwrap();
    (lat.clone(), ctx)
}

fn closed(law: &str, actuator: Option<(&str, f64)>) -> StateSpace {
    let (ss, ctx) = a4();
    let law = Law {
        feedback: if law.is_empty() {
            Vec::new()
        } else {
            control::parse_feedback(law).unwrap()
        },
        actuators: actuator
            .map(|(input, t)| Actuator {
                input: input.into(),
                time_constant: t,
                limits: Default::default(),
            })
            .into_iter()
            .collect(),
        interconnects: Vec::new(),
    };
    control::close_loops(&[ss], &law, &ctx).unwrap()[0].clone()
}

/// The airframe's β/δ_r zeros (held in every fit).
fn airframe_beta_zeros() -> Vec<Complex<f64>> {
    let (ss, ctx) = a4();
    let (_, beta) = lateral::lateral_functions(&ss, "aileron", Some("rudder"), &ctx).unwrap();
    beta.unwrap().zeros.iter().map(|z| z.complex()).collect()
}

fn fit(ss: &StateSpace, opts: &Options) -> Result<equivalent::LateralFit, LoesError> {
    let (_, ctx) = a4();
    let (p, beta) = lateral::lateral_functions(ss, "aileron", Some("rudder"), &ctx)?;
    let t = lateral::lateral_targets(&p, beta.as_ref(), &airframe_beta_zeros(), opts)?;
    equivalent::fit_lateral(&t, opts)
}

/// (ω_d, ζ_d, roll root, spiral root) from the eigenvalues.
fn lateral_modes(ss: &StateSpace) -> (f64, f64, f64, f64) {
    let a = modes::analyze(ss).unwrap();
    let get = |k: ModeKind| a.modes.iter().find(|m| m.kind == k).unwrap();
    let dr = get(ModeKind::DutchRoll);
    (
        dr.metrics.wn.unwrap(),
        dr.metrics.zeta.unwrap(),
        get(ModeKind::Roll).eigenvalue.re,
        get(ModeKind::Spiral).eigenvalue.re,
    )
}

#[test]
fn the_bare_lateral_airframe_is_its_own_equivalent_system() {
    let (ss, _) = a4();
    let f = fit(&ss, &Options::default()).unwrap();
    let p = &f.parameters;
    eprintln!(
        "{} M = {:e} {:?} {}",
        p.describe(),
        f.mismatch,
        f.stop,
        f.iterations
    );
    let (wn, zeta, roll, spiral) = lateral_modes(&ss);
    assert!((p.wn_d - wn).abs() <= 1e-6 * wn, "{} vs {wn}", p.wn_d);
    assert!((p.zeta_d - zeta).abs() <= 1e-6, "{} vs {zeta}", p.zeta_d);
    assert!(
        (p.one_over_t_r.unwrap() + roll).abs() <= 1e-6 * roll.abs(),
        "{:?} vs {roll}",
        p.one_over_t_r
    );
    assert!(
        (p.one_over_t_s.unwrap() + spiral).abs() <= 1e-6 * spiral.abs(),
        "{:?} vs {spiral}",
        p.one_over_t_s
    );
    assert!(
        p.tau_p_s.abs() <= 1e-6 && p.tau_beta_s.unwrap().abs() <= 1e-6,
        "{p:?}"
    );
    assert!(f.mismatch <= 1e-9, "{}", f.mismatch);
    assert!(f.stop.converged());
}

/// A first-order aileron actuator 1/(T s + 1) in series with p/δ_a: hand calculation as
/// for the pitch axis, the lag is a delay T to relative order (ωT)² (phase −atan ωT, gain
/// −10 log₁₀(1 + (ωT)²) dB), so τ_p = T within 2T(ω_max T)² and the roots move by less than
/// (ω_max T)²/2 (relative) over 0.1–10 rad/s; β/δ_r does not see the actuator.
#[test]
fn an_aileron_actuator_comes_back_as_the_equivalent_roll_delay() {
    let (bare, _) = a4();
    let (wn, zeta, roll, spiral) = lateral_modes(&bare);
    for lag in [0.01, 0.02, 0.05] {
        let ss = closed("", Some(("aileron", lag)));
        let f = fit(&ss, &Options::default()).unwrap();
        let p = &f.parameters;
        eprintln!("lag {lag}: {} M = {:.4e}", p.describe(), f.mismatch);
        let x = (10.0 * lag).powi(2);
        assert!(
            (p.tau_p_s - lag).abs() <= 2.0 * lag * x,
            "{lag}: tau_p {}",
            p.tau_p_s
        );
        for (name, ours, eig) in [
            ("wn_d", p.wn_d, wn),
            ("zeta_d", p.zeta_d, zeta),
            ("roll", -p.one_over_t_r.unwrap(), roll),
            ("spiral", -p.one_over_t_s.unwrap(), spiral),
        ] {
            assert!(
                (ours / eig - 1.0).abs() <= x / 2.0,
                "{lag}: {name} {ours} vs {eig}"
            );
        }
        assert!(p.tau_beta_s.unwrap() <= 0.1 * p.tau_p_s, "{lag}: {p:?}");
        assert!(
            f.mismatch <= 1.0 && f.stop.converged(),
            "{lag}: {}",
            f.mismatch
        );
    }
}

/// The A-4 with the yaw damper rudder = −1·washout(1 s)·r (u = K y + r; K < 0 damps the
/// Dutch roll because N_δr > 0 in this file) against tests/crosscheck/loes_lateral.py:
/// scipy least_squares (trf, tolerances 1e-15) of the same cost on the loop closed there in
/// numpy, from the same starts; printed to 10 digits, compared to 1e-4 relative.
#[test]
fn the_yaw_damped_a4_agrees_with_scipy() {
    let ss = closed("rudder = -1*r*washout(1)", None);
    let f = fit(&ss, &Options::default()).unwrap();
    let p = &f.parameters;
    let b = &p.one_over_t_beta;
    assert_eq!(b.len(), 2, "the zero at 22.3 1/s beyond the band is held");
    let scipy = [
        ("wn_d", p.wn_d, 3.871194634),
        ("zeta_d", p.zeta_d, 0.2235424485),
        ("one_over_t_r", p.one_over_t_r.unwrap(), 0.1048656335),
        ("one_over_t_s", p.one_over_t_s.unwrap(), 0.04375316785),
        ("k_phi", p.k_phi, 18.00862339),
        ("wn_phi", p.wn_phi.unwrap(), 2.692998857),
        ("zeta_phi", p.zeta_phi.unwrap(), 1.012338121),
        ("tau_p_s", p.tau_p_s, 0.002571180616),
        ("k_beta", p.k_beta.unwrap(), 0.04784618045),
        ("tau_beta_s", p.tau_beta_s.unwrap(), 0.01037085838),
        ("one_over_t_beta1", b[0], 1.396836258),
        ("one_over_t_beta2", b[1], 0.2212402029),
        ("mismatch_p", f.mismatch_p, 0.4547342056),
        ("mismatch_beta", f.mismatch_beta.unwrap(), 1.649528901),
        ("mismatch", f.mismatch, 2.104263107),
    ];
    for (name, ours, theirs) in scipy {
        let rel = (ours - theirs).abs() / theirs.abs();
        assert!(
            rel <= 1e-4,
            "{name}: ours {ours}, scipy {theirs} ({rel:.1e})"
        );
    }
    // The equivalent roll mode is not the closed loop's −2.50 root: with the washout the
    // fitted φ numerator (ζ_φ ≈ 1, zeros near −2.1 and −3.4) takes it, and scipy from the
    // start at −2.50 lands on the same minimum (bounding ζ_φ ≤ 0.999 there moves 1/T_R only
    // to 0.107; see docs/validation.md and the step-response test below).
    let a = modes::analyze(&ss).unwrap();
    let roll = a.modes.iter().find(|m| m.kind == ModeKind::Roll).unwrap();
    assert!(
        (roll.eigenvalue.re + 2.501211).abs() <= 1e-6,
        "{:?}",
        roll.eigenvalue
    );
    assert!(p.one_over_t_r.unwrap() < 0.2);
    // … and the fit says so.
    assert!(
        f.warnings
            .iter()
            .any(|w| w.contains("zeta_phi = 1.0123 >= 1") && w.contains("1/T_R = 0.1049 is")),
        "{:?}",
        f.warnings
    );
}

/// Why the yaw-damped A-4's equivalent τ_R is 9.5 s and not the −2.50 root's 0.40 s: with the
/// 1 s washout the roll rate for a step of aileron does not settle after the roll mode but
/// creeps up for ten seconds more (the slow closed-loop roots −0.096 and −0.050 carry it).
/// `phugoid transfer --response step` against scipy (the loop closed in numpy as in
/// tests/crosscheck/loes_lateral.py, the step by the matrix exponential of the augmented
/// [A B; 0 0], 10 digits): p = 24.04929919 at 3 s and 43.68311197 at 12 s per rad of
/// aileron, where the airframe alone gives 13.51077221 and 12.17496569. (The fitted
/// equivalent system's own step, from its printed parameters in scipy, is 24.17 and 44.19:
/// within 1.2 %; the same numerator with 1/T_R = 2.50 gives 2.7 and 2.0.)
#[test]
fn the_yaw_damped_roll_rate_creeps_as_the_equivalent_roll_mode_says() {
    let step = |law: &[&str]| -> Vec<(f64, f64)> {
        let mut args = vec!["transfer", "aircraft/a4-skyhawk.toml"];
        args.extend_from_slice(law);
        args.extend_from_slice(&[
            "--input",
            "aileron",
            "--output",
            "p",
            "--response",
            "step",
            "--duration",
            "12s",
            "--dt",
            "0.5s",
            "--format",
            "csv",
        ]);
        let (code, out, err) = crate::common::run(&args);
        assert_eq!(code, 0, "{err}");
        out.lines()
            .skip(1)
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
                (v[0], v[2])
            })
            .collect()
    };
    let at = |rows: &[(f64, f64)], t: f64| rows.iter().find(|r| (r.0 - t).abs() < 1e-9).unwrap().1;
    let damped = step(&["--feedback", "rudder=-1*r*washout(1)"]);
    let bare = step(&[]);
    for (rows, t, scipy) in [
        (&damped, 3.0, 24.04929919),
        (&damped, 12.0, 43.68311197),
        (&bare, 3.0, 13.51077221),
        (&bare, 12.0, 12.17496569),
    ] {
        let ours = at(rows, t);
        assert!(
            (ours - scipy).abs() <= 1e-6 * scipy,
            "p at {t} s: ours {ours}, scipy {scipy}"
        );
    }
}

#[test]
fn an_aileron_that_does_not_reach_p_is_named() {
    let (mut ss, ctx) = a4();
    ss.b.column_mut(0).fill(0.0);
    let e = lateral::lateral_functions(&ss, "aileron", Some("rudder"), &ctx).unwrap_err();
    assert_eq!(
        e.to_string(),
        "no path from aileron to p: aileron moves no state"
    );
    assert_eq!(e.kind(), ErrorKind::Input);
}

#[test]
fn a_lateral_fit_that_hits_its_cap_reports_the_best_point() {
    let ss = closed("rudder = -1*r*washout(1)", None);
    let opts = Options {
        max_iterations: 1,
        ..Options::default()
    };
    let e = fit(&ss, &opts).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Analysis);
    assert!(matches!(e, LoesError::LateralNotConverged { .. }), "{e}");
    assert!(e.to_string().contains("best point wn_d = "), "{e}");
    assert!(e.to_string().contains("with mismatch "), "{e}");
}

/// The command line: `--fit p,beta` prints the library's fit; errors exit with their kinds.
#[test]
fn the_lateral_equivalent_system_command() {
    use crate::common::run;
    let base = [
        "equivalent-system",
        "aircraft/a4-skyhawk.toml",
        "--fit",
        "p,beta",
    ];
    let mut args = base.to_vec();
    args.extend(["--feedback", "rudder=-1*r*washout(1)", "--format", "csv"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let value = |q: &str| -> f64 {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{q},")))
            .unwrap();
        line.split(',').nth(2).unwrap().parse().unwrap()
    };
    for (q, scipy) in [
        ("wn_d", 3.871194634),
        ("tau_p_s", 0.002571180616),
        ("mismatch", 2.104263107),
    ] {
        assert!((value(q) / scipy - 1.0).abs() <= 1e-4, "{q}: {}", value(q));
    }
    let mut args = base.to_vec();
    args.extend([
        "--feedback",
        "rudder=-1*r*washout(1)",
        "--max-iterations",
        "1",
    ]);
    let (code, out, err) = run(&args);
    assert_eq!((code, out.as_str()), (1, ""));
    assert!(
        err.contains("lateral equivalent-system fit did not converge in 1 iterations"),
        "{err}"
    );
    let mut args = base.to_vec();
    args.extend(["--aileron-input", "elevator"]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 2);
    assert!(
        err.contains("no model has a roll rate state p and the input \"elevator\""),
        "{err}"
    );
    let mut args = base.to_vec();
    args.extend(["--freq-min", "20", "--freq-max", "100"]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 2);
    assert!(err.contains("holds no Dutch roll of p/aileron"), "{err}");
}

/// `flying-qualities` with the yaw damper grades the fitted roll, spiral and Dutch roll and
/// the equivalent roll delay; the bare aircraft has no roll-delay row.
#[test]
fn flying_qualities_of_the_yaw_damped_aircraft_use_the_lateral_fit() {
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
    let out = fq(&["--feedback", "rudder=-1*r*washout(1)"]);
    let row = |q: &str| -> Vec<String> {
        let line = out
            .lines()
            .find(|l| l.split(',').nth(1) == Some(q))
            .unwrap();
        line.split(',').map(str::to_string).collect()
    };
    let measured = |q: &str| row(q)[3].parse::<f64>().unwrap();
    let ss = closed("rudder = -1*r*washout(1)", None);
    let f = fit(&ss, &Options::default()).unwrap();
    let p = &f.parameters;
    assert!((measured("zeta_d") - p.zeta_d).abs() <= 1e-12);
    assert!((measured("wn_d") - p.wn_d).abs() <= 1e-12);
    assert!((measured("tau_R") - 1.0 / p.one_over_t_r.unwrap()).abs() <= 1e-9);
    assert!((measured("tau_e_roll") - p.tau_p_s).abs() <= 1e-12);
    assert_eq!(row("tau_e_roll")[8], "1");
    let bare = fq(&[]);
    assert!(!bare.contains("tau_e_roll"), "{bare}");
}

/// The M2-F2's lateral model (eq. 12.35, degrees), its law `NAME` closed, and its context.
fn m2f2(law: Option<&str>) -> (StateSpace, OutputContext, Vec<Complex<f64>>) {
    let m2 = phugoid::aircraft::load(&repo_path("aircraft/m2-f2.toml")).unwrap();
    let prepared = prepare_models(&m2, &ModelOptions::default()).unwrap();
    let ctx = transfer::output_context(&m2, m2.units, prepared.airspeed_m_s, None);
    let open = prepared.models[0].clone();
    let (_, beta) = lateral::lateral_functions(&open, "aileron", Some("rudder"), &ctx).unwrap();
    let zeros = beta.unwrap().zeros.iter().map(|z| z.complex()).collect();
    let ss = match law {
        Some(name) => {
            let laws = control::laws_in_file(&repo_path("aircraft/m2-f2.toml")).unwrap();
            let law = &laws.iter().find(|l| l.name == name).unwrap().law;
            control::close_loops(&[open], law, &ctx).unwrap()[0].clone()
        }
        None => open,
    };
    (ss, ctx, zeros)
}

fn fit_m2f2(law: Option<&str>) -> (equivalent::LateralFit, StateSpace) {
    let (ss, ctx, zeros) = m2f2(law);
    let (p, beta) = lateral::lateral_functions(&ss, "aileron", Some("rudder"), &ctx).unwrap();
    let opts = Options::default();
    let t = lateral::lateral_targets(&p, beta.as_ref(), &zeros, &opts).unwrap();
    (equivalent::fit_lateral(&t, &opts).unwrap(), ss)
}

/// The bare M2-F2, whose roll and spiral have coalesced into the coupled roll–spiral
/// oscillation −0.0559 ± j0.927 (Durham eq. 12.36), is its own equivalent system in the
/// coupled form D = (s² + 2ζ_RS ω_RS s + ω_RS²)(s² + 2ζ_d ω_d s + ω_d²): the pairs come back
/// as the eigenvalues to 1e-6 and the mismatch is nil. (With only the separate roll and
/// spiral roots the best match was M = 280, its "Dutch roll" on the roll–spiral pair.)
#[test]
fn the_bare_m2f2_is_its_own_coupled_roll_spiral_equivalent_system() {
    let (f, ss) = fit_m2f2(None);
    let p = &f.parameters;
    let a = modes::analyze(&ss).unwrap();
    let get = |k: ModeKind| a.modes.iter().find(|m| m.kind == k).unwrap().metrics;
    let (dr, rs) = (get(ModeKind::DutchRoll), get(ModeKind::RollSpiral));
    for (name, ours, eig) in [
        ("wn_d", p.wn_d, dr.wn.unwrap()),
        ("zeta_d", p.zeta_d, dr.zeta.unwrap()),
        ("wn_rs", p.wn_rs.unwrap(), rs.wn.unwrap()),
        ("zeta_rs", p.zeta_rs.unwrap(), rs.zeta.unwrap()),
    ] {
        assert!(
            (ours - eig).abs() <= 1e-6 * eig,
            "{name}: fit {ours}, eigenvalues {eig}"
        );
    }
    // ζ_RS ω_RS = 0.0557 rad/s (the book's 0.0559 from its rounded roots).
    let sigma = p.zeta_rs.unwrap() * p.wn_rs.unwrap();
    assert!((sigma - 0.05571).abs() <= 5e-6, "{sigma}");
    assert_eq!((p.one_over_t_r, p.one_over_t_s), (None, None));
    assert!(f.mismatch <= 1e-9, "{}", f.mismatch);
    assert!(f.stop.converged());
}

/// With the aileron–rudder interconnect and roll-rate feedback of §12.2.4 (the file's `ari`
/// law) the roll–spiral pair splits into a spiral and a roll mode (Durham: −0.428, −2.47;
/// Dutch roll −0.7 ± j2.56; the eigenvalues −0.4267, −2.478). The closed loop is still of
/// fourth order, so the separate form matches it and returns its eigenvalues (1e-4), and
/// the coupled form loses.
#[test]
fn the_m2f2_with_its_interconnect_gets_separate_roll_and_spiral_roots() {
    let (f, ss) = fit_m2f2(Some("ari"));
    let p = &f.parameters;
    let a = modes::analyze(&ss).unwrap();
    let root = |k: ModeKind| a.modes.iter().find(|m| m.kind == k).unwrap().eigenvalue;
    let (roll, spiral) = (root(ModeKind::Roll).re, root(ModeKind::Spiral).re);
    assert!((roll + 2.47).abs() <= 0.01 && (spiral + 0.428).abs() <= 0.0015);
    let r = p.one_over_t_r.unwrap();
    let s = p.one_over_t_s.unwrap();
    assert!((r + roll).abs() <= 1e-4 * roll.abs(), "{r} vs {roll}");
    assert!((s + spiral).abs() <= 1e-4 * spiral.abs(), "{s} vs {spiral}");
    assert_eq!(p.wn_rs, None);
    // Not nil: the β zero beyond the band is held at the airframe's −168.5, which the
    // interconnect moves.
    assert!(f.mismatch <= 1e-4, "{}", f.mismatch);
}

/// `flying-qualities --equivalent-system` on the M2-F2 (a lateral model only, no q): the
/// pitch fit is skipped, the lateral fit is the coupled roll–spiral form, and 3.3.1.4 grades
/// its ζ_RS ω_RS (0.05571 rad/s, the eigenvalues' to 1e-6: Level 4, below the 0.15 of Level 3,
/// Durham §12.2.4), with the equivalent roll delay τ_ep (nil) in a 3.5.3 row.
#[test]
fn flying_qualities_of_the_m2f2_grade_the_fitted_roll_spiral_pair() {
    use crate::common::run;
    let (code, out, err) = run(&[
        "flying-qualities",
        "aircraft/m2-f2.toml",
        "--class",
        "IV",
        "--phase",
        "CO",
        "--airspeed",
        "300ft/s",
        "--equivalent-system",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let row = |q: &str| -> Vec<String> {
        let line = out
            .lines()
            .find(|l| l.split(',').nth(1) == Some(q))
            .unwrap_or_else(|| panic!("no {q} row in\n{out}"));
        line.split(',').map(str::to_string).collect()
    };
    let rs = row("zeta_RS_wn_RS");
    let sigma: f64 = rs[3].parse().unwrap();
    assert!((sigma - 0.0557144).abs() <= 1e-6, "{sigma}");
    assert_eq!(rs[8], "4");
    let delay: f64 = row("tau_e_roll")[3].parse().unwrap();
    assert!(delay.abs() <= 1e-9, "{delay}");
    assert!(row("tau_R")[3].is_empty());
}
