#!/usr/bin/env python3
"""Peer of benches/root_locus.rs: python-control's `root_locus_map` on the A-4 pitch loop
(elevator -> q, full longitudinal model) at the same 2,000 gains from 0 to 2, timed with
timeit. Durham's u = k q + r is positive feedback and root_locus_map draws 1 + k G = 0, so it
is given -G. Run from the repository root after `cargo build --release`:
/work/venv/bin/python benches/compare/root_locus_peer.py
"""
import json
import os
import subprocess
import timeit

import control
import numpy as np

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")
lin = json.loads(subprocess.run(
    [PHUGOID, "linearize", "aircraft/a4-skyhawk.toml", "--format", "json"],
    capture_output=True, text=True, check=True).stdout)
m = lin["models"][0]
A, B = np.array(m["A"]), np.array(m["B"])
names = [s["name"] for s in m["states"]]
inputs = [s["name"] for s in m["inputs"]]
e, q = inputs.index("elevator"), names.index("q")
G = control.ss(A, B[:, [e]], np.eye(4)[[q], :], np.zeros((1, 1)))
gains = np.linspace(0.0, 2.0, 2000)


def work():
    return control.root_locus_map(-G, gains=gains)


n = 20
t = timeit.timeit(work, number=n) / n
print(f"python-control {control.__version__}: root_locus_map, 2000 gains: {t * 1e3:.1f} ms per call")
