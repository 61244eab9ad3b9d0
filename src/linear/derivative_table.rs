//! The dimensional stability and control derivatives of [`super::dimensional_derivatives`]
//! as a list people can read: each with its unit, in Etkin's convention X_y = ∂X/∂y (Durham
//! §8.6.2) and divided by the mass or the moment of inertia (the "other authors'" convention
//! of §8.6.2, the entries of Durham's literal approximations, eqs. 10.1–10.6), plus the
//! α- and β-forms X_α = V X_w, L_β = V L_v, …, and Durham's mass and inertia parameters
//! m̂, Î (app. B.2, B.4).

use serde::Serialize;

use super::derivative_model::{DimensionalDerivatives, dimensional_derivatives};
use crate::aircraft::DerivativeAircraft;
use crate::effector::ControlRole;
use crate::units::{FOOT, POUND_FORCE, UnitSystem};

/// A unit as powers of force, length and time (radians are 1): N·s/m is (1, −1, 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct DerivativeUnit {
    /// Power of force (N or lbf).
    pub force: i32,
    /// Power of length (m or ft).
    pub length: i32,
    /// Power of time (s).
    pub time: i32,
}

const fn unit(force: i32, length: i32, time: i32) -> DerivativeUnit {
    DerivativeUnit {
        force,
        length,
        time,
    }
}

impl DerivativeUnit {
    /// The unit divided by a mass (N·s²/m) or by a moment of inertia (N·m·s²).
    pub fn divided_by(self, divisor: Divisor) -> DerivativeUnit {
        let length = match divisor {
            Divisor::Mass => -1,
            _ => 1,
        };
        unit(self.force - 1, self.length - length, self.time - 2)
    }

    /// Factor that converts a value in SI to `system` (multiply).
    pub fn from_si(self, system: UnitSystem) -> f64 {
        match system {
            UnitSystem::Si => 1.0,
            UnitSystem::Imperial => POUND_FORCE.powi(-self.force) * FOOT.powi(-self.length),
        }
    }

    /// The symbol in `system`: `N*s/m`, `lbf*ft*s`, `1/s`, `ft/s^2`, `1/(ft*s)`.
    pub fn symbol(self, system: UnitSystem) -> String {
        let (f, l) = match system {
            UnitSystem::Si => ("N", "m"),
            UnitSystem::Imperial => ("lbf", "ft"),
        };
        let power = |s: &str, p: i32| {
            if p.abs() == 1 {
                s.to_string()
            } else {
                format!("{s}^{}", p.abs())
            }
        };
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (s, p) in [(f, self.force), (l, self.length), ("s", self.time)] {
            if p > 0 {
                num.push(power(s, p));
            } else if p < 0 {
                den.push(power(s, p));
            }
        }
        let num = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        match den.len() {
            0 => num,
            1 => format!("{num}/{}", den[0]),
            _ => format!("{num}/({})", den.join("*")),
        }
    }

    /// The symbol as a column-name suffix: `n_s_m`, `lbf_ft_s`, `1_s`, `ft_s2`.
    pub fn suffix(self, system: UnitSystem) -> String {
        let mut out = String::new();
        for c in self.symbol(system).to_lowercase().chars() {
            if c.is_ascii_alphanumeric() {
                out.push(c);
            } else if c != '^' && !out.ends_with('_') {
                out.push('_');
            }
        }
        out.trim_matches('_').to_string()
    }
}

/// What a derivative is divided by in the second convention of Durham §8.6.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Divisor {
    /// The mass m (forces X, Y, Z, T).
    Mass,
    /// I_xx (rolling moment L).
    Ixx,
    /// I_yy (pitching moment M).
    Iyy,
    /// I_zz (yawing moment N).
    Izz,
}

impl Divisor {
    /// `m`, `I_xx`, `I_yy`, `I_zz`.
    pub fn symbol(self) -> &'static str {
        match self {
            Divisor::Mass => "m",
            Divisor::Ixx => "I_xx",
            Divisor::Iyy => "I_yy",
            Divisor::Izz => "I_zz",
        }
    }
}

