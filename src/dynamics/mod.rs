//! Nonlinear rigid-body equations of motion over a flat, non-rotating Earth (Durham ch. 7):
//! 12 states — body velocities (u, v, w), body rates (p, q, r), Euler angles (φ, θ, ψ),
//! position (north, east, altitude) — plus any engine states, any control vector, forces and
//! moments from an [`aero::AeroModel`] and the [`propulsion`] engines, gravity, thrust-line
//! angle and offset, engine angular momentum and asymmetric thrust.
//!
//! Equations (Durham 2013): body-axis forces 7.1–7.2, moments 7.3 with the inertia tensor
//! [[Ixx, 0, −Ixz], [0, Iyy, 0], [−Ixz, 0, Izz]] and the engine angular momentum h_E added to
//! I ω in the gyroscopic term (ω̇ = I⁻¹[M − ω × (I ω + h_E)], Stevens & Lewis eq. 3.5-10),
//! Euler-angle kinematics 7.4, navigation 7.5; the air-data rates V̇, α̇, β̇ of 7.9.
//! Everything is SI; angles in radians. When the aerodynamics depend on α̇ the equations are
//! implicit in α̇ and are solved by fixed-point iteration (Durham §7.3.1 notes the issue).
//!
//! [`aero::AeroModel`]: crate::aero::AeroModel
//! [`propulsion`]: crate::propulsion

use serde::Serialize;

pub mod inertia;
pub mod rigid_body;

use crate::aero::{AeroModel, AirData, BodyCoefficients};
use crate::atmosphere::{AirError, AirModel};
use crate::effector::{ControlDef, ControlRole};
use crate::propulsion::Engine;
use crate::tables::TableError;

/// Index of u (m/s) in the state vector.
pub const U: usize = 0;
/// Index of v (m/s), body y velocity.
pub const V: usize = 1;
/// Index of w (m/s), body z velocity.
pub const W: usize = 2;
/// Index of the roll rate p (rad/s).
pub const P: usize = 3;
/// Index of the pitch rate q (rad/s).
pub const Q: usize = 4;
/// Index of the yaw rate r (rad/s).
pub const R: usize = 5;
/// Index of the bank angle φ (rad).
pub const PHI: usize = 6;
/// Index of the pitch attitude θ (rad).
pub const THETA: usize = 7;
/// Index of the heading ψ (rad).
pub const PSI: usize = 8;
/// Index of the north position (m), Durham eq. 7.5.
pub const NORTH: usize = 9;
/// Index of the east position (m).
pub const EAST: usize = 10;
/// Index of the altitude h (m), positive up.
pub const ALT: usize = 11;
/// Number of rigid-body states; engine states follow.
pub const N_RIGID: usize = 12;

/// Names and SI units of the 12 rigid-body states.
pub const RIGID_STATES: [(&str, &str); 12] = [
    ("u", "m/s"),
    ("v", "m/s"),
    ("w", "m/s"),
    ("p", "rad/s"),
    ("q", "rad/s"),
    ("r", "rad/s"),
    ("phi", "rad"),
    ("theta", "rad"),
    ("psi", "rad"),
    ("north", "m"),
    ("east", "m"),
    ("h", "m"),
];

/// Mass properties (SI, body axes).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigidBody {
    /// Mass m (kg).
    pub mass_kg: f64,
    /// Roll moment of inertia I_xx (kg·m²).
    pub ixx_kg_m2: f64,
    /// Pitch moment of inertia I_yy (kg·m²).
    pub iyy_kg_m2: f64,
    /// Yaw moment of inertia I_zz (kg·m²).
    pub izz_kg_m2: f64,
    /// I_xz, entering the tensor as −I_xz (Durham eq. 7.3).
    pub ixz_kg_m2: f64,
    /// Acceleration of gravity used by the model (m/s²).
    pub gravity_m_s2: f64,
}

