//! Control allocation (Durham ch. 13 §13.3): surface positions **u** (n surfaces) that
//! produce a demanded moment **d** (m = 2 or 3 moments) through the moment-effectiveness
//! matrix B (m × n), within the position limits u_min ≤ u ≤ u_max (eq. 13.32) and, frame by
//! frame, the rate limits |u − u_prev| ≤ ρ Δt.
//!
//! Every method returns an [`Allocation`]: the positions, the moment B u they produce, the
//! error ‖B u − d‖ and whether the demand was met; the verdict *attainable* (d inside the
//! attainable moment set Φ of eq. 13.37) comes from the set itself, not from the method, so
//! a method that fails an attainable demand shows it. Saturation is a result, not an error.
//!
//! | method | file | what it solves |
//! |---|---|---|
//! | [`Method::Pinv`] | `inverse.rs` | u = P_W d, P_W = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹ (eqs. 13.44–13.45), limits ignored |
//! | [`Method::Clip`] | `inverse.rs` | P_W d clipped to the limits (as PX4's allocator) |
//! | [`Method::Cgi`] | `inverse.rs` | cascaded generalized inverse / redistributed pseudo-inverse (§13.3.6) |
//! | [`Method::Direct`] | `direct.rs` | Durham's direct allocation: d scaled to ∂Φ along its direction (§13.3.5) |
//! | [`Method::Wls`] | `wls.rs` | min ‖W_u(u−u_d)‖² + γ‖W_v(Bu−d)‖² by an active set (QCAT `wls_alloc`) |
//! | [`Method::Lp`] | `lp.rs` | min ‖Bu−d‖₁, then min ‖W(u−u_p)‖₁ at that error, by a bounded simplex (Bodson 2002) |
//!
//! The attainable moment set (vertices, facets, volume; eqs. 13.46–13.58) and the share of
//! it a method reaches are in `ams.rs`. Numerics: m ≤ 3, so every inverse is of an m × m
//! matrix (a symmetric eigen-decomposition, thresholded, for the pseudo-inverses); n is
//! free. [`Allocator::allocate_into`] allocates no memory.
//!
//! ```
//! use phugoid::allocation::{Allocator, Effectiveness, Method, Params, Problem};
//! // Two surfaces, two moments, B = I: the pseudo-inverse gives u = d.
//! let b = Effectiveness::from_rows(&[vec![1.0, 0.0], vec![0.0, 1.0]]).unwrap();
//! let p = Problem::new(b, vec![-1.0, -1.0], vec![1.0, 1.0]).unwrap();
//! let alloc = Allocator::new(p, Params::default()).unwrap();
//! let a = alloc.allocate(Method::Pinv, &[0.5, -0.25], None).unwrap();
//! assert_eq!(a.u, vec![0.5, -0.25]);
//! assert_eq!(a.attainable, Some(true));
//! ```

use serde::Serialize;

mod ams;
mod direct;
mod inverse;
mod linalg;
mod lp;
mod parse;
mod problem;
mod wls;

pub use ams::{Ams, Facet, Reach, ams, pinv_reachable_volume, reach_fraction};
pub use direct::facet_intersection;
pub use lp::LpParams;
pub use parse::{parse_demand, parse_limits, parse_matrix, parse_rates};
use problem::finite;
pub use problem::{AllocationError, Effectiveness, Problem, RateLimits, from_derivatives};
pub use wls::WlsParams;

crate::choice::choice! {
    /// An allocation method (`--method`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Method {
        /// Pseudo-inverse (weighted when weights are given), eqs. 13.44-13.45; limits ignored.
        Pinv = "pinv",
        /// Pseudo-inverse, then each surface clipped to its limits (PX4).
        Clip = "clip",
        /// Cascaded generalized inverse (redistributed pseudo-inverse), §13.3.6.
        Cgi = "cgi",
        /// Direct allocation: the demand scaled to the attainable set's boundary, §13.3.5.
        Direct = "direct",
        /// Weighted least squares by an active-set method (QCAT wls_alloc).
        Wls = "wls",
        /// Linear programming: least ℓ1 moment error, then least ℓ1 control (Bodson 2002).
        Lp = "lp",
    }
}

crate::choice::choice! {
    /// The unit of surface positions: B's columns are moments per this unit, bare limits
    /// are in it, and positions are reported in it.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    pub enum PositionUnit {
        /// Radians (angles with a unit, `25deg`, are converted).
        Rad = "rad",
        /// Degrees (angles with a unit, `0.4rad`, are converted).
        Deg = "deg",
        /// Pure numbers (Durham's ±1 examples); a value with a unit is an error.
        None = "none",
    }
}

