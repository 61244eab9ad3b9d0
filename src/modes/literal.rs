//! Literal (closed-form) mode approximations: Durham §10.1.4 (eqs. 10.1–10.2) and §10.2.4
//! (eqs. 10.4–10.6).

use nalgebra::DMatrix;

use super::approximation::relative_error;

use super::*;
use crate::eigen;
/// Quantities for the literal longitudinal approximations (Durham §10.1.4), in one
/// consistent unit system, dimensional derivatives as in Durham eq. 8.11 (per unit u, w, q).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LongitudinalLiteral {
    /// Reference airspeed V_Ref.
    pub airspeed: f64,
    /// Mass m.
    pub mass: f64,
    /// Pitch moment of inertia I_yy.
    pub i_yy: f64,
    /// Gravitational acceleration g.
    pub g: f64,
    /// Reference lift L_Ref.
    pub lift: f64,
    /// Reference drag D_Ref.
    pub drag: f64,
    /// X_u.
    pub x_u: f64,
    /// T_u (thrust change with speed; 0 for Durham's jet).
    pub t_u: f64,
    /// Z_u.
    pub z_u: f64,
    /// Z_w.
    pub z_w: f64,
    /// Z_q.
    pub z_q: f64,
    /// M_w.
    pub m_w: f64,
    /// M_q.
    pub m_q: f64,
}

/// Quantities for the literal lateral-directional approximations (Durham §10.2.4, I_xz = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LateralLiteral {
    /// Reference airspeed V_Ref.
    pub airspeed: f64,
    /// Mass m.
    pub mass: f64,
    /// Roll moment of inertia I_xx.
    pub i_xx: f64,
    /// Yaw moment of inertia I_zz.
    pub i_zz: f64,
    /// Gravitational acceleration g.
    pub g: f64,
    /// Y_v.
    pub y_v: f64,
    /// Y_p.
    pub y_p: f64,
    /// Y_r.
    pub y_r: f64,
    /// L_v.
    pub l_v: f64,
    /// L_p.
    pub l_p: f64,
    /// L_r.
    pub l_r: f64,
    /// N_v.
    pub n_v: f64,
    /// N_p.
    pub n_p: f64,
    /// N_r.
    pub n_r: f64,
}

/// A literal (closed-form) approximation of a mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LiteralApproximation {
    /// Durham's equation number, e.g. `10.1`, `10.2e-f`.
    pub equation: &'static str,
    /// The mode it approximates.
    pub kind: ModeKind,
    /// State names of the matrix, if a matrix approximation.
    pub states: Vec<&'static str>,
    /// The 2 × 2 (or 1 × 1) matrix, row-major; empty for formula-only approximations.
    pub matrix: Vec<Vec<f64>>,
    /// The approximate root with Im ≥ 0.
    pub root: Root,
}

fn root_of(m: &[Vec<f64>]) -> Root {
    let dm = DMatrix::from_fn(m.len(), m.len(), |i, j| m[i][j]);
    match eigen::eigenvalues(&dm) {
        Ok(v) => v
            .into_iter()
            .map(|r| if r.im < 0.0 { r.conj() } else { r })
            .max_by(|a, b| a.im.total_cmp(&b.im))
            .map_or(Root { re: 0.0, im: 0.0 }, Root::from),
        Err(_) => Root { re: 0.0, im: 0.0 },
    }
}

