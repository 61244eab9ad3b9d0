//! The air along the trajectory: density, speed of sound, pressure and temperature at a
//! geometric altitude, from the U.S. Standard Atmosphere 1976 ([`crate::atmosphere`]), from a
//! vehicle's own model ([`crate::dynamics::atmosphere::AirModel`]), or from a table.

use serde::Serialize;

use crate::atmosphere::{AirModel, AtmosphereModel};

/// Gas constant of air used to complete models that give only ρ and a: R = R*/M₀ (J/(kg·K)).
const R_AIR: f64 = crate::atmosphere::R_STAR_J_KMOL_K / crate::atmosphere::M0_KG_KMOL;

/// Air properties at one altitude (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AirProperties {
    /// ρ (kg/m³).
    pub density_kg_m3: f64,
    /// a (m/s).
    pub speed_of_sound_m_s: f64,
    /// p (Pa).
    pub pressure_pa: f64,
    /// T (K).
    pub temperature_k: f64,
}

/// A tabulated atmosphere, linear in altitude between rows (altitudes strictly increasing).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AtmosphereTable {
    /// Geometric altitudes (m), strictly increasing.
    pub altitude_m: Vec<f64>,
    /// Air at each altitude.
    pub air: Vec<AirProperties>,
}

/// The atmosphere of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Atmosphere {
    /// U.S. Standard Atmosphere 1976, −5 to 86 km, exact formulation.
    Ussa1976,
    /// A vehicle's own model (e.g. Stevens & Lewis's); p and T follow from ρ and a with
    /// T = a²/(γR), p = ρRT.
    Model(AirModel),
    /// A table (e.g. the air logged by another simulation), linearly interpolated.
    Table(AtmosphereTable),
    /// One of the standard atmospheres of [`crate::atmosphere::evaluate`] over its whole
    /// range (USSA 1962 to 700 km, USSA 1976 to 1000 km); where the standard defines no speed
    /// of sound (above 86 or 90 km) a = (γR*T_M/M₀)^½ from its molecular-scale temperature.
    Standard(AtmosphereModel),
}

/// The atmosphere has no data at this altitude.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct AirOutOfRange(pub String);

impl AtmosphereTable {
    /// A table from rows, checked: at least two rows, finite, altitudes strictly increasing.
    pub fn new(altitude_m: Vec<f64>, air: Vec<AirProperties>) -> Result<Self, AirOutOfRange> {
        let ok = altitude_m.len() >= 2
            && altitude_m.len() == air.len()
            && altitude_m.windows(2).all(|w| w[1] > w[0])
            && altitude_m.iter().all(|h| h.is_finite())
            && air.iter().all(|a| {
                [
                    a.density_kg_m3,
                    a.speed_of_sound_m_s,
                    a.pressure_pa,
                    a.temperature_k,
                ]
                .iter()
                .all(|v| v.is_finite())
            });
        if !ok {
            return Err(AirOutOfRange(
                "an atmosphere table needs two or more finite rows with strictly increasing \
                 altitudes"
                    .to_string(),
            ));
        }
        Ok(AtmosphereTable { altitude_m, air })
    }

    fn at(&self, h: f64) -> Result<AirProperties, AirOutOfRange> {
        let hs = &self.altitude_m;
        let (lo, hi) = (hs[0], hs[hs.len() - 1]);
        if !(h >= lo && h <= hi) {
            return Err(AirOutOfRange(format!(
                "altitude {h} m is outside the atmosphere table ({lo} m to {hi} m)"
            )));
        }
        let i = hs.partition_point(|&x| x <= h).clamp(1, hs.len() - 1);
        let s = (h - hs[i - 1]) / (hs[i] - hs[i - 1]);
        let (a, b) = (&self.air[i - 1], &self.air[i]);
        let lerp = |x: f64, y: f64| x + s * (y - x);
        Ok(AirProperties {
            density_kg_m3: lerp(a.density_kg_m3, b.density_kg_m3),
            speed_of_sound_m_s: lerp(a.speed_of_sound_m_s, b.speed_of_sound_m_s),
            pressure_pa: lerp(a.pressure_pa, b.pressure_pa),
            temperature_k: lerp(a.temperature_k, b.temperature_k),
        })
    }
}

impl Atmosphere {
    /// The air at geometric altitude `h` (m).
    pub fn air(&self, h: f64) -> Result<AirProperties, AirOutOfRange> {
        match self {
            Atmosphere::Ussa1976 => {
                let s = crate::atmosphere::ussa1976(h).map_err(|e| AirOutOfRange(e.to_string()))?;
                Ok(AirProperties {
                    density_kg_m3: s.density_kg_m3,
                    speed_of_sound_m_s: s.speed_of_sound_m_s,
                    pressure_pa: s.pressure_pa,
                    temperature_k: s.temperature_k,
                })
            }
            Atmosphere::Model(m) => {
                let a = m.air(h).map_err(|e| AirOutOfRange(e.to_string()))?;
                let t = a.speed_of_sound_m_s.powi(2) / (crate::atmosphere::GAMMA * R_AIR);
                Ok(AirProperties {
                    density_kg_m3: a.density_kg_m3,
                    speed_of_sound_m_s: a.speed_of_sound_m_s,
                    pressure_pa: a.density_kg_m3 * R_AIR * t,
                    temperature_k: t,
                })
            }
            Atmosphere::Table(t) => t.at(h),
            Atmosphere::Standard(model) => standard(*model, h),
        }
    }
}

/// The air of a standard atmosphere at `h`, with p, T and a completed where the standard gives
/// only ρ and its molecular-scale temperature.
fn standard(model: AtmosphereModel, h: f64) -> Result<AirProperties, AirOutOfRange> {
    use crate::atmosphere::{GAMMA, M0_KG_KMOL, R_STAR_J_KMOL_K};
    let s = crate::atmosphere::evaluate(model, h).map_err(|e| AirOutOfRange(e.to_string()))?;
    let (Some(p), Some(t), Some(tm)) = (s.pressure_pa, s.temperature_k, s.molecular_temperature_k)
    else {
        return Err(AirOutOfRange(format!(
            "the {} atmosphere gives the density only; the simulator needs its pressure \
             and temperature (use ussa1962 or ussa1976)",
            crate::choice::Choice::name(model)
        )));
    };
    Ok(AirProperties {
        density_kg_m3: s.density_kg_m3,
        speed_of_sound_m_s: s
            .speed_of_sound_m_s
            .unwrap_or_else(|| (GAMMA * R_STAR_J_KMOL_K * tm / M0_KG_KMOL).sqrt()),
        pressure_pa: p,
        temperature_k: t,
    })
}
