//! Exact linear-programming allocation: the least ℓ₁ moment error, then among the positions
//! that achieve it the least ℓ₁ control (Bodson 2002, "Evaluation of optimization methods for
//! control allocation", JGCD 25(4), the error-minimization and control-minimization
//! problems solved in sequence).
//!
//! With u_p the preferred positions ([`super::WlsParams::preferred`], default 0) clamped into
//! the frame's box lo ≤ u ≤ hi, and W_j the control weights ([`Params::weights`], default
//! 1 — the numbers themselves, not their square roots):
//!
//!   stage 1:  e* = min ‖B u − d‖₁                                  over lo ≤ u ≤ hi,
//!   stage 2:       min Σ_j W_j |u_j − u_p,j|   over lo ≤ u ≤ hi with ‖B u − d‖₁ = e*.
//!
//! Both are one LP in bounded variables: u = u_p + p − q with 0 ≤ p ≤ hi − u_p and
//! 0 ≤ q ≤ u_p − lo, and B u − d = e⁺ − e⁻ with e± ≥ 0, so the m equality rows are
//!
//!   B p − B q − e⁺ + e⁻ = d − B u_p,
//!
//! stage 1 minimizes Σ(e⁺ + e⁻) and stage 2 Σ W_j (p_j + q_j). The start (p = q = 0, one of
//! e⁺_i, e⁻_i basic per row) is feasible, so no phase I is needed, and every iterate is
//! admissible. Stage 2 is the lexicographic step: it lets enter only the variables whose
//! stage-1 reduced cost is zero, which leaves the stage-1 reduced costs, and so e*, unchanged
//! (the nonbasic variables with a nonzero one are at their value in every stage-1 optimum).
//!
//! The solver is a dense revised simplex with the upper-bounding technique (a nonbasic
//! variable sits at 0 or at its upper bound; a step may just flip it): the m × m basis
//! (m ≤ 3) is re-factored (Gaussian elimination, partial pivoting) at every iteration, so
//! nothing drifts. Pricing is Dantzig's largest reduced cost; after a degenerate step (a zero
//! step length) Bland's smallest-index rule is used until a step makes progress, which
//! excludes cycling (a cycle is made of degenerate steps only). Tolerances are relative to
//! the size of the sums that make each number: a reduced cost c_k − yᵀa_k is zero below
//! 1e-11 (|c_k| + Σ|y_i a_ik|), a pivot entry α_i = (B⁻¹a_k)_i is zero below
//! 1e-12 Σ_j |B⁻¹_ij a_jk|, a basic value within 1e-13 of its sum of a bound is at it.
//! Iterations (pivots and bound flips of both stages) are capped by
//! [`LpParams::max_iterations`]; at the cap, or on a numerical breakdown (a singular basis,
//! an unbounded ray: impossible in exact arithmetic), the last iterate is returned, which is
//! admissible. Memory: a state byte per LP variable in the [`Workspace`], nothing else.

use super::{Params, Termination, Workspace};

/// Parameters of [`super::Method::Lp`].
#[derive(Debug, Clone, PartialEq)]
pub struct LpParams {
    /// Cap on the simplex iterations (pivots and bound flips, both stages; default 1000).
    pub max_iterations: usize,
}

impl Default for LpParams {
    fn default() -> Self {
        LpParams {
            max_iterations: 1000,
        }
    }
}

/// Nonbasic at 0, nonbasic at the upper bound, basic.
const AT_LOWER: i8 = 0;
const AT_UPPER: i8 = 1;
const BASIC: i8 = 2;

/// The LP in the shifted variables: k < n: p_k; n ≤ k < 2n: q_{k−n}; then e⁺ (m), e⁻ (m).
struct Lp<'a> {
    columns: &'a [[f64; 3]],
    m: usize,
    n: usize,
    lo: &'a [f64],
    hi: &'a [f64],
    up: &'a [f64],
    weights: Option<&'a [f64]>,
}

