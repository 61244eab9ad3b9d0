"""Cross-check of tests/suite/approx_eigenvectors_cli.rs (`modes --approximations
--eigenvectors`, Durham problem 10.5 and §10.1.4, §10.2.4) on the A-4 of Durham App. A.

A matrices: `phugoid linearize aircraft/a4-skyhawk.toml --format csv` (full precision).
§9.4.2 reductions done here independently: short period keeps (alpha, q), nothing fast;
phugoid keeps (u, theta) with alpha, q fast (A_DD - A_DF A_FF^-1 A_FD); Dutch roll keeps
(beta, r) with p fast and phi slow. Literal matrices (SI) as `modes --format json` prints
them; their u entry is converted to ft/s (1 m/s = 1/0.3048 ft/s) before normalizing.
Every vector: entries on the approximation's states, largest magnitude 1 + 0j, root Im >= 0.
Problem 10.5: the state-space A_LD of the book, (v, p, r, phi), V = 733 ft/s; the Dutch roll
approximation as the book derives it, the (v, r) block; Delta t between the peaks of v
(i.e. beta = v/V) and r = (phase(r) - phase(v)) / omega_d.
Run: /work/venv/bin/python tests/crosscheck/approx_eigenvectors.py
"""
import numpy as np

lon = np.array([
    [-0.015154427607203235, -2.255889073322361, 0.0, -32.17404855643044],
    [-0.0003160260720491518, -0.8770282611180817, 0.9978058761283443, 0.0],
    [0.00010801532679213484, -9.46494229813198, -1.4596360061664169, 0.0],
    [0.0, 0.0, 1.0, 0.0],
])
lat = np.array([
    [-0.24752231758431956, 0.0, -1.0, 0.07204539966748506],
    [-22.970026517855885, -1.6826402682202177, 0.8082386353285628, 0.0],
    [13.486490876243474, -0.035599875151466176, -0.5894380028359554, 0.0],
    [0.0, 1.0, 0.0, 0.0],
])


def norm(v):
    k = int(np.argmax(np.abs(v)))
    return v / v[k]


def vec(a, near):
    w, v = np.linalg.eig(a)
    i = int(np.argmin(np.abs(w - near)))
    x = v[:, i]
    if w[i].imag < 0:
        x, w_i = np.conj(x), np.conj(w[i])
    else:
        w_i = w[i]
    return w_i, x


def show(name, x):
    x = norm(x)
    print(f"  {name}: " + ", ".join(f"{z.real:.10e}{z.imag:+.10e}j" for z in x))


def reduce(a, keep, fast):
    add = a[np.ix_(keep, keep)]
    if not fast:
        return add
    return add - a[np.ix_(keep, fast)] @ np.linalg.solve(a[np.ix_(fast, fast)], a[np.ix_(fast, keep)])


w, v = np.linalg.eig(lon)
sp = w[np.argmax(np.abs(w))]
sp = np.conj(sp) if sp.imag < 0 else sp
ph = w[np.argmin(np.abs(w))]
ph = np.conj(ph) if ph.imag < 0 else ph
for label, root, keep, fast in [("short period", sp, [1, 2], []), ("phugoid", ph, [0, 3], [1, 2])]:
    _, x = vec(lon, root)
    print(label, "exact on", keep)
    show("exact", x[keep])
    r, y = vec(reduce(lon, keep, fast), root)
    print("  §9.4.2 root", r)
    show("§9.4.2", y)

ft = 1 / 0.3048
lit_sp = np.array([[-0.8789568012177877, 1.0], [-9.764703940000166, -1.1185934868379712]])
r, y = vec(lit_sp, sp)
print("eq. 10.1 root", r)
show("eq. 10.1 (alpha, q)", y)
lit_ph = np.array([[-0.015154427607203237, -9.80665], [0.0009440551922778754, 0.0]])
r, y = vec(lit_ph, ph)
print("eq. 10.2b root", r)
show("eq. 10.2b (u ft/s, theta)", y * np.array([ft, 1.0]))

w, v = np.linalg.eig(lat)
dr = w[np.argmax(np.abs(w.imag))]
dr = np.conj(dr) if dr.imag < 0 else dr
_, x = vec(lat, dr)
print("Dutch roll exact on (beta, r)")
show("exact", x[[0, 2]])
r, y = vec(reduce(lat, [0, 2], [1]), dr)
print("  §9.4.2 root", r)
show("§9.4.2", y)
lit_dr = np.array([[-0.24752231758431956, -1.0], [13.919835186613168, -0.604253126590456]])
r, y = vec(lit_dr, dr)
print("eq. 10.5b root", r)
show("eq. 10.5b", y)

print("Problem 10.5")
a105 = np.array([
    [-0.0294, 0, -731.1882, 32.1740],
    [-0.0033, -1.5857, 0.2777, 0],
    [0.0012, 0.0423, -0.1842, 0],
    [0, 1.0, 0, 0],
])
w, _ = np.linalg.eig(a105)
d = w[np.argmax(np.abs(w.imag))]
d = np.conj(d) if d.imag < 0 else d
_, x = vec(a105, d)
show("exact (v, r)", x[[0, 2]])
# An entry of phase phi peaks at omega t = -phi: r (phase < 0) peaks after v (phase 0).
lag = (np.angle(x[0]) - np.angle(x[2])) % (2 * np.pi)
print(f"  exact root {d}, r peaks {np.degrees(lag):.6f} deg after v: dt = {lag / d.imag:.6f} s")
blk = a105[np.ix_([0, 2], [0, 2])]
r, y = vec(blk, d)
show("approx (v, r) block", y)
lag = (np.angle(y[0]) - np.angle(y[1])) % (2 * np.pi)
print(f"  book's (v, r) block root {r}, r peaks {np.degrees(lag):.6f} deg after v: dt = {lag / r.imag:.6f} s")
r, y = vec(reduce(a105, [0, 2], [1]), d)
show("§9.4.2 (v, r), p fast, phi slow", y)
lag = (np.angle(y[0]) - np.angle(y[1])) % (2 * np.pi)
print(f"  §9.4.2 root {r}, r peaks {np.degrees(lag):.6f} deg after v: dt = {lag / r.imag:.6f} s")
