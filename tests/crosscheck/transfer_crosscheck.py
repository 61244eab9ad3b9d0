#!/usr/bin/env python3
"""Cross-check phugoid's transfer functions against python-control (and scipy).

Random single-input single-output systems (A with entries spanning five orders of magnitude,
as aircraft matrices do; dense b, c; some with feedthrough d, some with c orthogonal to
b, A b, ... so that the relative degree is 2 or 3; every A shifted to be stable) plus every
input/state channel of the book's A-4 and M2-F2 matrices are fed to
`cargo run --release --example transfer_dump`. For each system:

* ss2tf: numerator and denominator coefficients, compared norm-wise:
  max_k |ours_k − ref_k| <= TOL · max_k |ref_k| (python-control's slycot-less ss2tf, which
  is scipy.signal.ss2tf, leaves rounding noise such as 1e-14 in structurally zero
  coefficients; a norm-wise comparison is the meaningful one);
* zeros: python-control's `zeros()` (see `reference_zeros` for its spurious roots of
  rounding noise when the relative degree exceeds 1) and, independently, the finite
  generalized eigenvalues of the system pencil by LAPACK's QZ; matched one-to-one,
  |z − z_ref| <= TOL · max(|z_ref|, max |λ(A)|), zeros beyond 1e4 max |λ(A)| (numerically infinite) ignored. python-control's zeros
  are roots of its ss2tf polynomial and lose accuracy at close zeros, so they are held
  to ZEROS_PC_TOL = 1e-6; the QZ zeros to TOL;
* DC gain: control.dcgain, relative TOL;
* frequency response g(jω) on 60 log-spaced frequencies: |g − g_ref| <= TOL · |g_ref|;
* step response on a uniform grid: control.step_response (ZOH-exact for a step),
  max |y − y_ref| <= TOL · max |y_ref|.

TOL = 1e-8. Not part of `cargo test`. Usage (from the crate root):
    python3 -m venv /tmp/venv-tf && /tmp/venv-tf/bin/pip install numpy scipy control
    /tmp/venv-tf/bin/python tests/crosscheck/transfer_crosscheck.py [--count 500] [--seed 1]
"""
import argparse
import json
import pathlib
import subprocess
import sys

import numpy as np
import control

ROOT = pathlib.Path(__file__).resolve().parents[2]
TOL = 1e-8
ZEROS_PC_TOL = 1e-6

BOOK = {
    "A-4 longitudinal": (
        [[-1.52e-2, -2.26, 0, -32.2], [-3.16e-4, -0.877, 0.998, 0],
         [1.08e-4, -9.47, -1.46, 0], [0, 0, 1, 0]],
        [[20.5, 0], [0, -1.66e-4], [0, -12.8], [0, 0]]),
    "A-4 lateral": (
        [[-0.248, 0, -1, 0.072], [-23.0, -1.68, 0.808, 0],
         [13.5, -0.0356, -0.589, 0], [0, 1, 0, 0]],
        [[0, 0.0429], [17.4, -21.9], [4.26, 0.884], [0, 0]]),
    "M2-F2": (
        [[-0.4183, 0, -1.0, 0.0919], [-115.0, -0.885, 1.18, 0],
         [8.50, 0.136, -0.794, 0], [0, 1.0, 0, 0]],
        [[0.0214, 0.0306], [13.0, 9.0], [-2.17, -5.13], [0, 0]]),
}


def random_system(rng, n, kind):
    scale = 10.0 ** rng.uniform(-2, 2, size=(n, n))
    a = rng.standard_normal((n, n)) * scale
    ev = np.linalg.eigvals(a)
    a -= (max(ev.real) + rng.uniform(0.05, 1.0) * max(1.0, np.abs(ev).max() * 0.1)) * np.eye(n)
    b = rng.standard_normal(n) * 10.0 ** rng.uniform(-1, 1)
    c = rng.standard_normal(n) * 10.0 ** rng.uniform(-1, 1)
    d = 0.0
    if kind == "feedthrough":
        d = rng.standard_normal()
    elif kind.startswith("reldeg"):
        k = int(kind[-1])  # make c orthogonal to b, A b, ..., A^{k-2} b
        krylov = np.column_stack([np.linalg.matrix_power(a, j) @ b for j in range(k - 1)])
        q, _ = np.linalg.qr(krylov)
        c = c - q @ (q.T @ c)
    return a, b, c, d


