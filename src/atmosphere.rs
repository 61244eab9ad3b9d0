//! U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562, NASA TM-X-74335), 0–86 km exact, and
//! selectable models to orbital altitudes ([`evaluate`] with [`AtmosphereModel`]): USSA 1976 to
//! 1000 km, USSA 1962 (GPO, 1962) to 700 km, and a labelled refit of the 1966 Supplements'
//! inverse polynomial, 0–200 km. Formulations and test vectors: shared/reference/atmosphere/README.md.
//!
//! The rest of this header describes the 0–86 km function [`ussa1976`].
//!
//! This is the standard's exact seven-layer formulation below 86 km geometric altitude: the
//! molecular-scale temperature `T_M` is linear in geopotential altitude `H` within each layer, and
//! pressure follows from the hydrostatic equation integrated in closed form. Everything is in SI
//! units (m, K, Pa, kg/m³, m/s, Pa·s); altitudes passed in are **geometric** (`z`).
//!
//! Equations used (numbers are those of the standard, Part 1):
//!
//! * gravity `g(z) = g0 (r0/(r0+z))²` (eq. 17) and geopotential altitude
//!   `H = r0 z/(r0+z)` (eq. 18), so `dH/dz = (r0/(r0+z))²`;
//! * `T_M = T_M,b + L_M,b (H − H_b)` (eq. 23);
//! * `P = P_b [T_M,b/T_M]^(g0 M0/(R* L_M,b))` for `L_M,b ≠ 0` (eq. 33a) and
//!   `P = P_b exp(−g0 M0 (H − H_b)/(R* T_M,b))` for `L_M,b = 0` (eq. 33b);
//! * `ρ = P M0/(R* T_M)` (eq. 42);
//! * speed of sound `C_s = (γ R* T_M/M0)^½` (eq. 50);
//! * dynamic viscosity (Sutherland) `μ = β T^(3/2)/(T + S)` (eq. 51), with kinetic `T`;
//! * kinetic temperature `T = T_M · (M/M0)`, from the definition of `T_M`, with the standard's
//!   tabulated molecular-weight ratio `M/M0` (exactly 1 below 80 km).
//!
//! The layer-base pressures `P_b` are not hard-coded: they are computed once by chaining eqs.
//! 33a/33b upward from `P0` = 101 325 Pa, and agree with the standard's printed `P_b` to all
//! printed digits (checked by a unit test).
//!
//! Range: the standard defines this formulation for 0 ≤ z ≤ 86 km, and its tables start at
//! −5 km with the first layer (`L = −6.5 K/km'`) extended downward. [`ussa1976`] therefore
//! accepts −5 000 m ≤ z ≤ 86 000 m ([`MIN_ALTITUDE_M`], [`MAX_ALTITUDE_M`]) and returns an error
//! for anything else, including NaN and ±∞. It never panics. The last layer's top, 84.852 km',
//! is the standard's rounding of H(86 km) = 84.852046 km'; the 4.7 cm between z = 85 999.953 m
//! and 86 000 m use the last layer's formulas, as the reference vectors do.
//!
//! Layer bases are right-continuous: an altitude at or above a base's geometric altitude
//! `z_b = r0 H_b/(r0 − H_b)` (evaluated in `f64`) belongs to the layer above it.
//! `T`, `P`, `ρ`, `a` and `μ` are continuous there; the density gradient is not (see
//! [`AtmosphereState::density_gradient_kg_m4`]).

use std::sync::LazyLock;

/// Sea-level standard acceleration of gravity `g0` (m/s²); also m²/(s²·m') for geopotential.
pub const G0_M_S2: f64 = 9.80665;
/// Universal gas constant `R*` of the 1976 standard, 8.31432 J/(mol·K), in J/(kmol·K).
pub const R_STAR_J_KMOL_K: f64 = 8_314.32;
/// Sea-level mean molar mass of air `M0` (kg/kmol), constant below 80 km.
pub const M0_KG_KMOL: f64 = 28.9644;
/// Effective Earth radius `r0` used for `H ↔ z` and `g(z)` (m): 6356.766 km.
pub const R0_M: f64 = 6_356_766.0;
/// Ratio of specific heats `γ` of air.
pub const GAMMA: f64 = 1.40;
/// Sea-level standard pressure `P0` (Pa).
pub const P0_PA: f64 = 101_325.0;
/// Sea-level standard temperature `T0` (K).
pub const T0_K: f64 = 288.15;
/// Sutherland constant `β` of the standard's viscosity law (kg/(m·s·K^½)).
pub const SUTHERLAND_BETA: f64 = 1.458e-6;
/// Sutherland temperature `S` of the standard's viscosity law (K).
pub const SUTHERLAND_S_K: f64 = 110.4;
/// Lowest geometric altitude accepted (m): the standard's tables start at −5 km.
pub const MIN_ALTITUDE_M: f64 = -5_000.0;
/// Highest geometric altitude accepted (m): top of the 0–86 km formulation.
pub const MAX_ALTITUDE_M: f64 = 86_000.0;

/// Hydrostatic constant `g0 M0/R*` in K per geopotential metre (34.163195 K/km').
const GMR_K_PER_M: f64 = G0_M_S2 * M0_KG_KMOL / R_STAR_J_KMOL_K;

/// Base geopotential altitudes `H_b` (m') of the seven layers, plus the top at 84.852 km'
/// (which is z = 86 km).
const BASE_H_M: [f64; 8] = [
    0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0,
];

/// Molecular-scale temperature gradients `L_M,b` (K/m') of the seven layers.
const LAPSE_K_PER_M: [f64; 7] = [-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002];

