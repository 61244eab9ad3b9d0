//! The rigid-body 6-DOF equations with quaternion attitude, integrated in the inertial frame
//! of the [`EarthModel`] (ECI for the round Earths, the ground's north-east-down frame for
//! the flat Earth). State (SI):
//!
//! | index | state |
//! |---|---|
//! | 0–2 | position r of the c.g. in the integration frame (m) |
//! | 3–5 | inertial velocity v = ṙ in the integration frame (m/s) |
//! | 6–9 | Euler parameters q₀…q₃ of `T_{B,I}` (integration frame to body) |
//! | 10–12 | body rates relative to inertial space (p, q, r), body axes (rad/s) |
//! | 13… | the vehicle's own states |
//!
//! Equations: ṙ = v; v̇ = g(r) + T_{B,I}ᵀ F_B/m (Newton; gravitation g from the Earth
//! model, F_B the vehicle's aerodynamic and propulsive force); q̇ = ½ Ξ(q) ω (Durham §4.4);
//! ω̇ = I⁻¹ [M_B − ω × (I ω + h_rotor)] (Euler's equations with a constant rotor momentum).
//! The air-relative velocity is v − ω_E × r − wind, rotated into body axes. The derivative
//! uses q/|q| (so drift of |q| never distorts the physics) and accepted steps are
//! renormalized ([`OdeSystem::project`]).

use nalgebra::Matrix3;
use serde::Serialize;

use super::air::Atmosphere;
use super::earth::{EarthModel, EarthPosition, Geodetic, LocalFrame};
use super::inputs::ControlSchedule;
use super::integrate::{ModelStop, ModelStopKind, OdeSystem};
use super::vehicle::{AirState, Loads, Vehicle};
use super::wind::Wind;
use crate::dynamics::rigid_body::{InitialCondition, MassProperties, RateFrame};
use crate::kinematics::{Dcm, Euler321, EulerParameters, Vec3};

/// Index of the first position state.
pub const POS: usize = 0;
/// Index of the first velocity state.
pub const VEL: usize = 3;
/// Index of q₀.
pub const QUAT: usize = 6;
/// Index of p.
pub const OMEGA: usize = 10;
/// Number of rigid-body states.
pub const N_RIGID: usize = 13;

/// Everything derived from one state: what the equations and the output signals need.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    /// Position in Earth-fixed axes (ECEF; flat Earth: north-east-down from the origin) (m).
    pub position_earth_m: Vec3,
    /// Latitude, longitude, altitude.
    pub position: EarthPosition,
    /// Velocity relative to the Earth, north-east-down (m/s).
    pub velocity_ned_m_s: Vec3,
    /// Body attitude relative to local north-east-down.
    pub attitude_ned: Euler321,
    /// Whether that attitude is at the gimbal lock (|θ| = 90°).
    pub gimbal_locked: bool,
    /// Air data (body rates relative to inertial space in `air.rates_rad_s`).
    pub air: AirState,
    /// The vehicle's forces and moments.
    pub loads: Loads,
    /// Magnitude of the gravitational acceleration (m/s², no centrifugal term).
    pub gravity_m_s2: f64,
    /// Wind at the vehicle, NED (m/s).
    pub wind_ned_m_s: Vec3,
}

/// What a control law measures at one state ([`RigidBodySystem::kinematics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Air data (α̇ = 0: not computed here).
    pub air: AirState,
    /// Body attitude relative to local north-east-down.
    pub attitude_ned: Euler321,
    /// Velocity relative to the Earth, north-east-down (m/s).
    pub velocity_ned_m_s: Vec3,
    /// Altitude (m).
    pub altitude_m: f64,
}

/// The most controls a vehicle may have (the control vector is built on the stack inside
/// the integrator).
pub const MAX_CONTROLS: usize = 32;

