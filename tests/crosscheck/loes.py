#!/usr/bin/env python3
"""Cross-check phugoid's low-order equivalent-system fit (issue #21) with an independent
fit by scipy.optimize.least_squares of the same cost.

The A-4 of Durham's running example (the SI matrices of `phugoid linearize --units si`,
V = Z_alpha/Z_w from `--derivatives`) with the pitch damper elevator = 0.222 q (§12.2.2)
and a first-order elevator actuator 1/(0.05 s + 1) (20 rad/s) is closed here with numpy
(state [u, alpha, q, theta, delta_e], reference r into the actuator). Its q/r and n_z/r
(n_z = V (q - alpha_dot)/g) are evaluated as C (jw I - A)^-1 B on 50 log-spaced
frequencies over 0.1-10 rad/s. The fitted forms are

    q/r  = K_theta (s + 1/T_theta2) e^(-tau_theta s) F_q(s) / (s^2 + 2 zeta w s + w^2)
    nz/r = K_n e^(-tau_n s) F_n(s) / (s^2 + 2 zeta w s + w^2)

with F = prod(s - z_low)/prod(s - lambda_ph): the phugoid pair of the closed loop and the
two smallest zeros of each response within 3 |lambda_ph| held fixed (phugoid's rule). The
cost is the mismatch M = (20/n) sum[dG_dB^2 + 0.01745 dPhi_deg^2] per response, dPhi the
phase of H/L wrapped to +-180 deg, summed over q and n_z: least_squares on the residual
vector (dG, sqrt(k) dPhi), method 'trf' with bounds, tolerances 1e-15, both gain signs
tried. Prints the parameters (10 significant digits), the mismatches and the time of one
fit. Not needed by `cargo test`; from the crate root after `cargo build --release`:

    /work/venv/bin/python tests/crosscheck/loes.py
"""
import csv
import io
import pathlib
import subprocess
import sys
import time

import numpy as np
import scipy.signal
from scipy.optimize import least_squares

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXE = ROOT / "target" / "release" / "phugoid"
K_PHASE = 0.01745
G0 = 9.80665
TAU_ACT = 0.05
K_Q = 0.222


def phugoid(*args):
    exe = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else EXE
    out = subprocess.run([str(exe), *args], cwd=ROOT, check=True, capture_output=True, text=True)
    return list(csv.DictReader(io.StringIO(out.stdout)))


def plant():
    rows = phugoid("linearize", "aircraft/a4-skyhawk.toml", "--units", "si", "--format", "csv")
    states = ["u", "alpha", "q", "theta"]
    a = np.zeros((4, 4))
    b = np.zeros(4)
    for r in rows:
        if r["model"] != "longitudinal":
            continue
        i = states.index(r["row"])
        if r["matrix"] == "A":
            a[i, states.index(r["column"])] = float(r["value"])
        elif r["column"] == "elevator":
            b[i] = float(r["value"])
    d = phugoid("linearize", "aircraft/a4-skyhawk.toml", "--derivatives", "--units", "si",
                "--format", "csv")[0]
    v = float(d["z_alpha_n"]) / float(d["z_w_n_s_m"])
    return a, b, v


def closed_loop(a, b, v):
    n = 5
    acl = np.zeros((n, n))
    acl[:4, :4] = a
    acl[:4, 4] = b
    acl[4, 2] = K_Q / TAU_ACT
    acl[4, 4] = -1.0 / TAU_ACT
    bcl = np.zeros(n)
    bcl[4] = 1.0 / TAU_ACT
    cq = np.zeros(n)
    cq[2] = 1.0
    cnz = v / G0 * (cq - acl[1, :])
    dnz = -v / G0 * bcl[1]
    return acl, bcl, cq, cnz, dnz


