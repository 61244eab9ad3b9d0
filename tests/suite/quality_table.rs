//! Every MIL-F-8785C boundary a linear model can decide, tested from the standard's rows
//! (issue #22): tests/data/mil-f-8785c-criteria.csv is the shared reference transcription of
//! the standard (shared/reference/mil-f-8785c-criteria.csv, cross-checked against several
//! published implementations), independent of `src/quality/criteria.rs`. For each row —
//! criterion, Category, Class and Level — a measured value just inside and just outside the
//! boundary is graded and the Level compared: inside, the Level is that row's or better;
//! outside, worse. Where the value reaches the assessment unchanged (ζ, ω, τ_e, dγ/dV, p
//! ratio), the boundary value itself is also graded, which decides "at least" against
//! "greater than" (the CSV's `strict` column).

use phugoid::quality::{
    Category, Class, FlightData, FlightPhase, Level, Mission, ModeData, Oscillation, Standard,
    StepRoll,
};

use crate::common::repo_path;
use crate::quality_criteria::{blank, row_of};

/// One parsed row of the reference table.
#[derive(Debug, Clone)]
struct Row {
    crit: String,
    cats: Vec<(Category, Option<FlightPhase>)>,
    classes: Vec<Class>,
    level: Level,
    min: Option<f64>,
    max: Option<f64>,
    strict: bool,
    line: usize,
}

/// Split one CSV line (double-quoted fields may hold commas).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn categories(text: &str) -> Vec<(Category, Option<FlightPhase>)> {
    text.split(',')
        .map(|c| match c.trim() {
            "A" => (Category::A, None),
            "B" => (Category::B, None),
            "C" => (Category::C, None),
            "A-COGA" => (Category::A, Some(FlightPhase::Co)),
            "C(PA)" => (Category::C, Some(FlightPhase::Pa)),
            other => panic!("category {other}"),
        })
        .collect()
}

fn classes(text: &str) -> Vec<Class> {
    if text == "all" {
        return vec![Class::I, Class::IIL, Class::IIC, Class::III, Class::IV];
    }
    text.split(',')
        .flat_map(|c| match c.trim() {
            "I" => vec![Class::I],
            "II" => vec![Class::IIL, Class::IIC],
            "II-L" => vec![Class::IIL],
            "II-C" => vec![Class::IIC],
            "III" => vec![Class::III],
            "IV" => vec![Class::IV],
            other => panic!("class {other}"),
        })
        .collect()
}

/// The rows with one Level and numeric bounds (rows such as "see sec 3.6" or "1.85 or 1.5"
/// are not single numbers and are left to their own tests).
fn rows() -> Vec<Row> {
    let text = std::fs::read_to_string(repo_path("tests/data/mil-f-8785c-criteria.csv")).unwrap();
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f = fields(line);
        let level = match f[4].as_str() {
            "1" => Level::One,
            "2" => Level::Two,
            "3" => Level::Three,
            _ => continue,
        };
        let num = |s: &str| -> Result<Option<f64>, ()> {
            if s.is_empty() {
                Ok(None)
            } else {
                s.parse().map(Some).map_err(|_| ())
            }
        };
        let (Ok(min), Ok(max)) = (num(&f[5]), num(&f[6])) else {
            continue;
        };
        out.push(Row {
            crit: f[0].clone(),
            cats: categories(&f[2]),
            classes: classes(&f[3]),
            level,
            min,
            max,
            strict: f[7] == "Y",
            line: i + 1,
        });
    }
    out
}

/// n/α floor (g/rad) of a Level's short-period requirement for this Category and Class, from
/// the table's `n_alpha` rows (none: 0).
fn n_alpha_floor(all: &[Row], cat: Category, class: Class, level: Level) -> f64 {
    all.iter()
        .filter(|r| r.crit == "n_alpha" && r.level == level)
        .filter(|r| r.cats.iter().any(|c| c.0 == cat) && r.classes.contains(&class))
        .filter_map(|r| r.min)
        .fold(0.0, f64::max)
}

/// The lowest CAP of a Level in this Category (Figures 1–3).
fn cap_floor(all: &[Row], cat: Category, level: Level) -> f64 {
    all.iter()
        .find(|r| r.crit == "CAP" && r.level == level && r.cats.iter().any(|c| c.0 == cat))
        .and_then(|r| r.min)
        .unwrap()
}

