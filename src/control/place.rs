//! Pole placement by state feedback (issue #15, part 2): the gain K of u = −K x that gives
//! A − B K the requested eigenvalues, and single-input output feedback (gains on a chosen
//! set of measured states only) that places as many poles as it has gains.
//!
//! **Controllability.** Each open-loop eigenvalue λ of A is tested by the PBH rank test:
//! λ is uncontrollable (no gain moves it) when rank [λI − A, B] < n, decided by the smallest
//! singular value of that n × (n + m) complex matrix against 1e-10 ‖[A B]‖_F.
//!
//! **Single input (m = 1): Ackermann's formula.** K = e_nᵀ 𝒞⁻¹ φ(A), with 𝒞 = [b, Ab, …,
//! A^{n−1} b] the controllability matrix and φ(s) = Π (s − λ_j) the desired characteristic
//! polynomial; e_nᵀ 𝒞⁻¹ is found by an LU solve of 𝒞ᵀ w = e_n and wᵀ φ(A) by the row
//! recurrence r_k = r_{k−1} A (no matrix powers formed). Any multiplicity is allowed. 𝒞 is
//! ill-conditioned for larger n; when the achieved poles miss the request by more than
//! 1e-9 (relative) and the requested poles are distinct, the eigenvector method below is
//! used instead (for m = 1 it needs no iteration: each eigenvector is fixed).
//!
//! **Several inputs: Kautsky–Nichols–Van Dooren (1985) method 0**, as
//! `scipy.signal.place_poles(method="KNV0")`, here in complex arithmetic so that complex
//! poles are handled too. With B = [U₀ U₁] [Z; 0] (QR), every closed-loop eigenvector x_j
//! of λ_j must lie in S_j = ker U₁ᵀ (A − λ_j I) (dimension m). Starting from a vector of
//! each S_j, each x_j in turn is replaced by the normalized projection onto S_j of the
//! vector orthogonal to all the other columns of X (the j-th row of X⁻¹, conjugated), which
//! makes X better conditioned (the closed loop more robust) at every step; the partner of a
//! complex pole takes the conjugate vector, so that X Λ X⁻¹ is real. Sweeps stop when
//! |det X| (columns of unit length) changes by less than 1e-3 relative, or after 30. Then
//! K = Z⁻¹ U₀ᵀ (A − X Λ X⁻¹). A pole may be requested at most rank B times.
//!
//! **Output feedback (one input, gains k on measured states C x).** With M = λI − A
//! nonsingular, det(λI − A + b k C) = det M (1 + k C M⁻¹ b), so λ is a closed-loop root
//! exactly when k · (C M⁻¹ b) = −1: one linear equation per real pole, two (real and
//! imaginary parts) per complex pair. As many equations as gains: solved exactly; more:
//! least squares (the report says so, with the residual); fewer: the minimum-norm solution.
//!
//! In Durham's convention u = K_D y + r (Fig. 12.3) the designed law is K_D = −K.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use crate::error::{Classify, ErrorKind};

type C64 = Complex<f64>;

/// Why poles could not be placed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlaceError {
    /// Matrices of inconsistent sizes or non-finite entries, or dependent inputs.
    #[error("{0}")]
    Shape(String),
    /// The requested poles: wrong count, not in conjugate pairs, non-finite, too repeated.
    #[error("{0}")]
    Poles(String),
    /// A mode no gain moves.
    #[error(
        "the mode at λ = {mode} is not controllable by the inputs (PBH test: rank [λI − A, B] = \
         {rank} < {n}); no state feedback moves it"
    )]
    Uncontrollable {
        /// The uncontrollable eigenvalue.
        mode: String,
        /// The uncontrollable eigenvalue as a number.
        eigenvalue: Root,
        /// Numerical rank of [λI − A, B].
        rank: usize,
        /// States.
        n: usize,
    },
    /// The closed loop is too ill-conditioned: the achieved poles miss the request.
    #[error(
        "the placed poles miss the requested ones by {error:.1e} (relative): the closed loop is \
         too ill-conditioned for these targets"
    )]
    Inaccurate {
        /// Largest relative pole error.
        error: f64,
    },
    /// Output feedback: a requested pole is an open-loop eigenvalue, or the equations are
    /// degenerate.
    #[error("{0}")]
    Output(String),
}