impl PositionUnit {
    /// The column-name suffix of a position (`_rad`, `_deg`, or nothing).
    pub fn suffix(self) -> &'static str {
        match self {
            PositionUnit::Rad => "_rad",
            PositionUnit::Deg => "_deg",
            PositionUnit::None => "",
        }
    }

    /// Factor from radians to this unit (`None` for pure numbers).
    pub fn per_rad(self) -> Option<f64> {
        match self {
            PositionUnit::Rad => Some(1.0),
            PositionUnit::Deg => Some(180.0 / std::f64::consts::PI),
            PositionUnit::None => None,
        }
    }
}

/// Whether [`Allocator::allocate_into`] also decides attainability (d ∈ Φ, O(n²) work).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Decide it (fills [`Allocation::attainable`] and [`Allocation::scale`]).
    Compute,
    /// Leave it `None` (the fastest path).
    Skip,
}

/// Why an iterative method stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// A closed-form method, or an iteration that met its optimality conditions.
    Converged,
    /// The iteration cap was reached; the positions are the last (admissible) iterate.
    MaxIterations,
    /// A numerical breakdown of the LP (a singular basis or an unbounded ray, impossible in
    /// exact arithmetic); the positions are the last (admissible) iterate.
    Breakdown,
}

/// Tuning of the methods; `Default` is the unweighted problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Diagonal control weights W of uᵀWu (eq. 13.45) for the pseudo-inverse family; WLS
    /// uses W_u = W^½, the same norm; `None`: all 1.
    pub weights: Option<Vec<f64>>,
    /// The weighted-least-squares parameters (its preferred positions are also the LP's).
    pub wls: WlsParams,
    /// The linear-programming parameters.
    pub lp: LpParams,
    /// Relative tolerance of "demand met": ‖Bu − d‖ ≤ tol · max(1, ‖d‖).
    pub tolerance: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            weights: None,
            wls: WlsParams::default(),
            lp: LpParams::default(),
            tolerance: 1e-9,
        }
    }
}

/// The result of one allocation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Allocation {
    /// The method.
    pub method: Method,
    /// Surface positions, n of them.
    pub u: Vec<f64>,
    /// The moment produced, B u (m entries).
    pub achieved: Vec<f64>,
    /// ‖B u − d‖₂.
    pub error: f64,
    /// Whether the demand was met: error ≤ tol · max(1, ‖d‖), tol the
    /// [`Params::tolerance`] (for WLS at least 100/γ: its optimum trades an O(1/γ) moment
    /// error for control size).
    pub reached: bool,
    /// Whether every position is within the frame's limits (the pseudo-inverse ignores
    /// them; every other method is admissible by construction).
    pub admissible: bool,
    /// Whether d lies in the attainable moment set Φ (of the frame's limits), when decided.
    pub attainable: Option<bool>,
    /// The largest c with c·d ∈ Φ (Durham's c of eq. 13.54), when decided and finite.
    pub scale: Option<f64>,
    /// Surfaces at a limit (within 1e-12 of the limit's size).
    pub saturated: usize,
    /// Iterations (cascade steps, active-set changes, simplex pivots and bound flips; 0 for
    /// closed forms).
    pub iterations: usize,
    /// Why the method stopped.
    pub termination: Termination,
}

impl Allocation {
    /// An empty result for n surfaces and m moments, to be filled by
    /// [`Allocator::allocate_into`].
    pub fn new(n: usize, m: usize) -> Allocation {
        Allocation {
            method: Method::Pinv,
            u: vec![0.0; n],
            achieved: vec![0.0; m],
            error: 0.0,
            reached: false,
            admissible: true,
            attainable: None,
            scale: None,
            saturated: 0,
            iterations: 0,
            termination: Termination::Converged,
        }
    }
}

/// Scratch vectors of the iterative methods, so that an allocation allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    lo: Vec<f64>,
    hi: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    state: Vec<i8>,
    /// The LP's variable states (2n + 2m).
    lp: Vec<i8>,
}

impl Workspace {
    /// Scratch for n surfaces.
    pub fn new(n: usize) -> Workspace {
        Workspace {
            lo: vec![0.0; n],
            hi: vec![0.0; n],
            a: vec![0.0; n],
            b: vec![0.0; n],
            state: vec![0; n],
            lp: Vec::with_capacity(2 * n + 6),
        }
    }
}

