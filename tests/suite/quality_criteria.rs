//! Flying-qualities criteria tested directly (issue #22): synthetic measured data placed just
//! inside and just outside a boundary of MIL-F-8785C / MIL-STD-1797A, with the Level and the
//! margin expected by hand — aimed at the mutants an audit found alive (speed divergence,
//! unstable phugoid T2, the 1797A CAP arm, the Category B Dutch-roll ω_n floor).

use phugoid::quality::{
    Category, Class, FlightData, FlightPhase, Level, Mission, ModeData, Oscillation, Standard,
    Status, assess,
};

fn none<T>() -> Result<T, String> {
    Err("not in this test".to_string())
}

/// Measured data with nothing measured.
pub(crate) fn blank() -> FlightData {
    FlightData {
        short_period: none(),
        phugoid: none(),
        speed_divergence: None,
        n_alpha: none(),
        n_alpha_method: String::new(),
        n_alpha_approx: None,
        one_over_t_theta2: none(),
        flight_path_slope: none(),
        dutch_roll: none(),
        phi_over_beta: None,
        roll_root: none(),
        spiral_root: none(),
        roll_spiral: none(),
        step_roll: none(),
        roll_time: none(),
        time_delay_s: None,
        roll_time_delay_s: None,
    }
}

fn mission(standard: Standard, class: Class, category: Category) -> Mission {
    Mission {
        standard,
        class,
        category,
        phase: None,
    }
}

/// (Level, margin, measured) of the criterion on `quantity`.
fn graded(
    data: &FlightData,
    m: &Mission,
    quantity: &str,
) -> (Option<Level>, Option<f64>, Option<f64>) {
    let a = assess(data, m);
    let r = a
        .criteria
        .iter()
        .find(|c| c.quantity == quantity)
        .unwrap_or_else(|| panic!("no criterion {quantity}"));
    (r.level, r.margin, r.measured)
}

#[test]
fn speed_divergence_time_to_double() {
    // 3.2.1.1: no divergence at Levels 1–2; Level 3 needs T2 = ln 2/λ > 6 s.
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    assert_eq!(graded(&d, &m, "T2_speed_divergence").0, Some(Level::One));
    d.speed_divergence = Some(0.1); // T2 = 6.931 s
    let (level, margin, t2) = graded(&d, &m, "T2_speed_divergence");
    assert_eq!(level, Some(Level::Three));
    assert!((t2.unwrap() - 6.9315).abs() < 1e-4 && (margin.unwrap() - 0.9315).abs() < 1e-4);
    d.speed_divergence = Some(0.12); // T2 = 5.776 s
    assert_eq!(
        graded(&d, &m, "T2_speed_divergence").0,
        Some(Level::WorseThanThree)
    );
}

#[test]
fn unstable_phugoid_time_to_double_uses_zeta_wn() {
    // 3.2.1.2: an unstable phugoid is Level 3 when T2 = −ln 2/(ζ ω_n) ≥ 55 s.
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    d.phugoid = Ok(ModeData::Oscillatory {
        wn: 0.1,
        zeta: -0.1,
    }); // T2 = 69.3 s
    let (level, margin, _) = graded(&d, &m, "zeta_p");
    assert_eq!(level, Some(Level::Three));
    assert!((margin.unwrap() - 14.31).abs() < 0.01, "{margin:?}");
    // Without ω_n the same data would give T2 = 6.9 s, worse than Level 3.
    d.phugoid = Ok(ModeData::Oscillatory {
        wn: 0.1,
        zeta: -0.15,
    }); // T2 = 46.2 s
    assert_eq!(graded(&d, &m, "zeta_p").0, Some(Level::WorseThanThree));
    // Stable: ζ ≥ 0.04 is Level 1, 0 ≤ ζ < 0.04 Level 2.
    d.phugoid = Ok(ModeData::Oscillatory {
        wn: 0.1,
        zeta: 0.041,
    });
    assert_eq!(graded(&d, &m, "zeta_p").0, Some(Level::One));
    d.phugoid = Ok(ModeData::Oscillatory {
        wn: 0.1,
        zeta: 0.039,
    });
    assert_eq!(graded(&d, &m, "zeta_p").0, Some(Level::Two));
}