impl Classify for PlaceError {
    fn kind(&self) -> ErrorKind {
        match self {
            PlaceError::Shape(_) | PlaceError::Poles(_) => ErrorKind::Input,
            _ => ErrorKind::Analysis,
        }
    }
}

/// A complex number, serialized as `{re, im}`.
pub type Root = crate::modes::Root;

/// A pole placement by state feedback.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Placement {
    /// K (m × n) of u = −K x, one row per input.
    pub gain: Vec<Vec<f64>>,
    /// `ackermann` or `knv0`.
    pub method: &'static str,
    /// KNV sweeps (0 for Ackermann).
    pub sweeps: usize,
    /// The requested poles, in the order given.
    pub requested: Vec<Root>,
    /// Eigenvalues of A − B K, each matched to the requested pole of the same index.
    pub closed_loop_poles: Vec<Root>,
    /// max_j |achieved_j − requested_j| / max(|requested_j|, 1e-12 max |requested|).
    pub pole_error: f64,
    /// Reciprocal 2-norm condition number of the closed-loop eigenvector matrix (KNV; 0
    /// when not formed): near 1 is robust, near 0 fragile.
    pub eigenvector_rcond: f64,
}

/// A single-input output-feedback placement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputPlacement {
    /// k of u = −k · (C x), one per measured state.
    pub gain: Vec<f64>,
    /// Real equations (1 per real pole, 2 per complex pair) and gains.
    pub equations: usize,
    /// Number of gains.
    pub unknowns: usize,
    /// `exact`, `least squares` or `minimum norm`.
    pub solution: &'static str,
    /// ‖E k − f‖ of the linear equations (0 up to rounding when exact).
    pub residual: f64,
    /// The requested poles.
    pub requested: Vec<Root>,
    /// All eigenvalues of A − b k C.
    pub closed_loop_poles: Vec<Root>,
    /// For each requested pole, the distance to the nearest closed-loop pole, relative.
    pub pole_error: f64,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// `-2.0000 + 2.0000j`.
pub fn fmt_root(c: C64) -> String {
    if c.im == 0.0 {
        format!("{:.4}", c.re)
    } else {
        format!(
            "{:.4} {} {:.4}j",
            c.re,
            if c.im < 0.0 { '-' } else { '+' },
            c.im.abs()
        )
    }
}

fn check_shapes(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(), PlaceError> {
    let n = a.nrows();
    if n == 0 || a.ncols() != n || b.nrows() != n || b.ncols() == 0 {
        return Err(PlaceError::Shape(format!(
            "placement needs A n × n and B n × m, m ≥ 1 (got A {:?}, B {:?})",
            a.shape(),
            b.shape()
        )));
    }
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(PlaceError::Shape("a matrix has a non-finite entry".into()));
    }
    Ok(())
}

/// The poles checked (finite, conjugates in pairs) and made exactly conjugate-symmetric,
/// reordered so that each complex pole with Im > 0 is followed by its conjugate.
pub fn pair_poles(poles: &[C64]) -> Result<Vec<C64>, PlaceError> {
    if let Some(p) = poles
        .iter()
        .find(|p| !p.re.is_finite() || !p.im.is_finite())
    {
        return Err(PlaceError::Poles(format!("pole {p} is not finite")));
    }
    let scale = poles
        .iter()
        .map(|p| p.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let mut used = vec![false; poles.len()];
    let mut out = Vec::with_capacity(poles.len());
    for i in 0..poles.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let p = poles[i];
        if p.im.abs() <= 1e-14 * scale {
            out.push(C64::new(p.re, 0.0));
            continue;
        }
        let partner = (0..poles.len())
            .filter(|&k| !used[k])
            .min_by(|&x, &y| {
                (poles[x] - p.conj())
                    .norm()
                    .total_cmp(&(poles[y] - p.conj()).norm())
            })
            .filter(|&k| (poles[k] - p.conj()).norm() <= 1e-12 * scale);
        let Some(k) = partner else {
            return Err(PlaceError::Poles(format!(
                "complex pole {} has no conjugate {} in the list: a real gain places complex \
                 poles in conjugate pairs",
                fmt_root(p),
                fmt_root(p.conj())
            )));
        };
        used[k] = true;
        let upper = C64::new(p.re, p.im.abs());
        out.push(upper);
        out.push(upper.conj());
    }
    Ok(out)
}

