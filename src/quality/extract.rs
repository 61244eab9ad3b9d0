//! The measured parameters of [`FlightData`] from linear models: modal roots (via
//! [`crate::modes`]), n/α and 1/T_θ2 by the literal 8785C definition, the flight-path
//! slope, and simulated step-roll and full-roll-control responses.

use nalgebra::DMatrix;

use super::criteria::{self, Category, Class, SpeedRange};
use super::{FlightData, ModeData, Oscillation, RollTime, StepRoll};
use crate::modes::{self, ModalAnalysis, ModeKind};
use crate::state_space::{SignalKind, StateSpace, ZeroOrderHold};
use crate::units::G0;

/// What the models alone do not say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtractOptions {
    /// True airspeed (m/s): needed for n/α; from the aircraft file for derivative models.
    pub airspeed_m_s: Option<f64>,
    /// Angle of attack of the models' x axis at the reference (rad; 0 in stability axes).
    pub alpha_axes_rad: f64,
    /// Durham's n/α approximation q̄SC_Lα/W (g/rad), when the aircraft data allow.
    pub n_alpha_approx: Option<f64>,
    /// Largest roll-control deflection (rad), from `controls.roll` limits.
    pub roll_deflection_rad: Option<f64>,
    /// Speed range for the Class III and IV roll-performance tables.
    pub speed_range: Option<SpeedRange>,
    /// Airplane class, for the roll-performance table.
    pub class: Class,
    /// Flight Phase Category, for the roll-performance table.
    pub category: Category,
}

/// Conversion of a state or input to radians (rad, rad/s: 1; deg, deg/s: π/180).
fn to_rad(unit: &str) -> Option<f64> {
    match unit {
        "rad" | "rad/s" => Some(1.0),
        "deg" | "deg/s" => Some(std::f64::consts::PI / 180.0),
        _ => None,
    }
}

/// Conversion of a speed state to m/s.
fn to_m_s(unit: &str) -> Option<f64> {
    match unit {
        "m/s" => Some(1.0),
        "ft/s" => Some(crate::units::FOOT),
        "kt" => Some(1852.0 / 3600.0),
        _ => None,
    }
}

const KNOT_M_S: f64 = 1852.0 / 3600.0;

fn has(ss: &StateSpace, kinds: &[SignalKind]) -> bool {
    kinds.iter().all(|k| ss.state_index(*k).is_some())
}

fn input_index(ss: &StateSpace, kind: SignalKind) -> Option<usize> {
    ss.inputs.iter().position(|s| s.kind == kind)
}

fn mode_roots(analysis: &ModalAnalysis, kind: ModeKind) -> Vec<&modes::Mode> {
    analysis.modes.iter().filter(|m| m.kind == kind).collect()
}

fn oscillation(mode: &modes::Mode) -> Option<Oscillation> {
    Some(Oscillation {
        wn: mode.metrics.wn?,
        zeta: mode.metrics.zeta?,
    })
}

