#!/usr/bin/env python3
"""Cross-check phugoid's lateral-directional low-order equivalent-system fit (issue #21)
with an independent fit by scipy.optimize.least_squares of the same cost.

The A-4's lateral model (the SI matrices of `phugoid linearize --units si`, states
[beta, p, r, phi]) with the yaw damper rudder = K s/(s + 1/T_w) r + ref, K = -1, T_w = 1 s
(Durham's u = K y + r, positive feedback; the washout tau s/(tau s + 1) of phugoid's
`washout(1)`) is closed here with numpy (state [beta, p, r, phi, w], w the washout's lag
state: w' = (r - w)/T_w, output r - w). Its p/aileron and beta/rudder are evaluated as
C (jw I - A)^-1 B on 50 log-spaced frequencies over 0.1-10 rad/s. The fitted forms are

    p/da    = K_phi s (s^2 + 2 zeta_phi w_phi s + w_phi^2) e^(-tau_p s) / D(s)
    beta/dr = K_beta (s + a1)(s + a2)(s - 22.32...) e^(-tau_beta s) / D(s)
    D(s)    = (s + 1/T_S)(s + 1/T_R)(s^2 + 2 zeta_d w_d s + w_d^2)

the zero beyond the band (the airframe's beta/rudder zero at +22.32, from Y_dr) held at the
airframe's value, the two in-band zeros a1, a2 fitted (phugoid's rule). Cost: the mismatch
M = (20/n) sum[dG_dB^2 + 0.01745 dPhi_deg^2] per response, dPhi the wrapped phase of H/L,
summed: least_squares on (dG, sqrt(k) dPhi), 'trf' with phugoid's bounds, tolerances
1e-15, all four gain-sign pairs, from phugoid's starts (the Dutch-roll pair with each stable
real pole but the smallest as the roll, the smallest as the spiral). Prints every start's
cost and the best parameters (10 significant digits). Not needed by `cargo test`; from the
crate root after `cargo build --release`:

    /work/venv/bin/python tests/crosscheck/loes_lateral.py [path/to/phugoid]
"""
import csv
import io
import pathlib
import subprocess
import sys

import numpy as np
import scipy.signal
from scipy.optimize import least_squares

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXE = ROOT / "target" / "release" / "phugoid"
K_PHASE = 0.01745
K_YD = -1.0
T_W = 1.0
STATES = ["beta", "p", "r", "phi"]


def phugoid(*args):
    exe = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else EXE
    out = subprocess.run([str(exe), *args], cwd=ROOT, check=True, capture_output=True, text=True)
    return list(csv.DictReader(io.StringIO(out.stdout)))


def plant():
    rows = phugoid("linearize", "aircraft/a4-skyhawk.toml", "--units", "si", "--format", "csv")
    a = np.zeros((4, 4))
    b = np.zeros((4, 2))
    for r in rows:
        if r["model"] != "lateral":
            continue
        i = STATES.index(r["row"])
        if r["matrix"] == "A":
            a[i, STATES.index(r["column"])] = float(r["value"])
        else:
            b[i, ["aileron", "rudder"].index(r["column"])] = float(r["value"])
    return a, b


def closed_loop(a, b):
    acl = np.zeros((5, 5))
    acl[:4, :4] = a
    acl[4, 2] = 1.0 / T_W
    acl[4, 4] = -1.0 / T_W
    c = np.zeros(5)
    c[2], c[4] = 1.0, -1.0  # washout output r - w
    acl[:4, :] += K_YD * np.outer(b[:, 1], c)
    bcl = np.zeros((5, 2))
    bcl[:4, :] = b
    return acl, bcl


def zeros(a, b, c):
    num, _ = scipy.signal.ss2tf(a, b.reshape(-1, 1), c.reshape(1, -1), np.zeros((1, 1)))
    num = np.trim_zeros(np.where(abs(num[0]) < 1e-12 * abs(num[0]).max(), 0.0, num[0]), "f")
    return np.roots(num)


