//! The aircraft file as written (TOML), before unit conversion and validation.
//! Every key is documented in docs/aircraft-format.md; unknown keys are rejected.

use serde::Deserialize;

use crate::units::UnitSystem;

/// Top level of an aircraft file.
#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FileSchema {
    /// aircraft name, used in output headings; required: yes
    pub name: String,
    /// free text; default: none; required: no
    #[serde(default)]
    pub description: Option<String>,
    /// where the numbers come from (book, table, report); default: none; required: no
    #[serde(default)]
    pub source: Option<String>,
    /// "imperial" or "si"; required: yes
    pub units: UnitSystem,
    /// axes of the inertias and lateral-directional moment derivatives: "stability" or "body"; default: "stability"; required: no
    #[serde(default)]
    pub axes: Option<Axes>,
    /// the `[mass]` table (docs/aircraft-format.md)
    #[serde(default)]
    pub mass: Option<MassSchema>,
    /// the `[geometry]` table (docs/aircraft-format.md)
    #[serde(default)]
    pub geometry: Option<GeometrySchema>,
    /// the flight condition the derivatives are valid about
    #[serde(default)]
    pub reference: Option<ReferenceSchema>,
    /// Durham's `D` vector (Appendix A), stability axes unless `axes = "body"`
    #[serde(default)]
    pub derivatives: Option<DerivativesSchema>,
    /// the `[propulsion]` table (docs/aircraft-format.md)
    #[serde(default)]
    pub propulsion: Option<PropulsionSchema>,
    /// the `[controls]` table (docs/aircraft-format.md)
    #[serde(default)]
    pub controls: Option<ControlsSchema>,
    /// linear models given directly
    #[serde(default)]
    pub state_space: Option<std::collections::BTreeMap<String, StateSpaceSchema>>,
    /// Vehicle data for the spherical-Earth long-period analysis (`phugoid orbital`); parsed
    /// and validated by the `orbital` module, not here.
    #[serde(default)]
    #[schemars(with = "Option<serde_json::Map<String, serde_json::Value>>")]
    pub orbital: Option<toml::Value>,
    /// Control laws, `[control_law.NAME]` (docs/aircraft-format.md); parsed and validated
    /// by the `control` module, not here.
    #[serde(default)]
    #[schemars(with = "Option<serde_json::Map<String, serde_json::Value>>")]
    pub control_law: Option<toml::Value>,
    /// Nonlinear model: build-up aerodynamics, propulsion, atmosphere (docs/aircraft-format.md).
    #[serde(default)]
    #[schemars(with = "Option<serde_json::Map<String, serde_json::Value>>")]
    pub nonlinear: Option<super::nonlinear::NonlinearSchema>,
    /// Constant-coefficient rigid body for `phugoid simulate` (docs/aircraft-format.md).
    #[serde(default)]
    pub rigid_body: Option<super::rigid_body::RigidBodySchema>,
    /// Where the aerodynamic data are valid; trims beyond are warned about.
    #[serde(default)]
    pub limits: Option<LimitsSchema>,
}

/// The `[limits]` table: the declared domain of the aerodynamic data.
#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitsSchema {
    /// Lowest angle of attack of the data (deg).
    #[serde(default)]
    pub alpha_min_deg: Option<f64>,
    /// Highest angle of attack of the data, e.g. the stall (deg).
    #[serde(default)]
    pub alpha_max_deg: Option<f64>,
    /// Maximum lift coefficient.
    #[serde(default, rename = "CL_max")]
    pub cl_max: Option<f64>,
    /// Highest Mach number of the data.
    #[serde(default)]
    pub mach_max: Option<f64>,
}

