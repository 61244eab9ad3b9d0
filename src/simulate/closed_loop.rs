//! The rigid-body equations with a [`NonlinearLaw`] closed around them: the law's actuator
//! and filter states integrated beside the rigid body's (module docs of [`super::law`] for
//! what is measured, commanded and limited). The ODE state is the rigid body's (and the
//! vehicle's), then one state per actuator, then the filters' states, path by path. Nothing
//! is allocated per evaluation: the work vectors live on the stack.

use super::integrate::{ModelStop, OdeSystem};
use super::law::{LawActuator, MAX_PATHS, NonlinearLaw};
use super::rigid_body::{MAX_CONTROLS, RigidBodySystem};
use super::vehicle::Vehicle;
use crate::control::saturation::LimitKind;

/// The limit an actuator is on at position `x` with command `cmd`.
pub fn limit_state(a: &LawActuator, x: f64, cmd: f64) -> Option<LimitKind> {
    if let Some((lo, hi)) = a.limits.position {
        if x >= hi && cmd >= hi {
            return Some(LimitKind::PositionMax);
        }
        if x <= lo && cmd <= lo {
            return Some(LimitKind::PositionMin);
        }
    }
    match a.limits.rate {
        Some(r) if ((cmd - x) / a.time_constant_s).abs() > r => Some(LimitKind::Rate),
        _ => None,
    }
}

/// The rigid-body equations with a law closed around them (or none): an [`OdeSystem`].
pub struct ClosedLoopSystem<'a, V: Vehicle + ?Sized> {
    body: RigidBodySystem<'a, V>,
    law: Option<&'a NonlinearLaw>,
    base: &'a [f64],
}

impl<'a, V: Vehicle + ?Sized> ClosedLoopSystem<'a, V> {
    /// `body` with `law` closed around it; `base`: the trim controls (the references are
    /// the body's scheduled controls minus `base`).
    pub fn new(
        body: RigidBodySystem<'a, V>,
        law: Option<&'a NonlinearLaw>,
        base: &'a [f64],
    ) -> Self {
        ClosedLoopSystem { body, law, base }
    }

    /// The rigid-body equations.
    pub fn body(&self) -> &RigidBodySystem<'a, V> {
        &self.body
    }

    fn n_body(&self) -> usize {
        self.body.dim()
    }

    /// The commands `cmd` (total, SI) and the actual controls `u` at `(t, x)`; without a
    /// law both are the scheduled controls.
    pub fn controls(
        &self,
        t: f64,
        x: &[f64],
        cmd: &mut [f64],
        u: &mut [f64],
    ) -> Result<(), ModelStop> {
        let mut y = [0.0; MAX_PATHS];
        self.evaluate_controls(t, x, cmd, u, &mut y, None)?;
        if let Some(law) = self.law.filter(|l| l.measures_nz()) {
            let nz = self.load_factors(law, t, x, u)?;
            self.evaluate_controls(t, x, cmd, u, &mut y, Some(nz))?;
        }
        Ok(())
    }

    /// The normal load factors (c.g., pilot) `law` measures at `(t, x)` with the
    /// deflections `u`.
    fn load_factors(
        &self,
        law: &NonlinearLaw,
        t: f64,
        x: &[f64],
        u: &[f64],
    ) -> Result<(f64, f64), ModelStop> {
        let nb = self.n_body();
        let (mut stack, mut heap) = ([0.0; 32], Vec::new());
        let dx = super::rigid_body::scratch_slice(&mut stack, &mut heap, nb);
        let loads = self.body.derivative_and_loads(t, &x[..nb], u, dx)?;
        let qdot = dx[super::rigid_body::OMEGA + 1];
        Ok(law.load_factors(&loads, qdot, self.body.mass().mass_kg))
    }

    /// The commands and deflections at `(t, x)`, with the load factors `nz` (c.g., pilot)
    /// if known: a load-factor path adds nothing without them (its surfaces have actuators,
    /// so the deflections `u` do not depend on it; only the commands do).
    fn evaluate_controls(
        &self,
        t: f64,
        x: &[f64],
        cmd: &mut [f64],
        u: &mut [f64],
        y: &mut [f64; MAX_PATHS],
        nz: Option<(f64, f64)>,
    ) -> Result<(), ModelStop> {
        self.body.controls_at(t, cmd);
        let Some(law) = self.law else {
            u.copy_from_slice(cmd);
            return Ok(());
        };
        let nb = self.n_body();
        let m = cmd.len();
        let mut delta = [0.0; MAX_CONTROLS];
        for i in 0..m {
            delta[i] = cmd[i] - self.base[i];
        }
        if !law.paths.is_empty() {
            let k = self.body.kinematics(t, &x[..nb])?;
            for (j, p) in law.paths.iter().enumerate() {
                if p.measured.is_load_factor() && nz.is_none() {
                    y[j] = 0.0;
                    continue;
                }
                let mut v = p.scale * p.measured.si(&k, nz.unwrap_or((0.0, 0.0))) - p.reference;
                if p.measured.wraps() {
                    v = (v + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI;
                }
                y[j] = v;
                let xf = &x[nb + p.offset..nb + p.offset + p.fb.len()];
                let out = p.fd * v + p.fc.iter().zip(xf).map(|(c, s)| c * s).sum::<f64>();
                delta[p.input] += p.gain * out;
            }
        }
        for i in 0..m {
            cmd[i] = self.base[i] + (0..m).map(|j| law.gear[i * m + j] * delta[j]).sum::<f64>();
            u[i] = match law.actuated[i] {
                Some(k) => x[nb + k],
                None => cmd[i],
            };
        }
        Ok(())
    }

    /// The limit each actuator is on at `(t, x)` into `out` (one per actuator).
    pub fn limits_at(
        &self,
        t: f64,
        x: &[f64],
        out: &mut [Option<LimitKind>],
    ) -> Result<(), ModelStop> {
        let Some(law) = self.law else {
            return Ok(());
        };
        let mut cmd = [0.0; MAX_CONTROLS];
        let mut u = [0.0; MAX_CONTROLS];
        let m = self.body.n_controls();
        self.controls(t, x, &mut cmd[..m], &mut u[..m])?;
        let nb = self.n_body();
        for (k, a) in law.actuators().iter().enumerate() {
            out[k] = limit_state(a, x[nb + k], cmd[a.input]);
        }
        Ok(())
    }
}

