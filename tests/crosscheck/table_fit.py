"""Cross-check of tests/suite/table_cli.rs: numpy.polyfit least-squares fits and numpy.interp /
a hand bilinear interpolation on the data of Durham ch. 6 problems 3 and 4 and on the
Stevens & Lewis F-16 Cm(alpha, de) table.

Durham prints no answers to these problems. Run: /work/venv/bin/python tests/crosscheck/table_fit.py
"""
import numpy as np

np.set_printoptions(precision=15)

alpha = np.array([-5, 0, 5, 10, 15, 20, 25], dtype=float)
cd = np.array([0.044, 0.032, 0.035, 0.045, 0.059, 0.077, 0.101])
print("6.3a interp CD(12 deg) =", repr(np.interp(12.0, alpha, cd)))
for order in (1, 2, 3):
    p = np.polyfit(alpha, cd, order)
    c = p[::-1]  # c0 .. cN
    r = cd - np.polyval(p, alpha)
    print(f"order {order}: c =", [f"{v:.12e}" for v in c])
    print(f"   residuals =", [f"{v:.12e}" for v in r])
    print(f"   rms = {np.sqrt(np.mean(r**2)):.12e}  max = {np.max(np.abs(r)):.12e}")
    print(f"   p(12) = {np.polyval(p, 12.0):.12e}  p(10) = {np.polyval(p, 10.0):.12e}")

# 6.3c: per-interval C1 + C2 alpha on [10, 15].
c2 = (0.059 - 0.045) / 5.0
c1 = 0.045 - c2 * 10.0
print("6.3c [10,15]: C1 =", repr(c1), "C2 =", repr(c2), "CD(12) =", repr(c1 + c2 * 12))

# 6.4: bilinear in alpha (deg) and Mach.
cd8 = np.array([0.045, 0.034, 0.038, 0.049, 0.064, 0.083, 0.108])
a7 = np.interp(8.0, alpha, cd)
a8 = np.interp(8.0, alpha, cd8)
print("6.4a CD(8 deg, M 0.7) =", repr(a7), " (M 0.8) =", repr(a8))
print("6.4a CD(8 deg, M 0.72) =", repr(a7 + (0.72 - 0.7) / 0.1 * (a8 - a7)))
# 6.4b: C1 + C2 a + C3 M + C4 a M through the four corners of [5,10] x [0.7,0.8].
A = np.array([[1, a, m, a * m] for m in (0.7, 0.8) for a in (5.0, 10.0)])
f = np.array([0.035, 0.045, 0.038, 0.049])
k = np.linalg.solve(A, f)
print("6.4b C1..C4 =", [f"{v:.12e}" for v in k])
print("6.4c CD(8, 0.72) =", repr(k @ [1, 8.0, 0.72, 8.0 * 0.72]))
