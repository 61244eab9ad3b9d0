//! The attainable moment set Φ (Durham §13.3.2, §13.3.5; Durham 1994): facets, vertices,
//! volume, and the share of Φ a method reaches.
//!
//! * Facets (m = 3, eqs. 13.46–13.52): for every pair of surfaces (i, j) the normal
//!   t ∝ b_i × b_j (Durham's t = [t₁₁ t₁₂ 1] of eq. 13.49 is this vector scaled to a unit
//!   third entry); the facet along +t has every other surface k at its upper limit when
//!   t·b_k > 0 and at its lower limit when t·b_k < 0, the facet along −t the opposite (step
//!   5). Its vertices are B u with (u_i, u_j) at the four limit combinations (00, 01, 10,
//!   11). Facets: n(n − 1) for n surfaces in general position (the book's "2n(n − 1)"
//!   counts each twice). For m = 2 the boundary is n pairs of edges, one free surface each.
//! * Volume: Durham's sum of pyramids from the origin, Σ (1/3)·h·area with h the signed
//!   distance of a facet's plane (1/2 and edge lengths for m = 2). It equals the zonotope
//!   formula Σ_{i<j<k} |det(b_i, b_j, b_k)| w_i w_j w_k (w = u_max − u_min; Σ_{i<j} |det| w w
//!   for m = 2), also returned as a check.
//! * The pseudo-inverse reaches the demands with P d inside the limits,
//!   {d : u_min ≤ P d ≤ u_max} = B(Ω ∩ range Bᵀ): a polytope of 2n planes, whose volume is
//!   computed exactly by vertex enumeration ([`pinv_reachable_volume`]). Any method's share
//!   is estimated by Monte Carlo ([`reach_fraction`]): uniform samples in Φ's bounding box, a
//!   binomial standard error.

use serde::Serialize;

use super::linalg::{cross, dot, norm};
use super::{Allocation, Allocator, Method, Problem, Verdict, Workspace, direct::Planes};

/// One facet (m = 3) or edge (m = 2) of Φ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Facet {
    /// The free surfaces (indices; one repeated for m = 2).
    pub free: [usize; 2],
    /// Outward unit normal.
    pub normal: [f64; 3],
    /// Signed distance of the facet's plane from the origin (t·v).
    pub offset: f64,
    /// Per surface: −1 at the lower limit, +1 at the upper, 0 free.
    pub limits: Vec<i8>,
    /// Vertices: v00, v01, v10, v11 (m = 3; first index u_i, second u_j, 0 lower, 1
    /// upper) or v0, v1 (m = 2).
    pub vertices: Vec<[f64; 3]>,
    /// Area (m = 3) or length (m = 2).
    pub area: f64,
    /// More surfaces than the pair have t·b = 0 (coplanar columns): the facet is a larger
    /// polygon; the extra surfaces are listed at their lower limit.
    pub degenerate: bool,
}

/// The attainable moment set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ams {
    /// m.
    pub moments: usize,
    /// Distinct vertices (images of control vertices on a facet).
    pub vertices: Vec<[f64; 3]>,
    /// Every facet (m = 3) or edge (m = 2).
    pub facets: Vec<Facet>,
    /// Volume (m = 3) or area (m = 2) by Durham's pyramid sum.
    pub volume: f64,
    /// The same by the zonotope determinant formula.
    pub volume_check: f64,
}

/// Φ of a problem's position limits.
pub fn ams(problem: &Problem) -> Ams {
    let b = &problem.b;
    let (m, n) = (b.rows, b.surfaces_len());
    let (lo, hi) = (&problem.min, &problem.max);
    let planes = Planes::new(&b.columns, m);
    let mut facets = Vec::with_capacity(2 * planes.len());
    let mut masks: Vec<u128> = Vec::new();
    for k in 0..planes.len() {
        let s = &planes.s[k * n..(k + 1) * n];
        let [i, j] = planes.pairs[k];
        for sign in [1.0, -1.0] {
            let limits: Vec<i8> = s
                .iter()
                .map(|&v| {
                    let v = sign * v;
                    if v > 0.0 {
                        1
                    } else if v < 0.0 {
                        -1
                    } else {
                        0
                    }
                })
                .collect();
            let zeros = limits.iter().filter(|&&l| l == 0).count();
            let mut u: Vec<f64> = (0..n)
                .map(|l| if limits[l] > 0 { hi[l] } else { lo[l] })
                .collect();
            let mask: u128 = (0..n.min(128))
                .filter(|&l| limits[l] > 0)
                .fold(0, |a, l| a | (1u128 << l));
            let corners: &[(bool, bool)] = if m == 3 {
                &[(false, false), (false, true), (true, false), (true, true)]
            } else {
                &[(false, false), (true, false)]
            };
            let mut vertices = Vec::with_capacity(corners.len());
            for &(ai, aj) in corners {
                u[i] = if ai { hi[i] } else { lo[i] };
                if m == 3 {
                    u[j] = if aj { hi[j] } else { lo[j] };
                }
                vertices.push(b.times(&u));
                let mut v = mask;
                if ai && i < 128 {
                    v |= 1 << i;
                }
                if m == 3 && aj && j < 128 {
                    v |= 1 << j;
                }
                masks.push(v);
            }
            let t: [f64; 3] = std::array::from_fn(|x| sign * planes.normals[k][x]);
            let area = if m == 3 {
                norm(&cross(&b.columns[i], &b.columns[j])) * (hi[i] - lo[i]) * (hi[j] - lo[j])
            } else {
                norm(&b.columns[i]) * (hi[i] - lo[i])
            };
            facets.push(Facet {
                free: [i, j],
                normal: t,
                offset: dot(&t, &vertices[0]),
                limits,
                vertices,
                area,
                degenerate: zeros > m - 1,
            });
        }
    }
    // Distinct vertices: by the control vertex they come from.
    let mut all: Vec<(u128, [f64; 3])> = Vec::new();
    let mut next = 0;
    for f in &facets {
        for v in &f.vertices {
            all.push((masks[next], *v));
            next += 1;
        }
    }
    all.sort_by_key(|p| p.0);
    all.dedup_by_key(|p| p.0);
    let volume = facets.iter().map(|f| f.offset * f.area).sum::<f64>() / m as f64;
    Ams {
        moments: m,
        vertices: all.into_iter().map(|p| p.1).collect(),
        facets,
        volume,
        volume_check: zonotope_volume(problem),
    }
}