crate::choice::choice! {
    /// Axis system of the inertias and lateral-directional moment derivatives.
    #[derive(
        Debug,
        Clone,
        Copy,
        PartialEq,
        Eq,
        Deserialize,
        serde::Serialize,

        schemars::JsonSchema,
    )]
    #[serde(rename_all = "lowercase")]
    pub enum Axes {
        /// Stability axes: x along the projection of the reference velocity (Durham §2.2).
        Stability = "stability",
        /// Body axes fixed to the airframe; `reference.alpha_deg` relates them to stability axes.
        Body = "body",
    }
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MassSchema {
    #[serde(default)]
    pub weight: Option<f64>,
    #[serde(default)]
    pub mass: Option<f64>,
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    #[serde(default)]
    pub ixz: f64,
    #[serde(default)]
    pub ixy: f64,
    #[serde(default)]
    pub iyz: f64,
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GeometrySchema {
    pub wing_area: f64,
    pub span: f64,
    pub chord: f64,
    #[serde(default)]
    pub thrust_angle_deg: f64,
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSchema {
    pub altitude: f64,
    #[serde(default)]
    pub mach: Option<f64>,
    #[serde(default)]
    pub airspeed: Option<f64>,
    #[serde(default)]
    pub gamma_deg: f64,
    #[serde(rename = "CL")]
    pub cl: f64,
    #[serde(rename = "CD")]
    pub cd: f64,
    #[serde(default)]
    pub alpha_deg: f64,
    #[serde(default)]
    pub density: Option<f64>,
    #[serde(default)]
    pub speed_of_sound: Option<f64>,
    /// Gravitational acceleration g (file units); default standard gravity 9.80665 m/s².
    #[serde(default)]
    pub gravity: Option<f64>,
}

/// C_T_V: a number, or the name of a thrust law.
#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum ThrustLawSchema {
    Value(f64),
    Named(String),
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DerivativesSchema {
    #[serde(rename = "CL_alpha")]
    pub cl_alpha: f64,
    #[serde(rename = "CD_alpha", default)]
    pub cd_alpha: f64,
    #[serde(rename = "Cm_alpha")]
    pub cm_alpha: f64,
    #[serde(rename = "CL_alpha_dot", default)]
    pub cl_alpha_dot: f64,
    #[serde(rename = "Cm_alpha_dot", default)]
    pub cm_alpha_dot: f64,
    #[serde(rename = "CL_q", default)]
    pub cl_q: f64,
    #[serde(rename = "Cm_q")]
    pub cm_q: f64,
    #[serde(rename = "CD_alpha_dot", default)]
    pub cd_alpha_dot: f64,
    #[serde(rename = "CD_q", default)]
    pub cd_q: f64,
    #[serde(rename = "CL_M", default)]
    pub cl_mach: Option<f64>,
    #[serde(rename = "CD_M", default)]
    pub cd_mach: Option<f64>,
    #[serde(rename = "Cm_M", default)]
    pub cm_mach: Option<f64>,
    /// C_L_u = ∂C_L/∂û, û = Δu/V_ref (= M C_L_M); not with `CL_M` or `CZ_u`
    #[serde(rename = "CL_u", default)]
    pub cl_u: Option<f64>,
    /// C_D_u = ∂C_D/∂û (= M C_D_M); not with `CD_M` or `CX_u`
    #[serde(rename = "CD_u", default)]
    pub cd_u: Option<f64>,
    /// C_m_u = ∂C_m/∂û (= M C_m_M); not with `Cm_M`
    #[serde(rename = "Cm_u", default)]
    pub cm_u: Option<f64>,
    /// C_X_u = ∂C_X/∂û, total (aerodynamic + thrust) stability-axis x force (= C_T_V cos ε_T − C_D_u); not with `CD_M` or `CD_u`
    #[serde(rename = "CX_u", default)]
    pub cx_u: Option<f64>,
    /// C_Z_u = ∂C_Z/∂û, total stability-axis z force (= C_T_V sin ε_T − C_L_u); not with `CL_M` or `CL_u`
    #[serde(rename = "CZ_u", default)]
    pub cz_u: Option<f64>,
    #[serde(rename = "CL_dm", alias = "CL_de", default)]
    pub cl_dm: f64,
    #[serde(rename = "CD_dm", alias = "CD_de", default)]
    pub cd_dm: f64,
    #[serde(rename = "Cm_dm", alias = "Cm_de", default)]
    pub cm_dm: f64,
    #[serde(rename = "CT_V", default)]
    pub ct_v: Option<ThrustLawSchema>,
    #[serde(rename = "CT_dT", default)]
    pub ct_dt: Option<f64>,
    #[serde(rename = "CY_beta")]
    pub cy_beta: f64,
    #[serde(rename = "Cl_beta")]
    pub c_roll_beta: f64,
    #[serde(rename = "Cn_beta")]
    pub cn_beta: f64,
    #[serde(rename = "Cl_p")]
    pub c_roll_p: f64,
    #[serde(rename = "Cn_p", default)]
    pub cn_p: f64,
    #[serde(rename = "CY_p", default)]
    pub cy_p: f64,
    #[serde(rename = "Cl_r", default)]
    pub c_roll_r: f64,
    #[serde(rename = "Cn_r")]
    pub cn_r: f64,
    #[serde(rename = "CY_r", default)]
    pub cy_r: f64,
    #[serde(rename = "Cl_dl", alias = "Cl_da", default)]
    pub c_roll_dl: f64,
    #[serde(rename = "Cn_dl", alias = "Cn_da", default)]
    pub cn_dl: f64,
    #[serde(rename = "CY_dl", alias = "CY_da", default)]
    pub cy_dl: f64,
    #[serde(rename = "Cl_dn", alias = "Cl_dr", default)]
    pub c_roll_dn: f64,
    #[serde(rename = "Cn_dn", alias = "Cn_dr", default)]
    pub cn_dn: f64,
    #[serde(rename = "CY_dn", alias = "CY_dr", default)]
    pub cy_dn: f64,
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PropulsionSchema {
    #[serde(default)]
    pub max_thrust: Option<f64>,
}

/// The four control roles of Durham's linear model, each optional.
#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControlsSchema {
    #[serde(default)]
    pub thrust: Option<ControlSchema>,
    #[serde(default)]
    pub pitch: Option<ControlSchema>,
    #[serde(default)]
    pub roll: Option<ControlSchema>,
    #[serde(default)]
    pub yaw: Option<ControlSchema>,
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControlSchema {
    pub name: String,
    #[serde(default)]
    pub positive: Option<String>,
    #[serde(default)]
    pub min: Option<f64>,
    #[serde(default)]
    pub max: Option<f64>,
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StateSpaceSchema {
    pub states: Vec<String>,
    pub state_units: Vec<String>,
    pub inputs: Vec<String>,
    pub input_units: Vec<String>,
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    #[serde(default)]
    pub time_unit: Option<String>,
    /// names of the outputs y = C x + D u (optional; with `C`)
    #[serde(default)]
    pub outputs: Option<Vec<String>>,
    /// units of the outputs, one per output
    #[serde(default)]
    pub output_units: Option<Vec<String>>,
    /// output matrix, p × n
    #[serde(default, rename = "C")]
    pub c: Option<Vec<Vec<f64>>>,
    /// feedthrough matrix, p × m (default zeros)
    #[serde(default, rename = "D")]
    pub d: Option<Vec<Vec<f64>>>,
}