def main():
    a, b = plant()
    z_air = zeros(a, b[:, 1], np.eye(4)[0])
    far = [z.real for z in z_air if abs(z) > 10.0]
    near = sorted([-z.real for z in z_air if abs(z) <= 10.0], key=abs, reverse=True)
    acl, bcl = closed_loop(a, b)
    w = np.logspace(-1, 1, 50)
    s = 1j * w
    eye = np.eye(5)
    cp, cb = eye[1], eye[0]
    h = [np.array([cp @ np.linalg.solve(si * eye - acl, bcl[:, 0]) for si in s]),
         np.array([cb @ np.linalg.solve(si * eye - acl, bcl[:, 1]) for si in s])]
    lam = np.linalg.eigvals(acl)
    dr = [x for x in lam if x.imag > 0 and 0.1 <= abs(x) <= 10]
    reals = sorted([-x.real for x in lam if x.imag == 0 and abs(x) > 0], key=abs)
    spiral, rolls = reals[0], [r for r in reals[1:] if 0 < r <= 100][:3]
    zp = [z for z in zeros(acl, bcl[:, 0], cp) if z.imag > 0]

    def resid(x, signs):
        wd, zd, ar, as_, kp, wp, zp_, tp, kb, tb, a1, a2 = x
        d = (s + ar) * (s + as_) * (s * s + 2 * zd * wd * s + wd * wd)
        lp = signs[0] * 10 ** (kp / 20) * s * (s * s + 2 * zp_ * wp * s + wp * wp) / d
        lb = signs[1] * 10 ** (kb / 20) * (s + a1) * (s + a2) * (s - far[0]) / d
        out = []
        for hh, ll, tau in [(h[0], lp, tp), (h[1], lb, tb)]:
            r = hh / ll
            out.append(20 * np.log10(np.abs(r)))
            ph = np.degrees(np.angle(r)) + np.degrees(w * tau)
            out.append(np.sqrt(K_PHASE) * ((ph + 180) % 360 - 180))
        return np.concatenate(out)

    lo = [0.01, -0.9, 0.001, -10, -400, 0.01, -0.9, 0, -400, 0, -100, -100]
    hi = [100, 10, 100, 10, 400, 100, 10, 1, 400, 1, 100, 100]
    n = len(w)
    best = None
    for x0d in dr:
        wd, zd = abs(x0d), -x0d.real / abs(x0d)
        if zp:
            z = min(zp, key=lambda z: abs(abs(z) - wd))
            wp, zp0 = abs(z), -z.real / abs(z)
        else:
            wp, zp0 = wd, zd
        for roll in rolls:
            for signs in [(1, 1), (1, -1), (-1, 1), (-1, -1)]:
                x0 = [wd, zd, roll, spiral, 0.0, wp, zp0, 0.0, 0.0, 0.0, near[0], near[1]]
                r0 = resid(x0, signs)
                x0[4] = np.mean(r0[:n])
                x0[8] = np.mean(r0[2 * n:3 * n])
                sol = least_squares(resid, x0, args=(signs,), bounds=(lo, hi), method="trf",
                                    ftol=1e-15, xtol=1e-15, gtol=1e-15, max_nfev=20000)
                m = 20 / n * 2 * sol.cost
                print(f"start roll {roll:.4f}, signs {signs}: M = {m:.10g}, 1/T_R = {sol.x[2]:.6g}")
                if best is None or sol.cost < best[0].cost:
                    best = (sol, signs)
    sol, signs = best
    x = sol.x
    r = resid(x, signs)
    mp = 20 / n * np.sum(r[:2 * n] ** 2)
    mb = 20 / n * np.sum(r[2 * n:] ** 2)
    print(f"closed-loop eigenvalues {np.round(np.sort_complex(lam), 6)}; held zero {far[0]:.10g}")
    names = ["wn_d", "zeta_d", "one_over_t_r", "one_over_t_s", "k_phi", "wn_phi", "zeta_phi",
             "tau_p_s", "k_beta", "tau_beta_s", "one_over_t_beta1", "one_over_t_beta2"]
    for i, name in enumerate(names):
        v = x[i]
        if name == "k_phi":
            v = signs[0] * 10 ** (v / 20)
        if name == "k_beta":
            v = signs[1] * 10 ** (v / 20)
        print(f"{name} = {v:.10g}")
    print(f"mismatch_p = {mp:.10g}")
    print(f"mismatch_beta = {mb:.10g}")
    print(f"mismatch = {mp + mb:.10g}")
    print(f"status {sol.status}: {sol.message} ({sol.nfev} evaluations)")


if __name__ == "__main__":
    main()