impl Lp<'_> {
    fn len(&self) -> usize {
        2 * self.n + 2 * self.m
    }

    fn column(&self, k: usize) -> [f64; 3] {
        let n = self.n;
        if k < n {
            self.columns[k]
        } else if k < 2 * n {
            let c = self.columns[k - n];
            [-c[0], -c[1], -c[2]]
        } else {
            let mut c = [0.0; 3];
            let i = k - 2 * n;
            if i < self.m {
                c[i] = -1.0;
            } else {
                c[i - self.m] = 1.0;
            }
            c
        }
    }

    fn upper(&self, k: usize) -> f64 {
        let n = self.n;
        if k < n {
            (self.hi[k] - self.up[k]).max(0.0)
        } else if k < 2 * n {
            (self.up[k - n] - self.lo[k - n]).max(0.0)
        } else {
            f64::INFINITY
        }
    }

    fn cost(&self, stage: u8, k: usize) -> f64 {
        let n = self.n;
        match (stage, k < 2 * n) {
            (1, false) => 1.0,
            (2, true) => self.weights.map_or(1.0, |w| w[k % n]),
            _ => 0.0,
        }
    }
}

/// Inverse of the leading m × m block by Gauss–Jordan elimination with partial pivoting;
/// `None` when a pivot is below 1e-13 of the matrix's largest entry.
fn invert(a: &[[f64; 3]; 3], m: usize) -> Option<[[f64; 3]; 3]> {
    let mut a = *a;
    let mut inv = [[0.0; 3]; 3];
    for (i, row) in inv.iter_mut().enumerate().take(m) {
        row[i] = 1.0;
    }
    let size = (0..m)
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .fold(0.0f64, |s, (i, j)| s.max(a[i][j].abs()));
    for col in 0..m {
        let piv = (col..m).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[piv][col].abs() <= 1e-13 * size || size == 0.0 {
            return None;
        }
        a.swap(col, piv);
        inv.swap(col, piv);
        let p = a[col][col];
        for j in 0..m {
            a[col][j] /= p;
            inv[col][j] /= p;
        }
        for r in 0..m {
            if r != col {
                let f = a[r][col];
                for j in 0..m {
                    a[r][j] -= f * a[col][j];
                    inv[r][j] -= f * inv[col][j];
                }
            }
        }
    }
    Some(inv)
}

