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

use nalgebra::{Complex, DMatrix};
use thiserror::Error;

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

/// Eigenvalues and eigenvectors of a real square matrix (balance, Hessenberg, Francis QR,
/// back-substitution; see the module docs).
pub fn eigen(a: &DMatrix<f64>) -> Result<Eigen, EigenError> {
    let n = validate(a)?;
    let mut work = Work::new(a, n, true);
    work.balance();
    work.orthes();
    work.hqr2()?;
    Ok(work.into_eigen())
}

/// Eigenvalues only (same ordering as [`eigen`]), skipping the eigenvector work.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, EigenError> {
    let n = validate(a)?;
    let mut work = Work::new(a, n, false);
    work.balance();
    work.orthes();
    work.hqr2()?;
    let order = mode_order(&work.d, &work.e);
    let mut values = Vec::with_capacity(n);
    for (i, pair) in order {
        if pair {
            values.push(Complex::new(work.d[i], work.e[i].abs()));
            values.push(Complex::new(work.d[i], -work.e[i].abs()));
        } else {
            values.push(Complex::new(work.d[i], 0.0));
        }
    }
    Ok(values)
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

/// Working storage: H (n × n, row-major), V (accumulated transformations), balancing scale.
struct Work {
    n: usize,
    h: Vec<f64>,
    v: Vec<f64>,
    ort: Vec<f64>,
    d: Vec<f64>,
    e: Vec<f64>,
    scale: Vec<f64>,
    vectors: bool,
}

