//! Branches of the locus: the roots at each gain, carried from one gain to the next by the
//! least-squares assignment, and the adaptive choice of gains (see [`super`]).

use nalgebra::Complex;

use super::{ClosedLoop, LocusError, LocusParams, LocusWarning};

pub(super) type Points = (Vec<f64>, Vec<Vec<Complex<f64>>>);

/// Roots at the given gains, carried along the branches.
pub(super) fn fixed(cl: &mut ClosedLoop, list: &[f64]) -> Result<Points, LocusError> {
    let mut roots: Vec<Vec<Complex<f64>>> = Vec::with_capacity(list.len());
    for &k in list {
        let r = cl.roots(k)?;
        let r = match roots.last() {
            Some(prev) => matched(prev, r),
            None => r,
        };
        roots.push(r);
    }
    Ok((list.to_vec(), roots))
}

/// Adaptive gains (module docs) from `range.0` to `range.1`, through `special`.
pub(super) fn adaptive(
    cl: &mut ClosedLoop,
    range: (f64, f64),
    special: &[f64],
    size: f64,
    params: &LocusParams,
    warnings: &mut Vec<LocusWarning>,
) -> Result<Points, LocusError> {
    const START: usize = 64;
    let (from, to) = range;
    let mut pending: Vec<f64> = (0..=START)
        .map(|i| from + (to - from) * i as f64 / START as f64)
        .chain(special.iter().copied())
        .collect();
    pending.sort_by(|a, b| b.total_cmp(a));
    pending.dedup();
    // The gains still to visit, largest last-in-first-out: `pending` is decreasing.
    let first = pending.pop().expect("at least two gains");
    let mut ks = vec![first];
    let mut roots = vec![cl.roots(first)?];
    let min_width = 1e-10 * (to - from).max(from.abs().max(to.abs()) * 1e-6);
    let mut computed = 1;
    let mut limited = false;
    while let Some(k) = pending.pop() {
        let k0 = *ks.last().expect("a gain");
        let prev = roots.last().expect("roots");
        let next = matched(prev, cl.roots(k)?);
        computed += 1;
        let refine = (k - k0) > min_width && moves_too_far(prev, &next, size, params.step);
        if refine && computed < params.max_points {
            pending.push(k);
            pending.push(0.5 * (k0 + k));
            continue;
        }
        if refine {
            limited = true;
        }
        ks.push(k);
        roots.push(next);
    }
    if limited {
        warnings.push(LocusWarning::PointLimit {
            points: params.max_points,
        });
    }
    Ok((ks, roots))
}

/// Whether some root moves by more than `step` of max(|root|, size/100), or by more than
/// 0.6 of its distance to the nearest other root (at either end of the step).
fn moves_too_far(prev: &[Complex<f64>], next: &[Complex<f64>], size: f64, step: f64) -> bool {
    let nearest = |r: &[Complex<f64>], i: usize| {
        r.iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, s)| (s - r[i]).norm())
            .fold(f64::INFINITY, f64::min)
    };
    prev.iter().zip(next).enumerate().any(|(i, (p, q))| {
        let delta = (q - p).norm();
        let scale = p.norm().max(q.norm()).max(0.01 * size);
        delta > step * scale || delta > 0.6 * nearest(prev, i).max(nearest(next, i))
    })
}

/// `next` reordered so that root i continues root i of `prev` (least squares assignment).
pub fn matched(prev: &[Complex<f64>], next: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    let n = prev.len();
    if n != next.len() || n < 2 {
        return next;
    }
    let cost: Vec<f64> = (0..n * n)
        .map(|k| (prev[k / n] - next[k % n]).norm_sqr())
        .collect();
    let assignment = hungarian(&cost, n);
    assignment.iter().map(|&j| next[j]).collect()
}

/// Minimum-cost assignment of rows to columns of the n × n row-major `cost` (Kuhn–Munkres
/// with potentials, O(n³)); element i is the column of row i.
fn hungarian(cost: &[f64], n: usize) -> Vec<usize> {
    let inf = f64::INFINITY;
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    let mut minv = vec![inf; n + 1];
    let mut used = vec![false; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        minv.fill(inf);
        used.fill(false);
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost[(i0 - 1) * n + (j - 1)] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            if j1 == 0 {
                // Only non-finite costs remain: take the first free column.
                j1 = (1..=n).find(|&j| !used[j]).expect("a free column");
                delta = 0.0;
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![0; n];
    for j in 1..=n {
        if p[j] > 0 {
            out[p[j] - 1] = j - 1;
        }
    }
    out
}
