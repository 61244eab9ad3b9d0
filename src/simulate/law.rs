//! A control law of [`crate::control`] (Durham ch. 12, u = K y + r, positive feedback) ready
//! to be closed around the nonlinear 6-DOF equations ([`super::closed_loop`]): the law's filters and actuators are integrated as
//! extra states beside the rigid body's, the actuators' position and rate limits applied.
//!
//! * Measurements y are perturbations from a reference state (the trim), computed from the
//!   nonlinear state and expressed in the units of the linear models the law is designed on
//!   (angles in rad, rates in rad/s, speeds and heights in the run's unit system):
//!   y = y(x) − y(x_trim). The measured signals are the states of the linear models
//!   (`u`, `v`, `w` air-relative body velocities, `p`, `q`, `r`, `phi`, `theta`, `psi`, `h`)
//!   and `alpha`, `beta`, `gamma` (flight-path angle from the NED velocity), `hdot` and
//!   `nz`, the normal load factor −F_z/(m g₀) of the aerodynamic and propulsive force in
//!   the stability axes of the reference (the body axes turned by the trim's α: the
//!   specific force normal to the trim flight path at the c.g., in g, of which the linear
//!   models' `nz`, (V q − ẇ)/g − sin γ θ, is the linearization), and `nz_pilot`, the same
//!   at a pilot station x_p ahead of the c.g., n_z + x_p q̇/g₀ with q̇ the body pitch
//!   acceleration (the linear models' `nz_pilot`, Δn_z + x_p q̇/g). The load factors depend
//!   on the deflections, so an `nz` or `nz_pilot` path must reach the surfaces through
//!   actuators: a static one would be an algebraic loop.
//! * Commands are totals: u_cmd = u_trim + H (Δr + Σ k F(s) y), with Δr the pilot's input
//!   (the schedule's increment on the trim controls) and H = (I − G)⁻¹ the interconnects.
//! * An actuator's state is the actual (total) deflection: ẋ_a = (u_cmd − x_a)/τ, the rate
//!   clipped to ±rate limit, held at a position stop while the command pushes past it (it
//!   leaves as soon as the command turns back) — the semantics of
//!   [`crate::control::saturation`], applied to the total deflection (SI: rad, rad/s).
//!
//! The ODE state is the rigid body's, then one state per actuator, then the filters'
//! states, path by path. Nothing is allocated per evaluation: the work vectors live on the
//! stack ([`MAX_CONTROLS`] controls, [`MAX_PATHS`] paths).

use serde::Serialize;

use super::rigid_body::{Kinematics, MAX_CONTROLS};
use super::vehicle::Loads;
use crate::control::{ActuatorLimits, ControlError, Law};
use crate::units::{FOOT, UnitSystem};

/// The most feedback paths a law may have in the nonlinear simulation (the measurements live
/// on the stack).
pub const MAX_PATHS: usize = 32;

/// A signal the law measures on the nonlinear state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measured {
    /// Air-relative body x velocity.
    U,
    /// Air-relative body y velocity.
    V,
    /// Air-relative body z velocity.
    W,
    /// Roll rate (rad/s).
    P,
    /// Pitch rate (rad/s).
    Q,
    /// Yaw rate (rad/s).
    R,
    /// Bank angle (rad).
    Phi,
    /// Pitch angle (rad).
    Theta,
    /// Heading (rad).
    Psi,
    /// Altitude.
    Height,
    /// Angle of attack (rad).
    Alpha,
    /// Sideslip (rad).
    Beta,
    /// Flight-path angle relative to the Earth (rad).
    Gamma,
    /// Rate of climb.
    Hdot,
    /// Normal load factor at the c.g. in the reference's stability axes, −F_z/(m g₀) (g).
    Nz,
    /// The same at the pilot station x_p ahead of the c.g.: n_z + x_p q̇/g₀ (g).
    NzPilot,
}

/// The names [`Measured::from_name`] knows, for messages.
pub const MEASURED_NAMES: &str =
    "u, v, w, p, q, r, phi, theta, psi, h, alpha, beta, gamma, hdot, nz, nz_pilot";

impl Measured {
    /// The signal named as in the linear models (`q`, `alpha`, `gamma`, …).
    pub fn from_name(name: &str) -> Option<Measured> {
        Some(match name {
            "u" => Measured::U,
            "v" => Measured::V,
            "w" => Measured::W,
            "p" => Measured::P,
            "q" => Measured::Q,
            "r" => Measured::R,
            "phi" => Measured::Phi,
            "theta" => Measured::Theta,
            "psi" => Measured::Psi,
            "h" => Measured::Height,
            "alpha" => Measured::Alpha,
            "beta" => Measured::Beta,
            "gamma" => Measured::Gamma,
            "hdot" => Measured::Hdot,
            "nz" => Measured::Nz,
            "nz_pilot" => Measured::NzPilot,
            _ => return None,
        })
    }