/// Literal longitudinal approximations: short period eq. 10.1b (Z_ẇ = M_ẇ = 0), phugoid eqs.
/// 10.2b, 10.2c and 10.2d, and the root from ω_n ≈ √2 L/(mV), ζ ≈ 1/(√2 L/D) (10.2e–f).
/// Returns `None` when a denominator is zero or a result is not finite.
pub fn literal_longitudinal(d: &LongitudinalLiteral) -> Option<Vec<LiteralApproximation>> {
    let (m, v) = (d.mass, d.airspeed);
    let denominators = [m, v, d.i_yy, d.lift, d.m_q * d.z_w - m * d.m_w * v];
    if denominators.iter().any(|x| *x == 0.0 || !x.is_finite()) {
        return None;
    }
    let sp = vec![
        vec![d.z_w / m, (d.z_q + m * v) / (m * v)],
        vec![d.m_w * v / d.i_yy, d.m_q / d.i_yy],
    ];
    let xu = (d.x_u + d.t_u) / m;
    let ph_b = vec![
        vec![xu, -d.g],
        vec![d.m_w * d.z_u / (d.m_q * d.z_w - m * d.m_w * v), 0.0],
    ];
    let ph_c = vec![vec![xu, -d.g], vec![-d.z_u / (m * v), 0.0]];
    let ph_d = vec![
        vec![-2.0 * d.drag / (m * v), -d.g],
        vec![2.0 * d.lift / (m * v * v), 0.0],
    ];
    let wn = std::f64::consts::SQRT_2 * d.lift / (m * v);
    let zeta = d.drag / (std::f64::consts::SQRT_2 * d.lift);
    let ef = Root {
        re: -zeta * wn,
        im: wn * (1.0 - zeta * zeta).max(0.0).sqrt(),
    };
    let out = vec![
        LiteralApproximation {
            equation: "10.1",
            kind: ModeKind::ShortPeriod,
            states: vec!["alpha", "q"],
            root: root_of(&sp),
            matrix: sp,
        },
        LiteralApproximation {
            equation: "10.2b",
            kind: ModeKind::Phugoid,
            states: vec!["u", "theta"],
            root: root_of(&ph_b),
            matrix: ph_b,
        },
        LiteralApproximation {
            equation: "10.2c",
            kind: ModeKind::Phugoid,
            states: vec!["u", "theta"],
            root: root_of(&ph_c),
            matrix: ph_c,
        },
        LiteralApproximation {
            equation: "10.2d",
            kind: ModeKind::Phugoid,
            states: vec!["u", "theta"],
            root: root_of(&ph_d),
            matrix: ph_d,
        },
        LiteralApproximation {
            equation: "10.2e-f",
            kind: ModeKind::Phugoid,
            states: Vec::new(),
            matrix: Vec::new(),
            root: ef,
        },
    ];
    all_finite(out)
}

fn all_finite(v: Vec<LiteralApproximation>) -> Option<Vec<LiteralApproximation>> {
    let ok = v.iter().all(|a| {
        a.root.re.is_finite()
            && a.root.im.is_finite()
            && a.matrix.iter().flatten().all(|x| x.is_finite())
    });
    ok.then_some(v)
}