/// The measured data putting `x` on the row's quantity, the name the assessment reports it
/// under, and whether `x` reaches the grading unchanged (so the boundary value itself can be
/// tested; for T2 and τ_R, which the data carry as roots, because the round trip is exact at
/// these boundaries). `None` for criteria this table test does not drive.
fn measured(
    all: &[Row],
    row: &Row,
    cat: Category,
    class: Class,
    x: f64,
) -> Option<(FlightData, &'static str, bool)> {
    let mut d = blank();
    let exact = match row.crit.as_str() {
        "zeta_p" => {
            d.phugoid = Ok(ModeData::Oscillatory { wn: 0.1, zeta: x });
            return Some((d, "zeta_p", true));
        }
        "T2_phugoid" => {
            // T2 = −ln 2/(ζ ω_n) (8785C 6.2.1), ω_n 0.1 rad/s.
            d.phugoid = Ok(ModeData::Oscillatory {
                wn: 0.1,
                zeta: -std::f64::consts::LN_2 / (x * 0.1),
            });
            return Some((d, "zeta_p", false));
        }
        "T2_speed_divergence" => {
            d.speed_divergence = Some(std::f64::consts::LN_2 / x);
            return Some((d, "T2_speed_divergence", true));
        }
        "zeta_sp" => {
            d.short_period = Ok(ModeData::Oscillatory { wn: 3.0, zeta: x });
            d.n_alpha = Ok(20.0);
            return Some((d, "zeta_sp", true));
        }
        "CAP" => {
            // CAP = ω²/(n/α) at n/α = 50 g/rad, where every CAP bound lies above the ω floors.
            let na = 50.0;
            d.short_period = Ok(ModeData::Oscillatory {
                wn: (x * na).sqrt(),
                zeta: 0.7,
            });
            d.n_alpha = Ok(na);
            false
        }
        "wn_sp" => {
            // An n/α where the ω floor, not the CAP floor, is the boundary of this Level.
            let na = (n_alpha_floor(all, cat, class, row.level) * 1.05).max(1.0);
            let floor = row.min.unwrap();
            assert!((cap_floor(all, cat, row.level) * na).sqrt() < 0.99 * floor);
            d.short_period = Ok(ModeData::Oscillatory { wn: x, zeta: 0.7 });
            d.n_alpha = Ok(na);
            true
        }
        "n_alpha" => {
            // CAP 1.0, inside every Level's CAP band; ω = √n/α clears every ω floor.
            d.short_period = Ok(ModeData::Oscillatory {
                wn: x.sqrt(),
                zeta: 0.7,
            });
            d.n_alpha = Ok(x);
            return Some((d, "wn_sp", false));
        }
        "zeta_d" => {
            d.dutch_roll = Ok(Some(Oscillation { wn: 2.0, zeta: x }));
            return Some((d, "zeta_d", true));
        }
        "zeta_d_wn_d" => {
            // ω 2 rad/s: ζω = (x/2)·2 = x exactly, and a ζω that forgot ω would fail.
            d.dutch_roll = Ok(Some(Oscillation {
                wn: 2.0,
                zeta: x / 2.0,
            }));
            return Some((d, "zeta_d_wn_d", true));
        }
        "wn_d" => {
            d.dutch_roll = Ok(Some(Oscillation { wn: x, zeta: 0.5 }));
            return Some((d, "wn_d", true));
        }
        "tau_R" => {
            d.roll_root = Ok(Some(-1.0 / x));
            return Some((d, "tau_R", true));
        }
        "T2_spiral" => {
            d.spiral_root = Ok(Some(std::f64::consts::LN_2 / x));
            return Some((d, "T2_spiral", true));
        }
        "zeta_RS_wn_RS" => {
            d.roll_spiral = Ok(Some(Oscillation {
                wn: 2.0,
                zeta: x / 2.0,
            }));
            return Some((d, "zeta_RS_wn_RS", true));
        }
        "p_min_over_p_peak" => {
            d.step_roll = Ok(StepRoll {
                p_min_over_p_peak: x,
            });
            return Some((d, "p_min_over_p_peak", true));
        }
        "tau_e" => {
            d.time_delay_s = Some(x);
            return Some((d, "tau_e", true));
        }
        "dgamma_dV_Vomin" => {
            d.flight_path_slope = Ok(x);
            return Some((d, "dgamma_dV", true));
        }
        _ => return None,
    };
    Some((d, "wn_sp", exact))
}

