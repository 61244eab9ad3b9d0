#!/usr/bin/env python3
"""Peer of benches/allocation.rs: scipy on the same problems (b_ij = sin(0.37 k^2 + 1.1 k +
0.3), limits +-0.5, demands (0.4, -0.3, 0.2) inside and (4, -3, 2) outside the attainable
set): `lsq_linear` (bvls and trf) on the WLS objective [sqrt(gamma) B; I] u ~ [sqrt(gamma) d;
0], `linprog` (HiGHS) for the attainability scale max c s.t. B u = c d, numpy `pinv @ d`
(pinv precomputed, as phugoid's), two `linprog` calls for the two-stage LP allocation
(min |Bu - d|_1, then min |u|_1 at that error), and scipy ConvexHull of the 2^n vertices for the AMS of a
3 x 12 B (2^20 vertices for 3 x 20 is out of reach). Timed with timeit, best of 7 repeats.
Run from the repository root: /work/venv/bin/python benches/compare/allocation_peer.py
"""
import itertools
import json
import timeit

import numpy as np
from scipy.optimize import linprog, lsq_linear
from scipy.spatial import ConvexHull


def problem(n):
    return np.array([[np.sin(0.37 * (i * n + j) ** 2 + 1.1 * (i * n + j) + 0.3) for j in range(n)] for i in range(3)])


def best(f, number):
    return min(timeit.repeat(f, number=number, repeat=7)) / number


B = problem(10)
lo, hi = -0.5 * np.ones(10), 0.5 * np.ones(10)
P = np.linalg.pinv(B)
gamma = 1e6
A = np.vstack([np.sqrt(gamma) * B, np.eye(10)])
out = {}
for which, d in enumerate([np.array([0.4, -0.3, 0.2]), np.array([4.0, -3.0, 2.0])]):
    b = np.concatenate([np.sqrt(gamma) * d, np.zeros(10)])
    out[f"numpy_pinv_matvec[{which}]"] = best(lambda: P @ d, 20000)
    out[f"lsq_linear_bvls[{which}]"] = best(lambda: lsq_linear(A, b, bounds=(lo, hi), method="bvls"), 200)
    out[f"lsq_linear_trf[{which}]"] = best(lambda: lsq_linear(A, b, bounds=(lo, hi)), 50)
    c = np.zeros(11)
    c[-1] = -1
    aeq = np.hstack([B, -d[:, None]])
    out[f"linprog_scale[{which}]"] = best(
        lambda: linprog(c, A_eq=aeq, b_eq=np.zeros(3), bounds=list(zip(lo, hi)) + [(0, None)]), 50)
    # The two-stage LP of Method::Lp: min |Bu - d|_1, then min |u|_1 at that error (HiGHS).
    eye, z = np.eye(3), np.zeros
    a1 = np.block([[B, -eye], [-B, -eye]])
    c1 = np.concatenate([np.zeros(10), np.ones(3)])
    a2 = np.block([[B, -eye, z((3, 10))], [-B, -eye, z((3, 10))],
                   [np.eye(10), z((10, 3)), -np.eye(10)], [-np.eye(10), z((10, 3)), -np.eye(10)],
                   [z((1, 10)), np.ones((1, 3)), z((1, 10))]])
    c2 = np.concatenate([np.zeros(13), np.ones(10)])
    bounds = list(zip(lo, hi)) + [(0, None)] * 3

    def two_stage():
        e = linprog(c1, A_ub=a1, b_ub=np.concatenate([d, -d]), bounds=bounds).fun
        b2 = np.concatenate([d, -d, np.zeros(20), [e]])
        return linprog(c2, A_ub=a2, b_ub=b2, bounds=bounds + [(0, None)] * 10).fun

    out[f"linprog_two_stage_lp[{which}]"] = best(two_stage, 20)
B12 = problem(12)


def hull():
    pts = np.array([B12 @ np.where(bits, 0.5, -0.5) for bits in itertools.product([False, True], repeat=12)])
    return ConvexHull(pts).volume


out["convexhull_ams_3x12"] = best(hull, 3)
print(json.dumps({k: f"{v * 1e6:.2f} us" for k, v in out.items()}, indent=1))
