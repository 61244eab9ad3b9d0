//! Small dense non-symmetric eigen-solver: eigenvalues and right eigenvectors of a real
//! n × n matrix (n ≤ a few dozen), written for the modal analysis of Durham ch. 9.
//!
//! nalgebra 0.35 has no eigenvectors for non-symmetric matrices and its Schur iteration has
//! no iteration cap by default, so this module implements the classic EISPACK route
//! (Wilkinson & Reinsch, *Handbook for Automatic Computation* vol. II, via the public-domain
//! JAMA port): diagonal balancing by powers of two (`balanc`), Householder reduction to
//! upper Hessenberg form (`orthes`), and the Francis double-shift QR iteration with
//! back-substitution of the eigenvectors from the real Schur form (`hqr2`).
//! Every loop is bounded: a matrix that does not converge returns
//! [`EigenError::NoConvergence`] instead of hanging, and non-finite input is rejected.
//!
//! Eigenvalues are returned grouped by mode — a real root, or a complex-conjugate pair with
//! the root of positive imaginary part first (Durham §9.3, the Argand-diagram convention) —
//! and modes are ordered by decreasing magnitude |λ| (ties: more negative real part first),
//! which reproduces the ordering of Durham's Tables 10.1–10.4. Eigenvectors are normalized
//! so that their largest entry is exactly 1 + 0j.

mod balance;
pub mod cluster;
mod eispack;
mod large;

use balance::Balanced;
use nalgebra::{Complex, DMatrix};
use thiserror::Error;

pub use cluster::{Cluster, ClusterParams, clusters};

/// Why an eigen-decomposition could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EigenError {
    /// The matrix has no rows.
    #[error("the matrix is empty")]
    Empty,
    /// The matrix is not square.
    #[error("the matrix is not square ({rows} × {cols})")]
    NotSquare {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },
    /// An entry is NaN or infinite.
    #[error("entry ({row}, {col}) of the matrix is not finite")]
    NonFinite {
        /// Row of the first offending entry (0-based).
        row: usize,
        /// Column of the first offending entry (0-based).
        col: usize,
    },
    /// An eigenvalue or eigenvector overflowed (entries near the largest float).
    #[error("eigenvalue {index} of the matrix overflows (entries too close to the largest float)")]
    Overflow {
        /// Index of the first root whose value or vector is not finite.
        index: usize,
    },
    /// A list of eigenvalues does not have one value per row of the matrix.
    #[error("{values} eigenvalues given for a matrix of order {order}")]
    CountMismatch {
        /// Number of values given.
        values: usize,
        /// Order of the matrix.
        order: usize,
    },
    /// The QR iteration did not converge within the iteration cap.
    #[error("the QR iteration did not converge after {iterations} iterations")]
    NoConvergence {
        /// Iterations spent on the eigenvalue that did not converge.
        iterations: usize,
    },
}

/// Iterations allowed per eigenvalue before giving up (LAPACK allows 30 per eigenvalue
/// with exceptional shifts every 10; this allows more, with the same exceptional shifts).
pub const MAX_ITERATIONS_PER_ROOT: usize = 60;

/// Eigenvalues and right eigenvectors of a real square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen {
    /// Eigenvalues λ_i, grouped by mode and ordered as described in the module docs.
    pub values: Vec<Complex<f64>>,
    /// Right eigenvectors v_i as columns (A v_i = λ_i v_i), each with its largest entry
    /// equal to 1 + 0j. Column i belongs to `values[i]`; conjugate roots have conjugate
    /// vectors.
    pub vectors: DMatrix<Complex<f64>>,
}

impl Eigen {
    /// Number of eigenvalues.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether there are no eigenvalues (never true for a successful decomposition).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Largest residual ‖A v_i − λ_i v_i‖_∞ / (‖A‖_∞ ‖v_i‖_∞) over all pairs, a check on the
    /// decomposition (≈ 1e-15 for a healthy one).
    pub fn residual(&self, a: &DMatrix<f64>) -> f64 {
        let n = self.values.len();
        let norm_a = inf_norm(a).max(f64::MIN_POSITIVE);
        let mut worst: f64 = 0.0;
        for (k, lambda) in self.values.iter().enumerate() {
            let mut vmax: f64 = 0.0;
            let mut rmax: f64 = 0.0;
            for i in 0..n {
                let mut acc = Complex::new(0.0, 0.0);
                for j in 0..n {
                    acc += self.vectors[(j, k)] * a[(i, j)];
                }
                acc -= self.vectors[(i, k)] * lambda;
                rmax = rmax.max(acc.norm());
                vmax = vmax.max(self.vectors[(i, k)].norm());
            }
            if vmax > 0.0 {
                worst = worst.max(rmax / (norm_a * vmax));
            }
        }
        worst
    }
}

