//! Low-order equivalent systems (LOES) of the pitch response (MIL-F-8785C 3.1.12, Durham
//! §11.1.2 "equivalent classical systems"): the classical forms
//!
//! q/δ = K_θ (s + 1/T_θ2) e^(−τ_θ s) / (s² + 2ζ_sp ω_sp s + ω_sp²),
//! n_z/δ = K_n e^(−τ_n s) / (s² + 2ζ_sp ω_sp s + ω_sp²) (same denominator),
//!
//! fitted to the high-order frequency responses over n log-spaced frequencies by minimizing
//! the classical mismatch M = (20/n) Σ [ΔG_dB² + k ΔΦ_deg²] per response, k = 0.01745
//! (MIL-STD-1797A 4.2.1.2 discussion; Hodgkinson, *Aircraft Handling Qualities*, 1999),
//! summed over the responses fitted together. ΔΦ is the phase of H/L wrapped to ±180°, so
//! the unwrapping branch of either response does not matter.
//!
//! The phugoid is not part of the classical short-period form; when the model has one, its
//! poles and the numerator zeros of each response within 3 |λ_ph| of the origin (the free s
//! and 1/T_θ1 of q/δ) are kept fixed in the fitted form, as MIL-STD-1797A allows, so that a
//! bare airframe is matched exactly. The fit is a bounded Levenberg–Marquardt ([`lm`]) from
//! several starts (every oscillatory or pair of real non-phugoid poles in the band, and the
//! band's centre), deterministic, with an iteration cap.

pub mod lateral;
pub mod lateral_setup;
pub mod lm;
pub mod setup;

pub use lateral::{LateralFit, LateralParameters, LateralTargets, fit_lateral};
pub use lm::Stop;
pub use setup::{Response, pitch_targets, targets};

use nalgebra::Complex;
use serde::Serialize;
use thiserror::Error;

/// Customary weight of phase (deg²) against gain (dB²) in the mismatch.
pub const PHASE_WEIGHT: f64 = 0.01745;

/// Mismatch above which the equivalent system is commonly held not to represent the
/// high-order response well (M ≲ 10 is the usual guidance for a good match;
/// /work/shared/reference/flying-qualities.md §2.4, unverified against 1797A).
pub const MISMATCH_GOOD: f64 = 10.0;

/// Why no equivalent system could be fitted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LoesError {
    /// The high-order model has no path from the input to the output.
    #[error("no path from {input} to {output}: {why}")]
    NoPath {
        /// Input name.
        input: String,
        /// Output name.
        output: String,
        /// Why (which states the input moves, or what the output depends on).
        why: String,
    },
    /// The frequency band misses the short-period dynamics, or is malformed.
    #[error("{0}")]
    Band(String),
    /// A bad option or model (no q state, unknown input...).
    #[error("{0}")]
    Invalid(String),
    /// The transfer functions could not be formed.
    #[error(transparent)]
    Transfer(#[from] crate::transfer::TransferError),
    /// The optimizer hit its iteration cap: the best point found and its mismatch.
    #[error(
        "the equivalent-system fit did not converge in {} iterations: best point {} with \
         mismatch {:.4}",
        fit.iterations,
        fit.parameters.describe(),
        fit.mismatch
    )]
    NotConverged {
        /// The best fit found.
        fit: Box<PitchFit>,
    },
    /// The lateral-directional fit hit its iteration cap: the best point and its mismatch.
    #[error(
        "the lateral equivalent-system fit did not converge in {} iterations: best point {} \
         with mismatch {:.4}",
        fit.iterations,
        fit.parameters.describe(),
        fit.mismatch
    )]
    LateralNotConverged {
        /// The best fit found.
        fit: Box<LateralFit>,
    },
}

impl crate::error::Classify for LoesError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            LoesError::Transfer(e) => e.kind(),
            LoesError::NotConverged { .. } | LoesError::LateralNotConverged { .. } => {
                ErrorKind::Analysis
            }
            _ => ErrorKind::Input,
        }
    }
}

/// How to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Lowest frequency (rad/s).
    pub freq_min: f64,
    /// Highest frequency (rad/s).
    pub freq_max: f64,
    /// Number of log-spaced frequencies.
    pub points: usize,
    /// Phase weight k (dB²/deg²).
    pub phase_weight: f64,
    /// 1/T_θ2 held at this value (1/s) instead of fitted.
    pub fixed_one_over_t_theta2: Option<f64>,
    /// Iteration cap of each start.
    pub max_iterations: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            freq_min: 0.1,
            freq_max: 10.0,
            points: 50,
            phase_weight: PHASE_WEIGHT,
            fixed_one_over_t_theta2: None,
            max_iterations: 200,
        }
    }
}