impl Work {
    fn new(a: &DMatrix<f64>, n: usize, vectors: bool) -> Self {
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                h[i * n + j] = a[(i, j)];
            }
        }
        Work {
            n,
            h,
            v: if vectors {
                vec![0.0; n * n]
            } else {
                Vec::new()
            },
            ort: vec![0.0; n],
            d: vec![0.0; n],
            e: vec![0.0; n],
            scale: vec![1.0; n],
            vectors,
        }
    }

    /// Diagonal similarity by powers of two that makes row and column norms comparable
    /// (EISPACK `balanc` without permutations); exact in floating point.
    fn balance(&mut self) {
        let n = self.n;
        const RADIX: f64 = 2.0;
        const SQRDX: f64 = RADIX * RADIX;
        for _sweep in 0..64 {
            let mut done = true;
            for i in 0..n {
                let mut c = 0.0;
                let mut r = 0.0;
                for j in 0..n {
                    if j != i {
                        c += self.h[j * n + i].abs();
                        r += self.h[i * n + j].abs();
                    }
                }
                if c == 0.0 || r == 0.0 {
                    continue;
                }
                let s = c + r;
                let mut f = 1.0;
                let mut g = r / RADIX;
                let mut guard = 0;
                while c < g && guard < 2000 {
                    f *= RADIX;
                    c *= SQRDX;
                    guard += 1;
                }
                g = r * RADIX;
                while c > g && guard < 4000 {
                    f /= RADIX;
                    c /= SQRDX;
                    guard += 1;
                }
                if (c + r) / f < 0.95 * s {
                    done = false;
                    let gi = 1.0 / f;
                    self.scale[i] *= f;
                    for j in 0..n {
                        self.h[i * n + j] *= gi;
                    }
                    for j in 0..n {
                        self.h[j * n + i] *= f;
                    }
                }
            }
            if done {
                break;
            }
        }
    }

    /// Householder reduction to upper Hessenberg form (EISPACK `orthes`, `ortran`).
    fn orthes(&mut self) {
        let n = self.n;
        let h = &mut self.h;
        let ort = &mut self.ort;
        let high = n - 1;
        for m in 1..high {
            let mut scale = 0.0;
            for i in m..=high {
                scale += h[i * n + m - 1].abs();
            }
            if scale != 0.0 {
                let mut hh = 0.0;
                for i in (m..=high).rev() {
                    ort[i] = h[i * n + m - 1] / scale;
                    hh += ort[i] * ort[i];
                }
                let mut g = hh.sqrt();
                if ort[m] > 0.0 {
                    g = -g;
                }
                hh -= ort[m] * g;
                ort[m] -= g;
                for j in m..n {
                    let mut f = 0.0;
                    for i in (m..=high).rev() {
                        f += ort[i] * h[i * n + j];
                    }
                    f /= hh;
                    for i in m..=high {
                        h[i * n + j] -= f * ort[i];
                    }
                }
                for i in 0..=high {
                    let mut f = 0.0;
                    for j in (m..=high).rev() {
                        f += ort[j] * h[i * n + j];
                    }
                    f /= hh;
                    for j in m..=high {
                        h[i * n + j] -= f * ort[j];
                    }
                }
                ort[m] *= scale;
                h[m * n + m - 1] = scale * g;
            }
        }
        if !self.vectors {
            return;
        }
        let v = &mut self.v;
        for i in 0..n {
            for j in 0..n {
                v[i * n + j] = if i == j { 1.0 } else { 0.0 };
            }
        }
        for m in (1..high).rev() {
            if h[m * n + m - 1] != 0.0 {
                for i in m + 1..=high {
                    ort[i] = h[i * n + m - 1];
                }
                for j in m..=high {
                    let mut g = 0.0;
                    for i in m..=high {
                        g += ort[i] * v[i * n + j];
                    }
                    // Double division avoids possible underflow.
                    g = (g / ort[m]) / h[m * n + m - 1];
                    for i in m..=high {
                        v[i * n + j] += g * ort[i];
                    }
                }
            }
        }
    }

    /// Francis double-shift QR on the Hessenberg matrix, then back-substitution of the
    /// eigenvectors of the quasi-triangular Schur form (EISPACK `hqr2`).
    #[allow(clippy::many_single_char_names)]
    fn hqr2(&mut self) -> Result<(), EigenError> {
        let nn = self.n;
        let nsz = self.n;
        let want_v = self.vectors;
        let h = &mut self.h;
        let v = &mut self.v;
        let d = &mut self.d;
        let e = &mut self.e;
        let idx = |i: usize, j: usize| i * nsz + j;
        let low: isize = 0;
        let eps = f64::EPSILON;
        let mut exshift = 0.0;
        let (mut p, mut q, mut r, mut s, mut z) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut t: f64;
        let mut w: f64;
        let mut x: f64;
        let mut y: f64;

        // Matrix norm (of the Hessenberg part).
        let mut norm = 0.0;
        for i in 0..nn {
            for j in i.saturating_sub(1)..nn {
                norm += h[idx(i, j)].abs();
            }
        }

        // Outer loop over eigenvalue index.
        let mut n: isize = nn as isize - 1;
        let mut iter = 0usize;
        while n >= low {
            // Look for a single small sub-diagonal element.
            let mut l = n;
            while l > low {
                let lu = l as usize;
                s = h[idx(lu - 1, lu - 1)].abs() + h[idx(lu, lu)].abs();
                if s == 0.0 {
                    s = norm;
                }
                let sub = h[idx(lu, lu - 1)].abs();
                if sub < eps * s || sub == 0.0 {
                    break;
                }
                l -= 1;
            }
            let nu = n as usize;
            if l == n {
                // One root found.
                h[idx(nu, nu)] += exshift;
                d[nu] = h[idx(nu, nu)];
                e[nu] = 0.0;
                n -= 1;
                iter = 0;
            } else if l == n - 1 {
                // Two roots found.
                w = h[idx(nu, nu - 1)] * h[idx(nu - 1, nu)];
                p = (h[idx(nu - 1, nu - 1)] - h[idx(nu, nu)]) / 2.0;
                q = p * p + w;
                z = q.abs().sqrt();
                h[idx(nu, nu)] += exshift;
                h[idx(nu - 1, nu - 1)] += exshift;
                x = h[idx(nu, nu)];
                if q >= 0.0 {
                    // Real pair.
                    z = if p >= 0.0 { p + z } else { p - z };
                    d[nu - 1] = x + z;
                    d[nu] = d[nu - 1];
                    if z != 0.0 {
                        d[nu] = x - w / z;
                    }
                    e[nu - 1] = 0.0;
                    e[nu] = 0.0;
                    x = h[idx(nu, nu - 1)];
                    s = x.abs() + z.abs();
                    p = x / s;
                    q = z / s;
                    r = (p * p + q * q).sqrt();
                    p /= r;
                    q /= r;
                    if want_v {
                        for j in nu - 1..nn {
                            z = h[idx(nu - 1, j)];
                            h[idx(nu - 1, j)] = q * z + p * h[idx(nu, j)];
                            h[idx(nu, j)] = q * h[idx(nu, j)] - p * z;
                        }
                        for i in 0..=nu {
                            z = h[idx(i, nu - 1)];
                            h[idx(i, nu - 1)] = q * z + p * h[idx(i, nu)];
                            h[idx(i, nu)] = q * h[idx(i, nu)] - p * z;
                        }
                        for i in 0..nn {
                            z = v[idx(i, nu - 1)];
                            v[idx(i, nu - 1)] = q * z + p * v[idx(i, nu)];
                            v[idx(i, nu)] = q * v[idx(i, nu)] - p * z;
                        }
                    }
                } else {
                    // Complex pair.
                    d[nu - 1] = x + p;
                    d[nu] = x + p;
                    e[nu - 1] = z;
                    e[nu] = -z;
                }
                n -= 2;
                iter = 0;
            } else {
                // No convergence yet.
                x = h[idx(nu, nu)];
                y = 0.0;
                w = 0.0;
                if l < n {
                    y = h[idx(nu - 1, nu - 1)];
                    w = h[idx(nu, nu - 1)] * h[idx(nu - 1, nu)];
                }
                if iter >= MAX_ITERATIONS_PER_ROOT {
                    return Err(EigenError::NoConvergence { iterations: iter });
                }
                // Wilkinson's ad hoc exceptional shift.
                if iter == 10 || iter == 40 {
                    exshift += x;
                    for i in 0..=nu {
                        h[idx(i, i)] -= x;
                    }
                    s = h[idx(nu, nu - 1)].abs() + h[idx(nu - 1, nu - 2)].abs();
                    x = 0.75 * s;
                    y = x;
                    w = -0.4375 * s * s;
                }
                // MATLAB's ad hoc exceptional shift.
                if iter == 30 || iter == 50 {
                    s = (y - x) / 2.0;
                    s = s * s + w;
                    if s > 0.0 {
                        s = s.sqrt();
                        if y < x {
                            s = -s;
                        }
                        s = x - w / ((y - x) / 2.0 + s);
                        for i in 0..=nu {
                            h[idx(i, i)] -= s;
                        }
                        exshift += s;
                        x = 0.964;
                        y = x;
                        w = x;
                    }
                }
                iter += 1;

                // Look for two consecutive small sub-diagonal elements.
                let mut m = n - 2;
                while m >= l {
                    let mu = m as usize;
                    z = h[idx(mu, mu)];
                    r = x - z;
                    s = y - z;
                    p = (r * s - w) / h[idx(mu + 1, mu)] + h[idx(mu, mu + 1)];
                    q = h[idx(mu + 1, mu + 1)] - z - r - s;
                    r = h[idx(mu + 2, mu + 1)];
                    s = p.abs() + q.abs() + r.abs();
                    p /= s;
                    q /= s;
                    r /= s;
                    if m == l {
                        break;
                    }
                    if h[idx(mu, mu - 1)].abs() * (q.abs() + r.abs())
                        < eps
                            * (p.abs()
                                * (h[idx(mu - 1, mu - 1)].abs()
                                    + z.abs()
                                    + h[idx(mu + 1, mu + 1)].abs()))
                    {
                        break;
                    }
                    m -= 1;
                }
                let mu = m as usize;
                for i in mu + 2..=nu {
                    h[idx(i, i - 2)] = 0.0;
                    if i > mu + 2 {
                        h[idx(i, i - 3)] = 0.0;
                    }
                }

                // Double QR step involving rows l:n and columns m:n.
                let lu = l as usize;
                let mut k = mu;
                while k < nu {
                    let notlast = k != nu - 1;
                    if k != mu {
                        p = h[idx(k, k - 1)];
                        q = h[idx(k + 1, k - 1)];
                        r = if notlast { h[idx(k + 2, k - 1)] } else { 0.0 };
                        x = p.abs() + q.abs() + r.abs();
                        if x == 0.0 {
                            k += 1;
                            continue;
                        }
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                    s = (p * p + q * q + r * r).sqrt();
                    if p < 0.0 {
                        s = -s;
                    }
                    if s != 0.0 {
                        if k != mu {
                            h[idx(k, k - 1)] = -s * x;
                        } else if lu != mu {
                            h[idx(k, k - 1)] = -h[idx(k, k - 1)];
                        }
                        p += s;
                        x = p / s;
                        y = q / s;
                        z = r / s;
                        q /= p;
                        r /= p;
                        // Row modification.
                        let jstart = k;
                        let jend = if want_v { nn } else { nu + 1 };
                        for j in jstart..jend {
                            p = h[idx(k, j)] + q * h[idx(k + 1, j)];
                            if notlast {
                                p += r * h[idx(k + 2, j)];
                                h[idx(k + 2, j)] -= p * z;
                            }
                            h[idx(k, j)] -= p * x;
                            h[idx(k + 1, j)] -= p * y;
                        }
                        // Column modification.
                        let istart = if want_v { 0 } else { lu };
                        for i in istart..=nu.min(k + 3) {
                            p = x * h[idx(i, k)] + y * h[idx(i, k + 1)];
                            if notlast {
                                p += z * h[idx(i, k + 2)];
                                h[idx(i, k + 2)] -= p * r;
                            }
                            h[idx(i, k)] -= p;
                            h[idx(i, k + 1)] -= p * q;
                        }
                        // Accumulate transformations.
                        if want_v {
                            for i in 0..nn {
                                p = x * v[idx(i, k)] + y * v[idx(i, k + 1)];
                                if notlast {
                                    p += z * v[idx(i, k + 2)];
                                    v[idx(i, k + 2)] -= p * r;
                                }
                                v[idx(i, k)] -= p;
                                v[idx(i, k + 1)] -= p * q;
                            }
                        }
                    }
                    k += 1;
                }
            }
        }

        if !want_v {
            return Ok(());
        }

        // Back-substitute to find the vectors of the upper (quasi-)triangular form.
        if norm == 0.0 {
            // A = 0: every vector of the identity is an eigenvector; V is already I.
            return Ok(());
        }
        let small = eps * norm;
        for nu in (0..nn).rev() {
            p = d[nu];
            q = e[nu];
            if q == 0.0 {
                // Real vector.
                let mut l = nu;
                h[idx(nu, nu)] = 1.0;
                for i in (0..nu).rev() {
                    w = h[idx(i, i)] - p;
                    r = 0.0;
                    for j in l..=nu {
                        r += h[idx(i, j)] * h[idx(j, nu)];
                    }
                    if e[i] < 0.0 {
                        z = w;
                        s = r;
                    } else {
                        l = i;
                        if e[i] == 0.0 {
                            h[idx(i, nu)] = if w != 0.0 { -r / w } else { -r / small };
                        } else {
                            // Solve the real 2 × 2 equations.
                            x = h[idx(i, i + 1)];
                            y = h[idx(i + 1, i)];
                            q = (d[i] - p) * (d[i] - p) + e[i] * e[i];
                            t = (x * s - z * r) / q;
                            h[idx(i, nu)] = t;
                            h[idx(i + 1, nu)] = if x.abs() > z.abs() {
                                (-r - w * t) / x
                            } else if z != 0.0 {
                                (-s - y * t) / z
                            } else {
                                (-s - y * t) / small
                            };
                        }
                        // Overflow control.
                        t = h[idx(i, nu)].abs();
                        if (eps * t) * t > 1.0 {
                            for j in i..=nu {
                                h[idx(j, nu)] /= t;
                            }
                        }
                    }
                }
            } else if q < 0.0 && nu >= 1 {
                // Complex vector (stored in columns nu−1 (real) and nu (imaginary)).
                let mut l = nu - 1;
                if h[idx(nu, nu - 1)].abs() > h[idx(nu - 1, nu)].abs() {
                    h[idx(nu - 1, nu - 1)] = q / h[idx(nu, nu - 1)];
                    h[idx(nu - 1, nu)] = -(h[idx(nu, nu)] - p) / h[idx(nu, nu - 1)];
                } else {
                    let c = cdiv(0.0, -h[idx(nu - 1, nu)], h[idx(nu - 1, nu - 1)] - p, q);
                    h[idx(nu - 1, nu - 1)] = c.re;
                    h[idx(nu - 1, nu)] = c.im;
                }
                h[idx(nu, nu - 1)] = 0.0;
                h[idx(nu, nu)] = 1.0;
                for i in (0..nu.saturating_sub(1)).rev() {
                    let mut ra = 0.0;
                    let mut sa = 0.0;
                    for j in l..=nu {
                        ra += h[idx(i, j)] * h[idx(j, nu - 1)];
                        sa += h[idx(i, j)] * h[idx(j, nu)];
                    }
                    w = h[idx(i, i)] - p;
                    if e[i] < 0.0 {
                        z = w;
                        r = ra;
                        s = sa;
                    } else {
                        l = i;
                        if e[i] == 0.0 {
                            let c = cdiv(-ra, -sa, w, q);
                            h[idx(i, nu - 1)] = c.re;
                            h[idx(i, nu)] = c.im;
                        } else {
                            // Solve the complex 2 × 2 equations.
                            x = h[idx(i, i + 1)];
                            y = h[idx(i + 1, i)];
                            let mut vr = (d[i] - p) * (d[i] - p) + e[i] * e[i] - q * q;
                            let vi = (d[i] - p) * 2.0 * q;
                            if vr == 0.0 && vi == 0.0 {
                                vr = small * (w.abs() + q.abs() + x.abs() + y.abs() + z.abs());
                            }
                            let c = cdiv(x * r - z * ra + q * sa, x * s - z * sa - q * ra, vr, vi);
                            h[idx(i, nu - 1)] = c.re;
                            h[idx(i, nu)] = c.im;
                            if x.abs() > z.abs() + q.abs() {
                                h[idx(i + 1, nu - 1)] =
                                    (-ra - w * h[idx(i, nu - 1)] + q * h[idx(i, nu)]) / x;
                                h[idx(i + 1, nu)] =
                                    (-sa - w * h[idx(i, nu)] - q * h[idx(i, nu - 1)]) / x;
                            } else {
                                let c =
                                    cdiv(-r - y * h[idx(i, nu - 1)], -s - y * h[idx(i, nu)], z, q);
                                h[idx(i + 1, nu - 1)] = c.re;
                                h[idx(i + 1, nu)] = c.im;
                            }
                        }
                        // Overflow control.
                        t = h[idx(i, nu - 1)].abs().max(h[idx(i, nu)].abs());
                        if (eps * t) * t > 1.0 {
                            for j in i..=nu {
                                h[idx(j, nu - 1)] /= t;
                                h[idx(j, nu)] /= t;
                            }
                        }
                    }
                }
            }
        }

        // Back-transformation to the eigenvectors of the (balanced) matrix.
        for j in (0..nn).rev() {
            for i in 0..nn {
                let mut zz = 0.0;
                for k in 0..=j {
                    zz += v[idx(i, k)] * h[idx(k, j)];
                }
                v[idx(i, j)] = zz;
            }
        }
        Ok(())
    }

    fn into_eigen(self) -> Eigen {
        let n = self.n;
        let order = mode_order(&self.d, &self.e);
        let mut values = Vec::with_capacity(n);
        let mut vectors = DMatrix::from_element(n, n, Complex::new(0.0, 0.0));
        let mut col = 0;
        for (i, pair) in order {
            if pair {
                // e[i] > 0 and V[:, i] + j V[:, i+1] belongs to d[i] + j e[i] (JAMA's
                // block convention A [x y] = [x y] [[d, e], [−e, d]]).
                let (re_col, im_col, sign) = (i, i + 1, self.e[i].signum());
                let lambda = Complex::new(self.d[i], self.e[i].abs());
                {
                    let column = &mut vectors.as_mut_slice()[col * n..(col + 1) * n];
                    for (k, c) in column.iter_mut().enumerate() {
                        *c = Complex::new(
                            self.scale[k] * self.v[k * n + re_col],
                            sign * self.scale[k] * self.v[k * n + im_col],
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
                for (k, c) in column.iter_mut().enumerate() {
                    *c = Complex::new(self.scale[k] * self.v[k * n + i], 0.0);
                }
                normalize(column);
                values.push(Complex::new(self.d[i], 0.0));
                col += 1;
            }
        }
        Eigen { values, vectors }
    }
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

/// Complex division (xr + j xi) / (yr + j yi) by Smith's method (EISPACK `cdiv`).
fn cdiv(xr: f64, xi: f64, yr: f64, yi: f64) -> Complex<f64> {
    if yr == 0.0 && yi == 0.0 {
        // Only reachable for exactly singular 2 × 2 blocks; keep the result finite.
        let tiny = f64::MIN_POSITIVE.sqrt();
        return Complex::new(xr / tiny, xi / tiny);
    }
    if yr.abs() > yi.abs() {
        let r = yi / yr;
        let dd = yr + r * yi;
        Complex::new((xr + r * xi) / dd, (xi - r * xr) / dd)
    } else {
        let r = yr / yi;
        let dd = yi + r * yr;
        Complex::new((r * xr + xi) / dd, (r * xi - xr) / dd)
    }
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
        for j in 0..n {
            a[col * n + j] *= p;
            inv[col * n + j] *= p;
        }
        for r in 0..n {
            if r == col {
                continue;
            }
            let f = a[r * n + col];
            if f.re == 0.0 && f.im == 0.0 {
                continue;
            }
            for j in 0..n {
                let ac = a[col * n + j];
                let ic = inv[col * n + j];
                a[r * n + j] -= f * ac;
                inv[r * n + j] -= f * ic;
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
