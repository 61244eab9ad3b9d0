#!/usr/bin/env python3
"""Cross-check `phugoid root-locus` against numpy/scipy/python-control (issue #15).

Random single-loop plants (n = 2..12 states, one input, the output one state x_j), a
random sign and gain range, 50 gains. For each:

* locus roots: phugoid's roots at each gain (`--gain 0..K:STEP --format json`) against the
  eigenvalues of A + sigma k b c from numpy (matched by optimal assignment, error relative
  to max(1, |lambda|));
* breakaway points: phugoid's against the real roots of N'D - N D' (numpy.roots, N and D
  from control.ss2tf) whose k = sigma D/N lies in the range, matched the same way;
* python-control's `root_locus_map` on the same system and gains (its loci are the roots of
  D + k N, negative feedback, so it is run on sigma * -1 * G), against phugoid's roots.

Not needed by `cargo test`. From the repository root after `cargo build`:

    /work/venv/bin/python tests/crosscheck/root_locus_crosscheck.py [--count 200]
"""
import json
import os
import random
import subprocess
import sys
import tempfile

import control
import numpy as np
from scipy.optimize import linear_sum_assignment

PHUGOID = os.environ.get("PHUGOID", "target/release/phugoid")


def matched_error(ours, ref):
    ours = np.asarray(ours)
    ref = np.asarray(ref)
    cost = np.abs(ours[:, None] - ref[None, :])
    r, c = linear_sum_assignment(cost)
    return max(cost[i, j] / max(1.0, abs(ref[j])) for i, j in zip(r, c))


def main():
    count = int(sys.argv[sys.argv.index("--count") + 1]) if "--count" in sys.argv else 200
    rng = random.Random(1515)
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "plant.toml")
    worst_root = worst_pc = worst_break = 0.0
    breaks = skipped = 0
    for case in range(count):
        n = rng.randint(2, 12)
        A = np.array([[rng.gauss(0, 1) for _ in range(n)] for _ in range(n)]) - 1.5 * np.eye(n)
        b = np.array([rng.gauss(0, 1) for _ in range(n)])
        j = rng.randint(0, n - 1)
        c = np.zeros(n)
        c[j] = 1.0
        sign = rng.choice(["positive", "negative"])
        sigma = 1.0 if sign == "positive" else -1.0
        kmax = 10 ** rng.uniform(-1, 1)
        with open(path, "w") as fh:
            fh.write('name = "random"\nunits = "si"\n[state_space.p]\n')
            fh.write("states = [" + ", ".join(f'"x{i}"' for i in range(n)) + "]\n")
            fh.write("state_units = [" + ", ".join('"1"' for _ in range(n)) + "]\n")
            fh.write('inputs = ["u"]\ninput_units = ["1"]\n')
            fh.write("A = [" + ", ".join("[" + ", ".join(repr(float(v)) for v in r) + "]" for r in A) + "]\n")
            fh.write("B = [" + ", ".join(f"[{float(v)!r}]" for v in b) + "]\n")
        step = kmax / 49
        args = [PHUGOID, "root-locus", path, "--input", "u", "--output", f"x{j}",
                "--sign", sign, "--gain", f"0..{kmax!r}:{step!r}", "--format", "json"]
        res = subprocess.run(args, capture_output=True, text=True)
        if res.returncode != 0:
            raise RuntimeError(f"case {case}: {res.stderr}")
        doc = json.loads(res.stdout)["root_locus"]
        gains = doc["gains"]
        assert len(gains) == 50, len(gains)
        bc = np.outer(b, c)
        for k, roots in zip(gains, doc["roots"]):
            ours = [complex(r["re"], r["im"]) for r in roots]
            ref = np.linalg.eigvals(A + sigma * k * bc)
            worst_root = max(worst_root, matched_error(ours, ref))
        # python-control: roots of 1 + k G' = 0 with G' = -sigma G.
        sys_ = control.ss(A, b.reshape(-1, 1), c.reshape(1, -1), np.zeros((1, 1)))
        rl = control.root_locus_map(-sigma * sys_, gains=np.array(gains))
        for k_i, roots in enumerate(doc["roots"]):
            ours = [complex(r["re"], r["im"]) for r in roots]
            ref = rl.loci[k_i]
            ref = ref[np.isfinite(ref)]
            if len(ref) != len(ours):
                skipped += 1
                continue
            worst_pc = max(worst_pc, matched_error(ours, ref))
        # Breakaway points: real roots of N'D - N D' with k = sigma D/N in range.
        num, den = control.tf(sys_).num[0][0], control.tf(sys_).den[0][0]
        p = np.polysub(np.polymul(np.polyder(den), num), np.polymul(den, np.polyder(num)))
        expected = []
        for s in np.roots(p):
            if abs(s.imag) > 1e-7 * max(1.0, abs(s)):
                continue
            s = s.real
            nv = np.polyval(num, s)
            if nv == 0:
                continue
            k = sigma * np.polyval(den, s) / nv
            # Away from the ends of the range, where rounding decides membership.
            if 1e-6 * kmax < k < kmax * (1 - 1e-6):
                expected.append(s)
        ours = [bk["point"]["re"] for bk in doc["breakaways"]
                if bk["kind"] != "complex" and 1e-6 * kmax < bk["gain"] < kmax * (1 - 1e-6)]
        if len(ours) != len(expected):
            raise RuntimeError(f"case {case}: breakaways {ours} vs {expected}")
        if expected:
            breaks += len(expected)
            worst_break = max(worst_break, matched_error(ours, expected))
    print(f"{count} systems, n = 2..12, 50 gains each")
    print(f"locus roots vs numpy eig(A + sigma k b c): worst relative error {worst_root:.2e}")
    print(f"locus roots vs control.root_locus_map: worst {worst_pc:.2e} ({skipped} gains skipped)")
    print(f"breakaway points vs roots of N'D - ND' ({breaks} points): worst {worst_break:.2e}")
    ok = worst_root < 1e-9 and worst_break < 1e-6
    print("PASS" if ok else "FAIL")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
