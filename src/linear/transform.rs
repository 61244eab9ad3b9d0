//! State transformations of linear models: stability ↔ body axes (Durham §3.3, eq. 3.10),
//! velocity components ↔ aerodynamic angles (Durham app. A), dimensional ↔ non-dimensional
//! (Durham §8.7, app. B), and output units.

use nalgebra::DMatrix;

use super::LinearModels;
use crate::state_space::{Signal, SignalKind, StateSpace};
use crate::units::{FOOT, UnitSystem};

crate::choice::choice! {
    /// Which state variables a model uses.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum StateSet {
        /// (u, w, q, θ) and (v, p, r, φ): the form in which Durham derives eqs. 8.11–8.12.
        Velocity = "velocity",
        /// (u, α, q, θ) and (β, p, r, φ): Durham app. A's transformed states, used in ch. 10.
        AlphaBeta = "alpha-beta",
    }
}

fn block_diag_transform(n: usize, blocks: &[(usize, usize, [[f64; 2]; 2])]) -> DMatrix<f64> {
    let mut t = DMatrix::identity(n, n);
    for &(i, j, m) in blocks {
        t[(i, i)] = m[0][0];
        t[(i, j)] = m[0][1];
        t[(j, i)] = m[1][0];
        t[(j, j)] = m[1][1];
    }
    t
}

/// Express stability-axis models (velocity state set) in body axes, the body x-axis lying
/// `alpha_body` (rad) above the stability x-axis, at reference flight-path angle `gamma`.
///
/// u_b = u_s cos α − w_s sin α, w_b = u_s sin α + w_s cos α; p_b, r_b likewise; q, θ, v
/// unchanged; and the bank-angle perturbation, linearized from the 3-2-1 Euler angles at
/// θ_b = γ + α, is φ_b = φ_s cos γ / cos θ_b (so that φ̇_b = p_b + r_b tan θ_b, eq. 8.12d in
/// body axes). A_b = T A_s T⁻¹, B_b = T B_s (Durham eq. 3.10).
pub fn to_body_axes(models: &LinearModels, alpha_body: f64, gamma: f64) -> LinearModels {
    let (s, c) = alpha_body.sin_cos();
    let rot = [[c, -s], [s, c]];
    let rot_inv = [[c, s], [-s, c]];
    let long_t = block_diag_transform(4, &[(0, 1, rot)]);
    let long_t_inv = block_diag_transform(4, &[(0, 1, rot_inv)]);
    let bank = gamma.cos() / (gamma + alpha_body).cos();
    let mut lat_t = block_diag_transform(4, &[(1, 2, rot)]);
    lat_t[(3, 3)] = bank;
    let mut lat_t_inv = block_diag_transform(4, &[(1, 2, rot_inv)]);
    lat_t_inv[(3, 3)] = 1.0 / bank;
    LinearModels {
        longitudinal: models.longitudinal.transformed(
            &long_t,
            &long_t_inv,
            models.longitudinal.states.clone(),
        ),
        lateral: models
            .lateral
            .transformed(&lat_t, &lat_t_inv, models.lateral.states.clone()),
    }
}

/// Replace w by α and v by β (Durham app. A): with reference body-axis velocity
/// (u₀, 0, w₀) = V(cos α₀, 0, sin α₀), Δα = (u₀Δw − w₀Δu)/V² and Δβ = Δv/V. In stability
/// axes (α₀ = 0) this is Durham's α = w/V, β = v/V.
pub fn to_alpha_beta_states(models: &LinearModels, airspeed: f64, alpha_ref: f64) -> LinearModels {
    let (u0, w0) = (airspeed * alpha_ref.cos(), airspeed * alpha_ref.sin());
    let v2 = airspeed * airspeed;
    let long_t = block_diag_transform(4, &[(0, 1, [[1.0, 0.0], [-w0 / v2, u0 / v2]])]);
    let long_t_inv = block_diag_transform(4, &[(0, 1, [[1.0, 0.0], [w0 / u0, v2 / u0]])]);
    let mut lat_t = DMatrix::identity(4, 4);
    lat_t[(0, 0)] = 1.0 / airspeed;
    let mut lat_t_inv = DMatrix::identity(4, 4);
    lat_t_inv[(0, 0)] = airspeed;
    let mut long_states = models.longitudinal.states.clone();
    long_states[1] = Signal::new("alpha", "rad");
    let mut lat_states = models.lateral.states.clone();
    lat_states[0] = Signal::new("beta", "rad");
    LinearModels {
        longitudinal: models
            .longitudinal
            .transformed(&long_t, &long_t_inv, long_states),
        lateral: models.lateral.transformed(&lat_t, &lat_t_inv, lat_states),
    }
}