/// Start (m) and spacing (m) of the standard's `M/M0` table.
const MOLAR_RATIO_Z0_M: f64 = 80_000.0;
const MOLAR_RATIO_DZ_M: f64 = 500.0;
/// The standard's molecular-weight ratio `M/M0` at z = 80.0, 80.5, …, 86.0 km.
const MOLAR_RATIO: [f64; 13] = [
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786,
    0.999741, 0.999694, 0.999641, 0.999579,
];

/// One layer of the 0–86 km formulation, with its base values from hydrostatic chaining.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Layer {
    /// Base geopotential altitude `H_b` (m').
    base_h_m: f64,
    /// Base geometric altitude `z_b = r0 H_b/(r0 − H_b)` (m), used to select the layer.
    base_z_m: f64,
    /// Molecular-scale temperature gradient `L_M,b` (K/m').
    lapse_k_per_m: f64,
    /// Base molecular-scale temperature `T_M,b` (K).
    base_tm_k: f64,
    /// Base pressure `P_b` (Pa).
    base_p_pa: f64,
}

impl Layer {
    /// Molecular-scale temperature (eq. 23) and pressure (eq. 33a/33b) at geopotential `h_m`.
    fn evaluate(&self, h_m: f64) -> (f64, f64) {
        let dh = h_m - self.base_h_m;
        let tm = self.base_tm_k + self.lapse_k_per_m * dh;
        let p = if self.lapse_k_per_m == 0.0 {
            self.base_p_pa * (-GMR_K_PER_M * dh / self.base_tm_k).exp()
        } else {
            self.base_p_pa * (self.base_tm_k / tm).powf(GMR_K_PER_M / self.lapse_k_per_m)
        };
        (tm, p)
    }
}

/// The seven layers, with base values built by hydrostatic chaining from `T0`, `P0` (the
/// standard's Table 4 procedure). The state at the 84.852 km' top is `layers[6]` evaluated there.
static LAYERS: LazyLock<[Layer; 7]> = LazyLock::new(build_layer_table);

fn build_layer_table() -> [Layer; 7] {
    let mut layers = [Layer {
        base_h_m: 0.0,
        base_z_m: 0.0,
        lapse_k_per_m: 0.0,
        base_tm_k: T0_K,
        base_p_pa: P0_PA,
    }; 7];
    let (mut tm, mut p) = (T0_K, P0_PA);
    for (b, layer) in layers.iter_mut().enumerate() {
        *layer = Layer {
            base_h_m: BASE_H_M[b],
            base_z_m: R0_M * BASE_H_M[b] / (R0_M - BASE_H_M[b]),
            lapse_k_per_m: LAPSE_K_PER_M[b],
            base_tm_k: tm,
            base_p_pa: p,
        };
        (tm, p) = layer.evaluate(BASE_H_M[b + 1]);
    }
    layers
}

/// Linear interpolation of the standard's `M/M0` table in geometric altitude (1 below 80 km).
fn molar_mass_ratio(z_m: f64) -> f64 {
    if z_m <= MOLAR_RATIO_Z0_M {
        return 1.0;
    }
    let last = MOLAR_RATIO.len() - 1;
    let t = ((z_m - MOLAR_RATIO_Z0_M) / MOLAR_RATIO_DZ_M).clamp(0.0, last as f64);
    // `t` is finite and in [0, 12], so the conversion is exact and in range.
    let i = (t.floor() as usize).min(last - 1);
    let frac = t - i as f64;
    match (MOLAR_RATIO.get(i), MOLAR_RATIO.get(i + 1)) {
        (Some(lo), Some(hi)) => lo + frac * (hi - lo),
        _ => 1.0,
    }
}

/// The standard atmosphere at one geometric altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereState {
    /// Geometric altitude `z` (m), as requested.
    pub altitude_m: f64,
    /// Geopotential altitude `H = r0 z/(r0+z)` (m', eq. 18).
    pub geopotential_altitude_m: f64,
    /// Kinetic temperature `T = T_M · M/M0` (K); equals `T_M` below 80 km.
    pub temperature_k: f64,
    /// Molecular-scale temperature `T_M` (K, eq. 23); used for `P`, `ρ` and `a`.
    pub molecular_temperature_k: f64,
    /// Pressure `P` (Pa, eqs. 33a/33b).
    pub pressure_pa: f64,
    /// Density `ρ = P M0/(R* T_M)` (kg/m³, eq. 42).
    pub density_kg_m3: f64,
    /// Speed of sound `(γ R* T_M/M0)^½` (m/s, eq. 50).
    pub speed_of_sound_m_s: f64,
    /// Exact density gradient with respect to geometric altitude, `dρ/dz` (kg/m⁴):
    /// `dρ/dz = −ρ (g0 M0/R* + L_M,b)/T_M · (r0/(r0+z))²`, from `d ln ρ/dH = −(g0 M0/R* + L_M,b)/T_M`
    /// (hydrostatic equation with eq. 42) and `dH/dz = (r0/(r0+z))²`. Because `r = R_E + z`,
    /// this is also `dρ/dr`.
    ///
    /// It jumps by `−ρ ΔL_M,b/T_M · dH/dz` at each layer base. Convention: **right-continuous** —
    /// exactly on a base, the value of the layer above is returned. At the top, z = 86 km, the
    /// value is that of the 71–84.852 km' layer (the standard's next region starts there and is
    /// outside this module).
    pub density_gradient_kg_m4: f64,
    /// Dynamic viscosity `μ = β T^(3/2)/(T + S)` (Pa·s, eq. 51, Sutherland, kinetic `T`).
    pub dynamic_viscosity_pa_s: f64,
}

