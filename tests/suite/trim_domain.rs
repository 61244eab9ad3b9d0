//! Trims outside the domain of the aerodynamic data are warned about (stderr, and a
//! `warnings` field in JSON): table breakpoints, the declared `[limits]`, and the reference
//! of Durham's derivative model. Each rule is checked on both sides of its threshold.

use phugoid::aircraft;
use phugoid::trim::{self, Trim, TrimSpec, TrimWarning};
use phugoid::units::FOOT;

use crate::common::{repo_path, run};

const A4_SPEED_FT_S: f64 = 446.6; // Mach 0.4 at sea level (Durham app. A)

/// The F-16's nonlinear model (Stevens & Lewis).
fn f16() -> phugoid::dynamics::NonlinearModel {
    aircraft::load(&repo_path("aircraft/f16.toml"))
        .unwrap()
        .nonlinear
        .unwrap()
}

/// The F-16's thrust tables dropped from its aerodynamic build-up, which checks them first
/// and would name them: only the engine's own tables are then checked (as for a derivative
/// model with this engine).
fn drop_thrust_tables(model: &mut phugoid::dynamics::NonlinearModel) {
    let phugoid::aero::AeroModel::BuildUp(b) = &mut model.aero else {
        panic!("the F-16 aerodynamics are a build-up")
    };
    let mut tables = b.tables().to_vec();
    tables.retain(|t| !t.table.name.starts_with("thrust"));
    *b = phugoid::aero::BuildUp::new(tables, b.axes(), b.terms().clone());
}

fn a4_text() -> String {
    std::fs::read_to_string(repo_path("aircraft/a4-skyhawk.toml")).unwrap()
}

fn trim_of(text: &str, spec: &TrimSpec) -> Trim {
    let ac = aircraft::parse("a4.toml", text).unwrap();
    trim::trim(ac.nonlinear.as_ref().unwrap(), spec).unwrap()
}

fn a4_level(speed_ft_s: f64, altitude_ft: f64) -> Trim {
    trim_of(
        &a4_text(),
        &TrimSpec::level(speed_ft_s * FOOT, altitude_ft * FOOT),
    )
}

fn a4_at_mach(mach: f64) -> Trim {
    let mut spec = TrimSpec::level(0.0, 0.0);
    spec.airspeed_m_s = None;
    spec.mach = Some(mach);
    trim_of(&a4_text(), &spec)
}

#[test]
fn a4_at_its_reference_has_no_warning() {
    let t = a4_level(A4_SPEED_FT_S, 0.0);
    assert!(t.alpha_rad.abs() < 0.01, "{}", t.alpha_rad);
    assert_eq!(t.warnings, vec![]);
}

#[test]
fn a4_derivatives_far_from_the_reference_alpha_are_flagged() {
    // Issue #12: at 60,000 ft and the reference airspeed the derivative model "trims" at
    // alpha = 44.5 deg, C_L = 2.75.
    let t = a4_level(A4_SPEED_FT_S, 60_000.0);
    assert!(
        (t.alpha_rad.to_degrees() - 44.5).abs() < 0.05,
        "{}",
        t.alpha_rad
    );
    assert!(t.warnings.contains(&TrimWarning::AlphaFarFromReference {
        alpha_rad: t.alpha_rad
    }));
    // Either side of the 10 deg threshold: C_L grows as 1/V².
    let below = a4_level(A4_SPEED_FT_S * 0.6, 0.0);
    let above = a4_level(A4_SPEED_FT_S * 0.5, 0.0);
    assert!(below.alpha_rad.to_degrees() < 10.0, "{}", below.alpha_rad);
    assert!(above.alpha_rad.to_degrees() > 10.0, "{}", above.alpha_rad);
    assert_eq!(below.warnings, vec![]);
    assert_eq!(
        above.warnings,
        vec![TrimWarning::AlphaFarFromReference {
            alpha_rad: above.alpha_rad
        }]
    );
}

