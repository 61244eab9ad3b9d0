#!/usr/bin/env python3
"""Peer of benches/design.rs: scipy.linalg.solve_continuous_are on the A-4 longitudinal model
(4 states, throttle and elevator), Q = I, R = I, plus K = R^-1 B' X, timed with timeit
(single-threaded BLAS). Run from the repository root after `cargo build --release`:
OMP_NUM_THREADS=1 /work/venv/bin/python benches/compare/lqr_peer.py
"""
import json
import os
import subprocess
import timeit

import numpy as np
import scipy
from scipy.linalg import solve_continuous_are

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")
lin = json.loads(subprocess.run(
    [PHUGOID, "linearize", "aircraft/a4-skyhawk.toml", "--format", "json"],
    capture_output=True, text=True, check=True).stdout)
m = lin["models"][0]
A, B = np.array(m["A"]), np.array(m["B"])
Q, R = np.eye(A.shape[0]), np.eye(B.shape[1])


def work():
    X = solve_continuous_are(A, B, Q, R)
    return np.linalg.solve(R, B.T @ X)


n = 2000
t = timeit.timeit(work, number=n) / n
print(f"scipy {scipy.__version__}: solve_continuous_are + K, 4 states: {t * 1e6:.1f} us per call")
