//! The construction features of a root locus (Evans' rules) from the open-loop
//! g(s) = N(s)/D(s), N(s) = K_N Π (s − z_j), D(s) = Π (s − p_i), for the closed loop
//! D(s) − K N(s) = 0 with K = σ k (eq. 1 of [`super`]):
//!
//! * **Angle condition.** From σ k K_N Π(s − z_j)/Π(s − p_i) = 1, a point s is on the locus
//!   (k > 0) where Σ∠(s − z_j) − Σ∠(s − p_i) = φ_c, φ_c = −arg(σ K_N): 0° when σ K_N > 0 and
//!   180° when σ K_N < 0 (negative feedback of a positive g: the classic 180° locus).
//! * **Asymptotes** (r = n − m > 0): s^r ≈ σ k K_N, angles (arg(σ K_N) + 360° l)/r, centred
//!   at σ_a = (Σ p_i − Σ z_j)/r.
//! * **Breakaway / break-in points**: multiple roots of D − K N, where
//!   d/ds (D/N) = 0, i.e. P(s) = D'N − D N' = 0, with K = D/N real and k = σ K in range. On
//!   the real axis k(s) = σ D/N has a maximum at a breakaway (the roots leave the axis as k
//!   grows) and a minimum at a break-in: k'' = σ P'(s)/N(s)² there.
//! * **jω-axis crossings**: D(jω) − K N(jω) = 0 with K real, i.e.
//!   Q(ω) = Im D(jω) Re N(jω) − Re D(jω) Im N(jω) = 0 and K = Re[D(jω)/N(jω)]; ω = 0 (a real
//!   root through the origin) at K = D(0)/N(0).
//! * **Departure** from a pole p of multiplicity m:
//!   m θ = Σ∠(p − z_j) − Σ_{p_i ≠ p}∠(p − p_i) − φ_c (+ 360° l); **arrival** at a zero z of
//!   multiplicity m: m θ = φ_c + Σ∠(z − p_i) − Σ_{z_j ≠ z}∠(z − z_j) (+ 360° l). Both are for
//!   k increasing from 0 (departure) and to +∞ (arrival).
//!
//! P and Q are rooted as companion matrices ([`crate::transfer::poly::roots`]) and each
//! root is polished by Newton's method on the polynomial; the polynomials are those of
//! [`crate::transfer`] (products of the pencil zeros and the QR poles).

use nalgebra::Complex;
use serde::Serialize;

use super::Sign;
use crate::modes::Root;
use crate::transfer::poly;

/// The asymptotes of the branches that go to infinity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Asymptotes {
    /// Centroid σ_a on the real axis (rad per time unit).
    pub centroid: f64,
    /// Angles from the positive real axis (deg, in (−180, 180], increasing).
    pub angles_deg: Vec<f64>,
}

crate::choice::choice! {
    /// How the roots meet at a multiple root.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "snake_case")]
    pub enum BreakKind {
        /// Two real roots meet and leave the real axis as the gain grows.
        Breakaway = "breakaway",
        /// Two complex roots meet on the real axis and continue along it.
        BreakIn = "break-in",
        /// A multiple root off the real axis.
        Complex = "complex",
    }
}

/// A breakaway or break-in point (a multiple closed-loop root).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Breakaway {
    /// The point s (rad per time unit).
    pub point: Root,
    /// The locus gain k there.
    pub gain: f64,
    /// Breakaway, break-in, or complex.
    pub kind: BreakKind,
}

/// A crossing of the jω axis (the stability boundary).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
    /// The locus gain k.
    pub gain: f64,
    /// The frequency ω ≥ 0 of the crossing (rad per time unit).
    pub omega: f64,
}

/// Departure angles from a pole or arrival angles at a zero.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Angle {
    /// The pole or zero (Im ≥ 0; its conjugate has the opposite angles).
    pub at: Root,
    /// Its multiplicity m (m angles).
    pub multiplicity: usize,
    /// The angles (deg, in (−180, 180]).
    pub angles_deg: Vec<f64>,
}

/// Derivative of a polynomial (descending powers).
fn derivative(p: &[f64]) -> Vec<f64> {
    let n = p.len().saturating_sub(1);
    if n == 0 {
        return vec![0.0];
    }
    p[..n]
        .iter()
        .enumerate()
        .map(|(i, c)| c * (n - i) as f64)
        .collect()
}

/// a − b (descending powers, aligned at the constant term).
fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    let at = |p: &[f64], i: usize| {
        let off = n - p.len();
        if i >= off { p[i - off] } else { 0.0 }
    };
    (0..n).map(|i| at(a, i) - at(b, i)).collect()
}

/// Newton polish of a root of p (a few steps, kept only if the residual does not grow).
fn polish(p: &[f64], dp: &[f64], mut s: Complex<f64>, real: bool) -> Complex<f64> {
    for _ in 0..8 {
        let f = poly::eval(p, s);
        let df = poly::eval(dp, s);
        if df.norm() == 0.0 {
            break;
        }
        let mut next = s - f / df;
        if real {
            next.im = 0.0;
        }
        if !(next.re.is_finite() && next.im.is_finite()) || poly::eval(p, next).norm() > f.norm() {
            break;
        }
        s = next;
    }
    s
}