/// The fitted parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchParameters {
    /// ω_sp (rad/s).
    pub wn_sp: f64,
    /// ζ_sp.
    pub zeta_sp: f64,
    /// K_θ (q units per input unit, ×s).
    pub k_theta: f64,
    /// 1/T_θ2 (1/s).
    pub one_over_t_theta2: f64,
    /// Whether 1/T_θ2 was held fixed.
    pub one_over_t_theta2_fixed: bool,
    /// τ_θ (s).
    pub tau_theta_s: f64,
    /// K_n (n_z units per input unit, ×s²), when n_z was fitted.
    pub k_n: Option<f64>,
    /// τ_n (s), when n_z was fitted.
    pub tau_n_s: Option<f64>,
}

impl PitchParameters {
    /// One line: `wn_sp = 3.9 rad/s, zeta_sp = 0.7, ...`.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "wn_sp = {:.6} rad/s, zeta_sp = {:.6}, K_theta = {:.6}, 1/T_theta2 = {:.6} 1/s, \
             tau_theta = {:.6} s",
            self.wn_sp, self.zeta_sp, self.k_theta, self.one_over_t_theta2, self.tau_theta_s
        );
        if let (Some(k), Some(t)) = (self.k_n, self.tau_n_s) {
            s.push_str(&format!(", K_n = {k:.6}, tau_n = {t:.6} s"));
        }
        s
    }
}

/// How much the mismatch rises when one parameter is changed by ±10 % (others held).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Parameter name (`wn_sp`, `zeta_sp`, `k_theta`, ...).
    pub parameter: &'static str,
    /// Its fitted value.
    pub value: f64,
    /// Mismatch increase at 1.1 × value.
    pub plus_10pct: f64,
    /// Mismatch increase at 0.9 × value.
    pub minus_10pct: f64,
}

/// A fitted pitch equivalent system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchFit {
    /// The input (pilot's reference).
    pub input: String,
    /// The parameters.
    pub parameters: PitchParameters,
    /// Total mismatch (sum over the responses fitted).
    pub mismatch: f64,
    /// Mismatch of q/δ.
    pub mismatch_q: f64,
    /// Mismatch of n_z/δ, when fitted.
    pub mismatch_nz: Option<f64>,
    /// Sensitivities, one per fitted (free) parameter.
    pub sensitivities: Vec<Sensitivity>,
    /// Why the optimizer stopped (best start).
    pub stop: Stop,
    /// Iterations of the best start.
    pub iterations: usize,
    /// Number of starts.
    pub starts: usize,
    /// Frequencies of the fit (rad/s).
    pub freq: Vec<f64>,
    /// Phase weight used.
    pub phase_weight: f64,
    /// Phugoid poles held fixed in the fitted forms (empty if none).
    pub fixed_poles: Vec<crate::modes::Root>,
    /// Poles of the high-order model (for reference).
    pub high_order_poles: Vec<crate::modes::Root>,
    /// Doubts (mismatch above the usual threshold, a parameter on a bound).
    pub warnings: Vec<String>,
}

/// Parameter vector layout: ω, ζ, K_θ dB, 1/T_θ2, τ_θ, K_n dB, τ_n.
const NAMES: [&str; 7] = [
    "wn_sp",
    "zeta_sp",
    "k_theta",
    "one_over_t_theta2",
    "tau_theta_s",
    "k_n",
    "tau_n_s",
];

/// The rational part of a fitted form at jω (without gain sign and delay).
fn form(p: &[f64; 7], s: Complex<f64>, q: bool) -> Complex<f64> {
    let den = s * s + 2.0 * p[1] * p[0] * s + p[0] * p[0];
    if q {
        10f64.powf(p[2] / 20.0) * (s + p[3]) / den
    } else {
        10f64.powf(p[5] / 20.0) / den
    }
}

fn wrap_deg(x: f64) -> f64 {
    x - 360.0 * ((x + 180.0) / 360.0).floor()
}

/// Residuals (ΔG_dB, √k ΔΦ_deg) at each frequency of each response, for full parameters.
fn residuals(targets: &[Response], k: f64, p: &[f64; 7], out: &mut Vec<f64>) {
    out.clear();
    let sk = k.sqrt();
    for t in targets {
        let (tau, q) = if t.is_q { (p[4], true) } else { (p[6], false) };
        for (i, &w) in t.freq.iter().enumerate() {
            let l = form(p, Complex::new(0.0, w), q) * t.fixed[i] * t.sign;
            let ratio = t.high[i] / l;
            out.push(20.0 * ratio.norm().log10());
            out.push(sk * wrap_deg((ratio.arg() + w * tau).to_degrees()));
        }
    }
}