fn graded(data: &FlightData, mission: &Mission, quantity: &str) -> (Level, Option<f64>) {
    let c = row_of(data, mission, quantity);
    let level = c
        .level
        .unwrap_or_else(|| panic!("{quantity} not graded: {:?}", c.status));
    (level, c.measured)
}

fn level_of(data: &FlightData, mission: &Mission, quantity: &str) -> Level {
    graded(data, mission, quantity).0
}

/// Whether a boundary value belongs to its Level. The table marks 3.2.1.1 "at least"; the
/// assessment follows Durham's quotation of the paragraph ("must be greater than 6 seconds",
/// §11.1.3), so that row is strict here.
fn strict(row: &Row) -> bool {
    row.strict || row.crit == "T2_speed_divergence"
}

#[test]
fn every_numeric_8785c_boundary_grades_as_the_standard_says() {
    let all = rows();
    let mut checked = 0;
    let mut driven = std::collections::BTreeSet::new();
    for row in &all {
        for &(cat, phase) in &row.cats {
            for &class in &row.classes {
                let mission = Mission {
                    standard: Standard::Mil8785C,
                    class,
                    category: cat,
                    phase,
                };
                let edges = [(row.min, 1.0), (row.max, -1.0)];
                for (edge, inward) in edges {
                    let Some(b) = edge else { continue };
                    let step = 1e-6 * b.abs().max(1.0);
                    let at = |x: f64| measured(&all, row, cat, class, x);
                    let Some((inside, q, exact)) = at(b + inward * step) else {
                        continue;
                    };
                    let (outside, ..) = at(b - inward * step).unwrap();
                    let ctx = format!(
                        "line {}: {} {:?} class {:?} {:?} boundary {b}",
                        row.line, row.crit, cat, class, row.level
                    );
                    let l_in = level_of(&inside, &mission, q);
                    let l_out = level_of(&outside, &mission, q);
                    assert!(l_in <= row.level, "{ctx}: inside graded {l_in:?}");
                    assert!(l_out > row.level, "{ctx}: outside graded {l_out:?}");
                    if exact {
                        // T2 = ln 2/(ln 2/T2) and τ = −1/(−1/τ) round-trip exactly for
                        // these boundaries: the graded value is the boundary itself.
                        let (on, ..) = at(b).unwrap();
                        let (l_on, measured) = graded(&on, &mission, q);
                        assert_eq!(measured, Some(b), "{ctx}");
                        assert_eq!(
                            l_on <= row.level,
                            !strict(row),
                            "{ctx}: the boundary value graded {l_on:?}"
                        );
                    }
                    driven.insert(row.crit.clone());
                    checked += 1;
                }
            }
        }
    }
    // Every criterion of the table a linear model decides, and nothing silently skipped.
    let expected = [
        "CAP",
        "T2_phugoid",
        "T2_speed_divergence",
        "T2_spiral",
        "dgamma_dV_Vomin",
        "n_alpha",
        "p_min_over_p_peak",
        "tau_R",
        "tau_e",
        "wn_d",
        "wn_sp",
        "zeta_RS_wn_RS",
        "zeta_d",
        "zeta_d_wn_d",
        "zeta_p",
        "zeta_sp",
    ];
    assert_eq!(
        driven.iter().map(String::as_str).collect::<Vec<_>>(),
        expected
    );
    assert!(checked > 300, "{checked} boundaries");
}