def systems(count, seed):
    rng = np.random.default_rng(seed)
    out = []
    for name, (a, bmat) in BOOK.items():
        a = np.array(a, float)
        bmat = np.array(bmat, float)
        for j in range(bmat.shape[1]):
            for i in range(a.shape[0]):
                c = np.zeros(a.shape[0])
                c[i] = 1.0
                out.append((f"{name} x{i + 1}/u{j + 1}", a, bmat[:, j], c, 0.0))
    kinds = ["dense", "feedthrough", "reldeg2", "reldeg3"]
    for k in range(count):
        n = int(rng.integers(2, 9))
        kind = kinds[k % len(kinds)]
        if kind == "reldeg3" and n < 3:
            kind = "reldeg2"
        a, b, c, d = random_system(rng, n, kind)
        out.append((f"random {k} n={n} {kind}", a, b, c, d))
    return out


def norm_rel(x, y):
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    m = max(len(x), len(y))
    x = np.concatenate([np.zeros(m - len(x)), x])
    y = np.concatenate([np.zeros(m - len(y)), y])
    return np.abs(x - y).max() / max(np.abs(y).max(), 1e-300)


def match_roots(ours, ref, scale):
    """One-to-one greedy matching of the finite zeros; error relative to max(|z|, scale).
    Zeros beyond 1e4 scale on either side are numerically infinite — roots of a leading
    coefficient at rounding level, which QZ reports as finite (near ε^(-1/(r-1)) scale)
    when c A^k b is 1e-17 instead of 0 — and are left out."""
    far = 1e4 * scale
    ours = [complex(*z) for z in ours if abs(complex(*z)) < far]
    ref = [z for z in ref if abs(z) < far]
    if len(ours) != len(ref):
        return float("inf")
    worst = 0.0
    for z in sorted(ref, key=abs):
        j = min(range(len(ours)), key=lambda k: abs(ours[k] - z))
        w = ours.pop(j)
        worst = max(worst, abs(w - z) / max(abs(z), scale))
    return worst


def relative_degree(a, b, c, d):
    """Relative degree from the Markov parameters c A^k b computed directly by numpy
    (|c A^k b| <= 1e-10 ‖c‖ ‖A‖^k ‖b‖ counts as zero); None if g ≡ 0."""
    if d != 0.0:
        return 0
    v = b.copy()
    na, nb, nc = np.linalg.norm(a, 2), np.linalg.norm(b), np.linalg.norm(c)
    for k in range(a.shape[0]):
        if abs(c @ v) > 1e-10 * nc * na ** k * nb:
            return k + 1
        v = a @ v
    return None


def reference_zeros(sys_, num, r):
    """python-control's zeros, except when the relative degree r exceeds 1: its
    (slycot-less) ss2tf numerator then has r − 1 leading coefficients of rounding noise
    and zeros() reports roots of that noise near 1/eps; the trailing n − r + 1
    coefficients of python-control's own numerator are rooted instead."""
    n = sys_.nstates
    if r is None:
        return np.array([])
    if r <= 1:
        return control.zeros(sys_)
    num = np.concatenate([np.zeros(max(0, n + 1 - len(num))), num])
    return np.roots(num[len(num) - (n - r + 1):])