/// Σ |det| of every m columns times their limit widths (the volume of Φ).
fn zonotope_volume(problem: &Problem) -> f64 {
    let c = &problem.b.columns;
    let w: Vec<f64> = (0..c.len())
        .map(|j| problem.max[j] - problem.min[j])
        .collect();
    let n = c.len();
    let mut v = 0.0;
    for i in 0..n {
        for j in i + 1..n {
            if problem.b.rows == 2 {
                v += (c[i][0] * c[j][1] - c[i][1] * c[j][0]).abs() * w[i] * w[j];
                continue;
            }
            let x = cross(&c[i], &c[j]);
            for k in j + 1..n {
                v += dot(&x, &c[k]).abs() * w[i] * w[j] * w[k];
            }
        }
    }
    v
}

/// Volume (m = 3) or area (m = 2) of the demands the unclipped pseudo-inverse (weighted
/// when the allocator has weights) meets within the limits: {d : u_min ≤ P_W d ≤ u_max}.
pub fn pinv_reachable_volume(alloc: &Allocator) -> f64 {
    let p = alloc.problem();
    let m = p.b.rows;
    // Half-spaces a·x ≤ β: P_j·d ≤ max_j and −P_j·d ≤ −min_j.
    let mut planes: Vec<([f64; 3], f64, usize)> = Vec::new();
    for (j, row) in alloc.pinv.iter().enumerate() {
        if norm(row) <= 1e-14 {
            if p.min[j] > 0.0 || p.max[j] < 0.0 {
                return 0.0;
            }
            continue;
        }
        planes.push((*row, p.max[j], j));
        planes.push(([-row[0], -row[1], -row[2]], -p.min[j], j));
    }
    let scale = planes
        .iter()
        .map(|(a, b, _)| b.abs() / norm(a))
        .fold(0.0, f64::max)
        .max(1e-300);
    let tol = 1e-9 * scale;
    let feasible = |x: &[f64; 3]| {
        planes
            .iter()
            .all(|(a, b, _)| dot(a, x) - b <= tol * norm(a))
    };
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    let q = planes.len();
    if m == 2 {
        for i in 0..q {
            for j in i + 1..q {
                let (a, b) = (&planes[i], &planes[j]);
                let det = a.0[0] * b.0[1] - a.0[1] * b.0[0];
                if a.2 == b.2 || det.abs() <= 1e-14 * norm(&a.0) * norm(&b.0) {
                    continue;
                }
                let x = [
                    (a.1 * b.0[1] - a.0[1] * b.1) / det,
                    (a.0[0] * b.1 - a.1 * b.0[0]) / det,
                    0.0,
                ];
                if feasible(&x) {
                    vertices.push(x);
                }
            }
        }
        return polygon_area(&mut vertices, &[0.0, 0.0, 1.0]);
    }
    for i in 0..q {
        for j in i + 1..q {
            if planes[i].2 == planes[j].2 {
                continue;
            }
            let ij = cross(&planes[i].0, &planes[j].0);
            for k in j + 1..q {
                if planes[k].2 == planes[i].2 || planes[k].2 == planes[j].2 {
                    continue;
                }
                let (a, b, c) = (&planes[i], &planes[j], &planes[k]);
                let det = dot(&ij, &c.0);
                if det.abs() <= 1e-12 * norm(&a.0) * norm(&b.0) * norm(&c.0) {
                    continue;
                }
                // Cramer: x = (β_a (b×c) + β_b (c×a) + β_c (a×b)) / det.
                let bc = cross(&b.0, &c.0);
                let ca = cross(&c.0, &a.0);
                let x: [f64; 3] =
                    std::array::from_fn(|r| (a.1 * bc[r] + b.1 * ca[r] + c.1 * ij[r]) / det);
                if feasible(&x) {
                    vertices.push(x);
                }
            }
        }
    }
    // Divergence theorem: Σ over faces (1/3) (β/|a|) area.
    let mut volume = 0.0;
    for (a, beta, _) in &planes {
        let an = norm(a);
        let mut face: Vec<[f64; 3]> = vertices
            .iter()
            .filter(|x| (dot(a, x) - beta).abs() <= tol * an * 10.0)
            .copied()
            .collect();
        if face.len() >= 3 {
            let unit = [a[0] / an, a[1] / an, a[2] / an];
            volume += beta / an * polygon_area(&mut face, &unit) / 3.0;
        }
    }
    volume
}

