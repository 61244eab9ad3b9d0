//! The modal analysis of ẋ = A x: eigenvalues and eigenvectors, the modal sensitivity
//! matrix (Durham eq. 9.13), per-mode metrics and identification.

use super::identify::identify;
use super::*;
use crate::eigen;
use crate::state_space::{SignalKind, StateSpace};
use nalgebra::DMatrix;
/// Modal analysis of a state-space model: eigenvalues, eigenvectors, sensitivity (eq. 9.13)
/// and identified modes with metrics.
///
/// ```
/// use phugoid::flight_condition::{ModelOptions, prepare_models};
/// use phugoid::modes::{self, ModeKind};
///
/// let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
/// let long = &prepare_models(&a4, &ModelOptions::default()).unwrap().models[0];
/// let analysis = modes::analyze(long).unwrap();
/// let mode = |k| analysis.modes.iter().find(|m| m.kind == k).unwrap();
/// let (sp, ph) = (mode(ModeKind::ShortPeriod), mode(ModeKind::Phugoid));
/// // Durham §10.1.2: λ = −1.17 ± j3.06 (short period), −0.0067 ± j0.096 (phugoid), ζ_sp = 0.357.
/// assert!((sp.eigenvalue.re + 1.17).abs() <= 5e-3 && (sp.eigenvalue.im - 3.06).abs() <= 5e-3);
/// assert!((ph.eigenvalue.re + 0.0067).abs() <= 5e-5 && (ph.eigenvalue.im - 0.096).abs() <= 5e-4);
/// assert!((sp.metrics.zeta.unwrap() - 0.357).abs() <= 5e-4);
/// ```
pub fn analyze(ss: &StateSpace) -> Result<ModalAnalysis, ModesError> {
    let (rows, cols) = ss.a.shape();
    if rows != cols || rows != ss.states.len() {
        return Err(ModesError::Shape {
            model: ss.name.clone(),
            states: ss.states.len(),
            rows,
            cols,
        });
    }
    let mut eig = eigen::eigen(&ss.a).map_err(|source| ModesError::Eigen {
        model: ss.name.clone(),
        source,
    })?;
    let n = rows;
    // Multiple roots split by rounding (√ε for a double defective root) are put back
    // together: every member takes the cluster's root, real when the cluster holds a
    // conjugate pair, so a double zero root is zero and a double real root is real.
    // (Not near the range of f64, where the cluster means and radii overflow.)
    let clusterable = ss.a.norm().is_finite();
    let multiple: Vec<eigen::Cluster> = clusterable
        .then(|| eigen::clusters(&ss.a, &eig.values, &eigen::ClusterParams::default()).ok())
        .flatten()
        .unwrap_or_default()
        .into_iter()
        .filter(|c| c.multiplicity > 1)
        .collect();
    for c in &multiple {
        for &k in &c.members {
            eig.values[k] = c.value();
        }
    }
    // ‖A‖∞ computed on A/max|a_ij| so that entries near 1e308 do not overflow it (an
    // infinite tolerance would call every root zero).
    let big = ss.a.amax();
    let norm_a = if big > 0.0 && big.is_finite() {
        big * (0..n)
            .map(|i| (0..n).map(|j| (ss.a[(i, j)] / big).abs()).sum::<f64>())
            .fold(0.0, f64::max)
    } else {
        0.0
    };
    let norm_a = if norm_a.is_finite() { norm_a } else { f64::MAX };
    let zero_tol = ZERO_REL * norm_a.max(f64::MIN_POSITIVE);
    let mut warnings = Vec::new();

    // Sensitivity S_ij = |M_ij (M⁻¹)_ji|, rows normalized (eq. 9.13 and step 3).
    let inverse = eigen::complex_inverse(&eig.vectors);
    let modal_rcond = inverse.as_ref().map_or(0.0, |(_, r)| *r);
    let sensitivity = match &inverse {
        Some((minv, rcond)) if *rcond >= DEFECTIVE_RCOND => {
            let mut s = vec![vec![0.0; n]; n];
            for (i, row) in s.iter_mut().enumerate() {
                let mut sum = 0.0;
                for (j, cell) in row.iter_mut().enumerate() {
                    *cell = (eig.vectors[(i, j)] * minv[(j, i)]).norm_sqr().sqrt();
                    sum += *cell;
                }
                if sum > 0.0 && sum.is_finite() {
                    row.iter_mut().for_each(|c| *c /= sum);
                }
            }
            Some(s)
        }
        _ => {
            // Without the inverse of the modal matrix, each simple root's participation
            // from its own left eigenvector (small models only: one SVD per root).
            let per_mode = (n <= LEFT_VECTOR_MAX_STATES)
                .then(|| left_vector_sensitivity(&ss.a, &eig, &multiple))
                .flatten();
            warnings.push(Warning {
                kind: WarningKind::Defective,
                message: if per_mode.is_some() {
                    format!(
                        "the modal matrix of the {} model is singular or nearly so (rcond \
                         {:.1e}): A is defective (repeated root without a full set of \
                         eigenvectors); participation is from each simple root's left \
                         eigenvector, approximations are not available",
                        ss.name, modal_rcond
                    )
                } else {
                    format!(
                        "the modal matrix of the {} model is singular or nearly so (rcond \
                         {:.1e}): A is defective (repeated root without a full set of \
                         eigenvectors); sensitivity, participation and approximations are not \
                         available",
                        ss.name, modal_rcond
                    )
                },
            });
            per_mode
        }
    };

    // Repeated roots.
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (eig.values[i], eig.values[j]);
            let scale = 1e-8 * a.norm().max(b.norm()).max(norm_a * 1e-3);
            if (a - b).norm() <= scale {
                warnings.push(Warning {
                    kind: WarningKind::RepeatedEigenvalue,
                    message: format!(
                        "eigenvalues {} and {} of the {} model coincide ({:.6e}{:+.6e}j)",
                        i + 1,
                        j + 1,
                        ss.name,
                        a.re,
                        a.im
                    ),
                });
            }
        }
    }

    for c in multiple.iter().filter(|c| c.defective && c.im >= 0.0) {
        warnings.push(Warning {
            kind: WarningKind::MultipleRoot,
            message: format!(
                "{:.6e}{:+.6e}j is a {}-fold root of the {} model with {} independent \
                 eigenvector{} (a Jordan block): its response has terms t^j e^(lambda t), j < {}",
                c.re,
                c.im,
                c.multiplicity,
                ss.name,
                c.geometric_multiplicity,
                if c.geometric_multiplicity == 1 {
                    ""
                } else {
                    "s"
                },
                c.multiplicity
            ),
        });
    }

    let mut modes = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let lambda = eig.values[i];
        let pair = lambda.im > 0.0 && i + 1 < n;
        let roots = if pair { vec![i, i + 1] } else { vec![i] };
        let metrics = metrics(lambda, zero_tol);
        let (participation, dominant) = match &sensitivity {
            Some(s) => {
                let col: Vec<f64> = (0..n).map(|k| s[k][i]).collect();
                let total: f64 = col.iter().sum();
                let max = col.iter().cloned().fold(0.0, f64::max);
                let dominant = (0..n).filter(|&k| col[k] > 0.1 * max).collect();
                let part = if total > 0.0 {
                    col.iter().map(|c| c / total).collect()
                } else {
                    col
                };
                (part, dominant)
            }
            None => (Vec::new(), Vec::new()),
        };
        let is_zero = lambda.norm() <= zero_tol;
        let (kind, integrates) = identify(pair, is_zero, &participation, &ss.states);
        modes.push(Mode {
            number: modes.len() + 1,
            roots,
            eigenvalue: lambda.into(),
            oscillatory: pair,
            kind,
            integrates: integrates.map(|k| ss.states[k].name.clone()),
            metrics,
            participation,
            dominant_states: dominant,
        });
        i += if pair { 2 } else { 1 };
    }

    for m in &modes {
        if m.metrics.stability == Stability::Neutral {
            let (kind, what) = if m.eigenvalue.complex().norm() <= zero_tol {
                (WarningKind::ZeroEigenvalue, "a zero root")
            } else {
                (WarningKind::NeutralMode, "neutrally stable")
            };
            warnings.push(Warning {
                kind,
                message: format!(
                    "mode {} ({}) of the {} model is {what}: no time to half or double \
                     amplitude",
                    m.number,
                    m.name(),
                    ss.name
                ),
            });
        }
        if m.kind == ModeKind::Unidentified && !m.participation.is_empty() {
            warnings.push(Warning {
                kind: WarningKind::Unidentified,
                message: format!(
                    "mode {} of the {} model is unidentified: no group of states carries a \
                     clear majority (see its participation)",
                    m.number, ss.name
                ),
            });
        }
    }
    for a in 0..modes.len() {
        for b in a + 1..modes.len() {
            let (ka, kb) = (modes[a].kind, modes[b].kind);
            if ka == kb
                && !matches!(
                    ka,
                    ModeKind::Unidentified | ModeKind::Integrator | ModeKind::ControlElement
                )
            {
                warnings.push(Warning {
                    kind: WarningKind::DuplicateName,
                    message: format!(
                        "modes {} and {} of the {} model are both identified as {}",
                        modes[a].number,
                        modes[b].number,
                        ss.name,
                        ka.label()
                    ),
                });
            }
        }
    }

    let phi_over_beta = match (
        ss.state_index(SignalKind::Bank),
        ss.state_index(SignalKind::Sideslip),
        modes.iter().find(|m| m.kind == ModeKind::DutchRoll),
    ) {
        (Some(phi), Some(beta), Some(m)) => {
            let vb = eig.vectors[(beta, m.roots[0])].norm();
            let vp = eig.vectors[(phi, m.roots[0])].norm();
            (vb > 0.0).then(|| vp / vb)
        }
        _ => None,
    };

    let eigenvectors = (0..n)
        .map(|j| (0..n).map(|k| eig.vectors[(k, j)].into()).collect())
        .collect();
    Ok(ModalAnalysis {
        model: ss.name.clone(),
        time_unit: ss.time_unit.clone(),
        states: ss.states.clone(),
        eigenvalues: eig.values.iter().map(|&c| c.into()).collect(),
        eigenvectors,
        sensitivity,
        modal_rcond,
        modes,
        phi_over_beta,
        warnings,
    })
}

