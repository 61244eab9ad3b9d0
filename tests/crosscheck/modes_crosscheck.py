#!/usr/bin/env python3
"""Cross-check phugoid's eigen-solver against numpy (LAPACK dgeev) and python-control.

Random stable and unstable 4x4, 5x5 and 9x9 matrices (entries spanning several orders of
magnitude, as aircraft matrices do, plus the book's A-4, M2-F2 and ch. 12 matrices) are fed
to `cargo run --release --example modes_dump`; every root must agree with numpy's to 1e-9
relative (|λ_ours − λ_numpy| <= 1e-9 · max(|λ_numpy|, 1e-6 ‖A‖)), matched one-to-one.

Not part of `cargo test`. Usage (from the crate root):
    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy control
    /tmp/venv/bin/python tests/crosscheck/modes_crosscheck.py [--count 300] [--seed 1]
"""
import argparse
import json
import pathlib
import subprocess
import sys

import numpy as np

try:
    import control  # noqa: F401  (python-control: poles of the same A as a second opinion)
except ImportError:  # pragma: no cover
    control = None

ROOT = pathlib.Path(__file__).resolve().parents[2]

BOOK = {
    "A-4 longitudinal (Durham 10.1.1)": [
        [-1.52e-2, -2.26, 0, -32.2], [-3.16e-4, -0.877, 0.998, 0],
        [1.08e-4, -9.47, -1.46, 0], [0, 0, 1, 0]],
    "A-4 lateral (Durham 10.2.1)": [
        [-0.248, 0, -1, 0.072], [-23.0, -1.68, 0.808, 0],
        [13.5, -0.0356, -0.589, 0], [0, 1, 0, 0]],
    "M2-F2 (Durham 12.35)": [
        [-0.4183, 0, -1.0, 0.0919], [-115.0, -0.885, 1.18, 0],
        [8.50, 0.136, -0.794, 0], [0, 1.0, 0, 0]],
    "relaxed stability (Durham ch. 12 problem 1)": [
        [-1.93e-2, 8.82, -0.575, -32.2], [-2.54e-4, -1.02, 0.905, 0],
        [2.95e-12, 0.822, -1.08, 0], [0, 0, 1, 0]],
}


def random_matrix(rng, n, kind):
    """Random matrix with entries of mixed magnitude; `stable` shifts all roots left,
    `unstable` puts at least one root in the right half plane."""
    scale = 10.0 ** rng.uniform(-3, 2, size=(n, n))
    a = rng.standard_normal((n, n)) * scale
    ev = np.linalg.eigvals(a)
    if kind == "stable":
        a -= (max(ev.real) + rng.uniform(0.01, 1.0)) * np.eye(n)
    elif kind == "unstable" and max(ev.real) <= 0:
        a += (-max(ev.real) + rng.uniform(0.01, 1.0)) * np.eye(n)
    return a


def match(ours, ref, tol_abs):
    """Greedy one-to-one matching; returns the worst relative error."""
    ours = list(ours)
    worst = 0.0
    for r in sorted(ref, key=lambda z: -abs(z)):
        k = min(range(len(ours)), key=lambda i: abs(ours[i] - r))
        err = abs(ours[k] - r) / max(abs(r), tol_abs)
        worst = max(worst, err)
        ours.pop(k)
    return worst


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--count", type=int, default=300, help="matrices per size and kind")
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()
    rng = np.random.default_rng(args.seed)
    cases = [(name, np.array(a, dtype=float)) for name, a in BOOK.items()]
    for n in (4, 5, 9):
        for kind in ("stable", "unstable"):
            cases += [(f"random {n}x{n} {kind}", random_matrix(rng, n, kind))
                      for _ in range(args.count)]
    payload = json.dumps([a.tolist() for _, a in cases])
    subprocess.run(["cargo", "build", "--release", "--quiet", "--example", "modes_dump"],
                   cwd=ROOT, check=True)
    out = subprocess.run([str(ROOT / "target/release/examples/modes_dump")], input=payload,
                         capture_output=True, text=True, cwd=ROOT, check=True).stdout
    results = [json.loads(line) for line in out.splitlines()]
    assert len(results) == len(cases), "one line per matrix"
    groups = {}
    failures = 0
    for (name, a), res in zip(cases, results):
        group = name if not name.startswith("random") else name
        g = groups.setdefault(group, {"n": 0, "worst": 0.0, "residual": 0.0, "ctrl": 0.0})
        g["n"] += 1
        if "error" in res:
            failures += 1
            print(f"FAIL {name}: {res['error']}")
            continue
        ours = [complex(re, im) for re, im in res["values"]]
        ref = np.linalg.eigvals(a)
        tol_abs = 1e-6 * np.linalg.norm(a, np.inf)
        err = match(ours, ref, tol_abs)
        g["worst"] = max(g["worst"], err)
        g["residual"] = max(g["residual"], res["residual"])
        if control is not None:
            poles = control.ss(a, np.zeros((len(a), 1)), np.zeros((1, len(a))), 0).poles()
            g["ctrl"] = max(g["ctrl"], match(ours, poles, tol_abs))
        if err > 1e-9:
            failures += 1
            print(f"FAIL {name}: relative error {err:.3e}")
    print(f"numpy {np.__version__}, python-control "
          f"{control.__version__ if control else 'not installed'}")
    print(f"{'case':48s} {'count':>5s} {'worst rel err (numpy)':>22s} "
          f"{'(control)':>10s} {'worst residual':>15s}")
    for name, g in groups.items():
        print(f"{name:48s} {g['n']:5d} {g['worst']:22.2e} {g['ctrl']:10.2e} "
              f"{g['residual']:15.2e}")
    print("PASS" if failures == 0 else f"FAILED: {failures}")
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