/// ∂r/∂p of [`residuals`] for the parameters `free`, analytically: with R = H/L,
/// ΔG = (20/ln 10) Re ln R and ΔΦ = (180/π)(Im ln R + ωτ), so ∂r/∂p = −∂ ln L/∂p, with
/// ∂ ln L/∂ω = −(2ζs + 2ω)/D, ∂ ln L/∂ζ = −2ωs/D, ∂ ln L/∂(1/T_θ2) = 1/(s + 1/T_θ2),
/// ∂ ln L/∂K_dB = ln 10/20; ∂ΔΦ/∂τ = (180/π) ω.
fn jacobian(
    targets: &[Response],
    k: f64,
    p: &[f64; 7],
    free: &[usize],
    out: &mut nalgebra::DMatrix<f64>,
) {
    let sk = k.sqrt();
    let g = 20.0 / std::f64::consts::LN_10;
    let deg = 180.0 / std::f64::consts::PI;
    let mut row = 0;
    for t in targets {
        let (kj, tj) = if t.is_q { (2, 4) } else { (5, 6) };
        for &w in &t.freq {
            let s = Complex::new(0.0, w);
            let den = s * s + 2.0 * p[1] * p[0] * s + p[0] * p[0];
            for (c, &j) in free.iter().enumerate() {
                let dl: Complex<f64> = match j {
                    0 => -(2.0 * p[1] * s + 2.0 * p[0]) / den,
                    1 => -(2.0 * p[0] * s) / den,
                    3 if t.is_q => 1.0 / (s + p[3]),
                    _ if j == kj => Complex::new(std::f64::consts::LN_10 / 20.0, 0.0),
                    _ => Complex::new(0.0, 0.0),
                };
                out[(row, c)] = -g * dl.re;
                out[(row + 1, c)] = if j == tj {
                    sk * deg * w
                } else {
                    -sk * deg * dl.im
                };
            }
            row += 2;
        }
    }
}

/// Mismatch (20/n) Σ r² of each response, for full parameters.
fn mismatches(targets: &[Response], k: f64, p: &[f64; 7]) -> Vec<f64> {
    let mut r = Vec::new();
    targets
        .iter()
        .map(|t| {
            residuals(std::slice::from_ref(t), k, p, &mut r);
            20.0 / t.freq.len() as f64 * r.iter().map(|x| x * x).sum::<f64>()
        })
        .collect()
}