/// Measured parameters for the flying-qualities assessment.
pub fn extract(models: &[StateSpace], opts: &ExtractOptions) -> FlightData {
    let long = models.iter().find(|m| {
        m.time_unit == "s" && has(m, &[SignalKind::AngleOfAttack, SignalKind::PitchRate])
    });
    let lat = models
        .iter()
        .find(|m| m.time_unit == "s" && has(m, &[SignalKind::Sideslip, SignalKind::RollRate]));
    let long_analysis = long.map(modes::analyze);
    let lat_analysis = lat.map(modes::analyze);

    let mut data = FlightData {
        short_period: Err("no longitudinal model with alpha and q states".into()),
        phugoid: Err("no longitudinal model with alpha and q states".into()),
        speed_divergence: None,
        n_alpha: Err("no longitudinal model with alpha and q states".into()),
        n_alpha_method: String::new(),
        n_alpha_approx: opts.n_alpha_approx,
        one_over_t_theta2: Err("no longitudinal model".into()),
        flight_path_slope: Err("no longitudinal model".into()),
        dutch_roll: Err("no lateral-directional model with beta and p states".into()),
        phi_over_beta: None,
        roll_root: Err("no lateral-directional model with beta and p states".into()),
        spiral_root: Err("no lateral-directional model with beta and p states".into()),
        roll_spiral: Err("no lateral-directional model with beta and p states".into()),
        step_roll: Err("no lateral-directional model with beta and p states".into()),
        roll_time: Err("no lateral-directional model with beta and p states".into()),
        time_delay_s: None,
        roll_time_delay_s: None,
    };

    if let (Some(ss), Some(analysis)) = (long, long_analysis) {
        match analysis {
            Err(e) => {
                let why = format!("modal analysis failed: {e}");
                data.short_period = Err(why.clone());
                data.phugoid = Err(why);
            }
            Ok(a) => {
                data.short_period = Ok(mode_data(
                    &a,
                    ModeKind::ShortPeriod,
                    ModeKind::ShortPeriodReal,
                ));
                data.phugoid = Ok(mode_data(&a, ModeKind::Phugoid, ModeKind::PhugoidReal));
                data.speed_divergence = mode_roots(&a, ModeKind::PhugoidReal)
                    .iter()
                    .map(|m| m.eigenvalue.re)
                    .filter(|re| *re > 0.0)
                    .fold(None, |acc: Option<f64>, re| {
                        Some(acc.map_or(re, |x| x.max(re)))
                    });
            }
        }
        let (n_alpha, inv_t, method) = n_alpha(ss, opts.airspeed_m_s);
        data.n_alpha = n_alpha;
        data.one_over_t_theta2 = inv_t;
        data.n_alpha_method = method;
        data.flight_path_slope = flight_path_slope(ss, opts.alpha_axes_rad, opts.airspeed_m_s);
    }

    if let (Some(ss), Some(analysis)) = (lat, lat_analysis) {
        match analysis {
            Err(e) => {
                let why = format!("modal analysis failed: {e}");
                data.dutch_roll = Err(why.clone());
                data.roll_root = Err(why.clone());
                data.spiral_root = Err(why.clone());
                data.roll_spiral = Err(why);
            }
            Ok(a) => {
                data.dutch_roll = Ok(mode_roots(&a, ModeKind::DutchRoll)
                    .first()
                    .and_then(|m| oscillation(m)));
                data.phi_over_beta = a.phi_over_beta;
                data.roll_root = Ok(mode_roots(&a, ModeKind::Roll)
                    .first()
                    .map(|m| m.eigenvalue.re));
                data.spiral_root = Ok(mode_roots(&a, ModeKind::Spiral)
                    .first()
                    .map(|m| m.eigenvalue.re));
                data.roll_spiral = Ok(mode_roots(&a, ModeKind::RollSpiral)
                    .first()
                    .and_then(|m| oscillation(m)));
            }
        }
        data.step_roll = step_roll(ss);
        data.roll_time = roll_time(ss, opts);
    }
    // A measurement that overflowed (a steady speed change of 1e-300 kt) is no measurement.
    for r in [
        &mut data.n_alpha,
        &mut data.one_over_t_theta2,
        &mut data.flight_path_slope,
    ] {
        *r = finite(std::mem::replace(r, Ok(0.0)));
    }
    data
}

/// `Ok` only for a finite value.
fn finite(r: Result<f64, String>) -> Result<f64, String> {
    match r {
        Ok(v) if !v.is_finite() => Err(format!(
            "{v} is beyond the range of floating-point numbers (badly scaled model)"
        )),
        other => other,
    }
}

fn mode_data(a: &ModalAnalysis, oscillatory: ModeKind, real: ModeKind) -> ModeData {
    if let Some(osc) = mode_roots(a, oscillatory)
        .first()
        .and_then(|m| oscillation(m))
    {
        return ModeData::Oscillatory {
            wn: osc.wn,
            zeta: osc.zeta,
        };
    }
    let roots: Vec<f64> = mode_roots(a, real)
        .iter()
        .map(|m| m.eigenvalue.re)
        .collect();
    if roots.is_empty() {
        ModeData::Absent
    } else {
        ModeData::Real { roots }
    }
}

type NAlpha = (Result<f64, String>, Result<f64, String>, String);

