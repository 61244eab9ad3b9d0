//! Trim of a nonlinear aircraft model for steady flight conditions (Durham §7.4), and the
//! numerical linearization of the trimmed model ([`linearize`]).
//!
//! A steady state has constant body velocities and rates (eq. 7.12): u̇ = v̇ = ẇ = ṗ = q̇ = ṙ = 0.
//! The kinematic requirements of steady flight (eq. 7.19) — φ̇ = 0, θ̇ = θ̇₀, ψ̇ = Ω — fix the
//! body rates: p = −Ω sin θ, q = θ̇₀ cos φ + Ω sin φ cos θ, r = −θ̇₀ sin φ + Ω cos φ cos θ
//! (eq. 7.4 inverted). With θ̇₀ = 0 this covers straight flight, climbs and descents and
//! turns — balanced (zero side force, Durham §7.4.2 "turning, balanced flight") unless β is
//! given; θ̇₀ ≠ 0 with Ω = 0 is the instantaneous steady
//! pull-up (push-over). Engine states are set to their steady value for the throttle.
//!
//! Trim variables — airspeed V, α, β, bank φ, pitch θ, turn rate Ω, pull-up rate θ̇₀ and every
//! control — are either fixed (given) or free (solved for). The equations are the six
//! steady-state equations plus constraints: the flight-path angle sin γ = ḣ/V when γ is
//! given, and the load factor n = L/W (Durham eq. 7.31) when n is given. A condition chooses
//! which variables are free ([`TrimSpec::variables`]); the user may override any choice, and
//! the free count must equal the equation count. The solver is a damped Newton
//! (Levenberg–Marquardt) iteration with a central-difference Jacobian; controls and angles
//! are kept within their limits, and a failure names the equations that cannot be satisfied
//! and the controls that saturate, with every residual.

pub mod domain;
pub mod linearize;
mod solve;
mod spec;

pub use domain::TrimWarning;
pub use solve::trim_from;

use serde::Serialize;

use crate::dynamics::{DynamicsError, Evaluation, NonlinearModel};

/// A trim variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// True airspeed V (m/s).
    Airspeed,
    /// Angle of attack α (rad).
    Alpha,
    /// Sideslip β (rad).
    Beta,
    /// Bank angle φ (rad).
    Bank,
    /// Pitch attitude θ (rad).
    Pitch,
    /// Turn rate Ω = ψ̇ (rad/s), Durham eq. 7.19.
    TurnRate,
    /// Pull-up rate θ̇₀ (rad/s), Durham eq. 7.19.
    PullUpRate,
    /// Control by index.
    Control(usize),
}

/// A trim variable with its value (fixed) or starting guess (free) and whether it is free.
pub type TrimVariable = (Variable, f64, bool);

/// The maneuver family, deciding the default choice of free variables.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Maneuver {
    /// Straight flight, climb or descent, or a turn (φ̇ = θ̇ = 0, ψ̇ = Ω).
    Steady,
    /// Instantaneous steady pull-up or push-over (φ = 0, Ω = 0, θ̇ = θ̇₀).
    PullUp,
}

/// Limits of the trim solver (argmin's `Executor::configure`: every limit explicit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverOptions {
    /// Converged when the norm of the scaled residuals (accelerations in g, rates in rad/s²,
    /// constraints in their own units) is below this.
    pub tolerance: f64,
    /// Newton iterations per starting guess.
    pub max_iterations: usize,
    /// Levenberg–Marquardt damping increases tried per iteration before giving up.
    pub max_damping_steps: usize,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            tolerance: 1e-11,
            max_iterations: 60,
            max_damping_steps: 12,
        }
    }
}

/// Why the trim iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The residual norm fell below [`SolverOptions::tolerance`].
    Converged,
    /// [`SolverOptions::max_iterations`] were spent.
    MaxIterations,
    /// No damped step reduced the residual.
    Stalled,
}

/// Something the trim did that the user should know about.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimNote {
    /// The zero-sideslip trim needed more bank than allowed: the bank was held at the
    /// limit and the sideslip freed (Durham ch. 7 problems 4–5).
    BankLimited {
        /// The bank limit (rad).
        limit_rad: f64,
        /// The bank the zero-sideslip trim needs (rad).
        needed_rad: f64,
    },
}