fn inf_norm(a: &DMatrix<f64>) -> f64 {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn validate(a: &DMatrix<f64>) -> Result<usize, EigenError> {
    let (rows, cols) = a.shape();
    if rows == 0 {
        return Err(EigenError::Empty);
    }
    if rows != cols {
        return Err(EigenError::NotSquare { rows, cols });
    }
    for col in 0..cols {
        for row in 0..rows {
            if !a[(row, col)].is_finite() {
                return Err(EigenError::NonFinite { row, col });
            }
        }
    }
    Ok(rows)
}

/// Which implementation [`eigen_with`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Path {
    /// The EISPACK path below [`Params::crossover_values`] / [`Params::crossover_vectors`],
    /// the blocked multishift path from there on.
    #[default]
    Auto,
    /// Always the EISPACK path (unblocked Hessenberg, Francis double-shift QR).
    Small,
    /// Always the blocked Hessenberg reduction and multishift QR with aggressive early
    /// deflation (faer).
    Large,
}

/// Tuning of the eigen-solver. The defaults are what [`eigen`] and [`eigenvalues`] use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Which implementation to use.
    pub path: Path,
    /// Order of the balanced active block from which eigenvalues-only problems use the
    /// large-n path (measured crossover, docs/performance.md).
    pub crossover_values: usize,
    /// Order from which problems with eigenvectors use the large-n path.
    pub crossover_vectors: usize,
    /// Permutation balancing (isolation of eigenvalues); off only to study its effect.
    pub permute: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            path: Path::Auto,
            crossover_values: CROSSOVER_VALUES,
            crossover_vectors: CROSSOVER_VECTORS,
            permute: true,
        }
    }
}

/// Measured crossover (block order) for eigenvalues only: the two paths tie at 128–160 on
/// random matrices, the blocked one is 1.55× faster at 256 (docs/performance.md).
pub const CROSSOVER_VALUES: usize = 160;
/// Measured crossover (matrix order) for eigenvalues with eigenvectors: the EISPACK path is
/// 1.4× faster at 32, the blocked one 1.7× faster at 48 and 4.6× at 96 (docs/performance.md).
pub const CROSSOVER_VECTORS: usize = 40;

/// Eigenvalues (`d + j e`, conjugate pairs adjacent with the same `d`) and, when asked for,
/// the real eigenvector matrix of the balanced matrix, row-major, in JAMA's block
/// convention: for a pair at (i, i + 1), V[:, i] + j V[:, i + 1] belongs to d[i] + j e[i].
pub(crate) struct Raw {
    pub d: Vec<f64>,
    pub e: Vec<f64>,
    pub v: Option<Vec<f64>>,
}

/// Entries larger than this (or, if nonzero, all smaller than its reciprocal) make the
/// solver work on A scaled by a power of two, as LAPACK's `dgeev` does near overflow.
const SCALE_LIMIT: f64 = 1.0e100;

/// A power of two σ = 2^k (held as two factors, so that |k| up to about 2100 is exact)
/// such that σ·A has max-norm near 1 when A is near overflow or underflow (exact
/// rescaling: eigenvalues scale by σ, eigenvectors do not change), as LAPACK's `dgeev`.
#[derive(Clone, Copy)]
struct Pow2 {
    lo: f64,
    hi: f64,
}

impl Pow2 {
    fn of_max(big: f64) -> Pow2 {
        if big == 0.0 || (1.0 / SCALE_LIMIT..=SCALE_LIMIT).contains(&big) {
            return Pow2 { lo: 1.0, hi: 1.0 };
        }
        let k = -(big.log2().round() as i32);
        Pow2 {
            lo: 2.0_f64.powi(k / 2),
            hi: 2.0_f64.powi(k - k / 2),
        }
    }
    fn apply(self, x: f64) -> f64 {
        x * self.lo * self.hi
    }
    fn undo(self, x: f64) -> f64 {
        x / self.lo / self.hi
    }
    fn undo_c(self, z: Complex<f64>) -> Complex<f64> {
        Complex::new(self.undo(z.re), self.undo(z.im))
    }
}

