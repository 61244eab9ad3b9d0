#!/usr/bin/env python3
"""Cross-check `phugoid design --place` against scipy.signal.place_poles (issue #15).

Random plants (n = 2..12 states, m = 1..3 inputs, m <= n, entries N(0, 1)) and random
distinct requested poles (real parts in [-5, -0.1], about half of them in complex pairs
with imaginary parts in [0.2, 3]). phugoid's gain K (`--format json`, u = -K x) is checked
independently of phugoid's eigenvalue code: numpy's eigenvalues of A - B K against the
requested poles, matched one to one (Hungarian assignment), relative error
|achieved - requested| / |requested| <= 1e-8. scipy's place_poles (KNV0 for real poles, YT
when a pair is complex; its gain may differ from ours for m > 1, the poles may not) is run
on the same plant and its achieved poles are measured the same way. A case so
ill-conditioned that no placement can be checked to 1e-8 (the first-order bound eps |A - BK| max s_j/|lambda_j|,
s_j the eigenvalue condition numbers, above 1e-9) and where scipy misses 1e-8 as well is
listed with both errors and the bound; phugoid refusing a placement (exit 1, "miss the
requested poles" beyond 1e-6) is accepted only where scipy misses 1e-8 too.

Not needed by `cargo test`. From the repository root after `cargo build --release`:

    /work/venv/bin/python tests/crosscheck/place_crosscheck.py [--count 200]
"""
import json
import os
import random
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.signal import place_poles

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")


def pole_error(achieved, requested):
    d = np.abs(np.subtract.outer(requested, achieved)) / np.abs(requested)[:, None]
    r, c = linear_sum_assignment(d)
    return d[r, c].max()


def bound(F):
    """First-order bound of the relative error with which any backward-stable eigensolver
    returns the eigenvalues of F: eps |F| max_j s_j / |lambda_j|, s_j the condition number
    of eigenvalue j (|x_j| |y_j| / |y_j^H x_j|, Wilkinson)."""
    lam, V = np.linalg.eig(F)
    W = np.linalg.inv(V)
    s = np.linalg.norm(V, axis=0) * np.linalg.norm(W, axis=1)
    return np.finfo(float).eps * np.linalg.norm(F) * np.max(s / np.abs(lam))


def fmt(p):
    return repr(float(p.real)) if p.imag == 0 else f"{float(p.real)!r}{float(p.imag):+.17g}j"


def main():
    count = int(sys.argv[sys.argv.index("--count") + 1]) if "--count" in sys.argv else 200
    rng = random.Random(1517)
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "plant.toml")
    worst = worst_scipy = worst_ratio = 0.0
    methods = {}
    hard = []
    for case in range(count):
        n = rng.randint(2, 12)
        m = min(rng.randint(1, 3), n)
        A = np.array([[rng.gauss(0, 1) for _ in range(n)] for _ in range(n)])
        B = np.array([[rng.gauss(0, 1) for _ in range(m)] for _ in range(n)])
        poles = []
        while len(poles) < n:
            re = -rng.uniform(0.1, 5.0)
            if n - len(poles) >= 2 and rng.random() < 0.5:
                im = rng.uniform(0.2, 3.0)
                poles += [complex(re, im), complex(re, -im)]
            else:
                poles.append(complex(re, 0.0))
        poles = np.array(poles)
        with open(path, "w") as fh:
            fh.write('name = "random"\nunits = "si"\n[state_space.p]\n')
            fh.write("states = [" + ", ".join(f'"x{i}"' for i in range(n)) + "]\n")
            fh.write("state_units = [" + ", ".join('"1"' for _ in range(n)) + "]\n")
            fh.write("inputs = [" + ", ".join(f'"u{i}"' for i in range(m)) + "]\n")
            fh.write("input_units = [" + ", ".join('"1"' for _ in range(m)) + "]\n")
            fh.write("A = [" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in A) + "]\n")
            fh.write("B = [" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in B) + "]\n")
        args = [PHUGOID, "design", path, "--place", "--poles",
                ",".join(fmt(p) for p in poles), "--format", "json"]
        res = subprocess.run(args, capture_output=True, text=True)
        fsf = place_poles(A, B, poles)
        Ks = fsf.gain_matrix
        theirs = pole_error(np.linalg.eigvals(A - B @ Ks), poles)
        kappa_s = bound(A - B @ Ks)
        if res.returncode != 0:
            # phugoid refuses (exit 1) a placement it cannot reach to 1e-6: acceptable
            # only where the problem is ill-conditioned for scipy too.
            if res.returncode == 1 and "miss the requested" in res.stderr \
                    and theirs > 1e-8:
                hard.append((case, n, m, float("nan"), theirs, kappa_s))
                continue
            raise RuntimeError(f"case {case} (n {n}, m {m}): {res.stderr} "
                               f"(scipy {theirs:.2e}, bound {kappa_s:.1e})")
        doc = json.loads(res.stdout)["place"]
        methods[doc["method"]] = methods.get(doc["method"], 0) + 1
        K = np.array(doc["gain"])
        ours = pole_error(np.linalg.eigvals(A - B @ K), poles)
        kappa = bound(A - B @ K)
        if ours > 1e-8:
            if kappa > 1e-9 and theirs > 1e-8:
                hard.append((case, n, m, ours, theirs, kappa))
                continue
            raise AssertionError(
                f"case {case} (n {n}, m {m}): pole error {ours:.2e} "
                f"(scipy {theirs:.2e}, verification bound {kappa:.1e})")
        worst = max(worst, ours)
        worst_scipy = max(worst_scipy, theirs)
        worst_ratio = max(worst_ratio, ours / max(theirs, 1e-300))
    print(f"{count} random plants (n 2..12, m 1..3); methods {methods}")
    print(f"worst relative pole error: phugoid {worst:.2e}, scipy.signal.place_poles "
          f"{worst_scipy:.2e} (tolerance 1e-8)")
    print(f"  (largest ratio of phugoid's pole error to scipy's on one plant: {worst_ratio:.1e})")
    for case, n, m, ours, theirs, kappa in hard:
        print(f"  ill-conditioned case {case}: n {n}, m {m}, phugoid {ours:.2e}, "
              f"scipy {theirs:.2e}, verification bound {kappa:.1e}")


if __name__ == "__main__":
    main()
