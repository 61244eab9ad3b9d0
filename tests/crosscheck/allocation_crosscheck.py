#!/usr/bin/env python3
"""Cross-check `phugoid allocate` (issue #16) against scipy on random problems.

Problems: B with m = 3 rows (80 %) or m = 2 (20 %), n = 3..20 surfaces, entries uniform in
[-1, 1]; limits lo in [-1, -0.05], hi in [0.05, 1] (one problem in ten has some one-sided
limits, lo = 0). Per problem six demands: random directions scaled to s * c*(dir) with
s in {0.3, 0.8, 0.98, 1.02, 1.5, 3}, c* the largest attainable scale from an LP.

Checked, per demand (phugoid's values from `--format csv`):
* attainability: scipy `linprog` (HiGHS) max c s.t. B u = c d, lo <= u <= hi; verdict
  c* >= 1 against phugoid's `attainable`, and c* against phugoid's `scale` (relative);
* direct allocation: B u = d when attainable, = c* d when not (the boundary in d's
  direction); positions within limits;
* WLS: scipy `lsq_linear` (method bvls, tol 1e-13) on the same objective
  [sqrt(gamma) B; I] u ~ [sqrt(gamma) d; 0] within the limits: achieved moments and u;
* pinv / clip / cgi: numpy reference implementations (np.linalg.pinv; the cascade with the
  least-squares inverse of the free columns), achieved moments;
* lp: `linprog` (HiGHS, tolerances 1e-10) on an independent formulation (`lp_reference`:
  stage 1 min sum s, -s <= B u - d <= s; stage 2 min sum w t, -t <= u - u_p <= t with
  sum s <= e*): the stage-1 optimal l1 error (relative to max(1, |d|_1)), the stage-2
  optimal l1 control norm (relative to max(1, norm)), the verdict `reached` against
  e* <= 1e-9 max(1, |d|_2), positions within limits; unweighted (the `all` run) and again
  with random weights in [0.5, 2] (`--method lp --weights`).
Per problem: the AMS volume (area for m = 2) against scipy ConvexHull of the 2^n vertices
(n <= 12) and the determinant formula (all n), and for 100 problems (n <= 12) the pinv share
and the volume against an independent numpy Monte Carlo (ConvexHull membership), within 4
standard errors.

Not needed by `cargo test`. From the repository root after `cargo build --release`:

    /work/venv/bin/python tests/crosscheck/allocation_crosscheck.py [--count 1000]
"""
import csv
import io
import itertools
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import linprog, lsq_linear
from scipy.spatial import ConvexHull

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")
GAMMA = 1e6
SCALES = [0.3, 0.8, 0.98, 1.02, 1.5, 3.0]


def c_star(B, d, lo, hi):
    m, n = B.shape
    c = np.zeros(n + 1)
    c[-1] = -1.0
    aeq = np.hstack([B, -d[:, None]])
    res = linprog(c, A_eq=aeq, b_eq=np.zeros(m), bounds=list(zip(lo, hi)) + [(0, None)],
                  method="highs")
    assert res.status == 0, res.message
    return res.x[-1], res.x[:n]


LP_OPTIONS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}