/// Area of the convex polygon with these vertices (any order, duplicates allowed) in the
/// plane with unit normal `normal`.
fn polygon_area(points: &mut [[f64; 3]], normal: &[f64; 3]) -> f64 {
    if points.len() < 3 {
        return 0.0;
    }
    let k = points.len() as f64;
    let c: [f64; 3] = std::array::from_fn(|r| points.iter().map(|p| p[r]).sum::<f64>() / k);
    // A basis (e1, e2) of the plane.
    let helper = if normal[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let e1 = {
        let x = cross(normal, &helper);
        let l = norm(&x);
        [x[0] / l, x[1] / l, x[2] / l]
    };
    let e2 = cross(normal, &e1);
    let mut flat: Vec<(f64, f64)> = points
        .iter()
        .map(|p| {
            let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            (dot(&d, &e1), dot(&d, &e2))
        })
        .collect();
    flat.sort_by(|a, b| a.1.atan2(a.0).total_cmp(&b.1.atan2(b.0)));
    let mut area = 0.0;
    for i in 0..flat.len() {
        let (x0, y0) = flat[i];
        let (x1, y1) = flat[(i + 1) % flat.len()];
        area += x0 * y1 - x1 * y0;
    }
    (0.5 * area).abs()
}

/// A Monte Carlo estimate of the share of Φ a method reaches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reach {
    /// The method.
    pub method: Method,
    /// Samples drawn in Φ's bounding box.
    pub samples: usize,
    /// Of them, inside Φ.
    pub inside: usize,
    /// Of those, met by the method (error within tolerance, positions within limits).
    pub reached: usize,
    /// reached / inside.
    pub fraction: f64,
    /// Its binomial standard error, √(f(1 − f)/inside).
    pub std_error: f64,
    /// Φ's volume estimated from the same samples (bounding box · inside / samples).
    pub volume: f64,
    /// Its standard error.
    pub volume_std_error: f64,
}

/// Sample `samples` demands uniformly in the bounding box of Φ's vertices (a fixed-seed
/// SplitMix64 sequence: deterministic), and count those inside Φ that `method` meets.
pub fn reach_fraction(
    alloc: &Allocator,
    phi: &Ams,
    method: Method,
    samples: usize,
    seed: u64,
) -> Reach {
    let m = phi.moments;
    let mut lo = [0.0f64; 3];
    let mut hi = [0.0f64; 3];
    for i in 0..m {
        lo[i] = phi
            .vertices
            .iter()
            .map(|v| v[i])
            .fold(f64::INFINITY, f64::min);
        hi[i] = phi
            .vertices
            .iter()
            .map(|v| v[i])
            .fold(f64::NEG_INFINITY, f64::max);
    }
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let n = alloc.problem().b.surfaces_len();
    let mut out = Allocation::new(n, m);
    let mut ws = Workspace::new(n);
    let (mut inside, mut reached) = (0usize, 0usize);
    let mut d = vec![0.0; m];
    for _ in 0..samples {
        for i in 0..m {
            d[i] = lo[i] + (hi[i] - lo[i]) * next();
        }
        let Ok((is_in, _, _)) = alloc.attainability(&d) else {
            continue;
        };
        if !is_in {
            continue;
        }
        inside += 1;
        if alloc
            .allocate_into(method, &d, None, Verdict::Skip, &mut out, &mut ws)
            .is_ok()
            && out.reached
            && out.admissible
        {
            reached += 1;
        }
    }
    let f = if inside > 0 {
        reached as f64 / inside as f64
    } else {
        0.0
    };
    let boxv: f64 = (0..m).map(|i| hi[i] - lo[i]).product();
    let pin = inside as f64 / samples.max(1) as f64;
    Reach {
        method,
        samples,
        inside,
        reached,
        fraction: f,
        std_error: (f * (1.0 - f) / inside.max(1) as f64).sqrt(),
        volume: boxv * pin,
        volume_std_error: boxv * (pin * (1.0 - pin) / samples.max(1) as f64).sqrt(),
    }
}