/// Reference geometry and the moment transfer from the aerodynamic reference point to the
/// c.g.: Cm += CZ (x_ref − x_cg), Cn −= CY (x_ref − x_cg) c̄/b with x in fractions of c̄,
/// positive aft (Stevens & Lewis §3.5; this is M_cg = M_ref + (r_ref − r_cg) × F).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Geometry {
    /// Wing reference area S (m²).
    pub wing_area_m2: f64,
    /// Wing span b (m).
    pub span_m: f64,
    /// Mean aerodynamic chord c̄ (m).
    pub chord_m: f64,
    /// x of the aerodynamic moment reference point, fraction of c̄, positive aft (S&L XCGR).
    pub x_ref_cbar: f64,
    /// x of the c.g., fraction of c̄, positive aft (S&L XCG).
    pub x_cg_cbar: f64,
}

/// A complete nonlinear aircraft model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearModel {
    /// Mass and inertia.
    pub body: RigidBody,
    /// Reference geometry and moment reference point.
    pub geometry: Geometry,
    /// Atmosphere giving ρ and the speed of sound at the altitude.
    pub atmosphere: AirModel,
    /// Aerodynamic coefficients.
    pub aero: AeroModel,
    /// Engines (thrust, position, thrust-line angle, engine states).
    pub engines: Vec<Engine>,
    /// Engine angular momentum along body x (kg·m²/s), e.g. Stevens & Lewis's HX.
    pub engine_momentum_kg_m2_s: f64,
    /// Controls, in the order of the control vector.
    pub controls: Vec<ControlDef>,
    /// A reference condition (for derivative models: the file's reference), if any.
    pub reference: Option<ReferenceState>,
    /// Where the aerodynamic data are declared valid (the file's `[limits]`).
    pub envelope: crate::aero::Envelope,
}

/// A reference condition: airspeed, altitude, flight-path angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceState {
    /// True airspeed V (m/s).
    pub airspeed_m_s: f64,
    /// Geometric altitude h (m).
    pub altitude_m: f64,
    /// Flight-path angle γ (rad).
    pub gamma_rad: f64,
}

/// Why the state derivative could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The state vector has the wrong length.
    #[error("state vector has {got} entries, the model has {expected} states")]
    StateSize {
        /// States of the model (12 plus the engine states).
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// The control vector has the wrong length.
    #[error("control vector has {got} entries, the model has {expected} controls")]
    ControlSize {
        /// Controls of the model.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// Zero airspeed: α and β are undefined.
    #[error("airspeed must be positive (u = {u} m/s, v = {v} m/s, w = {w} m/s)")]
    NoAirspeed {
        /// Body x velocity u (m/s).
        u: f64,
        /// Body y velocity v (m/s).
        v: f64,
        /// Body z velocity w (m/s).
        w: f64,
    },
    /// A state or control is NaN or infinite.
    #[error("a state or control is not a finite number")]
    NotFinite,
    /// The atmosphere cannot be evaluated at the altitude.
    #[error("atmosphere: {0}")]
    Air(#[from] AirError),
    /// An aerodynamic or thrust table could not be evaluated.
    #[error("{0}")]
    Table(#[from] TableError),
    /// The fixed-point iteration on α̇ did not converge in 60 passes (its contraction factor,
    /// ≈ Z_ẇ/m, is not small).
    #[error("the α̇ iteration did not converge (the α̇ derivatives are too large for the mass)")]
    AlphaDot,
}

impl crate::error::Classify for DynamicsError {
    /// Wrong vector sizes are the caller's mistake; everything else happens at a state the
    /// analysis reached (a table left, no airspeed, the α̇ iteration): an analysis failure.
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            DynamicsError::StateSize { .. } | DynamicsError::ControlSize { .. } => ErrorKind::Input,
            _ => ErrorKind::Analysis,
        }
    }
}

/// Forces, moments and derived quantities at one state, with the state derivative.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// ẋ, in the order of the state vector.
    pub xdot: Vec<f64>,
    /// True airspeed V = √(u² + v² + w²) (m/s).
    pub airspeed_m_s: f64,
    /// Angle of attack α = atan2(w, u) (rad).
    pub alpha_rad: f64,
    /// Sideslip β = asin(v/V) (rad).
    pub beta_rad: f64,
    /// α̇ (rad/s) from the computed u̇ and ẇ (Durham eq. 7.9a).
    pub alpha_dot_rad_s: f64,
    /// Mach number V/a.
    pub mach: f64,
    /// Dynamic pressure q̄ = ½ρV² (Pa).
    pub qbar_pa: f64,
    /// Air density ρ at the altitude (kg/m³).
    pub density_kg_m3: f64,
    /// Body-axis coefficients about the c.g. (after the moment transfer).
    pub coefficients: BodyCoefficients,
    /// Total thrust force in body axes (N).
    pub thrust_body_n: [f64; 3],
    /// Sum of the engines' thrust magnitudes (N).
    pub thrust_n: f64,
    /// Lift and drag (N), normal and opposite to the velocity in the plane of symmetry.
    pub lift_n: f64,
    /// Drag D (N); lift and drag are aerodynamic only (no thrust component).
    pub drag_n: f64,
}

