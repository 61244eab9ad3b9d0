//! Property tests (proptest, case counts as in `fuzz.rs`: `PHUGOID_FUZZ_CASES` scales them):
//! every transfer function equals C(sI − A)⁻¹B + D at random s; eigenvectors reconstruct A;
//! linearizing a trimmed derivative model returns the file's matrices; unit round trips
//! are exact (within a few ulps where a conversion multiplies and divides).

use nalgebra::{Complex, DMatrix};
use phugoid::aircraft::{self, DerivativeAircraft, Model};
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::{self, Method, Options, Output};
use phugoid::units::{Dimension, Quantity, UnitSystem, parse_in_unit, units_of};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::common::repo_path;
use crate::fuzz::{Shape, cases, config, matrix};

/// A well-conditioned stable model: A = M − (n + 1) I with |M_ij| ≤ 1, so every eigenvalue
/// has Re λ < −1 (Gershgorin), with random B, C and D.
#[derive(Debug, Clone)]
struct Plant {
    n: usize,
    m: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
}

fn plant() -> impl Strategy<Value = Plant> {
    (1..=8usize, 1..=3usize).prop_flat_map(|(n, m)| {
        (
            proptest::collection::vec(-1.0..1.0f64, n * n),
            proptest::collection::vec(-2.0..2.0f64, n * m),
            proptest::collection::vec(-2.0..2.0f64, n),
            prop_oneof![Just(0.0), -2.0..2.0f64],
        )
            .prop_map(move |(a, b, c, d)| Plant { n, m, a, b, c, d })
    })
}

fn state_space(p: &Plant) -> StateSpace {
    let shift = p.n as f64 + 1.0;
    let mut a = DMatrix::from_row_slice(p.n, p.n, &p.a);
    for i in 0..p.n {
        a[(i, i)] -= shift;
    }
    StateSpace {
        name: "plant".to_string(),
        states: (1..=p.n)
            .map(|i| Signal::new(&format!("x{i}"), "1"))
            .collect(),
        inputs: (1..=p.m)
            .map(|j| Signal::new(&format!("u{j}"), "1"))
            .collect(),
        a,
        b: DMatrix::from_row_slice(p.n, p.m, &p.b),
        time_unit: "s".to_string(),
        outputs: Vec::new(),
    }
}

/// c (sI − A)⁻¹ b_j + d by a complex LU solve.
fn direct(ss: &StateSpace, c: &[f64], d: f64, j: usize, s: Complex<f64>) -> Complex<f64> {
    let n = ss.n_states();
    let m = DMatrix::from_fn(n, n, |i, k| {
        let eye = if i == k { s } else { Complex::new(0.0, 0.0) };
        eye - Complex::new(ss.a[(i, k)], 0.0)
    });
    let b = DMatrix::from_fn(n, 1, |i, _| Complex::new(ss.b[(i, j)], 0.0));
    let x = m
        .lu()
        .solve(&b)
        .expect("sI − A is invertible off the spectrum");
    (0..n).map(|i| x[i] * c[i]).sum::<Complex<f64>>() + d
}

fn horner(p: &[f64], s: Complex<f64>) -> Complex<f64> {
    p.iter().fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
}

