//! Lateral-directional low-order equivalent system (MIL-F-8785C 3.1.12; the classical forms
//! of MIL-STD-1797A 4.5.1.1 discussion and Hodgkinson, *Aircraft Handling Qualities*, 1999,
//! ch. 3), fitted simultaneously to the roll rate and sideslip responses:
//!
//! p/δ_a = K_φ s (s² + 2ζ_φ ω_φ s + ω_φ²) e^(−τ_p s) / D(s),
//! β/δ_r = K_β (s + 1/T_β1)(s + 1/T_β2)(s + 1/T_β3) e^(−τ_β s) / D(s),
//! D(s) = (s + 1/T_S)(s + 1/T_R)(s² + 2ζ_d ω_d s + ω_d²),
//!
//! or, for an airplane whose roll and spiral roots have coalesced into the coupled
//! roll–spiral oscillation of MIL-F-8785C 3.3.1.3 (the M2-F2, Durham eq. 12.36),
//! D(s) = (s² + 2ζ_RS ω_RS s + ω_RS²)(s² + 2ζ_d ω_d s + ω_d²), the same two parameters
//! read as ω_RS and ζ_RS. The coupled form is tried from every pair of oscillatory poles of
//! p/δ_a in the band (the slower as the roll–spiral), the separate form always; the lower
//! mismatch wins. Likewise the φ numerator s² + 2ζ_φ ω_φ s + ω_φ² is also tried as two
//! real zeros (s + 1/T_φ1)(s + 1/T_φ2) of either sign when p/δ_a has two real zeros
//! besides the origin (the bare M2-F2's −3.69 and the right-half-plane +2.87: ω_φ² < 0,
//! which no (ω_φ, ζ_φ) reaches).
//!
//! (p/δ_a is s times the standard's φ/δ_a form; τ_p is its equivalent roll delay τ_ep),
//! with the shared denominator (spiral 1/T_S, roll 1/T_R, Dutch roll ζ_d, ω_d), each response
//! with its own gain and delay, on the mismatch of [`super`] summed over both.
//!
//! The β numerator has as many factors as the airframe's β/δ_r (the model before the laws:
//! three, two when Y_δr = 0); its real zeros −1/T_βi inside the band are fitted from the
//! airframe's values. **Simplification**: zeros beyond the band (|z| > ω_max; the A-4's
//! s − 22.3 from Y_δr) and complex ones are held at the airframe's: a zero above the band
//! trades almost exactly against τ_β and is not identifiable from it. The φ
//! numerator is free. Starts: each Dutch-roll pair in the band with each stable real pole
//! as the roll mode, the smallest real pole as the spiral.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

pub use super::lateral_setup::{LateralTargets, lateral_functions, lateral_targets};
use super::setup::Response;
use super::{LoesError, MISMATCH_GOOD, Options, Sensitivity, Stop, lm, wrap_deg};
use crate::modes::Root;

const N: usize = 13;
type P = [f64; N];

/// Parameter layout: ω_d, ζ_d, 1/T_R, 1/T_S (ω_RS, ζ_RS in the coupled form), K_φ dB, ω_φ,
/// ζ_φ, τ_p, K_β dB, τ_β, 1/T_β1..3.
const NAMES: [&str; N] = [
    "wn_d",
    "zeta_d",
    "one_over_t_r",
    "one_over_t_s",
    "k_phi",
    "wn_phi",
    "zeta_phi",
    "tau_p_s",
    "k_beta",
    "tau_beta_s",
    "one_over_t_beta1",
    "one_over_t_beta2",
    "one_over_t_beta3",
];

/// The name of parameter `j` (the roll–spiral pair's in the coupled form).
fn name(j: usize, shape: Shape) -> &'static str {
    match j {
        2 if shape.coupled => "wn_rs",
        3 if shape.coupled => "zeta_rs",
        5 if shape.phi_real => "one_over_t_phi1",
        6 if shape.phi_real => "one_over_t_phi2",
        _ => NAMES[j],
    }
}

/// What the parameter vector means: the number of fitted β factors, the roll–spiral form
/// and the φ numerator's (complex pair or two real zeros).
#[derive(Debug, Clone, Copy)]
struct Shape {
    nb: usize,
    coupled: bool,
    phi_real: bool,
}