#[test]
fn the_1797a_cap_arm_uses_omega_squared_over_n_alpha() {
    // CAP = ω_sp²/(n/α): ω 3 rad/s, n/α 20 g/rad gives 0.45, inside the Category A Level 1
    // box (0.28–3.6) with ζ 0.5 (0.35–1.30); ω/(n/α) = 0.15 would be Level 2 at best.
    let m = mission(Standard::Mil1797A, Class::IV, Category::A);
    let mut d = blank();
    d.short_period = Ok(ModeData::Oscillatory { wn: 3.0, zeta: 0.5 });
    d.n_alpha = Ok(20.0);
    let (level, _, cap) = graded(&d, &m, "CAP");
    assert!((cap.unwrap() - 0.45).abs() < 1e-12);
    assert_eq!(level, Some(Level::One));
    // Just below the Level 1 floor: ω² = 0.27 × 20.
    d.short_period = Ok(ModeData::Oscillatory {
        wn: (0.27f64 * 20.0).sqrt(),
        zeta: 0.5,
    });
    assert_eq!(graded(&d, &m, "CAP").0, Some(Level::Two));
    // 8785C does not apply the 1797A chart.
    let a = assess(&d, &mission(Standard::Mil8785C, Class::IV, Category::A));
    assert!(a.criteria.iter().all(|c| c.paragraph != "1797A 4.2.1.2"));
}

#[test]
fn category_b_dutch_roll_frequency_floor_is_0_4() {
    // Table VI, Category B, every class: ω_nd > 0.4 rad/s at Level 1 (Category A, Class IV:
    // 1.0).
    let mut d = blank();
    d.dutch_roll = Ok(Some(Oscillation { wn: 0.5, zeta: 0.5 }));
    let b = mission(Standard::Mil8785C, Class::IV, Category::B);
    let (level, margin, _) = graded(&d, &b, "wn_d");
    assert_eq!(level, Some(Level::One));
    assert!((margin.unwrap() - 0.1).abs() < 1e-12, "{margin:?}");
    let a = mission(Standard::Mil8785C, Class::IV, Category::A);
    assert_ne!(graded(&d, &a, "wn_d").0, Some(Level::One));
    d.dutch_roll = Ok(Some(Oscillation {
        wn: 0.39,
        zeta: 0.5,
    }));
    assert_ne!(graded(&d, &b, "wn_d").0, Some(Level::One));
}

#[test]
fn flight_path_slope_is_gamma_over_speed_in_the_pitch_control_steady_state() {
    // 3.2.1.3: dγ/dV from the steady state x = −A⁻¹ B δ after a pitch-control step at fixed
    // throttle, γ = θ − α. By hand, for A = diag(−1, −2, −3, −0.5) and B = (2 ft/s,
    // 0.5°, 0, 0.2°) per unit input: Δu = 2 ft/s = 0.6096 m/s = 1.184968 kt, Δα = 0.25°,
    // Δθ = 0.4°, Δγ = 0.15°, dγ/dV = 0.15/1.184968 = 0.1265857 deg/kt (θ + α would give
    // 0.5485).
    use phugoid::quality::{ExtractOptions, extract};
    use phugoid::state_space::{Signal, StateSpace};
    let ss = StateSpace {
        name: "longitudinal".into(),
        states: vec![
            Signal::new("u", "ft/s"),
            Signal::new("alpha", "deg"),
            Signal::new("q", "deg/s"),
            Signal::new("theta", "deg"),
        ],
        inputs: vec![Signal::new("elevator", "deg")],
        a: nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            -1.0, -2.0, -3.0, -0.5,
        ])),
        b: nalgebra::DMatrix::from_column_slice(4, 1, &[2.0, 0.5, 0.0, 0.2]),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let mut opts = ExtractOptions {
        airspeed_m_s: None,
        alpha_axes_rad: 0.0,
        n_alpha_approx: None,
        roll_deflection_rad: None,
        speed_range: None,
        class: Class::IV,
        category: Category::C,
    };
    let slope = extract(std::slice::from_ref(&ss), &opts)
        .flight_path_slope
        .unwrap();
    let knot = 1852.0 / 3600.0;
    let by_hand = 0.15 / (2.0 * 0.3048 / knot);
    assert!((slope - by_hand).abs() < 1e-12, "{slope} vs {by_hand}");
    assert!((by_hand - 0.1265857).abs() < 5e-8);
    // The same model in body axes at α₀ = 0.1 rad, V = 100 m/s: u is not the airspeed, ΔV =
    // (Δu + V sin α₀ Δα)/cos α₀ = (0.6096 + 100 · 0.0998334 · 0.25 π/180)/0.9950042 m/s
    // = 0.656440 m/s.
    opts.alpha_axes_rad = 0.1;
    let no_speed = extract(std::slice::from_ref(&ss), &opts).flight_path_slope;
    assert_eq!(
        no_speed.unwrap_err(),
        "airspeed unknown: body-axis u needs V to give the speed"
    );
    opts.airspeed_m_s = Some(100.0);
    let slope = extract(&[ss], &opts).flight_path_slope.unwrap();
    let dv = (0.6096 + 100.0 * 0.1f64.sin() * 0.25f64.to_radians()) / 0.1f64.cos();
    assert!((dv - 0.656440).abs() < 5e-7, "{dv}");
    let by_hand = 0.15 / (dv / knot);
    assert!((slope - by_hand).abs() < 1e-12, "{slope} vs {by_hand}");
}

