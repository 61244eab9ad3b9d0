//! Flying qualities (MIL-F-8785C, Durham ch. 11): Durham ch. 11 problem 1 (A-4, Class IV,
//! ground attack) checked criterion by criterion, the M2-F2's coupled roll–spiral (§12.2.4),
//! boundary behaviour at every table edge, and the differences between Durham's ch. 11
//! tables and 8785C.

use crate::common::{assert_printed, repo_path};
use assert_cmd::Command;
use phugoid::aircraft;
use phugoid::quality::criteria::{self, Bound};
use phugoid::quality::{
    self, Assessment, Category, Class, CriterionResult, FlightData, FlightPhase, Level, Mission,
    ModeData, Request, Standard, Status,
};

fn mission(class: Class, category: Category, phase: Option<FlightPhase>) -> Mission {
    Mission {
        standard: Standard::Mil8785C,
        class,
        category,
        phase,
    }
}

fn evaluate(file: &str, m: Mission) -> (FlightData, Assessment) {
    let ac = aircraft::load(&repo_path(file)).unwrap();
    crate::common::flying_qualities(
        &ac,
        &Request {
            mission: m,
            speed_range: None,
            airspeed_m_s: None,
            alpha_axes_rad: 0.0,
        },
        None,
    )
    .map(|(e, _)| (e.data, e.assessment))
    .unwrap()
}

fn row<'a>(a: &'a Assessment, quantity: &str) -> &'a CriterionResult {
    a.criteria
        .iter()
        .find(|c| c.quantity == quantity)
        .unwrap_or_else(|| panic!("{quantity}"))
}