impl Evaluation {
    /// Lift coefficient C_L = −C_Z cos α + C_X sin α.
    pub fn cl(&self) -> f64 {
        let (s, c) = self.alpha_rad.sin_cos();
        -self.coefficients.cz * c + self.coefficients.cx * s
    }
    /// Drag coefficient C_D = −C_X cos α − C_Z sin α.
    pub fn cd(&self) -> f64 {
        let (s, c) = self.alpha_rad.sin_cos();
        -self.coefficients.cx * c - self.coefficients.cz * s
    }
}

impl NonlinearModel {
    /// Number of states (12 plus engine states).
    pub fn n_states(&self) -> usize {
        N_RIGID + self.engines.iter().map(Engine::n_states).sum::<usize>()
    }

    /// Number of controls.
    pub fn n_controls(&self) -> usize {
        self.controls.len()
    }

    /// Index of the control with a role.
    pub fn control_index(&self, role: ControlRole) -> Option<usize> {
        self.controls.iter().position(|c| c.role == Some(role))
    }

    /// Index of the control with a name.
    pub fn control_by_name(&self, name: &str) -> Option<usize> {
        self.controls.iter().position(|c| c.name == name)
    }

    /// State names and SI units, engines' states last.
    pub fn state_labels(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = RIGID_STATES
            .iter()
            .map(|(n, u)| (n.to_string(), u.to_string()))
            .collect();
        for e in &self.engines {
            if let Some((n, u)) = e.state_label() {
                out.push((n, u.to_string()));
            }
        }
        out
    }

    /// The state derivative ẋ = f(x, u) with forces, moments and air data.
    pub fn evaluate(&self, x: &[f64], u: &[f64]) -> Result<Evaluation, DynamicsError> {
        let n = self.n_states();
        if x.len() != n {
            return Err(DynamicsError::StateSize {
                expected: n,
                got: x.len(),
            });
        }
        if u.len() != self.controls.len() {
            return Err(DynamicsError::ControlSize {
                expected: self.controls.len(),
                got: u.len(),
            });
        }
        if x.iter().chain(u).any(|v| !v.is_finite()) {
            return Err(DynamicsError::NotFinite);
        }
        let mut alpha_dot = 0.0;
        let mut eval = self.evaluate_with_alpha_dot(x, u, alpha_dot)?;
        if self.aero.uses_alpha_dot() {
            // Fixed point α̇ = g(α̇): contraction factor ≈ Z_ẇ/m, tiny for real aircraft.
            let mut converged = false;
            for _ in 0..60 {
                let next = eval.alpha_dot_rad_s;
                if (next - alpha_dot).abs() <= 1e-15 * (1.0 + next.abs()) {
                    converged = true;
                    break;
                }
                alpha_dot = next;
                eval = self.evaluate_with_alpha_dot(x, u, alpha_dot)?;
            }
            if !converged {
                return Err(DynamicsError::AlphaDot);
            }
        }
        Ok(eval)
    }