impl std::fmt::Display for TrimNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrimNote::BankLimited {
                limit_rad,
                needed_rad,
            } => write!(
                f,
                "(bank held at its limit {:.2} deg: the zero-sideslip trim needs {:.2} deg)",
                limit_rad.to_degrees(),
                needed_rad.to_degrees()
            ),
        }
    }
}

/// A flight condition to trim for. Angles in rad, speeds in m/s, altitude in m.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimSpec {
    /// Steady (straight or turning) flight or pull-up; decides the default free variables.
    pub maneuver: Maneuver,
    /// True airspeed (m/s); or give `mach`.
    pub airspeed_m_s: Option<f64>,
    /// Mach number; give it or `airspeed_m_s`, not both.
    pub mach: Option<f64>,
    /// Geometric altitude h (m).
    pub altitude_m: f64,
    /// Flight-path angle; `None` leaves it free (e.g. climb at a given throttle).
    pub gamma_rad: Option<f64>,
    /// Bank angle φ (rad) of a turn; the turn rate is then free.
    pub bank_rad: Option<f64>,
    /// Turn rate Ω = ψ̇ (rad/s) of a turn; the bank is then free.
    pub turn_rate_rad_s: Option<f64>,
    /// Load factor n = L/W (Durham eq. 7.31): in a turn the bank and turn rate are then free,
    /// in a pull-up the pull-up rate.
    pub load_factor: Option<f64>,
    /// Pull-up rate θ̇₀ (rad/s) of a pull-up (or give `load_factor`).
    pub pitch_rate_rad_s: Option<f64>,
    /// Sideslip β (rad), held fixed (in straight flight a steady-heading sideslip, bank
    /// free); `None` leaves it free, or zero when `bank_limit_rad` is given.
    pub beta_rad: Option<f64>,
    /// Straight flight with zero sideslip and the bank free, but |φ| ≤ this limit; when the
    /// zero-sideslip trim needs more bank, the bank is held at the limit and β is free, which
    /// gives the least sideslip (Durham ch. 7 problems 4–5, engine out).
    pub bank_limit_rad: Option<f64>,
    /// Controls held at a value (index, internal units).
    pub fixed_controls: Vec<(usize, f64)>,
    /// User overrides: a variable fixed to a value, or made free (`None`).
    pub overrides: Vec<(Variable, Option<f64>)>,
    /// Solver limits.
    pub solver: SolverOptions,
}

impl TrimSpec {
    /// Steady straight level flight at an airspeed and altitude.
    pub fn level(airspeed_m_s: f64, altitude_m: f64) -> TrimSpec {
        TrimSpec {
            maneuver: Maneuver::Steady,
            airspeed_m_s: Some(airspeed_m_s),
            mach: None,
            altitude_m,
            gamma_rad: Some(0.0),
            bank_rad: None,
            turn_rate_rad_s: None,
            load_factor: None,
            pitch_rate_rad_s: None,
            beta_rad: None,
            bank_limit_rad: None,
            fixed_controls: Vec::new(),
            overrides: Vec::new(),
            solver: SolverOptions::default(),
        }
    }
}

/// Why a trim could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    /// Neither or both of the airspeed and the Mach number were given.
    #[error("give the airspeed or the Mach number (not both)")]
    Speed,
    /// The model could not be evaluated at the condition or at an iterate.
    #[error("{0}")]
    Dynamics(#[from] DynamicsError),
    /// The free variables do not match the equations in number.
    #[error(
        "{free} free variables ({free_names}) for {equations} equations ({equation_names}): \
         {hint}"
    )]
    Count {
        /// Number of free variables.
        free: usize,
        /// Number of equations.
        equations: usize,
        /// Names of the free variables, comma-separated.
        free_names: String,
        /// Names of the equations, comma-separated.
        equation_names: String,
        /// Which variables to fix or free.
        hint: String,
    },
    /// The condition is inconsistent (e.g. a pull-up with a bank angle, a turn with more than
    /// one of bank, turn rate and load factor, a non-positive airspeed).
    #[error("{0}")]
    Spec(String),
    /// No starting guess converged: the best iterate, its residuals and saturated variables.
    #[error("{}", failure_message(.0))]
    NotConverged(Box<TrimFailure>),
}