/// The assessment's row for `quantity`.
pub(crate) fn row_of(
    data: &FlightData,
    m: &Mission,
    quantity: &str,
) -> phugoid::quality::CriterionResult {
    let a = assess(data, m);
    a.criteria
        .into_iter()
        .find(|c| c.quantity == quantity)
        .unwrap_or_else(|| panic!("no criterion {quantity}"))
}

#[test]
fn two_real_short_period_roots_are_graded_by_their_equivalent_damping() {
    // (s − λ1)(s − λ2) = s² + 2ζω s + ω²: ζ = −(λ1 + λ2)/(2√(λ1 λ2)). λ = −1, −4: ζ = 5/4 =
    // 1.25, inside Table IV's Level 1 band (0.35–1.30, Category A); λ = −1, −9: ζ = 10/6 =
    // 1.667, Level 2 (≤ 2.00); an unstable real root is worse than Level 3.
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    let zeta_of = |roots: Vec<f64>, d: &mut FlightData| {
        d.short_period = Ok(ModeData::Real { roots });
        row_of(d, &m, "zeta_sp")
    };
    let r = zeta_of(vec![-1.0, -4.0], &mut d);
    assert_eq!(r.measured, Some(1.25));
    assert_eq!(r.level, Some(Level::One));
    let r = zeta_of(vec![-9.0, -1.0], &mut d);
    assert!((r.measured.unwrap() - 10.0 / 6.0).abs() < 1e-15);
    assert_eq!(r.level, Some(Level::Two));
    for roots in [
        vec![0.5, -3.0],
        vec![-3.0, 0.5],
        vec![0.0, -3.0],
        vec![-3.0, 0.0],
        vec![-1.0, -2.0, -3.0],
    ] {
        let r = zeta_of(roots.clone(), &mut d);
        assert_eq!(r.level, Some(Level::WorseThanThree), "{roots:?}");
        assert_eq!(r.measured, None);
    }
}

#[test]
fn the_1797a_extends_the_co_ga_dutch_roll_row_to_other_category_a_phases() {
    // Durham Table 11.2 (1797A, unverified): the Class IV CO/GA row (ζ_d > 0.4, ω_nd > 1.0)
    // also applies in RR, TF, RC, FF and AS; 8785C applies it in CO and GA only. ζ_d = 0.3
    // is then Level 2 under 1797A and Level 1 under 8785C (> 0.19), in each of those phases.
    let mut d = blank();
    d.dutch_roll = Ok(Some(Oscillation { wn: 2.0, zeta: 0.3 }));
    let at = |standard, class, phase| {
        let m = Mission {
            standard,
            class,
            category: Category::A,
            phase: Some(phase),
        };
        row_of(&d, &m, "zeta_d").level.unwrap()
    };
    use FlightPhase::*;
    for phase in [Rr, Tf, Rc, Ff, As] {
        assert_eq!(
            at(Standard::Mil1797A, Class::IV, phase),
            Level::Two,
            "{phase:?}"
        );
        assert_eq!(
            at(Standard::Mil8785C, Class::IV, phase),
            Level::One,
            "{phase:?}"
        );
    }
    // Not for the other Category A phases, nor for other classes.
    for phase in [Wd, Ar] {
        assert_eq!(
            at(Standard::Mil1797A, Class::IV, phase),
            Level::One,
            "{phase:?}"
        );
    }
    assert_eq!(at(Standard::Mil1797A, Class::I, Tf), Level::One);
    assert_eq!(at(Standard::Mil1797A, Class::IV, Co), Level::Two);
    assert_eq!(at(Standard::Mil8785C, Class::IV, Co), Level::Two);
}

