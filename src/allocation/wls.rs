//! Weighted least-squares allocation by an active-set method, as QCAT's `wls_alloc`
//! (Härkegård 2002, "Efficient active set algorithms for solving constrained least squares
//! problems in aircraft control allocation"):
//!
//!   min ‖W_u (u − u_d)‖² + γ ‖W_v (B u − d)‖²   subject to u_min ≤ u ≤ u_max,
//!
//! with W_u, W_v diagonal and γ large (1e6: the moment error first, then the control size).
//! The working set holds the surfaces at a limit; each iteration solves the problem of the
//! free surfaces with the others fixed, then either steps to that solution (when it is
//! admissible) and checks the Lagrange multipliers λ_j = ±∂J/∂u_j of the fixed surfaces
//! (freeing the most negative), or steps as far as admissible and fixes the blocking
//! surface. From u₀ = (u_min + u_max)/2 (QCAT's default) or the previous positions, with an
//! empty working set.
//!
//! The free surfaces' solution uses the m × m form (Woodbury): with D = W_u,F², the step is
//! p = q + D⁻¹B_Fᵀ (B_F D⁻¹ B_Fᵀ + (γW_v²)⁻¹)⁻¹ (e − B_F q), e = d − B u, q = u_d,F − u_F; so
//! an iteration costs O(n m²), with no n × n factorization.

use super::linalg::{dot, sym_pinv};
use super::{AllocationError, Params, Termination, Workspace};

/// Parameters of [`super::Method::Wls`]; the control weights are [`Params::weights`] = W of
/// uᵀWu (eq. 13.45), so W_u = W^½ and the pseudo-inverse and WLS minimize the same norm.
#[derive(Debug, Clone, PartialEq)]
pub struct WlsParams {
    /// γ, the weight of the moment error against the control size (default 1e6).
    pub gamma: f64,
    /// Moment weights W_v (m values; `None`: all 1).
    pub moment_weights: Option<Vec<f64>>,
    /// Preferred positions u_d (n values; `None`: all 0).
    pub preferred: Option<Vec<f64>>,
    /// Iteration cap (default 100, as QCAT).
    pub max_iterations: usize,
}

impl Default for WlsParams {
    fn default() -> Self {
        WlsParams {
            gamma: 1e6,
            moment_weights: None,
            preferred: None,
            max_iterations: 100,
        }
    }
}

impl WlsParams {
    /// Check lengths and signs.
    pub fn check(&self, n: usize, m: usize) -> Result<(), AllocationError> {
        if self.gamma.is_nan() || self.gamma <= 0.0 || !self.gamma.is_finite() {
            return Err(AllocationError::NotPositive {
                what: "gamma".into(),
                value: self.gamma,
            });
        }
        for (what, v, len) in [
            ("moment weights", &self.moment_weights, m),
            ("preferred positions", &self.preferred, n),
        ] {
            if let Some(v) = v {
                if v.len() != len {
                    return Err(AllocationError::Count {
                        what: what.into(),
                        found: v.len(),
                        expected: len,
                    });
                }
                if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                    return Err(AllocationError::NonFinite {
                        what: format!("{what} ({x})"),
                    });
                }
            }
        }
        if let Some(x) = self.moment_weights.iter().flatten().find(|&&x| x <= 0.0) {
            return Err(AllocationError::NotPositive {
                what: "a moment weight".into(),
                value: *x,
            });
        }
        Ok(())
    }
}

