//! Pitch-attitude bandwidth and phase delay (MIL-STD-1797A App. A 4.2.1.2, the alternative
//! short-term pitch criterion after Hoh and Mitchell), from the transfer function itself:
//!
//! * ω₁₈₀: the lowest frequency above the start at which the phase is −180°;
//! * ω_BW,phase: the lowest frequency above the start at which the phase is −135° (a 45°
//!   phase margin for a pilot closing the attitude loop with a pure gain);
//! * ω_BW,gain: the frequency, below ω₁₈₀, at which the gain is 6 dB above the gain at ω₁₈₀
//!   (a 6 dB gain margin); the highest such, where the gain falls through that level;
//! * ω_BW = min(ω_BW,gain, ω_BW,phase); ω_BW,gain < ω_BW,phase is "gain-margin limited";
//! * the phase delay τ_p = −(Φ(2ω₁₈₀) + 180°)/(57.3 · 2ω₁₈₀), Φ in degrees (57.3: degrees
//!   per radian, taken exactly here).
//!
//! The phase is the continuous phase of the factored form ([`super::freq::mag_phase`]),
//! taken with the sign (and the multiple of 360°) that puts it in (−180°, 0°] at the start
//! frequency: a pitch-attitude response above the phugoid behaves like K/s there (−90°) with
//! the lead of 1/T_θ2, whatever the sign convention of the input (a trailing-edge-down
//! elevator lowers the nose: its θ/δ_e is taken with the sign −1). Crossings are the
//! positive real roots of polynomials in ω (phase: Im e^(−jθ₀) n(jω) d(−jω) = 0; gain:
//! |n(jω)|² − c²|d(jω)|² = 0), refined by bisection on the factored form and kept only where
//! the continuous phase or gain takes the value; a log grid from the start to `max` is
//! searched as well, as [`super::margins`] does. A rational model has no true delay: a
//! delay is in the model as its Padé approximation (`delay(T, ORDER)` of a control law).

use serde::Serialize;

use super::freq::{check, log_grid, mag_phase};
use super::margins::{bisect, gain_candidates, mirrored_polynomial, positive_real_roots};
use super::margins::{phase_candidates, refine};
use super::{TransferError, TransferFunction};
use crate::state_space::Signal;

/// The bandwidth criterion's numbers for one response (frequencies in rad per time unit).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bandwidth {
    /// The input.
    pub input: Signal,
    /// The output.
    pub output: Signal,
    /// The frequency the search starts at (the phugoid is below it).
    pub from: f64,
    /// The sign the response is taken with (−1 when a positive input lowers the attitude).
    pub sign: f64,
    /// ω₁₈₀, if the phase reaches −180° above `from`.
    pub omega_180: Option<f64>,
    /// Gain at ω₁₈₀ (dB).
    pub gain_180_db: Option<f64>,
    /// ω_BW,phase (phase −135°).
    pub omega_bw_phase: Option<f64>,
    /// ω_BW,gain (gain 6 dB above the gain at ω₁₈₀).
    pub omega_bw_gain: Option<f64>,
    /// ω_BW = min(ω_BW,gain, ω_BW,phase).
    pub omega_bw: Option<f64>,
    /// ω_BW,gain < ω_BW,phase.
    pub gain_limited: Option<bool>,
    /// Φ(2ω₁₈₀) (deg).
    pub phase_2w180_deg: Option<f64>,
    /// τ_p = −(Φ(2ω₁₈₀) + 180°)/(2ω₁₈₀) (time unit).
    pub phase_delay: Option<f64>,
}

/// The gain-margin level of the criterion: 6 dB.
const GAIN_MARGIN_DB: f64 = 6.0;