/// Why [`ussa1976`] returned no state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AtmosphereError {
    /// The altitude is finite but outside [`MIN_ALTITUDE_M`] ..= [`MAX_ALTITUDE_M`].
    #[error(
        "altitude {altitude_m} m is outside the U.S. Standard Atmosphere 1976 range {min_m} m to {max_m} m"
    )]
    OutOfRange {
        altitude_m: f64,
        min_m: f64,
        max_m: f64,
    },
    /// The altitude is NaN or infinite.
    #[error("altitude is not a finite number")]
    NotFinite,
}

/// U.S. Standard Atmosphere 1976 at geometric altitude z (m), 0 ≤ z ≤ 86 km.
///
/// Also accepts −5 km ≤ z < 0, where the standard's first layer (`L = −6.5 K/km'`) is extended
/// downward as in its tables. Returns [`AtmosphereError::NotFinite`] for NaN or ±∞ and
/// [`AtmosphereError::OutOfRange`] for any other altitude outside −5 000 m ..= 86 000 m.
///
/// See the module documentation for the equations; layer bases are right-continuous.
///
/// ```
/// let sea_level = phugoid::atmosphere::ussa1976(0.0).expect("in range");
/// assert!((sea_level.density_kg_m3 - 1.2249992).abs() < 5e-8);
/// ```
pub fn ussa1976(altitude_m: f64) -> Result<AtmosphereState, AtmosphereError> {
    if !altitude_m.is_finite() {
        return Err(AtmosphereError::NotFinite);
    }
    if !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&altitude_m) {
        return Err(AtmosphereError::OutOfRange {
            altitude_m,
            min_m: MIN_ALTITUDE_M,
            max_m: MAX_ALTITUDE_M,
        });
    }
    let z = altitude_m;
    let radius_ratio = R0_M / (R0_M + z);
    let h = z * radius_ratio; // eq. 18
    let dh_dz = radius_ratio * radius_ratio;

    let layers = &*LAYERS;
    // Right-continuous in the argument z: the highest layer whose geometric base is at or below
    // z; the first layer also covers z < 0.
    let layer = layers
        .iter()
        .rev()
        .find(|layer| z >= layer.base_z_m)
        .unwrap_or(&layers[0]);
    let (tm, p) = layer.evaluate(h);

    let rho = p * M0_KG_KMOL / (R_STAR_J_KMOL_K * tm); // eq. 42
    let speed_of_sound = (GAMMA * R_STAR_J_KMOL_K * tm / M0_KG_KMOL).sqrt(); // eq. 50
    let t = tm * molar_mass_ratio(z);
    let mu = SUTHERLAND_BETA * t * t.sqrt() / (t + SUTHERLAND_S_K); // eq. 51
    let drho_dz = -rho * (GMR_K_PER_M + layer.lapse_k_per_m) / tm * dh_dz;

    Ok(AtmosphereState {
        altitude_m: z,
        geopotential_altitude_m: h,
        temperature_k: t,
        molecular_temperature_k: tm,
        pressure_pa: p,
        density_kg_m3: rho,
        speed_of_sound_m_s: speed_of_sound,
        density_gradient_kg_m4: drho_dz,
        dynamic_viscosity_pa_s: mu,
    })
}

// ---------------------------------------------------------------------------------------------
// Selectable models to orbital altitudes: USSA 1976 to 1000 km, USSA 1962 to 700 km, and a
// refit of the 1966 Supplements' inverse polynomial (0–200 km).
// ---------------------------------------------------------------------------------------------

/// A standard atmosphere that [`evaluate`] can compute.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum AtmosphereModel {
    /// U.S. Standard Atmosphere 1976, −5 to 1000 km: the exact 0–86 km formulation of
    /// [`ussa1976`], and above 86 km a cubic Hermite interpolation of ln ρ (value and exact slope
    /// at 276 nodes of the standard's species-diffusion model) and of ln p, with the
    /// standard's closed-form kinetic temperature (reference README §1.3).
    Ussa1976,
    /// U.S. Standard Atmosphere 1962, −5 to 700 km, exact closed form: molecular-scale
    /// temperature linear in geopotential altitude to 90 km, linear in geometric altitude from
    /// 90 to 700 km (reference README §2). The atmosphere of the paper's appendix A.
    Ussa1962,
    /// A minimax **refit** (not the published coefficients, which were not available) of the
    /// 1966 Supplements' inverse polynomial ρ/ρ_s = 1/(A0 + A1 h + … + A11 h¹¹)⁴ to USSA 1962,
    /// h geometric km, 0–200 km; max density error 3.3 % (reference README §3). Density and
    /// its gradient only.
    #[value(name = "ussa1962-refit")]
    #[serde(rename = "ussa1962-refit")]
    Ussa1962Refit,
}

impl AtmosphereModel {
    /// Valid geometric altitude range (m) of the model.
    pub fn range_m(self) -> (f64, f64) {
        match self {
            AtmosphereModel::Ussa1976 => (MIN_ALTITUDE_M, 1_000_000.0),
            AtmosphereModel::Ussa1962 => (MIN_ALTITUDE_M, 700_000.0),
            AtmosphereModel::Ussa1962Refit => (0.0, 200_000.0),
        }
    }

