//! Aircraft definitions: the TOML file format, unit conversion and validation.
//!
//! A file holds either Durham's non-dimensional derivative model (mass properties,
//! geometry, reference flight condition, derivatives, controls) or linear models given
//! directly as state-space matrices. Either way it is converted once, on load, to SI.
//! The format is documented key by key in docs/aircraft-format.md.

mod context;
mod derivative;
mod diagnostic;
mod nonlinear;
mod rigid_body;
mod schema;
mod state_space;

use context::{Checked, Context};

pub use nonlinear::from_derivatives;
pub use rigid_body::RigidBodyModel;

pub use diagnostic::Diagnostic;
pub use schema::Axes;
/// The file as written, for generating docs/aircraft.schema.json (tests/suite/aircraft_schema.rs).
pub use schema::FileSchema as TomlSchema;

use std::ops::Range;

use serde::Serialize;
use toml::de::DeTable;

use crate::aero::derivatives::Derivatives;
use crate::effector::{Control, ControlRole};
use crate::state_space::StateSpace;
use crate::suggest::did_you_mean;
use crate::units::UnitSystem;
use diagnostic::{key_span_of, span_of};
use schema::FileSchema;

/// Why an aircraft file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// The file was read but its content is invalid.
    #[error("{0}")]
    Invalid(Box<Diagnostic>),
}

impl crate::error::Classify for LoadError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        ErrorKind::Input
    }
}

/// Mass properties (SI, stability axes after loading).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassProperties {
    /// Mass m = W/g₀ (kg).
    pub mass_kg: f64,
    /// Roll moment of inertia I_xx (kg·m²).
    pub ixx_kg_m2: f64,
    /// Pitch moment of inertia I_yy (kg·m²).
    pub iyy_kg_m2: f64,
    /// Yaw moment of inertia I_zz (kg·m²).
    pub izz_kg_m2: f64,
    /// Product of inertia I_xz (kg·m²); the tensor holds −I_xz (Durham eq. 7.3).
    pub ixz_kg_m2: f64,
    /// Product of inertia I_xy (kg·m²); must be 0 for the decoupled linear models.
    pub ixy_kg_m2: f64,
    /// Product of inertia I_yz (kg·m²); must be 0 for the decoupled linear models.
    pub iyz_kg_m2: f64,
}

/// Reference geometry (SI) and thrust-line angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Geometry {
    /// Wing reference area S (m²).
    pub wing_area_m2: f64,
    /// Wing span b (m).
    pub span_m: f64,
    /// Mean aerodynamic chord c̄ (m).
    pub chord_m: f64,
    /// Thrust-line angle ε_T (rad), positive nose-up from the stability x-axis.
    pub thrust_angle_rad: f64,
}

/// The reference (trim) flight condition about which the derivatives are valid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightCondition {
    /// Geometric altitude h (m).
    pub altitude_m: f64,
    /// Mach number M_Ref.
    pub mach: f64,
    /// True airspeed V_Ref (m/s).
    pub airspeed_m_s: f64,
    /// Air density ρ (kg/m³): USSA 1976 at the altitude unless the file gives it.
    pub density_kg_m3: f64,
    /// Speed of sound a (m/s): USSA 1976 at the altitude unless the file gives it.
    pub speed_of_sound_m_s: f64,
    /// Flight-path angle γ_Ref (rad).
    pub gamma_rad: f64,
    /// Lift coefficient at reference, C_L_Ref.
    pub cl: f64,
    /// Drag coefficient at reference, C_D_Ref.
    pub cd: f64,
    /// Angle of attack of the body x-axis at reference (rad): the angle from the stability
    /// x-axis up to the body x-axis. Used only to express models in body axes.
    pub alpha_body_rad: f64,
}

impl FlightCondition {
    /// Dynamic pressure q̄ = ½ρV² (Pa).
    pub fn dynamic_pressure_pa(&self) -> f64 {
        0.5 * self.density_kg_m3 * self.airspeed_m_s * self.airspeed_m_s
    }
}

/// An aircraft described by Durham's non-dimensional derivatives (stability axes, SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivativeAircraft {
    /// Mass and inertia (stability axes).
    pub mass: MassProperties,
    /// Reference geometry and thrust-line angle.
    pub geometry: Geometry,
    /// The reference flight condition.
    pub reference: FlightCondition,
    /// The non-dimensional derivatives (stability axes).
    pub derivatives: Derivatives,
    /// The axes the file declared (its data have been rotated to stability axes).
    pub declared_axes: Axes,
    /// Controls by role, in the order thrust, pitch, roll, yaw.
    pub controls: Vec<Control>,
    /// Gravitational acceleration g (m/s²): `reference.gravity`, default 9.80665.
    pub gravity_m_s2: f64,
}

