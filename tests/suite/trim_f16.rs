//! Trim of the Stevens & Lewis F-16: the level-flight trim table 3.6-2 and the nominal trim
//! at 502 ft/s (Table 3.6-3), and the numerical linearization of the nominal trim.

use crate::common::repo_path;
use phugoid::aircraft;
use phugoid::dynamics::NonlinearModel;
use phugoid::trim::{self, TrimSpec};
use phugoid::units::FOOT;

fn f16() -> NonlinearModel {
    aircraft::load(&repo_path("aircraft/f16.toml"))
        .expect("f16 loads")
        .nonlinear
        .expect("nonlinear")
}

fn rows(path: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(repo_path(path)).expect("csv");
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

/// Table 3.6-2: wings-level trims at sea level, x_cg = 0.35, 130-800 ft/s. The book's values
/// (3 significant figures) come from an iteration-limited simplex; tolerances as stated with
/// the data (V >= 170 ft/s: throttle ±0.001, α ±0.015°, el ±0.005°; V <= 150: α ±0.05°,
/// el ±0.15°) against the book, and the exactly converged re-derivation to its printed digits.
#[test]
fn level_flight_trim_table_3_6_2() {
    let m = f16();
    let table = rows("tests/data/f16/PUBLISHED_trim_table_3_6_2_level_flight.csv");
    assert_eq!(table.len(), 16);
    let specs: Vec<TrimSpec> = table
        .iter()
        .map(|r| TrimSpec::level(r[0] * FOOT, 0.0))
        .collect();
    let results = trim::sweep(&m, &specs);
    for (r, res) in table.iter().zip(results) {
        let t = res.unwrap_or_else(|e| panic!("{} ft/s: {e}", r[0]));
        let thtl = t.controls[0];
        let alpha = t.alpha_rad.to_degrees();
        let el = t.controls[1].to_degrees();
        println!(
            "{:>4} ft/s  thtl {thtl:.4} ({:.3} book, {:.4} exact)  alpha {alpha:.4} ({} , {})  \
             el {el:.4} ({}, {})",
            r[0], r[1], r[4], r[2], r[5], r[3], r[6]
        );
        let (tol_thtl, tol_alpha, tol_el) = if r[0] >= 170.0 {
            (0.001, 0.015, 0.005)
        } else {
            (0.001, 0.05, 0.15)
        };
        assert!(
            (thtl - r[1]).abs() <= tol_thtl + 5e-4,
            "{} thtl {thtl} vs {}",
            r[0],
            r[1]
        );
        assert!(
            (alpha - r[2]).abs() <= tol_alpha,
            "{} alpha {alpha} vs {}",
            r[0],
            r[2]
        );
        assert!((el - r[3]).abs() <= tol_el, "{} el {el} vs {}", r[0], r[3]);
        // The exactly converged values, to half a unit of their last printed digit.
        // Allowance 1e-6 relative: the re-derivation's own constants (e.g. RTOD = 57.29578)
        // move α by up to 1.1e-5 deg (at 170 ft/s: ours 27.19249, printed 27.193).
        let half = |x: f64| crate::common::printed(&format!("{x}")).1 + 1e-6 * x.abs();
        assert!(
            (thtl - r[4]).abs() <= half(r[4]),
            "{} thtl {thtl} vs exact {}",
            r[0],
            r[4]
        );
        assert!(
            (alpha - r[5]).abs() <= half(r[5]),
            "{} alpha {alpha} vs exact {}",
            r[0],
            r[5]
        );
        assert!(
            (el - r[6]).abs() <= half(r[6]),
            "{} el {el} vs exact {}",
            r[0],
            r[6]
        );
        // Wings level, symmetric, converged.
        assert!(
            t.beta_rad.abs() < 1e-9 && t.controls[2].abs() < 1e-9 && t.controls[3].abs() < 1e-9
        );
        assert!(
            t.residuals.iter().all(|r| r.value.abs() < 1e-9),
            "{:?}",
            t.residuals
        );
    }
}

/// Table 3.6-3: nominal trim at V = 502 ft/s, h = 0, x_cg = 0.35: thtl = 0.1385,
/// el = −0.7588°, α = 0.03691 rad (exactly converged 0.13856, −0.75864°, 0.036940 rad).
#[test]
fn nominal_trim_502_ft_s() {
    let m = f16();
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).expect("trims");
    let (thtl, el, alpha) = (t.controls[0], t.controls[1].to_degrees(), t.alpha_rad);
    println!("502 ft/s: thtl {thtl:.6} el {el:.6} deg alpha {alpha:.7} rad");
    crate::common::assert_printed("thtl (exact)", thtl, "0.13856", 0.0);
    crate::common::assert_printed("el (exact)", el, "-0.75864", 0.0);
    crate::common::assert_printed("alpha (exact)", alpha, "0.036940", 0.0);
    // The book's simplex values to their 4 significant figures, plus its stated accuracy.
    crate::common::assert_printed("thtl (book)", thtl, "0.1385", 1e-4);
    crate::common::assert_printed("el (book)", el, "-0.7588", 5e-4);
    crate::common::assert_printed("alpha (book)", alpha, "0.03691", 5e-5);
    // Level flight: θ = α, γ = 0, n = L/W close to 1 (thrust carries a little weight).
    assert!((t.pitch_rad - t.alpha_rad).abs() < 1e-10 && t.gamma_rad.abs() < 1e-10);
}