    /// ẋ = f(x, u) with α̇ = 0 in the aerodynamics. At a steady state (u̇ = ẇ = 0, so α̇ = 0
    /// by eq. 7.9a) this equals [`NonlinearModel::evaluate`], and its residuals vanish
    /// exactly when those of the implicit equations do; trim uses it to skip the α̇
    /// iteration.
    pub fn evaluate_steady(&self, x: &[f64], u: &[f64]) -> Result<Evaluation, DynamicsError> {
        let n = self.n_states();
        if x.len() != n || u.len() != self.controls.len() {
            return self.evaluate(x, u);
        }
        if x.iter().chain(u).any(|v| !v.is_finite()) {
            return Err(DynamicsError::NotFinite);
        }
        self.evaluate_with_alpha_dot(x, u, 0.0)
    }

    fn evaluate_with_alpha_dot(
        &self,
        x: &[f64],
        u: &[f64],
        alpha_dot_in: f64,
    ) -> Result<Evaluation, DynamicsError> {
        let (ub, vb, wb) = (x[U], x[V], x[W]);
        let (p, q, r) = (x[P], x[Q], x[R]);
        let (phi, theta, psi) = (x[PHI], x[THETA], x[PSI]);
        let h = x[ALT];
        let vt = (ub * ub + vb * vb + wb * wb).sqrt();
        if vt <= 0.0 {
            return Err(DynamicsError::NoAirspeed {
                u: ub,
                v: vb,
                w: wb,
            });
        }
        let alpha = wb.atan2(ub);
        let beta = (vb / vt).clamp(-1.0, 1.0).asin();
        let air = self.atmosphere.air(h)?;
        let qbar = 0.5 * air.density_kg_m3 * vt * vt;
        let g = &self.geometry;
        let ad = AirData {
            airspeed_m_s: vt,
            alpha_rad: alpha,
            beta_rad: beta,
            alpha_dot_rad_s: alpha_dot_in,
            p,
            q,
            r,
            mach: vt / air.speed_of_sound_m_s,
            altitude_m: h,
            qbar_pa: qbar,
            density_kg_m3: air.density_kg_m3,
            span_m: g.span_m,
            chord_m: g.chord_m,
        };
        let mut c = self.aero.coefficients(&ad, u)?;
        // Moment transfer from the reference point to the c.g.
        let dx = g.x_ref_cbar - g.x_cg_cbar;
        c.cm += c.cz * dx;
        c.cn -= c.cy * dx * g.chord_m / g.span_m;
        let qs = qbar * g.wing_area_m2;
        let mut force = [qs * c.cx, qs * c.cy, qs * c.cz];
        let mut moment = [
            qs * g.span_m * c.c_roll,
            qs * g.chord_m * c.cm,
            qs * g.span_m * c.cn,
        ];
        // Engines.
        let mut thrust_body = [0.0; 3];
        let mut thrust_total = 0.0;
        let mut xdot = vec![0.0; x.len()];
        let mut k = N_RIGID;
        for e in &self.engines {
            let ns = e.n_states();
            let state = (ns == 1).then(|| x[k]);
            let (t, dstate) = e.thrust(&ad, u, state)?;
            if let Some(ds) = dstate {
                xdot[k] = ds;
            }
            k += ns;
            let (se, ce) = e.angle_rad.sin_cos();
            let f = [t * ce, 0.0, t * se];
            let rpos = e.position_m;
            let m_t = [
                rpos[1] * f[2] - rpos[2] * f[1],
                rpos[2] * f[0] - rpos[0] * f[2],
                rpos[0] * f[1] - rpos[1] * f[0],
            ];
            for i in 0..3 {
                thrust_body[i] += f[i];
                force[i] += f[i];
                moment[i] += m_t[i];
            }
            thrust_total += t;
        }
        let body = &self.body;
        let m = body.mass_kg;
        let grav = body.gravity_m_s2;
        let (sphi, cphi) = phi.sin_cos();
        let (sth, cth) = theta.sin_cos();
        let (spsi, cpsi) = psi.sin_cos();
        // Eq. 7.2a–c.
        let udot = force[0] / m - grav * sth + r * vb - q * wb;
        let vdot = force[1] / m + grav * sphi * cth + p * wb - r * ub;
        let wdot = force[2] / m + grav * cphi * cth + q * ub - p * vb;
        // Eq. 7.3 with the engine angular momentum: ω̇ = I⁻¹ [M − ω × (I ω + h_E)].
        let (ixx, iyy, izz, ixz) = (
            body.ixx_kg_m2,
            body.iyy_kg_m2,
            body.izz_kg_m2,
            body.ixz_kg_m2,
        );
        let hx = ixx * p - ixz * r + self.engine_momentum_kg_m2_s;
        let hy = iyy * q;
        let hz = -ixz * p + izz * r;
        let l = moment[0] - (q * hz - r * hy);
        let mm = moment[1] - (r * hx - p * hz);
        let nn = moment[2] - (p * hy - q * hx);
        let id = ixx * izz - ixz * ixz;
        let pdot = (izz * l + ixz * nn) / id;
        let qdot = mm / iyy;
        let rdot = (ixz * l + ixx * nn) / id;
        // Eq. 7.4a–c.
        let phidot = p + (q * sphi + r * cphi) * sth / cth;
        let thetadot = q * cphi - r * sphi;
        let psidot = (q * sphi + r * cphi) / cth;
        // Eq. 7.5a–c.
        let north = ub * cth * cpsi
            + vb * (sphi * sth * cpsi - cphi * spsi)
            + wb * (cphi * sth * cpsi + sphi * spsi);
        let east = ub * cth * spsi
            + vb * (sphi * sth * spsi + cphi * cpsi)
            + wb * (cphi * sth * spsi - sphi * cpsi);
        let hdot = ub * sth - vb * sphi * cth - wb * cphi * cth;
        xdot[..N_RIGID].copy_from_slice(&[
            udot, vdot, wdot, pdot, qdot, rdot, phidot, thetadot, psidot, north, east, hdot,
        ]);
        // Eq. 7.9a.
        let alpha_dot = (ub * wdot - wb * udot) / (ub * ub + wb * wb);
        let (sa, ca) = alpha.sin_cos();
        let fa = [qs * c.cx, qs * c.cz];
        let lift = -fa[1] * ca + fa[0] * sa;
        let drag = -fa[0] * ca - fa[1] * sa;
        Ok(Evaluation {
            xdot,
            airspeed_m_s: vt,
            alpha_rad: alpha,
            beta_rad: beta,
            alpha_dot_rad_s: alpha_dot,
            mach: ad.mach,
            qbar_pa: qbar,
            density_kg_m3: air.density_kg_m3,
            coefficients: c,
            thrust_body_n: thrust_body,
            thrust_n: thrust_total,
            lift_n: lift,
            drag_n: drag,
        })
    }
}