/// One dimensional derivative, SI, stability axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivativeEntry {
    /// `longitudinal` or `lateral`.
    pub model: &'static str,
    /// Durham's symbol, e.g. `Z_ẇ`, `L_δℓ`.
    pub name: &'static str,
    /// Stable snake_case key, e.g. `z_w_dot`, `l_dl`.
    pub key: &'static str,
    /// The variable it is taken with respect to (the control's name for control derivatives).
    pub with_respect_to: String,
    /// The value in SI (per rad for angles and angular rates).
    pub value_si: f64,
    /// Its unit.
    pub unit: DerivativeUnit,
    /// What the second convention divides it by.
    pub divisor: Divisor,
    /// The value divided by the divisor, SI.
    pub divided_si: f64,
    /// How it follows from the non-dimensional derivatives.
    pub formula: &'static str,
}

/// Durham's non-dimensional mass and inertias (app. B.2, B.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassParameters {
    /// m̂ = 2m/(ρSc̄).
    pub m_hat: f64,
    /// Î_yy = I_yy/(ρS(c̄/2)³).
    pub iyy_hat: f64,
    /// Î_xx = I_xx/(ρS(b/2)³).
    pub ixx_hat: f64,
    /// Î_zz = I_zz/(ρS(b/2)³).
    pub izz_hat: f64,
    /// Î_xz = I_xz/(ρS(b/2)³).
    pub ixz_hat: f64,
}

/// m̂ and Î of a derivative aircraft (stability-axis inertias).
pub fn mass_parameters(ac: &DerivativeAircraft) -> MassParameters {
    let rho = ac.reference.density_kg_m3;
    let s = ac.geometry.wing_area_m2;
    let c = ac.geometry.chord_m;
    let lat = rho * s * (ac.geometry.span_m / 2.0).powi(3);
    let mp = &ac.mass;
    MassParameters {
        m_hat: 2.0 * mp.mass_kg / (rho * s * c),
        iyy_hat: mp.iyy_kg_m2 / (rho * s * (c / 2.0).powi(3)),
        ixx_hat: mp.ixx_kg_m2 / lat,
        izz_hat: mp.izz_kg_m2 / lat,
        ixz_hat: mp.ixz_kg_m2 / lat,
    }
}

/// (model, name, key, with respect to, value, unit, divisor, formula) before division.
type Row = (
    &'static str,
    &'static str,
    &'static str,
    String,
    f64,
    DerivativeUnit,
    Divisor,
    &'static str,
);