#[test]
fn nominal_trim_linearization_is_accurate_and_decoupled() {
    let m = f16();
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).expect("trims");
    let lin = trim::linearize::linearize(&m, &t.state, &t.controls).expect("linearizes");
    assert!(lin.accuracy < 1e-6, "accuracy {}", lin.accuracy);
    // Longitudinal and lateral blocks couple only through the engine's angular momentum:
    // ∂q̇/∂r = −HX/Iyy and ∂ṙ/∂q = Ixx HX/(Ixx Izz − Ixz²) (eq. 7.3 with h_E).
    let a = &lin.full.a;
    let (hx, b) = (m.engine_momentum_kg_m2_s, &m.body);
    let id = b.ixx_kg_m2 * b.izz_kg_m2 - b.ixz_kg_m2 * b.ixz_kg_m2;
    let (qr, rq) = (a[(4, 5)], a[(5, 4)]);
    assert!(
        (qr + hx / b.iyy_kg_m2).abs() < 1e-8 * (hx / b.iyy_kg_m2),
        "{qr}"
    );
    assert!(
        (rq - b.ixx_kg_m2 * hx / id).abs() < 1e-8 * (b.ixx_kg_m2 * hx / id),
        "{rq}"
    );
    let mut no_hx = m.clone();
    no_hx.engine_momentum_kg_m2_s = 0.0;
    let lin0 = trim::linearize::linearize(&no_hx, &t.state, &t.controls).expect("linearizes");
    assert!(
        trim::linearize::coupling(&lin0.full) < 1e-9,
        "{}",
        trim::linearize::coupling(&lin0.full)
    );
    // Independent check of one entry: ∂q̇/∂elevator = q̄ S c̄ ∂Cm/∂el / Iyy with ∂Cm/∂el from
    // the Cm table between el = −12° and 0° at α = 2.117°: ((−0.009 − 0.107) + t_α(...))/12° .
    let lon = trim::linearize::blocks(&m, &lin.full).longitudinal;
    let a_deg = t.alpha_rad.to_degrees();
    let ta = a_deg / 5.0;
    let cm_el_per_deg = ((1.0 - ta) * (-0.009 - 0.107) + ta * (-0.005 - 0.110)) / 12.0;
    let g = &m.geometry;
    let expected =
        t.qbar_pa * g.wing_area_m2 * g.chord_m * cm_el_per_deg.to_degrees() / m.body.iyy_kg_m2;
    let ours = lon.b[(2, 1)];
    assert!(
        (ours - expected).abs() < 1e-6 * expected.abs(),
        "{ours} vs {expected}"
    );
}

