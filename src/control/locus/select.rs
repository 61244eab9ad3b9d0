//! Reading a gain off a root locus (Durham's use of MATLAB's `rlocfind`, §12.2.2, App. E.5):
//! the gain that puts a root nearest a point of the s-plane, or the gains at which a root
//! reaches a damping ratio ζ = −Re s/|s|, a natural frequency ω_n = |s|, or (a real root) a
//! time constant τ = −1/s. Each selection reports every closed-loop root at its gain.
//!
//! The point target minimizes min_i |λ_i(k) − s₀| by golden-section search over the two
//! locus intervals around the nearest locus point; the other targets bisect, on every
//! branch, each locus interval where the target function changes sign (60 halvings, the
//! root followed as the nearest to the previous one), and keep one gain per conjugate pair.

use nalgebra::Complex;
use serde::Serialize;

use super::{ClosedLoop, LocusError, Loop, RootLocus, matched};
use crate::modes::Root;

/// What a gain is chosen for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// A root as near as possible to this point (rlocfind).
    At(Complex<f64>),
    /// A root with this damping ratio ζ (−1 < ζ < 1).
    Zeta(f64),
    /// A root with this natural frequency ω_n = |s| > 0 (rad per time unit).
    Wn(f64),
    /// A real root with this time constant τ = −1/s > 0 (time unit).
    Tau(f64),
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Target::At(s) => write!(f, "a root nearest {}{:+}j", s.re, s.im),
            Target::Zeta(z) => write!(f, "zeta = {z}"),
            Target::Wn(w) => write!(f, "wn = {w}"),
            Target::Tau(t) => write!(f, "tau = {t}"),
        }
    }
}

impl Target {
    /// A point of the s-plane written `-2+2j`, `-2-2j`, `-0.5`, `3j` (`i` also accepted).
    pub fn parse_point(text: &str) -> Result<Complex<f64>, LocusError> {
        let bad = || {
            LocusError::BadTarget(format!(
                "{text:?} is not a point of the s-plane: write it as -2+2j, -2-2j, -0.5 or 3j"
            ))
        };
        let t: String = text.chars().filter(|c| !c.is_whitespace()).collect();
        let num = |s: &str| -> Result<f64, LocusError> {
            match s {
                "" | "+" => Ok(1.0),
                "-" => Ok(-1.0),
                _ => s
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(bad),
            }
        };
        if t.is_empty() {
            return Err(bad());
        }
        let Some(body) = t.strip_suffix('j').or_else(|| t.strip_suffix('i')) else {
            return Ok(Complex::new(num(&t)?, 0.0));
        };
        // The sign that starts the imaginary part: the last + or − not at the start and not
        // part of an exponent.
        let bytes = body.as_bytes();
        let split = (1..bytes.len()).rev().find(|&i| {
            (bytes[i] == b'+' || bytes[i] == b'-') && !matches!(bytes[i - 1], b'e' | b'E')
        });
        match split {
            Some(i) => Ok(Complex::new(num(&body[..i])?, num(&body[i..])?)),
            None => Ok(Complex::new(0.0, num(body)?)),
        }
    }

    fn check(&self) -> Result<(), LocusError> {
        let ok = match *self {
            Target::At(s) => s.re.is_finite() && s.im.is_finite(),
            Target::Zeta(z) => z.is_finite() && z > -1.0 && z < 1.0,
            Target::Wn(w) => w.is_finite() && w > 0.0,
            Target::Tau(t) => t.is_finite() && t > 0.0,
        };
        if ok {
            Ok(())
        } else {
            Err(LocusError::BadTarget(match self {
                Target::Zeta(_) => format!("{self}: the damping ratio must lie in (-1, 1)"),
                _ => format!("{self}: must be finite and positive"),
            }))
        }
    }

    /// The target function of a root: zero where the root meets the target.
    fn value(&self, s: Complex<f64>) -> f64 {
        match *self {
            Target::At(p) => (s - p).norm(),
            Target::Zeta(z) => {
                let m = s.norm();
                if m == 0.0 { 1.0 - z } else { -s.re / m - z }
            }
            Target::Wn(w) => s.norm() - w,
            Target::Tau(t) => s.re + 1.0 / t,
        }
    }

    /// Whether a root counts for the target (τ: real roots only).
    fn applies(&self, s: Complex<f64>) -> bool {
        !matches!(self, Target::Tau(_)) || s.im == 0.0
    }
}