/// Solve into `u`; returns (iterations, termination).
#[allow(clippy::too_many_arguments)]
pub fn solve(
    columns: &[[f64; 3]],
    m: usize,
    params: &Params,
    d: &[f64; 3],
    previous: Option<&[f64]>,
    lo: &[f64],
    hi: &[f64],
    u: &mut [f64],
    ws: &mut Workspace,
) -> (usize, Termination) {
    let n = columns.len();
    let p = &params.wls;
    let wu2 = |j: usize| params.weights.as_ref().map_or(1.0, |w| w[j]);
    let ud = |j: usize| p.preferred.as_ref().map_or(0.0, |v| v[j]);
    let mut wv2 = [1.0; 3];
    if let Some(w) = &p.moment_weights {
        for i in 0..m {
            wv2[i] = w[i] * w[i];
        }
    }
    for j in 0..n {
        u[j] = match previous {
            Some(prev) => prev[j].clamp(lo[j], hi[j]),
            None => 0.5 * (lo[j] + hi[j]),
        };
    }
    let state = &mut ws.state;
    state.iter_mut().for_each(|s| *s = 0);
    let step = &mut ws.a;
    for iter in 1..=p.max_iterations {
        // e = d − B u; r = e − B_F q; M = Σ_F b bᵀ/D + (γ W_v²)⁻¹.
        let mut e = *d;
        for (c, &x) in columns.iter().zip(u.iter()) {
            for i in 0..3 {
                e[i] -= c[i] * x;
            }
        }
        let mut r = e;
        let mut mat = [[0.0; 3]; 3];
        for i in 0..m {
            mat[i][i] = 1.0 / (p.gamma * wv2[i]);
        }
        for j in 0..n {
            if state[j] != 0 {
                continue;
            }
            let c = &columns[j];
            let q = ud(j) - u[j];
            let dj = wu2(j);
            for a in 0..m {
                r[a] -= c[a] * q;
                for b in 0..m {
                    mat[a][b] += c[a] * c[b] / dj;
                }
            }
        }
        // With at most m free surfaces, M is nearly singular (cond ~ γ): solve the k × k
        // normal equations (D + γ B_Fᵀ W_v² B_F) δ = γ B_Fᵀ W_v² r instead.
        let mut free = [usize::MAX; 3];
        let mut k = 0;
        for (j, _) in state.iter().enumerate().filter(|(_, s)| **s == 0) {
            if k == m {
                k += 1;
                break;
            }
            free[k] = j;
            k += 1;
        }
        let mut y = [0.0; 3];
        let mut small = [0.0; 3];
        let direct_form = k <= m;
        if direct_form {
            let mut h = [[0.0; 3]; 3];
            let mut rhs = [0.0; 3];
            for a in 0..k {
                let ca = &columns[free[a]];
                h[a][a] += wu2(free[a]);
                for i in 0..m {
                    rhs[a] += p.gamma * wv2[i] * ca[i] * r[i];
                }
                for b in 0..k {
                    let cb = &columns[free[b]];
                    for i in 0..m {
                        h[a][b] += p.gamma * wv2[i] * ca[i] * cb[i];
                    }
                }
            }
            match k {
                0 => {}
                1 => small[0] = rhs[0] / h[0][0],
                _ => {
                    let hi_ = sym_pinv(&h, k);
                    for a in 0..k {
                        for b in 0..k {
                            small[a] += hi_[a][b] * rhs[b];
                        }
                    }
                }
            }
        } else {
            let mi = sym_pinv(&mat, m);
            for a in 0..m {
                for b in 0..m {
                    y[a] += mi[a][b] * r[b];
                }
            }
        }
        // The step of the free surfaces, and how far of it is admissible.
        let mut alpha = 1.0;
        let mut blocking = usize::MAX;
        for j in 0..n {
            step[j] = 0.0;
            if state[j] != 0 {
                continue;
            }
            let pj = if direct_form {
                let a = free.iter().position(|&f| f == j).unwrap_or(0);
                ud(j) - u[j] + small[a]
            } else {
                ud(j) - u[j] + dot(&columns[j], &y) / wu2(j)
            };
            step[j] = pj;
            let target = u[j] + pj;
            if target > hi[j] && pj > 0.0 {
                let a = (hi[j] - u[j]) / pj;
                if a < alpha {
                    (alpha, blocking) = (a, j);
                }
            } else if target < lo[j] && pj < 0.0 {
                let a = (lo[j] - u[j]) / pj;
                if a < alpha {
                    (alpha, blocking) = (a, j);
                }
            }
        }
        if blocking == usize::MAX {
            for j in 0..n {
                u[j] += step[j];
            }
            // Multipliers of the fixed surfaces: λ_j = −state_j ∂J/∂u_j / 2.
            let mut res = [0.0; 3];
            for (c, &x) in columns.iter().zip(u.iter()) {
                for i in 0..3 {
                    res[i] += c[i] * x;
                }
            }
            for i in 0..3 {
                res[i] = p.gamma * wv2[i] * (res[i] - d[i]);
            }
            let (mut worst, mut worst_j, mut size) = (0.0, usize::MAX, 0.0f64);
            for j in 0..n {
                if state[j] == 0 {
                    continue;
                }
                let g = wu2(j) * (u[j] - ud(j)) + dot(&columns[j], &res);
                size = size.max(g.abs());
                let lambda = -(state[j] as f64) * g;
                if lambda < worst {
                    (worst, worst_j) = (lambda, j);
                }
            }
            if worst_j == usize::MAX || worst >= -1e-12 * size.max(1.0) {
                return (iter, Termination::Converged);
            }
            state[worst_j] = 0;
        } else {
            for j in 0..n {
                u[j] += alpha * step[j];
            }
            let j = blocking;
            if step[j] > 0.0 {
                u[j] = hi[j];
                state[j] = 1;
            } else {
                u[j] = lo[j];
                state[j] = -1;
            }
        }
        for j in 0..n {
            u[j] = u[j].clamp(lo[j], hi[j]);
        }
    }
    (p.max_iterations, Termination::MaxIterations)
}
