//! Flying qualities: MIL-F-8785C Levels from a linear model (Durham ch. 11), with the
//! MIL-STD-1797A additions where they differ.
//!
//! [`extract`] turns linear models and their modal analyses into the measured parameters of
//! [`FlightData`]; [`assess`] compares them with the requirements of [`criteria`] and reports,
//! for every paragraph, the measured value, the bounds of each Level, the Level achieved
//! and the margin — or why it could not be evaluated. Nothing passes silently.

mod assess;

pub mod criteria;
pub mod equivalent;
mod extract;

pub use assess::assess;

pub use criteria::{Category, Class, FlightPhase, Level, SpeedRange, Standard};
pub use extract::{ExtractOptions, extract};

use serde::Serialize;

/// An oscillatory mode: natural frequency (rad/s) and damping ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Oscillation {
    /// Undamped natural frequency ω_n (rad/s).
    pub wn: f64,
    /// Damping ratio ζ.
    pub zeta: f64,
}

impl Oscillation {
    /// ζω_n (rad/s), the negative real part.
    pub fn zeta_wn(&self) -> f64 {
        self.zeta * self.wn
    }
}

/// How a mode appears in the model.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "type")]
pub enum ModeData {
    /// A complex pair.
    Oscillatory {
        /// Undamped natural frequency ω_n (rad/s).
        wn: f64,
        /// Damping ratio ζ.
        zeta: f64,
    },
    /// Real roots (1/s), e.g. a short period split by relaxed static stability.
    Real {
        /// The roots (1/s).
        roots: Vec<f64>,
    },
    /// The model has no such mode (or it could not be identified).
    Absent,
}

/// Step-roll-command response measures (3.3.2.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepRoll {
    /// p at the first minimum over p at the first peak (1 when p has no minimum).
    pub p_min_over_p_peak: f64,
}

/// Time to reach the required bank angle under abrupt full roll control (3.3.4).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RollTime {
    /// The table row that applies.
    pub requirement: criteria::RollPerformance,
    /// Time to reach its bank angle (s); `None` if not reached within the simulation.
    pub time_s: Option<f64>,
    /// The roll control used and its deflection (deg).
    pub control: String,
    /// The deflection used (deg): the smaller magnitude of the roll control's limits.
    pub deflection_deg: f64,
}

/// The measured parameters of one flight condition. `Err(text)` says what is missing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightData {
    /// Short-period mode (a pair, or real roots with relaxed static stability), or why not.
    pub short_period: Result<ModeData, String>,
    /// Phugoid mode (a pair, or real roots), or why not.
    pub phugoid: Result<ModeData, String>,
    /// Real unstable root carried by speed (aperiodic divergence), 1/s.
    pub speed_divergence: Option<f64>,
    /// n/α (g/rad) by the 8785C definition, and how it was obtained.
    pub n_alpha: Result<f64, String>,
    /// How n/α was obtained (definition, model, input).
    pub n_alpha_method: String,
    /// Durham's approximation q̄SC_Lα/W (g/rad), when the aircraft data allow.
    pub n_alpha_approx: Option<f64>,
    /// 1/T_θ2 (1/s).
    pub one_over_t_theta2: Result<f64, String>,
    /// dγ/dV (deg/kt) in the steady state after a pitch-control step at fixed throttle.
    pub flight_path_slope: Result<f64, String>,
    /// Dutch roll ω_n and ζ; `Ok(None)` when the lateral model has no Dutch roll pair.
    pub dutch_roll: Result<Option<Oscillation>, String>,
    /// |φ/β| of the Dutch roll eigenvector.
    pub phi_over_beta: Option<f64>,
    /// Roll-mode root (1/s).
    pub roll_root: Result<Option<f64>, String>,
    /// Spiral root (1/s).
    pub spiral_root: Result<Option<f64>, String>,
    /// Coupled roll–spiral oscillation (3.3.1.3); `Ok(None)` when roll and spiral are real.
    pub roll_spiral: Result<Option<Oscillation>, String>,
    /// Step-roll-command measures (3.3.2.2), or why not.
    pub step_roll: Result<StepRoll, String>,
    /// Roll performance (3.3.4), or why not.
    pub roll_time: Result<RollTime, String>,
    /// Equivalent time delay of the model (s), `None` for a model with no delay.
    pub time_delay_s: Option<f64>,
    /// Equivalent roll time delay τ_ep (s) of a lateral equivalent system, `None` when no
    /// lateral equivalent system was fitted (no 3.5.3 roll row then).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_time_delay_s: Option<f64>,
}

/// The outcome of one criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status", content = "reason")]
pub enum Status {
    /// Measured and compared.
    Evaluated,
    /// The requirement does not apply (with why).
    NotApplicable(String),
    /// The model or file lacks what the requirement needs (with what is missing).
    InsufficientData(String),
}

/// One requirement, measured and judged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriterionResult {
    /// Paragraph of the standard, e.g. `3.2.2.1.2`.
    pub paragraph: &'static str,
    /// What is required, e.g. `short-period damping ratio (Table IV)`.
    pub requirement: String,
    /// Stable machine name of the quantity, e.g. `zeta_sp`.
    pub quantity: &'static str,
    /// Unit of the measured value and bounds.
    pub unit: &'static str,
    /// Measured value in `unit`; `None` when not evaluated or when the verdict needs no
    /// number (e.g. Level 1 because there is no divergent root at all).
    pub measured: Option<f64>,
    /// Bounds of Levels 1, 2, 3 in words (`0.35 – 1.30`, `> 12`, `none`).
    pub bounds: [String; 3],
    /// Level achieved; `None` unless evaluated.
    pub level: Option<Level>,
    /// Signed distance from the measured value to the edge of the achieved Level's
    /// region (positive inside; for "worse than Level 3", the distance to Level 3).
    pub margin: Option<f64>,
    /// Whether the criterion was evaluated, and why not.
    pub status: Status,
    /// Remarks: definitions used, digitized bounds, differences from Durham.
    pub note: String,
}