impl DerivativeAircraft {
    /// The control with a given role, or Durham's generic name for it.
    pub fn control(&self, role: ControlRole) -> Control {
        self.controls
            .iter()
            .find(|c| c.role == role)
            .cloned()
            .unwrap_or_else(|| Control {
                role,
                name: match role {
                    ControlRole::Thrust => "dT",
                    ControlRole::Pitch => "dm",
                    ControlRole::Roll => "dl",
                    ControlRole::Yaw => "dn",
                }
                .to_string(),
                positive: None,
                min: None,
                max: None,
            })
    }

    /// The reference thrust coefficient C_T from the steady drag balance along the stability
    /// x-axis, C_T cos ε_T = C_D + C_W sin γ (Durham app. B.1, α_Ref = 0), and C_T_V from the
    /// thrust law.
    pub fn thrust_coefficients(&self) -> (f64, f64) {
        let r = &self.reference;
        let cw = self.mass.mass_kg * self.gravity_m_s2
            / (r.dynamic_pressure_pa() * self.geometry.wing_area_m2);
        let ct = (r.cd + cw * r.gamma_rad.sin()) / self.geometry.thrust_angle_rad.cos();
        (ct, self.derivatives.ct_v.ct_v(ct))
    }
}

/// What an aircraft file describes.
#[derive(Debug, Clone, PartialEq)]
pub enum Model {
    /// A derivative model to be linearized (Durham ch. 8).
    Derivatives(Box<DerivativeAircraft>),
    /// Linear models given directly (e.g. Durham eq. 12.35), in the file's units.
    StateSpace(Vec<StateSpace>),
}

/// A loaded, validated aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct Aircraft {
    /// Aircraft name, used in output headings.
    pub name: String,
    /// Free-text description.
    pub description: Option<String>,
    /// Where the numbers come from (book, table, report).
    pub source: Option<String>,
    /// The unit system the file was written in (the default output units).
    pub units: UnitSystem,
    /// The linear model data: derivatives or state-space matrices.
    pub model: Model,
    /// The nonlinear model (`[nonlinear]` section, or the derivative model used as a global
    /// model about its reference), for trim and numerical linearization. `None` for
    /// state-space files.
    pub nonlinear: Option<crate::dynamics::NonlinearModel>,
    /// Non-fatal observations made while loading (e.g. a reference that is not a steady state).
    pub warnings: Vec<LoadWarning>,
    /// The constant-coefficient rigid body of a `[rigid_body]` section, for `phugoid simulate`.
    pub rigid_body: Option<RigidBodyModel>,
}

/// A non-fatal observation made while loading a file.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum LoadWarning {
    /// A section that the file's kind of model does not use.
    IgnoredSection(String),
    /// `derivatives.CT_V` was not given: constant thrust assumed.
    ConstantThrustAssumed,
    /// The reference C_L does not balance the weight.
    NotSteady {
        /// reference.CL as given.
        cl: f64,
        /// The C_L that the weight needs.
        needed: f64,
        /// The weight coefficient C_W.
        cw: f64,
        /// (C_L − needed)/C_W in percent.
        percent: f64,
    },
}

impl std::fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadWarning::IgnoredSection(key) => {
                write!(
                    f,
                    "[{key}] is not used by state-space models and was ignored"
                )
            }
            LoadWarning::ConstantThrustAssumed => {
                f.write_str("derivatives.CT_V not given: assuming constant thrust (C_T_V = -2 C_T)")
            }
            LoadWarning::NotSteady {
                cl,
                needed,
                cw,
                percent,
            } => write!(
                f,
                "reference.CL = {cl} is not a steady state: the weight needs C_L = {needed:.4} \
                 (C_W = {cw:.4}, {percent:+.1}% off); the derivatives are used as given"
            ),
        }
    }
}

/// Byte span of the value at a key path (`["orbital", "mass"]`) in TOML text, or of the
/// deepest table on the path that exists; `None` if the text does not parse. For modules
/// that validate their own tables and report with [`Diagnostic::at`].
pub fn locate(text: &str, path: &[&str]) -> Option<Range<usize>> {
    let doc = DeTable::parse(text).ok()?;
    span_of(doc.get_ref(), path)
}

/// A located error at a key path of TOML text (the deepest existing table when the key is
/// missing), for modules that validate their own tables of an aircraft file.
pub fn error_at(
    path: &str,
    text: &str,
    key_path: &[&str],
    message: impl Into<String>,
) -> LoadError {
    LoadError::Invalid(Box::new(Diagnostic::at(
        path,
        text,
        locate(text, key_path),
        message,
    )))
}

