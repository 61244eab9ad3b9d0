//! State-feedback design by the linear–quadratic regulator (issue #15, part 2): the gain K of
//! u = −K x that minimizes J = ∫ (xᵀ Q x + uᵀ R u) dt for ẋ = A x + B u, Q = Qᵀ ≥ 0,
//! R = Rᵀ > 0, is K = R⁻¹ Bᵀ X with X the stabilizing solution of the continuous algebraic
//! Riccati equation (CARE)
//!
//! ```text
//! Aᵀ X + X A − X G X + Q = 0,     G = B R⁻¹ Bᵀ.                                  (1)
//! ```
//!
//! **Method.** X spans the stable invariant subspace of the Hamiltonian
//! H = [A −G; −Q −Aᵀ]: H [I; X] = [I; X] (A − G X), with A − G X stable (Laub 1979). That
//! subspace is found with the matrix sign function (Roberts 1971; Byers 1987): the Newton
//! iteration Z ← (c Z + (c Z)⁻¹)/2 with determinant scaling c = |det Z|^(−1/2n) converges
//! quadratically to W = sign(H), and W [I; X] = −[I; X] gives the overdetermined linear
//! system [W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁], solved by least squares (SVD). The sign
//! function needs no eigenvalue reordering; it fails exactly when H has eigenvalues on the
//! imaginary axis (a mode neither stabilizable nor detectable), which is reported. Up to two
//! Newton–Kleinman steps (Kleinman 1968: (A − G X)ᵀ X⁺ + X⁺ (A − G X) = −(Q + X G X), a
//! Lyapunov equation solved by its Kronecker form for n ≤ 24) refine X; the relative
//! residual of eq. 1 is reported.
//!
//! In Durham's convention u = K_D y + r (Fig. 12.3) the designed law is K_D = −K.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use crate::error::{Classify, ErrorKind};

/// Why a regulator could not be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// Matrices of inconsistent sizes or with non-finite entries.
    #[error("{0}")]
    Shape(String),
    /// R is not symmetric positive definite, or Q not symmetric positive semidefinite.
    #[error("{0}")]
    Weights(String),
    /// H has eigenvalues on the imaginary axis: no stabilizing solution.
    #[error(
        "no stabilizing solution of the Riccati equation: a mode at {mode} is not stabilizable \
         by the inputs or not seen by the state weights"
    )]
    NotStabilizable {
        /// The offending open-loop eigenvalue (or `the imaginary axis`).
        mode: String,
    },
    /// The sign iteration did not converge.
    #[error("the matrix-sign iteration did not converge in {iterations} iterations")]
    NoConvergence {
        /// Iterations spent.
        iterations: usize,
    },
}

impl Classify for DesignError {
    fn kind(&self) -> ErrorKind {
        match self {
            DesignError::Shape(_) | DesignError::Weights(_) => ErrorKind::Input,
            _ => ErrorKind::Analysis,
        }
    }
}

/// A linear–quadratic regulator.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Lqr {
    /// K (m × n) of u = −K x, row-major rows per input.
    pub gain: Vec<Vec<f64>>,
    /// X (n × n), the stabilizing solution of eq. 1.
    pub riccati: Vec<Vec<f64>>,
    /// ‖Aᵀ X + X A − X G X + Q‖_F / (‖Q‖_F + 2 ‖A‖_F ‖X‖_F + ‖G‖_F ‖X‖_F²).
    pub residual: f64,
    /// Sign-function iterations.
    pub iterations: usize,
    /// Newton–Kleinman refinement steps applied.
    pub refinements: usize,
    /// Eigenvalues of A − B K.
    pub closed_loop_poles: Vec<crate::modes::Root>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Relative residual of eq. 1.
fn residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let r = a.transpose() * x + x * a - x * g * x + q;
    let scale = q.norm() + 2.0 * a.norm() * x.norm() + g.norm() * x.norm_squared();
    if scale > 0.0 {
        r.norm() / scale
    } else {
        r.norm()
    }
}