fn prescale(a: &DMatrix<f64>) -> Pow2 {
    Pow2::of_max(a.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
}

fn balanced(a: &DMatrix<f64>, n: usize, sigma: Pow2, permute: bool) -> Balanced {
    let mut rows = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            rows[i * n + j] = sigma.apply(a[(i, j)]);
        }
    }
    Balanced::new(rows, n, permute)
}

fn solve(bal: &Balanced, vectors: bool, params: &Params) -> Result<Raw, EigenError> {
    let block = bal.ihi + 1 - bal.ilo;
    let large = match params.path {
        Path::Small => false,
        Path::Large => true,
        Path::Auto => {
            block
                >= if vectors {
                    params.crossover_vectors
                } else {
                    params.crossover_values
                }
        }
    };
    if large && block > 1 {
        // The blocked path reports no non-convergence itself: its result is checked
        // (large::solve), and the EISPACK path, which does, is the fallback.
        if let Some(raw) = large::solve(bal, vectors) {
            return Ok(raw);
        }
    }
    eispack::solve(bal, vectors)
}

/// Eigenvalues and eigenvectors of a real square matrix (balance, Hessenberg, QR,
/// back-substitution; see the module docs).
pub fn eigen(a: &DMatrix<f64>) -> Result<Eigen, EigenError> {
    eigen_with(a, &Params::default())
}

/// [`eigen`] with explicit [`Params`] (path and crossovers).
pub fn eigen_with(a: &DMatrix<f64>, params: &Params) -> Result<Eigen, EigenError> {
    let n = validate(a)?;
    let sigma = prescale(a);
    let bal = balanced(a, n, sigma, params.permute);
    let raw = solve(&bal, true, params)?;
    assemble(&bal, raw, sigma)
}

/// Eigenvalues only (same ordering as [`eigen`]), skipping the eigenvector work.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, EigenError> {
    eigenvalues_with(a, &Params::default())
}

/// [`eigenvalues`] with explicit [`Params`] (path and crossovers).
pub fn eigenvalues_with(
    a: &DMatrix<f64>,
    params: &Params,
) -> Result<Vec<Complex<f64>>, EigenError> {
    let n = validate(a)?;
    let sigma = prescale(a);
    let bal = balanced(a, n, sigma, params.permute);
    let raw = solve(&bal, false, params)?;
    let order = mode_order(&raw.d, &raw.e);
    let mut values = Vec::with_capacity(n);
    for (i, pair) in order {
        if pair {
            values.push(sigma.undo_c(Complex::new(raw.d[i], raw.e[i].abs())));
            values.push(sigma.undo_c(Complex::new(raw.d[i], -raw.e[i].abs())));
        } else {
            values.push(Complex::new(sigma.undo(raw.d[i]), 0.0));
        }
    }
    check_finite(&values)?;
    Ok(values)
}

/// Eigenvalues of an upper Hessenberg matrix (row-major m × m; entries below the
/// subdiagonal are taken as zero), ordered as [`eigenvalues`]: balanced by scaling only
/// (a permutation would destroy the form) and iterated on without a new reduction on the
/// EISPACK path; above [`CROSSOVER_VALUES`] the large-n path (which reduces again).
pub(crate) fn hessenberg_eigenvalues(
    h: Vec<f64>,
    m: usize,
) -> Result<Vec<Complex<f64>>, EigenError> {
    hessenberg_values(h, m, true)
}

/// [`hessenberg_eigenvalues`] without the balancing, for a matrix balanced before its
/// reduction (see [`balancing_scale`]); the power-of-two prescaling is kept.
pub(crate) fn hessenberg_eigenvalues_unbalanced(
    h: Vec<f64>,
    m: usize,
) -> Result<Vec<Complex<f64>>, EigenError> {
    hessenberg_values(h, m, false)
}