/// A gain read off the locus.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Selection {
    /// The target, as text.
    pub target: String,
    /// The locus gain k.
    pub gain: f64,
    /// The branch of the root that meets the target (0-based, as in the locus).
    pub branch: usize,
    /// That root.
    pub root: Root,
    /// |root − point| for a point target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance: Option<f64>,
    /// Every closed-loop root at the gain, in branch order.
    pub roots: Vec<Root>,
    /// The mode of each root, as `phugoid modes` names the closed loop's modes.
    pub modes: Vec<String>,
}

fn cx(r: &Root) -> Complex<f64> {
    Complex::new(r.re, r.im)
}

/// The gains of `locus` (of `plant`) that meet `target` (module docs).
pub fn select(
    locus: &RootLocus,
    plant: &Loop,
    target: &Target,
) -> Result<Vec<Selection>, LocusError> {
    target.check()?;
    let mut cl = ClosedLoop::new(plant, locus.sign);
    let pts: Vec<Vec<Complex<f64>>> = locus
        .roots
        .iter()
        .map(|r| r.iter().map(cx).collect())
        .collect();
    let ks = &locus.gains;
    let finish = |cl: &mut ClosedLoop, k: f64, g: usize, branch: usize| {
        let roots = matched(&pts[g], cl.roots(k)?);
        let modes = mode_names(plant, cl, k, &roots);
        Ok::<_, LocusError>(Selection {
            target: target.to_string(),
            gain: k,
            branch,
            root: Root::from(roots[branch]),
            distance: match target {
                Target::At(p) => Some((roots[branch] - p).norm()),
                _ => None,
            },
            roots: roots.into_iter().map(Root::from).collect(),
            modes,
        })
    };
    if let Target::At(_) = target {
        let (mut g_best, mut i_best, mut d_best) = (0, 0, f64::INFINITY);
        for (g, r) in pts.iter().enumerate() {
            for (i, s) in r.iter().enumerate() {
                let d = target.value(*s);
                if d < d_best {
                    (g_best, i_best, d_best) = (g, i, d);
                }
            }
        }
        let (lo, hi) = (
            ks[g_best.saturating_sub(1)],
            ks[(g_best + 1).min(ks.len() - 1)],
        );
        let mut f = |k: f64| -> Result<f64, LocusError> {
            Ok(cl
                .roots(k)?
                .iter()
                .map(|s| target.value(*s))
                .fold(f64::INFINITY, f64::min))
        };
        let k = golden(&mut f, lo, hi, ks[g_best], d_best)?;
        let g = nearest_index(ks, k);
        let mut s = finish(&mut cl, k, g, i_best)?;
        // The branch of the root actually nearest the point.
        let best = (0..s.roots.len())
            .min_by(|&a, &b| {
                target
                    .value(cx(&s.roots[a]))
                    .total_cmp(&target.value(cx(&s.roots[b])))
            })
            .unwrap_or(i_best);
        s.branch = best;
        s.root = s.roots[best];
        s.distance = Some(target.value(cx(&s.root)));
        return Ok(vec![s]);
    }
    let mut out: Vec<Selection> = Vec::new();
    let n = pts.first().map_or(0, Vec::len);
    for branch in 0..n {
        for g in 0..pts.len().saturating_sub(1) {
            let (a, b) = (pts[g][branch], pts[g + 1][branch]);
            // A real root's ζ is ±1, never a target: an interval real at both ends has no
            // crossing (a real root through the origin only flips its sign).
            let both_real = a.im == 0.0 && b.im == 0.0;
            if !(target.applies(a) && target.applies(b))
                || (matches!(target, Target::Zeta(_)) && both_real)
            {
                continue;
            }
            let (fa, fb) = (target.value(a), target.value(b));
            let crosses = (fa < 0.0 && fb >= 0.0) || (fa > 0.0 && fb <= 0.0);
            // A zero exactly at a locus gain counts once: as the right end of an interval,
            // or at the first gain.
            if !(crosses || (fa == 0.0 && g == 0)) {
                continue;
            }
            let k = bisect(&mut cl, target, (ks[g], a, fa), (ks[g + 1], fb))?;
            let sel = finish(&mut cl, k, g, branch)?;
            let dup = out.iter().any(|o| {
                (o.gain - k).abs() <= 1e-9 * k.abs().max(1e-12)
                    && (cx(&o.root).conj() - cx(&sel.root)).norm()
                        <= 1e-6 * sel.root.re.hypot(sel.root.im).max(1e-12)
            });
            if !dup && sel.root.im >= 0.0 {
                out.push(sel);
            } else if !dup {
                // Report the upper root of the pair.
                let upper = sel.roots.iter().position(|r| {
                    (cx(r) - cx(&sel.root).conj()).norm() <= 1e-9 * cx(r).norm().max(1e-12)
                });
                let mut s = sel.clone();
                if let Some(u) = upper {
                    s.branch = u;
                    s.root = s.roots[u];
                }
                out.push(s);
            }
        }
    }
    if out.is_empty() {
        return Err(LocusError::Unreached {
            target: target.to_string(),
            from: locus.gain_range.0,
            to: locus.gain_range.1,
        });
    }
    out.sort_by(|a, b| a.gain.total_cmp(&b.gain));
    Ok(out)
}