impl Shape {
    /// The roll and spiral factor of D(s): (s + 1/T_R)(s + 1/T_S), or s² + 2ζ_RS ω_RS s + ω_RS².
    fn roll_spiral(&self, p: &P, s: Complex<f64>) -> Complex<f64> {
        if self.coupled {
            s * s + 2.0 * p[3] * p[2] * s + p[2] * p[2]
        } else {
            (s + p[2]) * (s + p[3])
        }
    }

    /// The φ numerator: s² + 2ζ_φ ω_φ s + ω_φ², or (s + 1/T_φ1)(s + 1/T_φ2).
    fn phi(&self, p: &P, s: Complex<f64>) -> Complex<f64> {
        if self.phi_real {
            (s + p[5]) * (s + p[6])
        } else {
            s * s + 2.0 * p[6] * p[5] * s + p[5] * p[5]
        }
    }
}

/// The fitted lateral-directional parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralParameters {
    /// ω_d (rad/s).
    pub wn_d: f64,
    /// ζ_d.
    pub zeta_d: f64,
    /// 1/T_R (1/s); τ_R = T_R. `None` in the coupled roll–spiral form.
    pub one_over_t_r: Option<f64>,
    /// 1/T_S (1/s), negative for a divergent spiral. `None` in the coupled form.
    pub one_over_t_s: Option<f64>,
    /// ω_RS (rad/s) of the coupled roll–spiral oscillation, in that form.
    pub wn_rs: Option<f64>,
    /// ζ_RS of the coupled roll–spiral oscillation, in that form.
    pub zeta_rs: Option<f64>,
    /// K_φ (p units per aileron unit, leading coefficient).
    pub k_phi: f64,
    /// ω_φ (rad/s); `None` when the φ numerator was fitted as two real zeros.
    pub wn_phi: Option<f64>,
    /// ζ_φ; `None` as ω_φ.
    pub zeta_phi: Option<f64>,
    /// The φ numerator's real factors 1/T_φ1, 1/T_φ2 (zeros at −1/T_φi; negative for a
    /// right-half-plane zero), in that form; empty otherwise.
    pub one_over_t_phi: Vec<f64>,
    /// τ_p = τ_ep, the equivalent roll delay (s).
    pub tau_p_s: f64,
    /// K_β (leading coefficient), when β was fitted.
    pub k_beta: Option<f64>,
    /// τ_β (s), when β was fitted.
    pub tau_beta_s: Option<f64>,
    /// The fitted real β numerator factors 1/T_βi (1/s; empty without β).
    pub one_over_t_beta: Vec<f64>,
    /// The β numerator zeros held fixed (the airframe's beyond the band, or complex).
    pub beta_zeros: Vec<Root>,
}

impl LateralParameters {
    /// One line: `wn_d = ..., zeta_d = ..., ...`.
    pub fn describe(&self) -> String {
        let roll = match (self.wn_rs, self.zeta_rs) {
            (Some(w), Some(z)) => format!("wn_rs = {w:.6} rad/s, zeta_rs = {z:.6}"),
            _ => format!(
                "1/T_R = {:.6} 1/s, 1/T_S = {:.6} 1/s",
                self.one_over_t_r.unwrap_or(f64::NAN),
                self.one_over_t_s.unwrap_or(f64::NAN)
            ),
        };
        let phi = match (self.wn_phi, self.zeta_phi) {
            (Some(w), Some(z)) => format!("wn_phi = {w:.6} rad/s, zeta_phi = {z:.6}"),
            _ => {
                let f: Vec<String> = self
                    .one_over_t_phi
                    .iter()
                    .map(|a| format!("{a:.6}"))
                    .collect();
                format!("1/T_phi = {} 1/s", f.join(", "))
            }
        };
        let mut s = format!(
            "wn_d = {:.6} rad/s, zeta_d = {:.6}, {roll}, K_phi = {:.6}, {phi}, tau_p = {:.6} s",
            self.wn_d, self.zeta_d, self.k_phi, self.tau_p_s
        );
        if let (Some(k), Some(t)) = (self.k_beta, self.tau_beta_s) {
            s.push_str(&format!(", K_beta = {k:.6}, tau_beta = {t:.6} s"));
        }
        s
    }
}