/// The diagonal D (powers of two, no permutation) of the balancing D⁻¹ A D of a finite
/// square matrix, as [`eigenvalues`] applies it.
pub(crate) fn balancing_scale(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    if n == 0 || a.ncols() != n || a.iter().any(|x| !x.is_finite()) {
        return vec![1.0; n];
    }
    let row: Vec<f64> = (0..n * n).map(|k| a[(k / n, k % n)]).collect();
    Balanced::new(row, n, false).scale
}

fn hessenberg_values(
    h: Vec<f64>,
    m: usize,
    balance: bool,
) -> Result<Vec<Complex<f64>>, EigenError> {
    if m == 0 {
        return Err(EigenError::Empty);
    }
    if let Some(k) = h.iter().position(|x| !x.is_finite()) {
        return Err(EigenError::NonFinite {
            row: k / m,
            col: k % m,
        });
    }
    let sigma = Pow2::of_max(h.iter().fold(0.0_f64, |acc, x| acc.max(x.abs())));
    let h: Vec<f64> = h.into_iter().map(|x| sigma.apply(x)).collect();
    let bal = if balance {
        Balanced::new(h, m, false)
    } else {
        Balanced {
            n: m,
            a: h,
            ilo: 0,
            ihi: m - 1,
            perm: (0..m).collect(),
            scale: vec![1.0; m],
        }
    };
    let raw = match (m >= CROSSOVER_VALUES)
        .then(|| large::solve(&bal, false))
        .flatten()
    {
        Some(raw) => raw,
        None => eispack::solve_from(&bal, false, true)?,
    };
    let order = mode_order(&raw.d, &raw.e);
    let mut values = Vec::with_capacity(m);
    for (i, pair) in order {
        if pair {
            values.push(sigma.undo_c(Complex::new(raw.d[i], raw.e[i].abs())));
            values.push(sigma.undo_c(Complex::new(raw.d[i], -raw.e[i].abs())));
        } else {
            values.push(Complex::new(sigma.undo(raw.d[i]), 0.0));
        }
    }
    check_finite(&values)?;
    Ok(values)
}

fn check_finite(values: &[Complex<f64>]) -> Result<(), EigenError> {
    match values
        .iter()
        .position(|c| !c.re.is_finite() || !c.im.is_finite())
    {
        Some(index) => Err(EigenError::Overflow { index }),
        None => Ok(()),
    }
}

/// Undo the balancing and order the modes (module docs).
fn assemble(bal: &Balanced, raw: Raw, sigma: Pow2) -> Result<Eigen, EigenError> {
    let n = bal.n;
    let v = raw.v.unwrap_or_else(|| vec![0.0; n * n]);
    let order = mode_order(&raw.d, &raw.e);
    let mut values = Vec::with_capacity(n);
    let mut vectors = DMatrix::from_element(n, n, Complex::new(0.0, 0.0));
    let mut col = 0;
    for (i, pair) in order {
        if pair {
            // V[:, i] + j V[:, i+1] belongs to d[i] + j e[i] (JAMA's block convention
            // A [x y] = [x y] [[d, e], [−e, d]]); the root with Im > 0 comes first.
            let sign = raw.e[i].signum();
            let lambda = sigma.undo_c(Complex::new(raw.d[i], raw.e[i].abs()));
            {
                let column = &mut vectors.as_mut_slice()[col * n..(col + 1) * n];
                for k in 0..n {
                    column[bal.perm[k]] = Complex::new(
                        bal.scale[k] * v[k * n + i],
                        sign * bal.scale[k] * v[k * n + i + 1],
                    );
                }
                normalize(column);
            }
            for k in 0..n {
                vectors[(k, col + 1)] = vectors[(k, col)].conj();
            }
            values.push(lambda);
            values.push(lambda.conj());
            col += 2;
        } else {
            let column = &mut vectors.as_mut_slice()[col * n..(col + 1) * n];
            for k in 0..n {
                column[bal.perm[k]] = Complex::new(bal.scale[k] * v[k * n + i], 0.0);
            }
            normalize(column);
            values.push(Complex::new(sigma.undo(raw.d[i]), 0.0));
            col += 1;
        }
    }
    check_finite(&values)?;
    if let Some((k, _)) = vectors
        .iter()
        .enumerate()
        .find(|(_, c)| !c.re.is_finite() || !c.im.is_finite())
    {
        return Err(EigenError::Overflow { index: k / n });
    }
    Ok(Eigen { values, vectors })
}

