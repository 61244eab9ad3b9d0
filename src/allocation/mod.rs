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

use crate::error::{Classify, ErrorKind};

mod ams;
mod direct;
mod inverse;
mod linalg;
mod parse;
mod wls;

pub use ams::{Ams, Facet, Reach, ams, pinv_reachable_volume, reach_fraction};
pub use direct::facet_intersection;
pub use parse::{parse_demand, parse_limits, parse_matrix, parse_rates};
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
}

/// Errors of the allocation problem's data. All are input errors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AllocationError {
    /// B must have 2 or 3 rows.
    #[error("the effectiveness matrix has {rows} rows: allocation is for 2 or 3 moments")]
    Rows {
        /// Rows found.
        rows: usize,
    },
    /// Rows of different lengths.
    #[error("row {row} of the effectiveness matrix has {found} entries, row 1 has {expected}")]
    Ragged {
        /// Row (from 1).
        row: usize,
        /// Entries in that row.
        found: usize,
        /// Entries in row 1.
        expected: usize,
    },
    /// Fewer surfaces than moments.
    #[error(
        "the effectiveness matrix has {cols} surface(s) for {rows} moments: allocation needs \
         at least as many surfaces as moments"
    )]
    TooFewSurfaces {
        /// Moments.
        rows: usize,
        /// Surfaces.
        cols: usize,
    },
    /// B does not have full row rank: some moments cannot be produced.
    #[error(
        "the effectiveness matrix has rank {rank} for {rows} moments: no combination of \
         surfaces produces a moment along {directions}"
    )]
    RankDeficient {
        /// Numerical rank.
        rank: usize,
        /// Moments.
        rows: usize,
        /// The unreachable moment directions (unit vectors, named by moment).
        directions: String,
    },
    /// A NaN or an infinity.
    #[error("{what} is not a finite number")]
    NonFinite {
        /// Which value.
        what: String,
    },
    /// A lower limit above the upper one.
    #[error("surface {surface}: the lower limit {min} is above the upper limit {max}")]
    LimitsInverted {
        /// Surface name.
        surface: String,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A vector of the wrong length.
    #[error("{what}: {found} values for {expected}")]
    Count {
        /// Which vector.
        what: String,
        /// Length given.
        found: usize,
        /// Length needed.
        expected: usize,
    },
    /// A surface name that is not one of the problem's surfaces.
    #[error("unknown surface `{name}`{}; the surfaces are {known}", hint.as_ref().map(|h| format!(" (did you mean `{h}`?)")).unwrap_or_default())]
    UnknownSurface {
        /// The name given.
        name: String,
        /// The nearest known name.
        hint: Option<String>,
        /// Every surface name.
        known: String,
    },
    /// A moment name that is not one of the problem's moments.
    #[error("unknown moment `{name}`; the moments are {known}")]
    UnknownMoment {
        /// The name given.
        name: String,
        /// Every moment name.
        known: String,
    },
    /// A value that is not positive where it must be (weights, rate limits, time step).
    #[error("{what} is {value}: it must be positive")]
    NotPositive {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
    },
    /// Text that does not follow a grammar.
    #[error("`{text}`: {reason}")]
    Syntax {
        /// The text.
        text: String,
        /// What is wrong.
        reason: String,
    },
}

impl Classify for AllocationError {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Input
    }
}

fn finite(what: impl FnOnce() -> String, x: f64) -> Result<f64, AllocationError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(AllocationError::NonFinite { what: what() })
    }
}

/// The moment-effectiveness matrix B (m × n), with names for its rows (moments) and columns
/// (surfaces). Columns are stored as 3-vectors (the third entry 0 when m = 2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Effectiveness {
    /// m, the number of moments (2 or 3).
    pub rows: usize,
    /// Column j: the moments per unit position of surface j.
    pub columns: Vec<[f64; 3]>,
    /// Moment names, m of them (default `l, m, n`; `l, n` for m = 2).
    pub moments: Vec<String>,
    /// Surface names, n of them (default `u1`, `u2`, …).
    pub surfaces: Vec<String>,
}