/// Where the controls come from: constant, or a schedule evaluated on one piece of its
/// breakpoints (see [`ControlSchedule::evaluate`]).
#[derive(Clone, Copy)]
enum Controls<'a> {
    Constant(&'a [f64]),
    Scheduled {
        schedule: &'a ControlSchedule,
        piece_s: f64,
    },
}

/// The 6-DOF equations of a vehicle over an Earth model, as an [`OdeSystem`].
pub struct RigidBodySystem<'a, V: Vehicle + ?Sized> {
    vehicle: &'a V,
    earth: EarthModel,
    atmosphere: &'a Atmosphere,
    wind: Wind,
    controls: Controls<'a>,
    n_controls: usize,
    ground_altitude_m: Option<f64>,
    mass: MassProperties,
    inertia_inv: Matrix3<f64>,
    n_vehicle: usize,
}

/// Why a 6-DOF system could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// Mass or inertia is not physical.
    #[error("the vehicle's mass properties are not physical: {0}")]
    MassProperties(String),
    /// An initial value is not finite.
    #[error("the initial condition is not finite ({0})")]
    NotFinite(&'static str),
    /// A control law's reference state cannot be evaluated.
    #[error("the control law's reference state: {0}")]
    Reference(String),
    /// Wrong number of controls or vehicle states.
    #[error("{what}: expected {expected} values, got {got}")]
    Size {
        /// What has the wrong size.
        what: &'static str,
        /// Expected count.
        expected: usize,
        /// Given count.
        got: usize,
    },
}

/// A zeroed work slice of length `n`: the front of `stack` when it is long enough (no
/// allocation on the integrator's path), else `heap` grown to `n`.
pub(crate) fn scratch_slice<'a>(
    stack: &'a mut [f64],
    heap: &'a mut Vec<f64>,
    n: usize,
) -> &'a mut [f64] {
    if n <= stack.len() {
        &mut stack[..n]
    } else {
        heap.resize(n, 0.0);
        &mut heap[..]
    }
}

fn stop(kind: ModelStopKind, message: impl Into<String>) -> ModelStop {
    ModelStop {
        kind,
        message: message.into(),
    }
}

struct Core {
    t_bi: Dcm,
    t_ei: Dcm,
    r_e: Vec3,
    local: LocalFrame,
    air: AirState,
    wind_ned: Vec3,
}

impl<'a, V: Vehicle + ?Sized> RigidBodySystem<'a, V> {
    /// Set up the equations. `ground_altitude_m`: stop when the altitude falls to this
    /// value (`None`: never).
    pub fn new(
        vehicle: &'a V,
        earth: EarthModel,
        atmosphere: &'a Atmosphere,
        wind: Wind,
        controls: &'a [f64],
        ground_altitude_m: Option<f64>,
    ) -> Result<Self, SetupError> {
        let mass = vehicle.mass_properties();
        let i = mass.inertia_kg_m2;
        if !(mass.mass_kg > 0.0 && mass.mass_kg.is_finite()) {
            return Err(SetupError::MassProperties(format!(
                "mass {} kg",
                mass.mass_kg
            )));
        }
        let sym = (i - i.transpose()).amax() <= 1e-12 * i.amax();
        let pd = i.iter().all(|v| v.is_finite()) && sym && nalgebra::Cholesky::new(i).is_some();
        let Some(inertia_inv) = i.try_inverse().filter(|_| pd) else {
            return Err(SetupError::MassProperties(
                "the inertia tensor must be symmetric positive definite".to_string(),
            ));
        };
        let n_controls = vehicle.control_labels().len();
        if controls.len() != n_controls {
            return Err(SetupError::Size {
                what: "controls",
                expected: n_controls,
                got: controls.len(),
            });
        }
        if n_controls > MAX_CONTROLS {
            return Err(SetupError::Size {
                what: "controls (at most 32)",
                expected: MAX_CONTROLS,
                got: n_controls,
            });
        }
        Ok(RigidBodySystem {
            vehicle,
            earth,
            atmosphere,
            wind,
            controls: Controls::Constant(controls),
            n_controls,
            ground_altitude_m,
            mass,
            inertia_inv,
            n_vehicle: vehicle.n_states(),
        })
    }