/// Modes as (index of first root, is complex pair), sorted by decreasing |λ|, then by real
/// part (most negative first), then by index.
fn mode_order(d: &[f64], e: &[f64]) -> Vec<(usize, bool)> {
    let n = d.len();
    let mut modes = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if e[i] != 0.0 && i + 1 < n {
            modes.push((i, true));
            i += 2;
        } else {
            modes.push((i, false));
            i += 1;
        }
    }
    modes.sort_by(|&(i, _), &(j, _)| {
        let mi = d[i].hypot(e[i]);
        let mj = d[j].hypot(e[j]);
        mj.total_cmp(&mi)
            .then(d[i].total_cmp(&d[j]))
            .then(i.cmp(&j))
    });
    modes
}

/// Scale a vector so that its entry of largest magnitude is exactly 1 + 0j (the first such
/// entry on ties). A zero vector is left unchanged.
pub fn normalize(v: &mut [Complex<f64>]) {
    let mut best = 0;
    let mut best_mag = 0.0;
    for (k, c) in v.iter().enumerate() {
        // Squared magnitudes (no hypot in this hot loop).
        let m = c.norm_sqr();
        // Prefer the earlier entry unless a later one is clearly larger, so that ties from
        // rounding do not flip the reference entry.
        if m > best_mag * (1.0 + 2e-12) {
            best = k;
            best_mag = m;
        }
    }
    if best_mag == 0.0 || !best_mag.is_finite() {
        return;
    }
    let pivot = v[best];
    for c in v.iter_mut() {
        *c /= pivot;
    }
    v[best] = Complex::new(1.0, 0.0);
}

