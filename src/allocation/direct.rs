//! Durham's direct allocation (§13.3.5) and the half-space form of the attainable moment
//! set Φ used for every attainability verdict.
//!
//! Φ = {B u : u_min ≤ u ≤ u_max} is a zonotope. Its facets (eqs. 13.46–13.52) are spanned by
//! pairs of columns b_i, b_j (m = 3) with every other surface at the limit given by the sign
//! of t·b_k, t ∝ b_i × b_j; for m = 2 its edges are spanned by single columns, t ⊥ b_i. So
//! Φ is the intersection of the slabs  lo_k ≤ t_k·x ≤ hi_k,  one per normal t_k, with
//! hi_k = Σ_j max(s_kj u_min,j, s_kj u_max,j), lo_k = Σ_j min(…), s_kj = t_k·b_j.
//!
//! Durham's search (eqs. 13.53–13.57) visits the facets one at a time and solves a 3 × 3
//! system for the intersection parameters (a, b, c) of each; the ray from the origin along
//! d leaves the convex set through the plane it meets first, so the same facet is the one of
//! least c = hi_k / (t_k·d) over the normals with t_k·d ≠ 0 — the search done here, with
//! [`facet_intersection`] (eq. 13.56) kept for the book's step. The facet's surfaces are at
//! their limits by sign; the two free ones (one for m = 2) are solved from the facet point,
//! and u = u_ref + (u_b − u_ref)/c (eq. 13.58) when c ≥ 1; when c < 1 the demand is not
//! attainable and the boundary point in its direction, u_b, is returned (Durham: "the
//! maximum in the desired direction").
//!
//! The reference u_ref is 0 (eq. 13.58 scales toward the origin); when 0 is outside the
//! frame's box (one-sided limits, or rate limits) it is the previous positions or 0 clamped
//! into the box, and the ray starts at B u_ref, so an attainable d is still met exactly.

use super::linalg::{cross, dot, norm};
use super::{Allocator, inverse};

/// The normals of Φ's facets (unit vectors) and s_kj = t_k·b_j.
#[derive(Debug, Clone)]
pub struct Planes {
    /// Unit normals t_k.
    pub normals: Vec<[f64; 3]>,
    /// The generating columns of each normal: (i, j) for m = 3, (i, i) for m = 2.
    pub pairs: Vec<[usize; 2]>,
    /// s[k·n + j] = t_k·b_j, with entries below the degeneracy threshold set to 0.
    pub s: Vec<f64>,
    n: usize,
}

impl Planes {
    /// Every facet normal of B's columns (pairs of parallel columns give none).
    pub fn new(columns: &[[f64; 3]], m: usize) -> Planes {
        let n = columns.len();
        let scale = columns.iter().map(norm).fold(0.0, f64::max);
        let mut normals = Vec::new();
        let mut pairs = Vec::new();
        let mut push = |t: [f64; 3], pair: [usize; 2], size: f64| {
            let len = norm(&t);
            if len > 1e-12 * size && len > 0.0 {
                normals.push([t[0] / len, t[1] / len, t[2] / len]);
                pairs.push(pair);
            }
        };
        for (i, bi) in columns.iter().enumerate() {
            if m == 2 {
                push([-bi[1], bi[0], 0.0], [i, i], norm(bi));
            } else {
                for (j, bj) in columns.iter().enumerate().skip(i + 1) {
                    push(cross(bi, bj), [i, j], norm(bi) * norm(bj));
                }
            }
        }
        let mut s = Vec::with_capacity(normals.len() * n);
        for t in &normals {
            for c in columns {
                let v = dot(t, c);
                s.push(if v.abs() <= 1e-12 * scale { 0.0 } else { v });
            }
        }
        Planes {
            normals,
            pairs,
            s,
            n,
        }
    }

    /// Number of normals (facets come in pairs ±t_k).
    pub fn len(&self) -> usize {
        self.normals.len()
    }

    /// (min, max) of t_k·x over Φ of the box [lo, hi].
    pub fn slab(&self, k: usize, lo: &[f64], hi: &[f64]) -> (f64, f64) {
        let s = &self.s[k * self.n..(k + 1) * self.n];
        let (mut a, mut b) = (0.0, 0.0);
        for j in 0..self.n {
            let (x, y) = (s[j] * lo[j], s[j] * hi[j]);
            if x < y {
                a += x;
                b += y;
            } else {
                a += y;
                b += x;
            }
        }
        (a, b)
    }

