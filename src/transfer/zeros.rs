//! Zeros and high-frequency gain of a single-input single-output system (A, b, c, d) from
//! the state-space data, by orthogonal deflation of the system pencil — the single-input
//! case of the reduction of Emami-Naeini & Van Dooren (*Automatica* 18, 1982, "Computation
//! of zeros of linear multivariable systems"), which is what SLICOT's `AB08ND` (MATLAB's
//! `tzero`, python-control with slycot) does for any number of inputs.
//!
//! The numerator of g(s) = c (sI − A)⁻¹ b + d is the determinant of the system matrix
//!
//! ```text
//! n(s) = det [ sI − A   −b ]        (Schur complement: det(sI − A) · g(s))
//!            [   c       d ]
//! ```
//!
//! * If d ≠ 0, eliminating d gives n(s) = d · det(sI − (A − b c / d)): the zeros are the
//!   eigenvalues of A − b c/d and the high-frequency gain is d.
//! * If d = 0, a Householder reflection H (orthogonal, H = Hᵀ = H⁻¹) turns b into β e_n.
//!   In the states Hx the input drives only the last state; expanding the determinant
//!   along the input column gives n(s) = β · n'(s), where n'(s) is the numerator of the
//!   (n−1)-state system (A₁₁, a₁₂, c₁, c₂) in which the last state acts as the input. Each
//!   step lowers the order by one and raises the relative degree by one.
//!
//! Only orthogonal transformations and one final division by a "d" that passed a rank test
//! are used, so the zeros are the exact zeros of a system within a few ulps of (A, b, c, d)
//! in norm; no polynomial is formed or rooted (the coefficients of a badly scaled numerator
//! — ft/s beside rad — lose the small zeros, which is how python-control's slycot-less
//! `ss2tf` reports spurious 1e-14 coefficients). The states are first scaled by powers of
//! two (exact) to balance the system matrix [A b; c d], as SLICOT's `TB01ID` does before
//! `AB08ND`. The rank test for "d = 0" at each step uses the backward-error bound
//! 10 n ε ‖c‖ (1 + ‖A‖/β): a smaller d cannot be told from zero with the data's rounding.

use nalgebra::{Complex, DMatrix};

use crate::eigen;

/// Zeros, high-frequency gain and relative degree of one channel.
#[derive(Debug, Clone, PartialEq)]
pub struct SisoZeros {
    /// Finite zeros (conjugate pairs adjacent, Im > 0 first).
    pub zeros: Vec<Complex<f64>>,
    /// High-frequency gain K: n(s) = K Π (s − z_i). Zero when g(s) ≡ 0.
    pub gain: f64,
    /// Relative degree n − (number of zeros); `None` when g(s) ≡ 0.
    pub relative_degree: Option<usize>,
}

