//! Least-squares polynomial fits of 1-D tabular data (Durham §6.5 and problem 6.3b:
//! `C_D = K_1 + K_2 α + K_3 α²`).
//!
//! The abscissa is first scaled to s = (x − m)/h ∈ [−1, 1] (m the midpoint, h the
//! half-range), the Vandermonde matrix V_ij = s_i^j is factored V = QR by Householder
//! reflections and R a = Qᵀy is solved by back substitution: the normal equations VᵀV a = Vᵀy
//! are never formed, so the conditioning is that of V, not its square. The coefficients
//! a_j of s are then expanded into those of x: c_k = Σ_{j≥k} a_j C(j,k) (−m)^{j−k} / h^j.
//! Fitted values and residuals use the scaled form.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Why a fit cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer points than coefficients.
    #[error(
        "a polynomial of order {order} has {} coefficients: it needs at least {} points, the data have {points}",
        order + 1,
        order + 1
    )]
    TooFewPoints {
        /// Order asked for.
        order: usize,
        /// Points available.
        points: usize,
    },
    /// The scaled Vandermonde matrix is numerically rank deficient.
    #[error("the points do not determine a polynomial of order {order} (rank-deficient fit)")]
    RankDeficient {
        /// Order asked for.
        order: usize,
    },
    /// x and y differ in length, or a value is not finite.
    #[error("fit data: {0}")]
    BadData(String),
}

impl crate::error::Classify for FitError {
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::Input
    }
}

/// A fitted polynomial p(x) = c_0 + c_1 x + … + c_N x^N and its residuals.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolynomialFit {
    /// Order N.
    pub order: usize,
    /// c_0 … c_N, coefficients of powers of x (numpy.polyfit's order reversed).
    pub coefficients: Vec<f64>,
    /// p(x_i) at the data points.
    pub fitted: Vec<f64>,
    /// y_i − p(x_i).
    pub residuals: Vec<f64>,
    /// √(Σ r_i² / n).
    pub rms_residual: f64,
    /// max |r_i|.
    pub max_abs_residual: f64,
    #[serde(skip)]
    center: f64,
    #[serde(skip)]
    half_range: f64,
    #[serde(skip)]
    scaled: Vec<f64>,
}

impl PolynomialFit {
    /// p(x), evaluated by Horner's rule in the scaled abscissa.
    pub fn eval(&self, x: f64) -> f64 {
        let s = (x - self.center) / self.half_range;
        self.scaled.iter().rev().fold(0.0, |acc, a| acc * s + a)
    }
}

/// Least-squares fit of a polynomial of order `order` to the points (x_i, y_i) (module
/// docs).
pub fn polynomial_fit(x: &[f64], y: &[f64], order: usize) -> Result<PolynomialFit, FitError> {
    if x.len() != y.len() {
        return Err(FitError::BadData(format!(
            "{} abscissae, {} values",
            x.len(),
            y.len()
        )));
    }
    if x.iter().chain(y).any(|v| !v.is_finite()) {
        return Err(FitError::BadData("a value is not finite".to_string()));
    }
    let (m, n) = (x.len(), order + 1);
    if m < n {
        return Err(FitError::TooFewPoints { order, points: m });
    }
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let center = 0.5 * (lo + hi);
    let half_range = if hi > lo { 0.5 * (hi - lo) } else { 1.0 };
    let v = DMatrix::from_fn(m, n, |i, j| ((x[i] - center) / half_range).powi(j as i32));
    let qr = v.qr();
    let r = qr.r();
    let diag_max = (0..n).map(|k| r[(k, k)].abs()).fold(0.0, f64::max);
    if (0..n).any(|k| r[(k, k)].abs() <= 1e-12 * diag_max.max(f64::MIN_POSITIVE)) {
        return Err(FitError::RankDeficient { order });
    }
    let qty = qr.q().transpose() * DVector::from_column_slice(y);
    let a = r
        .solve_upper_triangular(&qty)
        .ok_or(FitError::RankDeficient { order })?;
    let scaled: Vec<f64> = a.iter().copied().collect();
    let coefficients = expand(&scaled, center, half_range);
    let mut fit = PolynomialFit {
        order,
        coefficients,
        fitted: Vec::new(),
        residuals: Vec::new(),
        rms_residual: 0.0,
        max_abs_residual: 0.0,
        center,
        half_range,
        scaled,
    };
    fit.fitted = x.iter().map(|&xi| fit.eval(xi)).collect();
    fit.residuals = y.iter().zip(&fit.fitted).map(|(y, p)| y - p).collect();
    fit.rms_residual = (fit.residuals.iter().map(|r| r * r).sum::<f64>() / m as f64).sqrt();
    fit.max_abs_residual = fit.residuals.iter().fold(0.0, |a, r| a.max(r.abs()));
    Ok(fit)
}

/// Coefficients of x from those of s = (x − m)/h: c_k = Σ_{j≥k} a_j C(j,k) (−m)^{j−k} / h^j.
fn expand(a: &[f64], m: f64, h: f64) -> Vec<f64> {
    let n = a.len();
    let mut c = vec![0.0; n];
    for (j, aj) in a.iter().enumerate() {
        let mut binom = 1.0; // C(j, k), starting at k = 0
        for (k, ck) in c.iter_mut().enumerate().take(j + 1) {
            *ck += aj * binom * (-m).powi((j - k) as i32) / h.powi(j as i32);
            binom = binom * (j - k) as f64 / (k + 1) as f64;
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_polynomials_are_recovered() {
        // y = 2 − 3x + 0.5x² at 5 points: the fit is exact, residuals round-off.
        let x = [-5.0, 0.0, 5.0, 10.0, 25.0];
        let y: Vec<f64> = x.iter().map(|x| 2.0 - 3.0 * x + 0.5 * x * x).collect();
        let f = polynomial_fit(&x, &y, 2).unwrap();
        for (c, e) in f.coefficients.iter().zip([2.0, -3.0, 0.5]) {
            assert!((c - e).abs() < 1e-12, "{c} vs {e}");
        }
        assert!(f.max_abs_residual < 1e-12);
        assert!((f.eval(12.0) - (2.0 - 36.0 + 72.0)).abs() < 1e-12);
    }

    #[test]
    fn straight_line_by_hand() {
        // Points (0,0), (1,1), (2,1): the least-squares line is y = 1/6 + x/2
        // (Σx = 3, Σx² = 5, Σy = 2, Σxy = 3: [3 3; 3 5][c0 c1] = [2 3] → c1 = 1/2, c0 = 1/6),
        // residuals −1/6, 1/3, −1/6, RMS √((1/36 + 1/9 + 1/36)/3) = √(1/18).
        let f = polynomial_fit(&[0.0, 1.0, 2.0], &[0.0, 1.0, 1.0], 1).unwrap();
        assert!((f.coefficients[0] - 1.0 / 6.0).abs() < 1e-15);
        assert!((f.coefficients[1] - 0.5).abs() < 1e-15);
        assert!((f.residuals[1] - 1.0 / 3.0).abs() < 1e-15);
        assert!((f.rms_residual - (1.0f64 / 18.0).sqrt()).abs() < 1e-15);
        assert!((f.max_abs_residual - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn too_few_points() {
        assert!(matches!(
            polynomial_fit(&[0.0, 1.0], &[1.0, 2.0], 2),
            Err(FitError::TooFewPoints {
                order: 2,
                points: 2
            })
        ));
        assert!(polynomial_fit(&[1.0], &[4.0], 0).is_ok());
    }
}