impl Effectiveness {
    /// B from its rows, with default names. Checks the shape and finiteness only (rank is
    /// checked by [`Allocator::new`]).
    pub fn from_rows(rows: &[Vec<f64>]) -> Result<Effectiveness, AllocationError> {
        let m = rows.len();
        if !(2..=3).contains(&m) {
            return Err(AllocationError::Rows { rows: m });
        }
        let n = rows[0].len();
        for (i, r) in rows.iter().enumerate() {
            if r.len() != n {
                return Err(AllocationError::Ragged {
                    row: i + 1,
                    found: r.len(),
                    expected: n,
                });
            }
            for (j, &x) in r.iter().enumerate() {
                finite(|| format!("B[{}][{}]", i + 1, j + 1), x)?;
            }
        }
        if n < m {
            return Err(AllocationError::TooFewSurfaces { rows: m, cols: n });
        }
        let columns = (0..n)
            .map(|j| {
                let mut c = [0.0; 3];
                for (i, r) in rows.iter().enumerate() {
                    c[i] = r[j];
                }
                c
            })
            .collect();
        let moments = if m == 3 {
            vec!["l".into(), "m".into(), "n".into()]
        } else {
            vec!["l".into(), "n".into()]
        };
        Ok(Effectiveness {
            rows: m,
            columns,
            moments,
            surfaces: (1..=n).map(|j| format!("u{j}")).collect(),
        })
    }

    /// The same matrix with these surface names (n of them, distinct).
    pub fn with_surfaces(mut self, names: Vec<String>) -> Result<Self, AllocationError> {
        if names.len() != self.columns.len() {
            return Err(AllocationError::Count {
                what: "surface names".into(),
                found: names.len(),
                expected: self.columns.len(),
            });
        }
        self.surfaces = names;
        Ok(self)
    }

    /// The same matrix with these moment names (m of them).
    pub fn with_moments(mut self, names: Vec<String>) -> Result<Self, AllocationError> {
        if names.len() != self.rows {
            return Err(AllocationError::Count {
                what: "moment names".into(),
                found: names.len(),
                expected: self.rows,
            });
        }
        self.moments = names;
        Ok(self)
    }

    /// n, the number of surfaces.
    pub fn surfaces_len(&self) -> usize {
        self.columns.len()
    }

    /// B u (3-vector, third entry 0 when m = 2).
    pub fn times(&self, u: &[f64]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (c, &x) in self.columns.iter().zip(u) {
            out[0] += c[0] * x;
            out[1] += c[1] * x;
            out[2] += c[2] * x;
        }
        out
    }

    /// Index of a surface by name, or an error with a "did you mean".
    pub fn surface_index(&self, name: &str) -> Result<usize, AllocationError> {
        self.surfaces.iter().position(|s| s == name).ok_or_else(|| {
            let known: Vec<&str> = self.surfaces.iter().map(String::as_str).collect();
            AllocationError::UnknownSurface {
                name: name.to_string(),
                hint: crate::suggest::did_you_mean(name, &known).map(str::to_string),
                known: known.join(", "),
            }
        })
    }
}

/// Rate limits for frame-wise allocation: in one frame of `dt` a surface moves at most
/// `rate[j]·dt` from its previous position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateLimits {
    /// Largest rate of each surface (position unit per second), positive.
    pub rate: Vec<f64>,
    /// Frame time step (s), positive.
    pub dt: f64,
}

/// An allocation problem: B and the limits of eq. 13.32 (and optional rate limits).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Problem {
    /// The effectiveness matrix.
    pub b: Effectiveness,
    /// Lower position limits u_min.
    pub min: Vec<f64>,
    /// Upper position limits u_max.
    pub max: Vec<f64>,
    /// Rate limits (frame-wise allocation), if any.
    pub rate: Option<RateLimits>,
}