/// The Lyapunov equation Fᵀ X + X F = −C, by its Kronecker form (n² unknowns).
fn lyapunov(f: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = f.nrows();
    let ft = f.transpose();
    // vec(Fᵀ X + X F) = (I ⊗ Fᵀ + Fᵀ ⊗ I) vec(X), column-major vec.
    let big = DMatrix::from_fn(n * n, n * n, |r, s| {
        let (i, j) = (r % n, r / n);
        let (k, l) = (s % n, s / n);
        let mut v = 0.0;
        if j == l {
            v += ft[(i, k)];
        }
        if i == k {
            v += ft[(j, l)];
        }
        v
    });
    let rhs = DVector::from_iterator(n * n, c.iter().map(|x| -x));
    let sol = big.lu().solve(&rhs)?;
    Some(DMatrix::from_column_slice(n, n, sol.as_slice()))
}

/// The stabilizing solution X of eq. 1 with G = B R⁻¹ Bᵀ, with the sign iterations, the
/// refinement steps and the residual.
pub fn care(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, usize, usize, f64), DesignError> {
    let n = a.nrows();
    let h = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => -g[(i, j - n)],
        (false, true) => -q[(i - n, j)],
        (false, false) => -a[(j - n, i - n)],
    });
    let mut z = h.clone();
    let mut iterations = 0;
    let mut previous = f64::INFINITY;
    let mut scaled = true;
    const MAX: usize = 100;
    loop {
        iterations += 1;
        let lu = z.clone().lu();
        let det = lu.determinant();
        let Some(inv) = lu.try_inverse() else {
            return Err(DesignError::NotStabilizable {
                mode: "the imaginary axis".into(),
            });
        };
        // Determinant scaling while far from convergence (Byers 1987), plain Newton after.
        let c = if scaled && det.is_finite() && det != 0.0 {
            det.abs().powf(-1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let next = (&z * c + inv / c) * 0.5;
        let change = (&next - &z).norm();
        let size = next.norm();
        z = next;
        if !size.is_finite() {
            return Err(DesignError::NotStabilizable {
                mode: "the imaginary axis".into(),
            });
        }
        if change <= 1e-2 * size {
            scaled = false;
        }
        // Converged, or stagnating at the rounding level once quadratic convergence is over.
        if change <= 1e-13 * size || (change <= 1e-8 * size && change >= 0.5 * previous) {
            break;
        }
        previous = change;
        if iterations >= MAX {
            return Err(DesignError::NoConvergence { iterations });
        }
    }
    // [W12; W22 + I] X = −[W11 + I; W21].
    let lhs = DMatrix::from_fn(2 * n, n, |i, j| {
        z[(i, n + j)] + if i >= n && i - n == j { 1.0 } else { 0.0 }
    });
    let rhs = DMatrix::from_fn(2 * n, n, |i, j| {
        -(z[(i, j)] + if i == j { 1.0 } else { 0.0 })
    });
    let svd = lhs.svd(true, true);
    let x = svd
        .solve(&rhs, 1e-14 * svd.singular_values.max())
        .map_err(|e| DesignError::Shape(e.to_string()))?;
    let mut x = (&x + x.transpose()) * 0.5;
    let mut refinements = 0;
    let mut res = residual(a, g, q, &x);
    if n <= 24 {
        for _ in 0..2 {
            let f = a - g * &x;
            let rhs = q + &x * g * &x;
            let Some(next) = lyapunov(&f, &rhs) else {
                break;
            };
            let next = (&next + next.transpose()) * 0.5;
            let r = residual(a, g, q, &next);
            if r.is_nan() || r >= res {
                break;
            }
            x = next;
            res = r;
            refinements += 1;
        }
    }
    Ok((x, iterations, refinements, res))
}

/// The LQR of (A, B) with weights Q (n × n) and R (m × m) (module docs).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, DesignError> {
    let (n, m) = (a.nrows(), b.ncols());
    if a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) || m == 0 {
        return Err(DesignError::Shape(format!(
            "LQR needs A n × n, B n × m, Q n × n, R m × m (got A {:?}, B {:?}, Q {:?}, R {:?})",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape()
        )));
    }
    if a.iter()
        .chain(b.iter())
        .chain(q.iter())
        .chain(r.iter())
        .any(|v| !v.is_finite())
    {
        return Err(DesignError::Shape("a matrix has a non-finite entry".into()));
    }
    let sym = |x: &DMatrix<f64>| (x - x.transpose()).norm() <= 1e-12 * x.norm().max(1e-300);
    if !sym(q) || !sym(r) {
        return Err(DesignError::Weights("Q and R must be symmetric".into()));
    }
    let Some(chol) = r.clone().cholesky() else {
        return Err(DesignError::Weights("R must be positive definite".into()));
    };
    if q.clone()
        .symmetric_eigenvalues()
        .iter()
        .any(|v| *v < -1e-12 * q.norm())
    {
        return Err(DesignError::Weights(
            "Q must be positive semidefinite".into(),
        ));
    }
    let rinv_bt = chol.solve(&b.transpose());
    let g = b * &rinv_bt;
    let (x, iterations, refinements, res) = care(a, &g, q)?;
    let k = &rinv_bt * &x;
    let acl = a - b * &k;
    let poles = crate::eigen::eigenvalues(&acl).map_err(|e| DesignError::Shape(e.to_string()))?;
    if let Some(p) = poles.iter().find(|p| p.re >= 0.0) {
        // The open-loop mode nearest the unstable closed-loop root is the culprit.
        let open = crate::eigen::eigenvalues(a).unwrap_or_default();
        let mode = open
            .iter()
            .filter(|o| o.re >= -1e-9 * a.norm())
            .min_by(|x, y| (*x - p).norm().total_cmp(&(*y - p).norm()))
            .copied()
            .unwrap_or(*p);
        return Err(DesignError::NotStabilizable {
            mode: fmt_root(mode),
        });
    }
    Ok(Lqr {
        gain: rows(&k),
        riccati: rows(&x),
        residual: res,
        iterations,
        refinements,
        closed_loop_poles: poles.into_iter().map(crate::modes::Root::from).collect(),
    })
}