    /// The name used in files, flags and output (`ussa1976`, `ussa1962`, `ussa1962-refit`).
    pub fn name(self) -> &'static str {
        match self {
            AtmosphereModel::Ussa1976 => "ussa1976",
            AtmosphereModel::Ussa1962 => "ussa1962",
            AtmosphereModel::Ussa1962Refit => "ussa1962-refit",
        }
    }

    /// A human title, e.g. "U.S. Standard Atmosphere 1962".
    pub fn title(self) -> &'static str {
        match self {
            AtmosphereModel::Ussa1976 => "U.S. Standard Atmosphere 1976",
            AtmosphereModel::Ussa1962 => "U.S. Standard Atmosphere 1962",
            AtmosphereModel::Ussa1962Refit => {
                "USSA 1962, inverse-polynomial refit (not the 1966 coefficients)"
            }
        }
    }

    /// Parse a model name as written in files (see [`AtmosphereModel::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        [
            AtmosphereModel::Ussa1976,
            AtmosphereModel::Ussa1962,
            AtmosphereModel::Ussa1962Refit,
        ]
        .into_iter()
        .find(|m| m.name() == name)
    }
}

/// One standard atmosphere at one geometric altitude, from [`evaluate`]. Quantities a model
/// does not define there are `None` (speed of sound above 86 km in 1976 and above 90 km in
/// 1962; kinetic temperature above 90 km in 1962; everything but ρ and dρ/dz for the refit).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AtmosphereSample {
    /// The model evaluated.
    pub model: AtmosphereModel,
    /// Geometric altitude z (m), as requested.
    pub altitude_m: f64,
    /// Density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// dρ/dz = dρ/dr (kg/m⁴).
    pub density_gradient_kg_m4: f64,
    /// Pressure p (Pa).
    pub pressure_pa: Option<f64>,
    /// Kinetic temperature T (K).
    pub temperature_k: Option<f64>,
    /// Molecular-scale temperature T_M = T M0/M (K).
    pub molecular_temperature_k: Option<f64>,
    /// Mean molar mass M (kg/kmol).
    pub molar_mass_kg_kmol: Option<f64>,
    /// Speed of sound (m/s), where the standard defines it.
    pub speed_of_sound_m_s: Option<f64>,
}

impl AtmosphereSample {
    /// Inverse density scale height β = −d ln ρ/dz (1/m).
    pub fn inverse_scale_height_per_m(&self) -> f64 {
        -self.density_gradient_kg_m4 / self.density_kg_m3
    }

    fn from_state(model: AtmosphereModel, s: &AtmosphereState) -> Self {
        AtmosphereSample {
            model,
            altitude_m: s.altitude_m,
            density_kg_m3: s.density_kg_m3,
            density_gradient_kg_m4: s.density_gradient_kg_m4,
            pressure_pa: Some(s.pressure_pa),
            temperature_k: Some(s.temperature_k),
            molecular_temperature_k: Some(s.molecular_temperature_k),
            molar_mass_kg_kmol: Some(M0_KG_KMOL * s.temperature_k / s.molecular_temperature_k),
            speed_of_sound_m_s: Some(s.speed_of_sound_m_s),
        }
    }
}

/// Why [`evaluate`] returned no sample.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The altitude is NaN or infinite.
    #[error("altitude is not a finite number")]
    NotFinite,
    /// The altitude is outside the model's range.
    #[error("altitude {altitude_m} m is outside the {} range {min_m} m to {max_m} m", model.title())]
    OutOfRange {
        model: AtmosphereModel,
        altitude_m: f64,
        min_m: f64,
        max_m: f64,
    },
    /// The embedded USSA 1976 86–1000 km node table could not be read (a build defect).
    #[error("the embedded USSA 1976 86-1000 km table is invalid: {0}")]
    Table(String),
}

/// Evaluate a standard atmosphere at geometric altitude `altitude_m` (m).
///
/// * [`AtmosphereModel::Ussa1976`]: [`ussa1976`] to 86 km (including 86 km itself, whose
///   gradient is the one from below); above, Hermite interpolation of the node table (the node
///   at 100 km carries the slope from below, a node 0.1 m higher the slope from above: the
///   standard's 2.9 % jump in d ln ρ/dz is kept).
/// * [`AtmosphereModel::Ussa1962`]: the exact closed form; layer bases right-continuous.
/// * [`AtmosphereModel::Ussa1962Refit`]: ρ = ρ_s/P(h)⁴, dρ/dh = −4 ρ_s P′(h)/P(h)⁵.
///
/// ```
/// use phugoid::atmosphere::{evaluate, AtmosphereModel};
/// let s = evaluate(AtmosphereModel::Ussa1962, 146_000.0).expect("in range");
/// assert!((s.density_kg_m3 / 2.3073115e-9 - 1.0).abs() < 1e-6);
/// ```
pub fn evaluate(model: AtmosphereModel, altitude_m: f64) -> Result<AtmosphereSample, ModelError> {
    if !altitude_m.is_finite() {
        return Err(ModelError::NotFinite);
    }
    let (min_m, max_m) = model.range_m();
    if !(min_m..=max_m).contains(&altitude_m) {
        return Err(ModelError::OutOfRange {
            model,
            altitude_m,
            min_m,
            max_m,
        });
    }
    let out_of_range = |_| ModelError::OutOfRange {
        model,
        altitude_m,
        min_m,
        max_m,
    };
    match model {
        AtmosphereModel::Ussa1976 if altitude_m <= MAX_ALTITUDE_M => {
            let s = ussa1976(altitude_m).map_err(out_of_range)?;
            Ok(AtmosphereSample::from_state(model, &s))
        }
        AtmosphereModel::Ussa1976 => upper_1976(altitude_m),
        AtmosphereModel::Ussa1962 => Ok(ussa1962(altitude_m)),
        AtmosphereModel::Ussa1962Refit => Ok(refit_1962(altitude_m)),
    }
}

// --- USSA 1976 above 86 km -------------------------------------------------------------------

