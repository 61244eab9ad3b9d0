//! Gain and phase margins of a loop L(s) = k g(s) under negative feedback, found from the
//! transfer function itself over all frequencies, not from a sampled grid:
//!
//! * gain crossovers |L(jω)| = 1 are the positive real roots x = ω² of
//!   k²K² Π|jω − z|² − Π|jω − p|² = 0, a real polynomial in ω² built factor by factor
//!   (x + r² for a real root, x² + 2(a² − b²)x + (a² + b²)² for a pair a ± jb);
//! * phase crossovers ∠L = ±180° are the positive real roots of Im n(jω) d(−jω) = 0
//!   (an odd polynomial in ω, so a polynomial in ω²) where Re L(jω) < 0.
//!
//! Both are solved in a frequency scaled by the geometric mean of the root magnitudes, each
//! candidate is refined by bisection on the factored |L| or ∠L and kept only if it is a
//! crossing there. A log grid over the requested range (200 points per decade) is searched as
//! well, as a safety net for polynomials too ill-conditioned to root; the two lists are merged.

use nalgebra::Complex;
use serde::Serialize;

use super::freq::{check, log_grid, mag_phase};
use super::{TransferError, TransferFunction, poly};
use crate::modes::Root;
use crate::state_space::Signal;

/// A gain or phase crossover of the loop L = k g.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossover {
    /// `gain` (|L| = 1) or `phase` (∠L = −180° mod 360°).
    pub kind: String,
    /// Frequency (rad per time unit).
    pub freq: f64,
    /// Phase margin 180° + ∠L wrapped to (−180°, 180°] at a gain crossover; gain margin
    /// −20 log₁₀|L| (dB) at a phase crossover.
    pub margin: f64,
}

/// Stability margins of L = k g.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margins {
    /// The input.
    pub input: Signal,
    /// The output.
    pub output: Signal,
    /// Loop gain k.
    pub loop_gain: f64,
    /// Smallest |gain margin| (dB) over the phase crossovers.
    pub gain_margin_db: Option<f64>,
    /// Its frequency.
    pub phase_crossover: Option<f64>,
    /// Smallest |phase margin| (deg) over the gain crossovers.
    pub phase_margin_deg: Option<f64>,
    /// Its frequency.
    pub gain_crossover: Option<f64>,
    /// Every crossover found, by frequency.
    pub crossovers: Vec<Crossover>,
    /// Closed-loop stability by eigenvalues and by the Nyquist criterion
    /// ([`super::nyquist`]), when the caller had the state-space model to form it.
    pub stability: Option<super::nyquist::LoopStability>,
}

fn wrap180(x: f64) -> f64 {
    let y = x - 360.0 * ((x + 180.0) / 360.0).floor();
    if y == -180.0 { 180.0 } else { y }
}

/// Most frequencies of the safety-net grid: 200 per decade over 100 decades. A wider range
/// (poles from 1e-311 to 1e9 give 320 decades) is searched more coarsely, so that the
/// cost stays bounded (at [`super::freq::MAX_POINTS`] one call took seconds).
pub const MARGIN_POINTS: usize = 20_000;

