//! Linearization of Durham's derivative model about steady, straight, symmetric flight in
//! stability axes: dimensional derivatives (app. B), the dimensional equations (8.11, 8.12)
//! in their general form (γ_Ref, ε_T, I_xz, the α̇ added-mass terms), and the
//! non-dimensional equations (8.13, 8.14).

use nalgebra::DMatrix;
use serde::Serialize;

use crate::aircraft::DerivativeAircraft;
use crate::effector::ControlRole;
use crate::state_space::{Signal, StateSpace};

/// Why a derivative model could not be linearized.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearizeError {
    /// Durham's decoupled equations need a plane of symmetry.
    #[error(
        "I_xy = {ixy} and I_yz = {iyz} kg·m²: the decoupled longitudinal/lateral-directional \
         equations (Durham §8.7) assume a plane of symmetry (I_xy = I_yz = 0)"
    )]
    Asymmetric {
        /// Product of inertia I_xy (kg·m²).
        ixy: f64,
        /// Product of inertia I_yz (kg·m²).
        iyz: f64,
    },
    /// The added-mass term made the α equation singular.
    #[error("m − Z_ẇ = {value} kg is not positive: C_L_alpha_dot is non-physical for this mass")]
    SingularAddedMass {
        /// m − Z_ẇ = m + ρSc̄ C_L_α̇/4 (kg), i.e. (2m̂ + C_L_α̇) ρSc̄/4.
        value: f64,
    },
}

impl crate::error::Classify for LinearizeError {
    /// Both are properties of the file's data: input errors.
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::Input
    }
}

/// Dimensional stability and control derivatives in Etkin's convention X_y = ∂X/∂y|Ref
/// (Durham §8.6.2), SI units, stability axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DimensionalDerivatives {
    /// Dynamic pressure q̄ (Pa).
    pub qbar: f64,
    /// Weight coefficient C_W = W/(q̄S).
    pub cw: f64,
    /// Reference thrust coefficient C_T = (C_D + C_W sin γ)/cos ε_T (steady drag balance).
    pub ct: f64,
    /// C_T_V actually used (from the thrust law).
    pub ct_v: f64,
    /// C_T_δT actually used, if there is a throttle.
    pub ct_dt: Option<f64>,
    /// X_u = (q̄S/V)(−2C_D − M C_D_M), N·s/m (thrust excluded: see `t_u`).
    pub x_u: f64,
    /// X_w = (q̄S/V)(C_L − C_D_α), N·s/m.
    pub x_w: f64,
    /// X_ẇ = −(q̄Sc̄/2V²) C_D_α̇, N·s²/m.
    pub x_w_dot: f64,
    /// X_q = −(q̄Sc̄/2V) C_D_q, N·s/rad.
    pub x_q: f64,
    /// X_δm = −q̄S C_D_δm, N/rad.
    pub x_dm: f64,
    /// T_u = (q̄S/V)(2C_T + C_T_V), N·s/m (Durham app. B.3).
    pub t_u: f64,
    /// T_δT = q̄S C_T_δT, N per unit throttle (0 without a throttle).
    pub t_dt: f64,
    /// Z_u = −(q̄S/V)(2C_L + M C_L_M), N·s/m.
    pub z_u: f64,
    /// Z_w = −(q̄S/V)(C_D + C_L_α), N·s/m.
    pub z_w: f64,
    /// Z_ẇ = −(q̄Sc̄/2V²) C_L_α̇, N·s²/m (Durham app. B.3).
    pub z_w_dot: f64,
    /// Z_q = −(q̄Sc̄/2V) C_L_q, N·s/rad.
    pub z_q: f64,
    /// Z_δm = −q̄S C_L_δm, N/rad.
    pub z_dm: f64,
    /// M_u = (q̄Sc̄/V) M C_m_M, N·s.
    pub m_u: f64,
    /// M_w = (q̄Sc̄/V) C_m_α, N·s.
    pub m_w: f64,
    /// M_ẇ = (q̄Sc̄²/2V²) C_m_α̇, N·s².
    pub m_w_dot: f64,
    /// M_q = (q̄Sc̄²/2V) C_m_q, N·m·s/rad.
    pub m_q: f64,
    /// M_δm = q̄Sc̄ C_m_δm, N·m/rad.
    pub m_dm: f64,
    /// Y_v = (q̄S/V) C_Y_β, N·s/m.
    pub y_v: f64,
    /// Y_p = (q̄Sb/2V) C_Y_p, N·s/rad.
    pub y_p: f64,
    /// Y_r = (q̄Sb/2V) C_Y_r, N·s/rad.
    pub y_r: f64,
    /// Y_δℓ = q̄S C_Y_δℓ, N/rad.
    pub y_dl: f64,
    /// Y_δn = q̄S C_Y_δn, N/rad.
    pub y_dn: f64,
    /// L_v = (q̄Sb/V) C_ℓ_β, N·s (Durham eq. 8.6).
    pub l_v: f64,
    /// L_p = (q̄Sb²/2V) C_ℓ_p, N·m·s/rad.
    pub l_p: f64,
    /// L_r = (q̄Sb²/2V) C_ℓ_r, N·m·s/rad.
    pub l_r: f64,
    /// L_δℓ = q̄Sb C_ℓ_δℓ, N·m/rad.
    pub l_dl: f64,
    /// L_δn = q̄Sb C_ℓ_δn, N·m/rad.
    pub l_dn: f64,
    /// N_v = (q̄Sb/V) C_n_β, N·s.
    pub n_v: f64,
    /// N_p = (q̄Sb²/2V) C_n_p, N·m·s/rad.
    pub n_p: f64,
    /// N_r = (q̄Sb²/2V) C_n_r, N·m·s/rad.
    pub n_r: f64,
    /// N_δℓ = q̄Sb C_n_δℓ, N·m/rad.
    pub n_dl: f64,
    /// N_δn = q̄Sb C_n_δn, N·m/rad.
    pub n_dn: f64,
}