#[test]
fn the_dutch_roll_phi_over_beta_increment_raises_the_zeta_wn_floor() {
    // Table VI: when ω_nd²|φ/β|_d > 20 (rad/s)², the ζ_d ω_nd minimum rises by
    // 0.014, 0.009, 0.005 × (ω_nd²|φ/β| − 20) at Levels 1, 2, 3. ω_nd = 2, |φ/β| = 10:
    // ω²|φ/β| = 40, Level 1 floor 0.35 + 0.014 × 20 = 0.63 rad/s (Category A, Class IV).
    let m = Mission {
        standard: Standard::Mil8785C,
        class: Class::IV,
        category: Category::A,
        phase: None,
    };
    let mut d = blank();
    d.phi_over_beta = Some(10.0);
    let at = |zeta_wn: f64| {
        let mut d = d.clone();
        d.dutch_roll = Ok(Some(Oscillation {
            wn: 2.0,
            zeta: zeta_wn / 2.0,
        }));
        level_of(&d, &m, "zeta_d_wn_d")
    };
    assert_eq!(at(0.631), Level::One);
    assert_eq!(at(0.629), Level::Two);
    // Level 2: 0.05 + 0.009 × 20 = 0.23; Level 3: 0 + 0.005 × 20 = 0.10.
    assert_eq!(at(0.231), Level::Two);
    assert_eq!(at(0.229), Level::Three);
    assert_eq!(at(0.101), Level::Three);
    assert_eq!(at(0.099), Level::WorseThanThree);
    // At ω²|φ/β| ≤ 20 there is no increment: |φ/β| = 5 gives 20.
    d.phi_over_beta = Some(5.0);
    d.dutch_roll = Ok(Some(Oscillation {
        wn: 2.0,
        zeta: 0.351 / 2.0,
    }));
    assert_eq!(level_of(&d, &m, "zeta_d_wn_d"), Level::One);
}

#[test]
fn the_sideslip_excursion_limits_are_strict_maxima_from_the_standard() {
    // 3.3.2.4 is not graded (the k normalization and Figures 4–6 are not implemented), but
    // its adverse-sideslip limits are the bounds its row reports. From the table: Δβ/k less
    // than 6° (Category A) or 10° (B, C) at Level 1 and 15° at Level 2, strict; no Level 3.
    use phugoid::quality::criteria;
    let all: Vec<Row> = rows()
        .into_iter()
        .filter(|r| r.crit == "dbeta_over_k_adverse")
        .collect();
    assert_eq!(all.len(), 3);
    for row in &all {
        assert!(row.strict && row.min.is_none(), "line {}", row.line);
        let max = row.max.unwrap();
        let i = match row.level {
            Level::One => 0,
            Level::Two => 1,
            other => panic!("line {}: {other:?}", row.line),
        };
        for &(cat, _) in &row.cats {
            let b = criteria::sideslip_excursion_adverse_deg(cat)[i];
            let ctx = format!("line {}: {cat:?} < {max}", row.line);
            assert!(b.contains(max - 1e-6), "{ctx}");
            assert!(!b.contains(max), "{ctx}: the limit itself is outside");
            assert!(!b.contains(max + 1e-6), "{ctx}");
            for &class in &row.classes {
                let m = Mission {
                    standard: Standard::Mil8785C,
                    class,
                    category: cat,
                    phase: None,
                };
                let r = row_of(&blank(), &m, "dbeta_over_k");
                assert_eq!(r.bounds[i], format!("< {max}"), "{ctx}");
                assert_eq!(r.bounds[2], "none", "{ctx}");
            }
        }
    }
}

#[test]
fn bounds_are_reported_to_four_significant_figures() {
    // Table VI with the |φ/β| increment just above its trigger: ω_nd = 2 rad/s, |φ/β| =
    // 5.0617, ω²|φ/β| = 20.2468; the ζ_d ω_nd floors are 0.35 + 0.014 × 0.2468 = 0.3534552,
    // 0.05 + 0.009 × 0.2468 = 0.0522212 and 0.005 × 0.2468 = 0.001234 rad/s, reported as
    // "> 0.3535", "> 0.0522" and "> 1.234e-3" (four decimals would print 0.0012, two
    // figures). At |φ/β| = 5.5 (ω²|φ/β| = 22) the Level 3 floor is 0.005 × 2 = 0.01, the
    // smallest value printed with decimals. Zero prints as 0: Table VI's Level 3 ζ_d "> 0".
    let m = Mission {
        standard: Standard::Mil8785C,
        class: Class::IV,
        category: Category::A,
        phase: None,
    };
    let mut d = blank();
    d.dutch_roll = Ok(Some(Oscillation { wn: 2.0, zeta: 0.3 }));
    d.phi_over_beta = Some(5.0617);
    assert_eq!(
        row_of(&d, &m, "zeta_d_wn_d").bounds,
        ["> 0.3535", "> 0.0522", "> 1.234e-3"]
    );
    d.phi_over_beta = Some(5.5);
    assert_eq!(
        row_of(&d, &m, "zeta_d_wn_d").bounds,
        ["> 0.378", "> 0.068", "> 0.01"]
    );
    assert_eq!(row_of(&d, &m, "zeta_d").bounds[2], "> 0");
}