/// The open-loop eigenvalues of A that the inputs B cannot move (PBH test), with the rank
/// of [λI − A, B] of each.
pub fn uncontrollable_modes(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
) -> Result<Vec<(C64, usize)>, PlaceError> {
    check_shapes(a, b)?;
    let (n, m) = (a.nrows(), b.ncols());
    let eig = crate::eigen::eigenvalues(a).map_err(|e| PlaceError::Shape(e.to_string()))?;
    let tol = 1e-10 * (a.norm_squared() + b.norm_squared()).sqrt().max(1e-300);
    let mut out = Vec::new();
    for lambda in eig.into_iter().filter(|l| l.im >= 0.0) {
        let pbh = DMatrix::from_fn(n, n + m, |i, j| {
            if j < n {
                let d = if i == j { lambda } else { C64::new(0.0, 0.0) };
                d - C64::new(a[(i, j)], 0.0)
            } else {
                C64::new(b[(i, j - n)], 0.0)
            }
        });
        let sv = pbh.singular_values();
        let rank = sv.iter().filter(|s| **s > tol).count();
        if rank < n {
            out.push((lambda, rank));
        }
    }
    Ok(out)
}

fn controllable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(), PlaceError> {
    if let Some((lambda, rank)) = uncontrollable_modes(a, b)?.into_iter().next() {
        return Err(PlaceError::Uncontrollable {
            mode: fmt_root(lambda),
            eigenvalue: lambda.into(),
            rank,
            n: a.nrows(),
        });
    }
    Ok(())
}

/// Coefficients of Π (s − p_j), highest power first (leading 1), real parts.
fn poly(poles: &[C64]) -> Vec<f64> {
    let mut c = vec![C64::new(1.0, 0.0)];
    for p in poles {
        let mut next = vec![C64::new(0.0, 0.0); c.len() + 1];
        for (i, ci) in c.iter().enumerate() {
            next[i] += ci;
            next[i + 1] -= ci * p;
        }
        c = next;
    }
    c.into_iter().map(|x| x.re).collect()
}

/// Ackermann's formula for a single input (module docs): K (1 × n) of u = −K x.
pub fn ackermann(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    poles: &[C64],
) -> Result<DMatrix<f64>, PlaceError> {
    let n = a.nrows();
    let mut ctrb = DMatrix::zeros(n, n);
    let mut col = b.column(0).into_owned();
    for k in 0..n {
        ctrb.set_column(k, &col);
        col = a * col;
    }
    let mut e = DVector::zeros(n);
    e[n - 1] = 1.0;
    let w = ctrb
        .transpose()
        .lu()
        .solve(&e)
        .ok_or_else(|| PlaceError::Output("the controllability matrix is singular".into()))?;
    let c = poly(poles);
    // K = Σ_k c_{n−k} wᵀ A^k, c_0 = 1 the coefficient of s^n.
    let mut r = w.transpose();
    let mut k = r.clone() * c[n];
    for ck in c[..n].iter().rev() {
        r = &r * a;
        k += &r * *ck;
    }
    Ok(DMatrix::from_row_slice(1, n, k.as_slice()))
}