/// Solve into `u` (see the module docs); returns (iterations, termination).
#[allow(clippy::too_many_arguments)]
pub fn solve(
    columns: &[[f64; 3]],
    m: usize,
    params: &Params,
    d: &[f64; 3],
    lo: &[f64],
    hi: &[f64],
    u: &mut [f64],
    ws: &mut Workspace,
) -> (usize, Termination) {
    let n = columns.len();
    for j in 0..n {
        let pref = params.wls.preferred.as_ref().map_or(0.0, |p| p[j]);
        ws.a[j] = pref.clamp(lo[j], hi[j]);
    }
    let up = std::mem::take(&mut ws.a);
    let lp = Lp {
        columns,
        m,
        n,
        lo,
        hi,
        up: &up,
        weights: params.weights.as_deref(),
    };
    let state = &mut ws.lp;
    state.clear();
    state.resize(lp.len(), AT_LOWER);
    // r = d − B u_p, and the starting basis: e⁻_i = r_i or e⁺_i = −r_i.
    let mut r = *d;
    for (c, &x) in columns.iter().zip(up.iter()) {
        for i in 0..m {
            r[i] -= c[i] * x;
        }
    }
    let mut basis = [0usize; 3];
    for i in 0..m {
        basis[i] = if r[i] >= 0.0 {
            2 * n + m + i
        } else {
            2 * n + i
        };
        state[basis[i]] = BASIC;
    }
    let (mut iterations, mut stage, mut bland) = (0usize, 1u8, false);
    let mut xb = [0.0; 3];
    let mut undo: Option<(usize, usize, usize, i8)> = None;
    let termination = loop {
        // Factor the basis, and the basic values x_B = B⁻¹(r − Σ_upper a_k ub_k).
        let mut bm = [[0.0; 3]; 3];
        for (i, &k) in basis.iter().enumerate().take(m) {
            let c = lp.column(k);
            for row in 0..m {
                bm[row][i] = c[row];
            }
        }
        let Some(binv) = invert(&bm, m) else {
            // Back to the last basis, whose values are in x_B.
            if let Some((row, old, k, s)) = undo {
                (basis[row], state[old], state[k]) = (old, BASIC, s);
            }
            break Termination::Breakdown;
        };
        let mut rhs = r;
        let mut rhs_size = [0.0f64; 3];
        for i in 0..m {
            rhs_size[i] = r[i].abs();
        }
        for (k, _) in state.iter().enumerate().filter(|(_, s)| **s == AT_UPPER) {
            let (c, ub) = (lp.column(k), lp.upper(k));
            for i in 0..m {
                rhs[i] -= c[i] * ub;
                rhs_size[i] += (c[i] * ub).abs();
            }
        }
        for i in 0..m {
            let (mut x, mut size) = (0.0, 0.0);
            for j in 0..m {
                x += binv[i][j] * rhs[j];
                size += (binv[i][j] * rhs_size[j]).abs();
            }
            let ub = lp.upper(basis[i]);
            let snap = 1e-13 * size;
            xb[i] = if x.abs() <= snap {
                0.0
            } else if (x - ub).abs() <= snap {
                ub
            } else {
                x.clamp(0.0, ub)
            };
        }
        // Duals of both stages, y = B⁻ᵀ c_B.
        let mut y1 = [0.0; 3];
        let mut y2 = [0.0; 3];
        for j in 0..m {
            for i in 0..m {
                y1[j] += lp.cost(1, basis[i]) * binv[i][j];
                y2[j] += lp.cost(2, basis[i]) * binv[i][j];
            }
        }
        // Pricing.
        let (mut enter, mut best) = (usize::MAX, 0.0);
        for (k, &sk) in state.iter().enumerate() {
            if sk == BASIC || lp.upper(k) <= 0.0 {
                continue;
            }
            let a = lp.column(k);
            let reduced = |stage: u8, y: &[f64; 3]| {
                let c = lp.cost(stage, k);
                let (mut dk, mut size) = (c, c.abs());
                for i in 0..m {
                    dk -= y[i] * a[i];
                    size += (y[i] * a[i]).abs();
                }
                (dk, 1e-11 * size)
            };
            let (d1, tol1) = reduced(1, &y1);
            let (dk, tol) = if stage == 1 {
                (d1, tol1)
            } else if d1.abs() <= tol1 {
                reduced(2, &y2)
            } else {
                continue;
            };
            let improving = if sk == AT_LOWER { dk < -tol } else { dk > tol };
            if improving {
                if bland {
                    enter = k;
                    break;
                }
                if dk.abs() > best {
                    (best, enter) = (dk.abs(), k);
                }
            }
        }
        if enter == usize::MAX {
            if stage == 1 {
                (stage, bland) = (2, false);
                continue;
            }
            break Termination::Converged;
        }
        if iterations >= params.lp.max_iterations {
            break Termination::MaxIterations;
        }
        iterations += 1;
        // Ratio test along x_k ← x_k + σt, x_B ← x_B − σtα.
        let a = lp.column(enter);
        let sigma = if state[enter] == AT_LOWER { 1.0 } else { -1.0 };
        let (mut t, mut leave) = (lp.upper(enter), usize::MAX);
        let (mut leave_alpha, mut leave_s) = (0.0f64, 0.0);
        for i in 0..m {
            let (mut alpha, mut noise) = (0.0, 0.0);
            for j in 0..m {
                alpha += binv[i][j] * a[j];
                noise += (binv[i][j] * a[j]).abs();
            }
            if alpha.abs() <= 1e-12 * noise {
                continue;
            }
            let s = sigma * alpha;
            let ti = if s > 0.0 {
                xb[i] / s
            } else {
                let ub = lp.upper(basis[i]);
                if !ub.is_finite() {
                    continue;
                }
                (ub - xb[i]) / -s
            };
            let ti = ti.max(0.0);
            let better = ti < t * (1.0 - 1e-12);
            let tie = !better && ti <= t * (1.0 + 1e-12);
            let take = better
                || (tie
                    && if bland {
                        leave == usize::MAX && basis[i] < enter
                            || leave != usize::MAX && basis[i] < basis[leave]
                    } else {
                        alpha.abs() > leave_alpha
                    });
            if take {
                (t, leave, leave_alpha, leave_s) = (ti, i, alpha.abs(), s);
            }
        }
        if !t.is_finite() {
            break Termination::Breakdown;
        }
        bland = t == 0.0;
        undo = None;
        if leave == usize::MAX {
            state[enter] = 1 - state[enter];
        } else {
            // The leaving variable stops at 0 when it was decreasing, else at its bound.
            let old = basis[leave];
            state[old] = if leave_s > 0.0 { AT_LOWER } else { AT_UPPER };
            undo = Some((leave, old, enter, state[enter]));
            basis[leave] = enter;
            state[enter] = BASIC;
        }
    };
    // Positions u = u_p + p − q of the last (admissible) basis.
    for j in 0..n {
        let value = |k: usize| match state[k] {
            AT_UPPER => lp.upper(k),
            BASIC => basis
                .iter()
                .take(m)
                .position(|&b| b == k)
                .map_or(0.0, |i| xb[i]),
            _ => 0.0,
        };
        u[j] = (up[j] + value(j) - value(n + j)).clamp(lo[j], hi[j]);
    }
    ws.a = up;
    (iterations, termination)
}

