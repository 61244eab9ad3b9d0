//! The real modal form of ẋ = A x + B u (Durham §9.3, problem 9.2c): with the modal matrix
//! M, x = M z gives ż = M⁻¹A M z + M⁻¹B u. A real mode contributes the column Re v; a
//! complex pair λ = σ ± jω with v = a ± jb contributes the columns a, b, and since
//! A(a + jb) = (σ + jω)(a + jb) the block of M⁻¹AM is [[σ, ω], [−ω, σ]]. Row k of M⁻¹B is how
//! strongly each input drives modal coordinate k: a zero row is a mode the inputs cannot
//! control.

use nalgebra::DMatrix;
use serde::Serialize;

use super::ModalAnalysis;
use crate::state_space::StateSpace;

/// The real modal form of one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalForm {
    /// Names of the modal coordinates: `mode N` for a real mode, `mode N re`, `mode N im`
    /// for a pair.
    pub coordinates: Vec<String>,
    /// The real modal matrix M (states × coordinates), eigenvectors as in
    /// [`ModalAnalysis::eigenvectors`] (largest entry 1).
    pub m: Vec<Vec<f64>>,
    /// M⁻¹ A M, computed (real block-diagonal to round-off).
    pub lambda: Vec<Vec<f64>>,
    /// M⁻¹ B (coordinates × inputs).
    pub m_inv_b: Vec<Vec<f64>>,
    /// Largest |entry| of M⁻¹AM outside its diagonal blocks, relative to the largest |λ|.
    pub off_block_residual: f64,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// The real modal form, or `None` when the modal matrix is singular (a defective A).
///
/// ```
/// use nalgebra::DMatrix;
/// use phugoid::state_space::{Signal, StateSpace};
/// let ss = StateSpace {
///     name: "m".into(),
///     states: vec![Signal::new("x", "1"), Signal::new("y", "1")],
///     inputs: vec![Signal::new("u", "1")],
///     a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.4]),
///     b: DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
///     time_unit: "s".into(),
///     outputs: vec![],
/// };
/// let an = phugoid::modes::analyze(&ss).unwrap();
/// let f = phugoid::modes::modal_form(&ss, &an).unwrap();
/// // λ = −0.2 ± j√3.96: block [[σ, ω], [−ω, σ]].
/// assert!((f.lambda[0][0] + 0.2).abs() < 1e-12 && (f.lambda[0][1] - 3.96f64.sqrt()).abs() < 1e-12);
/// assert!((f.lambda[1][0] + 3.96f64.sqrt()).abs() < 1e-12);
/// ```
pub fn modal_form(ss: &StateSpace, analysis: &ModalAnalysis) -> Option<ModalForm> {
    let n = ss.a.nrows();
    let mut m = DMatrix::zeros(n, n);
    let mut coordinates = Vec::with_capacity(n);
    let mut blocks = Vec::new(); // (first column, size)
    let mut col = 0;
    for mode in &analysis.modes {
        let v = analysis.eigenvectors.get(*mode.roots.first()?)?;
        if mode.oscillatory {
            if col + 2 > n {
                return None;
            }
            for (i, c) in v.iter().enumerate() {
                m[(i, col)] = c.re;
                m[(i, col + 1)] = c.im;
            }
            coordinates.push(format!("mode {} re", mode.number));
            coordinates.push(format!("mode {} im", mode.number));
            blocks.push((col, 2));
            col += 2;
        } else {
            if col + 1 > n {
                return None;
            }
            for (i, c) in v.iter().enumerate() {
                m[(i, col)] = c.re;
            }
            coordinates.push(format!("mode {}", mode.number));
            blocks.push((col, 1));
            col += 1;
        }
    }
    if col != n {
        return None;
    }
    let m_inv = m.clone().try_inverse()?;
    let lambda = &m_inv * &ss.a * &m;
    let m_inv_b = &m_inv * &ss.b;
    let scale = analysis
        .eigenvalues
        .iter()
        .map(|r| r.complex().norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let in_block = |i: usize, j: usize| {
        blocks
            .iter()
            .any(|&(s, k)| (s..s + k).contains(&i) && (s..s + k).contains(&j))
    };
    let mut off = 0.0_f64;
    for i in 0..n {
        for j in 0..n {
            if !in_block(i, j) {
                off = off.max(lambda[(i, j)].abs());
            }
        }
    }
    if !(off / scale).is_finite() {
        return None;
    }
    Some(ModalForm {
        coordinates,
        m: rows(&m),
        lambda: rows(&lambda),
        m_inv_b: rows(&m_inv_b),
        off_block_residual: off / scale,
    })
}
