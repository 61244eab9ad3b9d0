//! Numerical mode approximations by Durham's §9.4.2 procedure (ignorable states, fast and
//! slow, the reduced matrix A_DD − A_DF A_FF⁻¹ A_FD).

use nalgebra::{Complex, DMatrix};

use super::*;
use crate::eigen;
use crate::state_space::StateSpace;
/// A reduced-order approximation of one mode, beside the exact root.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Approximation {
    /// Mode number approximated (0 when the exact mode could not be matched).
    pub mode: usize,
    /// Kind of the mode approximated.
    pub kind: ModeKind,
    /// How it was obtained: `§9.4.2` or an equation number such as `10.2d`.
    pub method: String,
    /// States retained (names), for matrix approximations.
    pub states: Vec<String>,
    /// The approximating system matrix (row-major), if there is one.
    pub matrix: Vec<Vec<f64>>,
    /// The approximate root with Im ≥ 0 nearest the exact one.
    pub root: Root,
    /// The exact root, when matched.
    pub exact: Option<Root>,
    /// |λ̃ − λ| / |λ| (relative error of the root), when matched.
    pub error: Option<f64>,
    /// Whether `matrix` is in SI units (the literal approximations) rather than the model's
    /// own (§9.4.2, taken from A).
    #[serde(skip)]
    pub matrix_si: bool,
}

/// Numerical approximations of every mode by Durham's §9.4.2 procedure: states whose
/// sensitivity is no larger than 10% of the largest in the mode are ignorable; an ignorable
/// state is fast if the mode where it is most sensitive has a larger |σ| than the mode being
/// approximated (it is then replaced by its steady state, ẋ_F = 0), otherwise slow (set to
/// zero). The reduced matrix is A_DD − A_DF A_FF⁻¹ A_FD. Modes with no ignorable state are
/// skipped. Problems are returned as warnings.
pub fn numerical_approximations(
    ss: &StateSpace,
    analysis: &ModalAnalysis,
) -> (Vec<Approximation>, Vec<Warning>) {
    let mut out = Vec::new();
    let mut warnings = Vec::new();
    let Some(s) = &analysis.sensitivity else {
        return (out, warnings);
    };
    let n = analysis.states.len();
    // Column of S (by eigenvalue index) → mode index.
    let mode_of_root: Vec<usize> = {
        let mut v = vec![0; n];
        for (mi, m) in analysis.modes.iter().enumerate() {
            for &r in &m.roots {
                v[r] = mi;
            }
        }
        v
    };
    for (mi, mode) in analysis.modes.iter().enumerate() {
        let keep = &mode.dominant_states;
        if keep.len() == n || keep.is_empty() {
            continue;
        }
        let sigma_here = mode.metrics.sigma.abs();
        let mut fast = Vec::new();
        for (k, row) in s.iter().enumerate() {
            if keep.contains(&k) {
                continue;
            }
            // The mode, other than this one, in which state k is most sensitive.
            let mut best: Option<(usize, f64)> = None;
            for (root, &val) in row.iter().enumerate() {
                let m = mode_of_root[root];
                if m == mi {
                    continue;
                }
                if best.is_none_or(|(_, b)| val > b) {
                    best = Some((m, val));
                }
            }
            if let Some((m, _)) = best
                && analysis.modes[m].metrics.sigma.abs() > sigma_here
            {
                fast.push(k);
            }
        }
        let sub = |rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| ss.a[(rows[i], cols[j])])
        };
        let add = sub(keep, keep);
        let reduced = if fast.is_empty() {
            add
        } else {
            let aff = sub(&fast, &fast);
            let afd = sub(&fast, keep);
            let adf = sub(keep, &fast);
            match aff.lu().solve(&afd) {
                Some(x) if x.iter().all(|v| v.is_finite()) => add - adf * x,
                _ => {
                    warnings.push(Warning {
                        kind: WarningKind::Approximation,
                        message: format!(
                            "§9.4.2 approximation of mode {} ({}) of the {} model: the \
                             fast-state block is singular",
                            mode.number,
                            mode.name(),
                            analysis.model
                        ),
                    });
                    continue;
                }
            }
        };
        let Ok(roots) = eigen::eigenvalues(&reduced) else {
            continue;
        };
        let exact = mode.eigenvalue.complex();
        let Some(best) = nearest(&roots, exact) else {
            continue;
        };
        out.push(Approximation {
            mode: mode.number,
            kind: mode.kind,
            method: "§9.4.2".to_string(),
            states: keep
                .iter()
                .map(|&k| analysis.states[k].name.clone())
                .collect(),
            matrix: (0..reduced.nrows())
                .map(|i| (0..reduced.ncols()).map(|j| reduced[(i, j)]).collect())
                .collect(),
            root: best.into(),
            exact: Some(mode.eigenvalue),
            error: relative_error(best, exact),
            matrix_si: false,
        });
    }
    (out, warnings)
}

fn nearest(roots: &[Complex<f64>], target: Complex<f64>) -> Option<Complex<f64>> {
    roots
        .iter()
        .map(|r| if r.im < 0.0 { r.conj() } else { *r })
        .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))
}

/// |λ̃ − λ|/|λ|, or `None` when it is not a number (an exact root of 3e-301 against an
/// approximation of −2.4e285 overflows: found by the fuzz harness).
pub(super) fn relative_error(approx: Complex<f64>, exact: Complex<f64>) -> Option<f64> {
    let m = exact.norm();
    (m > 0.0)
        .then(|| (approx - exact).norm() / m)
        .filter(|e| e.is_finite())
}

#[cfg(test)]
mod relative_error_tests {
    use super::*;

    #[test]
    fn overflowing_errors_are_not_reported() {
        let e = relative_error(Complex::new(-2.4e285, 0.0), Complex::new(3e-301, 0.0));
        assert_eq!(e, None);
        let e = relative_error(Complex::new(-1.1, 0.0), Complex::new(-1.0, 0.0)).unwrap();
        assert!((e - 0.1).abs() < 1e-12);
    }
}