#[rustfmt::skip]
fn longitudinal_rows(ac: &DerivativeAircraft, d: &DimensionalDerivatives) -> Vec<Row> {
    use Divisor::{Iyy, Mass};
    let v = ac.reference.airspeed_m_s;
    let dm = ac.control(ControlRole::Pitch).name;
    let lg = "longitudinal";
    let w = |s: &str| s.to_string();
    let mut rows: Vec<Row> = vec![
        (lg, "X_u", "x_u", w("u"), d.x_u, unit(1, -1, 1), Mass, "(qS/V)(-2 C_D - M C_D_M)"),
        (lg, "T_u", "t_u", w("u"), d.t_u, unit(1, -1, 1), Mass, "(qS/V)(2 C_T + C_T_V)"),
        (lg, "X_w", "x_w", w("w"), d.x_w, unit(1, -1, 1), Mass, "(qS/V)(C_L - C_D_alpha)"),
        (lg, "X_α", "x_alpha", w("alpha"), v * d.x_w, unit(1, 0, 0), Mass, "V X_w"),
        (lg, "X_ẇ", "x_w_dot", w("w_dot"), d.x_w_dot, unit(1, -1, 2), Mass, "-(qSc/2V^2) C_D_alpha_dot"),
        (lg, "X_q", "x_q", w("q"), d.x_q, unit(1, 0, 1), Mass, "-(qSc/2V) C_D_q"),
        (lg, "X_δm", "x_dm", dm.clone(), d.x_dm, unit(1, 0, 0), Mass, "-qS C_D_dm"),
        (lg, "Z_u", "z_u", w("u"), d.z_u, unit(1, -1, 1), Mass, "(qS/V)(-2 C_L - M C_L_M)"),
        (lg, "Z_w", "z_w", w("w"), d.z_w, unit(1, -1, 1), Mass, "-(qS/V)(C_D + C_L_alpha)"),
        (lg, "Z_α", "z_alpha", w("alpha"), v * d.z_w, unit(1, 0, 0), Mass, "V Z_w"),
        (lg, "Z_ẇ", "z_w_dot", w("w_dot"), d.z_w_dot, unit(1, -1, 2), Mass, "-(qSc/2V^2) C_L_alpha_dot"),
        (lg, "Z_α̇", "z_alpha_dot", w("alpha_dot"), v * d.z_w_dot, unit(1, 0, 1), Mass, "V Z_w_dot"),
        (lg, "Z_q", "z_q", w("q"), d.z_q, unit(1, 0, 1), Mass, "-(qSc/2V) C_L_q"),
        (lg, "Z_δm", "z_dm", dm.clone(), d.z_dm, unit(1, 0, 0), Mass, "-qS C_L_dm"),
        (lg, "M_u", "m_u", w("u"), d.m_u, unit(1, 0, 1), Iyy, "(qSc/V) M C_m_M"),
        (lg, "M_w", "m_w", w("w"), d.m_w, unit(1, 0, 1), Iyy, "(qSc/V) C_m_alpha"),
        (lg, "M_α", "m_alpha", w("alpha"), v * d.m_w, unit(1, 1, 0), Iyy, "V M_w"),
        (lg, "M_ẇ", "m_w_dot", w("w_dot"), d.m_w_dot, unit(1, 0, 2), Iyy, "(qSc^2/2V^2) C_m_alpha_dot"),
        (lg, "M_α̇", "m_alpha_dot", w("alpha_dot"), v * d.m_w_dot, unit(1, 1, 1), Iyy, "V M_w_dot"),
        (lg, "M_q", "m_q", w("q"), d.m_q, unit(1, 1, 1), Iyy, "(qSc^2/2V) C_m_q"),
        (lg, "M_δm", "m_dm", dm, d.m_dm, unit(1, 1, 0), Iyy, "qSc C_m_dm"),
    ];
    if ac.derivatives.ct_dt.is_some() {
        let dt = ac.control(ControlRole::Thrust).name;
        rows.push((lg, "T_δT", "t_dt", dt, d.t_dt, unit(1, 0, 0), Mass, "qS C_T_dT"));
    }
    rows
}

#[rustfmt::skip]
fn lateral_rows(ac: &DerivativeAircraft, d: &DimensionalDerivatives) -> Vec<Row> {
    use Divisor::{Ixx, Izz, Mass};
    let v = ac.reference.airspeed_m_s;
    let dl = ac.control(ControlRole::Roll).name;
    let dn = ac.control(ControlRole::Yaw).name;
    let ld = "lateral";
    let w = |s: &str| s.to_string();
    vec![
        (ld, "Y_v", "y_v", w("v"), d.y_v, unit(1, -1, 1), Mass, "(qS/V) C_Y_beta"),
        (ld, "Y_β", "y_beta", w("beta"), v * d.y_v, unit(1, 0, 0), Mass, "V Y_v"),
        (ld, "Y_p", "y_p", w("p"), d.y_p, unit(1, 0, 1), Mass, "(qSb/2V) C_Y_p"),
        (ld, "Y_r", "y_r", w("r"), d.y_r, unit(1, 0, 1), Mass, "(qSb/2V) C_Y_r"),
        (ld, "Y_δℓ", "y_dl", dl.clone(), d.y_dl, unit(1, 0, 0), Mass, "qS C_Y_dl"),
        (ld, "Y_δn", "y_dn", dn.clone(), d.y_dn, unit(1, 0, 0), Mass, "qS C_Y_dn"),
        (ld, "L_v", "l_v", w("v"), d.l_v, unit(1, 0, 1), Ixx, "(qSb/V) C_l_beta"),
        (ld, "L_β", "l_beta", w("beta"), v * d.l_v, unit(1, 1, 0), Ixx, "V L_v"),
        (ld, "L_p", "l_p", w("p"), d.l_p, unit(1, 1, 1), Ixx, "(qSb^2/2V) C_l_p"),
        (ld, "L_r", "l_r", w("r"), d.l_r, unit(1, 1, 1), Ixx, "(qSb^2/2V) C_l_r"),
        (ld, "L_δℓ", "l_dl", dl.clone(), d.l_dl, unit(1, 1, 0), Ixx, "qSb C_l_dl"),
        (ld, "L_δn", "l_dn", dn.clone(), d.l_dn, unit(1, 1, 0), Ixx, "qSb C_l_dn"),
        (ld, "N_v", "n_v", w("v"), d.n_v, unit(1, 0, 1), Izz, "(qSb/V) C_n_beta"),
        (ld, "N_β", "n_beta", w("beta"), v * d.n_v, unit(1, 1, 0), Izz, "V N_v"),
        (ld, "N_p", "n_p", w("p"), d.n_p, unit(1, 1, 1), Izz, "(qSb^2/2V) C_n_p"),
        (ld, "N_r", "n_r", w("r"), d.n_r, unit(1, 1, 1), Izz, "(qSb^2/2V) C_n_r"),
        (ld, "N_δℓ", "n_dl", dl, d.n_dl, unit(1, 1, 0), Izz, "qSb C_n_dl"),
        (ld, "N_δn", "n_dn", dn, d.n_dn, unit(1, 1, 0), Izz, "qSb C_n_dn"),
    ]
}

