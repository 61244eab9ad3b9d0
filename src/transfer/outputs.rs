//! Outputs y = C x + D u that are combinations of the states and inputs: every state by
//! name, and the derived outputs of Durham §10.1.5 and flight testing —
//!
//! * `gamma`: flight-path angle perturbation γ = θ − α (rad; wings level, Durham §10.1.5);
//! * `nz`: normal load-factor increment at the c.g., positive up (the accelerometer's
//!   specific force −f_z/g): Δn_z = (V q − ẇ)/g − sin γ_Ref Δθ, with ẇ = V α̇ in the
//!   (u, α, q, θ) states. ẇ (or α̇) is its row of A and B, so n_z has a D term whenever the
//!   pitch control makes lift (Z_δe ≠ 0). In level flight Δn_z = V γ̇/g.
//! * `nz_pilot`: the same at a station x_p ahead of the c.g. (`pilot_x`, in the model's
//!   length unit): Δn_z,p = Δn_z + x_p q̇/g (a nose-up pitch acceleration pushes a point
//!   ahead of the c.g. upward);
//! * `hdot`: rate of climb Δḣ = V cos γ_Ref Δγ + sin γ_Ref ΔV (ḣ = V sin γ linearized).
//!
//! Angles and rates are taken in rad internally (states in `deg`, `deg/s` are converted).
//! The derived outputs are stability-axis quantities (α, V and n_z along the reference
//! stability z axis), the same whether the states are in stability or body axes
//! ([`OutputContext::alpha_ref_rad`]), for straight, wings-level reference flight only.

use serde::Serialize;

use super::TransferError;
use crate::state_space::{Signal, SignalKind, StateSpace};

/// One output y = c x + d u of a model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Output {
    /// Name and unit of the output.
    pub signal: Signal,
    /// Row of C (one entry per state).
    pub c: Vec<f64>,
    /// Row of D (one entry per input).
    pub d: Vec<f64>,
    /// How it is defined, for people (e.g. `theta - alpha`).
    pub definition: String,
}

/// Flight-condition data the derived outputs need, in the model's units.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputContext {
    /// Reference airspeed V (the model's speed unit), if known.
    pub airspeed: Option<f64>,
    /// Acceleration of gravity in the model's length unit per s².
    pub g: f64,
    /// Reference flight-path angle γ_Ref (rad).
    pub gamma_ref_rad: f64,
    /// Pilot station ahead of the c.g. (the model's length unit), for `nz_pilot`.
    pub pilot_x: Option<f64>,
    /// Speed unit of the model, e.g. `ft/s`, used for `hdot` when the model has no u state.
    pub speed_unit: String,
    /// Angle of attack of the model's x axis at the reference (rad): 0 in stability axes,
    /// the reference α in body axes. The derived outputs are stability-axis quantities, so
    /// the same in either axes: Δα = (cos α₀ Δw − sin α₀ Δu)/V and ΔV = cos α₀ Δu +
    /// sin α₀ Δw from body-axis (u, w); ΔV = (Δu + V sin α₀ Δα)/cos α₀ from (u, α).
    pub alpha_ref_rad: f64,
    /// Why the reference flight is not straight and wings level (a turn, a bank or a
    /// pull-up), when it is not: the derived outputs assume it and are then refused.
    pub curved_reference: Option<String>,
}

/// Names of the derived outputs, for help texts and error messages.
pub const DERIVED_OUTPUTS: [&str; 4] = ["gamma", "nz", "nz_pilot", "hdot"];

/// Radians per unit of an angle or angular rate; `None` for units that are not angles.
fn radians_per(unit: &str) -> Option<f64> {
    match unit {
        "rad" | "rad/s" | "rad/t_hat" => Some(1.0),
        "deg" | "deg/s" | "deg/t_hat" => Some(std::f64::consts::PI / 180.0),
        _ => None,
    }
}

