//! The high-order responses an equivalent system is fitted to: q/δ and n_z/δ of a linear
//! model on the frequency grid, the fixed phugoid factors, and the starting points taken
//! from the model's dominant (non-phugoid) poles.

use nalgebra::Complex;

use super::{LoesError, Options};
use crate::modes::{self, ModeKind, Root};
use crate::state_space::StateSpace;
use crate::transfer::{self, OutputContext, TransferFunction, freq};

/// One high-order response on the fit grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Whether this is q/δ (else n_z/δ).
    pub is_q: bool,
    /// Input name.
    pub input: String,
    /// Output name.
    pub output: String,
    /// Frequencies (rad/s).
    pub freq: Vec<f64>,
    /// H(jω).
    pub high: Vec<Complex<f64>>,
    /// 20 log₁₀|H| (dB).
    pub high_db: Vec<f64>,
    /// ∠H unwrapped (deg).
    pub high_deg: Vec<f64>,
    /// The fixed low-frequency factor Π(jω − z_low)/Π(jω − λ_ph) at each frequency.
    pub fixed: Vec<Complex<f64>>,
    /// Sign of the fitted gain (±1), chosen by the fit.
    pub sign: Complex<f64>,
    /// Starting points (ω, ζ, 1/T_θ2).
    pub starts: Vec<(f64, f64, f64)>,
    /// Phugoid poles held fixed.
    pub fixed_poles: Vec<Root>,
    /// Poles of the high-order function.
    pub poles: Vec<Root>,
}

impl Response {
    /// `f` on `grid` (its values, dB and degrees), with the fixed factor `fixed` at each
    /// point, sign +1, no starts and no fixed poles.
    pub fn on_grid(
        f: &TransferFunction,
        grid: &[f64],
        fixed: Vec<Complex<f64>>,
    ) -> Result<Response, LoesError> {
        let bode = freq::bode(f, grid)?;
        Ok(Response {
            is_q: false,
            input: f.input.name.clone(),
            output: f.output.name.clone(),
            freq: grid.to_vec(),
            high: grid.iter().map(|&w| freq::evaluate(f, w)).collect(),
            high_db: bode.mag_db,
            high_deg: bode.phase_deg,
            fixed,
            sign: Complex::new(1.0, 0.0),
            starts: Vec::new(),
            fixed_poles: Vec::new(),
            poles: f.poles.clone(),
        })
    }
}

/// Within this multiple of the largest |phugoid pole| a zero is a low-frequency zero.
const LOW_ZERO_FACTOR: f64 = 3.0;

fn near(a: Complex<f64>, set: &[Complex<f64>]) -> bool {
    set.iter()
        .any(|b| (a - b).norm() <= 1e-9 * (1.0 + b.norm()))
}

/// The zeros of `f` held fixed with the phugoid: the smallest, within 3 |λ_ph| of the
/// origin, at most as many as the phugoid has poles.
fn low_zeros(f: &TransferFunction, phugoid: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let ph_max = phugoid.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let mut z: Vec<Complex<f64>> = f
        .zeros
        .iter()
        .map(|r| r.complex())
        .filter(|z| !phugoid.is_empty() && z.norm() <= LOW_ZERO_FACTOR * ph_max)
        .collect();
    z.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    z.truncate(phugoid.len());
    z
}

/// 1/T_θ2 of q/δ: the smallest real left-half-plane zero that is not held with the phugoid
/// (the airframe's value for a bare model; the starting value of the fit).
pub fn one_over_t_theta2(q: &TransferFunction, phugoid: &[Complex<f64>]) -> Option<f64> {
    let low = low_zeros(q, phugoid);
    q.zeros
        .iter()
        .map(|r| r.complex())
        .filter(|z| !near(*z, &low) && z.im == 0.0 && z.re < 0.0)
        .map(|z| -z.re)
        .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.min(x))))
}