proptest! {
    #![proptest_config(config(cases(128)))]

    /// g(s) of every channel, factored (K Π(s − z)/Π(s − p)) and as n(s)/d(s), equals
    /// C(sI − A)⁻¹B + D at a random s, by both methods.
    #[test]
    fn transfer_functions_equal_the_resolvent(
        p in plant(),
        sigma in -0.5..1.0f64,
        omega in -5.0..5.0f64,
    ) {
        let ss = state_space(&p);
        let mut d = vec![0.0; p.m];
        d[0] = p.d;
        let custom = Output {
            signal: Signal::new("y", "1"),
            c: p.c.clone(),
            d,
            definition: "c x + d u".to_string(),
        };
        let mut outputs = transfer::state_outputs(&ss);
        outputs.push(custom);
        let inputs: Vec<usize> = (0..p.m).collect();
        let s = Complex::new(sigma, omega);
        // |s − λ| ≥ 1.5: the resolvent is bounded, so an absolute error relative to the
        // channel's size ‖c‖‖b‖ + |d| measures the accuracy.
        for (method, tol) in [(Method::StateSpace, 1e-9), (Method::Faddeev, 1e-6)] {
            let opts = Options { method, ..Options::default() };
            let set = transfer::transfer_functions(&ss, &inputs, &outputs, &opts)
                .map_err(|e| TestCaseError::fail(format!("{method:?}: {e}")))?;
            for f in &set.functions {
                let o = outputs.iter().find(|o| o.signal.name == f.output.name).unwrap();
                let j = ss.inputs.iter().position(|u| u.name == f.input.name).unwrap();
                let want = direct(&ss, &o.c, o.d[j], j, s);
                let nb: f64 = (0..p.n).map(|i| ss.b[(i, j)].powi(2)).sum::<f64>().sqrt();
                let nc: f64 = o.c.iter().map(|x| x * x).sum::<f64>().sqrt();
                let scale = nb * nc + o.d[j].abs() + want.norm();
                let mut factored = Complex::new(f.gain, 0.0);
                for z in &f.zeros {
                    factored *= s - z.complex();
                }
                for q in &f.poles {
                    factored /= s - q.complex();
                }
                let ratio = horner(&f.numerator, s) / horner(&f.denominator, s);
                for (how, got) in [("factored", factored), ("n/d", ratio)] {
                    prop_assert!(
                        (got - want).norm() <= tol * scale,
                        "{method:?} {how} {}/{}: {got} vs {want} (scale {scale:.2e})",
                        f.output.name,
                        f.input.name
                    );
                }
                if sigma == 0.0 {
                    continue;
                }
                let jw = transfer::freq::evaluate(f, omega);
                let want = direct(&ss, &o.c, o.d[j], j, Complex::new(0.0, omega));
                prop_assert!((jw - want).norm() <= tol * (scale + want.norm()));
            }
        }
    }
}

/// A random matrix for the eigenvector property: dense, Jordan or repeated structure with
/// finite entries of ordinary size.
fn eigen_case() -> impl Strategy<Value = (usize, Shape)> {
    (1..=12usize).prop_flat_map(|n| {
        let nn = n * n;
        let shape = prop_oneof![
            3 => proptest::collection::vec(-10.0..10.0f64, nn).prop_map(Shape::Dense),
            1 => (-5.0..5.0f64, proptest::collection::vec(-2.0..2.0f64, nn))
                .prop_map(|(lambda, t)| Shape::Jordan { lambda, t }),
            1 => (proptest::collection::vec(-3.0..3.0f64, 1..3),
                  proptest::collection::vec(-2.0..2.0f64, nn))
                .prop_map(|(values, t)| Shape::Repeated { values, t }),
            1 => (-3.0..3.0f64).prop_map(|a| Shape::Companion { a }),
        ];
        (Just(n), shape)
    })
}

proptest! {
    #![proptest_config(config(cases(256)))]

    /// A v = λ v for every computed pair, to a residual ‖Av − λv‖∞ ≤ 1000 n ε ‖A‖∞ ‖v‖∞
    /// (backward stability: it holds for defective matrices too, whose eigenvectors are
    /// ill-conditioned but still satisfy the equation of a nearby matrix).
    #[test]
    fn eigenvectors_reconstruct_a((n, shape) in eigen_case()) {
        let a = matrix(n, &shape);
        let e = phugoid::eigen::eigen(&a)
            .map_err(|err| TestCaseError::fail(format!("{err} on {a}")))?;
        prop_assert_eq!(e.values.len(), n);
        let residual = e.residual(&a);
        prop_assert!(
            residual <= 1000.0 * n as f64 * f64::EPSILON,
            "residual {residual:.2e} on {a}"
        );
        // The trace is the sum of the eigenvalues.
        let sum: Complex<f64> = e.values.iter().sum();
        let norm: f64 = a.iter().map(|x| x.abs()).sum();
        prop_assert!((sum.re - a.trace()).abs() <= 1e-9 * norm.max(1.0));
        prop_assert!(sum.im.abs() <= 1e-9 * norm.max(1.0));
    }
}