#[test]
fn a4_derivatives_far_from_the_reference_mach_are_flagged() {
    // Compressibility factor √(1 − M²): 0.9165 at M = 0.4, 0.8352 at 0.55 (+9.7 %), 0.8 at
    // 0.6 (+14.6 %), 1 at M = 0 (−8.4 %).
    assert_eq!(a4_at_mach(0.55).warnings, vec![]);
    assert_eq!(a4_level(A4_SPEED_FT_S * 0.6, 0.0).warnings, vec![]);
    let t = a4_at_mach(0.6);
    assert_eq!(
        t.warnings,
        vec![TrimWarning::MachFarFromReference {
            mach: t.mach,
            reference_mach: 0.4
        }]
    );
    assert!((t.mach - 0.6).abs() < 1e-9);
    assert!((phugoid::trim::domain::compressibility_change(0.6, 0.4) - 0.1456).abs() < 5e-5);
    assert!(phugoid::trim::domain::compressibility_change(1.2, 0.4).is_infinite());
}

#[test]
fn declared_limits_are_checked() {
    let text = format!(
        "{}\n[limits]\nCL_max = 0.5\nalpha_max_deg = 6.0\n",
        a4_text()
    );
    let spec = |v: f64| TrimSpec::level(v * FOOT, 0.0);
    assert_eq!(trim_of(&text, &spec(A4_SPEED_FT_S)).warnings, vec![]);
    // C_L = 0.28 (446.6/300)² ≈ 0.62 > 0.5; alpha ≈ (0.62 − 0.28)/3.45 rad ≈ 5.6 deg plus
    // the elevator's lift, so above 6 deg only with the elevator's share: check both.
    let t = trim_of(&text, &spec(300.0));
    assert!(t.cl > 0.5, "{}", t.cl);
    assert!(t.warnings.contains(&TrimWarning::LiftBeyondMaximum {
        cl: t.cl,
        cl_max: 0.5
    }));
    let alpha_warned = t
        .warnings
        .iter()
        .any(|w| matches!(w, TrimWarning::AlphaBeyondLimit { .. }));
    assert_eq!(alpha_warned, t.alpha_rad.to_degrees() > 6.0, "{t:?}");
    let low = trim_of(
        &format!(
            "{}\n[limits]\nalpha_min_deg = 1.0\nmach_max = 0.3\n",
            a4_text()
        ),
        &spec(A4_SPEED_FT_S),
    );
    assert_eq!(
        low.warnings,
        vec![
            TrimWarning::AlphaBeyondLimit {
                alpha_rad: low.alpha_rad,
                limit_rad: 1f64.to_radians()
            },
            TrimWarning::MachBeyondLimit {
                mach: low.mach,
                mach_max: 0.3
            }
        ]
    );
}

#[test]
fn bad_limits_are_located_errors() {
    for (limits, key) in [
        (
            "alpha_min_deg = 20.0\nalpha_max_deg = 10.0",
            "alpha_max_deg",
        ),
        ("CL_max = -1.0", "CL_max"),
        ("mach_max = 0.0", "mach_max"),
        ("alpha_max_deg = inf", "alpha_max_deg"),
    ] {
        let text = format!("{}\n[limits]\n{limits}\n", a4_text());
        let e = aircraft::parse("a4.toml", &text).unwrap_err().to_string();
        assert!(e.contains(&format!("limits.{key}")), "{limits}: {e}");
        let line = text.lines().count() - limits.lines().count() + 1;
        assert!(
            e.contains(&format!("a4.toml:{line}")) || e.contains(&format!("a4.toml:{}", line + 1)),
            "{limits}: {e}"
        );
    }
}