/// Margins of the loop L(s) = k g(s) under negative feedback: every crossover over all
/// frequencies (module docs), plus any the grid over [`min`, `max`] finds; each refined by
/// bisection in log ω to 1e-13.
pub fn margins(f: &TransferFunction, k: f64, min: f64, max: f64) -> Result<Margins, TransferError> {
    check(f)?;
    if !k.is_finite() || k == 0.0 {
        return Err(TransferError::Invalid(format!(
            "loop gain {k} must be finite and non-zero"
        )));
    }
    let db = |w: f64| mag_phase(f, k, w).0;
    let ph = |w: f64| mag_phase(f, k, w).1.to_degrees();
    let mut crossovers = Vec::new();
    let gain_at = |w: f64| Crossover {
        kind: "gain".to_string(),
        freq: w,
        margin: wrap180(180.0 + ph(w)),
    };
    let phase_at = |w: f64| Crossover {
        kind: "phase".to_string(),
        freq: w,
        margin: -db(w),
    };
    // From the transfer function: candidates refined and checked on the factored form.
    for w in gain_candidates(f, k) {
        if let Some(w) = refine(&db, w, 1e-6) {
            crossovers.push(gain_at(w));
        }
    }
    for w in phase_candidates(f) {
        // Im L = 0 also where ∠L ≡ 0 (mod 360°): keep the negative real axis only.
        let off = wrap180(ph(w) - 180.0);
        if off.abs() >= 90.0 {
            continue;
        }
        let target = ph(w) - off;
        if let Some(w) = refine(&|w| ph(w) - target, w, 1e-6) {
            crossovers.push(phase_at(w));
        }
    }
    // The grid over the plotted range, as a safety net.
    let decades = (max / min).log10();
    let points = ((200.0 * decades).ceil() as usize).clamp(2, MARGIN_POINTS);
    let grid = log_grid(min, max, points)?;
    // Odd multiples of 180°: index of the band (φ + 180)/360 changes across a crossing.
    let band = |w: f64| ((ph(w) + 180.0) / 360.0).floor();
    for pair in grid.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if (db(a) > 0.0) != (db(b) > 0.0) {
            crossovers.push(gain_at(bisect(&db, a, b)));
        }
        let (ba, bb) = (band(a), band(b));
        if ba != bb {
            // Target the odd multiple of 180° between the two bands.
            let target = 360.0 * ba.max(bb) - 180.0;
            crossovers.push(phase_at(bisect(&|w| ph(w) - target, a, b)));
        }
    }
    // A crossover refined onto ω → 0 or with an infinite margin (|g| → 0 there) is no
    // crossover of a finite loop.
    crossovers.retain(|c| c.freq > 0.0 && c.freq.is_finite() && c.margin.is_finite());
    crossovers.sort_by(|x, y| x.freq.total_cmp(&y.freq).then(x.kind.cmp(&y.kind)));
    crossovers.dedup_by(|x, y| x.kind == y.kind && (x.freq / y.freq - 1.0).abs() <= 1e-8);
    let best = |kind: &str| {
        crossovers
            .iter()
            .filter(|c| c.kind == kind)
            .min_by(|x, y| x.margin.abs().total_cmp(&y.margin.abs()))
            .map(|c| (c.margin, c.freq))
    };
    let gm = best("phase");
    let pm = best("gain");
    Ok(Margins {
        input: f.input.clone(),
        output: f.output.clone(),
        loop_gain: k,
        gain_margin_db: gm.map(|x| x.0),
        phase_crossover: gm.map(|x| x.1),
        phase_margin_deg: pm.map(|x| x.0),
        gain_crossover: pm.map(|x| x.1),
        crossovers,
        stability: None,
    })
}

/// Bisection in log ω of a sign change of `g` on [a, b], to a relative width of 1e-13.
pub(super) fn bisect(g: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    for _ in 0..200 {
        let m = (a * b).sqrt();
        if (g(m) > 0.0) == (ga > 0.0) {
            a = m;
        } else {
            b = m;
        }
        if b / a - 1.0 < 1e-13 {
            break;
        }
    }
    (a * b).sqrt()
}

/// The crossing of `g` nearest the candidate `w`: the narrowest bracket [w(1 − δ), w(1 + δ)]
/// with a sign change (δ from 1e-12 to 1e-3, so a neighbouring crossing is not taken),
/// bisected; or `w` itself when `g` only touches zero there (|g(w)| ≤ `touch`).
pub(super) fn refine(g: &dyn Fn(f64) -> f64, w: f64, touch: f64) -> Option<f64> {
    if !(w.is_finite() && w > 0.0) {
        return None;
    }
    for delta in [1e-12, 1e-10, 1e-8, 1e-6, 1e-5, 1e-4, 1e-3] {
        let (a, b) = (w * (1.0 - delta), w * (1.0 + delta));
        let (ga, gb) = (g(a), g(b));
        if ga.is_finite() && gb.is_finite() && (ga > 0.0) != (gb > 0.0) {
            return Some(bisect(g, a, b));
        }
    }
    (g(w).abs() <= touch).then_some(w)
}

/// Geometric mean of the non-zero root magnitudes (1 without any): the frequency scale
/// that keeps the polynomials' coefficients near 1.
pub(super) fn frequency_scale(f: &TransferFunction) -> f64 {
    let logs: Vec<f64> = f
        .zeros
        .iter()
        .chain(&f.poles)
        .map(|r| r.complex().norm())
        .filter(|m| *m > 0.0 && m.is_finite())
        .map(f64::ln)
        .collect();
    if logs.is_empty() {
        1.0
    } else {
        (logs.iter().sum::<f64>() / logs.len() as f64).exp()
    }
}

/// Whether every complex root has its conjugate (Im > 0 and Im < 0 counts agree), as the
/// factor-by-factor polynomials need.
pub(super) fn paired(roots: &[Root]) -> bool {
    let up = roots.iter().filter(|r| r.im > 0.0).count();
    let down = roots.iter().filter(|r| r.im < 0.0).count();
    up == down
}

