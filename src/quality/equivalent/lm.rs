//! A bounded Levenberg–Marquardt least-squares minimizer of ½‖r(p)‖² (Marquardt 1963, with
//! the diagonal scaling of Moré 1978), for the few parameters of an equivalent system:
//! Jacobian given by the caller or by central differences, steps projected onto the bounds, parameters held at a
//! bound when the gradient pushes them out of it. Deterministic, with an iteration cap, and
//! it says why it stopped.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Why the minimizer stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// The sum of squares is zero to rounding (an exact fit).
    ZeroResidual,
    /// The last accepted step reduced the sum of squares by less than 1e-14 of it.
    CostTolerance,
    /// The last accepted step moved every parameter by less than 1e-12 of its size.
    StepTolerance,
    /// The projected gradient vanished (to 1e-12 of the sum of squares).
    Gradient,
    /// No step reduced the sum of squares, even with the largest damping: a minimum to the
    /// precision of the differences.
    NoDecrease,
    /// The iteration cap was reached first: not converged.
    IterationLimit,
}

impl Stop {
    /// Whether the stop is a convergence (everything but the iteration cap).
    pub fn converged(self) -> bool {
        self != Stop::IterationLimit
    }

    /// Stable machine name (as in the JSON output).
    pub fn name(self) -> &'static str {
        match self {
            Stop::ZeroResidual => "zero_residual",
            Stop::CostTolerance => "cost_tolerance",
            Stop::StepTolerance => "step_tolerance",
            Stop::Gradient => "gradient",
            Stop::NoDecrease => "no_decrease",
            Stop::IterationLimit => "iteration_limit",
        }
    }
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Best parameters found.
    pub p: Vec<f64>,
    /// ‖r(p)‖² there.
    pub sum_sq: f64,
    /// Why it stopped.
    pub stop: Stop,
    /// Iterations (Jacobian evaluations).
    pub iterations: usize,
}

/// A Jacobian ∂r/∂p (rows residuals, columns parameters) written into the matrix.
pub type Jacobian<'a> = &'a dyn Fn(&[f64], &mut DMatrix<f64>);