/// The engine's power state is part of the longitudinal block, through which the throttle
/// acts. By hand at 502 ft/s, sea level (pow = cpow = 9.0 % < 50, so RTAU(0) = 1 s⁻¹ and
/// ṗow = cpow − pow): ∂ṗow/∂pow = −1 s⁻¹, ∂ṗow/∂thtl = 64.94 %/unit (TGEAR slope), and
/// ∂u̇/∂pow = (T_mil − T_idle)/(50 m) with the tables interpolated at Mach 0.4495:
/// idle 60 + (−1020 − 60) t, mil 12610 + (12640 − 12610) t, t = (M − 0.4)/0.2.
#[test]
fn engine_state_in_the_longitudinal_block() {
    let m = f16();
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).expect("trims");
    let lin = trim::linearize::linearize(&m, &t.state, &t.controls).expect("linearizes");
    let lon = trim::linearize::blocks(&m, &lin.full).longitudinal;
    assert_eq!(lon.states[4].name, "f100_power");
    assert!((lon.a[(4, 4)] + 1.0).abs() < 1e-8, "{}", lon.a[(4, 4)]);
    assert!((lon.b[(4, 0)] - 64.94).abs() < 1e-6, "{}", lon.b[(4, 0)]);
    let tm = (t.mach - 0.4) / 0.2;
    let idle = 60.0 + (-1020.0 - 60.0) * tm;
    let mil = 12610.0 + (12640.0 - 12610.0) * tm;
    let mass_slug = 20500.0 / 32.17;
    let expected = (mil - idle) / 50.0 / mass_slug; // ft/s² per percent
    let ours = lon.a[(0, 4)] / FOOT;
    assert!(
        (ours - expected).abs() < 1e-7 * expected,
        "{ours} vs {expected}"
    );
}

/// Symmetric trims give the longitudinal/lateral pair; a turn couples them (full model).
#[test]
fn trim_models_decouple_only_when_symmetric() {
    use phugoid::units::UnitSystem;
    let m = f16();
    let level = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).expect("trims");
    let lm = trim::linearize::trim_models(
        &m,
        &level,
        trim::linearize::Shape::Blocks,
        UnitSystem::Imperial,
    )
    .expect("lin");
    assert_eq!(lm.models.len(), 2);
    assert_eq!(lm.models[0].states[1].name, "alpha");
    assert_eq!(lm.models[1].states[0].name, "beta");
    let mut spec = TrimSpec::level(502.0 * FOOT, 10_000.0 * FOOT);
    spec.bank_rad = Some(60f64.to_radians());
    let turn = trim::trim(&m, &spec).expect("trims");
    let tm = trim::linearize::trim_models(
        &m,
        &turn,
        trim::linearize::Shape::Blocks,
        UnitSystem::Imperial,
    )
    .expect("lin");
    assert_eq!(tm.models.len(), 1);
    assert_eq!(tm.models[0].n_states(), 13);
    let lin = trim::linearize::linearize(&m, &turn.state, &turn.controls).expect("lin");
    assert!(
        tm.coupling > 1e-2 && lin.accuracy < 1e-6,
        "{} {}",
        tm.coupling,
        lin.accuracy
    );
    // The presented model is the halved-step Jacobian of the accuracy estimate, exactly.
    let full = trim::linearize::jacobian_model(&m, &turn.state, &turn.controls).expect("lin");
    assert_eq!(full.a, lin.full.a);
    assert_eq!(full.b, lin.full.b);
}

/// The linearization does not difference the north and east columns (flat Earth): the
/// equations of motion must not read those positions. Moving the airplane 100 km leaves
/// every state derivative unchanged, bit for bit, and the columns are zero.
#[test]
fn state_derivatives_do_not_depend_on_north_and_east() {
    use phugoid::dynamics::{EAST, NORTH};
    let m = f16();
    let mut spec = TrimSpec::level(502.0 * FOOT, 10_000.0 * FOOT);
    spec.bank_rad = Some(30f64.to_radians());
    let t = trim::trim(&m, &spec).expect("trims");
    let base = m.evaluate(&t.state, &t.controls).expect("evaluates").xdot;
    for (j, d) in [(NORTH, 1e5), (EAST, -1e5)] {
        let mut x = t.state.clone();
        x[j] += d;
        assert_eq!(m.evaluate(&x, &t.controls).expect("evaluates").xdot, base);
    }
    let lin = trim::linearize::jacobian_model(&m, &t.state, &t.controls).expect("lin");
    for j in [NORTH, EAST] {
        assert!(lin.a.column(j).iter().all(|&v| v == 0.0));
    }
    // ψ still moves the position rates (eq. 7.5): ∂(east rate)/∂ψ = north rate ≈ V at ψ = 0.
    let v = 502.0 * FOOT;
    assert!((lin.a[(EAST, phugoid::dynamics::PSI)] - v).abs() < 0.01 * v);
}