/// Orthonormal basis (columns) of the null space of the wide matrix M (r × n, r < n) of
/// full row rank: the last n − r columns of the complete QR of Mᴴ.
fn null_space(mh: DMatrix<C64>) -> DMatrix<C64> {
    let (n, r) = mh.shape();
    let mut aug = DMatrix::zeros(n, r + n);
    aug.view_mut((0, 0), (n, r)).copy_from(&mh);
    for i in 0..n {
        aug[(i, r + i)] = C64::new(1.0, 0.0);
    }
    let q = aug.qr().q();
    q.columns(r, n - r).into_owned()
}

/// KNV method 0 (module docs): K (m × n) of u = −K x, the sweeps and rcond(X).
fn knv0(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    poles: &[C64],
) -> Result<(DMatrix<f64>, usize, f64), PlaceError> {
    let (n, m) = (a.nrows(), b.ncols());
    // B = [U0 U1] [Z; 0] by the QR of [B | I].
    let mut aug = DMatrix::zeros(n, m + n);
    aug.view_mut((0, 0), (n, m)).copy_from(b);
    for i in 0..n {
        aug[(i, m + i)] = 1.0;
    }
    let qr = aug.qr();
    let (q, r) = (qr.q(), qr.r());
    let z = r.view((0, 0), (m, m)).into_owned();
    let zmax = z.diagonal().abs().max();
    if z.diagonal()
        .iter()
        .any(|d| d.abs() <= 1e-12 * zmax.max(1e-300))
    {
        return Err(PlaceError::Shape(
            "the inputs are linearly dependent (rank B < m): drop one".into(),
        ));
    }
    let u0 = q.columns(0, m).into_owned();
    let u1t = q.columns(m, n - m).transpose();
    let ac = a.map(|v| C64::new(v, 0.0));
    let u1c = u1t.map(|v| C64::new(v, 0.0));
    // Bases S_j (n × m): computed for real poles and Im > 0, conjugated for the partner.
    let mut bases: Vec<DMatrix<C64>> = Vec::with_capacity(n);
    let mut j = 0;
    while j < n {
        let p = poles[j];
        let s = if m == n {
            DMatrix::identity(n, n)
        } else {
            let mut shifted = ac.clone();
            for i in 0..n {
                shifted[(i, i)] -= p;
            }
            null_space((&u1c * shifted).adjoint())
        };
        if p.im != 0.0 {
            bases.push(s.clone());
            bases.push(s.map(|v| v.conj()));
            j += 2;
        } else {
            bases.push(s.map(|v| C64::new(v.re, 0.0)));
            j += 1;
        }
    }
    // Initial X: a fixed pseudo-random combination of each basis (complex for a complex
    // pole, so that x and its conjugate are independent), normalized.
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut x = DMatrix::<C64>::zeros(n, n);
    let mut j = 0;
    while j < n {
        let complex = poles[j].im != 0.0;
        let s = &bases[j];
        let mut v = DVector::<C64>::zeros(n);
        for c in 0..m {
            let w = C64::new(1.0 + next(), if complex { next() } else { 0.0 });
            v += s.column(c) * w;
        }
        let v = &v / C64::new(v.norm(), 0.0);
        x.set_column(j, &v);
        if complex {
            x.set_column(j + 1, &v.map(|c| c.conj()));
            j += 2;
        } else {
            j += 1;
        }
    }
    let mut sweeps = 0;
    if m > 1 {
        let mut det_prev = x.clone().lu().determinant().norm();
        while sweeps < 30 {
            sweeps += 1;
            let mut j = 0;
            while j < n {
                let step = if poles[j].im != 0.0 { 2 } else { 1 };
                if let Some(inv) = x.clone().try_inverse() {
                    // y ⟂ every column but j: the conjugated j-th row of X⁻¹.
                    let y = inv.row(j).adjoint();
                    let s = &bases[j];
                    let proj = s * (s.adjoint() * &y);
                    let norm = proj.norm();
                    if norm > 1e-300 {
                        let mut v = proj / C64::new(norm, 0.0);
                        if step == 1 {
                            v = v.map(|c| C64::new(c.re, 0.0));
                            let nv = v.norm();
                            if nv > 1e-300 {
                                v /= C64::new(nv, 0.0);
                                x.set_column(j, &v);
                            }
                        } else {
                            x.set_column(j, &v);
                            x.set_column(j + 1, &v.map(|c| c.conj()));
                        }
                    }
                }
                j += step;
            }
            let det = x.clone().lu().determinant().norm();
            if (det - det_prev).abs() <= 1e-3 * det.max(1e-300) {
                break;
            }
            det_prev = det;
        }
    }
    let sv = x.singular_values();
    let rcond = sv.min() / sv.max();
    let xinv = x.clone().try_inverse().ok_or_else(|| {
        PlaceError::Poles(
            "no independent closed-loop eigenvectors for these poles (a pole repeated more \
             often than the inputs allow?)"
                .into(),
        )
    })?;
    let lambda = DMatrix::from_diagonal(&DVector::from_column_slice(poles));
    let m_cl = (&x * lambda * xinv).map(|c| c.re);
    let rhs = u0.transpose() * (a - m_cl);
    let k = z
        .solve_upper_triangular(&rhs)
        .ok_or_else(|| PlaceError::Shape("the inputs are linearly dependent".into()))?;
    Ok((k, sweeps, rcond))
}

