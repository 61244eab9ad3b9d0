//! The spherical-Earth long-period analysis (`phugoid::orbital`) against the paper
//! (Markopoulos, Mease & Vinh, "Thrust law effects on the long-period modes of aerospace
//! craft") and against independent computations: numerical Jacobians of the nonlinear
//! equations 1–6 and 16–20, the eigen-solver, and exact error terms of the approximations.
//!
//! Run with `cargo test --test orbital -- --nocapture` to see the measured numbers.

use nalgebra::{Complex, DMatrix, Matrix3};
use phugoid::atmosphere::AtmosphereModel;
use phugoid::eigen;
use phugoid::orbital::linear::{self, Cubic, Matrix5, ModeName};
use phugoid::orbital::nonlinear;
use phugoid::orbital::sweep::{self, RootSet, Steps};
use phugoid::orbital::{self, ReferenceOrbit, ThrustLaw, Vehicle};

fn etkin() -> Vehicle {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/etkin-vehicle.toml");
    orbital::file::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"))
}

fn etkin_with(model: AtmosphereModel) -> Vehicle {
    let mut v = etkin();
    v.atmosphere = model;
    v
}

fn orbit(v: &Vehicle, h: f64) -> ReferenceOrbit {
    ReferenceOrbit::new(v, h).unwrap_or_else(|e| panic!("{h} m: {e}"))
}

/// Fourth-order central difference of `f` in component `j` with step `h`.
fn derivative<const N: usize>(
    f: &dyn Fn(&[f64; N]) -> [f64; 5],
    x0: &[f64; N],
    j: usize,
    h: f64,
) -> [f64; 5] {
    let at = |k: f64| {
        let mut x = *x0;
        x[j] += k * h;
        f(&x)
    };
    let (p2, p1, m1, m2) = (at(2.0), at(1.0), at(-1.0), at(-2.0));
    std::array::from_fn(|i| (-p2[i] + 8.0 * p1[i] - 8.0 * m1[i] + m2[i]) / (12.0 * h))
}

/// Magnitudes of the terms summed in each entry of the re-derived eq. 31 (t̂ time, divided
/// by ω like A): where terms cancel (e.g. a₁₃ = μC_D0(∂T̂/∂r̂ − σ₁) = 0 for a turbojet) the
/// rounding error of any computation scales with the terms, not with their sum. Structural
/// zeros get the largest term of their row.
fn term_scales(o: &ReferenceOrbit, v: &Vehicle, law: &ThrustLaw) -> Matrix5 {
    let (mu, s2, sig) = (o.mu, o.s * o.s, o.sigma1.abs());
    let mut m = Matrix5::zeros();
    m[(0, 0)] = mu * v.cd0 * ((law.x_u + 2.0).abs() + 2.0);
    m[(0, 1)] = 1.0;
    m[(0, 2)] = mu * v.cd0 * sig * ((law.x_r - 1.0).abs() + 1.0);
    m[(0, 3)] = mu * (v.cd0 * law.thrust_alpha.abs() + v.cd_alpha.abs());
    m[(1, 0)] = mu * v.cl0.abs() + 1.0 + s2;
    m[(1, 2)] = mu * v.cl0.abs() * sig + 2.0 + s2;
    m[(1, 3)] = mu * (v.cd0 + v.cl_alpha.abs());
    m[(2, 1)] = s2;
    m[(3, 0)] = m[(1, 0)];
    m[(3, 2)] = m[(1, 2)];
    m[(3, 3)] = m[(1, 3)];
    m[(3, 4)] = s2 * o.eta;
    m[(4, 1)] = 3.0 * o.k0.abs() / o.eta;
    m[(4, 3)] = 2.0 * mu * o.delta * v.cm_alpha.abs() + 3.0 * o.k0.abs() / o.eta;
    m[(4, 4)] = 2.0 * mu * o.delta * v.cm_q_hat.abs();
    for i in 0..5 {
        let row_max = (0..5).map(|k| m[(i, k)]).fold(0.0, f64::max);
        for j in 0..5 {
            if m[(i, j)] == 0.0 {
                m[(i, j)] = row_max;
            }
        }
    }
    m / o.omega
}

/// Entry-wise comparison: |a − n| ≤ tol · (term scale of the entry); returns the worst ratio.
fn compare(analytic: &Matrix5, numerical: &Matrix5, scales: &Matrix5, tol: f64, what: &str) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..5 {
        for j in 0..5 {
            let err = (analytic[(i, j)] - numerical[(i, j)]).abs() / scales[(i, j)];
            worst = worst.max(err);
            assert!(
                err <= tol,
                "{what}: entry ({}, {}): analytic {:.12e}, numerical {:.12e}, rel {err:.2e}",
                i + 1,
                j + 1,
                analytic[(i, j)],
                numerical[(i, j)]
            );
        }
    }
    worst
}

/// Altitudes away from the atmosphere tables' nodes and layer bases (the finite-difference
/// stencil spans ±2 steps, up to ±130 m in r).
const CHECK_ALTITUDES_M: [f64; 6] = [7_300.0, 30_500.0, 55_700.0, 97_300.0, 146_500.0, 212_700.0];