    /// The value at `k` in SI (m, m/s, rad, rad/s; g for the load factors, which are `nz`:
    /// (n_z, n_z at the pilot), since they need the loads, not only the kinematics).
    pub fn si(self, k: &Kinematics, nz: (f64, f64)) -> f64 {
        let vb = k.air.velocity_air_body_m_s;
        let w = k.air.rates_rad_s;
        let v = k.velocity_ned_m_s;
        match self {
            Measured::U => vb.x,
            Measured::V => vb.y,
            Measured::W => vb.z,
            Measured::P => w.x,
            Measured::Q => w.y,
            Measured::R => w.z,
            Measured::Phi => k.attitude_ned.x,
            Measured::Theta => k.attitude_ned.y,
            Measured::Psi => k.attitude_ned.z,
            Measured::Height => k.altitude_m,
            Measured::Alpha => k.air.alpha_rad,
            Measured::Beta => k.air.beta_rad,
            Measured::Gamma => {
                let speed = v.norm();
                if speed > 0.0 {
                    (-v.z / speed).clamp(-1.0, 1.0).asin()
                } else {
                    0.0
                }
            }
            Measured::Hdot => -v.z,
            Measured::Nz => nz.0,
            Measured::NzPilot => nz.1,
        }
    }

    /// Model units per SI unit: lengths and speeds in feet for imperial models.
    fn scale(self, units: UnitSystem) -> f64 {
        let length = matches!(
            self,
            Measured::U | Measured::V | Measured::W | Measured::Height | Measured::Hdot
        );
        match (length, units) {
            (true, UnitSystem::Imperial) => 1.0 / FOOT,
            _ => 1.0,
        }
    }

    /// Whether the value is a load factor (`nz`, `nz_pilot`), which needs the loads.
    pub fn is_load_factor(self) -> bool {
        matches!(self, Measured::Nz | Measured::NzPilot)
    }

    /// Whether the value is an angle that wraps (heading, bank).
    pub(super) fn wraps(self) -> bool {
        matches!(self, Measured::Psi | Measured::Phi)
    }
}

/// One feedback path of the law.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Path {
    pub(super) input: usize,
    pub(super) measured: Measured,
    pub(super) scale: f64,
    pub(super) reference: f64,
    pub(super) gain: f64,
    /// Filter realization: A (row-major n×n), b, c, d.
    pub(super) fa: Vec<f64>,
    pub(super) fb: Vec<f64>,
    pub(super) fc: Vec<f64>,
    pub(super) fd: f64,
    /// Index of its first state among the law's states.
    pub(super) offset: usize,
}

/// An actuator of the law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawActuator {
    /// Index of the control it drives.
    pub input: usize,
    /// Its name, `<control>_actuator`.
    pub name: String,
    /// Time constant τ (s).
    pub time_constant_s: f64,
    /// Position and rate limits (SI, total deflection).
    #[serde(skip)]
    pub limits: ActuatorLimits,
}

/// A law ready to be closed around the nonlinear equations
/// ([`super::closed_loop::ClosedLoopSystem`]).
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearLaw {
    pub(super) paths: Vec<Path>,
    actuators: Vec<LawActuator>,
    /// For each control, the index of its actuator.
    pub(super) actuated: Vec<Option<usize>>,
    /// H = (I − G)⁻¹, row-major m×m.
    pub(super) gear: Vec<f64>,
    n_filter: usize,
    /// The reference's angle of attack, which turns body axes into its stability axes.
    alpha_ref_rad: f64,
    /// The pilot station ahead of the c.g. (m), for `nz_pilot`.
    pilot_x_m: Option<f64>,
}

fn invalid(message: String) -> ControlError {
    ControlError::Invalid(message)
}

impl NonlinearLaw {
    /// The laws of `laws`, applied in order (each law's paths add to the command of the
    /// loops before it, so they are one law; an actuator or interconnect of a later law on
    /// an input an earlier law feeds would sit outside those loops, and is refused), for a vehicle with the `controls` named; the
    /// measured signals in the units of linear models in `units`. Reference values are
    /// zero until [`Self::set_reference`]. No pilot station: see [`Self::with_pilot`].
    pub fn new(laws: &[Law], controls: &[String], units: UnitSystem) -> Result<Self, ControlError> {
        Self::with_pilot(laws, controls, units, None)
    }

