#!/usr/bin/env python3
"""Cross-check `phugoid inversion` (Durham §13.2, issue #16) on random systems.

For N random (A, B) with n states and m inputs, m of the states controlled with random
bandwidths w_i, this script writes a state-space aircraft file, runs
`phugoid inversion FILE --controlled ... --bandwidth ... --format json`, and checks,
independently of phugoid's algebra:

  * the closed loop is A + B K, B G with K = -B1^-1 (A1 + W P1), G = B1^-1 W (numpy);
  * from phugoid's closed-loop (A, B), python-control's transfer function x1_i/x1c_j is
    w_i/(s + w_i) for i = j and 0 otherwise (evaluated at test frequencies, relative error);
  * the zero-dynamics eigenvalues equal numpy's eigenvalues of A22 - B2 B1^-1 A12.

Usage: /work/venv/bin/python tests/crosscheck/inversion_crosscheck.py [PHUGOID] [N]
"""
import json
import os
import subprocess
import sys
import tempfile

import control
import numpy as np

PHUGOID = sys.argv[1] if len(sys.argv) > 1 else "target/release/phugoid"
N = int(sys.argv[2]) if len(sys.argv) > 2 else 200
rng = np.random.default_rng(16)


def toml_matrix(m):
    return "[\n" + "".join("    [" + ", ".join(repr(float(v)) for v in row) + "],\n" for row in m) + "]"


def one(tmp, k):
    n = int(rng.integers(2, 8))
    m = int(rng.integers(1, n + 1))
    a = rng.normal(size=(n, n))
    b = rng.normal(size=(n, m))
    ctrl = sorted(rng.choice(n, size=m, replace=False).tolist())
    w = rng.uniform(0.2, 5.0, size=m)
    names = [f"x{i}" for i in range(n)]
    path = os.path.join(tmp, f"sys{k}.toml")
    with open(path, "w") as f:
        f.write(f'name = "random {k}"\nunits = "si"\n[state_space.random]\n')
        f.write("states = [" + ", ".join(f'"{s}"' for s in names) + "]\n")
        f.write("state_units = [" + ", ".join('"1"' for _ in names) + "]\n")
        f.write("inputs = [" + ", ".join(f'"u{j}"' for j in range(m)) + "]\n")
        f.write("input_units = [" + ", ".join('"1"' for _ in range(m)) + "]\n")
        f.write(f"A = {toml_matrix(a)}\nB = {toml_matrix(b)}\n")
    args = [PHUGOID, "inversion", path, "--controlled", ",".join(names[i] for i in ctrl),
            "--bandwidth", ",".join(f"{names[i]}={repr(float(wi))}" for i, wi in zip(ctrl, w)),
            "--format", "json"]
    out = subprocess.run(args, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"phugoid failed on {path}: {out.stderr}")
    d = json.loads(out.stdout)
    acl = np.array(d["closed_loop"]["A"])
    bcl = np.array(d["closed_loop"]["B"])
    # numpy's own inversion.
    b1 = b[ctrl]
    b1i = np.linalg.inv(b1)
    p1 = np.zeros((m, n))
    p1[range(m), ctrl] = 1.0
    k_ = -b1i @ (a[ctrl] + np.diag(w) @ p1)
    g = b1i @ np.diag(w)
    scale = max(1.0, np.abs(a).max(), np.abs(b @ k_).max())
    err_a = np.abs(acl - (a + b @ k_)).max() / scale
    err_b = np.abs(bcl - b @ g).max() / max(1.0, np.abs(b @ g).max())
    # Transfer x1_i / x1c_j from phugoid's closed loop, by python-control.
    sys_ = control.ss(acl, bcl, np.eye(n)[ctrl], np.zeros((m, m)))
    err_tf = 0.0
    for s in (0.3j, 1.0j, 4.0j, 0.5 + 2.0j):
        h = sys_(s)
        want = np.diag(w / (s + w))
        err_tf = max(err_tf, np.abs(h - want).max() / np.abs(want).max())
    # Zero dynamics.
    others = [i for i in range(n) if i not in ctrl]
    err_zd = 0.0
    if others:
        azd = a[np.ix_(others, others)] - b[others] @ b1i @ a[np.ix_(ctrl, others)]
        ours = np.array([complex(r["re"], r["im"]) for r in d["zero_dynamics_modes"]["eigenvalues"]])
        theirs = np.linalg.eigvals(azd)
        # Match greedily (the sets are small).
        left = list(theirs)
        for z in ours:
            j = int(np.argmin([abs(z - t) for t in left]))
            err_zd = max(err_zd, abs(z - left[j]) / max(1.0, abs(left[j])))
            left.pop(j)
    cond = np.linalg.cond(b1)
    return err_a, err_b, err_tf, err_zd, cond


def main():
    worst = np.zeros(4)
    conds = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(N):
            e = one(tmp, k)
            worst = np.maximum(worst, e[:4])
            conds.append(e[4])
    print(f"{N} random systems (n = 2..7 states, m = 1..n controlled), cond(B1) up to {max(conds):.3g}")
    print(f"  closed-loop A vs numpy A + B K (relative): {worst[0]:.2e}")
    print(f"  closed-loop B vs numpy B G (relative):     {worst[1]:.2e}")
    print(f"  x1_i/x1c_j vs w_i/(s + w_i) delta_ij:      {worst[2]:.2e}")
    print(f"  zero-dynamics eigenvalues vs numpy:        {worst[3]:.2e}")
    ok = worst[0] < 1e-9 and worst[1] < 1e-9 and worst[2] < 1e-8 and worst[3] < 1e-7
    print("PASS" if ok else "FAIL")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