#[test]
fn the_1797a_cap_chart_needs_n_alpha_and_an_oscillatory_short_period() {
    let m = mission(Standard::Mil1797A, Class::IV, Category::A);
    let mut d = blank();
    d.short_period = Ok(ModeData::Oscillatory { wn: 3.0, zeta: 0.5 });
    d.n_alpha = Err("no airspeed".into());
    let r = row_of(&d, &m, "CAP");
    assert!(
        matches!(&r.status, Status::InsufficientData(w) if w == "no airspeed"),
        "{r:?}"
    );
    d.short_period = Ok(ModeData::Real {
        roots: vec![-1.0, -4.0],
    });
    d.n_alpha = Ok(20.0);
    let r = row_of(&d, &m, "CAP");
    assert!(
        matches!(&r.status, Status::InsufficientData(w) if w.contains("oscillatory")),
        "{r:?}"
    );
}

#[test]
fn unstable_roll_stable_spiral_and_category_a_roll_spiral() {
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    // An unstable roll root is worse than Level 3 (no τ_R).
    d.roll_root = Ok(Some(0.5));
    let r = row_of(&d, &m, "tau_R");
    assert_eq!((r.level, r.measured), (Some(Level::WorseThanThree), None));
    // A stable spiral is Level 1 whatever its root; a neutral one (λ = 0) too.
    for root in [-0.01, -2.0, 0.0] {
        d.spiral_root = Ok(Some(root));
        let r = row_of(&d, &m, "T2_spiral");
        assert_eq!((r.level, r.measured), (Some(Level::One), None), "{root}");
    }
    // A slowly divergent spiral, T2 = 30 s > 12 s: Level 1, margin 18 s.
    d.spiral_root = Ok(Some(std::f64::consts::LN_2 / 30.0));
    let r = row_of(&d, &m, "T2_spiral");
    assert_eq!(r.level, Some(Level::One));
    assert!((r.margin.unwrap() - 18.0).abs() < 1e-9);
    // A coupled roll–spiral oscillation is not permitted in Category A, whatever its
    // damping; in Category B, ζω = 0.6 > 0.5 is Level 1.
    d.roll_spiral = Ok(Some(Oscillation { wn: 2.0, zeta: 0.3 }));
    let r = row_of(&d, &m, "zeta_RS_wn_RS");
    assert_eq!(r.level, Some(Level::WorseThanThree));
    assert_eq!(r.measured, Some(0.6));
    let b = mission(Standard::Mil8785C, Class::IV, Category::B);
    assert_eq!(row_of(&d, &b, "zeta_RS_wn_RS").level, Some(Level::One));
    // With a coupled roll–spiral, τ_R and the spiral T2 are not applicable.
    d.roll_root = Ok(None);
    d.spiral_root = Ok(None);
    for q in ["tau_R", "T2_spiral"] {
        assert!(
            matches!(row_of(&d, &b, q).status, Status::NotApplicable(_)),
            "{q}"
        );
    }
}

#[test]
fn roll_rate_oscillation_below_the_level_2_ratio_says_so() {
    // 3.3.2.2 has no Level 3 value: p_min/p_peak 0.2 (< 0.25, Category A) is Level 3 with a
    // note; 0.3 is Level 2 without it.
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    d.step_roll = Ok(phugoid::quality::StepRoll {
        p_min_over_p_peak: 0.2,
    });
    let r = row_of(&d, &m, "p_min_over_p_peak");
    assert_eq!(r.level, Some(Level::Three));
    assert!(r.note.contains("below the Level 2 ratio"), "{}", r.note);
    d.step_roll = Ok(phugoid::quality::StepRoll {
        p_min_over_p_peak: 0.3,
    });
    let r = row_of(&d, &m, "p_min_over_p_peak");
    assert_eq!(r.level, Some(Level::Two));
    assert!(!r.note.contains("below the Level 2 ratio"), "{}", r.note);
}