/// Durham ch. 11 problem 1: the A-4 in ground attack (Class IV, Category A).
#[test]
fn a4_ground_attack_by_hand() {
    let (data, a) = evaluate(
        "aircraft/a4-skyhawk.toml",
        mission(Class::IV, Category::A, Some(FlightPhase::Ga)),
    );
    assert_eq!(FlightPhase::Ga.category(), Category::A);

    // Short-period damping: Durham §10.1.2 ζ_sp = 0.357; Table IV Cat A Level 1 is
    // 0.35–1.30, so Level 1 "very close to the lower Level 1 limit" (§12.2).
    let zsp = row(&a, "zeta_sp");
    assert_printed("zeta_sp", zsp.measured.unwrap(), "0.357", 0.0);
    assert_eq!(zsp.level, Some(Level::One));
    assert!((zsp.margin.unwrap() - (zsp.measured.unwrap() - 0.35)).abs() < 1e-12);

    // Short-period frequency: ω_sp = 3.27 rad/s (§10.1.2). Durham's n/α = q̄SC_Lα/W is
    // 12.1 g/rad, giving the Level 1 band 1.8 ≤ ω ≤ 6.6 (§12.2): √(0.28·12.1), √(3.6·12.1).
    let approx = data.n_alpha_approx.unwrap();
    assert_printed("n/alpha (Durham's approximation)", approx, "12.1", 0.0);
    assert_printed("Level 1 lower bound", (0.28 * approx).sqrt(), "1.8", 0.0);
    assert_printed("Level 1 upper bound", (3.6 * approx).sqrt(), "6.6", 0.0);
    // The literal 8785C definition (constant-speed steady state with the elevator's lift)
    // gives n/α = V q/(g α) = 11.15 g/rad; without Z_δe it would be V(−Z_α)/g = 12.17.
    let n_alpha = *data.n_alpha.as_ref().unwrap();
    assert!((n_alpha - 11.153).abs() < 5e-3, "{n_alpha}");
    let wsp = row(&a, "wn_sp");
    assert_printed("wn_sp", wsp.measured.unwrap(), "3.27", 0.0);
    assert_eq!(wsp.level, Some(Level::One));
    assert!(
        wsp.bounds[0].starts_with("1.7671 – 6.3363"),
        "{}",
        wsp.bounds[0]
    );

    // Phugoid ζ = 0.0696 (§10.1.2) ≥ 0.04: Level 1.
    let zp = row(&a, "zeta_p");
    assert_printed("zeta_p", zp.measured.unwrap(), "0.0696", 0.0);
    assert_eq!(zp.level, Some(Level::One));

    // Dutch roll ω_n = 3.71 rad/s, ζ = 0.0914 (§10.2.2). Class IV in CO/GA needs ζ_d > 0.4
    // at Level 1 (8785C Table VI, first row), so Level 2 (> 0.02); ω_nd > 1.0: Level 1.
    let zd = row(&a, "zeta_d");
    assert_printed("zeta_d", zd.measured.unwrap(), "0.0914", 0.0);
    assert_eq!(zd.level, Some(Level::Two));
    assert_eq!(zd.bounds[0], "> 0.4");
    let wd = row(&a, "wn_d");
    assert_printed("wn_d", wd.measured.unwrap(), "3.71", 0.01);
    assert_eq!(wd.level, Some(Level::One));

    // Roll mode λ_R = −1.83 (§10.2.2): τ_R = 0.546 s ≤ 1.0 (Table VII, Cat A, Class IV).
    let tr = row(&a, "tau_R");
    assert_printed("tau_R", tr.measured.unwrap(), "0.546", 0.0);
    assert_eq!(tr.level, Some(Level::One));
    // Spiral λ_S = −7.51e-3: stable, Level 1.
    assert_eq!(row(&a, "T2_spiral").level, Some(Level::One));
    assert!(matches!(data.spiral_root, Ok(Some(l)) if (l + 7.51e-3).abs() < 5e-5));

    // No coupled roll–spiral; no time delay; flight-path stability only for PA.
    assert!(matches!(
        row(&a, "zeta_RS_wn_RS").status,
        Status::NotApplicable(_)
    ));
    assert!(matches!(row(&a, "tau_e").status, Status::NotApplicable(_)));
    assert!(matches!(
        row(&a, "dgamma_dV").status,
        Status::NotApplicable(_)
    ));
    // Roll performance needs the speed range and the aileron limit, which the book does
    // not give: reported as insufficient data, not passed.
    assert!(
        matches!(&row(&a, "t_bank").status, Status::InsufficientData(w) if w.contains("speed range"))
    );

    // Overall: worst of all evaluated criteria — the Dutch roll damping.
    assert_eq!(a.overall, Some(Level::Two));
    for c in &a.criteria {
        if c.status == Status::Evaluated {
            assert!(
                c.level.is_some(),
                "{} evaluated without a Level",
                c.quantity
            );
        } else {
            assert!(
                c.level.is_none(),
                "{} has a Level but was not evaluated",
                c.quantity
            );
        }
    }
}

/// §12.2.4: "The M2-F2 with ζ_RS ω_nRS = 0.0559 rad/s fails at any level."
#[test]
fn m2f2_coupled_roll_spiral_fails_every_level() {
    for (cat, phase) in [
        (Category::A, Some(FlightPhase::Ga)),
        (Category::B, None),
        (Category::C, None),
    ] {
        let (data, a) = evaluate("aircraft/m2-f2.toml", mission(Class::IV, cat, phase));
        let rs = row(&a, "zeta_RS_wn_RS");
        let Ok(Some(osc)) = data.roll_spiral else {
            panic!("roll-spiral mode expected")
        };
        // Eq. 12.36 prints σ_RS = −0.0559; the printed matrix of eq. 12.35 gives −0.05571
        // (σ is 1/50 of ω_n, so rounding A to its printed figures moves it ~0.3%; see
        // tests/modes.rs).
        assert_printed("zeta_RS wn_RS", osc.zeta_wn(), "0.0559", 2.0e-4);
        assert_printed("wn_RS", osc.wn, "0.929", 0.0);
        assert_eq!(rs.level, Some(Level::WorseThanThree), "{cat:?}");
        // Roll and spiral individually: not applicable, not silently passed.
        assert!(matches!(row(&a, "tau_R").status, Status::NotApplicable(_)));
        assert!(matches!(
            row(&a, "T2_spiral").status,
            Status::NotApplicable(_)
        ));
        assert_eq!(a.overall, Some(Level::WorseThanThree));
    }
}