fn derivative_aircraft(path: &str) -> DerivativeAircraft {
    let ac = aircraft::load(&repo_path(path)).expect("loads");
    let Model::Derivatives(d) = ac.model else {
        panic!("derivative model")
    };
    *d
}

#[track_caller]
fn matrices_close(
    what: &str,
    ours: &DMatrix<f64>,
    file: &DMatrix<f64>,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(ours.shape(), file.shape(), "{}", what);
    for i in 0..ours.nrows() {
        let scale = file.row(i).iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for j in 0..ours.ncols() {
            let (a, b) = (ours[(i, j)], file[(i, j)]);
            // 1e-6 relative, with a floor of 1e-9 of the row's largest entry: a zero of the
            // file comes out of the central-difference Jacobian as ~1e-11 of the row scale
            // (its rounding error, ε^(2/3)), which 1e-12 (the old floor) did not allow.
            prop_assert!(
                (a - b).abs() <= (1e-6 * b.abs()).max(1e-9 * scale),
                "{what}[{i}][{j}]: trimmed and linearized {a:.9e}, from the file {b:.9e}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(cases(32)))]

    /// A derivative model with its stability derivatives scaled at random (×0.5 to ×2),
    /// made exactly steady at its reference (C_L = C_W), used as a global nonlinear model,
    /// trimmed in level flight at the reference and linearized numerically: the matrices of
    /// Durham's linear model of the file (eqs. 8.11–8.12), to 1e-6 relative.
    #[test]
    fn linearizing_a_trimmed_linear_model_returns_it(
        twin in any::<bool>(),
        k in proptest::collection::vec(0.5..2.0f64, 10),
    ) {
        use phugoid::trim::{self, TrimSpec};
        let file = if twin { "aircraft/twin-engine.toml" } else { "aircraft/a4-skyhawk.toml" };
        let mut ac = derivative_aircraft(file);
        let d = &mut ac.derivatives;
        for (x, f) in [
            &mut d.cm_alpha, &mut d.cm_q, &mut d.cl_alpha, &mut d.cm_alpha_dot,
            &mut d.c_roll_beta, &mut d.cn_beta, &mut d.c_roll_p, &mut d.cn_r,
            &mut d.cy_beta, &mut d.cn_p,
        ]
        .into_iter()
        .zip(&k)
        {
            *x *= f;
        }
        let r = &ac.reference;
        ac.reference.cl = ac.mass.mass_kg * phugoid::units::G0
            / (r.dynamic_pressure_pa() * ac.geometry.wing_area_m2);
        let model = aircraft::from_derivatives(&ac).expect("model");
        let analytic = phugoid::linear::linearize(&ac)
            .map_err(|e| TestCaseError::reject(e.to_string()))?;
        let spec = TrimSpec::level(ac.reference.airspeed_m_s, ac.reference.altitude_m);
        let t = trim::trim(&model, &spec).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(t.alpha_rad.abs() < 1e-8, "the reference is the trim: α = {}", t.alpha_rad);
        let lin = trim::linearize::linearize(&model, &t.state, &t.controls)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let ours = trim::linearize::blocks(&model, &lin.full);
        matrices_close("long A", &ours.longitudinal.a, &analytic.longitudinal.a)?;
        matrices_close("lat A", &ours.lateral.a, &analytic.lateral.a)?;
        matrices_close("lat B", &ours.lateral.b, &analytic.lateral.b)?;
        let nb = analytic.longitudinal.b.ncols();
        let ours_b = ours
            .longitudinal
            .b
            .columns(ours.longitudinal.b.ncols() - nb, nb)
            .into_owned();
        matrices_close("long B", &ours_b, &analytic.longitudinal.b)?;
    }
}

/// Every spelling the quantity grammar documents, by dimension (src/units/quantity.rs).
const SPELLINGS: &[(Dimension, &[&str])] = &[
    (
        Dimension::Length,
        &[
            "m", "meter", "meters", "metre", "metres", "km", "ft", "feet", "foot", "in", "inch",
            "inches", "nmi",
        ],
    ),
    (
        Dimension::Speed,
        &[
            "m/s", "mps", "km/h", "kph", "kmh", "ft/s", "fps", "ft/sec", "kt", "kts", "kn", "knot",
            "knots", "mph",
        ],
    ),
    (
        Dimension::Acceleration,
        &["m/s^2", "m/s2", "ft/s^2", "ft/s2", "g", "g0"],
    ),
    (Dimension::Mass, &["kg", "slug", "slugs", "lbm"]),
    (Dimension::Force, &["n", "newton", "newtons", "lbf", "lb"]),
    (
        Dimension::Angle,
        &["deg", "°", "degree", "degrees", "rad", "radian", "radians"],
    ),
    (Dimension::AngularRate, &["deg/s", "°/s", "dps", "rad/s"]),
    (
        Dimension::Time,
        &[
            "s", "sec", "secs", "second", "seconds", "ms", "min", "h", "hr", "hour", "hours",
        ],
    ),
    (Dimension::Frequency, &["hz"]),
    (Dimension::Dimensionless, &["%", "percent"]),
];

#[test]
fn the_spelling_list_covers_every_canonical_unit() {
    for (dim, names) in SPELLINGS {
        for canonical in units_of(*dim) {
            assert!(
                names.contains(&canonical),
                "{canonical} missing for {dim:?}"
            );
        }
    }
}

fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

proptest! {
    #![proptest_config(config(cases(256)))]

    /// For every unit label and spelling (any case, with or without a space): the number
    /// parses back exactly; its SI value is the number times the unit's factor (the same
    /// value through the canonical spelling); converting to the same unit is within 2 ulps
    /// (one multiplication and one division); SI → system → SI is within 2 ulps.
    #[test]
    fn unit_round_trips(
        mantissa in -10.0..10.0f64,
        exponent in -200i32..200,
        upper in any::<bool>(),
        space in any::<bool>(),
    ) {
        let x = mantissa * 10f64.powi(exponent);
        for (dim, names) in SPELLINGS {
            let canonical = units_of(*dim);
            for name in *names {
                let label = if upper { name.to_uppercase() } else { name.to_string() };
                let text = format!("{x}{}{label}", if space { " " } else { "" });
                let q = Quantity::parse(&text).map_err(|e| TestCaseError::fail(format!("{text}: {e}")))?;
                prop_assert_eq!(q.value.to_bits(), x.to_bits(), "{}", text);
                let si = q.to_si(*dim, UnitSystem::Si).expect("same dimension");
                // The canonical spelling of the same unit gives the same SI value.
                let same = canonical.iter().find(|c| {
                    Quantity::parse(&format!("1{c}")).unwrap().to_si(*dim, UnitSystem::Si).unwrap()
                        == Quantity::parse(&format!("1{name}")).unwrap().to_si(*dim, UnitSystem::Si).unwrap()
                });
                let c = same.expect("a canonical spelling with the same factor");
                let via = Quantity::parse(&format!("{x}{c}")).unwrap().to_si(*dim, UnitSystem::Si).unwrap();
                prop_assert_eq!(si.to_bits(), via.to_bits(), "{} vs {}{}", text, x, c);
                let back = parse_in_unit(&text, c).map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert!(ulps(back, x) <= 2, "{text} in {c}: {back:e}");
            }
        }
        for system in [UnitSystem::Si, UnitSystem::Imperial] {
            for dim in [Dimension::Length, Dimension::Speed, Dimension::Mass, Dimension::Force,
                        Dimension::Density, Dimension::Inertia, Dimension::Acceleration] {
                let back = system.value_to_si(system.value_from_si(x, dim), dim);
                prop_assert!(ulps(back, x) <= 2, "{system:?} {dim:?}: {x:e} → {back:e}");
            }
        }
    }
}