def main():
    a, b, v = plant()
    acl, bcl, cq, cnz, dnz = closed_loop(a, b, v)
    w = np.logspace(-1, 1, 50)
    s = 1j * w
    eye = np.eye(len(bcl))
    xs = np.array([np.linalg.solve(si * eye - acl, bcl) for si in s])
    h = [xs @ cq, xs @ cnz + dnz]
    lam = np.linalg.eigvals(acl)
    ph = sorted(lam, key=abs)[:2]
    ph_max = max(abs(p) for p in ph)
    fixed = []
    for c, d in [(cq, 0.0), (cnz, dnz)]:
        num, _ = scipy.signal.ss2tf(acl, bcl.reshape(-1, 1), c.reshape(1, -1), np.array([[d]]))
        num = np.trim_zeros(num[0], "f")
        z = np.roots(num)
        low = sorted([zz for zz in z if abs(zz) <= 3 * ph_max], key=abs)[:2]
        f = np.ones_like(s)
        for zz in low:
            f = f * (s - zz)
        for p in ph:
            f = f / (s - p)
        fixed.append(f)
    sp = [x for x in lam if x.imag > 0 and abs(x) > 3 * ph_max][0]
    w0, z0 = abs(sp), -sp.real / abs(sp)

    def resid(x, signs):
        wn, zeta, kq, a_, tq, kn, tn = x
        den = s * s + 2 * zeta * wn * s + wn * wn
        forms = [signs[0] * 10 ** (kq / 20) * (s + a_) / den * fixed[0] * np.exp(-s * tq),
                 signs[1] * 10 ** (kn / 20) / den * fixed[1] * np.exp(-s * tn)]
        out = []
        for hh, ll in zip(h, forms):
            r = hh / ll
            out.append(20 * np.log10(np.abs(r)))
            out.append(np.sqrt(K_PHASE) * np.degrees(np.angle(r)))
        return np.concatenate(out)

    lo = [0.01, -0.9, -400, 0.001, 0.0, -400, 0.0]
    hi = [100, 10, 400, 100, 1.0, 400, 1.0]
    best = None
    t0 = time.perf_counter()
    for signs in [(1, 1), (1, -1), (-1, 1), (-1, -1)]:
        x0 = [w0, z0, 20.0, 0.81, 0.02, 0.0, 0.02]
        # gains at the start: mean dB difference
        r0 = resid(x0[:2] + [0.0, 0.81, 0.02, 0.0, 0.02], signs)
        n = len(w)
        x0[2] = np.mean(r0[:n])
        x0[5] = np.mean(r0[2 * n:3 * n])
        sol = least_squares(resid, x0, args=(signs,), bounds=(lo, hi), method="trf",
                            ftol=1e-15, xtol=1e-15, gtol=1e-15, max_nfev=10000)
        if best is None or sol.cost < best[0].cost:
            best = (sol, signs)
    elapsed = time.perf_counter() - t0
    sol, signs = best
    x = sol.x
    r = resid(x, signs)
    n = len(w)
    mq = 20 / n * np.sum(r[:2 * n] ** 2)
    mn = 20 / n * np.sum(r[2 * n:] ** 2)
    print(f"V = {v:.10g} m/s; phugoid {ph[0]:.6g}; short period start {sp:.6g}")
    print(f"wn_sp = {x[0]:.10g}")
    print(f"zeta_sp = {x[1]:.10g}")
    print(f"k_theta = {signs[0] * 10 ** (x[2] / 20):.10g}")
    print(f"one_over_t_theta2 = {x[3]:.10g}")
    print(f"tau_theta_s = {x[4]:.10g}")
    print(f"k_n = {signs[1] * 10 ** (x[5] / 20):.10g}")
    print(f"tau_n_s = {x[6]:.10g}")
    print(f"mismatch_q = {mq:.10g}")
    print(f"mismatch_nz = {mn:.10g}")
    print(f"mismatch = {mq + mn:.10g}")
    print(f"status {sol.status}: {sol.message} ({sol.nfev} evaluations)")
    # Timing: one fit from the eigenvalue start with the chosen signs, best of 5.
    times = []
    for _ in range(5):
        t1 = time.perf_counter()
        x0 = [w0, z0, x[2], 0.81, 0.02, x[5], 0.02]
        least_squares(resid, x0, args=(signs,), bounds=(lo, hi), method="trf",
                      ftol=1e-15, xtol=1e-15, gtol=1e-15, max_nfev=10000)
        times.append(time.perf_counter() - t1)
    print(f"time: one least_squares fit {min(times) * 1e3:.2f} ms (best of 5); "
          f"four sign starts {elapsed * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