def lp_reference(B, d, lo, hi, w=None, up=None):
    """Stage 1: e* = min ||B u - d||_1 over lo <= u <= hi; stage 2: min sum w |u - up| with
    ||B u - d||_1 <= e*. Variables [u, s] and [u, s, t]; returns (e*, control norm, u)."""
    m, n = B.shape
    w = np.ones(n) if w is None else w
    up = np.clip(np.zeros(n) if up is None else up, lo, hi)
    eye, zeros = np.eye(m), np.zeros
    a1 = np.block([[B, -eye], [-B, -eye]])
    b1 = np.concatenate([d, -d])
    c1 = np.concatenate([np.zeros(n), np.ones(m)])
    bounds = list(zip(lo, hi)) + [(0, None)] * m
    r1 = linprog(c1, A_ub=a1, b_ub=b1, bounds=bounds, method="highs", options=LP_OPTIONS)
    assert r1.status == 0, r1.message
    e = r1.fun
    eye_n = np.eye(n)
    a2 = np.block([[B, -eye, zeros((m, n))], [-B, -eye, zeros((m, n))],
                   [eye_n, zeros((n, m)), -eye_n], [-eye_n, zeros((n, m)), -eye_n],
                   [zeros((1, n)), np.ones((1, m)), zeros((1, n))]])
    b2 = np.concatenate([d, -d, up, -up, [e]])
    c2 = np.concatenate([np.zeros(n + m), w])
    r2 = linprog(c2, A_ub=a2, b_ub=b2, bounds=bounds + [(0, None)] * n, method="highs",
                 options=LP_OPTIONS)
    assert r2.status == 0, r2.message
    return e, r2.fun, r2.x[:n]


def cgi(B, d, lo, hi):
    n = B.shape[1]
    free = np.ones(n, bool)
    u = np.zeros(n)
    while True:
        r = d - B[:, ~free] @ u[~free]
        u[free] = np.linalg.pinv(B[:, free], rcond=1e-12) @ r
        tol = 1e-12 * np.maximum(hi - lo, 1.0)
        viol = free & ((u < lo - tol) | (u > hi + tol))
        u = np.where(free & ~viol, np.clip(u, lo, hi), u)
        if not viol.any():
            return u
        u = np.where(viol, np.clip(u, lo, hi), u)
        free &= ~viol
        if not free.any():
            return u


def zonotope_volume(B, lo, hi):
    m, n = B.shape
    w = hi - lo
    return sum(abs(np.linalg.det(B[:, list(c)])) * np.prod(w[list(c)])
               for c in itertools.combinations(range(n), m))