fn laws() -> Vec<ThrustLaw> {
    vec![
        ThrustLaw::ROCKET,
        ThrustLaw::TURBOJET,
        ThrustLaw {
            x_u: 0.7,
            x_r: -2.3,
            thrust_alpha: 0.4,
        },
        ThrustLaw {
            x_u: -5.0,
            x_r: 3.0,
            thrust_alpha: -1.0,
        },
    ]
}

/// Acceptance: the analytic 5×5 Jacobian (eq. 31 as re-derived) against a numerical Jacobian
/// of the non-dimensional nonlinear equations 16–20 (τ time, density ρ̂(r̂) from the
/// atmosphere itself, not from σ₁), to 1e-7.
#[test]
fn jacobian_matches_numerical_jacobian_of_eqs_16_to_20() {
    let mut worst: f64 = 0.0;
    for model in [AtmosphereModel::Ussa1962, AtmosphereModel::Ussa1976] {
        let v = etkin_with(model);
        for h in CHECK_ALTITUDES_M {
            let o = orbit(&v, h);
            for law in laws() {
                let analytic = linear::jacobian(&o, &v, &law);
                let thrust = nonlinear::linear_thrust(&o, &law);
                let f = |y: &[f64; 5]| {
                    nonlinear::rates_nondimensional(&v, &o, &thrust, y).expect("in range")
                };
                // The equilibrium is one: f(0) = 0 (to rounding).
                let f0 = f(&[0.0; 5]);
                assert!(f0.iter().all(|x| x.abs() < 1e-12), "{h}: f(0) = {f0:?}");
                // Steps: large enough that rounding in the O(1) terms that cancel in each equation
                // stays below 1e-7 of the smallest entries, small enough for the O(h⁴) stencil.
                let steps = [1e-3, 1e-2, 1e-3 / o.sigma1.abs(), 1e-2, 1e-4 / o.eta];
                let mut numerical = Matrix5::zeros();
                for (j, step) in steps.iter().enumerate() {
                    let col = derivative(&f, &[0.0; 5], j, *step);
                    for (i, c) in col.iter().enumerate() {
                        numerical[(i, j)] = *c;
                    }
                }
                worst = worst.max(compare(
                    &analytic,
                    &numerical,
                    &term_scales(&o, &v, &law),
                    1e-7,
                    &format!("{model:?} {h} m {law:?}"),
                ));
            }
        }
    }
    println!("5x5 Jacobian vs numerical Jacobian of eqs. 16-20: worst entry-wise rel {worst:.2e}");
}

/// The same in physical variables: the numerical Jacobian J of eqs. 1–3, 5, 6 (SI), with a
/// thrust whose partials are those of the law, transformed by ΔY = S Δx (S = diag(1/u₀, 1,
/// 1/r₀, 1, L/(2u₀)), eq. 24) and dτ = (ω g₀/u₀) dt (eq. 29): A = (u₀/(ω g₀)) S J S⁻¹. This
/// also checks the non-dimensionalization (eqs. 16–20) itself.
#[test]
fn jacobian_matches_numerical_jacobian_of_eqs_1_to_6() {
    let mut worst: f64 = 0.0;
    for model in [AtmosphereModel::Ussa1962, AtmosphereModel::Ussa1976] {
        let v = etkin_with(model);
        for h in CHECK_ALTITUDES_M {
            let o = orbit(&v, h);
            for law in laws() {
                let analytic = linear::jacobian(&o, &v, &law);
                let thrust_hat = nonlinear::linear_thrust(&o, &law);
                let (u0, r0, t0) = (o.speed_m_s, o.radius_m, o.thrust_per_mass_m_s2);
                let thrust = |u: f64, r: f64, a: f64| t0 * thrust_hat(u / u0, r / r0, a);
                let f =
                    |x: &[f64; 5]| nonlinear::rates_physical(&v, &o, &thrust, x).expect("in range");
                let x0 = nonlinear::equilibrium_state(&o);
                let f0 = f(&x0);
                assert!(f0[0].abs() < 1e-12 && f0[1].abs() < 1e-15 && f0[3].abs() < 1e-15);
                let scale = [1.0 / u0, 1.0, 1.0 / r0, 1.0, v.length_m / (2.0 * u0)];
                let steps = [
                    1e-3 * u0,
                    1e-2,
                    1e-3 * r0 / o.sigma1.abs(),
                    1e-2,
                    1e-4 * 2.0 * u0 / v.length_m / o.eta,
                ];
                let mut numerical = Matrix5::zeros();
                for (j, step) in steps.iter().enumerate() {
                    let col = derivative(&f, &x0, j, *step);
                    for (i, c) in col.iter().enumerate() {
                        numerical[(i, j)] = o.time_unit_s * scale[i] * c / scale[j];
                    }
                }
                worst = worst.max(compare(
                    &analytic,
                    &numerical,
                    &term_scales(&o, &v, &law),
                    1e-7,
                    &format!("physical {model:?} {h} m {law:?}"),
                ));
            }
        }
    }
    println!("5x5 Jacobian vs numerical Jacobian of eqs. 1-6: worst entry-wise rel {worst:.2e}");
}
