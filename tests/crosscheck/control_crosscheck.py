#!/usr/bin/env python3
"""Cross-check `--feedback`/`--actuator` closed loops against python-control's `feedback`.

Random plants (n = 2..12 states, 2 inputs, every state an output), laws of two to four
paths u_i += k F(s) x_j with F from {1, washout, lag, lead_lag, pi, second_order, notch,
tf, Padé delay}, first-order actuators on some inputs, and (in a third of the cases, written
as a `[control_law]` law file) an interconnect u1 += g u0, in Durham's convention
u = K y + r (positive feedback). phugoid's closed loop comes from `phugoid linearize FILE
--feedback ... --actuator ... --format json` (or `--law LAWFILE`); python-control's from
control.feedback(P * Act * H, K, sign=+1) with P = ss(A, B, I, 0), Act = diag of
1/(tau s + 1) (or 1), H = (I - G)^-1 the interconnect, K the MIMO transfer-function gain
matrix; the Padé reference is control.pade. Realizations
differ, so the comparison is of what does not depend on them: the closed-loop poles
(matched, relative error) and the frequency response from r to x at 5 frequencies.

Not needed by `cargo test`. From the repository root after `cargo build --release`:

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy control
    /tmp/venv/bin/python tests/crosscheck/control_crosscheck.py [--count 200]
"""
import json
import os
import random
import subprocess
import sys
import tempfile

import control
import numpy as np

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")


def filt(rng):
    kind = rng.choice(["none", "washout", "lag", "lead_lag", "pi", "second_order", "notch", "tf", "delay"])
    t1 = round(10 ** rng.uniform(-1, 0.7), 3)
    t2 = round(10 ** rng.uniform(-1.5, 0), 3)
    if kind == "none":
        return "", ([1.0], [1.0])
    if kind == "washout":
        return f"*washout({t1}s)", ([t1, 0.0], [t1, 1.0])
    if kind == "lag":
        return f"*lag({t1}s)", ([1.0], [t1, 1.0])
    if kind == "lead_lag":
        return f"*lead_lag({t1}s,{t2}s)", ([t1, 1.0], [t2, 1.0])
    if kind == "second_order":
        w, z = round(10 ** rng.uniform(0, 1.5), 3), round(rng.uniform(0.1, 1.2), 3)
        return f"*second_order({w}rad/s, {z})", ([w * w], [1.0, 2 * z * w, w * w])
    if kind == "notch":
        w, zz, zp = round(10 ** rng.uniform(0, 1.5), 3), round(rng.uniform(0.0, 0.2), 3), round(rng.uniform(0.3, 1.0), 3)
        return f"*notch({w}, {zz}, {zp})", ([1.0, 2 * zz * w, w * w], [1.0, 2 * zp * w, w * w])
    if kind == "tf":
        num = [round(rng.uniform(-2, 2), 3) for _ in range(rng.randint(1, 3))]
        den = [1.0] + [round(rng.uniform(0.5, 4), 3) for _ in range(max(len(num) - 1, rng.randint(1, 3)))]
        fmt = lambda c: "[" + ", ".join(repr(v) for v in c) + "]"
        return f"*tf({fmt(num)}, {fmt(den)})", (num, den)
    if kind == "delay":
        order = rng.randint(1, 6)
        num, den = control.pade(t2, order)
        return f"*delay({t2}s, {order})", (list(num), list(den))
    return f"*pi({t1}s)", ([t1, 1.0], [t1, 0.0])