/// Bandwidth and phase delay of `f` (module docs), searching above `from` (> 0) with a
/// safety-net grid up to `max`.
pub fn bandwidth(f: &TransferFunction, from: f64, max: f64) -> Result<Bandwidth, TransferError> {
    check(f)?;
    if !(from.is_finite() && from > 0.0 && max.is_finite() && max > from) {
        return Err(TransferError::Invalid(format!(
            "bandwidth search from {from} to {max}: need 0 < from < max"
        )));
    }
    let raw = |w: f64| mag_phase(f, 1.0, w).1.to_degrees();
    let turns = -(raw(from) / 180.0).ceil();
    let shift = 180.0 * turns;
    let sign = if turns.rem_euclid(2.0) == 0.0 {
        1.0
    } else {
        -1.0
    };
    let ph = |w: f64| raw(w) + shift;
    let db = |w: f64| mag_phase(f, 1.0, w).0;
    let grid = search_grid(from, max)?;

    let omega_180 = phase_crossings(f, &ph, -180.0, from, &grid)
        .first()
        .copied();
    let omega_bw_phase = phase_crossings(f, &ph, -135.0, from, &grid)
        .first()
        .copied();
    let gain_180_db = omega_180.map(db);
    let omega_bw_gain = match (omega_180, gain_180_db) {
        (Some(w180), Some(g180)) => {
            let level = g180 + GAIN_MARGIN_DB;
            gain_crossings(f, &db, level, from, w180, &grid)
                .last()
                .copied()
        }
        _ => None,
    };
    let omega_bw = match (omega_bw_gain, omega_bw_phase) {
        (Some(g), Some(p)) => Some(g.min(p)),
        (g, p) => g.or(p),
    };
    let gain_limited = omega_bw_gain.zip(omega_bw_phase).map(|(g, p)| g < p);
    let phase_2w180_deg = omega_180.map(|w| ph(2.0 * w));
    let phase_delay = omega_180
        .zip(phase_2w180_deg)
        .map(|(w, p)| -(p + 180.0).to_radians() / (2.0 * w));
    Ok(Bandwidth {
        input: f.input.clone(),
        output: f.output.clone(),
        from,
        sign,
        omega_180,
        gain_180_db,
        omega_bw_phase,
        omega_bw_gain,
        omega_bw,
        gain_limited,
        phase_2w180_deg,
        phase_delay,
    })
}

/// 200 points per decade from `from` to `max` (at most [`super::margins::MARGIN_POINTS`]).
fn search_grid(from: f64, max: f64) -> Result<Vec<f64>, TransferError> {
    let decades = (max / from).log10();
    let points = ((200.0 * decades).ceil() as usize).clamp(2, super::margins::MARGIN_POINTS);
    log_grid(from, max, points)
}

/// Sorted, de-duplicated frequencies above `from` where the continuous phase `ph` equals
/// `target` (deg).
fn phase_crossings(
    f: &TransferFunction,
    ph: &dyn Fn(f64) -> f64,
    target: f64,
    from: f64,
    grid: &[f64],
) -> Vec<f64> {
    let g = |w: f64| ph(w) - target;
    let candidates = if target == -180.0 {
        phase_candidates(f)
    } else {
        angle_candidates(f, target.to_radians())
    };
    let mut found: Vec<f64> = candidates
        .into_iter()
        .filter_map(|w| refine(&g, w, 1e-6))
        .collect();
    found.extend(sign_changes(&g, grid));
    // A jump of the phase (a zero or pole on the jω axis) is no crossing.
    found.retain(|&w| w > from && g(w).abs() <= 1e-6);
    sorted(found)
}

/// Sorted frequencies in (`from`, `below`) where the gain `db` equals `level` (dB).
fn gain_crossings(
    f: &TransferFunction,
    db: &dyn Fn(f64) -> f64,
    level: f64,
    from: f64,
    below: f64,
    grid: &[f64],
) -> Vec<f64> {
    let g = |w: f64| db(w) - level;
    let mut found: Vec<f64> = gain_candidates(f, 10f64.powf(-level / 20.0))
        .into_iter()
        .filter_map(|w| refine(&g, w, 1e-9))
        .collect();
    found.extend(sign_changes(&g, grid));
    found.retain(|&w| w > from && w < below && g(w).abs() <= 1e-6);
    sorted(found)
}

/// Zeros of `g` bracketed by consecutive grid points, bisected.
fn sign_changes(g: &dyn Fn(f64) -> f64, grid: &[f64]) -> Vec<f64> {
    grid.windows(2)
        .filter(|p| (g(p[0]) > 0.0) != (g(p[1]) > 0.0))
        .map(|p| bisect(g, p[0], p[1]))
        .collect()
}

fn sorted(mut w: Vec<f64>) -> Vec<f64> {
    w.retain(|x| x.is_finite());
    w.sort_by(f64::total_cmp);
    w.dedup_by(|a, b| (*a / *b - 1.0).abs() <= 1e-8);
    w
}