/// Node table of the 1976 standard's species-diffusion model, 86.0001–1000 km (reference
/// `ussa1976_full_model_grid.csv`: z, T, p, ρ, d ln ρ/dz, M).
const UPPER_1976_GRID: &str = include_str!("atmosphere/ussa1976_full_model_grid.csv");

#[derive(Debug, Clone, Copy)]
struct UpperNode {
    z_m: f64,
    ln_rho: f64,
    /// d ln ρ/dz (1/m), the model's exact slope.
    dln_rho: f64,
    ln_p: f64,
    /// d ln p/dz = −ρ g/p (1/m), hydrostatic.
    dln_p: f64,
}

static UPPER_1976: LazyLock<Result<Vec<UpperNode>, String>> =
    LazyLock::new(|| parse_upper_grid(UPPER_1976_GRID));

fn parse_upper_grid(text: &str) -> Result<Vec<UpperNode>, String> {
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header = lines.next().ok_or("no header")?;
    if header != "z_km,T_K,p_Pa,rho_kg_m3,dlnrho_dz_per_km,M_kg_kmol" {
        return Err(format!("unexpected header {header:?}"));
    }
    let mut nodes: Vec<UpperNode> = Vec::new();
    for line in lines {
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{line:?}: {e}"))?;
        let [z_km, _t, p, rho, dln_rho_km, _m] = f[..] else {
            return Err(format!("{line:?}: expected 6 fields"));
        };
        let z_m = z_km * 1000.0;
        if !(p > 0.0 && rho > 0.0) || nodes.last().is_some_and(|n| n.z_m >= z_m) {
            return Err(format!(
                "{line:?}: non-positive value or unordered altitude"
            ));
        }
        let g = G0_M_S2 * (R0_M / (R0_M + z_m)).powi(2);
        nodes.push(UpperNode {
            z_m,
            ln_rho: rho.ln(),
            dln_rho: dln_rho_km / 1000.0,
            ln_p: p.ln(),
            dln_p: -rho * g / p,
        });
    }
    if nodes.len() < 2 {
        return Err("fewer than two nodes".into());
    }
    Ok(nodes)
}

/// Cubic Hermite interpolant of (value, slope) at two nodes, and its derivative.
fn hermite(z0: f64, z1: f64, y0: f64, d0: f64, y1: f64, d1: f64, z: f64) -> (f64, f64) {
    let h = z1 - z0;
    let t = (z - z0) / h;
    let (t2, t3) = (t * t, t * t * t);
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let y = h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1;
    let dy = ((6.0 * t2 - 6.0 * t) * y0
        + (3.0 * t2 - 4.0 * t + 1.0) * h * d0
        + (-6.0 * t2 + 6.0 * t) * y1
        + (3.0 * t2 - 2.0 * t) * h * d1)
        / h;
    (y, dy)
}

/// Kinetic temperature of the 1976 standard above 86 km (K), the four defining segments
/// (standard eqs. 25–31; reference README §1.3.1).
pub fn ussa1976_upper_temperature_k(z_m: f64) -> f64 {
    let z = z_m / 1000.0;
    if z < 91.0 {
        186.8673
    } else if z <= 110.0 {
        let (tc, a_k, a_km) = (263.1905, -76.3232, -19.9429);
        tc + a_k * (1.0 - ((z - 91.0) / a_km).powi(2)).max(0.0).sqrt()
    } else if z < 120.0 {
        240.0 + 12.0 * (z - 110.0)
    } else {
        let r0_km = R0_M / 1000.0;
        let xi = (z - 120.0) * (r0_km + 120.0) / (r0_km + z);
        1000.0 - (1000.0 - 360.0) * (-0.01875 * xi).exp()
    }
}

fn upper_1976(z_m: f64) -> Result<AtmosphereSample, ModelError> {
    let nodes = UPPER_1976
        .as_ref()
        .map_err(|e| ModelError::Table(e.clone()))?;
    // Right-continuous interval search: the last node at or below z (the first interval also
    // covers 86 km < z < 86.0001 km).
    let i = nodes
        .partition_point(|n| n.z_m <= z_m)
        .saturating_sub(1)
        .min(nodes.len() - 2);
    let (a, b) = (nodes[i], nodes[i + 1]);
    let (ln_rho, dln_rho) = hermite(a.z_m, b.z_m, a.ln_rho, a.dln_rho, b.ln_rho, b.dln_rho, z_m);
    let (ln_p, _) = hermite(a.z_m, b.z_m, a.ln_p, a.dln_p, b.ln_p, b.dln_p, z_m);
    let (rho, p) = (ln_rho.exp(), ln_p.exp());
    let t = ussa1976_upper_temperature_k(z_m);
    let m = rho * R_STAR_J_KMOL_K * t / p;
    Ok(AtmosphereSample {
        model: AtmosphereModel::Ussa1976,
        altitude_m: z_m,
        density_kg_m3: rho,
        density_gradient_kg_m4: rho * dln_rho,
        pressure_pa: Some(p),
        temperature_k: Some(t),
        molecular_temperature_k: Some(t * M0_KG_KMOL / m),
        molar_mass_kg_kmol: Some(m),
        speed_of_sound_m_s: None,
    })
}

// --- USSA 1962 -------------------------------------------------------------------------------

