//! The assessment: each measured quantity of [`FlightData`] against the Level bounds of
//! its criterion (MIL-F-8785C, with the MIL-STD-1797A differences), with the margin.

use super::criteria::{self, Bound, Category, Class, Level, Standard};
use super::*;

/// The best Level whose bound contains `x` (8785C 6.7.1), and the margin.
fn grade(x: f64, bounds: &[Bound; 3]) -> (Level, Option<f64>) {
    for (bound, level) in bounds.iter().zip(Level::BOUNDED) {
        if bound.contains(x) {
            return (level, bound.margin(x));
        }
    }
    (Level::WorseThanThree, bounds[2].margin(x))
}

fn describe(bounds: &[Bound; 3]) -> [String; 3] {
    [
        bounds[0].describe(),
        bounds[1].describe(),
        bounds[2].describe(),
    ]
}

struct Spec {
    paragraph: &'static str,
    requirement: String,
    quantity: &'static str,
    unit: &'static str,
}

impl Spec {
    fn new(
        paragraph: &'static str,
        requirement: &str,
        quantity: &'static str,
        unit: &'static str,
    ) -> Self {
        Spec {
            paragraph,
            requirement: requirement.to_string(),
            quantity,
            unit,
        }
    }

    fn graded(self, x: f64, bounds: [Bound; 3], note: impl Into<String>) -> CriterionResult {
        let (level, margin) = grade(x, &bounds);
        CriterionResult {
            paragraph: self.paragraph,
            requirement: self.requirement,
            quantity: self.quantity,
            unit: self.unit,
            measured: Some(x),
            bounds: describe(&bounds),
            level: Some(level),
            margin,
            status: Status::Evaluated,
            note: note.into(),
        }
    }

    fn fixed(
        self,
        measured: Option<f64>,
        bounds: [String; 3],
        level: Level,
        note: impl Into<String>,
    ) -> CriterionResult {
        CriterionResult {
            paragraph: self.paragraph,
            requirement: self.requirement,
            quantity: self.quantity,
            unit: self.unit,
            measured,
            bounds,
            level: Some(level),
            margin: None,
            status: Status::Evaluated,
            note: note.into(),
        }
    }

    fn not_evaluated(self, status: Status, bounds: [String; 3]) -> CriterionResult {
        CriterionResult {
            paragraph: self.paragraph,
            requirement: self.requirement,
            quantity: self.quantity,
            unit: self.unit,
            measured: None,
            bounds,
            level: None,
            margin: None,
            status,
            note: String::new(),
        }
    }

    fn missing(self, what: &str, bounds: [String; 3]) -> CriterionResult {
        self.not_evaluated(Status::InsufficientData(what.to_string()), bounds)
    }

    fn not_applicable(self, why: &str, bounds: [String; 3]) -> CriterionResult {
        self.not_evaluated(Status::NotApplicable(why.to_string()), bounds)
    }
}

/// Table VI note: "a ζ_d of 0.7 is the maximum required for Class III".
const CLASS_III_ZETA_D_MAX_REQUIRED: f64 = 0.7;

fn t2_of(root: f64) -> f64 {
    std::f64::consts::LN_2 / root
}

