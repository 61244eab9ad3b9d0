//! The linear elements of a control law: proper SISO filters F(s) = num(s)/den(s) —
//! washout, lag, lead–lag, integral, PI, second-order low-pass and notch, a general
//! transfer function, and a pure delay as a Padé approximant — with their state-space
//! realizations.

use nalgebra::DMatrix;

use super::ControlError;

/// Highest Padé order accepted for a delay: the coefficients span (2N)!/N! and the
/// approximant's poles crowd together beyond about 10.
pub const MAX_PADE_ORDER: usize = 10;

/// A state-space realization (A, b, c, d) of a SISO filter.
pub type Realization = (DMatrix<f64>, Vec<f64>, Vec<f64>, f64);

/// A proper SISO filter F(s) = num(s)/den(s), coefficients in descending powers.
#[derive(Debug, Clone, PartialEq)]
pub struct Filter {
    /// Short name, used in the names of the filter's states (`washout`, `lag`, …).
    pub name: String,
    /// Numerator, descending powers.
    pub num: Vec<f64>,
    /// Denominator, descending powers (leading coefficient non-zero).
    pub den: Vec<f64>,
}

impl Filter {
    /// Washout τs/(τs + 1): passes changes, removes steady values.
    pub fn washout(tau_s: f64) -> Filter {
        Filter {
            name: "washout".into(),
            num: vec![tau_s, 0.0],
            den: vec![tau_s, 1.0],
        }
    }

    /// First-order lag 1/(τs + 1) (a sensor or a smoothing filter).
    pub fn lag(tau_s: f64) -> Filter {
        Filter {
            name: "lag".into(),
            num: vec![1.0],
            den: vec![tau_s, 1.0],
        }
    }

    /// Lead–lag (τ₁s + 1)/(τ₂s + 1).
    pub fn lead_lag(lead_s: f64, lag_s: f64) -> Filter {
        Filter {
            name: "lead_lag".into(),
            num: vec![lead_s, 1.0],
            den: vec![lag_s, 1.0],
        }
    }

    /// Integrator 1/s.
    pub fn integral() -> Filter {
        Filter {
            name: "integral".into(),
            num: vec![1.0],
            den: vec![1.0, 0.0],
        }
    }

    /// Proportional–integral 1 + 1/(T_i s) = (T_i s + 1)/(T_i s).
    pub fn pi(integral_time_s: f64) -> Filter {
        Filter {
            name: "pi".into(),
            num: vec![integral_time_s, 1.0],
            den: vec![integral_time_s, 0.0],
        }
    }

    /// Second-order low-pass ω²/(s² + 2ζωs + ω²) (a sensor or structural filter).
    pub fn second_order(wn: f64, zeta: f64) -> Filter {
        Filter {
            name: "second_order".into(),
            num: vec![wn * wn],
            den: vec![1.0, 2.0 * zeta * wn, wn * wn],
        }
    }

    /// Notch (s² + 2ζ_z ωs + ω²)/(s² + 2ζ_p ωs + ω²): depth ζ_z/ζ_p at ω.
    pub fn notch(wn: f64, zeta_zero: f64, zeta_pole: f64) -> Filter {
        Filter {
            name: "notch".into(),
            num: vec![1.0, 2.0 * zeta_zero * wn, wn * wn],
            den: vec![1.0, 2.0 * zeta_pole * wn, wn * wn],
        }
    }

    /// A general transfer function num(s)/den(s), descending powers.
    pub fn transfer(num: Vec<f64>, den: Vec<f64>) -> Filter {
        Filter {
            name: "tf".into(),
            num,
            den,
        }
    }

    /// Pure delay e^(−Ts) as the (N, N) Padé approximant
    /// Σ (−1)^k c_k (Ts)^k / Σ c_k (Ts)^k, c_k = (2N − k)! N! / ((2N)! k! (N − k)!)
    /// (Golub & Van Loan §11.3; python-control `pade`). `order` from 1 to
    /// [`MAX_PADE_ORDER`].
    pub fn delay(delay_s: f64, order: usize) -> Filter {
        let n = order;
        // c_0 = 1, c_{k+1} = c_k (N − k) / ((2N − k)(k + 1)), times T^k.
        let mut c = vec![1.0];
        for k in 0..n {
            let next = c[k] * (n - k) as f64 / (((2 * n - k) * (k + 1)) as f64) * delay_s;
            c.push(next);
        }
        let num: Vec<f64> = (0..=n)
            .rev()
            .map(|k| if k % 2 == 0 { c[k] } else { -c[k] })
            .collect();
        let den: Vec<f64> = (0..=n).rev().map(|k| c[k]).collect();
        Filter {
            name: "delay".into(),
            num,
            den,
        }
    }