/// USSA 1962 geopotential layers below 90 km: base H_b (m') and gradient L (K/m').
const LAYERS_1962_H: [(f64, f64); 8] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (52_000.0, -0.002),
    (61_000.0, -0.004),
    (79_000.0, 0.0),
];
/// Base of the geometric part (m).
const Z_GEOMETRIC_1962_M: f64 = 90_000.0;
/// USSA 1962 layers linear in geometric altitude, 90–700 km: base z_b (m), gradient (K/m).
const LAYERS_1962_Z: [(f64, f64); 13] = [
    (90_000.0, 0.003),
    (100_000.0, 0.005),
    (110_000.0, 0.010),
    (120_000.0, 0.020),
    (150_000.0, 0.015),
    (160_000.0, 0.010),
    (170_000.0, 0.007),
    (190_000.0, 0.005),
    (230_000.0, 0.004),
    (300_000.0, 0.0033),
    (400_000.0, 0.0026),
    (500_000.0, 0.0017),
    (600_000.0, 0.0011),
];

/// A 1962 layer with its base state from hydrostatic chaining.
#[derive(Debug, Clone, Copy)]
struct Layer1962 {
    /// Base: geopotential m' for the geopotential part, geometric m above 90 km.
    base: f64,
    /// Base geometric altitude (m), for the layer search.
    base_z_m: f64,
    lapse: f64,
    base_tm_k: f64,
    base_p_pa: f64,
    geometric: bool,
}

impl Layer1962 {
    /// (T_M, P, d ln ρ/dz) at geometric altitude z.
    fn evaluate(&self, z_m: f64) -> (f64, f64, f64) {
        let ratio = R0_M / (R0_M + z_m);
        if !self.geometric {
            let probe = Layer {
                base_h_m: self.base,
                base_z_m: self.base_z_m,
                lapse_k_per_m: self.lapse,
                base_tm_k: self.base_tm_k,
                base_p_pa: self.base_p_pa,
            };
            let (tm, p) = probe.evaluate(z_m * ratio);
            let dln = -(GMR_K_PER_M + self.lapse) / tm * ratio * ratio;
            return (tm, p, dln);
        }
        // T_M = T_M,b + L (z − z_b); d ln P/dz = −g0 r0² M0/(R* u² T_M), u = r0 + z.
        let tm = self.base_tm_k + self.lapse * (z_m - self.base);
        let (u, ub) = (R0_M + z_m, R0_M + self.base);
        let k = GMR_K_PER_M * R0_M * R0_M;
        let ln_ratio = if self.lapse == 0.0 {
            -k / self.base_tm_k * (1.0 / ub - 1.0 / u)
        } else {
            // With c = u_b − T_M,b/L (T_M = L (u − c)):
            // ∫ du/(u² (u − c)) = ln((u − c)/u)/c² + 1/(c u).
            let c = ub - self.base_tm_k / self.lapse;
            let integral =
                ((tm / self.base_tm_k).ln() - (u / ub).ln()) / (c * c) + (ub - u) / (c * u * ub);
            -k / self.lapse * integral
        };
        let p = self.base_p_pa * ln_ratio.exp();
        let g_ratio = (R0_M / u).powi(2);
        let dln = -(GMR_K_PER_M * g_ratio + self.lapse) / tm;
        (tm, p, dln)
    }
}

static LAYERS_1962: LazyLock<Vec<Layer1962>> = LazyLock::new(build_1962);

fn build_1962() -> Vec<Layer1962> {
    let mut layers = Vec::with_capacity(LAYERS_1962_H.len() + LAYERS_1962_Z.len());
    let (mut tm, mut p) = (T0_K, P0_PA);
    let h_top = Z_GEOMETRIC_1962_M * R0_M / (R0_M + Z_GEOMETRIC_1962_M);
    for (b, &(h_b, lapse)) in LAYERS_1962_H.iter().enumerate() {
        let layer = Layer1962 {
            base: h_b,
            base_z_m: R0_M * h_b / (R0_M - h_b),
            lapse,
            base_tm_k: tm,
            base_p_pa: p,
            geometric: false,
        };
        let next_h = LAYERS_1962_H.get(b + 1).map_or(h_top, |l| l.0);
        let z_next = R0_M * next_h / (R0_M - next_h);
        (tm, p, _) = layer.evaluate(z_next);
        layers.push(layer);
    }
    for (b, &(z_b, lapse)) in LAYERS_1962_Z.iter().enumerate() {
        let layer = Layer1962 {
            base: z_b,
            base_z_m: z_b,
            lapse,
            base_tm_k: tm,
            base_p_pa: p,
            geometric: true,
        };
        let z_next = LAYERS_1962_Z.get(b + 1).map_or(700_000.0, |l| l.0);
        (tm, p, _) = layer.evaluate(z_next);
        layers.push(layer);
    }
    layers
}

/// USSA 1962 at geometric altitude z (m), −5 km ≤ z ≤ 700 km (checked by the caller).
fn ussa1962(z_m: f64) -> AtmosphereSample {
    let layers = &*LAYERS_1962;
    let layer = layers
        .iter()
        .rev()
        .find(|l| {
            // z = 90 km itself belongs to the geopotential part (reference README §2.3).
            if l.geometric && l.base_z_m == Z_GEOMETRIC_1962_M {
                z_m > l.base_z_m
            } else {
                z_m >= l.base_z_m
            }
        })
        .unwrap_or(&layers[0]);
    let (tm, p, dln) = layer.evaluate(z_m);
    let rho = p * M0_KG_KMOL / (R_STAR_J_KMOL_K * tm);
    let below_90 = z_m <= Z_GEOMETRIC_1962_M;
    AtmosphereSample {
        model: AtmosphereModel::Ussa1962,
        altitude_m: z_m,
        density_kg_m3: rho,
        density_gradient_kg_m4: rho * dln,
        pressure_pa: Some(p),
        // The 1962 mean molar mass is M0 to 90 km; above, kinetic T needs its M(z) table.
        temperature_k: below_90.then_some(tm),
        molecular_temperature_k: Some(tm),
        molar_mass_kg_kmol: below_90.then_some(M0_KG_KMOL),
        speed_of_sound_m_s: below_90.then(|| (GAMMA * R_STAR_J_KMOL_K * tm / M0_KG_KMOL).sqrt()),
    }
}

