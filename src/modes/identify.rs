//! Naming a mode from the states that carry it (the participation, a column of the
//! normalized sensitivity matrix): thresholds and rules (module docs of [`crate::modes`]).

use super::*;
use crate::state_space::SignalKind;
/// Groups of states used in identification.
#[derive(Debug, Clone, Copy, Default)]
struct Shares {
    /// α, w, q.
    short_period: f64,
    /// u/V, θ, γ.
    phugoid: f64,
    /// h.
    height: f64,
    /// β, v, r.
    dutch_roll: f64,
    /// r alone (also counted in `dutch_roll`).
    yaw: f64,
    /// p.
    roll: f64,
    /// φ.
    bank: f64,
    /// Engine states.
    engine: f64,
    /// The control-law element state carrying the most, and its share.
    element: Option<(usize, f64)>,
}

fn shares(participation: &[f64], states: &[Signal]) -> Shares {
    let mut s = Shares::default();
    for (k, (p, st)) in participation.iter().zip(states).enumerate() {
        match st.kind {
            SignalKind::AngleOfAttack | SignalKind::NormalVelocity | SignalKind::PitchRate => {
                s.short_period += p
            }
            SignalKind::Speed | SignalKind::PitchAttitude | SignalKind::FlightPathAngle => {
                s.phugoid += p
            }
            SignalKind::Altitude => s.height += p,
            SignalKind::Sideslip | SignalKind::SideVelocity => s.dutch_roll += p,
            SignalKind::YawRate => {
                s.dutch_roll += p;
                s.yaw += p;
            }
            SignalKind::RollRate => s.roll += p,
            SignalKind::Bank => s.bank += p,
            SignalKind::EngineState => s.engine += p,
            SignalKind::ControlElement if s.element.is_none_or(|(_, q)| *p > q) => {
                s.element = Some((k, *p));
            }
            _ => {}
        }
    }
    s
}

/// Share of a mode that a group must carry to name an oscillation or a multi-state root.
pub const GROUP_SHARE: f64 = 0.6;
/// Share the longitudinal states must carry together for a coupled short-period–phugoid
/// oscillation (each group then carries between 40% and 60%).
pub const COUPLED_SHARE: f64 = 0.9;
/// Share a single state must exceed to name a real root after it (roll, spiral, height).
pub const SINGLE_SHARE: f64 = 0.5;

/// Identify a mode from its participation vector (see the module docs). Groups are disjoint
/// and the thresholds exceed one half, so at most one rule can fire:
///
/// - zero root: `integrator` of the state carrying more than half of it;
/// - oscillation: short period if α, w, q carry ≥ 60%; phugoid if u, θ, γ, h do; Dutch roll
///   if β, v, r do; coupled roll–spiral if p and φ do; coupled short period–phugoid if the
///   longitudinal states carry ≥ 90% and each of the two groups carries ≥ 40%;
/// - real root: roll if p carries > 50%, spiral if φ does, height mode if h does; a real
///   short-period root if α, w, q carry ≥ 60%, a real phugoid root if u, θ, γ do;
/// - failing those, a lateral fallback for high α in body axes, where body p and r share
///   the stability-axis motions: an oscillation whose lateral states carry ≥ 90%, with β, v,
///   r ≥ 40% and more than p and φ, is the Dutch roll; a real root whose lateral states
///   carry ≥ 90% is the roll if p outweighs r, else the spiral;
/// - failing all, a root carried > 50% by one state of a control-law element (an actuator,
///   filter or integrator added by closing a loop) is named after that element.
///
/// Returns the kind and, for an integrator or an element, the index of its state.
pub fn identify(
    oscillatory: bool,
    zero_root: bool,
    participation: &[f64],
    states: &[Signal],
) -> (ModeKind, Option<usize>) {
    if participation.is_empty() {
        return (ModeKind::Unidentified, None);
    }
    if zero_root {
        let (k, p) =
            participation.iter().enumerate().fold(
                (0, 0.0),
                |best, (k, &p)| if p > best.1 { (k, p) } else { best },
            );
        return if p > SINGLE_SHARE {
            (ModeKind::Integrator, Some(k))
        } else {
            (ModeKind::Unidentified, None)
        };
    }
    let s = shares(participation, states);
    let kind = if oscillatory {
        if s.short_period >= GROUP_SHARE {
            ModeKind::ShortPeriod
        } else if s.phugoid + s.height >= GROUP_SHARE {
            ModeKind::Phugoid
        } else if s.dutch_roll >= GROUP_SHARE {
            ModeKind::DutchRoll
        } else if s.roll + s.bank >= GROUP_SHARE {
            ModeKind::RollSpiral
        } else if s.short_period + s.phugoid + s.height >= COUPLED_SHARE
            && s.short_period >= 1.0 - GROUP_SHARE
            && s.phugoid + s.height >= 1.0 - GROUP_SHARE
        {
            ModeKind::CoupledLongitudinal
        } else if s.dutch_roll + s.roll + s.bank >= COUPLED_SHARE
            && s.dutch_roll >= 1.0 - GROUP_SHARE
            && s.dutch_roll > s.roll + s.bank
        {
            // High α in body axes: the Dutch roll shows in p as much as in r.
            ModeKind::DutchRoll
        } else {
            ModeKind::Unidentified
        }
    } else if s.roll > SINGLE_SHARE {
        ModeKind::Roll
    } else if s.bank > SINGLE_SHARE {
        ModeKind::Spiral
    } else if s.height > SINGLE_SHARE {
        ModeKind::Height
    } else if s.engine > SINGLE_SHARE {
        ModeKind::EngineLag
    } else if s.short_period >= GROUP_SHARE {
        ModeKind::ShortPeriodReal
    } else if s.phugoid >= GROUP_SHARE {
        ModeKind::PhugoidReal
    } else if s.dutch_roll + s.roll + s.bank >= COUPLED_SHARE {
        // A lateral real root shared between p, r and φ (high α in body axes, where body
        // p and r both carry the stability-axis roll): roll if p outweighs r, else spiral.
        if s.roll > s.yaw {
            ModeKind::Roll
        } else {
            ModeKind::Spiral
        }
    } else {
        ModeKind::Unidentified
    };
    // A root that no airframe rule names and that one element state of a closed loop
    // carries by more than half is that element's (an actuator lag, a filter, a PI root).
    if kind == ModeKind::Unidentified
        && let Some((k, p)) = s.element
        && p > SINGLE_SHARE
    {
        return (ModeKind::ControlElement, Some(k));
    }
    (kind, None)
}

/// `alpha 49.5%, q 49.6%`: the states carrying at least 5% of a mode, largest first.
pub fn participation_text(mode: &Mode, states: &[Signal]) -> String {
    let mut idx: Vec<usize> = (0..mode.participation.len()).collect();
    idx.sort_by(|&a, &b| mode.participation[b].total_cmp(&mode.participation[a]));
    let parts: Vec<String> = idx
        .iter()
        .filter(|&&k| mode.participation[k] >= 0.05)
        .map(|&k| format!("{} {:.1}%", states[k].name, 100.0 * mode.participation[k]))
        .collect();
    if parts.is_empty() {
        "no participation data".to_string()
    } else {
        parts.join(", ")
    }
}