#[test]
fn class_iii_needs_no_more_than_0_7_dutch_roll_damping() {
    // Table VI note: "the governing damping requirement is that yielding the larger value of
    // ζ_d, except that a ζ_d of 0.7 is the maximum required for Class III". ω_nd = 0.45,
    // ζ_d = 0.75: ζω = 0.3375 < 0.35 (Category A Level 1) would ask ζ_d ≥ 0.35/0.45 = 0.78;
    // Class III needs only 0.7, so Level 1; Class IV, Level 2. At ζ_d = 0.69, Level 2 for both.
    let mut d = blank();
    let level = |d: &FlightData, class| {
        row_of(
            d,
            &mission(Standard::Mil8785C, class, Category::A),
            "zeta_d_wn_d",
        )
        .level
        .unwrap()
    };
    d.dutch_roll = Ok(Some(Oscillation {
        wn: 0.45,
        zeta: 0.75,
    }));
    assert_eq!(level(&d, Class::III), Level::One);
    assert_eq!(level(&d, Class::IV), Level::Two);
    d.dutch_roll = Ok(Some(Oscillation {
        wn: 0.45,
        zeta: 0.69,
    }));
    assert_eq!(level(&d, Class::III), Level::Two);
}

#[test]
fn the_8785c_frequency_row_reports_cap_and_refuses_a_non_positive_n_alpha() {
    // CAP = ω²/(n/α) = 9/20 = 0.45 is printed in the ω_sp row's note; n/α ≤ 0 (C_Lα ≤ 0) has
    // no Figure 1–3 bounds (they are √(CAP · n/α)).
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    d.short_period = Ok(ModeData::Oscillatory { wn: 3.0, zeta: 0.5 });
    d.n_alpha = Ok(20.0);
    let r = row_of(&d, &m, "wn_sp");
    assert!(r.note.contains("CAP = 0.4500 1/(g·s²)"), "{}", r.note);
    assert!(r.note.contains("n/α = 20.000 g/rad"), "{}", r.note);
    for na in [0.0, -3.0, f64::NAN] {
        d.n_alpha = Ok(na);
        let r = row_of(&d, &m, "wn_sp");
        assert!(
            matches!(&r.status, Status::InsufficientData(w) if w.contains("not positive")),
            "{na}: {r:?}"
        );
    }
}

#[test]
fn flight_phase_codes_and_categories_are_the_standards() {
    // 8785C 1.4: each Flight Phase's code and its Category (A: nonterminal, rapid
    // maneuvering; B: nonterminal, gradual; C: terminal). The code is what the report
    // prints ("Flight Phase GA") and what --phase reads.
    use FlightPhase::*;
    use phugoid::choice::Choice;
    let table = [
        (Co, "CO", Category::A),
        (Ga, "GA", Category::A),
        (Wd, "WD", Category::A),
        (Ar, "AR", Category::A),
        (Rc, "RC", Category::A),
        (Rr, "RR", Category::A),
        (Tf, "TF", Category::A),
        (As, "AS", Category::A),
        (Ff, "FF", Category::A),
        (Cl, "CL", Category::B),
        (Cr, "CR", Category::B),
        (Lo, "LO", Category::B),
        (Rt, "RT", Category::B),
        (D, "D", Category::B),
        (Ed, "ED", Category::B),
        (De, "DE", Category::B),
        (Ad, "AD", Category::B),
        (To, "TO", Category::C),
        (Ct, "CT", Category::C),
        (Pa, "PA", Category::C),
        (Wo, "WO", Category::C),
        (L, "L", Category::C),
    ];
    assert_eq!(FlightPhase::ALL.len(), table.len());
    for (phase, code, category) in table {
        assert_eq!(phase.code(), code);
        assert_eq!(FlightPhase::from_name(code), Some(phase));
        assert_eq!(phase.category(), category, "{code}");
    }
}