    /// The same equations with the controls of `schedule`, each increment on the piece
    /// that holds at `piece_s` (integrate between the schedule's breakpoints, one piece at a
    /// time).
    pub fn with_schedule(
        vehicle: &'a V,
        earth: EarthModel,
        atmosphere: &'a Atmosphere,
        wind: Wind,
        schedule: &'a ControlSchedule,
        piece_s: f64,
        ground_altitude_m: Option<f64>,
    ) -> Result<Self, SetupError> {
        let mut s = Self::new(
            vehicle,
            earth,
            atmosphere,
            wind,
            &schedule.base,
            ground_altitude_m,
        )?;
        s.controls = Controls::Scheduled { schedule, piece_s };
        Ok(s)
    }

    /// The controls at time `t` into `out` (length: the number of controls).
    pub fn controls_at(&self, t: f64, out: &mut [f64]) {
        match self.controls {
            Controls::Constant(u) => out.copy_from_slice(u),
            Controls::Scheduled { schedule, piece_s } => schedule.evaluate(t, piece_s, out),
        }
    }

    /// The Earth model.
    pub fn earth(&self) -> &EarthModel {
        &self.earth
    }

    /// The mass properties in use.
    pub fn mass(&self) -> &MassProperties {
        &self.mass
    }

    /// The state vector at t = 0 for an initial condition.
    pub fn initial_state(&self, ic: &InitialCondition) -> Result<Vec<f64>, SetupError> {
        let finite = [
            ic.latitude_rad,
            ic.longitude_rad,
            ic.altitude_m,
            ic.attitude.x,
            ic.attitude.y,
            ic.attitude.z,
        ]
        .iter()
        .chain(&ic.north_east_m)
        .chain(&ic.velocity_ned_m_s)
        .chain(&ic.rates_rad_s)
        .chain(&ic.vehicle_states)
        .all(|v| v.is_finite());
        if !finite {
            return Err(SetupError::NotFinite(
                "position, attitude, velocity or rates",
            ));
        }
        let nv = self.n_vehicle;
        if ic.vehicle_states.len() != nv {
            return Err(SetupError::Size {
                what: "vehicle states",
                expected: nv,
                got: ic.vehicle_states.len(),
            });
        }
        let g = Geodetic {
            latitude_rad: ic.latitude_rad,
            longitude_rad: ic.longitude_rad,
            altitude_m: ic.altitude_m,
        };
        // At t = 0 the inertial and Earth-fixed axes coincide.
        let r = self.earth.earth_fixed(&g, ic.north_east_m);
        let t_ne = self.earth.ned_from_earth(&g);
        let omega_e = Vec3::new(0.0, 0.0, self.earth.rotation_rate_rad_s());
        let v_ned = Vec3::from(ic.velocity_ned_m_s);
        let v = t_ne.transpose() * v_ned + omega_e.cross(&r);
        let t_bn = ic.attitude.to_dcm();
        let t_bi = t_bn * t_ne; // T_{B,I} = T_{B,N} T_{N,E} T_{E,I}(0) with T_{E,I}(0) = I.
        let q = EulerParameters::from_dcm(&t_bi);
        let mut w = Vec3::from(ic.rates_rad_s);
        if ic.rates_relative_to == RateFrame::Earth {
            w += t_bi * omega_e;
        }
        let mut x = vec![0.0; N_RIGID + nv];
        x[POS..POS + 3].copy_from_slice(r.as_slice());
        x[VEL..VEL + 3].copy_from_slice(v.as_slice());
        x[QUAT..QUAT + 4].copy_from_slice(&q.to_array());
        x[OMEGA..OMEGA + 3].copy_from_slice(w.as_slice());
        x[N_RIGID..].copy_from_slice(&ic.vehicle_states);
        Ok(x)
    }