    /// [`Self::new`] with the pilot station `pilot_x_m` ahead of the c.g. (m), which an
    /// `nz_pilot` path needs.
    pub fn with_pilot(
        laws: &[Law],
        controls: &[String],
        units: UnitSystem,
        pilot_x_m: Option<f64>,
    ) -> Result<Self, ControlError> {
        let m = controls.len();
        if m > MAX_CONTROLS {
            return Err(invalid(format!("at most {MAX_CONTROLS} controls")));
        }
        let index = |name: &str| {
            controls
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| ControlError::UnknownInput {
                    name: name.to_string(),
                    model: "nonlinear".to_string(),
                    known: controls.join(", "),
                })
        };
        let mut actuators: Vec<LawActuator> = Vec::new();
        let mut actuated = vec![None; m];
        let mut paths = Vec::new();
        let mut g = vec![0.0; m * m];
        let mut n_filter = 0;
        for (k, law) in laws.iter().enumerate() {
            // A later law's actuator or interconnect on an input an earlier law feeds would
            // act outside their loops, which one merged law cannot represent.
            if let Some((what, input)) = law.outside_of(&laws[..k]) {
                return Err(invalid(format!(
                    "law {} puts an {what} on `{input}`, which an earlier law already feeds: the \
                     nonlinear simulation closes the laws as one, so give the {what} in the \
                     same law as the loops it belongs to",
                    k + 1
                )));
            }
            for a in &law.actuators {
                let i = index(&a.input)?;
                if !(a.time_constant.is_finite() && a.time_constant > 0.0) {
                    return Err(invalid(format!(
                        "actuator on `{}`: time constant {} must be positive",
                        a.input, a.time_constant
                    )));
                }
                if actuated[i].is_some() {
                    return Err(invalid(format!("two actuators on `{}`", a.input)));
                }
                actuated[i] = Some(actuators.len());
                actuators.push(LawActuator {
                    input: i,
                    name: format!("{}_actuator", a.input),
                    time_constant_s: a.time_constant,
                    limits: a.limits,
                });
            }
            for f in &law.feedback {
                let input = index(&f.input)?;
                let measured =
                    Measured::from_name(&f.output).ok_or_else(|| ControlError::UnknownOutput {
                        name: f.output.clone(),
                        reason: format!(
                            "the nonlinear simulation measures {MEASURED_NAMES} (not `{}`)",
                            f.output
                        ),
                    })?;
                if measured == Measured::NzPilot && !pilot_x_m.is_some_and(f64::is_finite) {
                    return Err(ControlError::UnknownOutput {
                        name: f.output.clone(),
                        reason: "no pilot station given (the pilot's x position ahead of the \
                                 c.g., --pilot-x)"
                            .to_string(),
                    });
                }
                if !f.gain.is_finite() {
                    return Err(invalid(format!(
                        "gain {} from `{}` to `{}` is not finite",
                        f.gain, f.output, f.input
                    )));
                }
                let (fa, fb, fc, fd) = match &f.filter {
                    Some(flt) => flt.realization()?,
                    None => (nalgebra::DMatrix::zeros(0, 0), Vec::new(), Vec::new(), 1.0),
                };
                let nf = fb.len();
                paths.push(Path {
                    input,
                    measured,
                    scale: measured.scale(units),
                    reference: 0.0,
                    gain: f.gain,
                    fa: (0..nf * nf).map(|k| fa[(k / nf, k % nf)]).collect(),
                    fb,
                    fc,
                    fd,
                    offset: n_filter,
                });
                n_filter += nf;
            }
            for ic in &law.interconnects {
                let (i, j) = (index(&ic.input)?, index(&ic.from)?);
                if !ic.gain.is_finite() || i == j {
                    return Err(invalid(format!(
                        "interconnect {} = {}·{}: an input geared to itself or a gear ratio \
                         that is not finite",
                        ic.input, ic.gain, ic.from
                    )));
                }
                g[i * m + j] += ic.gain;
            }
        }
        if paths.len() > MAX_PATHS {
            return Err(invalid(format!("at most {MAX_PATHS} feedback paths")));
        }
        let ig =
            nalgebra::DMatrix::from_fn(m, m, |i, j| f64::from(u8::from(i == j)) - g[i * m + j]);
        let det = ig.determinant();
        let h = ig
            .try_inverse()
            .filter(|_| det.is_finite() && det.abs() >= 1e-12)
            .ok_or_else(|| {
                invalid(format!(
                    "the interconnects form a loop that cannot be solved (det(I − G) = {det:.3e})"
                ))
            })?;
        for p in &mut paths {
            p.offset += actuators.len();
        }
        // An `nz` path reaching an input that has no actuator (itself or through the
        // interconnects) is an algebraic loop: the load factor depends on that deflection.
        for p in paths.iter().filter(|p| p.measured.is_load_factor()) {
            if let Some(i) =
                (0..m).find(|&i| actuated[i].is_none() && h[(i, p.input)].abs() > 1e-12)
            {
                let name = if p.measured == Measured::Nz {
                    "nz"
                } else {
                    "nz_pilot"
                };
                return Err(invalid(format!(
                    "`{name}` fed back to `{}` reaches `{}`, which has no actuator: the load \
                     factor depends on that deflection, an algebraic loop the simulation does \
                     not solve; give `{}` an actuator (e.g. --actuator {}=0.05s)",
                    controls[p.input], controls[i], controls[i], controls[i]
                )));
            }
        }
        Ok(NonlinearLaw {
            paths,
            actuators,
            actuated,
            gear: (0..m * m).map(|k| h[(k / m, k % m)]).collect(),
            n_filter,
            alpha_ref_rad: 0.0,
            pilot_x_m,
        })
    }

    /// Measure every path's reference value at `k` with the vehicle's `loads` and body
    /// pitch acceleration `qdot_rad_s2` there (the trim) on a vehicle of `mass_kg`: y is
    /// then y(x) − y(trim).
    pub fn set_reference(&mut self, k: &Kinematics, loads: &Loads, qdot_rad_s2: f64, mass_kg: f64) {
        self.alpha_ref_rad = k.air.alpha_rad;
        let nz = self.load_factors(loads, qdot_rad_s2, mass_kg);
        for p in &mut self.paths {
            p.reference = p.scale * p.measured.si(k, nz);
        }
    }

    /// The normal load factor of `loads` on a vehicle of `mass_kg`, in the stability axes
    /// of the reference: −(F_z cos α_ref − F_x sin α_ref)/(m g₀).
    pub fn load_factor(&self, loads: &Loads, mass_kg: f64) -> f64 {
        let f = &loads.force_body_n;
        let (s, c) = self.alpha_ref_rad.sin_cos();
        -(f.z * c - f.x * s) / (mass_kg * crate::units::G0)
    }

    /// (n_z, n_z at the pilot station) of `loads` and the body pitch acceleration
    /// `qdot_rad_s2` on a vehicle of `mass_kg`: [`Self::load_factor`] and that plus
    /// x_p q̇/g₀ (zero without a pilot station).
    pub fn load_factors(&self, loads: &Loads, qdot_rad_s2: f64, mass_kg: f64) -> (f64, f64) {
        let nz = self.load_factor(loads, mass_kg);
        let xp = self.pilot_x_m.unwrap_or(0.0);
        (nz, nz + xp * qdot_rad_s2 / crate::units::G0)
    }

    /// Whether a path measures a load factor (which needs the loads at the deflections).
    pub fn measures_nz(&self) -> bool {
        self.paths.iter().any(|p| p.measured.is_load_factor())
    }

    /// Number of law states (actuators, then filter states).
    pub fn n_states(&self) -> usize {
        self.actuators.len() + self.n_filter
    }

    /// The actuators.
    pub fn actuators(&self) -> &[LawActuator] {
        &self.actuators
    }

    /// The law's initial states: actuators at `trim` (the total trim deflection), filters
    /// at rest.
    pub fn initial_states(&self, trim: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.n_states()];
        for (k, a) in self.actuators.iter().enumerate() {
            x[k] = a
                .limits
                .position
                .map_or(trim[a.input], |(lo, hi)| trim[a.input].clamp(lo, hi));
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Actuator, Feedback};

    fn names() -> Vec<String> {
        ["throttle", "elevator"].map(String::from).to_vec()
    }

    fn path(input: &str, output: &str) -> Feedback {
        Feedback {
            input: input.into(),
            output: output.into(),
            gain: 0.2,
            filter: None,
        }
    }

    fn actuator(input: &str) -> Actuator {
        Actuator {
            input: input.into(),
            time_constant: 0.05,
            limits: ActuatorLimits::default(),
        }
    }

    #[test]
    fn one_law_with_its_actuator_is_accepted_and_laid_out() {
        let law = Law {
            feedback: vec![path("elevator", "q")],
            actuators: vec![actuator("elevator")],
            interconnects: vec![],
        };
        let nl = NonlinearLaw::new(&[law], &names(), UnitSystem::Imperial).unwrap();
        assert_eq!(nl.n_states(), 1);
        assert_eq!(nl.actuators()[0].name, "elevator_actuator");
        assert_eq!(nl.actuated, vec![None, Some(0)]);
        assert_eq!(nl.gear, vec![1.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn an_actuator_outside_an_earlier_loop_is_refused() {
        let inner = Law {
            feedback: vec![path("elevator", "q")],
            ..Default::default()
        };
        let outer = Law {
            actuators: vec![actuator("elevator")],
            ..Default::default()
        };
        let e = NonlinearLaw::new(&[inner, outer], &names(), UnitSystem::Si).unwrap_err();
        assert!(
            e.to_string()
                .contains("law 2 puts an actuator on `elevator`"),
            "{e}"
        );
    }

    #[test]
    fn unknown_names_are_input_errors_naming_them() {
        let law = Law {
            feedback: vec![path("elevator", "n_z")],
            ..Default::default()
        };
        let e = NonlinearLaw::new(&[law], &names(), UnitSystem::Si).unwrap_err();
        assert!(matches!(e, ControlError::UnknownOutput { ref name, .. } if name == "n_z"));
        let law = Law {
            feedback: vec![path("rudder", "q")],
            ..Default::default()
        };
        let e = NonlinearLaw::new(&[law], &names(), UnitSystem::Si).unwrap_err();
        assert!(e.to_string().contains("`rudder`"), "{e}");
    }

    #[test]
    fn pilot_load_factor_needs_a_station_and_an_actuator() {
        let law = |actuators| Law {
            feedback: vec![path("elevator", "nz_pilot")],
            actuators,
            ..Default::default()
        };
        let e = NonlinearLaw::new(&[law(vec![actuator("elevator")])], &names(), UnitSystem::Si)
            .unwrap_err();
        assert!(e.to_string().contains("pilot station"), "{e}");
        let e = NonlinearLaw::with_pilot(&[law(vec![])], &names(), UnitSystem::Si, Some(4.0))
            .unwrap_err();
        assert!(e.to_string().contains("`nz_pilot` fed back"), "{e}");
        let nl = NonlinearLaw::with_pilot(
            &[law(vec![actuator("elevator")])],
            &names(),
            UnitSystem::Si,
            Some(4.0),
        )
        .unwrap();
        assert!(nl.measures_nz());
        // n_z + x_p q̇/g₀: 2 rad/s² at 4 m adds 8/g₀.
        let loads = Loads {
            force_body_n: crate::kinematics::Vec3::new(0.0, 0.0, -2.0 * crate::units::G0),
            ..Default::default()
        };
        let (nz, nzp) = nl.load_factors(&loads, 2.0, 1.0);
        assert_eq!(nz, 2.0);
        assert!((nzp - (2.0 + 8.0 / crate::units::G0)).abs() < 1e-15);
    }

    #[test]
    fn load_factor_feedback_needs_an_actuator_on_every_surface_it_reaches() {
        let nz = || Law {
            feedback: vec![path("elevator", "nz")],
            ..Default::default()
        };
        let e = NonlinearLaw::new(&[nz()], &names(), UnitSystem::Si).unwrap_err();
        assert!(e.to_string().contains("algebraic loop"), "{e}");
        let with_actuator = Law {
            actuators: vec![actuator("elevator")],
            ..nz()
        };
        let nl = NonlinearLaw::new(
            std::slice::from_ref(&with_actuator),
            &names(),
            UnitSystem::Si,
        )
        .unwrap();
        assert!(nl.measures_nz());
        // Geared on to the throttle, which has no actuator: refused, naming it.
        let geared = Law {
            interconnects: vec![crate::control::Interconnect {
                input: "throttle".into(),
                from: "elevator".into(),
                gain: 0.5,
            }],
            ..with_actuator
        };
        let e = NonlinearLaw::new(&[geared], &names(), UnitSystem::Si).unwrap_err();
        assert!(e.to_string().contains("reaches `throttle`"), "{e}");
    }

    #[test]
    fn speeds_are_measured_in_the_model_units() {
        assert_eq!(Measured::U.scale(UnitSystem::Imperial), 1.0 / FOOT);
        assert_eq!(Measured::Q.scale(UnitSystem::Imperial), 1.0);
        assert_eq!(Measured::Hdot.scale(UnitSystem::Si), 1.0);
    }
}