/// Dimensional derivatives from the non-dimensional ones (Durham app. B, §8.5, eq. 8.8 table).
pub fn dimensional_derivatives(ac: &DerivativeAircraft) -> DimensionalDerivatives {
    let d = &ac.derivatives;
    let r = &ac.reference;
    let s = ac.geometry.wing_area_m2;
    let b = ac.geometry.span_m;
    let c = ac.geometry.chord_m;
    let v = r.airspeed_m_s;
    let mach = r.mach;
    let qbar = r.dynamic_pressure_pa();
    let qs = qbar * s;
    let cw = ac.mass.mass_kg * ac.gravity_m_s2 / qs;
    let (ct, ct_v) = ac.thrust_coefficients();
    let ct_dt = d.ct_dt.map(|t| t.ct_dt(qs));
    DimensionalDerivatives {
        qbar,
        cw,
        ct,
        ct_v,
        ct_dt,
        // X = q̄S C_X with C_X = −C_D at α_Ref = 0 (stability axes).
        x_u: qs / v * (-2.0 * r.cd - mach * d.cd_mach),
        x_w: qs / v * (r.cl - d.cd_alpha),
        x_w_dot: -qs * c / (2.0 * v * v) * d.cd_alpha_dot,
        x_q: -qs * c / (2.0 * v) * d.cd_q,
        x_dm: -qs * d.cd_dm,
        // app. B.3: T_u = (q̄S/V)(2 C_T + C_T_V), T_δT = q̄S C_T_δT.
        t_u: qs / v * (2.0 * ct + ct_v),
        t_dt: qs * ct_dt.unwrap_or(0.0),
        z_u: -qs / v * (2.0 * r.cl + mach * d.cl_mach),
        z_w: -qs / v * (r.cd + d.cl_alpha),
        z_w_dot: -qs * c / (2.0 * v * v) * d.cl_alpha_dot,
        z_q: -qs * c / (2.0 * v) * d.cl_q,
        z_dm: -qs * d.cl_dm,
        m_u: qs * c * mach * d.cm_mach / v,
        m_w: qs * c * d.cm_alpha / v,
        m_w_dot: qs * c * c * d.cm_alpha_dot / (2.0 * v * v),
        m_q: qs * c * c * d.cm_q / (2.0 * v),
        m_dm: qs * c * d.cm_dm,
        // app. B.2 table.
        y_v: qs / v * d.cy_beta,
        y_p: qs * b / (2.0 * v) * d.cy_p,
        y_r: qs * b / (2.0 * v) * d.cy_r,
        y_dl: qs * d.cy_dl,
        y_dn: qs * d.cy_dn,
        l_v: qs * b / v * d.c_roll_beta,
        l_p: qs * b * b / (2.0 * v) * d.c_roll_p,
        l_r: qs * b * b / (2.0 * v) * d.c_roll_r,
        l_dl: qs * b * d.c_roll_dl,
        l_dn: qs * b * d.c_roll_dn,
        n_v: qs * b / v * d.cn_beta,
        n_p: qs * b * b / (2.0 * v) * d.cn_p,
        n_r: qs * b * b / (2.0 * v) * d.cn_r,
        n_dl: qs * b * d.cn_dl,
        n_dn: qs * b * d.cn_dn,
    }
}

