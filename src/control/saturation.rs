//! Closed-loop time responses with the actuators' position and rate limits applied (issue
//! #14 item 5). The closed loop of [`super::close_loop`] is linear with one state per
//! actuator, ẋ_a = (u_cmd − x_a)/τ; here that state's rate is clipped to ±rate_limit and its
//! position held inside [min, max] (a limited actuator stops at its stop and leaves it as
//! soon as the command turns back). Everything else is the linear closed loop. Integrated by
//! fixed-step RK4 with a step of at most 0.01/ρ(A) (ρ the spectral radius) inside each output
//! interval; every entry into and exit from a limit is reported with its time.

use nalgebra::DMatrix;
use serde::Serialize;

use super::{Actuator, ActuatorLimits};
use crate::state_space::response::Method;
use crate::state_space::{Signal, StateSpace, TimeResponse};
use crate::transfer::time::{Excitation, input_samples};
use crate::transfer::{Output, TransferError};

/// Which limit an actuator reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitKind {
    /// Its largest position.
    PositionMax,
    /// Its smallest position.
    PositionMin,
    /// Its largest rate, either way.
    Rate,
}

/// An actuator reaching or leaving a limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SaturationEvent {
    /// Time (the model's time unit).
    pub time: f64,
    /// The actuator state (`elevator_actuator`).
    pub element: String,
    /// The limit.
    pub limit: LimitKind,
    /// The limit's value (SI units of the input: rad, rad/s).
    pub value: f64,
    /// `true` when the limit is reached, `false` when it is left.
    pub entered: bool,
}

impl SaturationEvent {
    /// A sentence for people, the limit shown as `scale` × its SI value in `unit`:
    /// `elevator_actuator reached its rate limit (10 deg/s) at t = 1.02 s`.
    pub fn describe(&self, scale: f64, unit: &str) -> String {
        let (what, per) = match self.limit {
            LimitKind::PositionMax => ("largest position", ""),
            LimitKind::PositionMin => ("smallest position", ""),
            LimitKind::Rate => ("rate limit", "/s"),
        };
        // Limits and times to 9 decimals: `60 deg/s`, `1.85 s`, not 1.8500000000000003.
        let short = |x: f64| (x * 1e9).round() / 1e9;
        let value = short(self.value * scale);
        let shown = if unit == "1" || unit.is_empty() {
            format!("{value}{per}")
        } else {
            format!("{value} {unit}{per}")
        };
        format!(
            "{} {} its {what} ({shown}) at t = {} s",
            self.element,
            if self.entered { "reached" } else { "left" },
            short(self.time)
        )
    }
}

/// The states of `ss` that are actuators with limits, as `(state index, limits)`.
pub fn limited_actuators(ss: &StateSpace, actuators: &[Actuator]) -> Vec<(usize, ActuatorLimits)> {
    actuators
        .iter()
        .filter(|a| a.limits.position.is_some() || a.limits.rate.is_some())
        .filter_map(|a| {
            let name = format!("{}_actuator", a.input);
            ss.states
                .iter()
                .position(|s| s.name == name)
                .map(|i| (i, a.limits))
        })
        .collect()
}

/// ż with the limits applied at `z`.
fn rate(
    a: &DMatrix<f64>,
    bu: &[f64],
    z: &[f64],
    limits: &[(usize, ActuatorLimits)],
    out: &mut [f64],
) {
    let n = z.len();
    for i in 0..n {
        out[i] = bu[i] + (0..n).map(|j| a[(i, j)] * z[j]).sum::<f64>();
    }
    for &(i, l) in limits {
        if let Some(r) = l.rate {
            out[i] = out[i].clamp(-r, r);
        }
        if let Some((lo, hi)) = l.position
            && ((z[i] >= hi && out[i] > 0.0) || (z[i] <= lo && out[i] < 0.0))
        {
            out[i] = 0.0;
        }
    }
}