impl Problem {
    /// A problem with position limits; checks counts, finiteness and min ≤ max.
    pub fn new(b: Effectiveness, min: Vec<f64>, max: Vec<f64>) -> Result<Problem, AllocationError> {
        let n = b.surfaces_len();
        for (what, v) in [("lower limits", &min), ("upper limits", &max)] {
            if v.len() != n {
                return Err(AllocationError::Count {
                    what: what.into(),
                    found: v.len(),
                    expected: n,
                });
            }
        }
        for j in 0..n {
            let name = &b.surfaces[j];
            finite(|| format!("the lower limit of {name}"), min[j])?;
            finite(|| format!("the upper limit of {name}"), max[j])?;
            if min[j] > max[j] {
                return Err(AllocationError::LimitsInverted {
                    surface: name.clone(),
                    min: min[j],
                    max: max[j],
                });
            }
        }
        Ok(Problem {
            b,
            min,
            max,
            rate: None,
        })
    }

    /// The same problem with rate limits (frame-wise allocation).
    pub fn with_rates(mut self, rate: RateLimits) -> Result<Problem, AllocationError> {
        let n = self.b.surfaces_len();
        if rate.rate.len() != n {
            return Err(AllocationError::Count {
                what: "rate limits".into(),
                found: rate.rate.len(),
                expected: n,
            });
        }
        for (j, &r) in rate.rate.iter().enumerate() {
            if r.is_nan() || r <= 0.0 || !r.is_finite() {
                return Err(AllocationError::NotPositive {
                    what: format!("the rate limit of {}", self.b.surfaces[j]),
                    value: r,
                });
            }
        }
        if rate.dt.is_nan() || rate.dt <= 0.0 || !rate.dt.is_finite() {
            return Err(AllocationError::NotPositive {
                what: "the frame time step".into(),
                value: rate.dt,
            });
        }
        self.rate = Some(rate);
        Ok(self)
    }
}

/// Tuning of the methods; `Default` is the unweighted problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Diagonal control weights W of uᵀWu (eq. 13.45) for the pseudo-inverse family; WLS
    /// uses W_u = W^½, the same norm; `None`: all 1.
    pub weights: Option<Vec<f64>>,
    /// The weighted-least-squares parameters.
    pub wls: WlsParams,
    /// Relative tolerance of "demand met": ‖Bu − d‖ ≤ tol · max(1, ‖d‖).
    pub tolerance: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            weights: None,
            wls: WlsParams::default(),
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
    /// Iterations (cascade steps, active-set changes; 0 for closed forms).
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

/// B of a derivative aircraft's moment control derivatives (stability axes, per rad): rows
/// C_ℓ, C_m, C_n; one column per surface control (pitch δ_m: C_m_δm; roll δ_ℓ: C_ℓ_δℓ, C_n_δℓ;
/// yaw δ_n: C_ℓ_δn, C_n_δn), named as in the file's `[controls]`; and its limits (rad) where
/// the file gives them (`None` where it does not).
pub fn from_derivatives(
    ac: &crate::aircraft::DerivativeAircraft,
) -> (Effectiveness, Vec<Option<(f64, f64)>>) {
    use crate::effector::ControlRole;
    let d = &ac.derivatives;
    let mut columns = Vec::new();
    let mut names = Vec::new();
    let mut limits = Vec::new();
    for (role, col) in [
        (ControlRole::Pitch, [0.0, d.cm_dm, 0.0]),
        (ControlRole::Roll, [d.c_roll_dl, 0.0, d.cn_dl]),
        (ControlRole::Yaw, [d.c_roll_dn, 0.0, d.cn_dn]),
    ] {
        let c = ac.control(role);
        columns.push(col);
        names.push(c.name.clone());
        limits.push(c.min.zip(c.max));
    }
    (
        Effectiveness {
            rows: 3,
            columns,
            moments: vec!["Cl".into(), "Cm".into(), "Cn".into()],
            surfaces: names,
        },
        limits,
    )
}