/// Inverse of a complex square matrix by Gaussian elimination with partial pivoting, with
/// the reciprocal 1-norm condition number 1/(‖M‖₁ ‖M⁻¹‖₁). Returns `None` when a pivot is
/// exactly zero or the result is not finite (a singular modal matrix: defective A).
pub fn complex_inverse(m: &DMatrix<Complex<f64>>) -> Option<(DMatrix<Complex<f64>>, f64)> {
    let n = m.nrows();
    if n == 0 || m.ncols() != n {
        return None;
    }
    let mut a: Vec<Complex<f64>> = vec![Complex::new(0.0, 0.0); n * n];
    let mut inv: Vec<Complex<f64>> = vec![Complex::new(0.0, 0.0); n * n];
    for i in 0..n {
        for j in 0..n {
            a[i * n + j] = m[(i, j)];
        }
        inv[i * n + i] = Complex::new(1.0, 0.0);
    }
    // Gauss–Jordan on [M | I] by rows (row-major slices, no bounds checks in the inner
    // loops): columns < col of `a` are already eliminated and are not touched again.
    let zero = Complex::new(0.0, 0.0);
    let mut prow = vec![zero; n];
    let mut pinv = vec![zero; n];
    for col in 0..n {
        let mut piv = col;
        let mut best = a[col * n + col].norm_sqr();
        for r in col + 1..n {
            let mag = a[r * n + col].norm_sqr();
            if mag > best {
                best = mag;
                piv = r;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        if piv != col {
            for j in 0..n {
                a.swap(col * n + j, piv * n + j);
                inv.swap(col * n + j, piv * n + j);
            }
        }
        let p = Complex::new(1.0, 0.0) / a[col * n + col];
        for (dst, src) in prow[col..].iter_mut().zip(&a[col * n + col..(col + 1) * n]) {
            *dst = *src * p;
        }
        for (dst, src) in pinv.iter_mut().zip(&inv[col * n..(col + 1) * n]) {
            *dst = *src * p;
        }
        a[col * n + col..(col + 1) * n].copy_from_slice(&prow[col..]);
        inv[col * n..(col + 1) * n].copy_from_slice(&pinv);
        for r in 0..n {
            if r == col {
                continue;
            }
            let f = a[r * n + col];
            if f.re == 0.0 && f.im == 0.0 {
                continue;
            }
            for (x, y) in a[r * n + col..(r + 1) * n].iter_mut().zip(&prow[col..]) {
                *x -= f * y;
            }
            for (x, y) in inv[r * n..(r + 1) * n].iter_mut().zip(&pinv) {
                *x -= f * y;
            }
        }
    }
    let result = DMatrix::from_fn(n, n, |i, j| inv[i * n + j]);
    let norm1 = |x: &DMatrix<Complex<f64>>| {
        (0..n)
            .map(|j| (0..n).map(|i| x[(i, j)].norm_sqr().sqrt()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let (nm, ni) = (norm1(m), norm1(&result));
    if !ni.is_finite() || !nm.is_finite() {
        return None;
    }
    let rcond = if nm == 0.0 || ni == 0.0 {
        0.0
    } else {
        1.0 / (nm * ni)
    };
    Some((result, rcond))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(a: &DMatrix<f64>) -> Eigen {
        let eig = eigen(a).expect("decomposition");
        assert!(eig.residual(a) < 1e-13, "residual {}", eig.residual(a));
        eig
    }

    #[test]
    fn diagonal_and_triangular() {
        let a = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 0.0, 0.0, -3.0, 4.0, 0.0, 0.0, 0.5]);
        let eig = check(&a);
        let re: Vec<f64> = eig.values.iter().map(|c| c.re).collect();
        assert_eq!(re, vec![-3.0, 2.0, 0.5]);
    }

    #[test]
    fn rotation_has_conjugate_pair_positive_first() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, -2.0, 2.0, 0.0]);
        let eig = check(&a);
        assert!((eig.values[0] - Complex::new(0.0, 2.0)).norm() < 1e-15);
        assert!((eig.values[1] - Complex::new(0.0, -2.0)).norm() < 1e-15);
        assert_eq!(eig.vectors[(0, 1)], eig.vectors[(0, 0)].conj());
    }

    #[test]
    fn zero_and_scalar_matrices() {
        let z = DMatrix::<f64>::zeros(3, 3);
        let eig = check(&z);
        assert!(eig.values.iter().all(|c| c.norm() == 0.0));
        let one = DMatrix::from_element(1, 1, -4.0);
        assert_eq!(check(&one).values, vec![Complex::new(-4.0, 0.0)]);
    }

    #[test]
    fn jordan_block_is_finite() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0]);
        let eig = eigen(&a).unwrap();
        assert!(
            eig.vectors
                .iter()
                .all(|c| c.re.is_finite() && c.im.is_finite())
        );
        assert!(eig.values.iter().all(|c| (c.re - 1.0).abs() < 1e-5));
    }

    #[test]
    fn rejects_bad_input() {
        assert_eq!(
            eigen(&DMatrix::<f64>::zeros(2, 3)),
            Err(EigenError::NotSquare { rows: 2, cols: 3 })
        );
        let mut a = DMatrix::<f64>::zeros(2, 2);
        a[(1, 0)] = f64::NAN;
        assert_eq!(eigen(&a), Err(EigenError::NonFinite { row: 1, col: 0 }));
        assert_eq!(eigen(&DMatrix::<f64>::zeros(0, 0)), Err(EigenError::Empty));
    }

    #[test]
    fn companion_matrix_that_hangs_nalgebra_terminates() {
        // A 10 × 10 companion matrix (nalgebra issue #611 kind): must return, not hang.
        let mut a = DMatrix::<f64>::zeros(10, 10);
        for i in 1..10 {
            a[(i, i - 1)] = 1.0;
        }
        a[(0, 9)] = 1.0;
        let eig = eigen(&a).unwrap();
        // Roots of λ^10 = 1: all of unit magnitude.
        assert!(eig.values.iter().all(|c| (c.norm() - 1.0).abs() < 1e-12));
        assert!(eig.residual(&a) < 1e-13);
    }

    #[test]
    fn inverse_of_modal_matrix() {
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                -0.0152, -2.26, 0.0, -32.2, -3.16e-4, -0.877, 0.998, 0.0, 1.08e-4, -9.47, -1.46,
                0.0, 0.0, 0.0, 1.0, 0.0,
            ],
        );
        let eig = check(&a);
        let (inv, rcond) = complex_inverse(&eig.vectors).unwrap();
        let prod = &inv * &eig.vectors;
        for i in 0..4 {
            for j in 0..4 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((prod[(i, j)] - Complex::new(want, 0.0)).norm() < 1e-12);
            }
        }
        assert!(rcond > 1e-8);
    }
}