#[test]
fn margins_of_upper_limits_and_bands_by_hand() {
    // The margin is the signed distance to the nearest edge of the achieved Level's region.
    // τ_R = 0.8 s against Table VII's ≤ 1.0 s (Category A, Class IV, Level 1): 0.2 s.
    // τ_e = 0.15 s against Table XV's Level 2 ≤ 0.20 s: 0.05 s; τ_e = 0.30 s is worse than
    // Level 3 (≤ 0.25 s) by 0.05 s: −0.05. ζ_sp = 1.2 in Table IV's 0.35–1.30: the upper
    // edge is nearer, 0.10; ζ_sp = 0.5: 0.15 from the lower edge.
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    let near = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() < 1e-12;
    d.roll_root = Ok(Some(-1.25));
    let r = row_of(&d, &m, "tau_R");
    assert_eq!(r.level, Some(Level::One));
    assert!(near(r.margin, 0.2), "{:?}", r.margin);
    for (t, level, margin) in [
        (0.15, Level::Two, 0.05),
        (0.30, Level::WorseThanThree, -0.05),
    ] {
        d.time_delay_s = Some(t);
        let r = row_of(&d, &m, "tau_e");
        assert_eq!(r.level, Some(level), "{t}");
        assert!(near(r.margin, margin), "{t}: {:?}", r.margin);
    }
    d.n_alpha = Ok(20.0);
    for (zeta, margin) in [(1.2, 0.10), (0.5, 0.15)] {
        d.short_period = Ok(ModeData::Oscillatory { wn: 3.0, zeta });
        let r = row_of(&d, &m, "zeta_sp");
        assert_eq!(r.level, Some(Level::One), "{zeta}");
        assert!(near(r.margin, margin), "{zeta}: {:?}", r.margin);
    }
}

#[test]
fn a_neutral_roll_root_has_no_time_constant() {
    // τ_R = −1/λ_R is a time constant only for λ_R < 0; a neutral roll mode (λ_R = 0) never
    // converges and is worse than Level 3, like an unstable one (Table VII's largest τ_R,
    // 10 s, is the Level 3 limit).
    let m = mission(Standard::Mil8785C, Class::IV, Category::A);
    let mut d = blank();
    for root in [0.0, 1e-9] {
        d.roll_root = Ok(Some(root));
        let r = row_of(&d, &m, "tau_R");
        assert_eq!(
            (r.level, r.measured),
            (Some(Level::WorseThanThree), None),
            "{root}"
        );
    }
    // Just stable enough: τ_R = 10 s is Level 3.
    d.roll_root = Ok(Some(-0.1));
    let r = row_of(&d, &m, "tau_R");
    assert_eq!((r.level, r.measured), (Some(Level::Three), Some(10.0)));
}

#[test]
fn class_iii_dutch_roll_provisions_of_table_vi() {
    // Table VI: "a ζ_d of 0.7 is the maximum required for Class III" — ζ_d = 0.7 exactly
    // meets the ζ_d ω_nd requirement (ω_nd = 0.45: ζω = 0.315 < 0.35); and Class III may
    // be excepted from the minimum ω_nd with procuring-activity approval. Both notes are
    // stated on the rows of Class III only.
    let mut d = blank();
    d.dutch_roll = Ok(Some(Oscillation {
        wn: 0.45,
        zeta: 0.7,
    }));
    let iii = mission(Standard::Mil8785C, Class::III, Category::A);
    let iv = mission(Standard::Mil8785C, Class::IV, Category::A);
    assert_eq!(row_of(&d, &iii, "zeta_d_wn_d").level, Some(Level::One));
    assert_eq!(row_of(&d, &iv, "zeta_d_wn_d").level, Some(Level::Two));
    assert!(
        row_of(&d, &iii, "zeta_d")
            .note
            .contains("0.7 is the maximum required for Class III")
    );
    assert!(row_of(&d, &iv, "zeta_d").note.is_empty());
    assert!(
        row_of(&d, &iii, "wn_d")
            .note
            .contains("Class III may be excepted")
    );
    assert!(row_of(&d, &iv, "wn_d").note.is_empty());
}
