#!/usr/bin/env python3
"""Peer of benches/design.rs `a4_place_4_states_2_inputs`: scipy.signal.place_poles on the
A-4 longitudinal model (4 states, throttle and elevator) at -2 +- 2j, -0.5, -0.1, timed with
timeit (single-threaded BLAS). Run from the repository root after `cargo build --release`:
OMP_NUM_THREADS=1 /work/venv/bin/python benches/compare/place_peer.py
"""
import json
import os
import subprocess
import timeit

import numpy as np
import scipy
from scipy.signal import place_poles

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")
lin = json.loads(subprocess.run(
    [PHUGOID, "linearize", "aircraft/a4-skyhawk.toml", "--format", "json"],
    capture_output=True, text=True, check=True).stdout)
m = lin["models"][0]
A, B = np.array(m["A"]), np.array(m["B"])
poles = np.array([-2 + 2j, -2 - 2j, -0.5, -0.1])


def work():
    return place_poles(A, B, poles).gain_matrix


K = work()
err = np.max(np.abs(np.sort_complex(np.linalg.eigvals(A - B @ K)) - np.sort_complex(poles)))
n = 500
t = timeit.timeit(work, number=n) / n
print(f"scipy {scipy.__version__}: place_poles, "
      f"4 states, 2 inputs: {t * 1e6:.1f} us per call (pole error {err:.1e})")
