//! The allocation problem's data: the effectiveness matrix, the limits, and their errors
//! (every one an input error).

use serde::Serialize;

use crate::error::{Classify, ErrorKind};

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

pub(crate) fn finite(what: impl FnOnce() -> String, x: f64) -> Result<f64, AllocationError> {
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