/// Minimize ‖r(p)‖² from `p0` within `lower ≤ p ≤ upper`; `typical` sets the size of the
/// difference steps of parameters near zero (and of the step and gradient tests); without
/// `jacobian`, central differences.
pub fn minimize<F>(
    residual: F,
    jacobian: Option<Jacobian>,
    p0: &[f64],
    lower: &[f64],
    upper: &[f64],
    typical: &[f64],
    max_iterations: usize,
) -> Outcome
where
    F: Fn(&[f64], &mut Vec<f64>),
{
    let n = p0.len();
    let clamp = |p: &mut [f64]| {
        for j in 0..n {
            p[j] = p[j].clamp(lower[j], upper[j]);
        }
    };
    let mut p = p0.to_vec();
    clamp(&mut p);
    let mut r = Vec::new();
    residual(&p, &mut r);
    let ss = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>();
    let mut s = ss(&r);
    let m = r.len();
    let mut lambda = 1e-3;
    let (mut rp, mut rm, mut trial_r) = (Vec::new(), Vec::new(), Vec::new());
    let mut jac = DMatrix::<f64>::zeros(m, n);
    for it in 0..max_iterations {
        if s <= 1e-28 {
            return Outcome {
                p,
                sum_sq: s,
                stop: Stop::ZeroResidual,
                iterations: it,
            };
        }
        match jacobian {
            Some(f) => f(&p, &mut jac),
            None => {
                // Central differences.
                for j in 0..n {
                    let h = 1e-6 * p[j].abs().max(typical[j]);
                    let mut q = p.clone();
                    q[j] = p[j] + h;
                    residual(&q, &mut rp);
                    q[j] = p[j] - h;
                    residual(&q, &mut rm);
                    for i in 0..m {
                        jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
                    }
                }
            }
        }
        let rv = DVector::from_column_slice(&r);
        let g = jac.tr_mul(&rv);
        let a = jac.tr_mul(&jac);
        // Active bounds: at a bound with the descent direction −g pointing outside.
        let free: Vec<usize> = (0..n)
            .filter(|&j| !((p[j] <= lower[j] && g[j] > 0.0) || (p[j] >= upper[j] && g[j] < 0.0)))
            .collect();
        let gmax = free
            .iter()
            .map(|&j| (g[j] * p[j].abs().max(typical[j])).abs())
            .fold(0.0, f64::max);
        if free.is_empty() || gmax <= 1e-12 * s {
            return Outcome {
                p,
                sum_sq: s,
                stop: Stop::Gradient,
                iterations: it,
            };
        }
        let k = free.len();
        let dmax = free.iter().map(|&j| a[(j, j)]).fold(0.0, f64::max);
        loop {
            let mut mat = DMatrix::<f64>::zeros(k, k);
            let mut rhs = DVector::<f64>::zeros(k);
            for (u, &ju) in free.iter().enumerate() {
                rhs[u] = -g[ju];
                for (v, &jv) in free.iter().enumerate() {
                    mat[(u, v)] = a[(ju, jv)];
                }
                mat[(u, u)] += lambda * a[(ju, ju)].max(1e-12 * dmax).max(f64::MIN_POSITIVE);
            }
            let step = mat.lu().solve(&rhs);
            let mut trial = p.clone();
            if let Some(step) = &step {
                for (u, &j) in free.iter().enumerate() {
                    trial[j] += step[u];
                }
            }
            clamp(&mut trial);
            residual(&trial, &mut trial_r);
            let s_new = ss(&trial_r);
            if step.is_some() && s_new.is_finite() && s_new < s {
                let moved =
                    (0..n).all(|j| (trial[j] - p[j]).abs() <= 1e-12 * p[j].abs().max(typical[j]));
                let decrease = s - s_new;
                p = trial;
                std::mem::swap(&mut r, &mut trial_r);
                s = s_new;
                lambda = (lambda / 3.0).max(1e-15);
                if decrease <= 1e-14 * s {
                    return Outcome {
                        p,
                        sum_sq: s,
                        stop: Stop::CostTolerance,
                        iterations: it + 1,
                    };
                }
                if moved {
                    return Outcome {
                        p,
                        sum_sq: s,
                        stop: Stop::StepTolerance,
                        iterations: it + 1,
                    };
                }
                break;
            }
            lambda *= 4.0;
            if lambda > 1e16 {
                return Outcome {
                    p,
                    sum_sq: s,
                    stop: Stop::NoDecrease,
                    iterations: it + 1,
                };
            }
        }
    }
    Outcome {
        p,
        sum_sq: s,
        stop: Stop::IterationLimit,
        iterations: max_iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock as residuals (10(y − x²), 1 − x): minimum (1, 1).
    fn rosenbrock(p: &[f64], r: &mut Vec<f64>) {
        r.clear();
        r.push(10.0 * (p[1] - p[0] * p[0]));
        r.push(1.0 - p[0]);
    }

    #[test]
    fn it_finds_the_rosenbrock_minimum() {
        let f = rosenbrock;
        let o = minimize(
            f,
            None,
            &[-1.2, 1.0],
            &[-5.0, -5.0],
            &[5.0, 5.0],
            &[1.0, 1.0],
            200,
        );
        assert!(o.stop.converged(), "{:?}", o.stop);
        assert!(
            (o.p[0] - 1.0).abs() < 1e-8 && (o.p[1] - 1.0).abs() < 1e-8,
            "{:?}",
            o.p
        );
    }

    /// A bound that cuts off the minimum: x ≥ 2 on (x − 1)²: the answer is the bound.
    #[test]
    fn it_stops_on_an_active_bound() {
        let f = |p: &[f64], r: &mut Vec<f64>| {
            r.clear();
            r.push(p[0] - 1.0);
        };
        let o = minimize(f, None, &[3.0], &[2.0], &[5.0], &[1.0], 50);
        assert_eq!(o.p[0], 2.0);
        assert!(o.stop.converged());
    }

    #[test]
    fn the_iteration_cap_is_reported() {
        let f = rosenbrock;
        let o = minimize(
            f,
            None,
            &[-1.2, 1.0],
            &[-5.0, -5.0],
            &[5.0, 5.0],
            &[1.0, 1.0],
            1,
        );
        assert_eq!(o.stop, Stop::IterationLimit);
        assert!(!o.stop.converged());
    }
}