/// The longitudinal and lateral-directional models of one aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModels {
    /// Longitudinal model: states (u, w, q, θ), or (V̂, α, q̂, θ) when non-dimensional;
    /// inputs δ_T (when there is a throttle) and δ_m.
    pub longitudinal: StateSpace,
    /// Lateral-directional model: states (v, p, r, φ), or (β, p̂, r̂, φ) when non-dimensional;
    /// inputs δ_ℓ and δ_n.
    pub lateral: StateSpace,
}

fn control_inputs(ac: &DerivativeAircraft, roles: &[ControlRole]) -> Vec<Signal> {
    roles
        .iter()
        .map(|&role| {
            let c = ac.control(role);
            let unit = if role == ControlRole::Thrust {
                "1"
            } else {
                "rad"
            };
            let mut s = Signal::new(&c.name, unit);
            s.kind = match role {
                ControlRole::Thrust => crate::state_space::SignalKind::ThrustControl,
                ControlRole::Pitch => crate::state_space::SignalKind::PitchControl,
                ControlRole::Roll => crate::state_space::SignalKind::RollControl,
                ControlRole::Yaw => crate::state_space::SignalKind::YawControl,
            };
            s
        })
        .collect()
}

/// The longitudinal inputs: δ_T (only when the file gives C_T_δT or a maximum thrust), δ_m.
fn longitudinal_roles(ac: &DerivativeAircraft) -> Vec<ControlRole> {
    if ac.derivatives.ct_dt.is_some() {
        vec![ControlRole::Thrust, ControlRole::Pitch]
    } else {
        vec![ControlRole::Pitch]
    }
}

