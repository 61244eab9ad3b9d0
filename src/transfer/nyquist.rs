//! Nyquist stability of the loop L(s) = k g(s) under negative feedback, printed beside its
//! margins so that a negative phase margin on a stable loop (or a positive one on an
//! unstable loop) cannot be misread:
//!
//! * Z — closed-loop poles in the right half-plane: eigenvalues of A − k b (1 + k d)⁻¹ c;
//! * P — open-loop poles in the right half-plane (poles of g);
//! * N — clockwise encirclements of −1 by L(s) along the Nyquist D-contour (up the jω axis,
//!   indented to the right around poles on it, and back around a large semicircle), counted
//!   from the frequency response alone by following arg(1 + L) with adaptive refinement.
//!
//! The Nyquist criterion Z = N + P ties the three; [`LoopStability::agrees`] says whether
//! the two independent computations (eigenvalues, frequency response) satisfy it.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::{Output, TransferError, TransferFunction};
use crate::state_space::StateSpace;

/// Closed-loop stability of L = k g by eigenvalues and by the Nyquist criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopStability {
    /// P: open-loop poles with Re > 0.
    pub open_loop_unstable: usize,
    /// Z: closed-loop poles with Re > 0 (eigenvalues).
    pub closed_loop_unstable: usize,
    /// Closed-loop poles on the jω axis (|Re| within 1e-9 of |λ|): a marginal loop.
    pub closed_loop_marginal: usize,
    /// N: clockwise encirclements of −1 by L(jω); `None` when the contour passes through a
    /// closed-loop pole (a marginal loop) or the count is not an integer to 0.1.
    pub encirclements: Option<i64>,
    /// Z = 0 and no marginal pole.
    pub stable: bool,
    /// N = Z − P.
    pub agrees: bool,
}

fn on_axis(z: Complex<f64>) -> bool {
    z.re.abs() <= 1e-9 * z.norm().max(1.0)
}

/// The closed-loop poles of u = r − k y around input `input` and output `out` of `ss`:
/// eigenvalues of A − k b (1 + k d)⁻¹ c.
pub fn closed_loop_poles(
    ss: &StateSpace,
    input: usize,
    out: &Output,
    k: f64,
) -> Result<Vec<Complex<f64>>, TransferError> {
    let n = ss.n_states();
    let d = out.d.get(input).copied().unwrap_or(0.0);
    let den = 1.0 + k * d;
    if !den.is_finite() || den.abs() < 1e-12 {
        return Err(TransferError::Invalid(format!(
            "the loop {}/{} with gain {k} is algebraic: 1 + k d = {den:.3e}",
            out.signal.name, ss.inputs[input].name
        )));
    }
    let a = DMatrix::from_fn(n, n, |i, j| {
        ss.a[(i, j)] - k * ss.b[(i, input)] * out.c[j] / den
    });
    crate::eigen::eigenvalues(&a).map_err(|e| TransferError::Invalid(e.to_string()))
}

/// Stability of L = k `f` from its closed-loop poles `closed` and its frequency response.
pub fn loop_stability(f: &TransferFunction, k: f64, closed: &[Complex<f64>]) -> LoopStability {
    let open_loop_unstable = f
        .poles
        .iter()
        .filter(|p| p.re > 0.0 && !on_axis(p.complex()))
        .count();
    let closed_loop_marginal = closed.iter().filter(|z| on_axis(**z)).count();
    let closed_loop_unstable = closed
        .iter()
        .filter(|z| z.re > 0.0 && !on_axis(**z))
        .count();
    let encirclements = if closed_loop_marginal == 0 {
        encirclements(f, k, closed)
    } else {
        None
    };
    LoopStability {
        open_loop_unstable,
        closed_loop_unstable,
        closed_loop_marginal,
        encirclements,
        stable: closed_loop_unstable == 0 && closed_loop_marginal == 0,
        agrees: encirclements
            .is_some_and(|n| n == closed_loop_unstable as i64 - open_loop_unstable as i64),
    }
}

/// arg(1 + L(s)), L = k K Π(s − z)/Π(s − p), in logarithms so that no product overflows.
fn arg_one_plus_l(f: &TransferFunction, k: f64, s: Complex<f64>) -> f64 {
    let kg = k * f.gain;
    let mut ln_mag = kg.abs().ln();
    let mut ang = if kg < 0.0 { std::f64::consts::PI } else { 0.0 };
    for z in &f.zeros {
        let w = s - z.complex();
        ln_mag += w.norm().ln();
        ang += w.arg();
    }
    for p in &f.poles {
        let w = s - p.complex();
        ln_mag -= w.norm().ln();
        ang -= w.arg();
    }
    if ln_mag > 40.0 {
        return ang;
    }
    (Complex::from_polar(ln_mag.exp(), ang) + 1.0).arg()
}

