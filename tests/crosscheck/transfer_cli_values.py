#!/usr/bin/env python3
"""Values pinned by tests/suite/transfer_cli.rs::bode_margins_and_response_values, from
python-control/scipy on the A-4's longitudinal model as `phugoid linearize` prints it
(aircraft/a4-skyhawk.toml, Durham App. A): θ/δe Bode at three frequencies, the phase
margin of the loop −1·θ/δe, and the step response of θ and γ = θ − α to δe = −1°.

Run from the repository root after `cargo build --release`:
    /work/venv/bin/python tests/crosscheck/transfer_cli_values.py
"""
import csv
import io
import math
import os
import subprocess

import control
import numpy as np
from scipy.linalg import expm

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")


def linear_model():
    out = subprocess.run([PHUGOID, "linearize", "aircraft/a4-skyhawk.toml", "--format", "csv"],
                         capture_output=True, text=True, check=True).stdout
    a, b = np.zeros((4, 4)), np.zeros((4, 1))
    states = ["u", "alpha", "q", "theta"]
    for r in csv.DictReader(io.StringIO(out)):
        if r["model"] != "longitudinal":
            continue
        i = states.index(r["row"])
        if r["matrix"] == "A":
            a[i, states.index(r["column"])] = float(r["value"])
        elif r["matrix"] == "B" and r["column"] == "elevator":
            b[i, 0] = float(r["value"])
    return a, b


def main():
    a, b = linear_model()
    c_theta = np.array([[0, 0, 0, 1.0]])
    sys = control.ss(a, b, c_theta, [[0.0]])
    for w in [0.01, 1.0, 100.0]:
        g = control.evalfr(sys, 1j * w)
        print(f"bode w={w}: mag_db={20*math.log10(abs(g)):.10f} "
              f"phase_deg(wrapped)={math.degrees(np.angle(g)):.10f}")
    gm, pm, wcg, wcp = control.margin(-1.0 * sys)
    print(f"margins loop -1: pm={pm:.10f} deg at wc={wcp:.10f} rad/s, gm={gm}")
    # Step δe = −1° (rad), exact ZOH of a constant input: x(t) = ∫ e^{Aτ} dτ B u.
    u = -math.radians(1.0)
    for t in [0.5, 1.0]:
        m = np.zeros((5, 5))
        m[:4, :4], m[:4, 4:] = a * t, b * t
        x = expm(m)[:4, 4] * u
        print(f"step t={t}: theta_rad={x[3]:.12f} gamma_rad={x[3]-x[1]:.12f}")


if __name__ == "__main__":
    main()