fn level(x: f64, b: &[Bound; 3]) -> Level {
    for (bound, l) in b.iter().zip(Level::BOUNDED) {
        if bound.contains(x) {
            return l;
        }
    }
    Level::WorseThanThree
}

const EPS: f64 = 1e-9;

/// Inclusive bounds pass at the edge, strict ones fail, as the reference says (§6.4).
#[test]
fn boundaries_at_every_table_edge() {
    // Table IV, inclusive.
    let zsp = criteria::short_period_zeta(Category::A);
    assert_eq!(level(0.35, &zsp), Level::One);
    assert_eq!(level(0.35 - EPS, &zsp), Level::Two);
    assert_eq!(level(1.30, &zsp), Level::One);
    assert_eq!(level(1.30 + EPS, &zsp), Level::Two);
    assert_eq!(level(0.25, &zsp), Level::Two);
    assert_eq!(level(0.15, &zsp), Level::Three);
    assert_eq!(level(0.15 - EPS, &zsp), Level::WorseThanThree);
    let zsp_b = criteria::short_period_zeta(Category::B);
    assert_eq!(level(0.30, &zsp_b), Level::One);
    assert_eq!(level(2.00, &zsp_b), Level::One);
    assert_eq!(level(0.20 - EPS, &zsp_b), Level::Three);
    // Phugoid, inclusive ("at least").
    assert!(criteria::PHUGOID_ZETA[0].contains(0.04));
    assert!(!criteria::PHUGOID_ZETA[0].contains(0.04 - EPS));
    assert!(criteria::PHUGOID_ZETA[1].contains(0.0));
    // Figures 1–3: CAP inclusive; Category C Level 3 ω floor strict (figure note).
    let fig_a = criteria::short_period_frequency(Category::A, Class::IV);
    assert!(fig_a[0].cap.contains(0.28) && fig_a[0].cap.contains(3.6));
    assert!(!fig_a[0].cap.contains(3.6 + EPS));
    assert!(fig_a[0].wn_min.contains(1.0) && !fig_a[0].wn_min.contains(1.0 - EPS));
    let fig_c = criteria::short_period_frequency(Category::C, Class::IV);
    assert!(!fig_c[2].wn_min.contains(0.6) && fig_c[2].wn_min.contains(0.6 + EPS));
    assert!(fig_c[0].n_alpha_min.contains(2.7));
    let fig_c3 = criteria::short_period_frequency(Category::C, Class::III);
    assert_eq!(fig_c3[0].wn_min.min, Some(0.7));
    // Table VI: strict minima.
    let dr = criteria::dutch_roll_minima(Category::A, Class::I, None);
    assert!(!Bound::exceeds(dr[0].zeta).contains(0.19));
    assert!(Bound::exceeds(dr[0].zeta).contains(0.19 + EPS));
    assert_eq!((dr[0].zeta, dr[0].zeta_wn, dr[0].wn), (0.19, 0.35, 1.0));
    assert_eq!(dr[1].zeta, 0.02);
    assert_eq!(dr[2].zeta, 0.0);
    // Table VII: inclusive maxima.
    let tr = criteria::roll_mode_tau(Category::A, Class::IV);
    assert_eq!(level(1.0, &tr), Level::One);
    assert_eq!(level(1.0 + EPS, &tr), Level::Two);
    assert_eq!(level(10.0, &tr), Level::Three);
    assert_eq!(level(10.0 + EPS, &tr), Level::WorseThanThree);
    assert_eq!(
        criteria::roll_mode_tau(Category::B, Class::I)[0].max,
        Some(1.4)
    );
    assert_eq!(
        criteria::roll_mode_tau(Category::C, Class::IIC)[0].max,
        Some(1.0)
    );
    // Table VIII: strict ("greater than").
    let sp = criteria::spiral_t2(Category::A);
    assert_eq!(level(12.0, &sp), Level::Two);
    assert_eq!(level(12.0 + EPS, &sp), Level::One);
    assert_eq!(level(4.0, &sp), Level::WorseThanThree);
    assert_eq!(criteria::spiral_t2(Category::B)[0].min, Some(20.0));
    // 3.3.1.4: strict ("exceeds").
    let rs = criteria::ROLL_SPIRAL_ZETA_WN;
    assert_eq!(level(0.5, &rs), Level::Two);
    assert_eq!(level(0.15, &rs), Level::WorseThanThree);
    // Time delay, inclusive.
    assert_eq!(level(0.10, &criteria::TIME_DELAY_S), Level::One);
    assert_eq!(
        level(0.25 + EPS, &criteria::TIME_DELAY_S),
        Level::WorseThanThree
    );
}