/// A validated problem with everything precomputed: the (weighted) pseudo-inverse and the
/// facet normals of Φ. Build once, allocate many demands.
#[derive(Debug, Clone)]
pub struct Allocator {
    problem: Problem,
    params: Params,
    /// P_W (n rows of m-vectors, padded to 3).
    pinv: Vec<[f64; 3]>,
    /// Facet normals of Φ and n·b_j for every surface (see `direct.rs`).
    planes: direct::Planes,
}

impl Allocator {
    /// Validate (full row rank, positive weights) and precompute.
    pub fn new(problem: Problem, params: Params) -> Result<Allocator, AllocationError> {
        let b = &problem.b;
        let m = b.rows;
        let n = b.surfaces_len();
        // Rank: eigenvalues of B Bᵀ.
        let g = linalg::gram(&b.columns, None, m);
        let (vals, vecs) = linalg::sym_eigen(&g, m);
        let top = vals.iter().take(m).fold(0.0f64, |a, &v| a.max(v));
        let small: Vec<usize> = (0..m).filter(|&k| vals[k] <= 1e-12 * top).collect();
        if !small.is_empty() {
            let directions = small
                .iter()
                .map(|&k| {
                    let v = vecs[k];
                    let parts: Vec<String> = (0..m)
                        .map(|i| format!("{}={:.4}", b.moments[i], v[i] + 0.0))
                        .collect();
                    format!("({})", parts.join(", "))
                })
                .collect::<Vec<_>>()
                .join(" and ");
            return Err(AllocationError::RankDeficient {
                rank: m - small.len(),
                rows: m,
                directions,
            });
        }
        if let Some(w) = &params.weights {
            if w.len() != n {
                return Err(AllocationError::Count {
                    what: "weights".into(),
                    found: w.len(),
                    expected: n,
                });
            }
            for (j, &x) in w.iter().enumerate() {
                if x.is_nan() || x <= 0.0 || !x.is_finite() {
                    return Err(AllocationError::NotPositive {
                        what: format!("the weight of {}", b.surfaces[j]),
                        value: x,
                    });
                }
            }
        }
        params.wls.check(n, m)?;
        let pinv = inverse::weighted_pinv(&b.columns, params.weights.as_deref(), m);
        let planes = direct::Planes::new(&b.columns, m);
        Ok(Allocator {
            problem,
            params,
            pinv,
            planes,
        })
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The (weighted) pseudo-inverse P_W, n × m (row j: surface j).
    pub fn pinv(&self) -> Vec<Vec<f64>> {
        let m = self.problem.b.rows;
        self.pinv.iter().map(|r| r[..m].to_vec()).collect()
    }

    /// Check a demand: m finite values.
    fn check_demand(&self, d: &[f64]) -> Result<[f64; 3], AllocationError> {
        let b = &self.problem.b;
        if d.len() != b.rows {
            return Err(AllocationError::Count {
                what: "the demand".into(),
                found: d.len(),
                expected: b.rows,
            });
        }
        let mut out = [0.0; 3];
        for i in 0..b.rows {
            out[i] = finite(|| format!("the demanded {}", b.moments[i]), d[i])?;
        }
        Ok(out)
    }

    fn check_previous(&self, previous: Option<&[f64]>) -> Result<(), AllocationError> {
        if let Some(p) = previous {
            let n = self.problem.b.surfaces_len();
            if p.len() != n {
                return Err(AllocationError::Count {
                    what: "previous positions".into(),
                    found: p.len(),
                    expected: n,
                });
            }
            for (j, &x) in p.iter().enumerate() {
                finite(
                    || format!("the previous position of {}", self.problem.b.surfaces[j]),
                    x,
                )?;
            }
        }
        Ok(())
    }

    /// The frame's box: position limits intersected with the rate limits around `previous`
    /// (previous positions outside the limits are first clamped into them).
    fn frame_box(&self, previous: Option<&[f64]>, lo: &mut [f64], hi: &mut [f64]) {
        let p = &self.problem;
        lo.copy_from_slice(&p.min);
        hi.copy_from_slice(&p.max);
        if let (Some(r), Some(prev)) = (&p.rate, previous) {
            for j in 0..lo.len() {
                let u0 = prev[j].clamp(p.min[j], p.max[j]);
                let step = r.rate[j] * r.dt;
                lo[j] = (u0 - step).max(p.min[j]);
                hi[j] = (u0 + step).min(p.max[j]);
            }
        }
    }

    /// Allocate one demand (m values) with `method`; `previous` positions make it a frame of
    /// a rate-limited sequence (and the direct method's reference point). Decides
    /// attainability.
    pub fn allocate(
        &self,
        method: Method,
        demand: &[f64],
        previous: Option<&[f64]>,
    ) -> Result<Allocation, AllocationError> {
        let b = &self.problem.b;
        let mut out = Allocation::new(b.surfaces_len(), b.rows);
        let mut ws = Workspace::new(b.surfaces_len());
        self.allocate_into(
            method,
            demand,
            previous,
            Verdict::Compute,
            &mut out,
            &mut ws,
        )?;
        Ok(out)
    }

    /// [`Allocator::allocate`] into a reused result and workspace (no memory allocated).
    pub fn allocate_into(
        &self,
        method: Method,
        demand: &[f64],
        previous: Option<&[f64]>,
        verdict: Verdict,
        out: &mut Allocation,
        ws: &mut Workspace,
    ) -> Result<(), AllocationError> {
        let d = self.check_demand(demand)?;
        self.check_previous(previous)?;
        let p = &self.problem;
        let m = p.b.rows;
        let n = p.b.surfaces_len();
        ws.lo.resize(n, 0.0);
        ws.hi.resize(n, 0.0);
        ws.a.resize(n, 0.0);
        ws.b.resize(n, 0.0);
        ws.state.resize(n, 0);
        ws.lp.reserve(2 * n + 2 * m);
        out.u.resize(n, 0.0);
        out.achieved.resize(m, 0.0);
        let (mut lo, mut hi) = (std::mem::take(&mut ws.lo), std::mem::take(&mut ws.hi));
        self.frame_box(previous, &mut lo, &mut hi);
        out.method = method;
        out.iterations = 0;
        out.termination = Termination::Converged;
        match method {
            Method::Pinv => inverse::apply(&self.pinv, &d, &mut out.u),
            Method::Clip => {
                inverse::apply(&self.pinv, &d, &mut out.u);
                for j in 0..n {
                    out.u[j] = out.u[j].clamp(lo[j], hi[j]);
                }
            }
            Method::Cgi => {
                out.iterations = inverse::cgi(&p.b.columns, m, &d, &lo, &hi, &mut out.u, ws);
            }
            Method::Direct => {
                out.iterations = direct::direct(self, &d, previous, &lo, &hi, &mut out.u, ws);
            }
            Method::Wls => {
                let (it, term) = wls::solve(
                    &p.b.columns,
                    m,
                    &self.params,
                    &d,
                    previous,
                    &lo,
                    &hi,
                    &mut out.u,
                    ws,
                );
                out.iterations = it;
                out.termination = term;
            }
            Method::Lp => {
                let (it, term) =
                    lp::solve(&p.b.columns, m, &self.params, &d, &lo, &hi, &mut out.u, ws);
                out.iterations = it;
                out.termination = term;
            }
        }
        let bu = p.b.times(&out.u);
        out.achieved.copy_from_slice(&bu[..m]);
        out.error = (0..m).map(|i| (bu[i] - d[i]).powi(2)).sum::<f64>().sqrt();
        let dn = (0..m).map(|i| d[i] * d[i]).sum::<f64>().sqrt();
        let tol = match method {
            Method::Wls => self.params.tolerance.max(100.0 / self.params.wls.gamma),
            _ => self.params.tolerance,
        };
        out.reached = out.error <= tol * dn.max(1.0);
        out.admissible = (0..n).all(|j| {
            let slack = 1e-12 * (hi[j] - lo[j]).abs().max(1.0);
            out.u[j] >= lo[j] - slack && out.u[j] <= hi[j] + slack
        });
        out.saturated = (0..n)
            .filter(|&j| {
                let tol = 1e-12 * (hi[j] - lo[j]).abs().max(1.0);
                (out.u[j] - lo[j]).abs() <= tol || (out.u[j] - hi[j]).abs() <= tol
            })
            .count();
        match verdict {
            Verdict::Compute => {
                let (c_lo, c_hi, inside) = self.planes.scale_range(&d, &lo, &hi);
                out.attainable = Some(inside);
                out.scale = (c_lo <= c_hi && c_hi.is_finite()).then_some(c_hi);
            }
            Verdict::Skip => {
                out.attainable = None;
                out.scale = None;
            }
        }
        ws.lo = lo;
        ws.hi = hi;
        Ok(())
    }

    /// Whether d lies in Φ (of the position limits), and the range [c_lo, c_hi] of scale
    /// factors c with c·d ∈ Φ (empty when c_lo > c_hi).
    pub fn attainability(&self, demand: &[f64]) -> Result<(bool, f64, f64), AllocationError> {
        let d = self.check_demand(demand)?;
        let (c_lo, c_hi, inside) =
            self.planes
                .scale_range(&d, &self.problem.min, &self.problem.max);
        Ok((inside, c_lo, c_hi))
    }
}