/// Achieved poles matched greedily to the requested ones, and the largest relative error.
fn matched(achieved: &[C64], requested: &[C64]) -> (Vec<C64>, f64) {
    let scale = requested.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let mut used = vec![false; achieved.len()];
    let mut out = Vec::with_capacity(requested.len());
    let mut err: f64 = 0.0;
    for r in requested {
        let best = (0..achieved.len()).filter(|&k| !used[k]).min_by(|&x, &y| {
            (achieved[x] - r)
                .norm()
                .total_cmp(&(achieved[y] - r).norm())
        });
        let Some(k) = best else { break };
        used[k] = true;
        out.push(achieved[k]);
        err = err.max((achieved[k] - r).norm() / r.norm().max(1e-12 * scale).max(1e-300));
    }
    (out, err)
}

fn closed_loop(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<Vec<C64>, PlaceError> {
    crate::eigen::eigenvalues(&(a - b * k)).map_err(|e| PlaceError::Shape(e.to_string()))
}

/// A gain, its method, sweeps, rcond(X), matched poles and pole error.
type Candidate = (DMatrix<f64>, &'static str, usize, f64, Vec<C64>, f64);

/// Place the eigenvalues of A − B K at `poles` (all n of them; module docs).
pub fn place(a: &DMatrix<f64>, b: &DMatrix<f64>, poles: &[C64]) -> Result<Placement, PlaceError> {
    check_shapes(a, b)?;
    let (n, m) = (a.nrows(), b.ncols());
    if poles.len() != n {
        return Err(PlaceError::Poles(format!(
            "{} poles given for a {n}-state model: state feedback places all {n}",
            poles.len()
        )));
    }
    let poles = pair_poles(poles)?;
    if m > 1 {
        for p in &poles {
            let count = poles.iter().filter(|q| *q == p).count();
            if count > m {
                return Err(PlaceError::Poles(format!(
                    "pole {} is requested {count} times, more than the {m} inputs allow",
                    fmt_root(*p)
                )));
            }
        }
    }
    controllable(a, b)?;
    let distinct = poles
        .iter()
        .enumerate()
        .all(|(i, p)| poles[..i].iter().all(|q| q != p));
    let mut best: Option<Candidate> = None;
    if m == 1 {
        let k = ackermann(a, b, &poles)?;
        let (got, err) = matched(&closed_loop(a, b, &k)?, &poles);
        best = Some((k, "ackermann", 0, 0.0, got, err));
    }
    if best.as_ref().is_none_or(|b| b.5 > 1e-9 && distinct) {
        let (k, sweeps, rcond) = knv0(a, b, &poles)?;
        let (got, err) = matched(&closed_loop(a, b, &k)?, &poles);
        if best.as_ref().is_none_or(|b| err < b.5) {
            best = Some((k, "knv0", sweeps, rcond, got, err));
        }
    }
    let (k, method, sweeps, rcond, got, err) = best.expect("one method ran");
    let tol = if distinct { 1e-6 } else { 1e-3 };
    if err.is_nan() || err > tol {
        return Err(PlaceError::Inaccurate { error: err });
    }
    Ok(Placement {
        gain: rows(&k),
        method,
        sweeps,
        requested: poles.iter().map(|p| Root::from(*p)).collect(),
        closed_loop_poles: got.into_iter().map(Root::from).collect(),
        pole_error: err,
        eigenvector_rcond: rcond,
    })
}

/// Single-input output feedback u = −k · (x_i for i in `measured`) placing `poles`
/// (module docs).
pub fn place_output(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    measured: &[usize],
    poles: &[C64],
) -> Result<OutputPlacement, PlaceError> {
    check_shapes(a, b)?;
    let n = a.nrows();
    if b.ncols() != 1 {
        return Err(PlaceError::Shape(
            "output-feedback placement is for one input (give --inputs NAME)".into(),
        ));
    }
    if measured.is_empty() || measured.iter().any(|&i| i >= n) {
        return Err(PlaceError::Shape("no (valid) measured state".into()));
    }
    if poles.is_empty() || poles.len() > n {
        return Err(PlaceError::Poles(format!(
            "{} poles requested of a {n}-state model",
            poles.len()
        )));
    }
    let poles = pair_poles(poles)?;
    let p = measured.len();
    let ac = a.map(|v| C64::new(v, 0.0));
    let bc = b.column(0).map(|v| C64::new(v, 0.0));
    let mut eq: Vec<(Vec<f64>, f64)> = Vec::new();
    let mut j = 0;
    while j < poles.len() {
        let lambda = poles[j];
        let mut m = -ac.clone();
        for i in 0..n {
            m[(i, i)] += lambda;
        }
        let lu = m.lu();
        let g = lu
            .solve(&bc)
            .filter(|g| g.iter().all(|v| v.re.is_finite() && v.im.is_finite()))
            .ok_or_else(|| {
                PlaceError::Output(format!(
                    "the requested pole {} is an open-loop eigenvalue: output feedback cannot \
                     be designed to it by this method",
                    fmt_root(lambda)
                ))
            })?;
        let gi: Vec<C64> = measured.iter().map(|&i| g[i]).collect();
        eq.push((gi.iter().map(|c| c.re).collect(), -1.0));
        if lambda.im != 0.0 {
            eq.push((gi.iter().map(|c| c.im).collect(), 0.0));
            j += 2;
        } else {
            j += 1;
        }
    }
    let e = DMatrix::from_fn(eq.len(), p, |r, c| eq[r].0[c]);
    let f = DVector::from_fn(eq.len(), |r, _| eq[r].1);
    let svd = e.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let rank = svd
        .singular_values
        .iter()
        .filter(|s| **s > 1e-12 * smax)
        .count();
    let k = svd
        .solve(&f, 1e-12 * smax)
        .map_err(|e| PlaceError::Output(e.to_string()))?;
    let residual = (&e * &k - &f).norm();
    let solution = if eq.len() > p {
        "least squares"
    } else if eq.len() < p || rank < eq.len() {
        "minimum norm"
    } else {
        "exact"
    };
    let c = DMatrix::from_fn(1, n, |_, s| {
        measured
            .iter()
            .position(|&i| i == s)
            .map_or(0.0, |idx| k[idx])
    });
    let all = closed_loop(a, b, &c)?;
    let (_, err) = matched(&all, &poles);
    Ok(OutputPlacement {
        gain: k.iter().copied().collect(),
        equations: eq.len(),
        unknowns: p,
        solution,
        residual,
        requested: poles.iter().map(|p| Root::from(*p)).collect(),
        closed_loop_poles: all.into_iter().map(Root::from).collect(),
        pole_error: err,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    #[test]
    fn double_integrator_by_hand() {
        // ẍ = u, poles −1 ± j: s² + 2s + 2, K = [2, 2].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let p = place(&a, &b, &[c(-1.0, 1.0), c(-1.0, -1.0)]).unwrap();
        assert_eq!(p.method, "ackermann");
        assert!((p.gain[0][0] - 2.0).abs() < 1e-14 && (p.gain[0][1] - 2.0).abs() < 1e-14);
        // Repeated poles are fine for one input: (s + 3)², K = [9, 6].
        let p = place(&a, &b, &[c(-3.0, 0.0), c(-3.0, 0.0)]).unwrap();
        assert!((p.gain[0][0] - 9.0).abs() < 1e-12 && (p.gain[0][1] - 6.0).abs() < 1e-12);
    }

    #[test]
    fn two_inputs_reach_the_poles() {
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                -0.02, 8.8, -0.6, -32.2, -0.0003, -1.0, 0.9, 0.0, 0.0, 0.8, -1.1, 0.0, 0.0, 0.0,
                1.0, 0.0,
            ],
        );
        let b = DMatrix::from_row_slice(4, 2, &[0.17, 1.0, -0.002, 0.0, -0.18, 0.0, 0.0, 0.0]);
        let want = [c(-2.0, 2.0), c(-2.0, -2.0), c(-0.5, 0.0), c(-0.1, 0.0)];
        let p = place(&a, &b, &want).unwrap();
        assert_eq!(p.method, "knv0");
        assert!(p.pole_error < 1e-10, "{}", p.pole_error);
        // A double pole with two inputs is allowed; a triple is not.
        let p = place(
            &a,
            &b,
            &[c(-1.0, 0.0), c(-1.0, 0.0), c(-2.0, 0.0), c(-3.0, 0.0)],
        );
        assert!(p.unwrap().pole_error < 1e-8);
        let e = place(
            &a,
            &b,
            &[c(-1.0, 0.0), c(-1.0, 0.0), c(-1.0, 0.0), c(-3.0, 0.0)],
        );
        assert!(matches!(e, Err(PlaceError::Poles(_))));
    }

    #[test]
    fn errors_name_the_problem() {
        // ẋ₁ = x₁ (no input), ẋ₂ = −x₂ + u: the mode at 1 cannot be moved.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let e = place(&a, &b, &[c(-1.0, 0.0), c(-2.0, 0.0)]).unwrap_err();
        assert!(e.to_string().contains("λ = 1.0000"), "{e}");
        assert_eq!(e.kind(), ErrorKind::Analysis);
        let e = place(&a, &b, &[c(-1.0, 1.0), c(-2.0, 0.0)]).unwrap_err();
        assert!(e.to_string().contains("conjugate"), "{e}");
        assert_eq!(e.kind(), ErrorKind::Input);
        let e = place(&a, &b, &[c(-1.0, 0.0)]).unwrap_err();
        assert!(e.to_string().contains("places all 2"), "{e}");
    }

    #[test]
    fn output_feedback_is_exact_with_as_many_gains_as_equations() {
        // Full-state output feedback on two states of a 2-state model is state feedback.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let o = place_output(&a, &b, &[0, 1], &[c(-1.0, 1.0), c(-1.0, -1.0)]).unwrap();
        assert_eq!(o.solution, "exact");
        assert!((o.gain[0] - 2.0).abs() < 1e-12 && (o.gain[1] - 2.0).abs() < 1e-12);
        assert!(o.pole_error < 1e-12);
        // One gain (on x₁ only) cannot damp the double integrator: least squares.
        let o = place_output(&a, &b, &[0], &[c(-1.0, 1.0), c(-1.0, -1.0)]).unwrap();
        assert_eq!(o.solution, "least squares");
        assert!(o.residual > 0.1);
    }
}