fn fmt_root(c: Complex<f64>) -> String {
    if c.im == 0.0 {
        format!("{:.4}", c.re)
    } else {
        format!(
            "{:.4} {} {:.4}j",
            c.re,
            if c.im < 0.0 { '-' } else { '+' },
            c.im.abs()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_riccati_by_hand() {
        // ẋ = a x + b u, J = ∫ q x² + r u²: 2 a X − X² b²/r + q = 0,
        // X = r (a + √(a² + b² q/r))/b², K = b X/r.
        let (a, b, q, r) = (1.5, 2.0, 3.0, 0.5);
        let l = lqr(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, b),
            &DMatrix::from_element(1, 1, q),
            &DMatrix::from_element(1, 1, r),
        )
        .unwrap();
        let x = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
        assert!((l.riccati[0][0] - x).abs() < 1e-13 * x);
        assert!((l.gain[0][0] - b * x / r).abs() < 1e-12);
        assert!(l.residual < 1e-14);
    }

    #[test]
    fn double_integrator() {
        // ẍ = u, Q = I, R = 1: K = [1, √3] (the textbook result).
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let l = lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        assert!((l.gain[0][0] - 1.0).abs() < 1e-12, "{:?}", l.gain);
        assert!((l.gain[0][1] - 3f64.sqrt()).abs() < 1e-12);
        assert!(l.closed_loop_poles.iter().all(|p| p.re < 0.0));
    }

    #[test]
    fn uncontrollable_unstable_mode_is_named() {
        // ẋ₁ = x₁ (no input), ẋ₂ = −x₂ + u.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let e = lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap_err();
        assert!(matches!(e, DesignError::NotStabilizable { .. }), "{e}");
        assert_eq!(e.kind(), ErrorKind::Analysis);
        let bad_r = lqr(
            &a,
            &b,
            &DMatrix::identity(2, 2),
            &DMatrix::from_element(1, 1, -1.0),
        );
        assert!(matches!(bad_r, Err(DesignError::Weights(_))));
    }
}