impl crate::error::Classify for TrimError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            TrimError::Speed | TrimError::Count { .. } | TrimError::Spec(_) => ErrorKind::Input,
            TrimError::Dynamics(e) => e.kind(),
            TrimError::NotConverged(_) => ErrorKind::Analysis,
        }
    }
}

/// The state of a failed trim: why, with every residual.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimFailure {
    /// Why: names the equation with the largest scaled residual at the best iterate.
    pub reason: String,
    /// Newton iterations, summed over the starting guesses tried.
    pub iterations: usize,
    /// (equation, residual, unit)
    pub residuals: Vec<Residual>,
    /// Controls at a limit at the end of the iteration: (name, value, limit) internal units.
    pub saturated: Vec<String>,
}

fn failure_message(f: &TrimFailure) -> String {
    let mut s = format!(
        "trim failed after {} iterations: {}",
        f.iterations, f.reason
    );
    if !f.saturated.is_empty() {
        s.push_str(&format!("; saturated: {}", f.saturated.join(", ")));
    }
    s.push_str("; residuals:");
    for r in &f.residuals {
        s.push_str(&format!(
            "\n  {:<14} {:>12.4e} {}",
            r.equation, r.value, r.unit
        ));
    }
    s
}

/// One equation's residual at the solution (or at the last iterate).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Residual {
    /// Equation name: `u_dot` … `r_dot` (eq. 7.12), `flight_path`, `load_factor` or
    /// `side_force`.
    pub equation: String,
    /// Residual in `unit`: u̇, v̇, ẇ (m/s²), ṗ, q̇, ṙ (rad/s²), ḣ/V − sin γ, L/W − n and
    /// Y/W (dimensionless).
    pub value: f64,
    /// Unit of `value`: `m/s^2`, `rad/s^2` or `1`.
    pub unit: String,
}

/// A trimmed flight condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trim {
    /// Full state vector (SI; see [`dynamics::RIGID_STATES`]).
    ///
    /// [`dynamics::RIGID_STATES`]: crate::dynamics::RIGID_STATES
    pub state: Vec<f64>,
    /// Controls (internal units: rad for surfaces).
    pub controls: Vec<f64>,
    /// Forces, moments and air data at the trim (the full evaluation, implicit in α̇).
    pub evaluation: Evaluation,
    /// Residuals of the trim equations at the solution.
    pub residuals: Vec<Residual>,
    /// Newton iterations, summed over the starting guesses tried.
    pub iterations: usize,
    /// Names of the free variables.
    pub free: Vec<String>,
    /// Observations about how the trim was found (e.g. a bank limit applied).
    pub notes: Vec<TrimNote>,
    /// Where the trim leaves the domain of the aerodynamic data ([`domain::check`]).
    pub warnings: Vec<TrimWarning>,
    /// Why the solver stopped (always [`Termination::Converged`] for a returned trim).
    pub termination: Termination,
    /// True airspeed V (m/s).
    pub airspeed_m_s: f64,
    /// Angle of attack α (rad).
    pub alpha_rad: f64,
    /// Sideslip β (rad).
    pub beta_rad: f64,
    /// Flight-path angle γ = asin(ḣ/V) (rad).
    pub gamma_rad: f64,
    /// Bank angle φ (rad).
    pub bank_rad: f64,
    /// Pitch attitude θ (rad).
    pub pitch_rad: f64,
    /// Turn rate Ω = ψ̇ (rad/s).
    pub turn_rate_rad_s: f64,
    /// Pull-up rate θ̇₀ (rad/s); zero except in a pull-up.
    pub pitch_rate_rad_s: f64,
    /// Geometric altitude h (m).
    pub altitude_m: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure q̄ (Pa).
    pub qbar_pa: f64,
    /// Load factor n = L/W (Durham eq. 7.31).
    pub load_factor: f64,
    /// Lift coefficient C_L = L/(q̄S) (aerodynamic only).
    pub cl: f64,
    /// Drag coefficient C_D = D/(q̄S) (aerodynamic only).
    pub cd: f64,
    /// Lift-to-drag ratio C_L/C_D.
    pub lift_to_drag: f64,
    /// Sum of the engines' thrust magnitudes T (N).
    pub thrust_n: f64,
    /// Thrust power T V (W).
    pub power_w: f64,
}