def pencil_zeros(a, b, c, d, r):
    """The n − r finite generalized eigenvalues of smallest magnitude of the system pencil
    [A b; c d] − s [I 0; 0 0] by LAPACK's QZ (scipy.linalg.eigvals): a reference
    independent of both ss2tf and our deflation (QZ reports rounding-level c A^k b as
    large finite eigenvalues; r from the Markov parameters says how many are real)."""
    import scipy.linalg
    n = a.shape[0]
    if r is None:
        return np.array([])
    m = np.zeros((n + 1, n + 1))
    m[:n, :n] = a
    m[:n, n] = b
    m[n, :n] = c
    m[n, n] = d
    e = np.zeros((n + 1, n + 1))
    e[:n, :n] = np.eye(n)
    alpha, beta = scipy.linalg.eigvals(m, e, homogeneous_eigvals=True)
    keep = np.abs(beta) > 1e-14 * np.abs(alpha)
    z = alpha[keep] / beta[keep]
    return np.array(sorted(z, key=abs)[: n - r])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=500)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    cases = systems(args.count, args.seed)
    payload = []
    refs = []
    for name, a, b, c, d in cases:
        ev = np.linalg.eigvals(a)
        wlo = max(min(abs(ev[abs(ev) > 0]).min() / 10, 1e-4), 1e-6) if np.any(abs(ev) > 0) else 1e-3
        whi = max(abs(ev).max() * 10, 1.0)
        freqs = np.logspace(np.log10(wlo), np.log10(whi), 60)
        slowest = min(abs(ev.real[ev.real < 0])) if np.any(ev.real < 0) else 1.0
        dt = min(0.1 / abs(ev).max(), 0.5 / slowest) if abs(ev).max() > 0 else 0.01
        steps = 400
        payload.append({"a": a.tolist(), "b": b.tolist(), "c": c.tolist(), "d": d,
                        "freqs": freqs.tolist(), "dt": dt, "steps": steps})
        refs.append((freqs, dt, steps))
    proc = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "--example", "transfer_dump"],
        input=json.dumps(payload), capture_output=True, text=True, cwd=ROOT, check=True)
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == len(cases), (len(lines), len(cases), proc.stderr)
    worst = {"num": 0.0, "den": 0.0, "zeros": 0.0, "zeros_qz": 0.0, "dcgain": 0.0,
             "freq": 0.0, "step": 0.0}
    where = {k: "" for k in worst}
    failures = 0
    for (name, a, b, c, d), (freqs, dt, steps), line in zip(cases, refs, lines):
        ours = json.loads(line)
        if "error" in ours:
            print(f"FAIL {name}: phugoid error {ours['error']}")
            failures += 1
            continue
        sys_ = control.ss(a, b.reshape(-1, 1), c.reshape(1, -1), [[d]])
        tf = control.ss2tf(sys_)
        num = np.array(tf.num[0][0], float)
        den = np.array(tf.den[0][0], float)
        scale = max(np.abs(np.linalg.eigvals(a)).max(), 1e-12)
        r = relative_degree(a, b, c, d)
        errs = {
            "num": norm_rel(ours["num"], num),
            "den": norm_rel(ours["den"], den),
            "zeros": match_roots(ours["zeros"], reference_zeros(sys_, num, r), scale),
            "zeros_qz": match_roots(ours["zeros"], pencil_zeros(a, b, c, d, r), scale),
        }
        dc = float(np.real(control.dcgain(sys_)))
        g_ref = np.array([sys_(1j * w) for w in freqs]).reshape(-1)
        ours_dc = ours["dc_gain"]
        if ours_dc == 0.0:
            # A structural zero at s = 0 (phugoid snaps it exactly): python-control's dcgain
            # is then rounding noise; it must be negligible against the response's size.
            errs["dcgain"] = abs(dc) / max(np.abs(g_ref).max(), 1e-300) * 1e-2
        else:
            errs["dcgain"] = abs(ours_dc - dc) / max(abs(dc), 1e-300)
        g = np.array([complex(*x) for x in ours["g"]])
        errs["freq"] = (np.abs(g - g_ref) / np.maximum(np.abs(g_ref), 1e-300)).max()
        t = np.arange(steps + 1) * dt
        _, y_ref = control.step_response(sys_, t)
        y_ref = np.asarray(y_ref).reshape(-1)
        y = np.array(ours["step"])
        errs["step"] = np.abs(y - y_ref).max() / max(np.abs(y_ref).max(), 1e-300)
        bad = [k for k, e in errs.items() if not e <= (ZEROS_PC_TOL if k == "zeros" else TOL)]
        for k, e in errs.items():
            if e > worst[k]:
                worst[k], where[k] = e, name
        if bad:
            failures += 1
            print(f"FAIL {name}: " + ", ".join(f"{k} {errs[k]:.2e}" for k in bad))
    print(f"{len(cases)} systems ({len(cases) - args.count} book channels), tolerance {TOL:g}")
    for k in worst:
        print(f"  worst {k:7s} {worst[k]:.2e}  ({where[k]})")
    print(f"python-control {control.__version__}, numpy {np.__version__}")
    if failures:
        print(f"{failures} failures")
        sys.exit(1)
    print("all agree")


if __name__ == "__main__":
    main()