/// n/α by the literal 8785C definition: the steady-state normal-load-factor change per unit
/// angle-of-attack change after a pitch-control step at constant speed. With u and θ
/// removed, α̇ = 0 at steady state, so Δn_z = V q_ss/g and n/α = V q_ss/(g α_ss); also
/// 1/T_θ2 = q_ss/α_ss (flying-qualities reference §2.4).
fn n_alpha(ss: &StateSpace, airspeed: Option<f64>) -> NAlpha {
    let method =
        "8785C constant-speed steady state V·q_ss/(g·α_ss), (α, q) model, pitch-control step"
            .to_string();
    let (Some(ia), Some(iq)) = (
        ss.state_index(SignalKind::AngleOfAttack),
        ss.state_index(SignalKind::PitchRate),
    ) else {
        return (
            Err("no alpha/q states".into()),
            Err("no alpha/q states".into()),
            method,
        );
    };
    let Some(ie) = input_index(ss, SignalKind::PitchControl) else {
        let why = "no pitch-control input (elevator) in the longitudinal model".to_string();
        return (Err(why.clone()), Err(why), method);
    };
    let (Some(ka), Some(kq)) = (to_rad(&ss.states[ia].unit), to_rad(&ss.states[iq].unit)) else {
        let why = "alpha and q must be in rad or deg".to_string();
        return (Err(why.clone()), Err(why), method);
    };
    let a = nalgebra::Matrix2::new(
        ss.a[(ia, ia)],
        ss.a[(ia, iq)],
        ss.a[(iq, ia)],
        ss.a[(iq, iq)],
    );
    let b = nalgebra::Vector2::new(ss.b[(ia, ie)], ss.b[(iq, ie)]);
    let Some(inv) = a.try_inverse() else {
        let why = "the (alpha, q) short-period matrix is singular".to_string();
        return (Err(why.clone()), Err(why), method);
    };
    let x = -(inv * b);
    let (alpha, q) = (x[0] * ka, x[1] * kq);
    if alpha == 0.0 || !alpha.is_finite() {
        let why = "no steady angle-of-attack change from the pitch control".to_string();
        return (Err(why.clone()), Err(why), method);
    }
    let inv_t = q / alpha;
    let n_alpha = match airspeed {
        Some(v) => Ok(v * inv_t / G0),
        None => Err("airspeed unknown: a state-space file needs the airspeed given".into()),
    };
    (n_alpha, Ok(inv_t), method)
}

/// dγ/dV (deg/kt) in the steady state after a pitch-control step at fixed throttle (3.2.1.3).
/// In body axes (α₀ ≠ 0) u is not the airspeed: ΔV = (Δu + V sin α₀ Δα)/cos α₀.
fn flight_path_slope(ss: &StateSpace, alpha0: f64, airspeed: Option<f64>) -> Result<f64, String> {
    let iu = ss.state_index(SignalKind::Speed).ok_or("no speed state")?;
    let ia = ss
        .state_index(SignalKind::AngleOfAttack)
        .ok_or("no alpha state")?;
    let it = ss
        .state_index(SignalKind::PitchAttitude)
        .ok_or("no theta state")?;
    let ie = input_index(ss, SignalKind::PitchControl).ok_or("no pitch-control input")?;
    let ku = to_m_s(&ss.states[iu].unit).ok_or("speed must be in m/s, ft/s or kt")?;
    let ka = to_rad(&ss.states[ia].unit).ok_or("alpha must be in rad or deg")?;
    let kt = to_rad(&ss.states[it].unit).ok_or("theta must be in rad or deg")?;
    let lu = ss.a.clone().lu();
    let x = lu
        .solve(&(-ss.b.column(ie).into_owned()))
        .ok_or("the longitudinal A is singular: no steady state")?;
    let mut du = x[iu] * ku;
    if alpha0 != 0.0 {
        let v = airspeed.ok_or("airspeed unknown: body-axis u needs V to give the speed")?;
        du = (du + v * alpha0.sin() * x[ia] * ka) / alpha0.cos();
    }
    let du_kt = du / KNOT_M_S;
    if du_kt == 0.0 || !du_kt.is_finite() {
        return Err("no steady speed change from the pitch control".into());
    }
    let dgamma_deg = (x[it] * kt - x[ia] * ka).to_degrees();
    Ok(dgamma_deg / du_kt)
}

/// State `state` of ẋ = A x + B u, x_k from x(0) = 0 under a constant `u` on input
/// `input`, every `dt`, for `steps` steps (the shared zero-order-hold discretization);
/// the run stops early, after the value for which `done` is true.
fn simulate(
    ss: &StateSpace,
    (input, u): (usize, f64),
    dt: f64,
    steps: usize,
    state: usize,
    mut done: impl FnMut(f64) -> bool,
) -> Vec<f64> {
    let b = DMatrix::from_fn(ss.n_states(), 1, |i, _| ss.b[(i, input)]);
    let zoh = ZeroOrderHold::new(&ss.a, &b, dt);
    let mut x = vec![0.0; ss.n_states()];
    let mut next = x.clone();
    let mut out = Vec::with_capacity(steps + 1);
    out.push(x[state]);
    for _ in 0..steps {
        zoh.step(&x, &[u], &mut next);
        std::mem::swap(&mut x, &mut next);
        out.push(x[state]);
        if done(x[state]) {
            break;
        }
    }
    out
}