/// Body velocities from airspeed, angle of attack and sideslip:
/// u = V cos α cos β, v = V sin β, w = V sin α cos β.
pub fn body_velocity(airspeed: f64, alpha: f64, beta: f64) -> [f64; 3] {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    [airspeed * ca * cb, airspeed * sb, airspeed * sa * cb]
}

/// Air-data rates (V̇, α̇, β̇) from body velocities and their rates, Durham eq. 7.9a–c.
pub fn wind_rates(x: &[f64], xdot: &[f64]) -> (f64, f64, f64) {
    let (u, v, w) = (x[U], x[V], x[W]);
    let (ud, vd, wd) = (xdot[U], xdot[V], xdot[W]);
    let vt = (u * u + v * v + w * w).sqrt();
    let vtdot = (u * ud + v * vd + w * wd) / vt;
    let alphadot = (u * wd - w * ud) / (u * u + w * w);
    let betadot = (vt * vd - v * vtdot) / (vt * (u * u + w * w).sqrt());
    (vtdot, alphadot, betadot)
}

/// Body-axis aerodynamic and propulsive loads about the c.g. (gravity excluded), from
/// [`NonlinearModel::body_loads`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BodyLoads {
    /// (X, Y, Z) in body axes (N): aerodynamic force plus thrust.
    pub force_n: [f64; 3],
    /// (L, M, N) about the c.g. (N·m): aerodynamic moment after the moment transfer plus
    /// the thrust moments.
    pub moment_n_m: [f64; 3],
    /// Sum of the engines' thrust magnitudes (N).
    pub thrust_n: f64,
}