#[cfg(test)]
mod tests {
    use super::super::{Allocator, Effectiveness, Method, Params, Problem};
    use super::*;

    fn allocator(rows: &[Vec<f64>], lo: f64, hi: f64, params: Params) -> Allocator {
        let b = Effectiveness::from_rows(rows).unwrap();
        let n = b.surfaces_len();
        Allocator::new(Problem::new(b, vec![lo; n], vec![hi; n]).unwrap(), params).unwrap()
    }

    fn l1(x: &[f64]) -> f64 {
        x.iter().map(|v| v.abs()).sum()
    }

    #[test]
    fn duplicate_columns_and_a_demand_on_a_vertex() {
        // Two equal roll surfaces (u1, u2), a pitch and a yaw surface: l = 2 is the vertex
        // u1 = u2 = 1 of Φ, l = 1.5 splits in many ways of the same ℓ1 norm 1.5.
        let rows = [
            vec![1.0, 1.0, 0.0, 0.0],
            vec![0.0, 0.0, 1.0, 0.0],
            vec![0.0, 0.0, 0.0, 1.0],
        ];
        let a = allocator(&rows, -1.0, 1.0, Params::default());
        let r = a.allocate(Method::Lp, &[2.0, 0.0, 0.0], None).unwrap();
        assert!(r.error <= 1e-15 && r.reached, "{r:?}");
        assert_eq!(r.u, vec![1.0, 1.0, 0.0, 0.0]);
        assert_eq!(r.termination, Termination::Converged);
        let r = a.allocate(Method::Lp, &[1.5, 0.5, 0.0], None).unwrap();
        assert!(r.error <= 1e-15 && (l1(&r.u) - 2.0).abs() <= 1e-15, "{r:?}");
        assert!(r.u[0] >= 0.0 && r.u[1] >= 0.0);
        // Beyond the vertex: the ℓ1 error is 0.5 (the l excess), the rest met exactly.
        let r = a.allocate(Method::Lp, &[2.5, -0.25, 0.75], None).unwrap();
        assert!((r.error - 0.5).abs() <= 1e-15, "{r:?}");
        assert_eq!(r.u, vec![1.0, 1.0, -0.25, 0.75]);
        // d = 0: a fully degenerate start (every basic value 0); u stays at 0.
        let r = a.allocate(Method::Lp, &[0.0; 3], None).unwrap();
        assert_eq!(r.u, vec![0.0; 4]);
        assert_eq!(r.termination, Termination::Converged);
    }