/// The sign of the roll control's effect on roll rate: that of the first nonzero Markov
/// parameter C_p Aᵏ B_δ (k = 0 is ṗ/δ itself; an actuator, or a control that rolls through
/// sideslip, makes the first ones zero). +1 when the control never reaches the roll rate.
fn roll_sign(ss: &StateSpace, ip: usize, il: usize) -> f64 {
    let mut v = DMatrix::from_fn(ss.n_states(), 1, |i, _| ss.b[(i, il)]);
    for _ in 0..ss.n_states() {
        let scale = v.amax();
        if !(scale > 0.0 && scale.is_finite()) {
            break;
        }
        if v[ip].abs() > 1e-12 * scale {
            return v[ip].signum();
        }
        v = &ss.a * v / scale;
    }
    1.0
}

/// 3.3.2.2: ratio of roll rate at its first minimum to that at its first peak after a step
/// roll command (1 when the roll rate rises monotonically).
fn step_roll(ss: &StateSpace) -> Result<StepRoll, String> {
    let ip = ss
        .state_index(SignalKind::RollRate)
        .ok_or("no roll-rate state")?;
    let il = input_index(ss, SignalKind::RollControl).ok_or("no roll-control input (aileron)")?;
    let sign = roll_sign(ss, ip, il);
    let dt = 0.01;
    let p = simulate(ss, (il, sign), dt, 1000, ip, |_| false);
    if p.iter().any(|v| !v.is_finite()) {
        return Err("the step-roll simulation diverged".into());
    }
    let peak = (1..p.len() - 1).find(|&k| p[k] >= p[k - 1] && p[k] > p[k + 1]);
    let Some(peak) = peak else {
        return Ok(StepRoll {
            p_min_over_p_peak: 1.0,
        });
    };
    let min = (peak + 1..p.len() - 1).find(|&k| p[k] <= p[k - 1] && p[k] < p[k + 1]);
    let ratio = match min {
        Some(k) => p[k] / p[peak],
        None => 1.0_f64.min(p[p.len() - 1] / p[peak]),
    };
    Ok(StepRoll {
        p_min_over_p_peak: ratio,
    })
}

/// 3.3.4: time to reach the table's bank angle under abrupt full roll control from wings level.
fn roll_time(ss: &StateSpace, opts: &ExtractOptions) -> Result<RollTime, String> {
    let range = opts.speed_range.unwrap_or(SpeedRange::Medium);
    if matches!(opts.class, Class::III | Class::IV) && opts.speed_range.is_none() {
        return Err(
            "speed range unknown: give the speed range VL|L|M|H (Tables IXb, 3.3.4.2)".into(),
        );
    }
    let requirement = criteria::roll_performance(opts.class, opts.category, range)
        .ok_or("no roll-performance table row for this Class, Category and speed range")?;
    let ip = ss
        .state_index(SignalKind::RollRate)
        .ok_or("no roll-rate state")?;
    let iphi = ss
        .state_index(SignalKind::Bank)
        .ok_or("no bank-angle state")?;
    let il = input_index(ss, SignalKind::RollControl).ok_or("no roll-control input (aileron)")?;
    let kphi = to_rad(&ss.states[iphi].unit).ok_or("phi must be in rad or deg")?;
    let kin = to_rad(&ss.inputs[il].unit).ok_or("the roll control must be in rad or deg")?;
    let delta_rad = opts.roll_deflection_rad.ok_or(
        "roll-control deflection limit unknown: give controls.roll min/max in the aircraft file",
    )?;
    let sign = roll_sign(ss, ip, il);
    let dt = 0.005;
    let target = requirement.bank_deg.to_radians();
    // The control is deflected the way that rolls positive (`roll_sign`), so the bank it
    // reaches is positive whatever the file's sign convention. The first crossing of the
    // target bank is all that is read: stop there.
    let u = sign * delta_rad / kin;
    let phi = simulate(ss, (il, u), dt, 2000, iphi, |p| p * kphi >= target);
    let mut time_s = None;
    for k in 1..phi.len() {
        let (a, b) = (phi[k - 1] * kphi, phi[k] * kphi);
        if b >= target {
            time_s = Some(dt * ((k - 1) as f64 + (target - a) / (b - a)));
            break;
        }
    }
    Ok(RollTime {
        requirement,
        time_s,
        control: ss.inputs[il].name.clone(),
        deflection_deg: delta_rad.to_degrees(),
    })
}

#[cfg(test)]
mod overflow_tests {
    /// Found by the fuzz harness: a steady speed change of about 1e-308 kt made dγ/dV
    /// infinite and reported it as a measurement.
    #[test]
    fn an_infinite_measurement_is_an_error() {
        assert!(super::finite(Ok(f64::NEG_INFINITY)).is_err());
        assert!(super::finite(Ok(f64::NAN)).is_err());
        assert_eq!(super::finite(Ok(1.5)), Ok(1.5));
    }
}
