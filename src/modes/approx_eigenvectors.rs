//! Eigenvectors of the mode approximations beside the exact ones (Durham §9.4.2, §10.1.4,
//! §10.2.4, problem 10.5).
//!
//! An approximation is a small state-space model on a subset of the states (α, q for the
//! short period; u, θ for the phugoid; β, r for the Dutch roll; p for the roll mode; φ for
//! the spiral). Its eigenvector for the approximate root is set beside the exact
//! eigenvector's entries on the same states, both in the same form as the exact eigenvector
//! table: states in the model's units (the literal matrices of [`super::literal`] are SI, and
//! their entries are converted), optionally scaled as in §10.1.3, and each vector normalized
//! so that its largest entry on these states is 1 + 0j. The exact vector is renormalized over
//! the retained states only, so that the two are compared on equal terms (the A-4's exact
//! short-period vector has |u| = 1 largest; on (α, q) it reads q = 1).

use nalgebra::{Complex, DMatrix};

use super::*;
use crate::eigen;
use crate::state_space::SignalKind;
use crate::units::parse_in_unit;

/// One approximation's eigenvector and the exact one on the same states.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ApproximateEigenvector {
    /// Mode number of the exact mode.
    pub mode: usize,
    /// Kind of the mode.
    pub kind: ModeKind,
    /// How the approximation was obtained (`§9.4.2`, `eq. 10.1`, …).
    pub method: String,
    /// The approximation's states, in its order.
    pub states: Vec<String>,
    /// Units of the entries (the model's, or `1` where scaled).
    pub units: Vec<String>,
    /// Whether each entry is scaled as in §10.1.3.
    pub scaled: Vec<bool>,
    /// Eigenvector of the approximation for its root (Im ≥ 0), largest entry 1.
    pub approximate: Vec<Root>,
    /// The exact eigenvector's entries on the same states, largest of them 1.
    pub exact: Vec<Root>,
}

/// The SI unit a literal matrix uses for a state of this kind (`None`: a pure number).
fn si_unit(kind: SignalKind) -> Option<&'static str> {
    use SignalKind::*;
    match kind {
        Speed | NormalVelocity | SideVelocity => Some("m/s"),
        AngleOfAttack | PitchAttitude | FlightPathAngle | Sideslip | Bank | Heading => Some("rad"),
        PitchRate | RollRate | YawRate => Some("rad/s"),
        _ => None,
    }
}

/// Eigenvectors of every matrix approximation whose states are all states of the model and
/// whose mode was matched; formula-only approximations (eqs. 10.2e–f) have none.
pub fn approximation_eigenvectors(
    analysis: &ModalAnalysis,
    approximations: &[Approximation],
    scaling: Option<&Scaling>,
) -> Vec<ApproximateEigenvector> {
    approximations
        .iter()
        .filter_map(|ap| one(analysis, ap, scaling))
        .collect()
}

fn one(
    analysis: &ModalAnalysis,
    ap: &Approximation,
    scaling: Option<&Scaling>,
) -> Option<ApproximateEigenvector> {
    let n = ap.matrix.len();
    if n == 0 || ap.states.len() != n || ap.matrix.iter().any(|r| r.len() != n) {
        return None;
    }
    let mode = analysis.modes.iter().find(|m| m.number == ap.mode)?;
    let idx: Vec<usize> = ap
        .states
        .iter()
        .map(|s| analysis.states.iter().position(|t| &t.name == s))
        .collect::<Option<_>>()?;
    let a = DMatrix::from_fn(n, n, |i, j| ap.matrix[i][j]);
    let e = eigen::eigen(&a).ok()?;
    let target = ap.root.complex();
    let col = (0..e.len()).min_by(|&i, &j| {
        (e.values[i] - target)
            .norm()
            .total_cmp(&(e.values[j] - target).norm())
    })?;
    // A conjugate root's vector is the conjugate: take the one of the root with Im ≥ 0.
    let conj = e.values[col].im < 0.0;
    let factor = |k: usize| -> f64 {
        let s = &analysis.states[k];
        let units = match (ap.matrix_si, si_unit(s.kind)) {
            (true, Some(si)) => parse_in_unit(&format!("1{si}"), &s.unit).unwrap_or(1.0),
            _ => 1.0,
        };
        units * scaling.map_or(1.0, |sc| sc.factor(s))
    };
    let mut approximate: Vec<Complex<f64>> = idx
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let v = e.vectors[(i, col)];
            (if conj { v.conj() } else { v }) * factor(k)
        })
        .collect();
    eigen::normalize(&mut approximate);
    let full = eigenvector(analysis, mode.roots[0], scaling);
    if full.len() != analysis.states.len() {
        return None;
    }
    let flip = analysis.eigenvalues.get(mode.roots[0])?.im < 0.0;
    let mut exact: Vec<Complex<f64>> = idx
        .iter()
        .map(|&k| {
            let v = full[k].complex();
            if flip { v.conj() } else { v }
        })
        .collect();
    eigen::normalize(&mut exact);
    let scaled: Vec<bool> = idx
        .iter()
        .map(|&k| scaling.is_some_and(|sc| sc.factor(&analysis.states[k]) != 1.0))
        .collect();
    Some(ApproximateEigenvector {
        mode: mode.number,
        kind: ap.kind,
        method: ap.method.clone(),
        states: ap.states.clone(),
        units: idx
            .iter()
            .zip(&scaled)
            .map(|(&k, &s)| {
                if s {
                    "1".to_string()
                } else {
                    analysis.states[k].unit.clone()
                }
            })
            .collect(),
        scaled,
        approximate: approximate.into_iter().map(Root::from).collect(),
        exact: exact.into_iter().map(Root::from).collect(),
    })
}