/// Every dimensional derivative of Durham eqs. 8.6, 8.9 and app. B (stability axes, SI),
/// longitudinal then lateral-directional, each also divided by m, I_xx, I_yy or I_zz.
///
/// ```
/// use phugoid::aircraft::{self, Model};
///
/// let a4 = aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
/// let Model::Derivatives(ac) = &a4.model else { panic!("a derivative model") };
/// let table = phugoid::linear::derivative_table(ac);
/// let m_q = table.iter().find(|d| d.key == "m_q").unwrap();
/// // Durham §10.1.4: M_q/I_yy = -1.12 1/s in the A-4's literal short-period approximation.
/// assert!((m_q.divided_si + 1.12).abs() < 5e-3);
/// ```
pub fn derivative_table(ac: &DerivativeAircraft) -> Vec<DerivativeEntry> {
    let d = dimensional_derivatives(ac);
    let mp = &ac.mass;
    let mut rows = longitudinal_rows(ac, &d);
    rows.extend(lateral_rows(ac, &d));
    rows.into_iter()
        .map(
            |(model, name, key, with_respect_to, value_si, unit, divisor, formula)| {
                let by = match divisor {
                    Divisor::Mass => mp.mass_kg,
                    Divisor::Ixx => mp.ixx_kg_m2,
                    Divisor::Iyy => mp.iyy_kg_m2,
                    Divisor::Izz => mp.izz_kg_m2,
                };
                DerivativeEntry {
                    model,
                    name,
                    key,
                    with_respect_to,
                    value_si,
                    unit,
                    divisor,
                    divided_si: value_si / by,
                    formula,
                }
            },
        )
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_symbols_and_suffixes() {
        let si = UnitSystem::Si;
        let imp = UnitSystem::Imperial;
        assert_eq!(unit(1, -1, 1).symbol(si), "N*s/m");
        assert_eq!(unit(1, -1, 1).symbol(imp), "lbf*s/ft");
        assert_eq!(unit(1, -1, 1).divided_by(Divisor::Mass).symbol(si), "1/s");
        assert_eq!(
            unit(1, 0, 0).divided_by(Divisor::Mass).symbol(imp),
            "ft/s^2"
        );
        assert_eq!(unit(1, 0, 1).divided_by(Divisor::Iyy).symbol(si), "1/(m*s)");
        assert_eq!(unit(1, 1, 1).divided_by(Divisor::Iyy).suffix(si), "1_s");
        assert_eq!(unit(1, -1, 2).symbol(imp), "lbf*s^2/ft");
        assert_eq!(unit(1, -1, 2).suffix(imp), "lbf_s2_ft");
        assert_eq!(unit(1, 1, 0).suffix(si), "n_m");
    }

    #[test]
    fn imperial_factor_of_a_force_per_speed() {
        // 1 lbf·s/ft = 4.448 N / 0.3048 m/s = 14.594 N·s/m (= 1 slug/s).
        let f = unit(1, -1, 1).from_si(UnitSystem::Imperial);
        assert!((1.0 / f - crate::units::SLUG).abs() < 1e-12);
    }
}