impl NonlinearModel {
    /// The body-axis forces and moments of [`NonlinearModel::evaluate`] at an air-relative
    /// state, for integrators that carry their own kinematics and gravity (the 6-DOF
    /// simulator, `crate::simulate`): the same coefficient build-up, moment transfer
    /// (Stevens & Lewis §3.5) and engine forces and moments, without the flat-Earth
    /// equations of motion. `air` gives V, α, β, α̇, p, q, r, Mach, h, q̄ and ρ (its span and
    /// chord are taken from the model's geometry); `engine_states` are the states after the
    /// 12 rigid-body ones, and their rates are written to `engine_rates`.
    pub fn body_loads(
        &self,
        air: &AirData,
        u: &[f64],
        engine_states: &[f64],
        engine_rates: &mut [f64],
    ) -> Result<BodyLoads, DynamicsError> {
        let n_engine = self.n_states() - N_RIGID;
        if engine_states.len() != n_engine || engine_rates.len() != n_engine {
            return Err(DynamicsError::StateSize {
                expected: N_RIGID + n_engine,
                got: N_RIGID + engine_states.len(),
            });
        }
        if u.len() != self.controls.len() {
            return Err(DynamicsError::ControlSize {
                expected: self.controls.len(),
                got: u.len(),
            });
        }
        if u.iter().chain(engine_states).any(|v| !v.is_finite()) {
            return Err(DynamicsError::NotFinite);
        }
        let g = &self.geometry;
        let ad = AirData {
            span_m: g.span_m,
            chord_m: g.chord_m,
            ..*air
        };
        let mut c = self.aero.coefficients(&ad, u)?;
        let dx = g.x_ref_cbar - g.x_cg_cbar;
        c.cm += c.cz * dx;
        c.cn -= c.cy * dx * g.chord_m / g.span_m;
        let qs = ad.qbar_pa * g.wing_area_m2;
        let mut force = [qs * c.cx, qs * c.cy, qs * c.cz];
        let mut moment = [
            qs * g.span_m * c.c_roll,
            qs * g.chord_m * c.cm,
            qs * g.span_m * c.cn,
        ];
        let mut thrust_total = 0.0;
        let mut k = 0;
        for e in &self.engines {
            let ns = e.n_states();
            let state = (ns == 1).then(|| engine_states[k]);
            let (t, dstate) = e.thrust(&ad, u, state)?;
            if let Some(ds) = dstate {
                engine_rates[k] = ds;
            }
            k += ns;
            let (se, ce) = e.angle_rad.sin_cos();
            let f = [t * ce, 0.0, t * se];
            let r = e.position_m;
            let m_t = [
                r[1] * f[2] - r[2] * f[1],
                r[2] * f[0] - r[0] * f[2],
                r[0] * f[1] - r[1] * f[0],
            ];
            for i in 0..3 {
                force[i] += f[i];
                moment[i] += m_t[i];
            }
            thrust_total += t;
        }
        Ok(BodyLoads {
            force_n: force,
            moment_n_m: moment,
            thrust_n: thrust_total,
        })
    }
}