impl<V: Vehicle + ?Sized> OdeSystem for ClosedLoopSystem<'_, V> {
    fn dim(&self) -> usize {
        self.n_body() + self.law.map_or(0, NonlinearLaw::n_states)
    }

    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelStop> {
        let Some(law) = self.law else {
            return self.body.derivative(t, x, dx);
        };
        let m = self.body.n_controls();
        let nb = self.n_body();
        let mut cmd_buf = [0.0; MAX_CONTROLS];
        let mut u_buf = [0.0; MAX_CONTROLS];
        let mut y = [0.0; MAX_PATHS];
        let (cmd, u) = (&mut cmd_buf[..m], &mut u_buf[..m]);
        self.evaluate_controls(t, x, cmd, u, &mut y, None)?;
        let (body, rest) = dx.split_at_mut(nb);
        let loads = self.body.derivative_and_loads(t, &x[..nb], u, body)?;
        if law.measures_nz() {
            let qdot = body[super::rigid_body::OMEGA + 1];
            let nz = law.load_factors(&loads, qdot, self.body.mass().mass_kg);
            self.evaluate_controls(t, x, cmd, u, &mut y, Some(nz))?;
        }
        for (k, a) in law.actuators().iter().enumerate() {
            let pos = x[nb + k];
            let mut rate = (cmd[a.input] - pos) / a.time_constant_s;
            if let Some(r) = a.limits.rate {
                rate = rate.clamp(-r, r);
            }
            if let Some((lo, hi)) = a.limits.position
                && ((pos >= hi && rate > 0.0) || (pos <= lo && rate < 0.0))
            {
                rate = 0.0;
            }
            rest[k] = rate;
        }
        for (j, p) in law.paths.iter().enumerate() {
            let n = p.fb.len();
            let o = p.offset;
            let xf = &x[nb + o..nb + o + n];
            for i in 0..n {
                rest[o + i] = p.fb[i] * y[j] + (0..n).map(|c| p.fa[i * n + c] * xf[c]).sum::<f64>();
            }
        }
        Ok(())
    }

    fn project(&self, x: &mut [f64]) {
        let nb = self.n_body();
        self.body.project(&mut x[..nb]);
        if let Some(law) = self.law {
            for (k, a) in law.actuators().iter().enumerate() {
                if let Some((lo, hi)) = a.limits.position {
                    x[nb + k] = x[nb + k].clamp(lo, hi);
                }
            }
        }
    }

    fn event(&self, t: f64, x: &[f64]) -> Option<f64> {
        self.body.event(t, &x[..self.n_body()])
    }

    fn event_name(&self) -> &'static str {
        self.body.event_name()
    }
}
