//! The nonlinear longitudinal equations over a spherical, non-rotating Earth: paper eqs. 1–6
//! (physical variables, the range equation 4 left out as it is uncoupled) and their
//! non-dimensional form, eqs. 16–20, written in the perturbation ΔY (eq. 24) and time τ
//! (eq. 29). They are here so that the analytic Jacobian of [`super::linear`] can be checked
//! against numerical differentiation; the aerodynamic model is eqs. 21–23.

use super::{OrbitalError, ReferenceOrbit, ThrustLaw, Vehicle};
use crate::atmosphere;

/// Density at radius r (m) from the vehicle's atmosphere.
fn density(vehicle: &Vehicle, r_m: f64) -> Result<f64, OrbitalError> {
    Ok(atmosphere::evaluate(vehicle.atmosphere, r_m - vehicle.earth_radius_m)?.density_kg_m3)
}

/// The thrust law as a function T̂(û, r̂, α) that is linear in the perturbations and has the
/// law's slopes: T̂ = 1 + (X_u + 2)(û − 1) + |σ₁|(X_r − 1)(r̂ − 1) + (∂T̂/∂α) α (eqs. 25–27
/// solved for the partial derivatives of T̂).
pub fn linear_thrust(orbit: &ReferenceOrbit, law: &ThrustLaw) -> impl Fn(f64, f64, f64) -> f64 {
    let (tu, tr, ta) = (
        law.x_u + 2.0,
        orbit.sigma1.abs() * (law.x_r - 1.0),
        law.thrust_alpha,
    );
    move |u_hat, r_hat, alpha| 1.0 + tu * (u_hat - 1.0) + tr * (r_hat - 1.0) + ta * alpha
}

/// dΔY/dτ of eqs. 16–20 (divided by ω, eq. 29) at the perturbation `dy` = (Δû, γ, Δr̂, α, Δq̂),
/// with thrust T̂ = `thrust_hat`(û, r̂, α) and the aerodynamic model of eqs. 21–23.
pub fn rates_nondimensional(
    vehicle: &Vehicle,
    orbit: &ReferenceOrbit,
    thrust_hat: &dyn Fn(f64, f64, f64) -> f64,
    dy: &[f64; 5],
) -> Result<[f64; 5], OrbitalError> {
    let v = vehicle;
    let o = orbit;
    let (u, gamma, r, alpha) = (1.0 + dy[0], dy[1], 1.0 + dy[2], dy[3]);
    let q_hat = dy[4] - 1.0 / o.eta;
    let rho_hat = density(v, r * o.radius_m)? / o.density_kg_m3;
    let t_hat = thrust_hat(u, r, alpha);
    let cd = v.cd0 + v.cd_alpha * alpha; // eq. 21
    let cl = v.cl0 + v.cl_alpha * alpha; // eq. 22
    let cm = v.cm_alpha * alpha + v.cm_q_hat * dy[4]; // eq. 23, per unit q̂ − q̂₀
    let (mu, s2) = (o.mu, o.s * o.s);
    let f = [
        // eq. 16
        mu * v.cd0 * t_hat * alpha.cos() - mu * rho_hat * u * u * cd - gamma.sin() / (r * r),
        // eq. 17
        mu * v.cd0 * t_hat * alpha.sin() / u + mu * rho_hat * u * cl
            - (1.0 / (r * r) - s2 * u * u / r) * gamma.cos() / u,
        // eq. 18
        s2 * u * gamma.sin(),
        // eq. 19
        s2 * o.eta * q_hat - mu * v.cd0 * t_hat * alpha.sin() / u - mu * rho_hat * u * cl
            + gamma.cos() / (u * r * r),
        // eq. 20
        2.0 * mu * o.delta * rho_hat * u * u * cm
            - 3.0 * o.k0 / (2.0 * o.eta * r.powi(3)) * (2.0 * (gamma + alpha)).sin(),
    ];
    Ok(f.map(|x| x / o.omega))
}

/// dx/dt of eqs. 1–3, 5, 6 at x = (u, γ, r, α, q) in SI (m/s, rad, m, rad, rad/s), with thrust
/// per unit mass T/m = `thrust_per_mass`(u, r, α) (m/s²), gravity g = g_s (r_s/r)² (eq. 8),
/// ρ(r) from the vehicle's atmosphere, and C_m = C_mα α + C_mq (q − q₀) (eq. 23) with
/// C_mq = C_mq̂ L/(2u₀).
pub fn rates_physical(
    vehicle: &Vehicle,
    orbit: &ReferenceOrbit,
    thrust_per_mass: &dyn Fn(f64, f64, f64) -> f64,
    x: &[f64; 5],
) -> Result<[f64; 5], OrbitalError> {
    let v = vehicle;
    let [u, gamma, r, alpha, q] = *x;
    let rho = density(v, r)?;
    let g = v.surface_gravity_m_s2 * (v.earth_radius_m / r).powi(2);
    let t = thrust_per_mass(u, r, alpha);
    let cd = v.cd0 + v.cd_alpha * alpha;
    let cl = v.cl0 + v.cl_alpha * alpha;
    let cm_q = v.cm_q_hat * v.length_m / (2.0 * orbit.speed_m_s);
    let cm = v.cm_alpha * alpha + cm_q * (q - orbit.pitch_rate_rad_s);
    let s_over_m = 1.0 / v.mass_per_area_kg_m2;
    let k_y2 = v.radius_of_gyration_m.powi(2);
    Ok([
        // eq. 1
        t * alpha.cos() - rho * s_over_m * cd * u * u / 2.0 - g * gamma.sin(),
        // eq. 2
        t * alpha.sin() / u + rho * s_over_m * cl * u / 2.0 - (g - u * u / r) * gamma.cos() / u,
        // eq. 3
        u * gamma.sin(),
        // eq. 5
        q - t * alpha.sin() / u - rho * s_over_m * cl * u / 2.0 + g * gamma.cos() / u,
        // eq. 6, with S/B = (S/m)/k_y²
        rho * s_over_m * v.length_m * cm * u * u / (2.0 * k_y2)
            - 1.5 * g / r * v.inertia_ratio * (2.0 * (gamma + alpha)).sin(),
    ])
}

/// The equilibrium state of eqs. 10–15 in physical variables: (u₀, 0, r₀, 0, q₀).
pub fn equilibrium_state(orbit: &ReferenceOrbit) -> [f64; 5] {
    [
        orbit.speed_m_s,
        0.0,
        orbit.radius_m,
        0.0,
        orbit.pitch_rate_rad_s,
    ]
}