/// A fitted lateral-directional equivalent system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralFit {
    /// The roll input.
    pub aileron: String,
    /// The yaw input, when β was fitted.
    pub rudder: Option<String>,
    /// The parameters.
    pub parameters: LateralParameters,
    /// Total mismatch.
    pub mismatch: f64,
    /// Mismatch of p/δ_a.
    pub mismatch_p: f64,
    /// Mismatch of β/δ_r, when fitted.
    pub mismatch_beta: Option<f64>,
    /// Sensitivities, one per fitted parameter.
    pub sensitivities: Vec<Sensitivity>,
    /// Why the optimizer stopped (best start).
    pub stop: Stop,
    /// Iterations of the best start.
    pub iterations: usize,
    /// Number of starts.
    pub starts: usize,
    /// Frequencies (rad/s).
    pub freq: Vec<f64>,
    /// Phase weight used.
    pub phase_weight: f64,
    /// Poles of the high-order p/δ_a (for reference).
    pub high_order_poles: Vec<Root>,
    /// Doubts (mismatch above the usual threshold, a parameter on a bound).
    pub warnings: Vec<String>,
}

/// Gain and delay indices of response `ti` (0 = p, 1 = β).
fn gain_delay_index(ti: usize) -> (usize, usize) {
    if ti == 0 { (4, 7) } else { (8, 9) }
}

/// The rational part of the fitted form of response `ti` at s, without the fixed factor.
fn form(p: &P, s: Complex<f64>, ti: usize, shape: Shape) -> Complex<f64> {
    let dd = s * s + 2.0 * p[1] * p[0] * s + p[0] * p[0];
    let d = shape.roll_spiral(p, s) * dd;
    if ti == 0 {
        10f64.powf(p[4] / 20.0) * shape.phi(p, s) / d
    } else {
        let n: Complex<f64> = (0..shape.nb).map(|i| s + p[10 + i]).product();
        10f64.powf(p[8] / 20.0) * n / d
    }
}

/// Residuals (ΔG_dB, √k ΔΦ_deg) of each response at each frequency.
fn residuals(targets: &[Response], k: f64, p: &P, shape: Shape, out: &mut Vec<f64>) {
    out.clear();
    let sk = k.sqrt();
    for (ti, t) in targets.iter().enumerate() {
        let tau = p[gain_delay_index(ti).1];
        for (i, &w) in t.freq.iter().enumerate() {
            let l = form(p, Complex::new(0.0, w), ti, shape) * t.fixed[i] * t.sign;
            let ratio = t.high[i] / l;
            out.push(20.0 * ratio.norm().log10());
            out.push(sk * wrap_deg((ratio.arg() + w * tau).to_degrees()));
        }
    }
}