/// Where Durham's ch. 11 tables differ from MIL-F-8785C, 8785C is applied.
#[test]
fn differences_from_durham_chapter_11_are_pinned() {
    // Table VI increment: 8785C triggers on ω_nd²|φ/β| > 20 and raises ζω by 0.014, 0.009,
    // 0.005 × excess; Durham Table 11.2 prints ω_nd|φ/β| and 0.004 for Level 3.
    assert_eq!(criteria::DUTCH_ROLL_PHI_BETA_GAIN, [0.014, 0.009, 0.005]);
    let (data, a) = evaluate(
        "aircraft/a4-skyhawk.toml",
        mission(Class::IV, Category::A, Some(FlightPhase::Ga)),
    );
    let Ok(Some(dr)) = data.dutch_roll else {
        panic!()
    };
    let pb = data.phi_over_beta.unwrap();
    assert!(dr.wn * pb < 20.0, "Durham's trigger would not fire");
    assert!(dr.wn * dr.wn * pb > 20.0, "8785C's trigger fires");
    let expected = 0.014 * (dr.wn * dr.wn * pb - 20.0);
    let zw = row(&a, "zeta_d_wn_d");
    assert!(
        zw.bounds[0].contains(&format!("{:.3}", expected)),
        "{} vs {expected}",
        zw.bounds[0]
    );
    // Spiral: by Category only, Level 2 is 8 s (MIL-F-8785B had 12 s).
    assert_eq!(criteria::spiral_t2(Category::A)[1].min, Some(8.0));
    // Flight-path stability Level 3: 0.24 deg/kt (Durham prints 0.25).
    assert_eq!(criteria::FLIGHT_PATH_SLOPE_DEG_PER_KT[2].max, Some(0.24));
    // Flight Phase codes Durham's list omits.
    assert_eq!(FlightPhase::Wd.category(), Category::A);
    assert_eq!(FlightPhase::Ar.category(), Category::A);
    for p in [FlightPhase::Rt, FlightPhase::Ed, FlightPhase::De] {
        assert_eq!(p.category(), Category::B);
    }
    // The Class IV CO/GA Dutch roll row (ζ_d > 0.4, ω_nd > 1.0) applies only to CO and GA.
    assert_eq!(
        criteria::dutch_roll_minima(Category::A, Class::IV, Some(FlightPhase::Co))[0].zeta,
        0.4
    );
    assert_eq!(
        criteria::dutch_roll_minima(Category::A, Class::IV, Some(FlightPhase::Tf))[0].zeta,
        0.19
    );
}