impl Trim {
    /// Why the reference flight path is not straight and wings-level without sideslip —
    /// banked, sideslipping, turning or pitching — if it is not (a level trim's bank and
    /// rates are zero to round-off, not exactly: below 1e-9 counts as zero).
    pub fn curved(&self) -> Option<String> {
        let deg = |x: f64| format!("{:.3} deg", x.to_degrees());
        let off = |x: f64| x.abs() > 1e-9;
        if off(self.bank_rad) {
            Some(format!("the trim is banked {}", deg(self.bank_rad)))
        } else if off(self.beta_rad) {
            Some(format!("the trim sideslips {}", deg(self.beta_rad)))
        } else if off(self.turn_rate_rad_s) {
            Some(format!("the trim turns at {}/s", deg(self.turn_rate_rad_s)))
        } else if off(self.pitch_rate_rad_s) {
            Some(format!(
                "the trim pitches at {}/s",
                deg(self.pitch_rate_rad_s)
            ))
        } else {
            None
        }
    }
}

/// Trim a model for a flight condition.
///
/// ```
/// use phugoid::trim::{self, Termination, TrimSpec};
/// use phugoid::units::FOOT;
///
/// let f16 = phugoid::aircraft::load(std::path::Path::new("aircraft/f16.toml")).unwrap();
/// let model = f16.nonlinear.unwrap();
/// // Stevens & Lewis Table 3.6-3: level flight at 502 ft/s, sea level, x_cg = 0.35 c̄:
/// // throttle 0.1385, elevator −0.7588°, α = 0.03691 rad (half a unit in the last printed
/// // digit plus the book's stated simplex accuracy).
/// let t = trim::trim(&model, &TrimSpec::level(502.0 * FOOT, 0.0)).unwrap();
/// assert_eq!(t.termination, Termination::Converged);
/// assert!((t.controls[0] - 0.1385).abs() <= 1.5e-4);
/// assert!((t.controls[1].to_degrees() + 0.7588).abs() <= 5.5e-4);
/// assert!((t.alpha_rad - 0.03691).abs() <= 5.5e-5);
/// ```
pub fn trim(model: &NonlinearModel, spec: &TrimSpec) -> Result<Trim, TrimError> {
    trim_limited(model, spec, None)
}

/// Trim with the bank limit of [`TrimSpec::bank_limit_rad`] applied: the zero-sideslip trim,
/// or, if it banks beyond the limit, the trim at the limit with β free; starting from
/// `start`'s free variables when given (continuation, as in [`sweep`]).
pub fn trim_limited(
    model: &NonlinearModel,
    spec: &TrimSpec,
    start: Option<&Trim>,
) -> Result<Trim, TrimError> {
    let t = trim_from(model, spec, start)?;
    let Some(limit) = spec.bank_limit_rad else {
        return Ok(t);
    };
    if t.bank_rad.abs() <= limit.abs() {
        return Ok(t);
    }
    let mut s = spec.clone();
    s.overrides
        .push((Variable::Bank, Some(limit.abs().copysign(t.bank_rad))));
    s.overrides.push((Variable::Beta, None));
    s.bank_limit_rad = None;
    let mut at_limit = trim_from(model, &s, Some(&t))?;
    at_limit.notes.push(TrimNote::BankLimited {
        limit_rad: limit.abs(),
        needed_rad: t.bank_rad,
    });
    Ok(at_limit)
}

/// Trim many flight conditions, each starting from the previous solution when it converged
/// (continuation); failures do not stop the sweep.
pub fn sweep(model: &NonlinearModel, specs: &[TrimSpec]) -> Vec<Result<Trim, TrimError>> {
    let mut out: Vec<Result<Trim, TrimError>> = Vec::with_capacity(specs.len());
    let mut last: Option<Trim> = None;
    for s in specs {
        let r = trim_limited(model, s, last.as_ref());
        if let Ok(t) = &r {
            last = Some(t.clone());
        }
        out.push(r);
    }
    out
}