def run(args, cwd=None):
    p = subprocess.run([PHUGOID, "allocate", *args], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(p.stderr)
    return p.stdout


def main():
    count = 1000
    if "--count" in sys.argv:
        count = int(sys.argv[sys.argv.index("--count") + 1])
    rng = np.random.default_rng(20261216)
    worst = {k: 0.0 for k in ["scale_rel", "direct_in", "direct_out", "wls_moment", "wls_u",
                              "pinv", "clip", "cgi", "vol_hull_rel", "vol_det_rel",
                              "lp_error", "lp_control", "lp_error_w", "lp_control_w"]}
    verdicts = agree = lp_agree = 0
    mc_checks = mc_fail = 0
    mc_worst_sigma = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(count):
            m = 2 if rng.random() < 0.2 else 3
            n = int(rng.integers(3, 21))
            B = rng.uniform(-1, 1, (m, n))
            lo = -rng.uniform(0.05, 1, n)
            hi = rng.uniform(0.05, 1, n)
            if k % 10 == 9:
                lo[rng.random(n) < 0.3] = 0.0
            demands, cs = [], []
            for s in SCALES:
                v = rng.normal(size=m)
                v /= np.linalg.norm(v)
                cv, _ = c_star(B, v, lo, hi)
                if cv > 1e-9:
                    demands.append(s * cv * v)
                    cs.append(1.0 / s)
                else:  # 0 on the boundary of Phi (one-sided limits), v pointing out
                    demands.append(s * v)
                    cs.append(0.0)
            mat = "[" + ",".join("[" + ",".join(repr(float(x)) for x in r) + "]" for r in B) + "]"
            limits = ",".join(f"{float(a)!r}..{float(b)!r}" for a, b in zip(lo, hi))
            dpath = os.path.join(tmp, "d.csv")
            with open(dpath, "w") as f:
                for d in demands:
                    f.write(",".join(repr(float(x)) for x in d) + "\n")
            common = ["--matrix", mat, "--limits", limits, "--position-unit", "none"]
            out = run(common + ["--demands", dpath, "--format", "csv"])
            rows = list(csv.DictReader(io.StringIO(out)))
            weights = rng.uniform(0.5, 2.0, n)
            wtext = ",".join(repr(float(x)) for x in weights)
            out_w = run(common + ["--demands", dpath, "--format", "csv", "--method", "lp",
                                  "--weights", wtext])
            rows_w = list(csv.DictReader(io.StringIO(out_w)))
            names = [f"u{j + 1}" for j in range(n)]
            mom = ["l", "m", "n"] if m == 3 else ["l", "n"]
            for i, d in enumerate(demands):
                by = {r["method"]: r for r in rows if int(r["row"]) == i + 1}
                att = cs[i] >= 1.0
                u = {meth: np.array([float(by[meth][x]) for x in names]) for meth in by}
                ach = {meth: np.array([float(by[meth][x]) for x in mom]) for meth in by}
                verdicts += 1
                agree += (by["direct"]["attainable"] == "true") == att
                scale = float(by["direct"]["scale"] or "inf")
                worst["scale_rel"] = max(worst["scale_rel"], abs(scale - cs[i]) / max(cs[i], 1.0))
                # Direct: d or c* d.
                target = d if att else cs[i] * d
                key = "direct_in" if att else "direct_out"
                err = np.linalg.norm(ach["direct"] - target) / max(1, np.linalg.norm(d))
                worst[key] = max(worst[key], err)
                assert np.all(u["direct"] >= lo - 1e-12) and np.all(u["direct"] <= hi + 1e-12)
                # WLS against lsq_linear on the same objective.
                A = np.vstack([np.sqrt(GAMMA) * B, np.eye(n)])
                b = np.concatenate([np.sqrt(GAMMA) * d, np.zeros(n)])
                ref = lsq_linear(A, b, bounds=(lo, hi), method="bvls", tol=1e-13).x
                worst["wls_moment"] = max(worst["wls_moment"], np.abs(B @ ref - ach["wls"]).max())
                worst["wls_u"] = max(worst["wls_u"], np.abs(ref - u["wls"]).max())
                if os.environ.get("DEBUG_WLS") and np.abs(B @ ref - ach["wls"]).max() > 1e-8:
                    J = lambda x: np.sum(x**2) + GAMMA * np.sum((B @ x - d) ** 2)
                    print(json.dumps({"k": k, "B": B.tolist(), "lo": lo.tolist(), "hi": hi.tolist(),
                                      "d": d.tolist(), "ours": u["wls"].tolist(), "ref": ref.tolist(),
                                      "J_ours": J(u["wls"]), "J_ref": J(ref),
                                      "iters": by["wls"]["iterations"]}), file=sys.stderr)
                # pinv, clip, cgi against numpy.
                up = np.linalg.pinv(B) @ d
                worst["pinv"] = max(worst["pinv"], np.abs(up - u["pinv"]).max())
                worst["clip"] = max(worst["clip"], np.abs(B @ np.clip(up, lo, hi) - ach["clip"]).max())
                worst["cgi"] = max(worst["cgi"], np.abs(B @ cgi(B, d, lo, hi) - ach["cgi"]).max())
                # LP: stage-1 l1 error and stage-2 l1 control norm against linprog.
                lp_rows = [(by["lp"], None, ""), (rows_w[i], weights, "_w")]
                for r, w, tag in lp_rows:
                    assert r["method"] == "lp" and int(r["row"]) == i + 1
                    ul = np.array([float(r[x]) for x in names])
                    al = np.array([float(r[x]) for x in mom])
                    assert np.all(ul >= lo - 1e-12) and np.all(ul <= hi + 1e-12)
                    e_ref, c_ref, _ = lp_reference(B, d, lo, hi, w)
                    e_ours = np.abs(al - d).sum()
                    ww = np.ones(n) if w is None else w
                    c_ours = (ww * np.abs(ul - np.clip(0.0, lo, hi))).sum()
                    worst["lp_error" + tag] = max(worst["lp_error" + tag],
                                                  abs(e_ours - e_ref) / max(1.0, np.abs(d).sum()))
                    worst["lp_control" + tag] = max(worst["lp_control" + tag],
                                                    abs(c_ours - c_ref) / max(1.0, c_ref))
                    if os.environ.get("DEBUG_LP") and abs(c_ours - c_ref) > 1e-12 * max(1.0, c_ref):
                        _, _, u_ref = lp_reference(B, d, lo, hi, w)
                        print(json.dumps({"k": k, "i": i, "tag": tag, "c_ours": c_ours, "c_ref": c_ref,
                                          "e_ours": e_ours, "e_ref": e_ref,
                                          "e_of_ref_u": float(np.abs(B @ u_ref - d).sum()),
                                          "iters": r["iterations"]}), file=sys.stderr)
                    if tag == "":
                        verdicts_lp = e_ref <= 1e-9 * max(1.0, np.linalg.norm(d))
                        lp_agree += (r["reached"] == "true") == verdicts_lp == att
            # AMS volume.
            ams = json.loads(run(common + ["--ams", "--format", "json", "--method", "pinv",
                                           "--samples", "2000"]))
            vol = ams["ams"]["volume"]
            det = zonotope_volume(B, lo, hi)
            worst["vol_det_rel"] = max(worst["vol_det_rel"], abs(vol - det) / det)
            if n <= 12:
                pts = np.array([B @ np.where(bits, hi, lo)
                                for bits in itertools.product([False, True], repeat=n)])
                hull = ConvexHull(pts)
                worst["vol_hull_rel"] = max(worst["vol_hull_rel"], abs(vol - hull.volume) / hull.volume)
                if mc_checks < 100 and m == 3:
                    mc_checks += 1
                    N = 20000
                    box_lo, box_hi = pts.min(0), pts.max(0)
                    x = rng.uniform(box_lo, box_hi, (N, m))
                    inside = np.all(x @ hull.equations[:, :m].T + hull.equations[:, m] <= 1e-12, axis=1)
                    P = np.linalg.pinv(B)
                    uu = x[inside] @ P.T
                    ok = np.all((uu >= lo - 1e-12) & (uu <= hi + 1e-12), axis=1)
                    f = ok.mean()
                    se = np.sqrt(f * (1 - f) / inside.sum())
                    exact = ams["pinv_fraction_exact"]
                    pin = inside.mean()
                    vmc = np.prod(box_hi - box_lo) * pin
                    vse = np.prod(box_hi - box_lo) * np.sqrt(pin * (1 - pin) / N)
                    sig = max(abs(f - exact) / max(se, 1e-12), abs(vmc - vol) / vse)
                    mc_worst_sigma = max(mc_worst_sigma, sig)
                    mc_fail += sig > 4
            if (k + 1) % 100 == 0:
                print(f"{k + 1} problems", file=sys.stderr)
    summary = {
        "problems": count,
        "demands": verdicts,
        "attainability_agree": int(agree),
        "lp_reached_agree": int(lp_agree),
        "worst": {k: float(v) for k, v in worst.items()},
        "mc_checks": mc_checks,
        "mc_outside_4_sigma": int(mc_fail),
        "mc_worst_sigma": float(mc_worst_sigma),
    }
    print(json.dumps(summary, indent=2))
    ok = (agree == verdicts and worst["direct_in"] < 1e-9 and worst["pinv"] < 1e-9
          and worst["clip"] < 1e-9 and worst["cgi"] < 1e-9 and worst["vol_det_rel"] < 1e-9
          and worst["vol_hull_rel"] < 1e-9 and mc_fail <= 1 and lp_agree == verdicts
          and all(worst[k] < 1e-9 for k in ["lp_error", "lp_control", "lp_error_w", "lp_control_w"]))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