/// The responses from the transfer functions q/δ (and n_z/δ) and the phugoid poles of the
/// model (held fixed; empty for none).
pub fn targets(
    q: &TransferFunction,
    nz: Option<&TransferFunction>,
    phugoid: &[Complex<f64>],
    opts: &Options,
) -> Result<Vec<Response>, LoesError> {
    for f in std::iter::once(q).chain(nz) {
        if let Some(why) = &f.identically_zero {
            return Err(LoesError::NoPath {
                input: f.input.name.clone(),
                output: f.output.name.clone(),
                why: why.clone(),
            });
        }
    }
    let grid = freq::log_grid(opts.freq_min, opts.freq_max, opts.points)
        .map_err(|e| LoesError::Band(format!("--frequencies/--points: {e}")))?;
    let (wlo, whi) = (opts.freq_min, opts.freq_max);
    let low = |f: &TransferFunction| low_zeros(f, phugoid);
    // Starts from the non-phugoid poles of q/δ.
    let poles: Vec<Complex<f64>> = q
        .poles
        .iter()
        .map(|r| r.complex())
        .filter(|p| !near(*p, phugoid) && p.norm() > 0.0)
        .collect();
    let airframe_zero = one_over_t_theta2(q, phugoid);
    let mut pairs: Vec<(f64, f64)> = poles
        .iter()
        .filter(|p| p.im > 0.0)
        .map(|p| (p.norm(), -p.re / p.norm()))
        .collect();
    let mut reals: Vec<f64> = poles.iter().filter(|p| p.im == 0.0).map(|p| p.re).collect();
    reals.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    for w in reals.windows(2) {
        let wn = (w[0] * w[1]).abs().sqrt();
        if w[0] * w[1] > 0.0 {
            pairs.push((wn, -(w[0] + w[1]) / (2.0 * wn)));
        }
    }
    let in_band: Vec<(f64, f64)> = pairs
        .iter()
        .copied()
        .filter(|(w, _)| *w >= wlo && *w <= whi)
        .collect();
    if in_band.is_empty() {
        let mags: Vec<String> = poles
            .iter()
            .filter(|p| p.im >= 0.0)
            .map(|p| format!("{:.4}", p.norm()))
            .collect();
        return Err(LoesError::Band(format!(
            "the frequency range {wlo}-{whi} rad/s holds no short-period dynamics of {}/{}: \
             the model's poles (phugoid excluded) have |lambda| = {} rad/s; choose a range \
             that contains the short period",
            q.output.name,
            q.input.name,
            if mags.is_empty() {
                "none".to_string()
            } else {
                mags.join(", ")
            }
        )));
    }
    let mut starts: Vec<(f64, f64, f64)> = in_band
        .iter()
        .map(|&(w, z)| (w, z.clamp(-0.5, 5.0), airframe_zero.unwrap_or(w / 2.0)))
        .collect();
    let centre = (wlo * whi).sqrt();
    starts.push((centre, 0.7, airframe_zero.unwrap_or(centre / 2.0)));
    starts.truncate(6);

    let fixed_poles: Vec<Root> = phugoid.iter().map(|&p| Root::from(p)).collect();
    let make = |f: &TransferFunction, is_q: bool| -> Result<Response, LoesError> {
        let lz = low(f);
        let fixed = grid
            .iter()
            .map(|&w| {
                let s = Complex::new(0.0, w);
                let n: Complex<f64> = lz.iter().map(|z| s - z).product();
                let d: Complex<f64> = phugoid.iter().map(|p| s - p).product();
                n / d
            })
            .collect();
        Ok(Response {
            is_q,
            starts: starts.clone(),
            fixed_poles: fixed_poles.clone(),
            ..Response::on_grid(f, &grid, fixed)?
        })
    };
    let mut out = vec![make(q, true)?];
    if let Some(nz) = nz {
        out.push(make(nz, false)?);
    }
    Ok(out)
}

/// The responses of a model (time in s) from `input` to q, and to n_z when `with_nz`, with
/// the model's phugoid held fixed; `ctx` gives the airspeed and g for n_z.
pub fn pitch_targets(
    ss: &StateSpace,
    input: &str,
    ctx: &OutputContext,
    with_nz: bool,
    opts: &Options,
) -> Result<Vec<Response>, LoesError> {
    let (q, nz, phugoid) = pitch_functions(ss, input, ctx, with_nz)?;
    targets(&q, nz.as_ref(), &phugoid, opts)
}

/// q/δ, n_z/δ (when asked for) and the phugoid poles of a model.
pub type PitchFunctions = (
    TransferFunction,
    Option<TransferFunction>,
    Vec<Complex<f64>>,
);

/// q/δ, n_z/δ (when `with_nz`) and the phugoid poles of a model.
pub fn pitch_functions(
    ss: &StateSpace,
    input: &str,
    ctx: &OutputContext,
    with_nz: bool,
) -> Result<PitchFunctions, LoesError> {
    if ss.time_unit != "s" {
        return Err(LoesError::Invalid(format!(
            "the {} model's time is in {}: an equivalent system needs a dimensional model",
            ss.name, ss.time_unit
        )));
    }
    let j = transfer::select_inputs(ss, &[input.to_string()])?[0];
    let mut outputs = vec![transfer::output(ss, "q", ctx)?];
    if with_nz {
        outputs.push(transfer::output(ss, "nz", ctx)?);
    }
    let set = transfer::transfer_functions(ss, &[j], &outputs, &transfer::Options::default())?;
    let analysis = modes::analyze(ss).map_err(transfer::TransferError::from)?;
    let phugoid: Vec<Complex<f64>> = analysis
        .modes
        .iter()
        .filter(|m| matches!(m.kind, ModeKind::Phugoid | ModeKind::PhugoidReal))
        .flat_map(|m| m.roots.iter().map(|&i| analysis.eigenvalues[i].complex()))
        .collect();
    let mut functions = set.functions.into_iter();
    let q = functions.next().expect("one function per output");
    Ok((q, functions.next(), phugoid))
}