/// Response of `outputs` of the closed loop `ss` to `excitation` of the references `inputs`,
/// from rest, with the actuator `limits` of [`limited_actuators`] applied; the saturation
/// events are returned with it (empty if no limit is reached).
pub fn saturating_response(
    ss: &StateSpace,
    inputs: &[usize],
    outputs: &[Output],
    excitation: &Excitation,
    duration: f64,
    dt: f64,
    limits: &[(usize, ActuatorLimits)],
) -> Result<(TimeResponse, Vec<SaturationEvent>), TransferError> {
    let n = ss.n_states();
    let m = ss.inputs.len();
    if inputs.is_empty() || inputs.iter().any(|&j| j >= m) {
        return Err(TransferError::Invalid("no valid input chosen".to_string()));
    }
    let (t, samples) = input_samples(excitation, duration, dt, inputs.len())?;
    let rho = crate::eigen::eigenvalues(&ss.a)
        .map_err(|e| TransferError::Invalid(e.to_string()))?
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    let mut r = TimeResponse::new(
        &ss.name,
        &ss.time_unit,
        Method::RungeKutta4,
        Vec::new(),
        inputs
            .iter()
            .map(|&j| ss.inputs[j].clone())
            .collect::<Vec<Signal>>(),
        outputs.iter().map(|o| o.signal.clone()).collect(),
        t.len(),
    );
    let mut z = vec![0.0; n];
    if let Excitation::Impulse(a) = excitation {
        for &j in inputs {
            for (i, zi) in z.iter_mut().enumerate() {
                *zi += ss.b[(i, j)] * a;
            }
        }
    }
    let impulse = matches!(excitation, Excitation::Impulse(_));
    let mut events = Vec::new();
    // Which limit each limited actuator is on: 0 none, else the kind.
    let mut on: Vec<Option<LimitKind>> = vec![None; limits.len()];
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut tmp = vec![0.0; n];
    let mut bu = vec![0.0; n];
    let mut yk = vec![0.0; outputs.len()];
    for (k, u) in samples.iter().enumerate() {
        for (i, b) in bu.iter_mut().enumerate() {
            *b = inputs.iter().zip(u).map(|(&j, v)| ss.b[(i, j)] * v).sum();
        }
        for (y, o) in yk.iter_mut().zip(outputs) {
            let du: f64 = if impulse {
                0.0
            } else {
                inputs.iter().zip(u).map(|(&j, v)| o.d[j] * v).sum()
            };
            *y = (0..n).map(|i| o.c[i] * z[i]).sum::<f64>() + du;
        }
        r.push(t[k], &[], u, &yk);
        if k + 1 == samples.len() {
            break;
        }
        let span = t[k + 1] - t[k];
        let steps = if rho > 0.0 {
            ((span * rho / 0.01).ceil() as usize).clamp(1, 100_000)
        } else {
            1
        };
        let h = span / steps as f64;
        for s in 0..steps {
            rate(&ss.a, &bu, &z, limits, &mut k1);
            for i in 0..n {
                tmp[i] = z[i] + 0.5 * h * k1[i];
            }
            rate(&ss.a, &bu, &tmp, limits, &mut k2);
            for i in 0..n {
                tmp[i] = z[i] + 0.5 * h * k2[i];
            }
            rate(&ss.a, &bu, &tmp, limits, &mut k3);
            for i in 0..n {
                tmp[i] = z[i] + h * k3[i];
            }
            rate(&ss.a, &bu, &tmp, limits, &mut k4);
            for i in 0..n {
                z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            // Positions held at their stops; which limit is active now.
            let time = t[k] + (s + 1) as f64 * h;
            rate(&ss.a, &bu, &z, &[], &mut tmp);
            for (q, &(i, l)) in limits.iter().enumerate() {
                let mut now = None;
                if let Some((lo, hi)) = l.position {
                    if z[i] >= hi {
                        z[i] = hi;
                        now = Some(LimitKind::PositionMax);
                    } else if z[i] <= lo {
                        z[i] = lo;
                        now = Some(LimitKind::PositionMin);
                    }
                }
                if now.is_none() && l.rate.is_some_and(|rl| tmp[i].abs() > rl) {
                    now = Some(LimitKind::Rate);
                }
                if now != on[q] {
                    let value = |kind: LimitKind| match kind {
                        LimitKind::PositionMax => l.position.map_or(0.0, |p| p.1),
                        LimitKind::PositionMin => l.position.map_or(0.0, |p| p.0),
                        LimitKind::Rate => l.rate.unwrap_or(0.0),
                    };
                    if let Some(old) = on[q] {
                        events.push(SaturationEvent {
                            time,
                            element: ss.states[i].name.clone(),
                            limit: old,
                            value: value(old),
                            entered: false,
                        });
                    }
                    if let Some(new) = now {
                        events.push(SaturationEvent {
                            time,
                            element: ss.states[i].name.clone(),
                            limit: new,
                            value: value(new),
                            entered: true,
                        });
                    }
                    on[q] = now;
                }
            }
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(TransferError::Invalid(format!(
                "the closed-loop response is not finite at t = {}",
                t[k + 1]
            )));
        }
    }
    Ok((r, events))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::tests::ctx;
    use crate::control::{Law, close_loop};
    use crate::transfer::output;

    /// ẋ = u through an actuator 1/(0.1 s + 1) with a unit reference step.
    fn integrator_loop(limits: ActuatorLimits) -> (StateSpace, Vec<(usize, ActuatorLimits)>) {
        let plant = StateSpace {
            name: "p".into(),
            states: vec![Signal::new("x", "1")],
            inputs: vec![Signal::new("u", "1")],
            a: DMatrix::from_element(1, 1, 0.0),
            b: DMatrix::from_element(1, 1, 1.0),
            time_unit: "s".into(),
            outputs: Vec::new(),
        };
        let law = Law {
            actuators: vec![Actuator {
                input: "u".into(),
                time_constant: 0.1,
                limits,
            }],
            ..Default::default()
        };
        let cl = close_loop(&plant, &law, &ctx()).unwrap();
        let lim = limited_actuators(&cl, &law.actuators);
        (cl, lim)
    }

    #[test]
    fn a_position_limit_holds_the_actuator_and_is_reported() {
        // Step 1 into an actuator held at 0.5: x grows at 0.5/s once the actuator is at its
        // stop (it reaches 0.5 at t = 0.1 ln 2 = 0.0693 s).
        let (cl, lim) = integrator_loop(ActuatorLimits {
            position: Some((-0.5, 0.5)),
            rate: None,
        });
        let x = output(&cl, "x", &ctx()).unwrap();
        let act = output(&cl, "u_actuator", &ctx()).unwrap();
        let (r, ev) = saturating_response(
            &cl,
            &[0],
            &[x, act],
            &Excitation::Step(1.0),
            2.0,
            0.01,
            &lim,
        )
        .unwrap();
        assert_eq!(ev.len(), 1, "{ev:?}");
        assert_eq!(ev[0].limit, LimitKind::PositionMax);
        assert!((ev[0].time - 0.1 * 2f64.ln()).abs() < 2e-3, "{ev:?}");
        let last = r.len() - 1;
        assert_eq!(r.output(last)[1], 0.5);
        // x(2) = ∫ actuator: 0.5 (2 − t_s) + ∫₀^t_s (1 − e^(−t/τ)) dt.
        let ts = 0.1 * 2f64.ln();
        let exact = 0.5 * (2.0 - ts) + ts - 0.1 * (1.0 - (-ts / 0.1f64).exp());
        assert!(
            (r.output(last)[0] - exact).abs() < 1e-4,
            "{}",
            r.output(last)[0]
        );
    }

    #[test]
    fn a_rate_limit_makes_a_ramp() {
        // Rate limit 2/s: the actuator ramps at 2/s until the lag's own rate falls below it.
        let (cl, lim) = integrator_loop(ActuatorLimits {
            position: None,
            rate: Some(2.0),
        });
        let act = output(&cl, "u_actuator", &ctx()).unwrap();
        let (r, ev) =
            saturating_response(&cl, &[0], &[act], &Excitation::Step(1.0), 1.0, 0.01, &lim)
                .unwrap();
        // While on the rate limit (the lag would go at (1 − x)/0.1 > 2, i.e. x < 0.8).
        assert!((r.output(20)[0] - 0.4).abs() < 1e-9, "{}", r.output(20)[0]);
        assert_eq!(ev.len(), 2, "{ev:?}");
        assert!(ev[0].entered && !ev[1].entered);
        assert!((ev[1].time - 0.4).abs() < 2e-3, "{ev:?}");
        // Without limits the same call is the linear loop.
        let (lin, none) = integrator_loop(ActuatorLimits::default());
        assert!(none.is_empty());
        let act = output(&lin, "u_actuator", &ctx()).unwrap();
        let (r, ev) =
            saturating_response(&lin, &[0], &[act], &Excitation::Step(1.0), 1.0, 0.01, &none)
                .unwrap();
        assert!(ev.is_empty());
        assert!((r.output(10)[0] - (1.0 - (-1.0f64).exp())).abs() < 1e-8);
    }
}
