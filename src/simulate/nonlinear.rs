//! The existing nonlinear aircraft models ([`NonlinearModel`], e.g. the Stevens & Lewis F-16)
//! as 6-DOF vehicles: their body-axis loads come from [`NonlinearModel::body_loads`], their
//! engine states ride along as vehicle states, and [`flat_earth_start`] turns a 12-state
//! flat-Earth state (a trim) into the simulator's initial condition and options.

use super::air::Atmosphere;
use super::earth::{EarthModel, Flat};
use super::vehicle::{AirState, Loads, Vehicle, VehicleError};
use super::{SimulationOptions, Vec3};
use crate::aero::AirData;
use crate::dynamics::rigid_body::{InitialCondition, MassProperties, RateFrame};
use crate::dynamics::{self, NonlinearModel};
use crate::kinematics::Euler321;

/// A [`NonlinearModel`] flown by the 6-DOF simulator.
pub struct NonlinearVehicle<'a> {
    model: &'a NonlinearModel,
    /// Whether the aerodynamics use α̇ (asked once: the build-up's answer walks its terms).
    alpha_dot: bool,
}

/// The model cannot be flown by the simulator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NonlinearVehicleError {
    /// The state vector has the wrong length.
    #[error("state vector has {got} entries, the model has {expected}")]
    StateSize {
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
}

impl<'a> NonlinearVehicle<'a> {
    /// Wrap a model (aerodynamics that use α̇, such as Durham's derivative models, make the
    /// equations implicit; the simulator iterates them).
    pub fn new(model: &'a NonlinearModel) -> Self {
        NonlinearVehicle {
            model,
            alpha_dot: model.aero.uses_alpha_dot(),
        }
    }
}

impl Vehicle for NonlinearVehicle<'_> {
    fn mass_properties(&self) -> MassProperties {
        let b = &self.model.body;
        let mut m = MassProperties::new(
            b.mass_kg,
            [b.ixx_kg_m2, b.iyy_kg_m2, b.izz_kg_m2],
            [0.0, b.ixz_kg_m2, 0.0],
        );
        m.rotor_momentum_kg_m2_s = Vec3::new(self.model.engine_momentum_kg_m2_s, 0.0, 0.0);
        m
    }

    fn n_states(&self) -> usize {
        self.model.n_states() - dynamics::N_RIGID
    }

    fn state_labels(&self) -> Vec<(String, String)> {
        self.model.state_labels().split_off(dynamics::N_RIGID)
    }

    fn control_labels(&self) -> Vec<(String, String)> {
        self.model
            .controls
            .iter()
            .map(|c| (c.name.clone(), c.kind.si_unit().to_string()))
            .collect()
    }

    fn uses_alpha_dot(&self) -> bool {
        self.alpha_dot
    }

    fn outside_data(&self, air: &AirState, controls: &[f64]) -> Option<String> {
        let g = &self.model.geometry;
        let ad = AirData {
            span_m: g.span_m,
            chord_m: g.chord_m,
            ..air_data(air)
        };
        let (table, k, x, lo, hi) = self.model.aero.outside_data(&ad, controls)?;
        Some(format!(
            "input {} of table `{table}` is {x:.4} (its data span {lo} to {hi}): the table is \
             extrapolated or held at its edge there",
            k + 1
        ))
    }

    fn loads(
        &self,
        air: &AirState,
        controls: &[f64],
        states: &[f64],
        state_rates: &mut [f64],
    ) -> Result<Loads, VehicleError> {
        let ad = air_data(air);
        let l = self
            .model
            .body_loads(&ad, controls, states, state_rates)
            .map_err(|e| VehicleError::Model(e.to_string()))?;
        Ok(Loads {
            force_body_n: Vec3::from(l.force_n),
            moment_body_n_m: Vec3::from(l.moment_n_m),
        })
    }
}

/// The simulator's air state as the aerodynamic models' [`AirData`] (span and chord are
/// filled in by the model).
fn air_data(air: &AirState) -> AirData {
    AirData {
        airspeed_m_s: air.airspeed_m_s,
        alpha_rad: air.alpha_rad,
        beta_rad: air.beta_rad,
        alpha_dot_rad_s: air.alpha_dot_rad_s,
        p: air.rates_rad_s.x,
        q: air.rates_rad_s.y,
        r: air.rates_rad_s.z,
        mach: air.mach,
        altitude_m: air.altitude_m,
        qbar_pa: air.qbar_pa,
        density_kg_m3: air.density_kg_m3,
        span_m: 0.0,
        chord_m: 0.0,
    }
}

/// The initial condition and options that fly `model` from its 12-state flat-Earth state
/// `x` (u, v, w, p, q, r, φ, θ, ψ, north, east, h, engine states…; e.g. a trim) over the
/// flat Earth with the model's own gravity and atmosphere, in still air.
pub fn flat_earth_start(
    model: &NonlinearModel,
    x: &[f64],
) -> Result<(InitialCondition, SimulationOptions), NonlinearVehicleError> {
    let n = model.n_states();
    if x.len() != n {
        return Err(NonlinearVehicleError::StateSize {
            expected: n,
            got: x.len(),
        });
    }
    use dynamics::{ALT, EAST, NORTH, P, PHI, PSI, Q, R, THETA, U, V, W};
    let attitude = Euler321::new(x[PHI], x[THETA], x[PSI]);
    let v_ned = attitude.to_dcm().transpose() * Vec3::new(x[U], x[V], x[W]);
    let ic = InitialCondition {
        altitude_m: x[ALT],
        north_east_m: [x[NORTH], x[EAST]],
        attitude,
        velocity_ned_m_s: [v_ned.x, v_ned.y, v_ned.z],
        rates_rad_s: [x[P], x[Q], x[R]],
        rates_relative_to: RateFrame::Inertial,
        vehicle_states: x[dynamics::N_RIGID..].to_vec(),
        ..Default::default()
    };
    let options = SimulationOptions {
        earth: EarthModel::Flat(Flat {
            gravity_m_s2: model.body.gravity_m_s2,
        }),
        atmosphere: Atmosphere::Model(model.atmosphere),
        ..Default::default()
    };
    Ok((ic, options))
}
