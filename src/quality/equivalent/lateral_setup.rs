//! The high-order responses of a lateral-directional equivalent system ([`super::lateral`]):
//! p/δ_a and β/δ_r of a model on the fit grid, the β zeros held at the airframe's, and the
//! starts from the model's poles.

use nalgebra::Complex;

use super::setup::Response;
use super::{LoesError, Options};
use crate::modes::Root;
use crate::state_space::StateSpace;
use crate::transfer::{self, OutputContext, TransferFunction, freq};

/// The high-order responses of a lateral fit and where to start.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralTargets {
    /// p/δ_a, then β/δ_r when fitted (`fixed` holds s, resp. Π(s − z_β) at each jω).
    pub responses: Vec<Response>,
    /// Starts (ω_d, ζ_d, 1/T_R, 1/T_S, ω_φ, ζ_φ).
    pub starts: Vec<[f64; 6]>,
    /// Starts of the coupled roll–spiral form (ω_d, ζ_d, ω_RS, ζ_RS, ω_φ, ζ_φ): each
    /// oscillatory pair in the band as the Dutch roll with each slower one as the roll–spiral.
    pub coupled_starts: Vec<[f64; 6]>,
    /// Start of the φ numerator as two real factors (1/T_φ1, 1/T_φ2): the two real zeros of
    /// p/δ_a besides the origin nearest the Dutch roll in magnitude, when it has two.
    pub phi_real_start: Option<[f64; 2]>,
    /// The β numerator's zeros held at the airframe's (beyond the band, or complex).
    pub beta_zeros: Vec<Root>,
    /// Starting values of the fitted 1/T_βi (the airframe's real zeros, negated).
    pub beta_start: Vec<f64>,
}

/// p/δ_a (from `aileron`) and, with `rudder`, β/δ_r of a model (time in s).
pub fn lateral_functions(
    ss: &StateSpace,
    aileron: &str,
    rudder: Option<&str>,
    ctx: &OutputContext,
) -> Result<(TransferFunction, Option<TransferFunction>), LoesError> {
    if ss.time_unit != "s" {
        return Err(LoesError::Invalid(format!(
            "the {} model's time is in {}: an equivalent system needs a dimensional model",
            ss.name, ss.time_unit
        )));
    }
    let one = |input: &str, output: &str| -> Result<TransferFunction, LoesError> {
        let j = transfer::select_inputs(ss, &[input.to_string()])?[0];
        let o = transfer::output(ss, output, ctx)?;
        let set = transfer::transfer_functions(ss, &[j], &[o], &transfer::Options::default())?;
        let f = set.functions.into_iter().next().expect("one function");
        match &f.identically_zero {
            Some(why) => Err(LoesError::NoPath {
                input: input.into(),
                output: output.into(),
                why: why.clone(),
            }),
            None => Ok(f),
        }
    };
    let p = one(aileron, "p")?;
    let beta = rudder.map(|r| one(r, "beta")).transpose()?;
    Ok((p, beta))
}