#[test]
fn relaxed_stability_real_roots_are_judged_not_hidden() {
    let ac = aircraft::load(&repo_path("aircraft/relaxed-stability-longitudinal.toml")).unwrap();
    let req = Request {
        mission: mission(Class::IV, Category::A, Some(FlightPhase::Ga)),
        speed_range: None,
        airspeed_m_s: Some(502.0 * 0.3048),
        alpha_axes_rad: 0.0,
    };
    let (data, a) = crate::common::flying_qualities(&ac, &req, None)
        .map(|(e, _)| (e.data, e.assessment))
        .unwrap();
    assert!(
        matches!(data.short_period, Ok(ModeData::Real { .. })),
        "{:?}",
        data.short_period
    );
    assert_eq!(row(&a, "zeta_sp").level, Some(Level::WorseThanThree));
    assert!(matches!(
        row(&a, "wn_sp").status,
        Status::InsufficientData(_)
    ));
    // The unstable real "phugoid" root is an aperiodic speed divergence (3.2.1.1).
    // numpy.linalg.eigvals of the file's A: the divergent root is 0.09726291647 1/s, so
    // T2 = ln 2/λ = 7.126531 s > 6 s: Level 3, margin 1.126531 s.
    let div = row(&a, "T2_speed_divergence");
    assert!((div.measured.unwrap() - 7.126531).abs() < 1e-6, "{div:?}");
    assert!((div.margin.unwrap() - 1.126531).abs() < 1e-6);
    assert_eq!(div.level, Some(Level::Three));
    assert!(matches!(row(&a, "zeta_p").status, Status::NotApplicable(_)));
}

#[test]
fn cli_require_level_and_formats() {
    let run = |args: &[&str]| {
        Command::cargo_bin("phugoid")
            .unwrap()
            .current_dir(repo_path(""))
            .args(args)
            .output()
            .unwrap()
    };
    let base = [
        "flying-qualities",
        "aircraft/a4-skyhawk.toml",
        "--class",
        "IV",
        "--phase",
        "GA",
    ];
    let out = run(&base);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("overall: Level 2"), "{text}");
    let mut args = base.to_vec();
    args.extend(["--require-level", "1"]);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("worse than Level 1: 3.3.1.1 zeta_d"));
    let mut args = base.to_vec();
    args.extend(["--require-level", "2", "--format", "csv"]);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(0));
    let csv = String::from_utf8_lossy(&out.stdout);
    assert!(csv.starts_with(&phugoid::report::quality::ASSESSMENT_COLUMNS.join(",")));
    let mut args = base.to_vec();
    args.extend(["--format", "json", "--standard", "1797A"]);
    let out = run(&args);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["assessment"]["overall"], "2");
    assert!(
        v["assessment"]["criteria"]
            .as_array()
            .unwrap()
            .iter()
            .any(|c| c["paragraph"] == "1797A 4.2.1.2")
    );
    // Usage errors exit 2.
    assert_eq!(
        run(&[
            "flying-qualities",
            "aircraft/a4-skyhawk.toml",
            "--class",
            "V",
            "--phase",
            "GA"
        ])
        .status
        .code(),
        Some(2)
    );
    assert_eq!(
        run(&[
            "flying-qualities",
            "aircraft/a4-skyhawk.toml",
            "--class",
            "IV"
        ])
        .status
        .code(),
        Some(2)
    );
}

/// A nonlinear model is trimmed and linearized before the assessment (Stevens & Lewis
/// F-16 at 502 ft/s, sea level).
#[test]
fn trimmed_nonlinear_model_is_assessed() {
    let ac = aircraft::load(&repo_path("aircraft/f16.toml")).unwrap();
    let req = Request {
        mission: mission(Class::IV, Category::A, Some(FlightPhase::Co)),
        speed_range: None,
        airspeed_m_s: None,
        alpha_axes_rad: 0.0,
    };
    let trim = phugoid::flight_condition::TrimRequest {
        speed: Some(phugoid::units::ValueList::parse("502ft/s").unwrap()),
        altitude: Some(phugoid::units::ValueList::parse("0ft").unwrap()),
        ..Default::default()
    };
    let (e, notes) = crate::common::flying_qualities(&ac, &req, Some(trim)).unwrap();
    assert!(
        notes
            .iter()
            .any(|n| n.contains("trimmed at V = 153.01 m/s"))
    );
    let Ok(Some(dr)) = e.data.dutch_roll else {
        panic!("{:?}", e.data.dutch_roll)
    };
    // The roots `phugoid modes --trim "--speed 502ft/s --altitude 0ft"` prints for the same
    // linearization (Dutch roll −0.423541 ± 3.063925j, roll −3.614495): the assessment must
    // read them, not another trim.
    assert!((dr.wn - 3.093061).abs() < 5e-6, "{dr:?}");
    assert!((dr.zeta - 0.1369326).abs() < 5e-7, "{dr:?}");
    let tau_r = row(&e.assessment, "tau_R");
    assert!(
        (tau_r.measured.unwrap() - 0.2766638).abs() < 5e-7,
        "{tau_r:?}"
    );
    assert_eq!(tau_r.level, Some(Level::One));
}