/// A complete assessment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// Standard applied.
    pub standard: Standard,
    /// Airplane class (8785C 1.3).
    pub class: Class,
    /// Flight Phase Category (8785C 1.4).
    pub category: Category,
    /// Flight Phase, when given (it determines the Category).
    pub phase: Option<FlightPhase>,
    /// Every requirement checked, evaluated or with why not.
    pub criteria: Vec<CriterionResult>,
    /// Worst Level over the evaluated criteria (`None` if none could be evaluated).
    pub overall: Option<Level>,
}

/// How the flight is classified.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mission {
    /// Standard applied: MIL-F-8785C, or the MIL-STD-1797A values where they differ.
    pub standard: Standard,
    /// Airplane class (8785C 1.3).
    pub class: Class,
    /// Flight Phase Category (8785C 1.4).
    pub category: Category,
    /// Flight Phase, when given (it determines the Category).
    pub phase: Option<FlightPhase>,
}

/// What the user says about the mission and the flight condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// Standard, class, category and phase.
    pub mission: Mission,
    /// Speed range for the Class III and IV roll-performance tables.
    pub speed_range: Option<SpeedRange>,
    /// True airspeed (m/s) of the flight condition (derivative models and trims carry their
    /// own; state-space files need it for n/α).
    pub airspeed_m_s: Option<f64>,
    /// Angle of attack of the models' x axis at the reference (rad): 0 in stability axes,
    /// the trim's α for the body-axis models of a trim (`PreparedModels::alpha_axes_rad`),
    /// whose u is not the airspeed: ΔV = (Δu + V sin α₀ Δα)/cos α₀.
    pub alpha_axes_rad: f64,
}

/// Measure an aircraft's linear models (SI units: `flight_condition::prepare_models` with
/// SI output) and assess them; the aircraft supplies Durham's n/α approximation and the
/// roll-control limit when it is a derivative model.
///
/// ```
/// use phugoid::flight_condition::{ModelOptions, prepare_models};
/// use phugoid::quality::{self, Category, Class, FlightPhase, Level, Mission, Request, Standard};
/// use phugoid::units::UnitSystem;
///
/// let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
/// let si = ModelOptions { units: Some(UnitSystem::Si), ..ModelOptions::default() };
/// let prepared = prepare_models(&a4, &si).unwrap();
/// // Durham ch. 11 problem 1: the A-4 in ground attack (Class IV, Category A).
/// let mission = Mission {
///     standard: Standard::Mil8785C,
///     class: Class::IV,
///     category: Category::A,
///     phase: Some(FlightPhase::Ga),
/// };
/// let request = Request {
///     mission,
///     speed_range: None,
///     airspeed_m_s: prepared.airspeed_m_s,
///     alpha_axes_rad: prepared.alpha_axes_rad,
/// };
/// let e = quality::evaluate(&a4, &prepared.models, &request);
/// let row = |q: &str| e.assessment.criteria.iter().find(|c| c.quantity == q).unwrap();
/// // ζ_sp = 0.357 (Durham §10.1.2) lies in Table IV's Level 1 band 0.35–1.30.
/// assert!((row("zeta_sp").measured.unwrap() - 0.357).abs() <= 5e-4);
/// assert_eq!(row("zeta_sp").level, Some(Level::One));
/// // ζ_d = 0.0914 (§10.2.2) misses Table VI's ζ_d > 0.4 for Class IV ground attack: Level 2,
/// // the worst of all criteria.
/// assert!((row("zeta_d").measured.unwrap() - 0.0914).abs() <= 5e-5);
/// assert_eq!(row("zeta_d").level, Some(Level::Two));
/// assert_eq!(e.assessment.overall, Some(Level::Two));
/// ```
pub fn evaluate(
    aircraft: &crate::aircraft::Aircraft,
    models: &[crate::state_space::StateSpace],
    request: &Request,
) -> Evaluation {
    use crate::aircraft::Model;
    use crate::effector::ControlRole;
    let mut extract_opts = ExtractOptions {
        airspeed_m_s: request.airspeed_m_s,
        alpha_axes_rad: request.alpha_axes_rad,
        n_alpha_approx: None,
        roll_deflection_rad: None,
        speed_range: request.speed_range,
        class: request.mission.class,
        category: request.mission.category,
    };
    if let Model::Derivatives(ac) = &aircraft.model {
        let dd = crate::linear::dimensional_derivatives(ac);
        // Durham ch. 12: n/α ≈ q̄ S C_Lα / W.
        extract_opts.n_alpha_approx = Some(
            dd.qbar * ac.geometry.wing_area_m2 * ac.derivatives.cl_alpha
                / (ac.mass.mass_kg * ac.gravity_m_s2),
        );
        let roll = ac.control(ControlRole::Roll);
        extract_opts.roll_deflection_rad = match (roll.min, roll.max) {
            (Some(a), Some(b)) => Some(a.abs().min(b.abs())),
            (a, b) => a.or(b).map(f64::abs),
        };
    }
    let data = extract(models, &extract_opts);
    let assessment = assess(&data, &request.mission);
    Evaluation { data, assessment }
}

/// The result of [`evaluate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// What was measured on the models.
    pub data: FlightData,
    /// The Levels.
    pub assessment: Assessment,
}
