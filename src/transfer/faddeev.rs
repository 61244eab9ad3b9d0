//! The resolvent [sI − A]⁻¹ = C(s)/d(s) by Faddeev–LeVerrier (Durham app. D, "Fedeeva's
//! algorithm"): C(s) = C₁ sⁿ⁻¹ + C₂ sⁿ⁻² + … + C_n, d(s) = sⁿ + d₁ sⁿ⁻¹ + … + d_n, with
//!
//! ```text
//! C₁ = I,   d_k = −tr(C_k A)/k,   C_{k+1} = C_k A + d_k I      (k = 1 … n)
//! ```
//!
//! and the Cayley–Hamilton check C_n A + d_n I = 0. The recursion is exact in exact
//! arithmetic and fine for the 4 × 4 models of flight dynamics, but it is not backward
//! stable (errors grow with n and with the spread of the eigenvalues), which is why it is
//! an option here, tested against the default state-space route, and not the default.

use nalgebra::DMatrix;
use serde::Serialize;

/// C(s) and d(s) of the resolvent.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolvent {
    /// C₁ … C_n (C₁ = I): the coefficient matrices of C(s), highest power first.
    pub c: Vec<DMatrix<f64>>,
    /// d(s) in descending powers, monic: [1, d₁, …, d_n].
    pub d: Vec<f64>,
    /// ‖C_n A + d_n I‖_F / (‖A‖_F ‖C_n‖_F + |d_n|): the Cayley–Hamilton residual, ≈ ε when
    /// the recursion was accurate.
    pub residual: f64,
}

impl Resolvent {
    /// The polynomial c_ij(s) (descending powers, length n).
    pub fn entry(&self, i: usize, j: usize) -> Vec<f64> {
        self.c.iter().map(|m| m[(i, j)]).collect()
    }
}

/// Faddeev–LeVerrier recursion on a square matrix (the caller checks shape and finiteness).
pub fn resolvent(a: &DMatrix<f64>) -> Resolvent {
    let n = a.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let mut c: Vec<DMatrix<f64>> = Vec::with_capacity(n);
    let mut d = vec![1.0];
    let mut ck = id.clone();
    let mut last = DMatrix::zeros(n, n);
    for k in 1..=n {
        let cka = &ck * a;
        let dk = -cka.trace() / k as f64;
        d.push(dk);
        let next = &cka + &id * dk;
        c.push(std::mem::replace(&mut ck, next));
        if k == n {
            last = cka + &id * dk;
        }
    }
    let scale = a.norm() * c.last().map_or(0.0, |m| m.norm()) + d[n].abs();
    let residual = if scale > 0.0 {
        last.norm() / scale
    } else {
        0.0
    };
    // Entries of C_k within rounding of the largest entry of C_k are structural zeros
    // (e.g. the constant of c21 = −23.0 s² − 2.64 s in Durham §10.2.2 comes out as 6e-14).
    for ck in c.iter_mut() {
        let big = ck.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let tol = 1e3 * f64::EPSILON * (n as f64) * big;
        ck.iter_mut()
            .filter(|x| x.abs() <= tol)
            .for_each(|x| *x = 0.0);
    }
    Resolvent { c, d, residual }
}

/// JSON shape of a resolvent: `numerators[i][j]` is c_ij(s), descending powers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolventJson {
    /// Model name.
    pub model: String,
    /// State names, in order.
    pub states: Vec<String>,
    /// c_ij(s), descending powers.
    pub numerators: Vec<Vec<Vec<f64>>>,
    /// d(s), descending powers.
    pub denominator: Vec<f64>,
    /// Cayley–Hamilton residual.
    pub residual: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_by_two() {
        // A = [[0, 1], [−2, −3]]: d = s² + 3s + 2, adj(sI − A) = [[s + 3, 1], [−2, s]].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]);
        let r = resolvent(&a);
        assert_eq!(r.d, vec![1.0, 3.0, 2.0]);
        assert_eq!(r.entry(0, 0), vec![1.0, 3.0]);
        assert_eq!(r.entry(0, 1), vec![0.0, 1.0]);
        assert_eq!(r.entry(1, 0), vec![0.0, -2.0]);
        assert_eq!(r.entry(1, 1), vec![1.0, 0.0]);
        assert!(r.residual < 1e-15);
    }
}