/// The name `phugoid modes` gives the mode of each root of the closed loop at gain k (empty
/// when the modal analysis fails).
fn mode_names(plant: &Loop, cl: &ClosedLoop, k: f64, roots: &[Complex<f64>]) -> Vec<String> {
    let named = cl.matrix(k).and_then(|a| {
        let ss = crate::state_space::StateSpace {
            name: plant.model.clone(),
            states: plant.states.clone(),
            inputs: vec![plant.input.clone()],
            b: nalgebra::DMatrix::from_column_slice(plant.b.len(), 1, &plant.b),
            a,
            time_unit: plant.time_unit.clone(),
            outputs: Vec::new(),
        };
        crate::modes::analyze(&ss).ok()
    });
    roots
        .iter()
        .map(|r| {
            let Some(m) = &named else {
                return String::new();
            };
            m.modes
                .iter()
                .min_by(|a, b| {
                    let d = |x: &crate::modes::Mode| {
                        let e = Complex::new(x.eigenvalue.re, x.eigenvalue.im);
                        (e - r).norm().min((e.conj() - r).norm())
                    };
                    d(a).total_cmp(&d(b))
                })
                .map_or(String::new(), |m| m.name())
        })
        .collect()
}

fn nearest_index(ks: &[f64], k: f64) -> usize {
    (0..ks.len())
        .min_by(|&a, &b| (ks[a] - k).abs().total_cmp(&(ks[b] - k).abs()))
        .unwrap_or(0)
}

/// Golden-section search for the minimum of f on [lo, hi], starting from the best known
/// point (k0, f0).
fn golden(
    f: &mut impl FnMut(f64) -> Result<f64, LocusError>,
    mut lo: f64,
    mut hi: f64,
    k0: f64,
    f0: f64,
) -> Result<f64, LocusError> {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut best, mut f_best) = (k0, f0);
    let mut c = hi - r * (hi - lo);
    let mut d = lo + r * (hi - lo);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    for _ in 0..80 {
        if hi - lo <= 1e-15 * hi.abs().max(lo.abs()).max(1e-300) {
            break;
        }
        if fc < fd {
            hi = d;
            (d, fd) = (c, fc);
            c = hi - r * (hi - lo);
            fc = f(c)?;
        } else {
            lo = c;
            (c, fc) = (d, fd);
            d = lo + r * (hi - lo);
            fd = f(d)?;
        }
    }
    for (k, v) in [(c, fc), (d, fd)] {
        if v < f_best {
            (best, f_best) = (k, v);
        }
    }
    Ok(best)
}

/// Bisection on one branch between (k_a, root a, f(a)) and (k_b, f(b)).
fn bisect(
    cl: &mut ClosedLoop,
    target: &Target,
    (mut ka, mut a, mut fa): (f64, Complex<f64>, f64),
    (mut kb, fb): (f64, f64),
) -> Result<f64, LocusError> {
    if fa == 0.0 {
        return Ok(ka);
    }
    if fb == 0.0 {
        return Ok(kb);
    }
    for _ in 0..60 {
        let km = 0.5 * (ka + kb);
        if km == ka || km == kb {
            break;
        }
        let roots = cl.roots(km)?;
        let m = roots
            .iter()
            .copied()
            .min_by(|x, y| (x - a).norm().total_cmp(&(y - a).norm()))
            .expect("a root");
        let fm = target.value(m);
        if fm == 0.0 {
            return Ok(km);
        }
        if (fm > 0.0) == (fa > 0.0) {
            (ka, a, fa) = (km, m, fm);
        } else {
            kb = km;
        }
    }
    Ok(0.5 * (ka + kb))
}