/// ∂r/∂p of [`residuals`] for `free`, analytically (as the pitch Jacobian): ∂r = −∂ ln L
/// with ∂ ln L/∂ω_d = −(2ζ_d s + 2ω_d)/D_d, ∂/∂ζ_d = −2ω_d s/D_d, ∂/∂(1/T) = −1/(s + 1/T)
/// (∂/∂ω_RS, ∂/∂ζ_RS as for the Dutch roll in the coupled form),
/// ∂/∂ω_φ = (2ζ_φ s + 2ω_φ)/N_φ, ∂/∂ζ_φ = 2ω_φ s/N_φ, ∂/∂(1/T_β) = 1/(s + 1/T_β),
/// ∂/∂K_dB = ln 10/20; ∂ΔΦ/∂τ = ω.
fn jacobian(
    targets: &[Response],
    k: f64,
    p: &P,
    shape: Shape,
    free: &[usize],
    out: &mut DMatrix<f64>,
) {
    let sk = k.sqrt();
    let g = 20.0 / std::f64::consts::LN_10;
    let deg = 180.0 / std::f64::consts::PI;
    let mut row = 0;
    for (ti, t) in targets.iter().enumerate() {
        let (kj, tj) = gain_delay_index(ti);
        for &w in &t.freq {
            let s = Complex::new(0.0, w);
            let dd = s * s + 2.0 * p[1] * p[0] * s + p[0] * p[0];
            let nphi = shape.phi(p, s);
            let rs = shape.roll_spiral(p, s);
            for (c, &j) in free.iter().enumerate() {
                let dl: Complex<f64> = match j {
                    0 => -(2.0 * p[1] * s + 2.0 * p[0]) / dd,
                    1 => -(2.0 * p[0] * s) / dd,
                    2 if shape.coupled => -(2.0 * p[3] * s + 2.0 * p[2]) / rs,
                    3 if shape.coupled => -(2.0 * p[2] * s) / rs,
                    2 | 3 => -1.0 / (s + p[j]),
                    5 | 6 if ti == 0 && shape.phi_real => 1.0 / (s + p[j]),
                    5 if ti == 0 => (2.0 * p[6] * s + 2.0 * p[5]) / nphi,
                    6 if ti == 0 => 2.0 * p[5] * s / nphi,
                    10..=12 if ti == 1 => 1.0 / (s + p[j]),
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

/// Mismatch (20/n) Σ r² of each response.
fn mismatches(targets: &[Response], k: f64, p: &P, shape: Shape) -> Vec<f64> {
    let mut r = Vec::new();
    let mut out = Vec::new();
    for ti in 0..targets.len() {
        residuals(&targets[..=ti], k, p, shape, &mut r);
        let n = targets[ti].freq.len();
        let own = &r[r.len() - 2 * n..];
        out.push(20.0 / n as f64 * own.iter().map(|x| x * x).sum::<f64>());
    }
    out
}

/// Each response's gain sign, dB gain and delay at their linear least-squares values for
/// the denominator and φ numerator of `p` (ΔG is linear in the dB gain, ΔΦ in τ).
fn init_gain_delay(targets: &mut [Response], k: f64, p: &mut P, shape: Shape) {
    let sk = k.sqrt();
    for ti in 0..targets.len() {
        let (kj, tj) = gain_delay_index(ti);
        let mut best = (f64::INFINITY, 1.0, 0.0, 0.0);
        for sign in [1.0, -1.0] {
            let mut x = *p;
            x[kj] = 0.0;
            x[tj] = 0.0;
            targets[ti].sign = Complex::new(sign, 0.0);
            let mut r = Vec::new();
            let t = &targets[..=ti];
            let n = targets[ti].freq.len();
            let own = |r: &Vec<f64>| r[r.len() - 2 * n..].to_vec();
            residuals(t, k, &x, shape, &mut r);
            let o = own(&r);
            let gain_db = (0..n).map(|i| o[2 * i]).sum::<f64>() / n as f64;
            let w = &targets[ti].freq;
            let num: f64 = (0..n)
                .map(|i| w[i] * (o[2 * i + 1] / sk).to_radians())
                .sum();
            let den: f64 = w.iter().map(|w| w * w).sum();
            x[kj] = gain_db;
            x[tj] = (-num / den).clamp(0.0, 1.0);
            residuals(t, k, &x, shape, &mut r);
            let cost: f64 = own(&r).iter().map(|v| v * v).sum();
            if cost < best.0 {
                best = (cost, sign, x[kj], x[tj]);
            }
        }
        targets[ti].sign = Complex::new(best.1, 0.0);
        p[kj] = best.2;
        p[tj] = best.3;
    }
}

/// Fit the lateral-directional equivalent system to `targets` (from [`lateral_targets`]).
pub fn fit_lateral(targets: &LateralTargets, opts: &Options) -> Result<LateralFit, LoesError> {
    let with_beta = targets.responses.len() > 1;
    let k = opts.phase_weight;
    let (wlo, whi) = (opts.freq_min, opts.freq_max);
    let nb = if with_beta {
        targets.beta_start.len().min(3)
    } else {
        0
    };
    let mut free: Vec<usize> = (0..8).collect();
    if with_beta {
        free.extend([8, 9]);
        free.extend(10..10 + nb);
    }
    let b = 10.0 * whi;
    let lower_all: P = [
        wlo / 10.0,
        -0.9,
        wlo / 100.0,
        -whi,
        -400.0,
        wlo / 10.0,
        -0.9,
        0.0,
        -400.0,
        0.0,
        -b,
        -b,
        -b,
    ];
    let upper_all: P = [
        whi * 10.0,
        10.0,
        whi * 10.0,
        whi,
        400.0,
        whi * 10.0,
        10.0,
        1.0,
        400.0,
        1.0,
        b,
        b,
        b,
    ];
    let typical_all: P = [
        1.0, 0.1, 0.1, 0.01, 1.0, 1.0, 0.1, 0.01, 1.0, 0.01, 0.1, 0.1, 0.1,
    ];
    let pick = |v: &P| free.iter().map(|&j| v[j]).collect::<Vec<f64>>();
    // The coupled form: ω_RS like ω_d, ζ_RS up to 1 (beyond, the separate form's two roots);
    // real φ zeros of either sign, as the β factors.
    let bounds = |shape: Shape| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut lo, mut hi, mut ty) = (lower_all, upper_all, typical_all);
        if shape.coupled {
            (lo[2], hi[2], ty[2]) = (wlo / 10.0, whi * 10.0, 1.0);
            (lo[3], hi[3], ty[3]) = (-0.9, 1.0, 0.1);
        }
        if shape.phi_real {
            (lo[5], hi[5], ty[5]) = (-b, b, 1.0);
            (lo[6], hi[6], ty[6]) = (-b, b, 1.0);
        }
        (pick(&lo), pick(&hi), pick(&ty))
    };
    let mut work = targets.responses.clone();
    let mut best: Option<(P, lm::Outcome, Vec<Complex<f64>>, Shape)> = None;
    let starts = targets.starts.iter().map(|st| (st, false));
    let coupled_starts = targets.coupled_starts.iter().map(|st| (st, true));
    let phi_forms: &[bool] = if targets.phi_real_start.is_some() {
        &[false, true]
    } else {
        &[false]
    };
    let runs = starts.chain(coupled_starts).flat_map(|(st, coupled)| {
        phi_forms
            .iter()
            .map(move |&phi_real| (st, coupled, phi_real))
    });
    for (st, coupled, phi_real) in runs {
        let shape = Shape {
            nb,
            coupled,
            phi_real,
        };
        let (lower, upper, typical) = bounds(shape);
        let (n1, n2) = match (phi_real, targets.phi_real_start) {
            (true, Some([a, b])) => (a, b),
            _ => (st[4], st[5]),
        };
        let mut p: P = [
            st[0], st[1], st[2], st[3], 0.0, n1, n2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        p[10..10 + nb].copy_from_slice(&targets.beta_start[..nb]);
        init_gain_delay(&mut work, k, &mut p, shape);
        let full = |x: &[f64]| {
            let mut f = p;
            for (u, &j) in free.iter().enumerate() {
                f[j] = x[u];
            }
            f
        };
        let tg = &work;
        let res = |x: &[f64], out: &mut Vec<f64>| residuals(tg, k, &full(x), shape, out);
        let jac = |x: &[f64], out: &mut DMatrix<f64>| jacobian(tg, k, &full(x), shape, &free, out);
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
        if best.as_ref().is_none_or(|(_, b, _, _)| o.sum_sq < b.sum_sq) {
            best = Some((pf, o, work.iter().map(|t| t.sign).collect(), shape));
        }
    }
    let (p, outcome, signs, shape) =
        best.ok_or_else(|| LoesError::Band("no starting point".into()))?;
    let (coupled, phi_real) = (shape.coupled, shape.phi_real);
    let (lower, upper, _) = bounds(shape);
    for (t, s) in work.iter_mut().zip(signs) {
        t.sign = s;
    }
    let ms = mismatches(&work, k, &p, shape);
    let total: f64 = ms.iter().sum();
    let value = |j: usize| -> f64 {
        match j {
            4 => work[0].sign.re * 10f64.powf(p[4] / 20.0),
            8 => work[1].sign.re * 10f64.powf(p[8] / 20.0),
            _ => p[j],
        }
    };
    let sensitivities = free
        .iter()
        .map(|&j| {
            let at = |f: f64| {
                let mut x = p;
                x[j] = if matches!(j, 4 | 8) {
                    p[j] + 20.0 * f.log10()
                } else {
                    p[j] * f
                };
                mismatches(&work, k, &x, shape).iter().sum::<f64>() - total
            };
            Sensitivity {
                parameter: name(j, shape),
                value: value(j),
                plus_10pct: at(1.1),
                minus_10pct: at(0.9),
            }
        })
        .collect();
    let mut warnings = Vec::new();
    if total > MISMATCH_GOOD {
        warnings.push(format!(
            "mismatch {total:.3} is above {MISMATCH_GOOD}, the usual limit of a good match: \
             the equivalent system may not represent the high-order response"
        ));
    }
    for (u, &j) in free.iter().enumerate() {
        let x = p[j];
        if (x <= lower[u] || x >= upper[u]) && !matches!(j, 7 | 9) {
            warnings.push(format!("{} ended on its bound ({x})", name(j, shape)));
        }
    }
    // The classical φ numerator is a complex pair near the Dutch roll; real zeros mean the
    // roll-rate response is not of the classical form, and 1/T_R need not be any high-order
    // root (the yaw-damped A-4: p creeps up for 12 s and the fit's 1/T_R is that creep).
    if phi_real || p[6] >= 1.0 {
        let roll = if coupled {
            format!(
                "the roll-spiral pair (wn_rs = {:.4}, zeta_rs = {:.4}) is the equivalent one",
                p[2], p[3]
            )
        } else {
            format!("1/T_R = {:.4} is the equivalent roll root", p[2])
        };
        let what = if phi_real {
            let rhp = if p[5].min(p[6]) < 0.0 {
                ", one in the right half-plane"
            } else {
                ""
            };
            format!(
                "the phi numerator has real zeros (s = {:.4}, {:.4}{rhp})",
                -p[5], -p[6]
            )
        } else {
            format!(
                "zeta_phi = {:.4} >= 1: the phi numerator has real zeros",
                p[6]
            )
        };
        warnings.push(format!(
            "{what}, not the classical complex pair, so the roll-rate response is not of the \
             classical form; {roll}, not necessarily a high-order one (compare the high-order \
             modes and the step response of p)"
        ));
    }
    let fit = LateralFit {
        aileron: work[0].input.clone(),
        rudder: work.get(1).map(|t| t.input.clone()),
        parameters: LateralParameters {
            wn_d: p[0],
            zeta_d: p[1],
            one_over_t_r: (!coupled).then_some(p[2]),
            one_over_t_s: (!coupled).then_some(p[3]),
            wn_rs: coupled.then_some(p[2]),
            zeta_rs: coupled.then_some(p[3]),
            k_phi: value(4),
            wn_phi: (!phi_real).then_some(p[5]),
            zeta_phi: (!phi_real).then_some(p[6]),
            one_over_t_phi: if phi_real {
                vec![p[5], p[6]]
            } else {
                Vec::new()
            },
            tau_p_s: p[7],
            k_beta: with_beta.then(|| value(8)),
            tau_beta_s: with_beta.then_some(p[9]),
            one_over_t_beta: p[10..10 + nb].to_vec(),
            beta_zeros: targets.beta_zeros.clone(),
        },
        mismatch: total,
        mismatch_p: ms[0],
        mismatch_beta: ms.get(1).copied(),
        sensitivities,
        stop: outcome.stop,
        iterations: outcome.iterations,
        starts: (targets.starts.len() + targets.coupled_starts.len()) * phi_forms.len(),
        freq: work[0].freq.clone(),
        phase_weight: k,
        high_order_poles: work[0].poles.clone(),
        warnings,
    };
    if outcome.stop.converged() {
        Ok(fit)
    } else {
        Err(LoesError::LateralNotConverged { fit: Box::new(fit) })
    }
}

/// The high-order and fitted Bode curves of each response (high dB, high deg, fit dB, fit
/// deg), as [`super::overlay`].
pub fn overlay_lateral(targets: &LateralTargets, fit: &LateralFit) -> Vec<[Vec<f64>; 4]> {
    let q = &fit.parameters;
    let db = |k: f64| 20.0 * k.abs().log10();
    let shape = Shape {
        nb: q.one_over_t_beta.len(),
        coupled: q.wn_rs.is_some(),
        phi_real: q.wn_phi.is_none(),
    };
    let full: P = [
        q.wn_d,
        q.zeta_d,
        q.one_over_t_r.or(q.wn_rs).unwrap_or(0.0),
        q.one_over_t_s.or(q.zeta_rs).unwrap_or(0.0),
        db(q.k_phi),
        q.wn_phi
            .or(q.one_over_t_phi.first().copied())
            .unwrap_or(0.0),
        q.zeta_phi
            .or(q.one_over_t_phi.get(1).copied())
            .unwrap_or(0.0),
        q.tau_p_s,
        q.k_beta.map_or(0.0, db),
        q.tau_beta_s.unwrap_or(0.0),
        q.one_over_t_beta.first().copied().unwrap_or(0.0),
        q.one_over_t_beta.get(1).copied().unwrap_or(0.0),
        q.one_over_t_beta.get(2).copied().unwrap_or(0.0),
    ];
    let mut work = targets.responses.clone();
    work[0].sign = Complex::new(q.k_phi.signum(), 0.0);
    if let (Some(t), Some(k)) = (work.get_mut(1), q.k_beta) {
        t.sign = Complex::new(k.signum(), 0.0);
    }
    let mut r = Vec::new();
    residuals(&work, fit.phase_weight, &full, shape, &mut r);
    let sk = fit.phase_weight.sqrt();
    let mut row = 0;
    work.iter()
        .map(|t| {
            let mut out: [Vec<f64>; 4] = Default::default();
            for i in 0..t.freq.len() {
                out[0].push(t.high_db[i]);
                out[1].push(t.high_deg[i]);
                out[2].push(t.high_db[i] - r[row]);
                out[3].push(t.high_deg[i] - r[row + 1] / sk);
                row += 2;
            }
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn response(zeros: bool) -> Response {
        let freq = vec![0.2, 0.7, 2.0, 5.0, 9.0];
        Response {
            is_q: false,
            input: "aileron".into(),
            output: "p".into(),
            freq: freq.clone(),
            high: freq
                .iter()
                .map(|&w: &f64| Complex::from_polar(1.0 / (1.0 + w), -0.3 * w - 0.2))
                .collect(),
            high_db: vec![0.0; 5],
            high_deg: vec![0.0; 5],
            fixed: freq
                .iter()
                .map(|&w| {
                    if zeros {
                        Complex::new(1.0, 0.1 * w)
                    } else {
                        Complex::new(0.0, w)
                    }
                })
                .collect(),
            sign: Complex::new(-1.0, 0.0),
            starts: Vec::new(),
            fixed_poles: Vec::new(),
            poles: Vec::new(),
        }
    }

    /// The analytic Jacobian is the derivative of the residuals (central differences), in
    /// both roll–spiral forms.
    #[test]
    fn the_lateral_jacobian_matches_central_differences() {
        let targets = [response(false), response(true)];
        for (coupled, phi_real) in [(false, false), (true, false), (false, true)] {
            let shape = Shape {
                nb: 3,
                coupled,
                phi_real,
            };
            let p: P = [
                3.7,
                0.1,
                1.8,
                if coupled { 0.3 } else { 0.02 },
                25.0,
                4.4,
                0.12,
                0.05,
                -30.0,
                0.03,
                -22.0,
                3.7,
                0.25,
            ];
            let free: Vec<usize> = (0..N).collect();
            let m = 4 * 5;
            let mut jac = DMatrix::<f64>::zeros(m, N);
            let k = super::super::PHASE_WEIGHT;
            jacobian(&targets, k, &p, shape, &free, &mut jac);
            let (mut rp, mut rm) = (Vec::new(), Vec::new());
            let scale = jac.amax();
            for j in 0..N {
                let h = 1e-6 * p[j].abs().max(1e-3);
                let (mut a, mut b) = (p, p);
                a[j] += h;
                b[j] -= h;
                residuals(&targets, k, &a, shape, &mut rp);
                residuals(&targets, k, &b, shape, &mut rm);
                for i in 0..m {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    assert!(
                        (fd - jac[(i, j)]).abs() <= 1e-6 * scale,
                        "{shape:?}, row {i}, {}: analytic {}, differences {fd}",
                        name(j, shape),
                        jac[(i, j)]
                    );
                }
            }
        }
    }
}