/// Angle in degrees mapped to (−180, 180].
fn wrap(deg: f64) -> f64 {
    let w = deg.rem_euclid(360.0);
    if w > 180.0 { w - 360.0 } else { w }
}

/// Whether a value lies in `range` (with a relative margin for rounding).
fn in_range(k: f64, (lo, hi): (f64, f64)) -> bool {
    let tol = 1e-12
        * lo.abs()
            .max(if hi.is_finite() { hi.abs() } else { 0.0 })
            .max(1e-300);
    k >= lo - tol && k <= hi + tol
}

/// N and D of the loop with the derived polynomials of the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct Polynomials {
    /// N(s), descending.
    pub n: Vec<f64>,
    /// D(s), descending.
    pub d: Vec<f64>,
    /// P = D'N − D N'.
    pub p: Vec<f64>,
}

impl Polynomials {
    /// From N and D (descending powers).
    pub fn new(n: &[f64], d: &[f64]) -> Polynomials {
        let p = sub(&poly::mul(&derivative(d), n), &poly::mul(d, &derivative(n)));
        Polynomials {
            n: n.to_vec(),
            d: d.to_vec(),
            p,
        }
    }

    /// K = D(s)/N(s), the gain of eq. 1 that puts a root at s.
    pub fn gain_at(&self, s: Complex<f64>) -> Complex<f64> {
        poly::eval(&self.d, s) / poly::eval(&self.n, s)
    }

    /// Breakaway and break-in points with locus gain k in `range` (module docs).
    pub fn breakaways(&self, sign: Sign, range: (f64, f64)) -> Vec<Breakaway> {
        let p = poly::trim(&self.p, 0.0);
        if p.len() < 2 {
            return Vec::new();
        }
        let dp = derivative(&p);
        let Some(candidates) = poly::roots(&p) else {
            return Vec::new();
        };
        let sigma = sign.factor();
        let mut out: Vec<Breakaway> = Vec::new();
        for s in candidates {
            if s.im < 0.0 {
                continue;
            }
            let real = s.im.abs() <= 1e-7 * s.norm().max(1.0);
            let s = polish(
                &p,
                &dp,
                if real { Complex::new(s.re, 0.0) } else { s },
                real,
            );
            let nv = poly::eval(&self.n, s);
            if nv.norm() == 0.0 {
                continue;
            }
            let big_k = poly::eval(&self.d, s) / nv;
            if !big_k.re.is_finite() || big_k.im.abs() > 1e-6 * big_k.norm().max(1e-300) {
                continue;
            }
            let k = sigma * big_k.re;
            if !in_range(k, range) {
                continue;
            }
            let kind = if !real {
                BreakKind::Complex
            } else if sigma * poly::eval(&dp, s).re < 0.0 {
                BreakKind::Breakaway
            } else {
                BreakKind::BreakIn
            };
            let dup = out.iter().any(|b| {
                (Complex::new(b.point.re, b.point.im) - s).norm() <= 1e-9 * s.norm().max(1.0)
            });
            if !dup {
                out.push(Breakaway {
                    point: Root::from(s),
                    gain: k,
                    kind,
                });
            }
        }
        out.sort_by(|a, b| a.gain.total_cmp(&b.gain));
        out
    }

    /// jω-axis crossings with locus gain k in `range` (module docs).
    pub fn crossings(&self, sign: Sign, range: (f64, f64)) -> Vec<Crossing> {
        let sigma = sign.factor();
        let mut out = Vec::new();
        // ω = 0: a real root through the origin (not an open-loop pole there, K = 0).
        let (d0, n0) = (
            *self.d.last().unwrap_or(&0.0),
            *self.n.last().unwrap_or(&0.0),
        );
        if n0 != 0.0 && d0 != 0.0 {
            let k = sigma * d0 / n0;
            if in_range(k, range) {
                out.push(Crossing {
                    gain: k,
                    omega: 0.0,
                });
            }
        }
        let (dr, di) = on_imaginary_axis(&self.d);
        let (nr, ni) = on_imaginary_axis(&self.n);
        let q = poly::trim(&sub(&poly::mul(&di, &nr), &poly::mul(&dr, &ni)), 0.0);
        if q.len() < 2 {
            return out;
        }
        let dq = derivative(&q);
        let Some(candidates) = poly::roots(&q) else {
            return out;
        };
        let scale = candidates.iter().map(|w| w.norm()).fold(0.0, f64::max);
        for w in candidates {
            if w.im.abs() > 1e-7 * w.norm().max(1.0) || w.re <= 1e-9 * scale.max(1e-300) {
                continue;
            }
            let w = polish(&q, &dq, Complex::new(w.re, 0.0), true).re;
            if w <= 0.0 {
                continue;
            }
            let s = Complex::new(0.0, w);
            let nv = poly::eval(&self.n, s);
            if nv.norm() == 0.0 {
                continue;
            }
            let big_k = poly::eval(&self.d, s) / nv;
            if !big_k.re.is_finite() || big_k.re == 0.0 {
                continue;
            }
            let k = sigma * big_k.re;
            let dup = out
                .iter()
                .any(|c: &Crossing| (c.omega - w).abs() <= 1e-9 * w.max(1.0));
            if in_range(k, range) && !dup {
                out.push(Crossing { gain: k, omega: w });
            }
        }
        out.sort_by(|a, b| a.gain.total_cmp(&b.gain).then(a.omega.total_cmp(&b.omega)));
        out
    }
}

