#!/usr/bin/env python3
"""Cross-check `phugoid modes --modal-form` against numpy (LAPACK dgeev).

The A-4's longitudinal and lateral-directional A and B (`phugoid linearize
aircraft/a4-skyhawk.toml --format json`, full precision, pasted below). For each complex pair
λ = σ + jω (Im > 0 first) with eigenvector v = a + jb scaled so that its largest-|entry|
component is 1 + 0j, and each real root with v scaled the same way, M = [a b ... v ...];
prints M⁻¹AM and M⁻¹B, which tests/suite/modal_form_cli.rs compares with the command's
output. Modes in order of decreasing |λ| (phugoid's order).

Not part of `cargo test`. Usage (from the crate root):
    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy
    /tmp/venv/bin/python tests/crosscheck/modal_form_crosscheck.py
"""
import numpy as np

MODELS = {
    "longitudinal": (
        [[-0.015154427607203235, -2.255889073322361, 0.0, -32.17404855643044],
         [-0.0003160260720491518, -0.8770282611180817, 0.9978058761283443, 0.0],
         [0.00010801532679213484, -9.46494229813198, -1.4596360061664169, 0.0],
         [0.0, 0.0, 1.0, 0.0]],
        [[20.50001956036073, 0.0], [0.0, -0.09072706149497399],
         [0.0, -12.817284832874108], [0.0, 0.0]],
    ),
    "lateral": (
        [[-0.24752231758431956, 0.0, -1.0, 0.07204539966748506],
         [-22.970026517855885, -1.6826402682202177, 0.8082386353285628, 0.0],
         [13.486490876243474, -0.035599875151466176, -0.5894380028359554, 0.0],
         [0.0, 1.0, 0.0, 0.0]],
        [[0.0, 0.042937544887075844], [17.442480029601793, -21.852956338661002],
         [4.258739738793412, 0.8842629271013533], [0.0, 0.0]],
    ),
}

for name, (a, b) in MODELS.items():
    a, b = np.array(a), np.array(b)
    w, v = np.linalg.eig(a)
    order = sorted(range(len(w)), key=lambda k: -abs(w[k]))
    cols = []
    for k in order:
        if w[k].imag < -1e-12:
            continue
        vec = v[:, k] / v[np.argmax(np.abs(v[:, k])), k]
        if abs(w[k].imag) > 1e-12:
            cols += [vec.real, vec.imag]
        else:
            cols.append(vec.real)
    m = np.column_stack(cols)
    mi = np.linalg.inv(m)
    np.set_printoptions(precision=10, suppress=True, linewidth=120)
    print(name, "eigenvalues", w[order])
    print("M^-1 A M =\n", mi @ a @ m)
    print("M^-1 B =\n", mi @ b)
