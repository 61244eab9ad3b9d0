//! The lifting vehicle of Markopoulos, Mease & Vinh (Etkin's, app. B) as a 6-DOF vehicle, so
//! that the circular flight `phugoid orbital` linearizes can be flown over the spherical Earth.
//!
//! Aerodynamics (paper eqs. 21–23): C_L = C_L0 + C_Lα α, C_D = C_D0 + C_Dα α,
//! C_m = C_mα α + C_mq (q − q₀) with C_mq = C_mq̂ L/(2u₀), per unit reference area (the paper
//! gives m/S only; the equations depend on S only through it). Thrust along the body x axis,
//! as in eqs. 1–2, by the power law T = T₀ (V/u₀)^a (ρ/ρ₀)^b (1 + (∂T̂/∂α) α) with a = X_u + 2 and
//! b = 1 − X_r: the law whose slopes are the thrust law's X_u, X_r (eqs. 25–26) at every
//! altitude, and which a rocket (a = b = 0) and a turbojet (a = 0, b = 1) obey exactly.
//! The data are longitudinal: no side force, rolling or yawing moment, so a start in the
//! plane of the orbit stays in it. The gravity-gradient torque of eq. 6 is not modelled (the
//! simulator's gravity acts at the c.g.); at 50 km it is 3·10⁻⁶ of the aerodynamic pitch
//! stiffness.

use super::earth::Sphere;
use super::vehicle::{AirState, Loads, Vehicle, VehicleError};
use super::{Atmosphere, Vec3};
use crate::dynamics::rigid_body::{InitialCondition, MassProperties, RateFrame};
use crate::kinematics::Euler321;
use crate::orbital::{OrbitalError, ReferenceOrbit, ThrustLaw, Vehicle as OrbitalData};

/// Reference area used to turn m/S into a mass (m²); any value gives the same motion.
const AREA_M2: f64 = 1.0;

/// Etkin's vehicle (or any `[orbital]` vehicle) with a thrust law, trimmed in circular flight.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitalVehicle {
    data: OrbitalData,
    orbit: ReferenceOrbit,
    law: ThrustLaw,
}

impl OrbitalVehicle {
    /// The vehicle in circular flight at α = 0 at `altitude_m` (eqs. 10–15) with thrust law
    /// `law`.
    pub fn new(data: &OrbitalData, altitude_m: f64, law: ThrustLaw) -> Result<Self, OrbitalError> {
        Ok(OrbitalVehicle {
            orbit: ReferenceOrbit::new(data, altitude_m)?,
            data: data.clone(),
            law,
        })
    }

    /// The circular reference flight.
    pub fn orbit(&self) -> &ReferenceOrbit {
        &self.orbit
    }

    /// The paper's Earth: radius r_s, μ = g_s r_s² (eq. 8).
    pub fn earth(&self) -> Sphere {
        let r = self.data.earth_radius_m;
        Sphere {
            radius_m: r,
            gm_m3_s2: self.data.surface_gravity_m_s2 * r * r,
        }
    }

    /// The vehicle's atmosphere.
    pub fn atmosphere(&self) -> Atmosphere {
        Atmosphere::Standard(self.data.atmosphere)
    }

    /// The equilibrium (eqs. 10–15) as an initial condition: over the equator at longitude 0,
    /// heading east at u₀, wings level, α = γ = 0, pitching at q₀ = −u₀/r₀ relative to
    /// inertial space (the rate at which the local horizontal turns).
    pub fn equilibrium(&self) -> InitialCondition {
        InitialCondition {
            altitude_m: self.orbit.altitude_m,
            attitude: Euler321::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
            velocity_ned_m_s: [0.0, self.orbit.speed_m_s, 0.0],
            rates_rad_s: [0.0, self.orbit.pitch_rate_rad_s, 0.0],
            rates_relative_to: RateFrame::Inertial,
            ..Default::default()
        }
    }

    /// Thrust per unit mass T/m (m/s²) at speed V, density ρ and α.
    fn thrust_per_mass(&self, speed_m_s: f64, density_kg_m3: f64, alpha_rad: f64) -> f64 {
        let o = &self.orbit;
        let a = self.law.x_u + 2.0;
        let b = 1.0 - self.law.x_r;
        o.thrust_per_mass_m_s2
            * (speed_m_s / o.speed_m_s).powf(a)
            * (density_kg_m3 / o.density_kg_m3).powf(b)
            * (1.0 + self.law.thrust_alpha * alpha_rad)
    }
}

impl Vehicle for OrbitalVehicle {
    /// m = (m/S)·S, B = m k_y², and A, C with (A − C)/B = k₀ (A = B/2 for k₀ < 0, else
    /// C = B/2: a physical tensor for |k₀| ≤ 1; only B enters planar motion).
    fn mass_properties(&self) -> MassProperties {
        let d = &self.data;
        let m = d.mass_per_area_kg_m2 * AREA_M2;
        let b = m * d.radius_of_gyration_m.powi(2);
        let k0 = d.inertia_ratio;
        let (a, c) = if k0 < 0.0 {
            (0.5 * b, 0.5 * b - k0 * b)
        } else {
            (0.5 * b + k0 * b, 0.5 * b)
        };
        MassProperties::new(m, [a, b, c], [0.0; 3])
    }

    fn loads(
        &self,
        air: &AirState,
        _controls: &[f64],
        _states: &[f64],
        _state_rates: &mut [f64],
    ) -> Result<Loads, VehicleError> {
        let d = &self.data;
        let alpha = air.alpha_rad;
        let qs = air.qbar_pa * AREA_M2;
        let cl = d.cl0 + d.cl_alpha * alpha; // eq. 22
        let cd = d.cd0 + d.cd_alpha * alpha; // eq. 21
        let cm_q = d.cm_q_hat * d.length_m / (2.0 * self.orbit.speed_m_s);
        let cm = d.cm_alpha * alpha + cm_q * (air.rates_rad_s.y - self.orbit.pitch_rate_rad_s); // eq. 23
        let mass = d.mass_per_area_kg_m2 * AREA_M2;
        let thrust = mass * self.thrust_per_mass(air.airspeed_m_s, air.density_kg_m3, alpha);
        if !thrust.is_finite() {
            return Err(VehicleError::Model(format!(
                "the thrust law T0 (V/u0)^{} (rho/rho0)^{} is not finite at V = {} m/s, rho = {} \
                 kg/m^3",
                self.law.x_u + 2.0,
                1.0 - self.law.x_r,
                air.airspeed_m_s,
                air.density_kg_m3
            )));
        }
        let (sa, ca) = alpha.sin_cos();
        Ok(Loads {
            force_body_n: Vec3::new(
                thrust + qs * (cl * sa - cd * ca),
                0.0,
                -qs * (cl * ca + cd * sa),
            ),
            moment_body_n_m: Vec3::new(0.0, qs * d.length_m * cm, 0.0),
        })
    }
}