/// Re p(jω) and Im p(jω) as real polynomials in ω (descending powers).
fn on_imaginary_axis(p: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = p.len() - 1;
    let mut re = vec![0.0; n + 1];
    let mut im = vec![0.0; n + 1];
    for (i, c) in p.iter().enumerate() {
        let k = n - i; // power of s
        // j^k: 1, j, −1, −j.
        match k % 4 {
            0 => re[i] = *c,
            1 => im[i] = *c,
            2 => re[i] = -c,
            _ => im[i] = -c,
        }
    }
    (re, im)
}

/// φ_c of the angle condition (deg): 0 when σ K_N > 0, else 180.
fn phi_c(hf_gain: f64, sign: Sign) -> f64 {
    if sign.factor() * hf_gain > 0.0 {
        0.0
    } else {
        180.0
    }
}

/// The asymptotes (none when the relative degree is 0).
pub fn asymptotes(
    poles: &[Complex<f64>],
    zeros: &[Complex<f64>],
    hf_gain: f64,
    sign: Sign,
) -> Option<Asymptotes> {
    let r = poles.len().checked_sub(zeros.len()).filter(|r| *r > 0)?;
    let sum = |v: &[Complex<f64>]| v.iter().map(|z| z.re).sum::<f64>();
    let base = if sign.factor() * hf_gain > 0.0 {
        0.0
    } else {
        180.0
    };
    let mut angles_deg: Vec<f64> = (0..r)
        .map(|l| wrap((base + 360.0 * l as f64) / r as f64))
        .collect();
    angles_deg.sort_by(f64::total_cmp);
    Some(Asymptotes {
        centroid: (sum(poles) - sum(zeros)) / r as f64,
        angles_deg,
    })
}

/// Groups of coincident roots (Im ≥ 0 representatives) with their multiplicities.
fn groups(roots: &[Complex<f64>]) -> Vec<(Complex<f64>, usize)> {
    let mut out: Vec<(Complex<f64>, usize)> = Vec::new();
    for r in roots.iter().filter(|r| r.im >= 0.0) {
        let tol = 1e-6 * r.norm().max(1e-3);
        match out.iter_mut().find(|(g, _)| (g - r).norm() <= tol) {
            Some((_, m)) => *m += 1,
            None => out.push((*r, 1)),
        }
    }
    out
}

/// Σ ∠(s − r) over `roots` not within `tol` of s (deg).
fn angle_sum(s: Complex<f64>, roots: &[Complex<f64>], tol: f64) -> f64 {
    roots
        .iter()
        .filter(|r| (s - *r).norm() > tol)
        .map(|r| (s - r).arg().to_degrees())
        .sum()
}

fn angles(base: f64, m: usize) -> Vec<f64> {
    let mut a: Vec<f64> = (0..m)
        .map(|l| wrap((base + 360.0 * l as f64) / m as f64))
        .collect();
    a.sort_by(f64::total_cmp);
    a
}

/// Departure angles from each pole (module docs); poles cancelled by a zero are left out.
pub fn departures(
    poles: &[Complex<f64>],
    zeros: &[Complex<f64>],
    hf_gain: f64,
    sign: Sign,
) -> Vec<Angle> {
    let pc = phi_c(hf_gain, sign);
    groups(poles)
        .into_iter()
        .filter_map(|(p, m)| {
            let tol = 1e-6 * p.norm().max(1e-3);
            if zeros.iter().any(|z| (z - p).norm() <= tol) {
                return None;
            }
            let base = angle_sum(p, zeros, tol) - angle_sum(p, poles, tol) - pc;
            Some(Angle {
                at: Root::from(p),
                multiplicity: m,
                angles_deg: angles(base, m),
            })
        })
        .collect()
}

/// Arrival angles at each zero (module docs); zeros on a pole are left out.
pub fn arrivals(
    poles: &[Complex<f64>],
    zeros: &[Complex<f64>],
    hf_gain: f64,
    sign: Sign,
) -> Vec<Angle> {
    let pc = phi_c(hf_gain, sign);
    groups(zeros)
        .into_iter()
        .filter_map(|(z, m)| {
            let tol = 1e-6 * z.norm().max(1e-3);
            if poles.iter().any(|p| (z - p).norm() <= tol) {
                return None;
            }
            let base = pc + angle_sum(z, poles, tol) - angle_sum(z, zeros, tol);
            Some(Angle {
                at: Root::from(z),
                multiplicity: m,
                angles_deg: angles(base, m),
            })
        })
        .collect()
}
