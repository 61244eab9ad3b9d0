#!/usr/bin/env python3
"""Values pinned by tests/suite/transfer_cli.rs::pitch_attitude_bandwidth_values: the
MIL-STD-1797A pitch-attitude bandwidth and phase delay of θ/δe of the A-4 (aircraft/
a4-skyhawk.toml, Durham App. A), bare and with the pitch damper δe = 0.222 q through a
0.05 s actuator (Durham §12.2.2), computed here independently of phugoid's polynomial
method: python-control's frequency response on a dense log grid (20,000 points per decade),
numpy's unwrap, and scipy's brentq on the interpolated crossings.

The phase is taken with the sign (and the multiple of 360°) that puts it in (−180°, 0°] at
the start frequency 3 ω_phugoid, as phugoid does (a trailing-edge-down elevator lowers the
nose: θ/δe is taken with the sign −1).

Run from the repository root after `cargo build --release`:
    /work/venv/bin/python tests/crosscheck/bandwidth.py
"""
import csv
import io
import math
import os
import subprocess

import control
import numpy as np
from scipy.optimize import brentq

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


def damped(a, b, kq=0.222, tau=0.05):
    """x' = [A b; kq/τ e_q  −1/τ] with the actuator state δe; the input is the command."""
    n = a.shape[0]
    acl = np.zeros((n + 1, n + 1))
    acl[:n, :n] = a
    acl[:n, n] = b[:, 0]
    acl[n, 2] = kq / tau
    acl[n, n] = -1.0 / tau
    bcl = np.zeros((n + 1, 1))
    bcl[n, 0] = 1.0 / tau
    return acl, bcl


def criterion(a, b, theta_index=3):
    c = np.zeros((1, a.shape[0]))
    c[0, theta_index] = 1.0
    sys = control.ss(a, b, c, [[0.0]])
    ev = np.linalg.eigvals(a)
    phugoid = min(abs(z) for z in ev if abs(z.imag) > 0)
    start = 3.0 * phugoid
    w = np.logspace(math.log10(start), 3, 80_000)
    mag, phase, _ = control.frequency_response(sys, w)
    mag, phase = np.asarray(mag).ravel(), np.unwrap(np.asarray(phase).ravel())
    deg = np.degrees(phase)
    deg += -180.0 * math.ceil(deg[0] / 180.0)
    db = 20 * np.log10(mag)

    def at(values, x):
        return np.interp(math.log(x), np.log(w), values)

    def first(values, target, lo=0, hi=None):
        hi = len(w) if hi is None else hi
        for k in range(lo, hi - 1):
            if (values[k] - target) * (values[k + 1] - target) <= 0:
                return brentq(lambda x: at(values, x) - target, w[k], w[k + 1], xtol=1e-14)
        return None

    def last_below(values, target, w_hi):
        k_hi = int(np.searchsorted(w, w_hi))
        found = None
        for k in range(0, k_hi - 1):
            if (values[k] - target) * (values[k + 1] - target) <= 0:
                found = brentq(lambda x: at(values, x) - target, w[k], w[k + 1], xtol=1e-14)
        return found

    w180 = first(deg, -180.0)
    wp = first(deg, -135.0)
    out = {"start": start, "w180": w180, "w_bw_phase": wp}
    if w180:
        g180 = at(db, w180)
        wg = last_below(db, g180 + 6.0, w180)
        phi2 = at(deg, 2 * w180)
        out.update(g180=g180, w_bw_gain=wg, phase_2w180=phi2,
                   tau_p=-math.radians(phi2 + 180.0) / (2 * w180))
    return out


def main():
    a, b = linear_model()
    print("bare:", criterion(a, b))
    acl, bcl = damped(a, b)
    print("damper + 0.05 s actuator:", criterion(acl, bcl))


if __name__ == "__main__":
    main()