/// Roll performance (3.3.4): the time to bank under abrupt full aileron, found by the
/// assessment's exact zero-order-hold simulation, agrees with an independent RK4 integration
/// of the same lateral-directional model; Table IXb (Class IV, Category A, range M) asks for
/// 90° within 1.3 / 1.7 / 2.6 s.
#[test]
fn roll_performance_time_to_bank_matches_an_independent_integration() {
    let text = std::fs::read_to_string(repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let text = text.replace(
        "roll = { name = \"aileron\", positive = \"right roll (sign of Cl_dl in Table A.1)\" }",
        "roll = { name = \"aileron\", min = -20.0, max = 20.0 }",
    );
    assert!(text.contains("min = -20.0, max = 20.0"));
    let ac = aircraft::parse("a4-limits.toml", &text).unwrap();
    let req = Request {
        mission: mission(Class::IV, Category::A, Some(FlightPhase::Ga)),
        speed_range: Some(quality::SpeedRange::Medium),
        airspeed_m_s: None,
        alpha_axes_rad: 0.0,
    };
    let e = crate::common::flying_qualities(&ac, &req, None).unwrap().0;
    let rt = e.data.roll_time.as_ref().unwrap();
    assert_eq!(rt.requirement.bank_deg, 90.0);
    assert_eq!(rt.requirement.time_s, [1.3, 1.7, 2.6]);
    let ours = rt.time_s.unwrap();

    // RK4 on the SI lateral model, 20° of aileron in the direction of positive roll rate.
    let opts = phugoid::flight_condition::ModelOptions {
        units: Some(phugoid::units::UnitSystem::Si),
        ..Default::default()
    };
    let lat = phugoid::flight_condition::prepare_models(&ac, &opts)
        .unwrap()
        .models[1]
        .clone();
    let (ip, iphi) = (1, 3);
    let b = lat.b.column(0).into_owned();
    let u = 20f64.to_radians() * b[ip].signum();
    let f = |x: &nalgebra::DVector<f64>| &lat.a * x + &b * u;
    let dt = 1e-4;
    let mut x = nalgebra::DVector::zeros(4);
    let mut t = 0.0;
    let target = 90f64.to_radians();
    let reference = loop {
        let k1 = f(&x);
        let k2 = f(&(&x + &k1 * (dt / 2.0)));
        let k3 = f(&(&x + &k2 * (dt / 2.0)));
        let k4 = f(&(&x + &k3 * dt));
        let next = &x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        if next[iphi].abs() >= target {
            let frac = (target - x[iphi].abs()) / (next[iphi].abs() - x[iphi].abs());
            break t + frac * dt;
        }
        x = next;
        t += dt;
        assert!(t < 20.0, "no 90° within 20 s");
    };
    assert!(
        (ours - reference).abs() < 1e-3,
        "ours {ours} s, RK4 {reference} s"
    );
    let row = row(&e.assessment, "t_bank");
    assert_eq!(row.measured, Some(ours));
    let expected = if ours <= 1.3 {
        Level::One
    } else if ours <= 1.7 {
        Level::Two
    } else if ours <= 2.6 {
        Level::Three
    } else {
        Level::WorseThanThree
    };
    assert_eq!(row.level, Some(expected));
}
