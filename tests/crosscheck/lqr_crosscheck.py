#!/usr/bin/env python3
"""Cross-check `phugoid design --lqr` against scipy.linalg.solve_continuous_are (issue #15).

Random plants (n = 2..12 states, m = 1..3 inputs), diagonal Q > 0 and R > 0 given by state
and input names. phugoid's Riccati solution X and gain K (`--format json`) against scipy's
X and K = R^-1 B' X, relative Frobenius error: 1e-9, or, where the equation is so
ill-conditioned (nearly uncontrollable random single-input plants) that no two solvers can
agree to 1e-9, within 10 kappa eps (kappa the CARE condition number, Byers 1985); those
cases are listed with both residuals |A'X + XA - XGX + Q|/|Q|.

Not needed by `cargo test`. From the repository root after `cargo build`:

    /work/venv/bin/python tests/crosscheck/lqr_crosscheck.py [--count 200]
"""
import json
import os
import random
import subprocess
import sys
import tempfile

import numpy as np
from scipy.linalg import solve_continuous_are

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")


def main():
    count = int(sys.argv[sys.argv.index("--count") + 1]) if "--count" in sys.argv else 200
    rng = random.Random(1516)
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "plant.toml")
    worst_x = worst_k = worst_res = worst_ratio = 0.0
    n_cond = 0
    for case in range(count):
        n = rng.randint(2, 12)
        m = rng.randint(1, 3)
        A = np.array([[rng.gauss(0, 1) for _ in range(n)] for _ in range(n)])
        B = np.array([[rng.gauss(0, 1) for _ in range(m)] for _ in range(n)])
        qd = [10 ** rng.uniform(-2, 2) for _ in range(n)]
        rd = [10 ** rng.uniform(-2, 2) for _ in range(m)]
        with open(path, "w") as fh:
            fh.write('name = "random"\nunits = "si"\n[state_space.p]\n')
            fh.write("states = [" + ", ".join(f'"x{i}"' for i in range(n)) + "]\n")
            fh.write("state_units = [" + ", ".join('"1"' for _ in range(n)) + "]\n")
            fh.write("inputs = [" + ", ".join(f'"u{i}"' for i in range(m)) + "]\n")
            fh.write("input_units = [" + ", ".join('"1"' for _ in range(m)) + "]\n")
            fh.write("A = [" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in A) + "]\n")
            fh.write("B = [" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in B) + "]\n")
        args = [PHUGOID, "design", path, "--lqr",
                "--q", ",".join(f"x{i}={w!r}" for i, w in enumerate(qd)),
                "--r", ",".join(f"u{i}={w!r}" for i, w in enumerate(rd)),
                "--format", "json"]
        res = subprocess.run(args, capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"case {case}: {res.stderr}")
        doc = json.loads(res.stdout)["lqr"]
        Q, R = np.diag(qd), np.diag(rd)
        X = solve_continuous_are(A, B, Q, R)
        K = np.linalg.solve(R, B.T @ X)
        Xo, Ko = np.array(doc["riccati"]), np.array(doc["gain"])
        G = B @ np.linalg.solve(R, B.T)
        worst_res = max(worst_res, doc["residual"])

        def resid(Y):
            return np.linalg.norm(A.T @ Y + Y @ A - Y @ G @ Y + Q) / np.linalg.norm(Q)

        ex = np.linalg.norm(Xo - X) / np.linalg.norm(X)
        ek = np.linalg.norm(Ko - K) / np.linalg.norm(K)
        if max(ex, ek) > 1e-9:
            # Condition number of the CARE (Byers 1985): L(Y) = F'Y + YF, F = A - G X,
            # kappa = |L^-1| (|Q| + 2 |A| |X| + |G| |X|^2)/|X|; two backward-stable
            # solvers can differ by about kappa * eps.
            F = A - G @ X
            L = np.kron(np.eye(n), F.T) + np.kron(F.T, np.eye(n))
            kappa = (np.linalg.norm(Q) + 2 * np.linalg.norm(A) * np.linalg.norm(X)
                     + np.linalg.norm(G) * np.linalg.norm(X) ** 2) / np.linalg.norm(X) \
                / np.linalg.svd(L, compute_uv=False)[-1]
            bound = kappa * np.finfo(float).eps
            n_cond += 1
            worst_ratio = max(worst_ratio, ex / bound)
            print(f"case {case} (n={n}, m={m}): |X - X_scipy|/|X| = {ex:.1e}, kappa eps = "
                  f"{bound:.1e}, residual/|Q| ours {resid(Xo):.1e}, scipy {resid(X):.1e}")
            continue
        worst_x = max(worst_x, ex)
        worst_k = max(worst_k, ek)
    print(f"{count} systems, n = 2..12, m = 1..3")
    print(f"{count - n_cond} within 1e-9: Riccati X vs scipy solve_continuous_are worst "
          f"{worst_x:.2e}, gain K worst {worst_k:.2e}")
    print(f"the other {n_cond}: |X - X_scipy|/|X| at most {worst_ratio:.2f} kappa eps "
          "(the equation's own rounding level)")
    print(f"phugoid's reported residual: worst {worst_res:.2e}")
    ok = worst_ratio < 10.0
    print("PASS" if ok else "FAIL")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