/// Dimensional longitudinal (u, w, q, θ) and lateral-directional (v, p, r, φ) models,
/// SI units, stability axes: Durham eqs. 8.11a–d and 8.12a–d in their general form.
///
/// ```
/// use phugoid::aircraft::{self, Model};
///
/// let a4 = aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
/// let Model::Derivatives(ac) = &a4.model else { panic!("a derivative model") };
/// let models = phugoid::linear::linearize(ac).unwrap();
/// let (a, v) = (&models.longitudinal.a, ac.reference.airspeed_m_s);
/// // Durham §10.1.1 prints A_Long of the A-4 in (u, α, q, θ), imperial units; the entries that
/// // depend neither on the length unit nor on w = V α are the same here in SI (u, w, q, θ).
/// assert!((a[(0, 0)] + 1.52e-2).abs() <= 5e-5); // (X_u + T_u)/m, 1/s
/// assert!((a[(1, 1)] + 0.877).abs() <= 5e-4); // Z_w/(m − Z_ẇ), 1/s
/// assert!((a[(1, 2)] / v - 0.998).abs() <= 5e-4); // (Z_q + mV)/((m − Z_ẇ)V)
/// assert!((a[(2, 2)] + 1.46).abs() <= 5e-3); // [M_q + M_ẇ(Z_q + mV)/(m − Z_ẇ)]/I_yy, 1/s
/// assert_eq!(a[(0, 3)], -phugoid::units::G0); // −g cos γ_Ref, m/s²
/// ```
pub fn linearize(ac: &DerivativeAircraft) -> Result<LinearModels, LinearizeError> {
    let mp = &ac.mass;
    if mp.ixy_kg_m2 != 0.0 || mp.iyz_kg_m2 != 0.0 {
        return Err(LinearizeError::Asymmetric {
            ixy: mp.ixy_kg_m2,
            iyz: mp.iyz_kg_m2,
        });
    }
    let dd = dimensional_derivatives(ac);
    let m = mp.mass_kg;
    let v = ac.reference.airspeed_m_s;
    let g = ac.gravity_m_s2;
    let (sg, cg) = ac.reference.gamma_rad.sin_cos();
    let (se, ce) = ac.geometry.thrust_angle_rad.sin_cos();
    let mz = m - dd.z_w_dot;
    if mz <= 0.0 || !mz.is_finite() {
        return Err(LinearizeError::SingularAddedMass { value: mz });
    }
    let iyy = mp.iyy_kg_m2;

    // Eq. 8.11b: ẇ, divided by the added mass m − Z_ẇ.
    let row_w = [
        (dd.z_u + dd.t_u * se) / mz,
        dd.z_w / mz,
        (dd.z_q + m * v) / mz,
        -m * g * sg / mz,
    ];
    // Eq. 8.11a: u̇, with the drag's X_q q and X_ẇ ẇ (ẇ from 8.11b; both 0 in Durham).
    let row_u: Vec<f64> = [dd.x_u + dd.t_u * ce, dd.x_w, dd.x_q, -m * g * cg]
        .iter()
        .zip(&row_w)
        .map(|(x, wdot)| (x + dd.x_w_dot * wdot) / m)
        .collect();
    // Eq. 8.11c: q̇ = [M_u u + M_w w + M_q q + M_ẇ ẇ]/I_yy with ẇ from 8.11b.
    let row_q: Vec<f64> = [dd.m_u, dd.m_w, dd.m_q, 0.0]
        .iter()
        .zip(&row_w)
        .map(|(mx, wdot)| (mx + dd.m_w_dot * wdot) / iyy)
        .collect();
    let a_long = DMatrix::from_row_slice(
        4,
        4,
        &[
            row_u[0], row_u[1], row_u[2], row_u[3], //
            row_w[0], row_w[1], row_w[2], row_w[3], //
            row_q[0], row_q[1], row_q[2], row_q[3], //
            0.0, 0.0, 1.0, 0.0, // eq. 8.11d: θ̇ = q
        ],
    );
    let roles = longitudinal_roles(ac);
    let b_long = DMatrix::from_fn(4, roles.len(), |i, j| {
        let (x, z, mm) = match roles[j] {
            ControlRole::Thrust => (dd.t_dt * ce, dd.t_dt * se, 0.0),
            _ => (dd.x_dm, dd.z_dm, dd.m_dm),
        };
        match i {
            0 => (x + dd.x_w_dot * z / mz) / m,
            1 => z / mz,
            2 => (mm + dd.m_w_dot * z / mz) / iyy,
            _ => 0.0,
        }
    });
    let longitudinal = StateSpace {
        name: "longitudinal".to_string(),
        states: vec![
            Signal::new("u", "m/s"),
            Signal::new("w", "m/s"),
            Signal::new("q", "rad/s"),
            Signal::new("theta", "rad"),
        ],
        inputs: control_inputs(ac, &roles),
        a: a_long,
        b: b_long,
        time_unit: "s".to_string(),
        outputs: Vec::new(),
    };

    // Eqs. 8.12a–d.
    let (ixx, izz, ixz) = (mp.ixx_kg_m2, mp.izz_kg_m2, mp.ixz_kg_m2);
    let id = ixx * izz - ixz * ixz;
    let roll = |l: f64, n: f64| (izz * l + ixz * n) / id;
    let yaw = |l: f64, n: f64| (ixz * l + ixx * n) / id;
    let a_lat = DMatrix::from_row_slice(
        4,
        4,
        &[
            dd.y_v / m,
            dd.y_p / m,
            (dd.y_r - m * v) / m,
            g * cg,
            roll(dd.l_v, dd.n_v),
            roll(dd.l_p, dd.n_p),
            roll(dd.l_r, dd.n_r),
            0.0,
            yaw(dd.l_v, dd.n_v),
            yaw(dd.l_p, dd.n_p),
            yaw(dd.l_r, dd.n_r),
            0.0,
            0.0,
            1.0,
            sg / cg,
            0.0,
        ],
    );
    let b_lat = DMatrix::from_row_slice(
        4,
        2,
        &[
            dd.y_dl / m,
            dd.y_dn / m,
            roll(dd.l_dl, dd.n_dl),
            roll(dd.l_dn, dd.n_dn),
            yaw(dd.l_dl, dd.n_dl),
            yaw(dd.l_dn, dd.n_dn),
            0.0,
            0.0,
        ],
    );
    let lateral = StateSpace {
        name: "lateral".to_string(),
        states: vec![
            Signal::new("v", "m/s"),
            Signal::new("p", "rad/s"),
            Signal::new("r", "rad/s"),
            Signal::new("phi", "rad"),
        ],
        inputs: control_inputs(ac, &[ControlRole::Roll, ControlRole::Yaw]),
        a: a_lat,
        b: b_lat,
        time_unit: "s".to_string(),
        outputs: Vec::new(),
    };
    Ok(LinearModels {
        longitudinal,
        lateral,
    })
}