    #[test]
    fn demand_on_a_facet_of_a_generic_b() {
        // The vertex u* = (1, −1, 1, −1, 1) of eq. 13.40's Φ (printed B) and a point on the
        // facet of (u1, u2) free, u3..u5 at their upper limits (eq. 13.52).
        let rows = vec![
            vec![0.6294, 0.8268, -0.4430, 0.9298, 0.9143],
            vec![0.8116, 0.2647, 0.0938, -0.6848, -0.0292],
            vec![-0.7460, -0.8049, 0.9150, 0.9412, 0.6006],
        ];
        let a = allocator(&rows, -1.0, 1.0, Params::default());
        for target in [[1.0, -1.0, 1.0, -1.0, 1.0], [0.3, -0.6, 1.0, 1.0, 1.0]] {
            let d = a.problem().b.times(&target);
            let r = a.allocate(Method::Lp, &d[..3], None).unwrap();
            assert!(r.error <= 1e-14, "{r:?}");
            if target[1] == -1.0 {
                // A vertex has one preimage.
                for (x, t) in r.u.iter().zip(target) {
                    assert!((x - t).abs() <= 1e-12, "{:?}", r.u);
                }
            }
        }
    }

    #[test]
    fn preferred_positions_and_weights() {
        // l from two equal surfaces: with u_p = (0.5, 0, 0) the demand l = 0.5 is met at
        // u_p itself (control norm 0); with weights (1, 3) the cheap surface takes it all.
        let rows = [vec![1.0, 1.0, 0.0], vec![0.0, 0.0, 1.0]];
        let mut params = Params::default();
        params.wls.preferred = Some(vec![0.5, 0.0, 0.0]);
        let a = allocator(&rows, -1.0, 1.0, params);
        let r = a.allocate(Method::Lp, &[0.5, 0.2], None).unwrap();
        assert_eq!(r.u, vec![0.5, 0.0, 0.2]);
        let params = Params {
            weights: Some(vec![3.0, 1.0, 1.0]),
            ..Default::default()
        };
        let a = allocator(&rows, -1.0, 1.0, params);
        let r = a.allocate(Method::Lp, &[0.8, -0.1], None).unwrap();
        assert_eq!(r.u, vec![0.0, 0.8, -0.1]);
        // 1.6 needs both: the cheap one at its limit, 0.6 from the dear one.
        let r = a.allocate(Method::Lp, &[1.6, -0.1], None).unwrap();
        assert!((r.u[0] - 0.6).abs() <= 1e-15 && r.u[1] == 1.0, "{:?}", r.u);
    }

    #[test]
    fn iteration_cap_returns_the_last_admissible_iterate() {
        let rows = vec![
            vec![0.6294, 0.8268, -0.4430, 0.9298, 0.9143],
            vec![0.8116, 0.2647, 0.0938, -0.6848, -0.0292],
            vec![-0.7460, -0.8049, 0.9150, 0.9412, 0.6006],
        ];
        let full = allocator(&rows, -1.0, 1.0, Params::default());
        let done = full.allocate(Method::Lp, &[4.0, 1.0, -2.0], None).unwrap();
        assert_eq!(done.termination, Termination::Converged);
        assert!(done.iterations > 2, "{done:?}");
        for cap in [0, 1, 2] {
            let mut params = Params::default();
            params.lp.max_iterations = cap;
            let a = allocator(&rows, -1.0, 1.0, params);
            let r = a.allocate(Method::Lp, &[4.0, 1.0, -2.0], None).unwrap();
            assert_eq!(r.termination, Termination::MaxIterations);
            assert_eq!(r.iterations, cap);
            assert!(r.admissible && !r.reached);
            assert!(r.error > done.error, "{r:?}");
        }
    }

    #[test]
    fn gauss_jordan_inverse() {
        let a = [[0.0, 2.0, 1.0], [1.0, 0.0, 0.0], [3.0, 1.0, 4.0]];
        let inv = invert(&a, 3).unwrap();
        for (i, row) in a.iter().enumerate() {
            for j in 0..3 {
                let s: f64 = row.iter().zip(&inv).map(|(x, r)| x * r[j]).sum();
                assert!((s - if i == j { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
        assert!(invert(&[[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0; 3]], 2).is_none());
    }
}