    /// Controllable canonical realization (A, b, c, d) of num/den, after normalizing the
    /// denominator to be monic. Errors if not proper or not finite.
    pub fn realization(&self) -> Result<Realization, ControlError> {
        let strip = |p: &[f64]| -> Vec<f64> {
            let k = p.iter().position(|c| *c != 0.0).unwrap_or(p.len());
            p[k..].to_vec()
        };
        let den = strip(&self.den);
        let num = strip(&self.num);
        let bad = |why: &str| ControlError::Filter {
            filter: self.name.clone(),
            reason: why.to_string(),
        };
        if den.is_empty() {
            return Err(bad("its denominator is zero"));
        }
        if self.num.iter().chain(&self.den).any(|c| !c.is_finite()) {
            return Err(bad("a coefficient is not finite"));
        }
        let n = den.len() - 1;
        if num.len() > den.len() {
            return Err(bad(
                "it is not proper (numerator degree above the denominator's)",
            ));
        }
        let lead = den[0];
        let a_coef: Vec<f64> = den[1..].iter().map(|c| c / lead).collect();
        let mut b_num = vec![0.0; n + 1];
        for (k, c) in num.iter().enumerate() {
            b_num[n + 1 - num.len() + k] = c / lead;
        }
        let d = b_num[0];
        // c_i = b_{i} − d a_{i} (descending), states x₁ … x_n with ẋ_n = −Σ a x + u.
        let a = DMatrix::from_fn(n, n, |i, j| {
            if i + 1 < n {
                if j == i + 1 { 1.0 } else { 0.0 }
            } else {
                -a_coef[n - 1 - j]
            }
        });
        let mut b = vec![0.0; n];
        if n > 0 {
            b[n - 1] = 1.0;
        }
        let c: Vec<f64> = (0..n)
            .map(|j| b_num[n - j] - d * a_coef[n - 1 - j])
            .collect();
        Ok((a, b, c, d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realization_matches_the_transfer_function() {
        // (2s² + 3s + 5)/(s² + 4s + 8) = 2 + (−5s − 11)/(s² + 4s + 8).
        let f = Filter {
            name: "f".into(),
            num: vec![2.0, 3.0, 5.0],
            den: vec![1.0, 4.0, 8.0],
        };
        let (a, b, c, d) = f.realization().unwrap();
        assert_eq!(d, 2.0);
        let s = nalgebra::Complex::new(0.3, 1.7);
        let n = a.nrows();
        let m = DMatrix::from_fn(n, n, |i, j| {
            (if i == j {
                s
            } else {
                nalgebra::Complex::new(0.0, 0.0)
            }) - nalgebra::Complex::new(a[(i, j)], 0.0)
        });
        let x = m
            .lu()
            .solve(&nalgebra::DVector::from_iterator(
                n,
                b.iter().map(|v| nalgebra::Complex::new(*v, 0.0)),
            ))
            .unwrap();
        let g: nalgebra::Complex<f64> = c
            .iter()
            .zip(x.iter())
            .map(|(ci, xi)| xi * *ci)
            .sum::<nalgebra::Complex<f64>>()
            + d;
        let exact = (s * s * 2.0 + s * 3.0 + 5.0) / (s * s + s * 4.0 + 8.0);
        assert!((g - exact).norm() < 1e-12, "{g} vs {exact}");
        let bad = Filter {
            name: "bad".into(),
            num: vec![1.0, 0.0, 0.0],
            den: vec![1.0, 1.0],
        };
        assert!(bad.realization().is_err());
    }

    #[test]
    fn pade_approximants_match_the_closed_form() {
        // N = 1: (1 − Ts/2)/(1 + Ts/2); N = 2: (1 − Ts/2 + T²s²/12)/(1 + Ts/2 + T²s²/12).
        let t = 0.3;
        let d1 = Filter::delay(t, 1);
        assert_eq!(d1.num, vec![-t / 2.0, 1.0]);
        assert_eq!(d1.den, vec![t / 2.0, 1.0]);
        let d2 = Filter::delay(t, 2);
        let c2 = t * t / 12.0;
        for (got, want) in d2.num.iter().zip([c2, -t / 2.0, 1.0]) {
            assert!((got - want).abs() < 1e-15, "{:?}", d2.num);
        }
        for (got, want) in d2.den.iter().zip([c2, t / 2.0, 1.0]) {
            assert!((got - want).abs() < 1e-15, "{:?}", d2.den);
        }
        // N = 3 (python-control pade(0.3, 3), den normalized to the constant term):
        // (1 − Ts/2 + T²s²/10 − T³s³/120)/(1 + Ts/2 + T²s²/10 + T³s³/120).
        let d3 = Filter::delay(t, 3);
        let want = [t.powi(3) / 120.0, t * t / 10.0, t / 2.0, 1.0];
        for (got, w) in d3.den.iter().zip(want) {
            assert!((got - w).abs() < 1e-15, "{:?}", d3.den);
        }
        // All-pass: |F(jω)| = 1, phase −ωT to O((ωT)^(2N+1)) at low frequency.
        let d5 = Filter::delay(t, 5);
        for w in [0.1, 1.0, 3.0] {
            let s = nalgebra::Complex::new(0.0, w);
            let ev = |p: &[f64]| {
                p.iter()
                    .fold(nalgebra::Complex::new(0.0, 0.0), |acc, c| acc * s + c)
            };
            let g = ev(&d5.num) / ev(&d5.den);
            assert!((g.norm() - 1.0).abs() < 1e-12);
            assert!((g.arg() + w * t).abs() < 1e-6, "ω {w}: {}", g.arg());
        }
    }

    #[test]
    fn second_order_and_notch_shapes() {
        let f = Filter::second_order(10.0, 0.7);
        assert_eq!(
            (f.num.clone(), f.den.clone()),
            (vec![100.0], vec![1.0, 14.0, 100.0])
        );
        let n = Filter::notch(5.0, 0.05, 0.5);
        // At ω = 5 the notch's gain is ζ_z/ζ_p = 0.1.
        let s = nalgebra::Complex::new(0.0, 5.0);
        let ev = |p: &[f64]| {
            p.iter()
                .fold(nalgebra::Complex::new(0.0, 0.0), |acc, c| acc * s + c)
        };
        assert!(((ev(&n.num) / ev(&n.den)).norm() - 0.1).abs() < 1e-12);
    }
}
