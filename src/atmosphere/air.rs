//! Atmosphere models selectable per aircraft: the U.S. Standard Atmosphere 1976 (through
//! [`super::ussa1976`]) or a model's own formula, such as the one Stevens & Lewis
//! use for their F-16 (their subroutine ADC).

use serde::Serialize;

use crate::units::{FOOT, SLUG};

/// Air properties at one altitude (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Air {
    /// Density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// Speed of sound a (m/s).
    pub speed_of_sound_m_s: f64,
}

/// Which atmosphere an aircraft flies in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AirModel {
    /// U.S. Standard Atmosphere 1976, −5 to 86 km.
    Ussa1976,
    /// Stevens & Lewis, *Aircraft Control and Simulation*, subroutine ADC:
    /// T = 519 (1 − 0.703·10⁻⁵ h) °R (390 °R at and above 35,000 ft), ρ = 2.377·10⁻³
    /// (1 − 0.703·10⁻⁵ h)^4.14 slug/ft³, a = √(1.4 · 1716.3 · T) ft/s, h in ft.
    StevensLewis,
    /// U.S. Standard Atmosphere 1976 with density and speed of sound scaled so that they equal
    /// given values at a reference altitude (used for derivative files that override the
    /// reference density or speed of sound).
    ScaledUssa1976 {
        /// Density factor: the given ρ over the USSA 1976 ρ at the reference altitude.
        density_factor: f64,
        /// Speed-of-sound factor: the given a over the USSA 1976 a at the reference altitude.
        speed_of_sound_factor: f64,
    },
}

/// Why the air could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AirError {
    /// The U.S. Standard Atmosphere 1976 cannot be evaluated at the altitude.
    #[error("{0}")]
    Standard(#[from] super::AtmosphereError),
    /// The altitude is outside the Stevens & Lewis formula's range.
    #[error(
        "altitude {altitude_m} m is outside the Stevens & Lewis atmosphere (its density formula \
         is used from -5 km, the floor of USSA 1976, to 142,248 ft)"
    )]
    StevensLewisRange {
        /// Geometric altitude asked for (m).
        altitude_m: f64,
    },
}

impl crate::error::Classify for AirError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        ErrorKind::Input
    }
}

impl AirModel {
    /// Air at geometric altitude `altitude_m` (m).
    pub fn air(&self, altitude_m: f64) -> Result<Air, AirError> {
        match *self {
            AirModel::Ussa1976 => {
                let s = super::ussa1976(altitude_m)?;
                Ok(Air {
                    density_kg_m3: s.density_kg_m3,
                    speed_of_sound_m_s: s.speed_of_sound_m_s,
                })
            }
            AirModel::ScaledUssa1976 {
                density_factor,
                speed_of_sound_factor,
            } => {
                let s = super::ussa1976(altitude_m)?;
                Ok(Air {
                    density_kg_m3: s.density_kg_m3 * density_factor,
                    speed_of_sound_m_s: s.speed_of_sound_m_s * speed_of_sound_factor,
                })
            }
            AirModel::StevensLewis => {
                let h_ft = altitude_m / FOOT;
                let tfac = 1.0 - 0.703e-5 * h_ft;
                if !h_ft.is_finite() || tfac <= 0.0 || altitude_m < -5000.0 {
                    return Err(AirError::StevensLewisRange { altitude_m });
                }
                let t_r = if h_ft >= 35_000.0 {
                    390.0
                } else {
                    519.0 * tfac
                };
                let rho_slug_ft3 = 2.377e-3 * tfac.powf(4.14);
                let a_ft_s = (1.4 * 1716.3 * t_r).sqrt();
                Ok(Air {
                    density_kg_m3: rho_slug_ft3 * SLUG / (FOOT * FOOT * FOOT),
                    speed_of_sound_m_s: a_ft_s * FOOT,
                })
            }
        }
    }
}
