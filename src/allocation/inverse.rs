//! Generalized inverses (Durham §13.3.4, §13.3.6).
//!
//! * Pseudo-inverse P = Bᵀ(BBᵀ)⁻¹ (eq. 13.44), minimum ‖u‖₂ with B u = d; weighted,
//!   P_W = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹ (eq. 13.45), minimum uᵀWu. Limits are not considered.
//! * Clipping: P_W d with each surface clipped to its limits (what PX4's allocator does
//!   before its desaturation logic). The moment produced generally differs from d in size
//!   *and* direction (Durham's m_Sat example).
//! * Cascaded generalized inverse (CGI, redistributed pseudo-inverse): apply the
//!   pseudo-inverse of the free surfaces to the moment still missing; surfaces beyond a
//!   limit are set at that limit and removed (their columns deleted from B); repeat until
//!   nothing is violated or no surface is free. The free set's pseudo-inverse is the
//!   minimum-norm inverse when it has more columns than rows, the inverse when square, and
//!   the least-squares inverse (BᵀB)⁻¹Bᵀ of eq. 13.59 when it has fewer, all as
//!   B_Fᵀ(B_F B_Fᵀ)⁺ with a thresholded m × m pseudo-inverse.

use super::Workspace;
use super::linalg::{dot, gram, mul, sym_pinv};

/// P_W as n rows (row j: surface j), each an m-vector padded to 3.
pub fn weighted_pinv(columns: &[[f64; 3]], weights: Option<&[f64]>, m: usize) -> Vec<[f64; 3]> {
    let g = gram(columns, weights, m);
    let gi = sym_pinv(&g, m);
    columns
        .iter()
        .enumerate()
        .map(|(j, c)| {
            let s = weights.map_or(1.0, |w| 1.0 / w[j]);
            let r = mul(&gi, c, m); // G⁻¹ symmetric: row j of P is s b_jᵀ G⁻¹
            [s * r[0], s * r[1], s * r[2]]
        })
        .collect()
}

/// u = P d.
pub fn apply(pinv: &[[f64; 3]], d: &[f64; 3], u: &mut [f64]) {
    for (x, row) in u.iter_mut().zip(pinv) {
        *x = dot(row, d);
    }
}

/// The cascaded generalized inverse; returns the number of pseudo-inverse solutions.
pub fn cgi(
    columns: &[[f64; 3]],
    m: usize,
    d: &[f64; 3],
    lo: &[f64],
    hi: &[f64],
    u: &mut [f64],
    ws: &mut Workspace,
) -> usize {
    ws.state.iter_mut().for_each(|s| *s = 0);
    cascade(columns, m, d, lo, hi, u, &mut ws.state)
}

/// The cascade from a given state: `state[j]` is −1 or +1 for a surface already at its
/// lower or upper limit (its position in `u`), 0 for a free one. Returns the number of
/// pseudo-inverse solutions.
pub fn cascade(
    columns: &[[f64; 3]],
    m: usize,
    d: &[f64; 3],
    lo: &[f64],
    hi: &[f64],
    u: &mut [f64],
    state: &mut [i8],
) -> usize {
    let n = columns.len();
    let mut solves = 0;
    loop {
        // The moment still missing, and the Gram matrix of the free surfaces.
        let mut r = *d;
        let mut g = [[0.0; 3]; 3];
        for j in 0..n {
            let c = &columns[j];
            if state[j] != 0 {
                for i in 0..3 {
                    r[i] -= c[i] * u[j];
                }
            } else {
                for a in 0..m {
                    for b in 0..m {
                        g[a][b] += c[a] * c[b];
                    }
                }
            }
        }
        let y = mul(&sym_pinv(&g, m), &r, m);
        solves += 1;
        let mut violated = false;
        for j in 0..n {
            if state[j] == 0 {
                u[j] = dot(&columns[j], &y);
                let tol = 1e-12 * (hi[j] - lo[j]).abs().max(1.0);
                if u[j] < lo[j] - tol {
                    u[j] = lo[j];
                    state[j] = -1;
                    violated = true;
                } else if u[j] > hi[j] + tol {
                    u[j] = hi[j];
                    state[j] = 1;
                    violated = true;
                } else {
                    u[j] = u[j].clamp(lo[j], hi[j]);
                }
            }
        }
        if !violated || state.iter().all(|&s| s != 0) {
            return solves;
        }
    }
}