#[test]
fn f16_beyond_its_alpha_tables_is_flagged_once_per_input() {
    let model = f16();
    let nominal = trim::trim(&model, &TrimSpec::level(502.0 * FOOT, 0.0)).unwrap();
    assert_eq!(nominal.warnings, vec![]);
    let slow = trim::trim(&model, &TrimSpec::level(130.0 * FOOT, 0.0)).unwrap();
    assert!(slow.alpha_rad.to_degrees() > 45.0, "{}", slow.alpha_rad);
    let TrimWarning::OutsideTable {
        tables,
        input,
        value,
        low,
        high,
    } = &slow.warnings[0]
    else {
        panic!("{:?}", slow.warnings);
    };
    assert_eq!(slow.warnings.len(), 1, "{:?}", slow.warnings);
    assert_eq!(input, "alpha_deg");
    assert!((value - slow.alpha_rad.to_degrees()).abs() < 1e-12);
    assert_eq!((*low, *high), (-10.0, 45.0));
    for t in ["CX", "CZ0", "Cm", "Cl", "Cn", "Cmq"] {
        assert!(tables.iter().any(|n| n == t), "{t}: {tables:?}");
    }
}

#[test]
fn f16_beyond_its_engine_tables_is_flagged() {
    // The F-16 thrust tables stop at Mach 1.0 (Stevens & Lewis); at 2000 ft/s, sea level,
    // M = 2000 ft/s / 1116.45 ft/s = 1.791.
    let model = f16();
    let t = trim::trim(&model, &TrimSpec::level(2000.0 * FOOT, 0.0)).unwrap();
    assert!((t.mach - 1.791).abs() < 5e-4, "{}", t.mach);
    assert_eq!(
        t.warnings,
        vec![TrimWarning::OutsideTable {
            tables: vec![
                "thrust_idle".into(),
                "thrust_max".into(),
                "thrust_mil".into()
            ],
            input: "mach".into(),
            value: t.mach,
            low: 0.0,
            high: 1.0,
        }]
    );
}

