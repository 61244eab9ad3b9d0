//! The small dense algebra of allocation: m × m (m ≤ 3) Gram matrices, their symmetric
//! eigen-decompositions and thresholded pseudo-inverses, on the stack (nalgebra's
//! fixed-size `SymmetricEigen`). Vectors are `[f64; 3]` with the third entry unused (0)
//! when m = 2.

use nalgebra::{Matrix2, Matrix3};

/// 3 × 3 (leading m × m used).
pub type Mat3 = [[f64; 3]; 3];

/// Σ_j b_j b_jᵀ / w_j over the columns (w = 1 when `weights` is `None`).
pub fn gram(columns: &[[f64; 3]], weights: Option<&[f64]>, m: usize) -> Mat3 {
    let mut g = [[0.0; 3]; 3];
    for (j, c) in columns.iter().enumerate() {
        let s = weights.map_or(1.0, |w| 1.0 / w[j]);
        for r in 0..m {
            for k in 0..m {
                g[r][k] += s * c[r] * c[k];
            }
        }
    }
    g
}

/// Eigenvalues (ascending) and unit eigenvectors (`vecs[k]` belongs to `vals[k]`) of the
/// leading m × m block of a symmetric matrix.
pub fn sym_eigen(g: &Mat3, m: usize) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut pairs: Vec<(f64, [f64; 3])> = if m == 3 {
        let e = Matrix3::from_fn(|r, k| g[r][k]).symmetric_eigen();
        (0..3)
            .map(|k| {
                let v = e.eigenvectors.column(k);
                (e.eigenvalues[k], [v[0], v[1], v[2]])
            })
            .collect()
    } else {
        let e = Matrix2::from_fn(|r, k| g[r][k]).symmetric_eigen();
        (0..2)
            .map(|k| {
                let v = e.eigenvectors.column(k);
                (e.eigenvalues[k], [v[0], v[1], 0.0])
            })
            .collect()
    };
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut vals = [0.0; 3];
    let mut vecs = [[0.0; 3]; 3];
    for (k, (v, x)) in pairs.into_iter().enumerate() {
        vals[k] = v;
        vecs[k] = x;
    }
    (vals, vecs)
}

/// Inverse of the leading m × m block of a symmetric positive semi-definite matrix, or its
/// pseudo-inverse when singular (eigenvalues below 1e-12 of the largest are dropped).
/// Closed form (adjugate) when well conditioned, the eigen-decomposition otherwise.
pub fn sym_pinv(g: &Mat3, m: usize) -> Mat3 {
    let scale = (0..m).map(|i| g[i][i].abs()).fold(0.0, f64::max);
    if scale == 0.0 {
        return [[0.0; 3]; 3];
    }
    let det = det_m(g, m);
    if det.abs() > 1e-10 * scale.powi(m as i32) {
        return inverse_m(g, m, det);
    }
    let (vals, vecs) = sym_eigen(g, m);
    let top = vals[..m].iter().fold(0.0f64, |a, &v| a.max(v));
    let mut out = [[0.0; 3]; 3];
    for k in 0..m {
        if vals[k] > 1e-12 * top {
            for r in 0..m {
                for c in 0..m {
                    out[r][c] += vecs[k][r] * vecs[k][c] / vals[k];
                }
            }
        }
    }
    out
}

fn det_m(g: &Mat3, m: usize) -> f64 {
    if m == 2 {
        g[0][0] * g[1][1] - g[0][1] * g[1][0]
    } else {
        g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1])
            - g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0])
            + g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0])
    }
}

fn inverse_m(g: &Mat3, m: usize, det: f64) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    if m == 2 {
        out[0][0] = g[1][1] / det;
        out[1][1] = g[0][0] / det;
        out[0][1] = -g[0][1] / det;
        out[1][0] = -g[1][0] / det;
    } else {
        for (r, row) in out.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                // Cofactor of (c, r), the adjugate's (r, c).
                let (r1, r2) = ((c + 1) % 3, (c + 2) % 3);
                let (c1, c2) = ((r + 1) % 3, (r + 2) % 3);
                *x = (g[r1][c1] * g[r2][c2] - g[r1][c2] * g[r2][c1]) / det;
            }
        }
    }
    out
}

/// M x for the leading m × m block.
pub fn mul(g: &Mat3, x: &[f64; 3], m: usize) -> [f64; 3] {
    let mut out = [0.0; 3];
    for r in 0..m {
        for c in 0..m {
            out[r] += g[r][c] * x[c];
        }
    }
    out
}

/// a · b over the first m entries.
pub fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b.
pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euclidean norm.
pub fn norm(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_and_pseudo_inverse() {
        let g = [[4.0, 1.0, 0.0], [1.0, 3.0, 0.5], [0.0, 0.5, 2.0]];
        let inv = sym_pinv(&g, 3);
        for (r, row) in g.iter().enumerate() {
            for (c, _) in inv.iter().enumerate() {
                let s: f64 = (0..3).map(|k| row[k] * inv[k][c]).sum();
                assert!((s - if r == c { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        // Rank one: (1,1)(1,1)ᵀ, pseudo-inverse (1,1)(1,1)ᵀ/4.
        let g = [[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0; 3]];
        let p = sym_pinv(&g, 2);
        assert!((p[0][0] - 0.25).abs() < 1e-14 && (p[0][1] - 0.25).abs() < 1e-14);
    }
}