    fn core(&self, t: f64, x: &[f64]) -> Result<Core, ModelStop> {
        let r = Vec3::new(x[POS], x[POS + 1], x[POS + 2]);
        let v = Vec3::new(x[VEL], x[VEL + 1], x[VEL + 2]);
        let q = EulerParameters::new(x[QUAT], x[QUAT + 1], x[QUAT + 2], x[QUAT + 3])
            .normalized()
            .map_err(|e| stop(ModelStopKind::NotFinite, e.to_string()))?;
        let w = Vec3::new(x[OMEGA], x[OMEGA + 1], x[OMEGA + 2]);
        let t_bi = q.to_dcm();
        let t_ei = self.earth.earth_from_inertial(t);
        let r_e = t_ei * r;
        let local = self
            .earth
            .local(&r_e)
            .map_err(|e| stop(ModelStopKind::Position, e.to_string()))?;
        let h = local.altitude_m;
        let props = self
            .atmosphere
            .air(h)
            .map_err(|e| stop(ModelStopKind::Atmosphere, e.0))?;
        let omega_e = self.earth.rotation_rate_rad_s();
        // Velocity relative to the Earth, inertial components: v − ω_E × r.
        let v_rel = Vec3::new(v.x + omega_e * r.y, v.y - omega_e * r.x, v.z);
        let (wind_ned, v_air_i) = if self.wind.is_calm() {
            (Vec3::zeros(), v_rel)
        } else {
            let w = self.wind.at(h);
            let t_ne = local.ned_from_earth();
            (w, v_rel - t_ei.transpose() * (t_ne.transpose() * w))
        };
        let vb = t_bi * v_air_i;
        let speed = vb.norm();
        let (alpha, beta) = if speed > 0.0 {
            (vb.z.atan2(vb.x), (vb.y / speed).clamp(-1.0, 1.0).asin())
        } else {
            (0.0, 0.0)
        };
        let air = AirState {
            time_s: t,
            altitude_m: h,
            velocity_air_body_m_s: vb,
            airspeed_m_s: speed,
            alpha_rad: alpha,
            beta_rad: beta,
            rates_rad_s: w,
            alpha_dot_rad_s: 0.0,
            mach: speed / props.speed_of_sound_m_s,
            qbar_pa: 0.5 * props.density_kg_m3 * speed * speed,
            density_kg_m3: props.density_kg_m3,
            speed_of_sound_m_s: props.speed_of_sound_m_s,
            pressure_pa: props.pressure_pa,
            temperature_k: props.temperature_k,
        };
        Ok(Core {
            t_bi,
            t_ei,
            r_e,
            local,
            air,
            wind_ned,
        })
    }