/// Candidate frequencies ω > 0 at which ∠g(jω) ≡ θ₀ (mod 180°): with m(s) = Π(s − z)
/// Π(s + p) = Σ cᵢ sⁱ (∝ n(s) d(−s), so ∠g = ∠K + ∠m(jω)), the positive real roots of
/// Im e^(−jθ₀) m(jω) = Σ cᵢ sin(iπ/2 − θ₀) ωⁱ, in the frequency scaled as the margins' are.
fn angle_candidates(f: &TransferFunction, theta: f64) -> Vec<f64> {
    let Some((scale, m)) = mirrored_polynomial(f) else {
        return Vec::new();
    };
    let deg = m.len() - 1;
    let q: Vec<f64> = m
        .iter()
        .enumerate()
        .map(|(k, c)| c * ((deg - k) as f64 * std::f64::consts::FRAC_PI_2 - theta).sin())
        .collect();
    positive_real_roots(&q)
        .into_iter()
        .map(|x| scale * x)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::Root;
    use crate::state_space::{Signal, SignalKind};

    /// g = k/(s (s + 1)(s + 10)) as a [`TransferFunction`].
    fn third_order(k: f64) -> TransferFunction {
        let sig = |n: &str| Signal {
            name: n.into(),
            unit: "1".into(),
            kind: SignalKind::Other,
        };
        let poles: Vec<Root> = [0.0, -1.0, -10.0]
            .iter()
            .map(|&r| Root::from(nalgebra::Complex::new(r, 0.0)))
            .collect();
        TransferFunction {
            input: sig("u"),
            output: sig("y"),
            output_definition: "y".into(),
            numerator: vec![k],
            denominator: vec![1.0, 11.0, 10.0, 0.0],
            gain: k,
            relative_degree: Some(3),
            zeros: vec![],
            poles,
            dc_gain: None,
            integrators: 1,
            cancellations: vec![],
            identically_zero: None,
        }
    }

    /// The closed forms of g = 1/(s (s + 1)(s + 10)): ∠g = −90° − atan ω − atan(ω/10), so
    /// ω₁₈₀ = √10 and −135° at 0.1ω² + 1.1ω − 1 = 0; |g|² = 1/(ω²(1 + ω²)(100 + ω²)).
    #[test]
    fn third_order_closed_forms() {
        for k in [1.0, -3.0] {
            let b = bandwidth(&third_order(k), 0.01, 1000.0).unwrap();
            assert_eq!(b.sign, k.signum());
            let w180 = b.omega_180.unwrap();
            assert!((w180 - 10f64.sqrt()).abs() < 1e-12, "{w180}");
            let wp = (-1.1 + (1.21f64 + 0.4).sqrt()) / 0.2;
            assert!((b.omega_bw_phase.unwrap() - wp).abs() < 1e-12);
            let mag2 = |w: f64| k * k / (w * w * (1.0 + w * w) * (100.0 + w * w));
            let g180 = 10.0 * mag2(w180).log10();
            assert!((b.gain_180_db.unwrap() - g180).abs() < 1e-10);
            let wg = b.omega_bw_gain.unwrap();
            assert!((10.0 * mag2(wg).log10() - g180 - 6.0).abs() < 1e-9);
            assert!(wp < wg && wg < w180, "{wp} {wg} {w180}");
            assert_eq!(b.omega_bw, b.omega_bw_phase);
            assert_eq!(b.gain_limited, Some(false));
            let w2 = 2.0 * w180;
            let phi = -90.0 - w2.atan().to_degrees() - (w2 / 10.0).atan().to_degrees();
            assert!((b.phase_2w180_deg.unwrap() - phi).abs() < 1e-9);
            let tau = -(phi + 180.0).to_radians() / w2;
            assert!((b.phase_delay.unwrap() - tau).abs() < 1e-12);
        }
    }

    /// A response whose phase never reaches −180° (relative degree 2 and minimum phase) has
    /// no ω₁₈₀, no gain bandwidth and no phase delay: ω_BW is the phase bandwidth.
    #[test]
    fn no_phase_crossover_means_phase_bandwidth_only() {
        let mut g = third_order(1.0);
        g.poles.truncate(2);
        g.denominator = vec![1.0, 1.0, 0.0];
        let b = bandwidth(&g, 0.01, 1000.0).unwrap();
        assert_eq!(b.omega_180, None);
        assert_eq!(b.phase_delay, None);
        // −90° − atan ω = −135° at ω = 1.
        assert!((b.omega_bw_phase.unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(b.omega_bw, b.omega_bw_phase);
        assert!(bandwidth(&g, 0.0, 10.0).is_err());
    }
}