/// Express a body-axis model in the (u, α)/(β, p, r, φ) states — a nonlinear model trimmed
/// in straight, wings-level flight without sideslip and linearized — in stability axes at the
/// reference angle of attack `alpha0` and flight-path angle `gamma0` (rad), `airspeed` in the
/// unit of its `u` state. The inverse of [`to_body_axes`] followed by
/// [`to_alpha_beta_states`]: u_s = ΔV = (Δu + V sin α₀ Δα)/cos α₀ (from Δu_b = cos α₀ Δu_s −
/// sin α₀ Δw_s with Δw_s = V Δα); α, q, θ and β unchanged; p_s = p cos α₀ + r sin α₀,
/// r_s = −p sin α₀ + r cos α₀ (Durham eq. 3.10); φ_s = φ_b cos θ₀/cos γ₀ with θ₀ = α₀ + γ₀.
/// A full model's (u, w) and heading turn too (below). States of other kinds (engine,
/// actuators, position) are unchanged; A_s = T A T⁻¹, B_s = T B.
pub fn body_to_stability_axes(
    ss: &StateSpace,
    airspeed: f64,
    alpha0: f64,
    gamma0: f64,
) -> StateSpace {
    let n = ss.n_states();
    let (s, c) = alpha0.sin_cos();
    let mut t = DMatrix::identity(n, n);
    let mut t_inv = DMatrix::identity(n, n);
    let idx = |k| ss.state_index(k);
    let iu = idx(SignalKind::Speed);
    if let (Some(iu), Some(ia)) = (iu, idx(SignalKind::AngleOfAttack)) {
        t[(iu, iu)] = 1.0 / c;
        t[(iu, ia)] = airspeed * s / c;
        t_inv[(iu, iu)] = c;
        t_inv[(iu, ia)] = -airspeed * s;
    } else if let (Some(iu), Some(iw)) = (iu, idx(SignalKind::NormalVelocity)) {
        // A full model's (u, w): u_s = u cos α₀ + w sin α₀, w_s = −u sin α₀ + w cos α₀.
        for (m, sign) in [(&mut t, 1.0), (&mut t_inv, -1.0)] {
            m[(iu, iu)] = c;
            m[(iu, iw)] = sign * s;
            m[(iw, iu)] = -sign * s;
            m[(iw, iw)] = c;
        }
    }
    if let (Some(ip), Some(ir)) = (idx(SignalKind::RollRate), idx(SignalKind::YawRate)) {
        for (m, sign) in [(&mut t, 1.0), (&mut t_inv, -1.0)] {
            m[(ip, ip)] = c;
            m[(ip, ir)] = sign * s;
            m[(ir, ip)] = -sign * s;
            m[(ir, ir)] = c;
        }
    }
    if let Some(iphi) = idx(SignalKind::Bank) {
        let bank = (alpha0 + gamma0).cos() / gamma0.cos();
        t[(iphi, iphi)] = bank;
        t_inv[(iphi, iphi)] = 1.0 / bank;
        // A full model's heading: ψ_s = ψ − φ sin α₀/cos γ₀ (the same small rotation
        // written as 3-2-1 angles of either frame).
        if let Some(ipsi) = idx(SignalKind::Heading) {
            t[(ipsi, iphi)] = -s / gamma0.cos();
            t_inv[(ipsi, iphi)] = s / (gamma0.cos() * bank);
        }
    }
    ss.transformed(&t, &t_inv, ss.states.clone())
}