/// Zeros of the SISO system (A, b, c, d); see the module documentation. `Err` carries the
/// eigen-solver's failure on the final (n − r) × (n − r) matrix.
pub fn siso_zeros(
    a: &DMatrix<f64>,
    b: &[f64],
    c: &[f64],
    d: f64,
) -> Result<SisoZeros, eigen::EigenError> {
    let n = a.nrows();
    let mut a = a.clone();
    let mut b = b.to_vec();
    let mut c = c.to_vec();
    balance(&mut a, &mut b, &mut c);
    let eps = f64::EPSILON;
    let norm_c = norm(&c);
    let norm_a = a.norm();
    let mut gain = 1.0;
    let mut d = d;
    let mut m = n;
    // The first "d" is the feedthrough as given, never computed: it is zero only if it is
    // exactly zero. Later ones are c·(direction of the previous b), whose rounding error is
    // about ε ‖c‖ (1 + ‖A‖/β_prev).
    let mut first = true;
    let mut beta_prev = f64::INFINITY;
    loop {
        let beta = norm(&b[..m]);
        let d_tol = if first {
            0.0
        } else {
            10.0 * (n as f64) * eps * norm_c * (1.0 + norm_a / beta_prev)
        };
        if d.abs() > d_tol {
            gain *= d;
            if m == 0 {
                return Ok(SisoZeros {
                    zeros: Vec::new(),
                    gain,
                    relative_degree: Some(n),
                });
            }
            let z = DMatrix::from_fn(m, m, |i, j| a[(i, j)] - b[i] * c[j] / d);
            let zeros = eigen::eigenvalues(&z)?;
            return Ok(SisoZeros {
                zeros,
                gain,
                relative_degree: Some(n - m),
            });
        }
        let b_tol = if first {
            0.0
        } else {
            10.0 * (n as f64) * eps * norm_a
        };
        if m == 0 || beta <= b_tol {
            return Ok(SisoZeros {
                zeros: Vec::new(),
                gain: 0.0,
                relative_degree: None,
            });
        }
        first = false;
        beta_prev = beta;
        // Householder v with H = I − 2vvᵀ/vᵀv mapping b to σ e_m, σ = −sign(b_m) β.
        let sigma = if b[m - 1] >= 0.0 { -beta } else { beta };
        let mut v: Vec<f64> = b[..m].to_vec();
        v[m - 1] -= sigma;
        let vtv: f64 = v.iter().map(|x| x * x).sum();
        if vtv > 0.0 {
            // A ← H A H, c ← c H.
            for j in 0..m {
                let s: f64 = (0..m).map(|i| v[i] * a[(i, j)]).sum::<f64>() * 2.0 / vtv;
                for i in 0..m {
                    a[(i, j)] -= s * v[i];
                }
            }
            for i in 0..m {
                let s: f64 = (0..m).map(|j| a[(i, j)] * v[j]).sum::<f64>() * 2.0 / vtv;
                for j in 0..m {
                    a[(i, j)] -= s * v[j];
                }
            }
            let s: f64 = (0..m).map(|j| c[j] * v[j]).sum::<f64>() * 2.0 / vtv;
            for j in 0..m {
                c[j] -= s * v[j];
            }
        }
        gain *= sigma;
        // Reduced system: states 0..m−1, input = old state m−1.
        for i in 0..m - 1 {
            b[i] = a[(i, m - 1)];
        }
        d = c[m - 1];
        m -= 1;
        if m == 0 {
            b.clear();
        }
        a = a.view((0, 0), (m, m)).into_owned();
        c.truncate(m);
        b.truncate(m);
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Scale the states by powers of two, x → D⁻¹x, to balance the rows and columns of the
/// system matrix [A b; c ·] (Osborne's iteration, as in EISPACK `balanc` and SLICOT
/// `TB01ID`); exact in binary arithmetic, and invariant for zeros and gain.
fn balance(a: &mut DMatrix<f64>, b: &mut [f64], c: &mut [f64]) {
    let n = a.nrows();
    for _sweep in 0..64 {
        let mut changed = false;
        for i in 0..n {
            let mut col = c[i].abs();
            let mut row = b[i].abs();
            for j in 0..n {
                if j != i {
                    col += a[(j, i)].abs();
                    row += a[(i, j)].abs();
                }
            }
            if col == 0.0 || row == 0.0 {
                continue;
            }
            let total = col + row;
            let mut f = 1.0;
            let (mut cc, mut rr) = (col, row);
            while cc < rr / 2.0 {
                f *= 2.0;
                cc *= 2.0;
                rr /= 2.0;
            }
            while cc >= rr * 2.0 {
                f /= 2.0;
                cc /= 2.0;
                rr *= 2.0;
            }
            if cc + rr < 0.95 * total && f != 1.0 {
                changed = true;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
                b[i] /= f;
                c[i] *= f;
            }
        }
        if !changed {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_of_a_known_system() {
        // g(s) = 3 (s + 2) / ((s + 1)(s + 3)(s + 4)) in controllable canonical form.
        // Denominator s³ + 8 s² + 19 s + 12; numerator 3 s + 6.
        let a = DMatrix::from_row_slice(3, 3, &[0., 1., 0., 0., 0., 1., -12., -19., -8.]);
        let z = siso_zeros(&a, &[0., 0., 1.], &[6., 3., 0.], 0.0).unwrap();
        assert_eq!(z.relative_degree, Some(2));
        assert!((z.gain - 3.0).abs() < 1e-13);
        assert_eq!(z.zeros.len(), 1);
        assert!((z.zeros[0].re + 2.0).abs() < 1e-13);
    }

    #[test]
    fn feedthrough_and_zero_channel() {
        let a = DMatrix::from_row_slice(1, 1, &[-1.0]);
        // g = 2 + 1/(s + 1) = (2s + 3)/(s + 1).
        let z = siso_zeros(&a, &[1.0], &[1.0], 2.0).unwrap();
        assert!((z.gain - 2.0).abs() < 1e-15 && (z.zeros[0].re + 1.5).abs() < 1e-15);
        let z = siso_zeros(&a, &[0.0], &[1.0], 0.0).unwrap();
        assert_eq!((z.gain, z.relative_degree), (0.0, None));
    }
}