/// Π |jω − r/ω_s|² as a polynomial in x = (ω/ω_s)², descending powers.
fn squared_magnitude(roots: &[Root], scale: f64) -> Vec<f64> {
    let mut p = vec![1.0];
    for r in roots {
        let (a, b) = (r.re / scale, r.im / scale);
        if b > 0.0 {
            p = poly::mul(&p, &[1.0, 2.0 * (a * a - b * b), (a * a + b * b).powi(2)]);
        } else if b == 0.0 {
            p = poly::mul(&p, &[1.0, a * a]);
        }
    }
    p
}

/// The positive real roots x of a polynomial, within a relative imaginary part of 1e-6
/// (a double root, where |L| or ∠L only touches its value, splits by about √ε).
pub(super) fn positive_real_roots(p: &[f64]) -> Vec<f64> {
    if p.iter().any(|c| !c.is_finite()) || p.iter().all(|c| *c == 0.0) {
        return Vec::new();
    }
    poly::roots(p)
        .unwrap_or_default()
        .into_iter()
        .filter(|x: &Complex<f64>| x.re > 0.0 && x.im.abs() <= 1e-6 * x.norm())
        .map(|x| x.re)
        .collect()
}

/// Candidate gain-crossover frequencies: ω with k²K² Π|jω − z|² = Π|jω − p|².
pub(super) fn gain_candidates(f: &TransferFunction, k: f64) -> Vec<f64> {
    if !paired(&f.zeros) || !paired(&f.poles) {
        return Vec::new();
    }
    let scale = frequency_scale(f);
    let n = squared_magnitude(&f.zeros, scale);
    let d = squared_magnitude(&f.poles, scale);
    // |L(jω)|² = c N(x)/D(x), c = k²K² ω_s^(2(n_z − n_p)), taken in logarithms.
    let log_c = 2.0 * (k * f.gain).abs().log10()
        + 2.0 * (f.zeros.len() as f64 - f.poles.len() as f64) * scale.log10();
    let (cn, cd) = if log_c >= 0.0 {
        (1.0, 10f64.powf(-log_c))
    } else {
        (10f64.powf(log_c), 1.0)
    };
    let len = n.len().max(d.len());
    let at = |p: &[f64], i: usize| {
        let pad = len - p.len();
        if i < pad { 0.0 } else { p[i - pad] }
    };
    let p: Vec<f64> = (0..len).map(|i| cn * at(&n, i) - cd * at(&d, i)).collect();
    positive_real_roots(&p)
        .into_iter()
        .map(|x| scale * x.sqrt())
        .collect()
}

/// M(s) = Π(s − z_i/c) Π(s + p_j/c), the zeros and the mirrored poles of `f` scaled by its
/// frequency scale c, with c (descending coefficients): arg n(jω) d(−jω) = arg M(jω/c), so
/// a phase condition on `f` is one on the real and imaginary parts of M. `None` when a
/// root has no conjugate (M's coefficients would not be real).
pub(super) fn mirrored_polynomial(f: &TransferFunction) -> Option<(f64, Vec<f64>)> {
    let scale = frequency_scale(f);
    let roots: Vec<Complex<f64>> = f
        .zeros
        .iter()
        .map(|z| z.complex() / scale)
        .chain(f.poles.iter().map(|p| -p.complex() / scale))
        .collect();
    if !paired(&roots.iter().map(|&c| Root::from(c)).collect::<Vec<_>>()) {
        return None;
    }
    Some((scale, poly::from_roots(1.0, &roots)))
}

/// Candidate phase-crossover frequencies: ω > 0 with Im n(jω) d(−jω) = 0. With
/// m(s) = Π(s − z) Π(s + p) (∝ n(s) d(−s)) = Σ cᵢ sⁱ, Im m(jω) = ω Σₖ (−1)ᵏ c₂ₖ₊₁ ω²ᵏ.
pub(super) fn phase_candidates(f: &TransferFunction) -> Vec<f64> {
    let Some((scale, m)) = mirrored_polynomial(f) else {
        return Vec::new();
    };
    let deg = m.len() - 1;
    // Ascending coefficient of s^i is m[deg − i]; Q(y) in descending powers of y = ω².
    let odd: Vec<usize> = (1..=deg).step_by(2).collect();
    let q: Vec<f64> = odd
        .iter()
        .rev()
        .map(|&i| {
            let sign = if (i / 2) % 2 == 0 { 1.0 } else { -1.0 };
            sign * m[deg - i]
        })
        .collect();
    let big = m.iter().fold(0.0_f64, |a, c| a.max(c.abs()));
    if q.iter().all(|c| c.abs() <= 1e-14 * big) {
        // L(jω) real at every ω (e.g. 1/s²): no isolated phase crossover.
        return Vec::new();
    }
    positive_real_roots(&q)
        .into_iter()
        .map(|y| scale * y.sqrt())
        .collect()
}
