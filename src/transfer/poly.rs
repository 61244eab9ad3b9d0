//! Real polynomials in s, coefficients in **descending** powers (`[1, 2.35, 10.76, …]` is
//! s⁴ + 2.35 s³ + 10.76 s² + …), as printed by Durham and returned by MATLAB's and
//! python-control's `ss2tf`.

use nalgebra::{Complex, DMatrix};

use crate::eigen;

/// The product K Π (s − r_i), expanded in real arithmetic: a real root contributes (s − r),
/// a complex pair (the root with Im > 0; its conjugate must also be in `roots` and is
/// skipped) contributes s² − 2 Re r s + |r|², so the coefficients are exactly real.
pub fn from_roots(gain: f64, roots: &[Complex<f64>]) -> Vec<f64> {
    let mut p = vec![gain];
    for r in roots {
        if r.im > 0.0 {
            p = mul(&p, &[1.0, -2.0 * r.re, r.norm_sqr()]);
        } else if r.im == 0.0 {
            p = mul(&p, &[1.0, -r.re]);
        }
    }
    p
}

/// Product of two polynomials.
pub fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Value at a complex point (Horner's rule).
pub fn eval(p: &[f64], s: Complex<f64>) -> Complex<f64> {
    p.iter().fold(Complex::new(0.0, 0.0), |acc, &c| {
        acc * s + Complex::new(c, 0.0)
    })
}

/// Drop leading coefficients whose magnitude is at most `tol` times the largest one; an
/// all-zero polynomial becomes `[0.0]`.
pub fn trim(p: &[f64], tol: f64) -> Vec<f64> {
    let big = p.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    match p.iter().position(|c| c.abs() > tol * big) {
        Some(k) if big > 0.0 => p[k..].to_vec(),
        _ => vec![0.0],
    }
}

/// Roots of a polynomial as the eigenvalues of its companion matrix (leading coefficient
/// first). Used only by the Faddeev–LeVerrier route, whose product is coefficients; the
/// default route never roots a polynomial. Returns `None` if the eigen-solver fails.
pub fn roots(p: &[f64]) -> Option<Vec<Complex<f64>>> {
    let p = trim(p, 0.0);
    let n = p.len() - 1;
    if n == 0 {
        return Some(Vec::new());
    }
    // Trailing zero coefficients are roots at the origin, exactly.
    let nz = p.iter().rev().take_while(|c| **c == 0.0).count();
    let core = &p[..p.len() - nz];
    let m = core.len() - 1;
    let mut out = Vec::with_capacity(n);
    if m > 0 {
        let c = DMatrix::from_fn(m, m, |i, j| {
            if i == 0 {
                -core[j + 1] / core[0]
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        out.extend(eigen::eigenvalues(&c).ok()?);
    }
    out.extend(std::iter::repeat_n(Complex::new(0.0, 0.0), nz));
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expands_real_and_complex_roots() {
        // 2 (s + 1)(s² + 2s + 5): roots −1, −1 ± 2j.
        let r = [
            Complex::new(-1.0, 2.0),
            Complex::new(-1.0, -2.0),
            Complex::new(-1.0, 0.0),
        ];
        assert_eq!(from_roots(2.0, &r), vec![2.0, 6.0, 14.0, 10.0]);
        let v = eval(&[2.0, 6.0, 14.0, 10.0], Complex::new(-1.0, 2.0));
        assert!(v.norm() < 1e-12);
    }

    #[test]
    fn companion_roots() {
        let mut r = roots(&[2.0, 6.0, 14.0, 10.0, 0.0]).unwrap();
        r.sort_by(|a, b| a.im.total_cmp(&b.im));
        assert!((r[0] - Complex::new(-1.0, -2.0)).norm() < 1e-12);
        assert!(r.iter().any(|z| *z == Complex::new(0.0, 0.0)));
        assert!(
            r.iter()
                .any(|z| (z - Complex::new(-1.0, 0.0)).norm() < 1e-12)
        );
    }

    #[test]
    fn trims_leading_noise() {
        assert_eq!(trim(&[1e-20, 3.0, 1.0], 1e-14), vec![3.0, 1.0]);
        assert_eq!(trim(&[0.0, 0.0], 1e-14), vec![0.0]);
    }
}