fn wrap_pi(x: f64) -> f64 {
    let t = std::f64::consts::TAU;
    x - t * ((x + std::f64::consts::PI) / t).floor()
}

/// Σ of wrapped arg steps of `v(t)` over t ∈ [a, b] sampled at `ts`, each step halved
/// until it is below 0.5 rad (to 40 levels).
fn sweep(v: &dyn Fn(f64) -> f64, ts: &[f64]) -> f64 {
    fn step(v: &dyn Fn(f64) -> f64, t0: f64, t1: f64, a0: f64, a1: f64, depth: u32) -> f64 {
        let d = wrap_pi(a1 - a0);
        if d.abs() <= 0.5 || depth == 0 {
            return d;
        }
        let tm = 0.5 * (t0 + t1);
        let am = v(tm);
        step(v, t0, tm, a0, am, depth - 1) + step(v, tm, t1, am, a1, depth - 1)
    }
    let mut total = 0.0;
    let mut prev = v(ts[0]);
    for w in ts.windows(2) {
        let next = v(w[1]);
        total += step(v, w[0], w[1], prev, next, 40);
        prev = next;
    }
    total
}

/// N, the clockwise encirclements of −1 by L = k `f` along the D-contour (module docs), or
/// `None` if the swept angle is not a whole number of turns to 0.1.
pub fn encirclements(f: &TransferFunction, k: f64, closed: &[Complex<f64>]) -> Option<i64> {
    let roots: Vec<Complex<f64>> = f
        .poles
        .iter()
        .chain(&f.zeros)
        .map(|r| r.complex())
        .chain(closed.iter().copied())
        .collect();
    let scale = roots
        .iter()
        .map(|r| r.norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    let big = 1e4 * scale;
    // Poles on the axis, each with an indentation radius well inside its nearest neighbour.
    let mut axis: Vec<(f64, f64)> = Vec::new();
    for p in f.poles.iter().map(|p| p.complex()).filter(|p| on_axis(*p)) {
        if axis.iter().any(|(w, _)| (w - p.im).abs() <= 1e-12 * scale) {
            continue;
        }
        let near = roots
            .iter()
            .map(|r| (r - Complex::new(0.0, p.im)).norm())
            .filter(|d| *d > 1e-12 * scale)
            .fold(scale, f64::min);
        axis.push((p.im, 1e-3 * near));
    }
    axis.sort_by(|a, b| a.0.total_cmp(&b.0));
    let at = |s: Complex<f64>| arg_one_plus_l(f, k, s);
    // Frequencies sampled on the axis: log-spaced magnitudes, and a cluster around the
    // imaginary part of every root (scaled by its real part) so that no resonance loop is
    // stepped over.
    let mut marks: Vec<f64> = vec![0.0];
    let per_decade = 40.0;
    let (lo, hi) = ((1e-8 * scale).log10(), big.log10());
    let count = ((hi - lo) * per_decade).ceil() as usize;
    for i in 0..=count {
        let w = 10f64.powf(lo + (hi - lo) * i as f64 / count as f64);
        marks.extend([w, -w]);
    }
    for r in &roots {
        let width = r.re.abs().max(1e-9 * scale);
        for c in [
            -8.0, -4.0, -2.0, -1.0, -0.5, -0.25, 0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0,
        ] {
            marks.push(r.im + c * width);
        }
    }
    marks.retain(|w| w.abs() < big);
    marks.sort_by(f64::total_cmp);
    // Walk up the axis from −jR to +jR, replacing each indentation interval by a
    // semicircle to the right.
    let mut total = 0.0;
    let mut start = -big;
    let axis_part = |a: f64, b: f64| {
        let mut ts = vec![a];
        ts.extend(marks.iter().copied().filter(|w| *w > a && *w < b));
        ts.push(b);
        sweep(&|w| at(Complex::new(0.0, w)), &ts)
    };
    for &(w0, eps) in &axis {
        total += axis_part(start, w0 - eps);
        let ts: Vec<f64> = (0..=32)
            .map(|i| -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 32.0)
            .collect();
        total += sweep(
            &|th| at(Complex::new(0.0, w0) + Complex::from_polar(eps, th)),
            &ts,
        );
        start = w0 + eps;
    }
    total += axis_part(start, big);
    // The large semicircle, clockwise from +jR through R to −jR.
    let ts: Vec<f64> = (0..=64)
        .map(|i| std::f64::consts::FRAC_PI_2 - std::f64::consts::PI * i as f64 / 64.0)
        .collect();
    total += sweep(&|th| at(Complex::from_polar(big, th)), &ts);
    let turns = -total / std::f64::consts::TAU;
    let n = turns.round();
    ((turns - n).abs() < 0.1).then_some(n as i64)
}