/// The output for every state, in order.
pub fn state_outputs(ss: &StateSpace) -> Vec<Output> {
    let n = ss.n_states();
    (0..n)
        .map(|i| Output {
            signal: ss.states[i].clone(),
            c: (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect(),
            d: vec![0.0; ss.inputs.len()],
            definition: ss.states[i].name.clone(),
        })
        .collect()
}

/// The model's own outputs (a state-space file's `C` and `D`, carried through closed loops).
pub fn model_outputs(ss: &StateSpace) -> Vec<Output> {
    ss.outputs
        .iter()
        .map(|o| Output {
            signal: o.signal.clone(),
            c: o.c.clone(),
            d: o.d.clone(),
            definition: format!("{} (C and D of the model)", o.signal.name),
        })
        .collect()
}

struct Rows {
    c: Vec<f64>,
    d: Vec<f64>,
}

impl Rows {
    fn zero(n: usize, m: usize) -> Self {
        Rows {
            c: vec![0.0; n],
            d: vec![0.0; m],
        }
    }
    fn add(&mut self, other: &Rows, k: f64) {
        self.c
            .iter_mut()
            .zip(&other.c)
            .for_each(|(a, b)| *a += k * b);
        self.d
            .iter_mut()
            .zip(&other.d)
            .for_each(|(a, b)| *a += k * b);
    }
}

/// Rows for a state x_i (in rad if an angle) and for its derivative (row i of A, B).
fn state_rows(ss: &StateSpace, i: usize, scale: f64) -> (Rows, Rows) {
    let (n, m) = (ss.n_states(), ss.inputs.len());
    let mut x = Rows::zero(n, m);
    x.c[i] = scale;
    let xdot = Rows {
        c: (0..n).map(|j| scale * ss.a[(i, j)]).collect(),
        d: (0..m).map(|j| scale * ss.b[(i, j)]).collect(),
    };
    (x, xdot)
}

fn need(
    ss: &StateSpace,
    kind: SignalKind,
    what: &str,
    output: &str,
) -> Result<usize, TransferError> {
    ss.state_index(kind).ok_or_else(|| TransferError::Output {
        output: output.to_string(),
        reason: format!("the {} model has no {what} state", ss.name),
    })
}

fn angle_scale(ss: &StateSpace, i: usize, output: &str) -> Result<f64, TransferError> {
    radians_per(&ss.states[i].unit).ok_or_else(|| TransferError::Output {
        output: output.to_string(),
        reason: format!(
            "state {} has unit {:?}, not an angle (rad, deg) or angular rate (rad/s, deg/s)",
            ss.states[i].name, ss.states[i].unit
        ),
    })
}

/// α (rad) and α̇ rows: from an α state, or from the normal velocity, rotated to stability
/// axes when the model is in body axes: Δα = (cos α₀ Δw − sin α₀ Δu)/V.
fn alpha_rows(
    ss: &StateSpace,
    ctx: &OutputContext,
    output: &str,
) -> Result<(Rows, Rows), TransferError> {
    if let Some(i) = ss.state_index(SignalKind::AngleOfAttack) {
        let k = angle_scale(ss, i, output)?;
        return Ok(state_rows(ss, i, k));
    }
    if let Some(i) = ss.state_index(SignalKind::NormalVelocity) {
        let v = airspeed(ctx, output)?;
        let (sin, cos) = ctx.alpha_ref_rad.sin_cos();
        let (mut alpha, mut alpha_dot) = state_rows(ss, i, cos / v);
        if sin != 0.0 {
            let u = need(ss, SignalKind::Speed, "u", output)?;
            let (du, du_dot) = state_rows(ss, u, 1.0);
            alpha.add(&du, -sin / v);
            alpha_dot.add(&du_dot, -sin / v);
        }
        return Ok((alpha, alpha_dot));
    }
    Err(TransferError::Output {
        output: output.to_string(),
        reason: format!("the {} model has neither an alpha nor a w state", ss.name),
    })
}

/// The airspeed row ΔV from the speed state u, when the model has one: u itself in
/// stability axes; cos α₀ Δu + sin α₀ Δw, or (Δu + V sin α₀ Δα)/cos α₀, in body axes.
fn speed_rows(
    ss: &StateSpace,
    ctx: &OutputContext,
    output: &str,
) -> Result<Option<Rows>, TransferError> {
    let Some(u) = ss.state_index(SignalKind::Speed) else {
        return Ok(None);
    };
    let (du, _) = state_rows(ss, u, 1.0);
    if ctx.alpha_ref_rad == 0.0 {
        return Ok(Some(du));
    }
    let (sin, cos) = ctx.alpha_ref_rad.sin_cos();
    let mut speed = Rows::zero(ss.n_states(), ss.inputs.len());
    if let Some(w) = ss.state_index(SignalKind::NormalVelocity) {
        let (dw, _) = state_rows(ss, w, 1.0);
        speed.add(&du, cos);
        speed.add(&dw, sin);
    } else {
        let v = airspeed(ctx, output)?;
        let (alpha, _) = alpha_rows(ss, ctx, output)?;
        speed.add(&du, 1.0 / cos);
        speed.add(&alpha, v * sin / cos);
    }
    Ok(Some(speed))
}

fn airspeed(ctx: &OutputContext, output: &str) -> Result<f64, TransferError> {
    match ctx.airspeed {
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(TransferError::Output {
            output: output.to_string(),
            reason: "the reference airspeed is not known (a state-space file needs it given)"
                .to_string(),
        }),
    }
}

fn seconds(ss: &StateSpace, output: &str) -> Result<(), TransferError> {
    if ss.time_unit == "s" {
        Ok(())
    } else {
        Err(TransferError::Output {
            output: output.to_string(),
            reason: format!(
                "needs a dimensional model (time in s), not time in {}",
                ss.time_unit
            ),
        })
    }
}

/// The output named `name`: a state name, or one of [`DERIVED_OUTPUTS`].
pub fn output(ss: &StateSpace, name: &str, ctx: &OutputContext) -> Result<Output, TransferError> {
    if let Some(o) = model_outputs(ss)
        .into_iter()
        .find(|o| o.signal.name == name)
    {
        return Ok(o);
    }
    if let Some(o) = state_outputs(ss)
        .into_iter()
        .find(|o| o.signal.name == name)
    {
        return Ok(o);
    }
    if let (true, Some(why)) = (DERIVED_OUTPUTS.contains(&name), &ctx.curved_reference) {
        return Err(TransferError::Output {
            output: name.to_string(),
            reason: format!(
                "the derived outputs assume straight, wings-level reference flight; {why}"
            ),
        });
    }
    let make = |rows: Rows, unit: &str, kind: SignalKind, definition: &str| Output {
        signal: Signal {
            name: name.to_string(),
            unit: unit.to_string(),
            kind,
        },
        c: rows.c,
        d: rows.d,
        definition: definition.to_string(),
    };
    let gamma = |ss: &StateSpace| -> Result<Rows, TransferError> {
        let t = need(ss, SignalKind::PitchAttitude, "theta", name)?;
        let (theta, _) = state_rows(ss, t, angle_scale(ss, t, name)?);
        let (alpha, _) = alpha_rows(ss, ctx, name)?;
        let mut g = theta;
        g.add(&alpha, -1.0);
        Ok(g)
    };
    match name {
        "gamma" => Ok(make(
            gamma(ss)?,
            "rad",
            SignalKind::FlightPathAngle,
            "theta - alpha",
        )),
        "nz" | "nz_pilot" => {
            seconds(ss, name)?;
            let v = airspeed(ctx, name)?;
            let qi = need(ss, SignalKind::PitchRate, "q", name)?;
            let (q, qdot) = state_rows(ss, qi, angle_scale(ss, qi, name)?);
            let (_, alpha_dot) = alpha_rows(ss, ctx, name)?;
            let mut nz = Rows::zero(ss.n_states(), ss.inputs.len());
            nz.add(&q, v / ctx.g);
            nz.add(&alpha_dot, -v / ctx.g);
            if ctx.gamma_ref_rad != 0.0 {
                let t = need(ss, SignalKind::PitchAttitude, "theta", name)?;
                let (theta, _) = state_rows(ss, t, angle_scale(ss, t, name)?);
                nz.add(&theta, -ctx.gamma_ref_rad.sin());
            }
            let mut definition = "(V q - w_dot)/g - sin(gamma_ref) theta".to_string();
            if name == "nz_pilot" {
                let xp = ctx.pilot_x.ok_or_else(|| TransferError::Output {
                    output: name.to_string(),
                    reason: "no pilot station given (the pilot's x position ahead of the c.g.)"
                        .to_string(),
                })?;
                nz.add(&qdot, xp / ctx.g);
                definition.push_str(" + x_p q_dot/g");
            }
            Ok(make(nz, "1", SignalKind::Other, &definition))
        }
        "hdot" => {
            seconds(ss, name)?;
            let v = airspeed(ctx, name)?;
            let mut h = Rows::zero(ss.n_states(), ss.inputs.len());
            h.add(&gamma(ss)?, v * ctx.gamma_ref_rad.cos());
            let mut unit = ctx.speed_unit.clone();
            if let Some(u) = ss.state_index(SignalKind::Speed) {
                unit = ss.states[u].unit.clone();
            }
            if ctx.gamma_ref_rad != 0.0
                && let Some(speed) = speed_rows(ss, ctx, name)?
            {
                h.add(&speed, ctx.gamma_ref_rad.sin());
            }
            Ok(make(
                h,
                &unit,
                SignalKind::Other,
                "V cos(gamma_ref) (theta - alpha) + sin(gamma_ref) V",
            ))
        }
        _ => {
            let states: Vec<&str> = ss.states.iter().map(|s| s.name.as_str()).collect();
            Err(TransferError::UnknownSignal {
                what: "output".to_string(),
                name: name.to_string(),
                model: ss.name.clone(),
                choices: format!("{}, {}", states.join(", "), DERIVED_OUTPUTS.join(", ")),
            })
        }
    }
}
