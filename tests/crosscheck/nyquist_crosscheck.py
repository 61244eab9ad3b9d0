#!/usr/bin/env python3
"""Cross-check the Nyquist columns of `phugoid transfer --margins` (issue #14 item 4).

Random SISO loops L = k c(sI - A)^-1 b (n = 1..10; a third with an integrator, a third with
open-loop right-half-plane poles, a third with a lightly damped pair), random k of both
signs. For each: phugoid's `stability` (P, Z, N, stable) from `--format json` against
  * Z from numpy: eigenvalues of A - k b c with Re > 0;
  * P from numpy: eigenvalues of A with Re > 0;
  * N from python-control: `control.nyquist_response(k*G).count` (clockwise encirclements of
    -1, with the contour indented around imaginary-axis poles);
and the Nyquist criterion Z = N + P. Marginal loops (a closed-loop pole within 1e-6 of the
axis) are skipped.

Not needed by `cargo test`. From the repository root after `cargo build --release`:

    /work/venv/bin/python tests/crosscheck/nyquist_crosscheck.py [--count 300]
"""
import json
import os
import random
import subprocess
import sys
import tempfile
import warnings

import control
import numpy as np

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")


def system(rng):
    n = rng.randint(1, 10)
    A = np.array([[rng.gauss(0, 1) for _ in range(n)] for _ in range(n)])
    kind = rng.choice(["integrator", "unstable", "resonance"])
    # Shift the spectrum left, then put back what the case wants.
    A -= (np.max(np.linalg.eigvals(A).real) + rng.uniform(0.1, 1.0)) * np.eye(n)
    if kind == "integrator" and n >= 2:
        A[:, 0] = 0.0  # x1 drives nothing: a pole at the origin
    elif kind == "unstable":
        A += rng.uniform(0.2, 1.5) * np.eye(n)
    elif kind == "resonance" and n >= 2:
        w = rng.uniform(0.5, 5.0)
        A[:2, :] = 0.0
        A[:, :2] = 0.0
        A[0, 1] = 1.0
        A[1, 0] = -w * w
        A[1, 1] = -2 * rng.uniform(1e-3, 0.05) * w
        A[1, 2:] = [rng.gauss(0, 0.3) for _ in range(n - 2)]
    b = np.array([rng.gauss(0, 1) for _ in range(n)])
    c = np.array([rng.gauss(0, 1) for _ in range(n)])
    return A, b, c


def main():
    count = int(sys.argv[sys.argv.index("--count") + 1]) if "--count" in sys.argv else 300
    rng = random.Random(20261216)
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "loop.toml")
    done = skipped = bad_z = bad_p = bad_n = bad_criterion = 0
    while done + skipped < count:
        A, b, c = system(rng)
        n = len(b)
        k = rng.choice([-1, 1]) * 10 ** rng.uniform(-1.5, 1.5)
        cl = np.linalg.eigvals(A - k * np.outer(b, c))
        ol = np.linalg.eigvals(A)
        nonzero = ol[np.abs(ol) > 1e-9]
        if np.min(np.abs(cl.real)) < 1e-6 or (len(nonzero) and np.min(np.abs(nonzero.real)) < 1e-6):
            skipped += 1
            continue
        rows = lambda M: "[" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in M) + "]"
        # State-space files have no C yet, so the loop is taken on the first state after the
        # change of variables x' = T x, T = [c; e_2; ...; e_n], that makes y = c x that state.
        T = np.eye(n)
        T[0, :] = c
        if abs(np.linalg.det(T)) < 1e-3:
            skipped += 1
            continue
        At = T @ A @ np.linalg.inv(T)
        bt = T @ b
        with open(path, "w") as fh:
            fh.write('name = "loop"\nunits = "si"\n[state_space.sys]\n')
            fh.write("states = [" + ", ".join(f'"x{i}"' for i in range(n)) + "]\n")
            fh.write("state_units = [" + ", ".join('"1"' for _ in range(n)) + "]\n")
            fh.write('inputs = ["u"]\ninput_units = ["1"]\n')
            fh.write(f"A = {rows(At)}\nB = {rows(bt.reshape(n, 1))}\n")
        res = subprocess.run(
            [PHUGOID, "transfer", path, "--input", "u", "--output", "x0", "--margins",
             "--loop-gain", repr(k), "--format", "json"],
            capture_output=True, text=True)
        if res.returncode != 0:
            # A loop with no crossover at all still reports; a failure is a finding.
            print(f"phugoid failed: {res.stderr.strip()[:200]}")
            bad_criterion += 1
            done += 1
            continue
        doc = json.loads(res.stdout)
        st = doc["models"][0]["margins"][0]["stability"]
        z = int(np.sum(cl.real > 0))
        p = int(np.sum(ol.real > 1e-9))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            G = control.ss(A, b.reshape(n, 1), c.reshape(1, n), 0)
            nref = int(control.nyquist_response(k * G).count)
        bad_z += st["closed_loop_unstable"] != z
        bad_p += st["open_loop_unstable"] != p
        bad_n += st["encirclements"] != nref
        bad_criterion += not st["agrees"]
        done += 1
    print(f"{done} random loops (n = 1..10; integrators, unstable open loops, resonances), {skipped} marginal or singular skipped")
    print(f"Z disagreements with numpy: {bad_z}; P disagreements: {bad_p}")
    print(f"N disagreements with control.nyquist_response: {bad_n}; Z != N + P in phugoid: {bad_criterion}")
    ok = bad_z == 0 and bad_p == 0 and bad_criterion == 0
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