/// Largest model for the per-root left-eigenvector participation.
const LEFT_VECTOR_MAX_STATES: usize = 64;

/// Row-normalized sensitivity |v_ki w̄_ki| / |wᵢᴴ vᵢ| from each simple root's left
/// eigenvector wᵢ (the null vector of Aᴴ − λ̄ᵢ I, by SVD); members of multiple roots get
/// zero columns. `None` if no root could be treated.
fn left_vector_sensitivity(
    a: &DMatrix<f64>,
    eig: &eigen::Eigen,
    multiple: &[eigen::Cluster],
) -> Option<Vec<Vec<f64>>> {
    use nalgebra::Complex;
    let n = a.nrows();
    if !a.norm().is_finite() {
        return None;
    }
    let mut s = vec![vec![0.0; n]; n];
    let mut any = false;
    for i in 0..n {
        if multiple.iter().any(|c| c.members.contains(&i)) {
            continue;
        }
        let lambda = eig.values[i];
        let m = DMatrix::from_fn(n, n, |r, c| {
            Complex::new(a[(c, r)], 0.0)
                - if r == c {
                    lambda.conj()
                } else {
                    Complex::new(0.0, 0.0)
                }
        });
        if m.iter().any(|x| !(x.re.is_finite() && x.im.is_finite())) {
            continue;
        }
        let Some(svd) = m.try_svd_unordered(false, true, f64::EPSILON, 1000) else {
            continue;
        };
        let Some(vt) = svd.v_t else { continue };
        let Some((k, _)) = svd
            .singular_values
            .iter()
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(y.1))
        else {
            continue;
        };
        // Right singular vector of M for the smallest singular value: conj of row k of Vᴴ.
        let w: Vec<Complex<f64>> = (0..n).map(|j| vt[(k, j)].conj()).collect();
        let whv: Complex<f64> = (0..n).map(|j| w[j].conj() * eig.vectors[(j, i)]).sum();
        if whv.norm().is_nan() || whv.norm() <= 0.0 {
            continue;
        }
        for (k2, row) in s.iter_mut().enumerate() {
            row[i] = (eig.vectors[(k2, i)] * w[k2].conj()).norm() / whv.norm();
        }
        any = true;
    }
    if !any {
        return None;
    }
    for row in s.iter_mut() {
        let sum: f64 = row.iter().sum();
        if sum > 0.0 && sum.is_finite() {
            row.iter_mut().for_each(|c| *c /= sum);
        }
    }
    Some(s)
}