// --- 1966 inverse polynomial, refit ----------------------------------------------------------

/// Sea-level density ρ_s of the refit (kg/m³).
pub const REFIT_RHO_S_KG_M3: f64 = 1.2249992;
/// Coefficients A0…A11 of the **refit** (reference `ussa1962_inverse_poly_refit_coeffs.csv`),
/// h in km: not the 1966 Supplements' published values.
// Copied digit for digit from the reference CSV (18 significant figures).
#[allow(clippy::excessive_precision)]
pub const REFIT_COEFFICIENTS: [f64; 12] = [
    1.000_000_000_000_028_42e0,
    2.169_250_021_299_546_85e-2,
    6.169_579_402_528_882_26e-5,
    1.936_606_775_547_918_26e-4,
    -1.496_491_375_434_573_53e-5,
    6.431_684_333_383_759_92e-7,
    -1.554_235_693_798_814_80e-8,
    2.178_209_221_252_398_29e-10,
    -1.790_183_399_860_331_98e-12,
    8.505_502_434_414_656_74e-15,
    -2.165_577_632_954_281_38e-17,
    2.290_176_642_991_707_08e-20,
];

fn refit_1962(z_m: f64) -> AtmosphereSample {
    let h = z_m / 1000.0;
    // Horner for P(h) and P'(h) together.
    let (mut p, mut dp) = (0.0, 0.0);
    for a in REFIT_COEFFICIENTS.iter().rev() {
        dp = dp * h + p;
        p = p * h + a;
    }
    let rho = REFIT_RHO_S_KG_M3 / p.powi(4);
    AtmosphereSample {
        model: AtmosphereModel::Ussa1962Refit,
        altitude_m: z_m,
        density_kg_m3: rho,
        density_gradient_kg_m4: -4.0 * rho * dp / p / 1000.0,
        pressure_pa: None,
        temperature_k: None,
        molecular_temperature_k: None,
        molar_mass_kg_kmol: None,
        speed_of_sound_m_s: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `|ours − printed| ≤ half a unit in the last printed digit` (+ 1e-12 relative slack for
    /// the binary representation of the printed decimal).
    fn assert_printed(ours: f64, printed: f64, half_unit: f64, what: &str) {
        let err = (ours - printed).abs();
        assert!(
            err <= half_unit + 1e-12 * printed.abs(),
            "{what}: ours {ours:.10e}, printed {printed}, |error| {err:.3e} > {half_unit:.1e}"
        );
    }

    fn state(z: f64) -> AtmosphereState {
        match ussa1976(z) {
            Ok(s) => s,
            Err(e) => panic!("ussa1976({z}) failed: {e}"),
        }
    }

    #[test]
    fn hydrostatic_constant_matches_standard() {
        // g0 M0 / R* = 34.163195 K/km' as printed.
        assert_printed(GMR_K_PER_M * 1000.0, 34.163195, 5e-7, "g0 M0/R*");
    }

    #[test]
    fn chained_base_values_match_table_4() {
        // Standard's Table 4 (README §1.2 / layers CSV header): P_b as printed, T_M,b.
        let published_p: [(f64, f64); 8] = [
            (101_325.0, 0.5),
            (22_632.06, 0.005),
            (5_474.889, 0.0005),
            (868.0187, 0.00005),
            (110.9063, 0.00005),
            (66.93887, 0.000005),
            (3.956420, 0.0000005),
            (0.3733836, 0.00000005),
        ];
        let published_tm = [
            288.15, 216.65, 216.65, 228.65, 270.65, 270.65, 214.65, 186.946,
        ];
        let layers = &*LAYERS;
        for (b, layer) in layers.iter().enumerate() {
            let (p, half) = published_p[b];
            assert_printed(layer.base_p_pa, p, half, &format!("P_{b}"));
            assert_printed(layer.base_tm_k, published_tm[b], 1e-9, &format!("T_M,{b}"));
        }
        let (tm7, p7) = layers[6].evaluate(BASE_H_M[7]);
        assert_printed(p7, published_p[7].0, published_p[7].1, "P_7");
        assert_printed(tm7, published_tm[7], 1e-9, "T_M,7");
    }

    #[test]
    fn sea_level() {
        let s = state(0.0);
        assert_eq!(s.geopotential_altitude_m, 0.0);
        assert_printed(s.temperature_k, 288.15, 1e-12, "T0");
        assert_printed(s.pressure_pa, 101_325.0, 1e-9, "P0");
        assert_printed(s.density_kg_m3, 1.2249992, 5e-8, "rho0");
        assert_printed(s.speed_of_sound_m_s, 340.294, 5e-4, "a0");
        // Standard's sea-level viscosity 1.7894e-5 Pa s.
        assert_printed(s.dynamic_viscosity_pa_s, 1.7894e-5, 5e-10, "mu0");
        // Sea-level -d ln rho/dz = 0.096003 /km (README §1.4).
        assert_printed(
            -s.density_gradient_kg_m4 / s.density_kg_m3 * 1000.0,
            0.096003,
            5e-7,
            "beta0",
        );
    }

    #[test]
    fn forty_thousand_feet() {
        // 40 000 ft geometric = 12 192 m, in the isothermal layer 11–20 km'.
        let s = state(12_192.0);
        // Independent closed form from the printed Table 4 base values P_1 = 22 632.06 Pa,
        // T_M,1 = 216.65 K and the printed hydrostatic constant 34.163195 K/km'.
        let h_km: f64 = 6_356.766 * 12.192 / (6_356.766 + 12.192);
        let p = 22_632.06 * (-34.163195 * (h_km - 11.0) / 216.65).exp();
        assert!((s.geopotential_altitude_m / 1000.0 - h_km).abs() < 1e-9);
        // P_1 is printed to 7 digits (half a unit = 2.2e-7 relative).
        assert!(
            (s.pressure_pa / p - 1.0).abs() < 2.3e-7,
            "{} vs {p}",
            s.pressure_pa
        );
        assert_printed(s.temperature_k, 216.65, 1e-9, "T(12 192 m)");
        assert!((s.density_kg_m3 / (p * 28.9644 / (8_314.32 * 216.65)) - 1.0).abs() < 2.3e-7);
    }

    #[test]
    fn kinetic_temperature_at_86_km() {
        let s = state(86_000.0);
        // README §1.2: T(86 km) = 186.8673 K (kinetic), T_M(86 km) = 186.946 K (Table 4 at 84.852 km').
        assert_printed(s.temperature_k, 186.8673, 5e-4, "T(86 km)");
        assert_printed(s.molecular_temperature_k, 186.946, 5e-4, "T_M(86 km)");
        // Below 80 km T = T_M exactly.
        let s = state(79_999.0);
        assert_eq!(s.temperature_k, s.molecular_temperature_k);
        // Table points reproduced exactly, midpoints interpolated linearly.
        assert!((molar_mass_ratio(83_000.0) - 0.999870).abs() < 1e-15);
        assert!((molar_mass_ratio(83_250.0) - 0.5 * (0.999870 + 0.999829)).abs() < 1e-15);
        assert!((molar_mass_ratio(86_000.0) - 0.999579).abs() < 1e-15);
        assert_eq!(molar_mass_ratio(80_000.0), 1.0);
    }

    #[test]
    fn continuity_and_gradient_jump_at_layer_bases() {
        for b in 1..7 {
            let zb = LAYERS[b].base_z_m;
            let below = state(zb - 1e-6);
            let at = state(zb);
            let above = state(zb + 1e-6);
            for (x, y) in [
                (below.density_kg_m3, above.density_kg_m3),
                (below.pressure_pa, above.pressure_pa),
                (below.molecular_temperature_k, above.molecular_temperature_k),
            ] {
                assert!((x / y - 1.0).abs() < 1e-9, "layer base {b}: {x} vs {y}");
            }
            // Jump in dρ/dz: −ρ ΔL/T_M · dH/dz; the value exactly at the base is from above.
            let expected_jump = -at.density_kg_m3 * (LAPSE_K_PER_M[b] - LAPSE_K_PER_M[b - 1])
                / at.molecular_temperature_k
                * (R0_M / (R0_M + zb)).powi(2);
            let jump = above.density_gradient_kg_m4 - below.density_gradient_kg_m4;
            assert!(
                (jump - expected_jump).abs() <= 1e-6 * expected_jump.abs(),
                "base {b}: jump {jump} vs {expected_jump}"
            );
            assert!(
                (at.density_gradient_kg_m4 / above.density_gradient_kg_m4 - 1.0).abs() < 1e-9,
                "base {b} not right-continuous"
            );
        }
    }

    #[test]
    fn range_and_non_finite_inputs() {
        assert_eq!(ussa1976(f64::NAN), Err(AtmosphereError::NotFinite));
        assert_eq!(ussa1976(f64::INFINITY), Err(AtmosphereError::NotFinite));
        assert_eq!(ussa1976(f64::NEG_INFINITY), Err(AtmosphereError::NotFinite));
        for z in [
            86_000.000_001,
            -5_000.000_001,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            -R0_M,
        ] {
            assert_eq!(
                ussa1976(z),
                Err(AtmosphereError::OutOfRange {
                    altitude_m: z,
                    min_m: MIN_ALTITUDE_M,
                    max_m: MAX_ALTITUDE_M
                })
            );
        }
        for z in [
            -5_000.0,
            -0.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            86_000.0,
        ] {
            let s = state(z);
            assert!(s.density_kg_m3.is_finite() && s.density_kg_m3 > 0.0);
            assert!(s.density_gradient_kg_m4 < 0.0);
        }
        let msg = ussa1976(90_000.0).err().map(|e| e.to_string());
        assert_eq!(
            msg.as_deref(),
            Some(
                "altitude 90000 m is outside the U.S. Standard Atmosphere 1976 range -5000 m to 86000 m"
            )
        );
    }

    #[test]
    fn below_sea_level_extends_first_layer() {
        let s = state(-5_000.0);
        let h = -5_000.0 * R0_M / (R0_M - 5_000.0);
        assert!((s.molecular_temperature_k - (288.15 - 0.0065 * h)).abs() < 1e-9);
        assert!(s.pressure_pa > P0_PA && s.density_kg_m3 > 1.2249992);
    }

    #[test]
    fn density_decreases_monotonically() {
        let mut previous = state(MIN_ALTITUDE_M);
        let mut z = MIN_ALTITUDE_M;
        while z < MAX_ALTITUDE_M {
            z = (z + 250.0).min(MAX_ALTITUDE_M);
            let s = state(z);
            assert!(s.density_kg_m3 < previous.density_kg_m3, "at {z} m");
            assert!(s.pressure_pa < previous.pressure_pa, "at {z} m");
            assert!(s.density_gradient_kg_m4 < 0.0, "at {z} m");
            previous = s;
        }
    }
}