/// The text of a file; a read failure is [`LoadError::Io`].
pub fn read_text(path: &std::path::Path) -> Result<String, LoadError> {
    std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// TOML text parsed as a table; invalid TOML is a located error.
pub fn parse_table(path: &str, text: &str) -> Result<toml::Table, LoadError> {
    text.parse::<toml::Table>().map_err(|e| {
        LoadError::Invalid(Box::new(Diagnostic::at(
            path,
            text,
            e.span(),
            format!("invalid TOML: {}", e.message().trim_end()),
        )))
    })
}

/// Read and validate an aircraft file.
///
/// ```
/// use phugoid::aircraft::{self, Model};
/// use phugoid::units::FOOT;
///
/// let a4 = aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
/// assert_eq!(a4.name, "A-4 Skyhawk");
/// let Model::Derivatives(d) = &a4.model else { panic!("a derivative model") };
/// // Converted to SI on load: Mach 0.4 at sea level is V_Ref = 446.6 ft/s (Durham §10.1.3).
/// assert_eq!(d.reference.mach, 0.4);
/// assert!((d.reference.airspeed_m_s / FOOT - 446.6).abs() < 0.05);
/// ```
pub fn load(path: &std::path::Path) -> Result<Aircraft, LoadError> {
    let text = read_text(path)?;
    parse(&path.display().to_string(), &text)
}

/// Parse aircraft-file text with `KEY=VALUE` overrides applied: each dotted key
/// (`nonlinear.x_cg_cbar`, `mass.weight`, `nonlinear.engines.left.operating`) must exist in
/// the file; VALUE is a TOML value (number, boolean, "string"), a bare word being a string.
/// An error in an override is located in the text `KEY=VALUE`, under the name `label` (where
/// the overrides came from, e.g. a command-line option); so is an error that the overridden
/// file has and the file as written does not.
pub fn parse_with_overrides(
    name: &str,
    text: &str,
    overrides: &[(String, String)],
    label: &str,
) -> Result<Aircraft, LoadError> {
    let name = name.to_string();
    if overrides.is_empty() {
        return parse(&name, text);
    }
    // Validate the file as written first, so that its own errors point at its own lines.
    parse(&name, text)?;
    let mut doc: toml::Table = toml::from_str(text).map_err(|e| {
        LoadError::Invalid(Box::new(Diagnostic::at(
            &name,
            text,
            e.span(),
            e.to_string(),
        )))
    })?;
    for (key, value) in overrides {
        let bad = |message: String| {
            LoadError::Invalid(Box::new(Diagnostic::at(
                label,
                &format!("{key}={value}"),
                Some(0..key.len()),
                message,
            )))
        };
        let parts: Vec<&str> = key.split('.').collect();
        let (last, parents) = parts
            .split_last()
            .ok_or_else(|| bad("empty key".to_string()))?;
        let mut table = &mut doc;
        for p in parents {
            table = match table.get_mut(*p) {
                Some(toml::Value::Table(t)) => t,
                _ => {
                    return Err(bad(format!(
                        "`{key}`: the file has no table `{p}` on this path"
                    )));
                }
            };
        }
        if !table.contains_key(*last) {
            let keys: Vec<&str> = table.keys().map(String::as_str).collect();
            let mut d = Diagnostic::at(
                label,
                &format!("{key}={value}"),
                Some(0..key.len()),
                format!("`{key}` is not in the file"),
            );
            if let Some(s) = did_you_mean(last, &keys) {
                d = d.with_help(format!("did you mean `{s}`?"));
            }
            return Err(LoadError::Invalid(Box::new(d)));
        }
        let parsed: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {value}")) {
            Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(value.clone())),
            Err(_) => toml::Value::String(value.clone()),
        };
        table.insert((*last).to_string(), parsed);
    }
    let edited = toml::to_string(&doc).map_err(|e| {
        LoadError::Invalid(Box::new(Diagnostic::at(&name, text, None, e.to_string())))
    })?;
    // The edited document is re-serialized: its line numbers are not the file's. An error
    // in it comes from the overrides, so it is shown against them.
    parse(&name, &edited).map_err(|e| match e {
        LoadError::Invalid(d) => {
            let all: Vec<String> = overrides.iter().map(|(k, v)| format!("{k}={v}")).collect();
            let shown = all.join(" ");
            let mut located = Diagnostic::at(
                label,
                &shown,
                Some(0..shown.len()),
                format!("with these overrides, {}: {}", name, d.message),
            );
            located.help = d.help;
            LoadError::Invalid(Box::new(located))
        }
        other => other,
    })
}

/// Parse and validate aircraft-file text; `path` is used in messages only.
pub fn parse(path: &str, text: &str) -> Result<Aircraft, LoadError> {
    let ctx = Context::new(path, text)?;
    let file: FileSchema = toml::from_str(text).map_err(|e| ctx.located_toml_error(&e))?;
    ctx.build(file)
}