    /// The vehicle's loads at the state of `c`, the inertial acceleration of the c.g. and
    /// ω̇, with α̇ found by fixed-point iteration when the vehicle's aerodynamics use it
    /// (α̇ = (u ẇ − w u̇)/(u² + w²), Durham eq. 7.9a, from the body-axis derivative of the
    /// air-relative velocity, d/dt(T_{B,I} v_a) = T_{B,I}(v̇ − ω_E × (v + W)) − ω × v_a,
    /// which is exact in calm air and in a wind fixed to the Earth; the rate of change of a
    /// sheared wind along the path is not included). Returns the air state with that α̇.
    fn loads_and_accelerations(
        &self,
        c: &Core,
        x: &[f64],
        u: &[f64],
        vehicle_rates: &mut [f64],
    ) -> Result<(AirState, Loads, Vec3, Vec3), ModelStop> {
        let r = Vec3::new(x[POS], x[POS + 1], x[POS + 2]);
        let v = Vec3::new(x[VEL], x[VEL + 1], x[VEL + 2]);
        let w = c.air.rates_rad_s;
        let gravitation = self.earth.gravitation(&r);
        let i = &self.mass.inertia_kg_m2;
        let h = i * w + self.mass.rotor_momentum_kg_m2_s;
        let mut air = c.air;
        let evaluate = |air: &AirState, rates: &mut [f64]| {
            let loads = self
                .vehicle
                .loads(air, u, &x[N_RIGID..], rates)
                .map_err(|e| stop(ModelStopKind::Vehicle, e.to_string()))?;
            let accel = gravitation + c.t_bi.transpose() * (loads.force_body_n / self.mass.mass_kg);
            let wdot = self.inertia_inv * (loads.moment_body_n_m - w.cross(&h));
            Ok::<_, ModelStop>((loads, accel, wdot))
        };
        let (mut loads, mut accel, mut wdot) = evaluate(&air, vehicle_rates)?;
        if self.vehicle.uses_alpha_dot() {
            let omega_e = Vec3::new(0.0, 0.0, self.earth.rotation_rate_rad_s());
            let wind_i = c.t_ei.transpose() * (c.local.ned_from_earth().transpose() * c.wind_ned);
            let va = air.velocity_air_body_m_s;
            let denominator = va.x * va.x + va.z * va.z;
            let alpha_dot = |accel: &Vec3| {
                let d = c.t_bi * (accel - omega_e.cross(&(v + wind_i))) - w.cross(&va);
                if denominator > 0.0 {
                    (va.x * d.z - va.z * d.x) / denominator
                } else {
                    0.0
                }
            };
            let mut converged = false;
            for _ in 0..60 {
                let next = alpha_dot(&accel);
                if (next - air.alpha_dot_rad_s).abs() <= 1e-15 * (1.0 + next.abs()) {
                    converged = true;
                    break;
                }
                air.alpha_dot_rad_s = next;
                (loads, accel, wdot) = evaluate(&air, vehicle_rates)?;
            }
            if !converged {
                return Err(stop(
                    ModelStopKind::NotFinite,
                    format!(
                        "the rate of change of angle of attack did not converge at t = {} s",
                        air.time_s
                    ),
                ));
            }
        }
        Ok((air, loads, accel, wdot))
    }

    /// Everything derived from the state `x` at time `t` (for output signals).
    pub fn snapshot(&self, t: f64, x: &[f64]) -> Result<Snapshot, ModelStop> {
        let mut u_buf = [0.0; MAX_CONTROLS];
        let u = &mut u_buf[..self.n_controls];
        self.controls_at(t, u);
        self.snapshot_with(t, x, u)
    }

    /// The number of controls.
    pub fn n_controls(&self) -> usize {
        self.n_controls
    }

    /// The air data, attitude, velocity and altitude at the state `x` (no loads, α̇ = 0):
    /// what a control law measures.
    pub fn kinematics(&self, t: f64, x: &[f64]) -> Result<Kinematics, ModelStop> {
        let c = self.core(t, x)?;
        let t_ne = c.local.ned_from_earth();
        let r = Vec3::new(x[POS], x[POS + 1], x[POS + 2]);
        let v = Vec3::new(x[VEL], x[VEL + 1], x[VEL + 2]);
        let omega_e = self.earth.rotation_rate_rad_s();
        let v_rel = Vec3::new(v.x + omega_e * r.y, v.y - omega_e * r.x, v.z);
        let t_bn = c.t_bi * c.t_ei.transpose() * t_ne.transpose();
        Ok(Kinematics {
            air: c.air,
            attitude_ned: Euler321::from_dcm(&t_bn),
            velocity_ned_m_s: t_ne * (c.t_ei * v_rel),
            altitude_m: c.local.altitude_m,
        })
    }

    /// ẋ of the rigid body (and the vehicle's states) at `x` with the controls `u` (SI)
    /// instead of the system's own: the equations a closed-loop system evaluates with the
    /// actuators' positions.
    pub fn derivative_with(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) -> Result<(), ModelStop> {
        self.derivative_and_loads(t, x, u, dx).map(|_| ())
    }