/// Evaluate every requirement the data allow.
pub fn assess(data: &FlightData, mission: &Mission) -> Assessment {
    let cat = mission.category;
    let class = mission.class;
    let mut out = Vec::new();

    // 3.2.1.1 static stability: no aperiodic speed divergence at Levels 1–2; T2 > 6 s at 3.
    {
        let spec = Spec::new(
            "3.2.1.1",
            "no aperiodic speed divergence (Level 3: T2 > 6 s)",
            "T2_speed_divergence",
            "s",
        );
        let bounds = [
            "no divergence".to_string(),
            "no divergence".to_string(),
            "> 6".to_string(),
        ];
        out.push(match data.speed_divergence {
            None => spec.fixed(
                None,
                bounds,
                Level::One,
                "no divergent real root carried by speed",
            ),
            Some(root) => {
                let t2 = t2_of(root);
                let level = if t2 > criteria::SPEED_DIVERGENCE_T2_LEVEL3_S {
                    Level::Three
                } else {
                    Level::WorseThanThree
                };
                let mut r = spec.fixed(
                    Some(t2),
                    bounds,
                    level,
                    format!("divergent root {root:.4} 1/s"),
                );
                r.margin = Some(t2 - criteria::SPEED_DIVERGENCE_T2_LEVEL3_S);
                r
            }
        });
    }

    // 3.2.1.2 phugoid.
    {
        let spec = Spec::new(
            "3.2.1.2",
            "phugoid damping (Level 3: T2 ≥ 55 s)",
            "zeta_p",
            "-",
        );
        let bounds = [
            "≥ 0.04".to_string(),
            "≥ 0".to_string(),
            "T2 ≥ 55 s".to_string(),
        ];
        out.push(match &data.phugoid {
            Err(why) => spec.missing(why, bounds),
            Ok(ModeData::Absent) => spec.missing("no phugoid mode identified in the longitudinal model", bounds),
            Ok(ModeData::Oscillatory { wn, zeta }) => {
                let z = *zeta;
                if z >= 0.0 {
                    let b = [criteria::PHUGOID_ZETA[0], criteria::PHUGOID_ZETA[1], Bound::at_least(0.0)];
                    let (level, margin) = grade(z, &b);
                    let mut r = spec.fixed(Some(z), bounds, level, "");
                    r.margin = margin;
                    r
                } else {
                    // Unstable oscillation: Level 3 if T2 = −0.693/(ζω_n) ≥ 55 s (6.2.1).
                    let t2 = -std::f64::consts::LN_2 / (z * wn);
                    let level = if t2 >= criteria::PHUGOID_T2_LEVEL3_S { Level::Three } else { Level::WorseThanThree };
                    let mut r = spec.fixed(Some(z), bounds, level, format!("unstable: T2 = {t2:.1} s"));
                    r.margin = Some(t2 - criteria::PHUGOID_T2_LEVEL3_S);
                    r
                }
            }
            Ok(ModeData::Real { .. }) => spec.not_applicable(
                "the phugoid has split into real roots: no long-period oscillation; an aperiodic speed divergence is judged by 3.2.1.1",
                bounds,
            ),
        });
    }

    // 3.2.1.3 flight-path stability, Flight Phase PA only.
    {
        let spec = Spec::new(
            "3.2.1.3",
            "flight-path stability dγ/dV at V_omin (PA)",
            "dgamma_dV",
            "deg/kt",
        );
        let b = criteria::FLIGHT_PATH_SLOPE_DEG_PER_KT;
        out.push(if mission.phase != Some(FlightPhase::Pa) {
            spec.not_applicable("applies to the powered-approach (PA) Flight Phase only", describe(&b))
        } else {
            match &data.flight_path_slope {
                Ok(slope) => spec.graded(*slope, b, "steady state after a pitch-control step at fixed throttle; assumes the reference is V_omin (the 5-kt slope check needs a second condition)"),
                Err(why) => spec.missing(why, describe(&b)),
            }
        });
    }

    // 3.2.2.1.1 short-period frequency (Figures 1–3) with n/α and CAP.
    {
        let spec = Spec::new(
            "3.2.2.1.1",
            "short-period frequency vs n/α (Figures 1–3)",
            "wn_sp",
            "rad/s",
        );
        let fig = criteria::short_period_frequency(cat, class);
        let generic = [0, 1, 2].map(|i| {
            let f = &fig[i];
            let mut s = format!("CAP {}", f.cap.describe());
            if let Some(w) = f.wn_min.min {
                s += &format!(", ω {} {w}", if f.wn_min.strict { ">" } else { "≥" });
            }
            if let Some(n) = f.n_alpha_min.min {
                s += &format!(", n/α ≥ {n}");
            }
            s
        });
        let sp = match &data.short_period {
            Ok(ModeData::Oscillatory { wn, .. }) => Ok(*wn),
            Ok(ModeData::Real { .. }) => {
                Err("the short period has split into real roots (no ω_sp): see 3.2.2.1.2")
            }
            Ok(ModeData::Absent) => Err("no short-period mode identified"),
            Err(_) => Err("no longitudinal model"),
        };
        out.push(match (sp, &data.n_alpha) {
            (Err(why), _) => spec.missing(why, generic),
            (_, Err(why)) => spec.missing(why, generic),
            // The bounds are √(CAP·n/α): a non-positive n/α (C_L_α = 0) has none.
            (Ok(_), Ok(na)) if na.is_nan() || *na <= 0.0 => spec.missing(
                &format!("n/α = {na} g/rad is not positive: the Figure 1–3 bounds need n/α > 0"),
                generic,
            ),
            (Ok(wn), Ok(na)) => {
                let na = *na;
                let cap = wn * wn / na;
                // At this n/α each Level is an interval of ω (and a floor on n/α).
                let level_bound = |f: &criteria::ShortPeriodFrequencyBound| -> Option<Bound> {
                    if !f.n_alpha_min.contains(na) {
                        return None;
                    }
                    let lo_cap = f.cap.min.map(|c| (c * na).sqrt());
                    let lo = match (lo_cap, f.wn_min.min) {
                        (Some(a), Some(b)) => Some(a.max(b)),
                        (a, b) => a.or(b),
                    };
                    let hi = f.cap.max.map(|c| (c * na).sqrt());
                    Some(Bound {
                        min: lo,
                        max: hi,
                        strict: f.wn_min.strict && lo == f.wn_min.min,
                    })
                };
                let bounds: Vec<Option<Bound>> = fig.iter().map(level_bound).collect();
                let text = [0, 1, 2].map(|i| match bounds[i] {
                    Some(b) => format!("{} (at this n/α)", b.describe()),
                    None => format!("n/α ≥ {} not met", fig[i].n_alpha_min.min.unwrap_or(0.0)),
                });
                let mut level = Level::WorseThanThree;
                let mut margin = bounds[2].and_then(|b| b.margin(wn));
                for (i, l) in Level::BOUNDED.iter().enumerate() {
                    if let Some(b) = bounds[i]
                        && b.contains(wn)
                    {
                        level = *l;
                        margin = b.margin(wn);
                        break;
                    }
                }
                let mut note = format!(
                    "n/α = {na:.3} g/rad ({}), CAP = {cap:.4} 1/(g·s²)",
                    data.n_alpha_method
                );
                if let Some(approx) = data.n_alpha_approx {
                    note += &format!("; Durham's q̄SC_Lα/W = {approx:.3} g/rad");
                }
                if fig.iter().any(|f| f.digitized) {
                    note += "; Figure 3 floors digitized (±0.02 rad/s, ±0.05 g/rad)";
                }
                CriterionResult {
                    paragraph: spec.paragraph,
                    requirement: spec.requirement,
                    quantity: spec.quantity,
                    unit: spec.unit,
                    measured: Some(wn),
                    bounds: text,
                    level: Some(level),
                    margin,
                    status: Status::Evaluated,
                    note,
                }
            }
        });
    }

    // 3.2.2.1.2 short-period damping, Table IV.
    {
        let spec = Spec::new(
            "3.2.2.1.2",
            "short-period damping ratio (Table IV)",
            "zeta_sp",
            "-",
        );
        let b = criteria::short_period_zeta(cat);
        out.push(match &data.short_period {
            Ok(ModeData::Oscillatory { zeta, .. }) => spec.graded(*zeta, b, ""),
            Ok(ModeData::Real { roots }) => {
                // Two real roots: the equivalent second-order system has ζ ≥ 1 if both are
                // stable, (s − λ1)(s − λ2) = s² + 2ζω s + ω², ζ = −(λ1+λ2)/(2√(λ1λ2)).
                if roots.len() == 2 && roots[0] < 0.0 && roots[1] < 0.0 {
                    let zeta = -(roots[0] + roots[1]) / (2.0 * (roots[0] * roots[1]).sqrt());
                    spec.graded(zeta, b, "equivalent ζ of the two real short-period roots")
                } else {
                    spec.fixed(
                        None,
                        describe(&b),
                        Level::WorseThanThree,
                        "unstable real short-period root (relaxed static stability)",
                    )
                }
            }
            Ok(ModeData::Absent) => spec.missing("no short-period mode identified", describe(&b)),
            Err(why) => spec.missing(why, describe(&b)),
        });
    }

    // 1797A CAP–ζ_sp chart (4.2.1.2), an alternative criterion: both inside the box.
    if mission.standard == Standard::Mil1797A {
        let spec = Spec::new(
            "1797A 4.2.1.2",
            "CAP–ζ_sp chart (1797A alternative)",
            "CAP",
            "1/(g s^2)",
        );
        let zb = criteria::short_period_zeta(cat);
        let cb = criteria::short_period_frequency(cat, class).map(|f| f.cap);
        let text = [0, 1, 2].map(|i| format!("CAP {}, ζ {}", cb[i].describe(), zb[i].describe()));
        out.push(match (&data.short_period, &data.n_alpha) {
            (Ok(ModeData::Oscillatory { wn, zeta }), Ok(na)) => {
                let cap = wn * wn / na;
                let level = Level::BOUNDED
                    .iter()
                    .zip(cb.iter().zip(&zb))
                    .find(|(_, (c, z))| c.contains(cap) && z.contains(*zeta))
                    .map_or(Level::WorseThanThree, |(l, _)| *l);
                let mut r = spec.fixed(Some(cap), text, level, "Category C Level 2 CAP minimum: 0.096 as in 8785C (some 1797A implementations use 0.05; unverified)");
                r.margin = None;
                r
            }
            (Ok(ModeData::Oscillatory { .. }), Err(why)) => spec.missing(why, text),
            _ => spec.missing("no oscillatory short period", text),
        });
    }

    // 3.3.1.1 Dutch roll, Table VI (strict minima), three quantities.
    {
        let minima = criteria::dutch_roll_minima(cat, class, mission.phase);
        let minima = if mission.standard == Standard::Mil1797A
            && cat == Category::A
            && class == Class::IV
            && matches!(
                mission.phase,
                Some(
                    FlightPhase::Rr
                        | FlightPhase::Tf
                        | FlightPhase::Rc
                        | FlightPhase::Ff
                        | FlightPhase::As
                )
            ) {
            // 1797A (unverified) extends the ζ_d ≥ 0.4 row to these phases (Durham Table 11.2).
            criteria::dutch_roll_minima(cat, class, Some(FlightPhase::Co))
        } else {
            minima
        };
        let dr = &data.dutch_roll;
        let zeta_b = minima.map(|m| Bound::exceeds(m.zeta));
        let wn_b = minima.map(|m| Bound::exceeds(m.wn));
        let s_zeta = Spec::new(
            "3.3.1.1",
            "Dutch roll damping ratio ζ_d (Table VI)",
            "zeta_d",
            "-",
        );
        let s_zw = Spec::new(
            "3.3.1.1",
            "Dutch roll ζ_d ω_nd with the |φ/β| increment (Table VI)",
            "zeta_d_wn_d",
            "rad/s",
        );
        let s_wn = Spec::new(
            "3.3.1.1",
            "Dutch roll frequency ω_nd (Table VI)",
            "wn_d",
            "rad/s",
        );
        match dr {
            Err(why) => {
                out.push(s_zeta.missing(why, describe(&zeta_b)));
                out.push(s_zw.missing(why, describe(&minima.map(|m| Bound::exceeds(m.zeta_wn)))));
                out.push(s_wn.missing(why, describe(&wn_b)));
            }
            Ok(None) => {
                let why = "no Dutch roll mode identified in the lateral-directional model";
                out.push(s_zeta.missing(why, describe(&zeta_b)));
                out.push(s_zw.missing(why, describe(&minima.map(|m| Bound::exceeds(m.zeta_wn)))));
                out.push(s_wn.missing(why, describe(&wn_b)));
            }
            Ok(Some(osc)) => {
                let (increment, note) = match data.phi_over_beta {
                    Some(pb) => {
                        let x = osc.wn * osc.wn * pb;
                        let inc = if x > criteria::DUTCH_ROLL_PHI_BETA_THRESHOLD {
                            criteria::DUTCH_ROLL_PHI_BETA_GAIN
                                .map(|k| k * (x - criteria::DUTCH_ROLL_PHI_BETA_THRESHOLD))
                        } else {
                            [0.0; 3]
                        };
                        (inc, format!("ω_nd²|φ/β|_d = {x:.2} (rad/s)²"))
                    }
                    None => (
                        [0.0; 3],
                        "|φ/β| unknown (needs β and φ states): increment not applied".to_string(),
                    ),
                };
                let zw_b = [0, 1, 2].map(|i| Bound::exceeds(minima[i].zeta_wn + increment[i]));
                out.push(s_zeta.graded(
                    osc.zeta,
                    zeta_b,
                    if class == Class::III {
                        "ζ_d of 0.7 is the maximum required for Class III"
                    } else {
                        ""
                    },
                ));
                let note = format!(
                    "{note}; trigger and increment per 8785C (ω² |φ/β|, 0.014/0.009/0.005), not Durham Table 11.2's ω|φ/β| and 0.004"
                );
                // Table VI: "the governing damping requirement is that yielding the larger
                // value of ζ_d, except that a ζ_d of 0.7 is the maximum required for Class
                // III" — the ζ_d ω_nd minimum asks ζ_d ≥ (ζω)_min/ω_nd, which a Class III
                // Dutch roll with ζ_d ≥ 0.7 meets at every Level.
                let mut r = s_zw.graded(osc.zeta_wn(), zw_b, note);
                if class == Class::III
                    && osc.zeta >= CLASS_III_ZETA_D_MAX_REQUIRED
                    && r.level != Some(Level::One)
                {
                    r.level = Some(Level::One);
                    r.margin = None;
                    r.note += "; Class III: ζ_d ≥ 0.7 meets it (Table VI note)";
                }
                out.push(r);
                out.push(s_wn.graded(
                    osc.wn,
                    wn_b,
                    if class == Class::III {
                        "Class III may be excepted from the ω_nd minimum with approval"
                    } else {
                        ""
                    },
                ));
            }
        }
    }

    // 3.3.1.2 roll mode.
    {
        let spec = Spec::new(
            "3.3.1.2",
            "roll-mode time constant τ_R (Table VII)",
            "tau_R",
            "s",
        );
        let b = criteria::roll_mode_tau(cat, class);
        out.push(match &data.roll_root {
            Err(why) => spec.missing(why, describe(&b)),
            Ok(None) => {
                if matches!(data.roll_spiral, Ok(Some(_))) {
                    spec.not_applicable("roll and spiral are coupled (see 3.3.1.4)", describe(&b))
                } else {
                    spec.missing("no roll mode identified", describe(&b))
                }
            }
            Ok(Some(root)) if *root < 0.0 => spec.graded(-1.0 / root, b, "τ_R = −1/λ_R"),
            Ok(Some(root)) => spec.fixed(
                None,
                describe(&b),
                Level::WorseThanThree,
                format!("unstable roll root {root:.4} 1/s"),
            ),
        });
    }

    // 3.3.1.3 spiral.
    {
        let spec = Spec::new(
            "3.3.1.3",
            "spiral time to double T2 (Table VIII)",
            "T2_spiral",
            "s",
        );
        let b = criteria::spiral_t2(cat);
        out.push(match &data.spiral_root {
            Err(why) => spec.missing(why, describe(&b)),
            Ok(None) => {
                if matches!(data.roll_spiral, Ok(Some(_))) {
                    spec.not_applicable("roll and spiral are coupled (see 3.3.1.4)", describe(&b))
                } else {
                    spec.missing("no spiral mode identified", describe(&b))
                }
            }
            Ok(Some(root)) if *root <= 0.0 => spec.fixed(
                None,
                describe(&b),
                Level::One,
                format!("stable spiral (λ = {root:.5} 1/s)"),
            ),
            Ok(Some(root)) => spec.graded(
                t2_of(*root),
                b,
                "T2 = ln 2/λ_S; 8785C splits Table VIII by Category only",
            ),
        });
    }

    // 3.3.1.4 coupled roll–spiral.
    {
        let spec = Spec::new(
            "3.3.1.4",
            "coupled roll-spiral ζ_RS ω_nRS",
            "zeta_RS_wn_RS",
            "rad/s",
        );
        let b = criteria::ROLL_SPIRAL_ZETA_WN;
        out.push(match &data.roll_spiral {
            Err(why) => spec.missing(why, describe(&b)),
            Ok(None) => spec.not_applicable("no coupled roll-spiral mode", describe(&b)),
            Ok(Some(osc)) => {
                if cat == Category::A {
                    let why = if mission.phase.is_some_and(FlightPhase::is_co_or_ga) {
                        "not permitted in CO/GA-type Flight Phases"
                    } else {
                        "not permitted for Category A (conservative reading: permitted only in Categories B and C)"
                    };
                    let mut r = spec.fixed(Some(osc.zeta_wn()), ["not permitted".into(), "not permitted".into(), "not permitted".into()], Level::WorseThanThree, why);
                    r.margin = None;
                    r
                } else {
                    spec.graded(osc.zeta_wn(), b, "")
                }
            }
        });
    }

    // 3.3.2.2 roll-rate oscillation after a step roll command.
    {
        let spec = Spec::new(
            "3.3.2.2",
            "roll-rate oscillation p_min/p_peak after a step roll command",
            "p_min_over_p_peak",
            "-",
        );
        let b2 = criteria::roll_rate_oscillation(cat);
        let b = [b2[0], b2[1], Bound::NONE];
        out.push(match &data.step_roll {
            Ok(s) => {
                let mut r = spec.graded(s.p_min_over_p_peak, b, "no Level 3 value in 8785C");
                if r.level == Some(Level::Three) {
                    r.note += "; below the Level 2 ratio";
                }
                r
            }
            Err(why) => spec.missing(why, describe(&b)),
        });
    }

    // 3.3.2.4 sideslip excursion: not implemented (needs k and the ψ_β-dependent figures).
    out.push(
        Spec::new("3.3.2.4", "sideslip excursion Δβ/k after a step roll command", "dbeta_over_k", "deg").missing(
            "not evaluated: the k normalization and the Figure 4–6 limits as functions of ψ_β are not implemented",
            describe(&{
                let a = criteria::sideslip_excursion_adverse_deg(cat);
                [a[0], a[1], Bound::NONE]
            }),
        ),
    );

    // 3.3.4 roll performance.
    {
        let spec = Spec::new(
            "3.3.4",
            "roll performance: time to the required bank angle (Tables IX)",
            "t_bank",
            "s",
        );
        out.push(match &data.roll_time {
            Err(why) => spec.missing(
                why,
                ["see Tables IXa-IXe".into(), String::new(), String::new()],
            ),
            Ok(rt) => {
                let req = &rt.requirement;
                let b = req.time_s.map(Bound::at_most);
                let mut spec = spec;
                spec.requirement = format!(
                    "roll performance: time to bank {:.0} deg (Table {})",
                    req.bank_deg, req.table
                );
                let note = format!(
                    "abrupt full roll control ({} = {:.1} deg), from wings level",
                    rt.control, rt.deflection_deg
                );
                match rt.time_s {
                    Some(t) => spec.graded(t, b, note),
                    None => spec.fixed(
                        None,
                        describe(&b),
                        Level::WorseThanThree,
                        note + "; bank angle not reached in the simulated time",
                    ),
                }
            }
        });
    }

    // 3.5.3 equivalent time delay.
    {
        let spec = Spec::new("3.5.3", "equivalent time delay (Table XV)", "tau_e", "s");
        let b = criteria::TIME_DELAY_S;
        out.push(match data.time_delay_s {
            None => spec.not_applicable(
                "the model has no time delay (bare linear model, τ = 0)",
                describe(&b),
            ),
            Some(t) => spec.graded(t, b, ""),
        });
        // The roll axis: MIL-STD-1797A 4.5.1.1 applies the same 0.10/0.20/0.25 s to the
        // equivalent roll delay τ_ep of φ/δ_a (reference notes §4, unverified).
        if let Some(t) = data.roll_time_delay_s {
            let spec = Spec::new(
                "3.5.3",
                "equivalent roll time delay τ_ep (Table XV values)",
                "tau_e_roll",
                "s",
            );
            out.push(spec.graded(t, b, "lateral equivalent system of p/δ_a"));
        }
    }

    let overall = out.iter().filter_map(|c| c.level).max();
    Assessment {
        standard: mission.standard,
        class,
        category: cat,
        phase: mission.phase,
        criteria: out,
        overall,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grading_takes_the_best_level_that_contains_the_value() {
        let b = criteria::short_period_zeta(Category::A);
        assert_eq!(grade(0.357, &b).0, Level::One);
        assert_eq!(grade(0.30, &b).0, Level::Two);
        assert_eq!(grade(0.20, &b).0, Level::Three);
        assert_eq!(grade(0.10, &b).0, Level::WorseThanThree);
        let (_, m) = grade(0.357, &b);
        assert!((m.unwrap() - 0.007).abs() < 1e-12);
    }
}