def main():
    count = int(sys.argv[sys.argv.index("--count") + 1]) if "--count" in sys.argv else 200
    rng = random.Random(1216)
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "plant.toml")
    worst_pole = worst_freq = 0.0
    for case in range(count):
        n = rng.randint(2, 12)
        A = np.array([[rng.gauss(0, 1) for _ in range(n)] for _ in range(n)]) - 2.0 * np.eye(n)
        B = np.array([[rng.gauss(0, 1) for _ in range(2)] for _ in range(n)])
        states = [f"x{i}" for i in range(n)]
        with open(path, "w") as fh:
            fh.write('name = "random"\nunits = "si"\n[state_space.p]\n')
            fh.write("states = [" + ", ".join(f'"{s}"' for s in states) + "]\n")
            fh.write("state_units = [" + ", ".join('"1"' for _ in states) + "]\n")
            fh.write('inputs = ["u0", "u1"]\ninput_units = ["1", "1"]\n')
            fh.write("A = [" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in A) + "]\n")
            fh.write("B = [" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in B) + "]\n")
        paths = []
        args = [PHUGOID, "linearize", path, "--format", "json"]
        as_file = rng.random() < 1 / 3
        lines, act_lines = [], []
        for _ in range(rng.randint(2, 4)):
            i = rng.randint(0, 1)
            j = rng.randint(0, n - 1)
            k = round(rng.uniform(-1.5, 1.5), 3)
            text, (num, den) = filt(rng)
            lines.append(f"u{i} = {k}*x{j}{text}")
            paths.append((i, j, k, num, den))
        act = []
        for i in range(2):
            if rng.random() < 0.5:
                tau = round(10 ** rng.uniform(-2, -0.5), 4)
                act_lines.append((i, tau))
                act.append(control.tf([1.0], [tau, 1.0]))
            else:
                act.append(control.tf([1.0], [1.0]))
        gear = round(rng.uniform(-1, 1), 3) if as_file else 0.0
        if as_file:
            law = os.path.join(tmp, "law.toml")
            with open(law, "w") as fh:
                fh.write("[control_law.c]\nfeedback = [" + ", ".join(f'"{l}"' for l in lines) + "]\n")
                fh.write(f'interconnect = ["u1 = {gear}*u0"]\n')
                for i, tau in act_lines:
                    fh.write(f"[control_law.c.actuator.u{i}]\ntime_constant = {tau}\n")
            args += ["--law", law]
        else:
            for l in lines:
                args += ["--feedback", l]
            for i, tau in act_lines:
                args += ["--actuator", f"u{i}={tau}s"]
        res = subprocess.run(args, capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"case {case}: {res.stderr}")
        doc = json.loads(res.stdout)
        Acl = np.array(doc["models"][0]["A"])
        Bcl = np.array(doc["models"][0]["B"])
        P = control.ss(A, B, np.eye(n), np.zeros((n, 2)))
        Act = control.append(*[control.tf2ss(a) for a in act])
        # K(s) = sum over paths of e_i k F(s) e_j^T, assembled block-diagonally from SISO
        # realizations (python-control's MIMO tf2ss needs slycot).
        blocks = [control.tf2ss(control.tf(num, den)) for (_, _, _, num, den) in paths]
        nk = sum(b.A.shape[0] for b in blocks)
        AK = np.zeros((nk, nk)); BK = np.zeros((nk, n)); CK = np.zeros((2, nk)); DK = np.zeros((2, n))
        o = 0
        for (i, j, k, _, _), b in zip(paths, blocks):
            q = b.A.shape[0]
            AK[o:o + q, o:o + q] = b.A
            BK[o:o + q, j] = b.B[:, 0]
            CK[i, o:o + q] = k * b.C[0, :]
            DK[i, j] += k * b.D[0, 0]
            o += q
        Kss = control.ss(AK, BK, CK, DK) if nk else control.ss([], [], [], DK)
        H = control.ss([], [], [], np.array([[1.0, 0.0], [gear, 1.0]]))
        cl = control.feedback(P * Act * H, Kss, sign=1)
        ours = np.sort_complex(np.linalg.eigvals(Acl))
        ref = np.sort_complex(np.linalg.eigvals(cl.A))
        # python-control's realization may carry extra (cancelling) states: match each of
        # ours to the nearest reference pole.
        for p in ours:
            d = np.min(np.abs(ref - p)) / max(1.0, abs(p))
            worst_pole = max(worst_pole, d)
        for w in [0.01, 0.3, 1.0, 3.0, 30.0]:
            s = 1j * w
            g_ours = np.linalg.solve(s * np.eye(Acl.shape[0]) - Acl, Bcl)[:n, :]
            g_ref = cl(s)
            rel = np.max(np.abs(g_ours - g_ref)) / max(1.0, np.max(np.abs(g_ref)))
            worst_freq = max(worst_freq, rel)
    print(f"{count} random closed loops (n = 2..12, 2-4 paths, nine filter kinds, actuators, interconnects)")
    print(f"worst closed-loop pole difference (relative): {worst_pole:.2e}")
    print(f"worst frequency-response difference r -> x (relative): {worst_freq:.2e}")
    ok = worst_pole < 1e-8 and worst_freq < 1e-10
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