/// Fit the pitch equivalent system to `targets` (q first, then optionally n_z), prepared by
/// [`pitch_targets`] or [`setup::targets`]; the starts are those of the q target.
pub fn fit_pitch(targets: &[Response], opts: &Options) -> Result<PitchFit, LoesError> {
    let q = targets
        .first()
        .filter(|t| t.is_q)
        .ok_or_else(|| LoesError::Invalid("the first response must be q".into()))?;
    let with_nz = targets.len() > 1;
    let k = opts.phase_weight;
    let (wlo, whi) = (opts.freq_min, opts.freq_max);
    let fixed_a = opts.fixed_one_over_t_theta2;
    if let Some(a) = fixed_a.filter(|a| !(a.is_finite() && *a > 0.0)) {
        return Err(LoesError::Invalid(format!(
            "1/T_theta2 = {a}: a fixed value must be positive and finite"
        )));
    }
    let mut free: Vec<usize> = vec![0, 1, 2];
    if fixed_a.is_none() {
        free.push(3);
    }
    free.push(4);
    if with_nz {
        free.extend([5, 6]);
    }
    let lower_all = [wlo / 10.0, -0.9, -400.0, wlo / 100.0, 0.0, -400.0, 0.0];
    let upper_all = [whi * 10.0, 10.0, 400.0, whi * 10.0, 1.0, 400.0, 1.0];
    let typical_all = [1.0, 0.1, 1.0, 0.1, 0.01, 1.0, 0.01];
    let pick = |v: &[f64; 7]| free.iter().map(|&j| v[j]).collect::<Vec<f64>>();
    let (lower, upper, typical) = (pick(&lower_all), pick(&upper_all), pick(&typical_all));

    let mut best: Option<([f64; 7], lm::Outcome, Vec<Complex<f64>>)> = None;
    let mut targets = targets.to_vec();
    let starts = q.starts.clone();
    for &(w0, z0, a0) in &starts {
        let mut p = [w0, z0, 0.0, fixed_a.unwrap_or(a0), 0.0, 0.0, 0.0];
        init_gain_delay(&mut targets, k, &mut p);
        let full = |x: &[f64]| {
            let mut f = p;
            for (u, &j) in free.iter().enumerate() {
                f[j] = x[u];
            }
            f
        };
        let tg = &targets;
        let res = |x: &[f64], out: &mut Vec<f64>| residuals(tg, k, &full(x), out);
        let jac =
            |x: &[f64], out: &mut nalgebra::DMatrix<f64>| jacobian(tg, k, &full(x), &free, out);
        let o = lm::minimize(
            res,
            Some(&jac),
            &pick(&p),
            &lower,
            &upper,
            &typical,
            opts.max_iterations,
        );
        let pf = full(&o.p);
        let better = best.as_ref().is_none_or(|(_, b, _)| o.sum_sq < b.sum_sq);
        if better {
            best = Some((pf, o, targets.iter().map(|t| t.sign).collect()));
        }
    }
    let (p, outcome, signs) = best.ok_or_else(|| LoesError::Band("no starting point".into()))?;
    for (t, s) in targets.iter_mut().zip(signs) {
        t.sign = s;
    }
    let ms = mismatches(&targets, k, &p);
    let total: f64 = ms.iter().sum();
    let value = |j: usize| -> f64 {
        match j {
            2 => targets[0].sign.re * 10f64.powf(p[2] / 20.0),
            5 => targets[1].sign.re * 10f64.powf(p[5] / 20.0),
            _ => p[j],
        }
    };
    let sensitivities = free
        .iter()
        .map(|&j| {
            let at = |f: f64| {
                let mut x = p;
                x[j] = match j {
                    2 | 5 => p[j] + 20.0 * f.log10(),
                    _ => p[j] * f,
                };
                mismatches(&targets, k, &x).iter().sum::<f64>() - total
            };
            Sensitivity {
                parameter: NAMES[j],
                value: value(j),
                plus_10pct: at(1.1),
                minus_10pct: at(0.9),
            }
        })
        .collect();
    let parameters = PitchParameters {
        wn_sp: p[0],
        zeta_sp: p[1],
        k_theta: value(2),
        one_over_t_theta2: p[3],
        one_over_t_theta2_fixed: fixed_a.is_some(),
        tau_theta_s: p[4],
        k_n: with_nz.then(|| value(5)),
        tau_n_s: with_nz.then_some(p[6]),
    };
    let mut warnings = Vec::new();
    if total > MISMATCH_GOOD {
        warnings.push(format!(
            "mismatch {total:.3} is above {MISMATCH_GOOD}, the usual limit of a good match: \
             the equivalent system may not represent the high-order response"
        ));
    }
    for (u, &j) in free.iter().enumerate() {
        let x = p[j];
        let at_bound = (x <= lower[u] || x >= upper[u]) && !matches!(j, 4 | 6);
        if at_bound {
            warnings.push(format!("{} ended on its bound ({x})", NAMES[j]));
        }
    }
    let fit = PitchFit {
        input: q.input.clone(),
        parameters,
        mismatch: total,
        mismatch_q: ms[0],
        mismatch_nz: ms.get(1).copied(),
        sensitivities,
        stop: outcome.stop,
        iterations: outcome.iterations,
        starts: starts.len(),
        freq: q.freq.clone(),
        phase_weight: k,
        fixed_poles: q.fixed_poles.clone(),
        high_order_poles: q.poles.clone(),
        warnings,
    };
    if outcome.stop.converged() {
        Ok(fit)
    } else {
        Err(LoesError::NotConverged { fit: Box::new(fit) })
    }
}

/// For the ω, ζ, 1/T_θ2 of `p`: each response's gain sign, and its gain (dB) and delay by
/// their linear least-squares values (ΔG is linear in the dB gain, ΔΦ in τ).
fn init_gain_delay(targets: &mut [Response], k: f64, p: &mut [f64; 7]) {
    for (ti, t) in targets.iter_mut().enumerate() {
        let (kj, tj) = if ti == 0 { (2, 4) } else { (5, 6) };
        let mut best = (f64::INFINITY, 1.0, 0.0, 0.0);
        for sign in [1.0, -1.0] {
            let mut x = *p;
            x[kj] = 0.0;
            x[tj] = 0.0;
            t.sign = Complex::new(sign, 0.0);
            let mut r = Vec::new();
            residuals(std::slice::from_ref(t), k, &x, &mut r);
            let n = t.freq.len();
            let gain_db = (0..n).map(|i| r[2 * i]).sum::<f64>() / n as f64;
            let sk = k.sqrt();
            // ΔΦ_i + ω_i τ (deg): least squares τ = −Σ ω ΔΦ / Σ ω² (ΔΦ in rad).
            let num: f64 = (0..n)
                .map(|i| t.freq[i] * (r[2 * i + 1] / sk).to_radians())
                .sum();
            let den: f64 = t.freq.iter().map(|w| w * w).sum();
            let tau = (-num / den).clamp(0.0, 1.0);
            x[kj] = gain_db;
            x[tj] = tau;
            residuals(std::slice::from_ref(t), k, &x, &mut r);
            let cost: f64 = r.iter().map(|v| v * v).sum();
            if cost < best.0 {
                best = (cost, sign, gain_db, tau);
            }
        }
        t.sign = Complex::new(best.1, 0.0);
        p[kj] = best.2;
        p[tj] = best.3;
    }
}