/// The responses p/δ_a (and β/δ_r) on the grid of `opts`, the β zeros `beta_zeros` held,
/// and the starts from the poles of p/δ_a.
pub fn lateral_targets(
    p: &TransferFunction,
    beta: Option<&TransferFunction>,
    beta_zeros: &[Complex<f64>],
    opts: &Options,
) -> Result<LateralTargets, LoesError> {
    let grid = freq::log_grid(opts.freq_min, opts.freq_max, opts.points)
        .map_err(|e| LoesError::Band(format!("--frequencies/--points: {e}")))?;
    let (wlo, whi) = (opts.freq_min, opts.freq_max);
    let poles: Vec<Complex<f64>> = p
        .poles
        .iter()
        .map(|r| r.complex())
        .filter(|z| z.norm() > 0.0)
        .collect();
    let dutch: Vec<(f64, f64)> = poles
        .iter()
        .filter(|z| z.im > 0.0 && z.norm() >= wlo && z.norm() <= whi)
        .map(|z| (z.norm(), (-z.re / z.norm()).clamp(-0.5, 5.0)))
        .take(3)
        .collect();
    if dutch.is_empty() {
        let mags: Vec<String> = poles
            .iter()
            .filter(|z| z.im > 0.0)
            .map(|z| format!("{:.4}", z.norm()))
            .collect();
        return Err(LoesError::Band(format!(
            "the frequency range {wlo}-{whi} rad/s holds no Dutch roll of p/{}: the model's \
             oscillatory poles have |lambda| = {} rad/s; choose a range that contains the \
             Dutch roll",
            p.input.name,
            if mags.is_empty() {
                "none".to_string()
            } else {
                mags.join(", ")
            }
        )));
    }
    let mut reals: Vec<f64> = poles
        .iter()
        .filter(|z| z.im == 0.0)
        .map(|z| -z.re)
        .collect();
    reals.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let spiral = reals
        .first()
        .copied()
        .unwrap_or(wlo / 10.0)
        .clamp(-whi, whi);
    let mut rolls: Vec<f64> = reals
        .iter()
        .skip(1)
        .copied()
        .filter(|a| *a > 0.0 && *a <= 10.0 * whi)
        .take(3)
        .collect();
    if rolls.is_empty() {
        rolls.push((wlo * whi).sqrt());
    }
    let zeros: Vec<Complex<f64>> = p
        .zeros
        .iter()
        .map(|r| r.complex())
        .filter(|z| z.im > 0.0)
        .collect();
    let mut starts = Vec::new();
    let mut coupled_starts = Vec::new();
    for &(wd, zd) in &dutch {
        let (wphi, zphi) = zeros
            .iter()
            .min_by(|a, b| (a.norm() - wd).abs().total_cmp(&(b.norm() - wd).abs()))
            .map_or((wd, zd), |z| {
                (z.norm(), (-z.re / z.norm()).clamp(-0.5, 5.0))
            });
        for &roll in &rolls {
            starts.push([wd, zd, roll, spiral, wphi, zphi]);
        }
        for &(wrs, zrs) in dutch.iter().filter(|(w, _)| *w < wd) {
            coupled_starts.push([wd, zd, wrs, zrs.min(0.99), wphi, zphi]);
        }
    }
    starts.truncate(6);
    coupled_starts.truncate(3);
    let wd0 = dutch[0].0;
    let mut real_zeros: Vec<f64> = p
        .zeros
        .iter()
        .map(|r| r.complex())
        .filter(|z| z.im == 0.0 && z.re != 0.0)
        .map(|z| -z.re)
        .collect();
    real_zeros.sort_by(|a, b| (a.abs() - wd0).abs().total_cmp(&(b.abs() - wd0).abs()));
    let phi_real_start = (real_zeros.len() >= 2).then(|| [real_zeros[0], real_zeros[1]]);
    // Held: complex, beyond the band, or past the three fitted factors.
    let real_in_band: Vec<Complex<f64>> = beta_zeros
        .iter()
        .copied()
        .filter(|z| z.im == 0.0 && z.norm() <= whi)
        .take(3)
        .collect();
    let held = |z: &Complex<f64>| !real_in_band.contains(z);
    let make =
        |f: &TransferFunction, zeros: Option<&[Complex<f64>]>| -> Result<Response, LoesError> {
            let fixed = grid
                .iter()
                .map(|&w| {
                    let s = Complex::new(0.0, w);
                    zeros.map_or(s, |z| z.iter().filter(|z| held(z)).map(|z| s - z).product())
                })
                .collect();
            Response::on_grid(f, &grid, fixed)
        };
    let mut responses = vec![make(p, None)?];
    if let Some(b) = beta {
        responses.push(make(b, Some(beta_zeros))?);
    }
    Ok(LateralTargets {
        responses,
        starts,
        coupled_starts,
        phi_real_start,
        beta_zeros: if beta.is_some() {
            beta_zeros
                .iter()
                .filter(|z| held(z))
                .map(|&z| Root::from(z))
                .collect()
        } else {
            Vec::new()
        },
        beta_start: if beta.is_some() {
            beta_zeros
                .iter()
                .filter(|z| !held(z))
                .map(|z| -z.re)
                .collect()
        } else {
            Vec::new()
        },
    })
}