/// Durham's non-dimensional models, computed directly from the non-dimensional derivatives
/// by eqs. 8.13a–d (states V̂, α, q̂, θ) and 8.14a–d (β, p̂, r̂, φ), with non-dimensional
/// time t̂ = t/(c̄/2V_Ref) and D = d/dt̂. Uses m̂ = 2m/(ρSc̄), Î_yy = I_yy/(ρS(c̄/2)³),
/// Î_xx,zz,xz = I/(ρS(b/2)³), 𝒜 = b/c̄ (Durham app. B.2, B.4).
///
/// Two printing errors of eq. 8.13 are corrected here (see docs/validation.md): the
/// denominator of D(α) is 2m̂ + C_Lα̇ (as in eqs. 8.10 and B.4, not C_Lα), and the
/// throttle term of D(V̂) carries cos ε_T (as in eq. 8.11a and Durham's own `Lin` m-file).
pub fn nondimensional_models(ac: &DerivativeAircraft) -> Result<LinearModels, LinearizeError> {
    let mp = &ac.mass;
    if mp.ixy_kg_m2 != 0.0 || mp.iyz_kg_m2 != 0.0 {
        return Err(LinearizeError::Asymmetric {
            ixy: mp.ixy_kg_m2,
            iyz: mp.iyz_kg_m2,
        });
    }
    let d = &ac.derivatives;
    let r = &ac.reference;
    let dd = dimensional_derivatives(ac);
    let rho = r.density_kg_m3;
    let s = ac.geometry.wing_area_m2;
    let b = ac.geometry.span_m;
    let c = ac.geometry.chord_m;
    let aspect = b / c;
    let super::MassParameters {
        m_hat,
        iyy_hat,
        ixx_hat,
        izz_hat,
        ixz_hat,
    } = super::mass_parameters(ac);
    let id_hat = ixx_hat * izz_hat - ixz_hat * ixz_hat;
    let (sg, cg) = r.gamma_rad.sin_cos();
    let (se, ce) = ac.geometry.thrust_angle_rad.sin_cos();
    let cw = dd.cw;
    let ct_v = dd.ct_v;
    let ct_dt = dd.ct_dt.unwrap_or(0.0);
    let mach = r.mach;
    let den_alpha = 2.0 * m_hat + d.cl_alpha_dot;
    if den_alpha <= 0.0 || !den_alpha.is_finite() {
        return Err(LinearizeError::SingularAddedMass {
            value: den_alpha * rho * s * c / 4.0,
        });
    }

    // 8.13b: D(α).
    let row_alpha = [
        (-2.0 * cw * cg + ct_v * se - mach * d.cl_mach) / den_alpha,
        -(r.cd + d.cl_alpha) / den_alpha,
        (2.0 * m_hat - d.cl_q) / den_alpha,
        -cw * sg / den_alpha,
    ];
    // 8.13a: D(V̂), with the drag's −C_D_q q̂ − C_D_α̇ D(α) (both 0 in Durham).
    let row_v: Vec<f64> = [
        2.0 * cw * sg - mach * d.cd_mach + ct_v * ce,
        r.cl - d.cd_alpha,
        -d.cd_q,
        -cw * cg,
    ]
    .iter()
    .zip(&row_alpha)
    .map(|(x, dalpha)| (x - d.cd_alpha_dot * dalpha) / (2.0 * m_hat))
    .collect();
    // 8.13c: D(q̂) = [C_m terms + C_mα̇ D(α)]/Î_yy.
    let cm = [mach * d.cm_mach, d.cm_alpha, d.cm_q, 0.0];
    let row_q: Vec<f64> = cm
        .iter()
        .zip(&row_alpha)
        .map(|(cmx, dalpha)| (cmx + d.cm_alpha_dot * dalpha) / iyy_hat)
        .collect();
    let a_long = DMatrix::from_row_slice(
        4,
        4,
        &[
            row_v[0],
            row_v[1],
            row_v[2],
            row_v[3],
            row_alpha[0],
            row_alpha[1],
            row_alpha[2],
            row_alpha[3],
            row_q[0],
            row_q[1],
            row_q[2],
            row_q[3],
            0.0,
            0.0,
            1.0,
            0.0,
        ],
    );
    let roles = longitudinal_roles(ac);
    let b_long = DMatrix::from_fn(4, roles.len(), |i, j| {
        let (x, z, mm) = match roles[j] {
            ControlRole::Thrust => (ct_dt * ce, ct_dt * se, 0.0),
            _ => (-d.cd_dm, -d.cl_dm, d.cm_dm),
        };
        match i {
            0 => (x - d.cd_alpha_dot * z / den_alpha) / (2.0 * m_hat),
            1 => z / den_alpha,
            2 => (mm + d.cm_alpha_dot * z / den_alpha) / iyy_hat,
            _ => 0.0,
        }
    });
    let longitudinal = StateSpace {
        name: "longitudinal".to_string(),
        states: vec![
            Signal::new("Vhat", "1"),
            Signal::new("alpha", "rad"),
            Signal::new("qhat", "1"),
            Signal::new("theta", "rad"),
        ],
        inputs: control_inputs(ac, &roles),
        a: a_long,
        b: b_long,
        time_unit: "t_hat".to_string(),
        outputs: Vec::new(),
    };

    // 8.14a–d.
    let roll = |l: f64, n: f64| (izz_hat * l + ixz_hat * n) / (aspect * id_hat);
    let yaw = |l: f64, n: f64| (ixz_hat * l + ixx_hat * n) / (aspect * id_hat);
    let a_lat = DMatrix::from_row_slice(
        4,
        4,
        &[
            d.cy_beta / (2.0 * m_hat),
            d.cy_p / (2.0 * m_hat),
            (d.cy_r - 2.0 * m_hat / aspect) / (2.0 * m_hat),
            cw * cg / (2.0 * m_hat),
            roll(d.c_roll_beta, d.cn_beta),
            roll(d.c_roll_p, d.cn_p),
            roll(d.c_roll_r, d.cn_r),
            0.0,
            yaw(d.c_roll_beta, d.cn_beta),
            yaw(d.c_roll_p, d.cn_p),
            yaw(d.c_roll_r, d.cn_r),
            0.0,
            0.0,
            1.0 / aspect,
            sg / cg / aspect,
            0.0,
        ],
    );
    let b_lat = DMatrix::from_row_slice(
        4,
        2,
        &[
            d.cy_dl / (2.0 * m_hat),
            d.cy_dn / (2.0 * m_hat),
            roll(d.c_roll_dl, d.cn_dl),
            roll(d.c_roll_dn, d.cn_dn),
            yaw(d.c_roll_dl, d.cn_dl),
            yaw(d.c_roll_dn, d.cn_dn),
            0.0,
            0.0,
        ],
    );
    let lateral = StateSpace {
        name: "lateral".to_string(),
        states: vec![
            Signal::new("beta", "rad"),
            Signal::new("phat", "1"),
            Signal::new("rhat", "1"),
            Signal::new("phi", "rad"),
        ],
        inputs: control_inputs(ac, &[ControlRole::Roll, ControlRole::Yaw]),
        a: a_lat,
        b: b_lat,
        time_unit: "t_hat".to_string(),
        outputs: Vec::new(),
    };
    Ok(LinearModels {
        longitudinal,
        lateral,
    })
}