/// Literal lateral-directional approximations with I_xz = 0: roll eq. 10.4 (λ = L_p/I_xx),
/// Dutch roll eq. 10.5b (Y_p = Y_r = 0) and its simplification (|L_p N_r| ≫ |L_r N_p|,
/// |L_p N_v| ≫ |L_v N_p|), spiral eq. 10.6b and its simplification g(L_v N_r − L_r N_v) /
/// (V L_p N_v). Returns `None` when a denominator is zero or a result is not finite.
pub fn literal_lateral(d: &LateralLiteral) -> Option<Vec<LiteralApproximation>> {
    let (m, v, g) = (d.mass, d.airspeed, d.g);
    let spiral_den =
        (d.y_v / m) * (d.l_p * d.n_r - d.l_r * d.n_p) - v * (d.l_v * d.n_p - d.l_p * d.n_v);
    let denominators = [m, d.i_xx, d.i_zz, d.l_p, spiral_den, v * d.l_p * d.n_v];
    if denominators.iter().any(|x| *x == 0.0 || !x.is_finite()) {
        return None;
    }
    let dr = vec![
        vec![d.y_v / m, -1.0],
        vec![
            v * (d.l_p * d.n_v - d.l_v * d.n_p) / (d.i_zz * d.l_p),
            (d.l_p * d.n_r - d.l_r * d.n_p) / (d.i_zz * d.l_p),
        ],
    ];
    let dr_simple = vec![
        vec![d.y_v / m, -1.0],
        vec![v * d.n_v / d.i_zz, d.n_r / d.i_zz],
    ];
    let spiral_num = g * (d.l_v * d.n_r - d.l_r * d.n_v);
    let out = vec![
        LiteralApproximation {
            equation: "10.4",
            kind: ModeKind::Roll,
            states: vec!["p"],
            matrix: vec![vec![d.l_p / d.i_xx]],
            root: Root {
                re: d.l_p / d.i_xx,
                im: 0.0,
            },
        },
        LiteralApproximation {
            equation: "10.5b",
            kind: ModeKind::DutchRoll,
            states: vec!["beta", "r"],
            root: root_of(&dr),
            matrix: dr,
        },
        LiteralApproximation {
            equation: "10.5 simplified",
            kind: ModeKind::DutchRoll,
            states: vec!["beta", "r"],
            root: root_of(&dr_simple),
            matrix: dr_simple,
        },
        LiteralApproximation {
            equation: "10.6b",
            kind: ModeKind::Spiral,
            states: vec!["phi"],
            matrix: vec![vec![spiral_num / spiral_den]],
            root: Root {
                re: spiral_num / spiral_den,
                im: 0.0,
            },
        },
        LiteralApproximation {
            equation: "10.6 simplified",
            kind: ModeKind::Spiral,
            states: vec!["phi"],
            matrix: vec![vec![spiral_num / (v * d.l_p * d.n_v)]],
            root: Root {
                re: spiral_num / (v * d.l_p * d.n_v),
                im: 0.0,
            },
        },
    ];
    all_finite(out)
}

/// The inputs of the literal approximations for an aircraft defined by derivatives, in SI
/// units (the roots are in 1/s whatever the output units): dimensional derivatives from
/// [`crate::linear::dimensional_derivatives`], L = q̄ S C_L and D = q̄ S C_D at the reference
/// condition, g = `reference.gravity` (default 9.80665 m/s²).
pub fn literal_inputs(
    ac: &crate::aircraft::DerivativeAircraft,
) -> (LongitudinalLiteral, LateralLiteral) {
    let d = crate::linear::dimensional_derivatives(ac);
    let r = &ac.reference;
    let m = &ac.mass;
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let g = ac.gravity_m_s2;
    (
        LongitudinalLiteral {
            airspeed: r.airspeed_m_s,
            mass: m.mass_kg,
            i_yy: m.iyy_kg_m2,
            g,
            lift: qs * r.cl,
            drag: qs * r.cd,
            x_u: d.x_u,
            t_u: d.t_u,
            z_u: d.z_u,
            z_w: d.z_w,
            z_q: d.z_q,
            m_w: d.m_w,
            m_q: d.m_q,
        },
        LateralLiteral {
            airspeed: r.airspeed_m_s,
            mass: m.mass_kg,
            i_xx: m.ixx_kg_m2,
            i_zz: m.izz_kg_m2,
            g,
            y_v: d.y_v,
            y_p: d.y_p,
            y_r: d.y_r,
            l_v: d.l_v,
            l_p: d.l_p,
            l_r: d.l_r,
            n_v: d.n_v,
            n_p: d.n_p,
            n_r: d.n_r,
        },
    )
}

/// Literal approximations set beside the exact mode of the same kind (first such mode).
pub fn match_literal(
    analysis: &ModalAnalysis,
    literal: &[LiteralApproximation],
) -> Vec<Approximation> {
    literal
        .iter()
        .map(|l| {
            let exact = analysis.modes.iter().find(|m| m.kind == l.kind);
            Approximation {
                mode: exact.map_or(0, |m| m.number),
                kind: l.kind,
                method: format!("eq. {}", l.equation),
                states: l.states.iter().map(|s| s.to_string()).collect(),
                matrix: l.matrix.clone(),
                root: l.root,
                exact: exact.map(|m| m.eigenvalue),
                error: exact.and_then(|m| relative_error(l.root.complex(), m.eigenvalue.complex())),
                matrix_si: true,
            }
        })
        .collect()
}