/// Non-dimensionalize dimensional stability-axis models in the (u, α, q, θ)/(β, p, r, φ)
/// states: x̂ = S x with V̂ = u/V, q̂ = qc̄/2V, p̂ = pb/2V, r̂ = rb/2V, and time
/// t̂ = t/(c̄/2V), so Â = (c̄/2V) S A S⁻¹ and B̂ = (c̄/2V) S B (Durham §8.7.1, app. B).
pub fn nondimensionalize(
    models: &LinearModels,
    airspeed: f64,
    chord: f64,
    span: f64,
) -> LinearModels {
    let tau = chord / (2.0 * airspeed);
    let scale = |ss: &StateSpace, diag: [f64; 4], names: [(&str, &str); 4]| {
        let t = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&diag));
        let t_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            4,
            diag.iter().map(|x| 1.0 / x),
        ));
        let mut out = ss.transformed(
            &t,
            &t_inv,
            names.iter().map(|(n, u)| Signal::new(n, u)).collect(),
        );
        out.a *= tau;
        out.b *= tau;
        out.time_unit = "t_hat".to_string();
        out
    };
    let half_b = span / (2.0 * airspeed);
    LinearModels {
        longitudinal: scale(
            &models.longitudinal,
            [1.0 / airspeed, 1.0, tau, 1.0],
            [
                ("Vhat", "1"),
                ("alpha", "rad"),
                ("qhat", "1"),
                ("theta", "rad"),
            ],
        ),
        lateral: scale(
            &models.lateral,
            [1.0, half_b, half_b, 1.0],
            [
                ("beta", "rad"),
                ("phat", "1"),
                ("rhat", "1"),
                ("phi", "rad"),
            ],
        ),
    }
}

/// Express a model's length-bearing states in the given unit system, by their unit labels
/// (`m/s` ↔ `ft/s`, `m` ↔ `ft`); other states are unchanged.
pub fn convert_units(ss: &StateSpace, units: UnitSystem) -> StateSpace {
    let n = ss.n_states();
    let mut t = DMatrix::identity(n, n);
    let mut t_inv = DMatrix::identity(n, n);
    let mut states = ss.states.clone();
    for (i, s) in states.iter_mut().enumerate() {
        let (factor, unit) = match (units, s.unit.as_str()) {
            (UnitSystem::Imperial, "m/s") => (1.0 / FOOT, "ft/s"),
            (UnitSystem::Imperial, "m") => (1.0 / FOOT, "ft"),
            (UnitSystem::Si, "ft/s") => (FOOT, "m/s"),
            (UnitSystem::Si, "ft") => (FOOT, "m"),
            _ => continue,
        };
        t[(i, i)] = factor;
        t_inv[(i, i)] = 1.0 / factor;
        s.unit = unit.to_string();
    }
    ss.transformed(&t, &t_inv, states)
}

/// Remove the states that nothing depends on (zero column of A), repeatedly: position
/// north/east, then heading, in a flat-Earth model. They are pure integrators — repeated
/// zero roots that make the modal matrix defective — and carry no dynamics of their own.
/// Returns the reduced model and the names of the removed states.
pub fn without_ignorable_states(ss: &StateSpace) -> (StateSpace, Vec<String>) {
    let mut keep: Vec<usize> = (0..ss.n_states()).collect();
    loop {
        let ignorable = keep
            .iter()
            .position(|&j| keep.iter().all(|&i| ss.a[(i, j)] == 0.0));
        match ignorable {
            Some(k) if keep.len() > 1 => {
                keep.remove(k);
            }
            _ => break,
        }
    }
    let removed = (0..ss.n_states())
        .filter(|i| !keep.contains(i))
        .map(|i| ss.states[i].name.clone())
        .collect();
    let reduced = StateSpace {
        name: ss.name.clone(),
        states: keep.iter().map(|&i| ss.states[i].clone()).collect(),
        inputs: ss.inputs.clone(),
        a: DMatrix::from_fn(keep.len(), keep.len(), |i, j| ss.a[(keep[i], keep[j])]),
        b: DMatrix::from_fn(keep.len(), ss.b.ncols(), |i, j| ss.b[(keep[i], j)]),
        time_unit: ss.time_unit.clone(),
        // The model's outputs that do not read a removed state, restricted to those kept.
        outputs: ss
            .outputs
            .iter()
            .filter(|o| (0..ss.n_states()).all(|i| keep.contains(&i) || o.c[i] == 0.0))
            .map(|o| crate::state_space::OutputRow {
                signal: o.signal.clone(),
                c: keep.iter().map(|&i| o.c[i]).collect(),
                d: o.d.clone(),
            })
            .collect(),
    };
    (reduced, removed)
}