/// The fitted and high-order Bode responses (dB, deg) of each target on its grid, for the
/// overlay plot: (high dB, high deg, fit dB, fit deg), fit phase continued from the high
/// order's at the first frequency.
pub fn overlay(targets: &[Response], fit: &PitchFit) -> Vec<[Vec<f64>; 4]> {
    let p = &fit.parameters;
    let full = [
        p.wn_sp,
        p.zeta_sp,
        20.0 * p.k_theta.abs().log10(),
        p.one_over_t_theta2,
        p.tau_theta_s,
        p.k_n.map_or(0.0, |k| 20.0 * k.abs().log10()),
        p.tau_n_s.unwrap_or(0.0),
    ];
    targets
        .iter()
        .map(|t| {
            // The gain signs the fit chose (the caller's targets carry the initial +1).
            let mut t = t.clone();
            if let Some(k) = if t.is_q { Some(p.k_theta) } else { p.k_n } {
                t.sign = Complex::new(k.signum(), 0.0);
            }
            let mut r = Vec::new();
            residuals(std::slice::from_ref(&t), fit.phase_weight, &full, &mut r);
            let sk = fit.phase_weight.sqrt();
            let mut out: [Vec<f64>; 4] = Default::default();
            for i in 0..t.freq.len() {
                out[0].push(t.high_db[i]);
                out[1].push(t.high_deg[i]);
                out[2].push(t.high_db[i] - r[2 * i]);
                out[3].push(t.high_deg[i] - r[2 * i + 1] / sk);
            }
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn response(is_q: bool) -> Response {
        let freq = vec![0.2, 0.7, 2.0, 5.0, 9.0];
        let high = freq
            .iter()
            .map(|&w: &f64| Complex::from_polar(1.0 / (1.0 + w), -0.3 * w - 0.2))
            .collect();
        Response {
            is_q,
            input: "elevator".into(),
            output: if is_q { "q" } else { "nz" }.into(),
            freq: freq.clone(),
            high,
            high_db: vec![0.0; 5],
            high_deg: vec![0.0; 5],
            fixed: freq.iter().map(|&w| Complex::new(1.0, 0.1 * w)).collect(),
            sign: Complex::new(-1.0, 0.0),
            starts: Vec::new(),
            fixed_poles: Vec::new(),
            poles: Vec::new(),
        }
    }

    /// The analytic Jacobian is the derivative of the residuals (central differences,
    /// relative step 1e-6: agreement to 1e-6 of the largest entry).
    #[test]
    fn the_analytic_jacobian_matches_central_differences() {
        let targets = [response(true), response(false)];
        let p = [3.0, 0.5, 2.0, 0.8, 0.05, 40.0, 0.07];
        let free: Vec<usize> = (0..7).collect();
        let m = 4 * 5;
        let mut jac = nalgebra::DMatrix::<f64>::zeros(m, 7);
        jacobian(&targets, PHASE_WEIGHT, &p, &free, &mut jac);
        let (mut rp, mut rm) = (Vec::new(), Vec::new());
        let scale = jac.amax();
        for j in 0..7 {
            let h = 1e-6 * p[j].abs().max(1e-3);
            let (mut a, mut b) = (p, p);
            a[j] += h;
            b[j] -= h;
            residuals(&targets, PHASE_WEIGHT, &a, &mut rp);
            residuals(&targets, PHASE_WEIGHT, &b, &mut rm);
            for i in 0..m {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                assert!(
                    (fd - jac[(i, j)]).abs() <= 1e-6 * scale,
                    "row {i}, parameter {}: analytic {}, differences {fd}",
                    NAMES[j],
                    jac[(i, j)]
                );
            }
        }
    }
}