#[test]
fn warnings_reach_stderr_and_json() {
    let (code, out, err) = run(&[
        "trim",
        "aircraft/a4-skyhawk.toml",
        "--mach",
        "0.6",
        "--altitude",
        "0ft",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: Mach 0.600 is far from the reference Mach 0.400 of the derivatives (the compressibility factor √|1 − M²| changes by 15 %"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w = &v["trims"][0]["warnings"][0];
    assert_eq!(w["kind"], "mach_far_from_reference");
    assert_eq!(w["reference_mach"], 0.4);
    let (code, _, err) = run(&[
        "modes",
        "aircraft/f16.toml",
        "--trim",
        "--speed 130ft/s --altitude 0ft",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning: alpha_deg = 45."), "{err}");
    let (_, _, err) = run(&["trim", "aircraft/a4-skyhawk.toml", "--speed", "446.6ft/s"]);
    assert!(!err.contains("warning"), "{err}");
}

/// The declared limits are "beyond" limits (aero::Envelope): a trim exactly at a limit is
/// within it, the next representable value past it is beyond. `check` is a function of the
/// model and the trim, so the limits are set to the trim's own values.
#[test]
fn a_trim_exactly_at_a_declared_limit_is_within_it() {
    let ac = aircraft::parse("a4.toml", &a4_text()).unwrap();
    let mut model = ac.nonlinear.unwrap();
    let t = trim::trim(&model, &TrimSpec::level(A4_SPEED_FT_S * FOOT, 0.0)).unwrap();
    assert_eq!(t.warnings, vec![]);
    let at = |env: phugoid::aero::Envelope, m: &mut phugoid::dynamics::NonlinearModel| {
        m.envelope = env;
        trim::domain::check(m, &t)
    };
    let none = phugoid::aero::Envelope::default();
    let exactly = phugoid::aero::Envelope {
        alpha_min_rad: Some(t.alpha_rad),
        alpha_max_rad: Some(t.alpha_rad),
        cl_max: Some(t.cl),
        mach_max: Some(t.mach),
    };
    assert_eq!(at(exactly, &mut model), vec![]);
    let past = [
        phugoid::aero::Envelope {
            alpha_min_rad: Some(t.alpha_rad.next_up()),
            ..none
        },
        phugoid::aero::Envelope {
            alpha_max_rad: Some(t.alpha_rad.next_down()),
            ..none
        },
        phugoid::aero::Envelope {
            cl_max: Some(t.cl.next_down()),
            ..none
        },
        phugoid::aero::Envelope {
            mach_max: Some(t.mach.next_down()),
            ..none
        },
    ];
    let expected = [
        TrimWarning::AlphaBeyondLimit {
            alpha_rad: t.alpha_rad,
            limit_rad: t.alpha_rad.next_up(),
        },
        TrimWarning::AlphaBeyondLimit {
            alpha_rad: t.alpha_rad,
            limit_rad: t.alpha_rad.next_down(),
        },
        TrimWarning::LiftBeyondMaximum {
            cl: t.cl,
            cl_max: t.cl.next_down(),
        },
        TrimWarning::MachBeyondLimit {
            mach: t.mach,
            mach_max: t.mach.next_down(),
        },
    ];
    for (env, w) in past.into_iter().zip(expected) {
        assert_eq!(at(env, &mut model), vec![w]);
    }
}

/// Durham's derivative model is flagged "more than" 10° from its reference α: exactly 10°
/// either side is within, the next value past it beyond.
#[test]
fn ten_degrees_from_the_reference_alpha_is_within_the_range() {
    let ac = aircraft::parse("a4.toml", &a4_text()).unwrap();
    let model = ac.nonlinear.unwrap();
    let mut t = trim::trim(&model, &TrimSpec::level(A4_SPEED_FT_S * FOOT, 0.0)).unwrap();
    let range = trim::domain::DERIVATIVE_ALPHA_RANGE_RAD;
    assert_eq!(range, 10f64.to_radians());
    for alpha in [range, -range] {
        t.alpha_rad = alpha;
        assert_eq!(trim::domain::check(&model, &t), vec![]);
    }
    for alpha in [range.next_up(), (-range).next_down()] {
        t.alpha_rad = alpha;
        assert_eq!(
            trim::domain::check(&model, &t),
            vec![TrimWarning::AlphaFarFromReference { alpha_rad: alpha }]
        );
    }
}

/// Across Mach 1 the compressibility factor's change is infinite, whichever side the
/// reference is on; below it √(1 − M²) (python, math.sqrt): M = 0.4 vs a reference of 0:
/// 1/0.91651514 − 1 = 0.09108945, reversed 0.91651514 − 1 = −0.08348486.
#[test]
fn compressibility_change_across_and_below_mach_one() {
    use phugoid::trim::domain::compressibility_change as change;
    for (m, r) in [(0.6, 1.0), (1.0, 0.4), (1.2, 0.4), (0.4, 1.2)] {
        assert_eq!(change(m, r), f64::INFINITY, "{m} vs {r}");
    }
    assert!((change(0.4, 0.0) - 0.09108945).abs() < 5e-9);
    assert!((change(0.0, 0.4) + 0.08348486).abs() < 5e-9);
    // Supersonic both: Ackeret √(M² − 1), M = 1.2 vs a reference of 1.5:
    // √1.25/√0.44 − 1 = 0.68549966.
    assert!((change(1.2, 1.5) - 0.68549966).abs() < 5e-9);
}

/// A control feeding a table is named as the file spells it, with its unit: the F-16's
/// `elevator_deg` input of CX and Cm (breakpoints −24…24°) at 24.5° (within the control's
/// ±25° limit) is "elevator (deg)".
#[test]
fn a_control_beyond_its_table_is_named_with_its_unit() {
    let model = f16();
    let mut t = trim::trim(&model, &TrimSpec::level(502.0 * FOOT, 0.0)).unwrap();
    t.controls[1] = 24.5f64.to_radians();
    let w = trim::domain::check(&model, &t);
    let [
        TrimWarning::OutsideTable {
            tables,
            input,
            value,
            low,
            high,
        },
    ] = &w[..]
    else {
        panic!("{w:?}")
    };
    assert_eq!(input, "elevator (deg)");
    assert_eq!(tables, &["CX".to_string(), "Cm".to_string()]);
    assert!((value - 24.5).abs() < 1e-12, "{value}");
    assert_eq!((*low, *high), (-24.0, 24.0));
}

/// An engine whose thrust is one table (`model = "table"`) is checked like the
/// Stevens–Lewis engine's three: the F-16's military-thrust table alone at Mach 1.791
/// (the thrust tables removed from the aerodynamic build-up, as for a derivative model).
#[test]
fn a_table_engine_beyond_its_breakpoints_is_flagged() {
    use phugoid::propulsion::ThrustModel;
    let model = f16();
    let t = trim::trim(&model, &TrimSpec::level(2000.0 * FOOT, 0.0)).unwrap();
    let mut table_engine = model.clone();
    let ThrustModel::StevensLewis { mil, .. } = &model.engines[0].thrust else {
        panic!("the F-16 engine is Stevens & Lewis's")
    };
    table_engine.engines[0].thrust = ThrustModel::Table { table: mil.clone() };
    drop_thrust_tables(&mut table_engine);
    assert_eq!(
        trim::domain::check(&table_engine, &t),
        vec![TrimWarning::OutsideTable {
            tables: vec!["thrust_mil".into()],
            input: "mach".into(),
            value: t.mach,
            low: 0.0,
            high: 1.0,
        }]
    );
}

/// The Stevens–Lewis engine's three thrust tables are checked as the engine's own (not
/// only as tables of the aerodynamic build-up): the F-16 at Mach 1.791 (2000 ft/s at sea
/// level, beyond the tables' Mach 1.0) with the thrust tables removed from the build-up,
/// as for a derivative model with this engine. One warning, the tables in the engine's
/// order idle, military, maximum.
#[test]
fn a_stevens_lewis_engine_beyond_its_breakpoints_is_flagged() {
    let model = f16();
    let t = trim::trim(&model, &TrimSpec::level(2000.0 * FOOT, 0.0)).unwrap();
    let mut engine_only = model.clone();
    drop_thrust_tables(&mut engine_only);
    assert_eq!(
        trim::domain::check(&engine_only, &t),
        vec![TrimWarning::OutsideTable {
            tables: vec![
                "thrust_idle".into(),
                "thrust_mil".into(),
                "thrust_max".into()
            ],
            input: "mach".into(),
            value: t.mach,
            low: 0.0,
            high: 1.0,
        }]
    );
}

/// A control feeding a table through a scale is named with the unit the scale stands for:
/// 180/π to within 1e-9 of itself (e.g. a degree factor computed with round-off, here
/// 180/π (1 + 1e-10)) is degrees; any other factor (here 100) is written out. The F-16's
/// elevator at 24.5°, beyond CX and Cm's ±24° (and ±24 × 100/(180/π) in the other unit).
#[test]
fn a_control_s_table_scale_is_named_as_degrees_only_when_it_is_one() {
    use phugoid::aero::buildup::Var;
    let model = f16();
    let mut t = trim::trim(&model, &TrimSpec::level(502.0 * FOOT, 0.0)).unwrap();
    t.controls[1] = 24.5f64.to_radians();
    let with_scale = |factor: f64| {
        let mut m = model.clone();
        let phugoid::aero::AeroModel::BuildUp(b) = &mut m.aero else {
            panic!("the F-16 aerodynamics are a build-up")
        };
        let mut tables = b.tables().to_vec();
        for bound in &mut tables {
            for var in &mut bound.inputs {
                if let Var::Control { index: 1, scale } = var {
                    *scale = factor;
                }
            }
        }
        *b = phugoid::aero::BuildUp::new(tables, b.axes(), b.terms().clone());
        trim::domain::check(&m, &t)
            .into_iter()
            .map(|w| match w {
                TrimWarning::OutsideTable { input, .. } => input,
                other => panic!("{other:?}"),
            })
            .collect::<Vec<String>>()
    };
    let degrees = 1f64.to_degrees() * (1.0 + 1e-10);
    assert_eq!(with_scale(degrees), ["elevator (deg)"]);
    assert_eq!(with_scale(100.0), ["100 × elevator"]);
}