    /// The scale factors c with c·d ∈ Φ, [c_lo, c_hi] (empty when c_lo > c_hi), and
    /// whether d itself is in Φ (each slab within 1e-9 of its width).
    pub fn scale_range(&self, d: &[f64; 3], lo: &[f64], hi: &[f64]) -> (f64, f64, bool) {
        let (mut c_lo, mut c_hi, mut inside) = (f64::NEG_INFINITY, f64::INFINITY, true);
        for k in 0..self.len() {
            let (a_lo, a_hi) = self.slab(k, lo, hi);
            let a = dot(&self.normals[k], d);
            let tol = 1e-9 * (a_hi - a_lo).max(a.abs()).max(f64::MIN_POSITIVE);
            if a < a_lo - tol || a > a_hi + tol {
                inside = false;
            }
            if a > 0.0 {
                c_hi = c_hi.min(a_hi / a);
                c_lo = c_lo.max(a_lo / a);
            } else if a < 0.0 {
                c_hi = c_hi.min(a_lo / a);
                c_lo = c_lo.max(a_hi / a);
            } else if a_lo > 0.0 || a_hi < 0.0 {
                c_lo = f64::INFINITY;
            }
        }
        (c_lo, c_hi, inside)
    }
}

/// Durham's eq. 13.56: the intersection of the ray along d with the plane of a facet with
/// vertices v00, v01 (second free surface at its upper limit) and v10 (first at its upper
/// limit): (a, b, c) with v00 + a(v01 − v00) + b(v10 − v00) = c d; `None` when d is parallel
/// to the facet. The ray meets the facet itself when 0 ≤ a, b ≤ 1 (eq. 13.57); d is
/// attainable on it when c ≥ 1.
pub fn facet_intersection(
    v00: &[f64; 3],
    v01: &[f64; 3],
    v10: &[f64; 3],
    d: &[f64; 3],
) -> Option<(f64, f64, f64)> {
    let e02: [f64; 3] = std::array::from_fn(|i| v01[i] - v00[i]);
    let e20: [f64; 3] = std::array::from_fn(|i| v10[i] - v00[i]);
    let c1: [f64; 3] = std::array::from_fn(|i| -e02[i]);
    let c2: [f64; 3] = std::array::from_fn(|i| -e20[i]);
    let det = dot(&c1, &cross(&c2, d));
    let size = norm(&c1) * norm(&c2) * norm(d);
    if det.abs() <= 1e-14 * size || size == 0.0 {
        return None;
    }
    // Cramer's rule on [c1 c2 d] (a b c)ᵀ = v00.
    let a = dot(v00, &cross(&c2, d)) / det;
    let b = dot(&c1, &cross(v00, d)) / det;
    let c = dot(&c1, &cross(&c2, v00)) / det;
    Some((a, b, c))
}

/// Direct allocation into `u` (see the module docs); returns 1 (one facet solved).
pub fn direct(
    alloc: &Allocator,
    d: &[f64; 3],
    previous: Option<&[f64]>,
    lo: &[f64],
    hi: &[f64],
    u: &mut [f64],
    ws: &mut super::Workspace,
) -> usize {
    let b = &alloc.problem.b;
    let planes = &alloc.planes;
    let (m, n) = (b.rows, b.surfaces_len());
    // Reference point u_ref (in ws.a) and the ray p0 + c·dd.
    for j in 0..n {
        ws.a[j] = previous.map_or(0.0, |p| p[j]).clamp(lo[j], hi[j]);
    }
    let p0 = b.times(&ws.a);
    let dd: [f64; 3] = std::array::from_fn(|i| d[i] - p0[i]);
    let dn = norm(&dd);
    if dn <= 1e-15 * (norm(d) + norm(&p0)) || dn == 0.0 {
        u.copy_from_slice(&ws.a);
        return 0;
    }
    let (mut best, mut best_k, mut sign) = (f64::INFINITY, usize::MAX, 1.0);
    for k in 0..planes.len() {
        let a = dot(&planes.normals[k], &dd);
        if a.abs() <= 1e-14 * dn {
            continue;
        }
        let (a_lo, a_hi) = planes.slab(k, lo, hi);
        let q = dot(&planes.normals[k], &p0);
        let (c, s) = if a > 0.0 {
            ((a_hi - q) / a, 1.0)
        } else {
            ((a_lo - q) / a, -1.0)
        };
        if c < best {
            (best, best_k, sign) = (c, k, s);
        }
    }
    if best_k == usize::MAX {
        u.copy_from_slice(&ws.a);
        return 0;
    }
    let c = best.max(0.0);
    // The facet: surfaces at the limit given by the sign of t·b_j, the rest free.
    let s = &planes.s[best_k * n..(best_k + 1) * n];
    for j in 0..n {
        let v = sign * s[j];
        if v > 0.0 {
            ws.b[j] = hi[j];
            ws.state[j] = 1;
        } else if v < 0.0 {
            ws.b[j] = lo[j];
            ws.state[j] = -1;
        } else {
            ws.state[j] = 0;
        }
    }
    let target: [f64; 3] = std::array::from_fn(|i| p0[i] + c * dd[i]);
    let mut ub = std::mem::take(&mut ws.b);
    inverse::cascade(&b.columns, m, &target, lo, hi, &mut ub, &mut ws.state);
    if c >= 1.0 {
        for j in 0..n {
            u[j] = (ws.a[j] + (ub[j] - ws.a[j]) / c).clamp(lo[j], hi[j]);
        }
    } else {
        u.copy_from_slice(&ub);
    }
    ws.b = ub;
    1
}