    /// [`Self::derivative_with`], returning the vehicle's loads.
    pub fn derivative_and_loads(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) -> Result<Loads, ModelStop> {
        let c = self.core(t, x)?;
        let (rigid, vehicle_rates) = dx.split_at_mut(N_RIGID);
        let (air, loads, accel, wdot) = self.loads_and_accelerations(&c, x, u, vehicle_rates)?;
        let w = air.rates_rad_s;
        let q = EulerParameters::new(x[QUAT], x[QUAT + 1], x[QUAT + 2], x[QUAT + 3]);
        let qdot = q.rates(&w);
        rigid[POS..POS + 3].copy_from_slice(&x[VEL..VEL + 3]);
        rigid[VEL..VEL + 3].copy_from_slice(accel.as_slice());
        rigid[QUAT..QUAT + 4].copy_from_slice(&qdot);
        rigid[OMEGA..OMEGA + 3].copy_from_slice(wdot.as_slice());
        if rigid
            .iter()
            .chain(vehicle_rates.iter())
            .any(|v| !v.is_finite())
        {
            return Err(stop(
                ModelStopKind::NotFinite,
                format!("the state derivative is not finite at t = {t} s"),
            ));
        }
        Ok(loads)
    }

    /// [`Self::snapshot`] with the controls `u` (SI) instead of the system's own.
    pub fn snapshot_with(&self, t: f64, x: &[f64], u: &[f64]) -> Result<Snapshot, ModelStop> {
        let c = self.core(t, x)?;
        let position = self
            .earth
            .position(&c.r_e)
            .map_err(|e| stop(ModelStopKind::Position, e.to_string()))?;
        let (mut scratch, mut big) = ([0.0; 16], Vec::new());
        let rates = scratch_slice(&mut scratch, &mut big, self.n_vehicle);
        let (air, loads, _, _) = self.loads_and_accelerations(&c, x, u, rates)?;
        let c = Core { air, ..c };
        let t_ne = c.local.ned_from_earth();
        let r = Vec3::new(x[POS], x[POS + 1], x[POS + 2]);
        let v = Vec3::new(x[VEL], x[VEL + 1], x[VEL + 2]);
        let omega_e = self.earth.rotation_rate_rad_s();
        let v_rel = Vec3::new(v.x + omega_e * r.y, v.y - omega_e * r.x, v.z);
        let velocity_ned = t_ne * (c.t_ei * v_rel);
        let t_bn = c.t_bi * c.t_ei.transpose() * t_ne.transpose();
        Ok(Snapshot {
            position_earth_m: c.r_e,
            position,
            velocity_ned_m_s: velocity_ned,
            attitude_ned: Euler321::from_dcm(&t_bn),
            gimbal_locked: Euler321::is_gimbal_locked(&t_bn),
            air: c.air,
            loads,
            gravity_m_s2: self.earth.gravitation(&r).norm(),
            wind_ned_m_s: c.wind_ned,
        })
    }
}

impl<V: Vehicle + ?Sized> OdeSystem for RigidBodySystem<'_, V> {
    fn dim(&self) -> usize {
        N_RIGID + self.n_vehicle
    }

    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelStop> {
        let mut u_buf = [0.0; MAX_CONTROLS];
        let u = &mut u_buf[..self.n_controls];
        self.controls_at(t, u);
        self.derivative_with(t, x, u, dx)
    }

    fn project(&self, x: &mut [f64]) {
        let q = &mut x[QUAT..QUAT + 4];
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if n > 0.0 && n.is_finite() {
            q.iter_mut().for_each(|v| *v /= n);
        }
    }

    fn event(&self, t: f64, x: &[f64]) -> Option<f64> {
        let floor = self.ground_altitude_m?;
        let r = Vec3::new(x[POS], x[POS + 1], x[POS + 2]);
        let r_e = self.earth.earth_from_inertial(t) * r;
        self.earth.local(&r_e).ok().map(|p| p.altitude_m - floor)
    }

    fn event_name(&self) -> &'static str {
        "ground contact"
    }
}
