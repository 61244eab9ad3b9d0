"""The peers' side of the comparison (benches/compare/run.sh, docs/performance.md).

Times the same work as benches/compare/main.rs in numpy/scipy (LAPACK through OpenBLAS,
one thread) and python-control, with the same protocol (a batch of calls lasting at least
PHUGOID_COMPARE_BATCH_MS, default 20 ms; PHUGOID_COMPARE_ROUNDS rounds, default 11;
per-call min and median; thread CPU time unless PHUGOID_COMPARE_CLOCK=wall), and prints one JSON object per line:
{"row": NAME, "peer": WHAT, "min_s": ..., "median_s": ..., "rounds": R, "iters": I}.

Adding a row: one function `rows_<family>()` returning (name, peer description, callable)
tuples, listed in FAMILIES, with the same row name as the Rust side.
"""

import os

# LAPACK with one thread, as phugoid runs on one (set before numpy loads OpenBLAS).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import control  # noqa: E402

M64 = (1 << 64) - 1
SIZES = [4, 12, 32, 64, 128, 256]


class Rng:
    """xorshift64*, uniform in [-1, 1): bit-identical to `Rng` in main.rs."""

    def __init__(self, seed):
        self.state = max(seed, 1) & M64

    def next(self):
        s = self.state
        s ^= s >> 12
        s ^= (s << 25) & M64
        s ^= s >> 27
        self.state = s
        x = (s * 0x2545F4914F6CDD1D) & M64
        return (x >> 11) / float(1 << 53) * 2.0 - 1.0

    def matrix(self, rows, cols):
        return np.array([[self.next() for _ in range(cols)] for _ in range(rows)])


def eig_seed(n):
    return 1000 + n


def rows_eigenvalues():
    out = []
    for n in SIZES:
        a = Rng(eig_seed(n)).matrix(n, n)
        out.append((f"eigvals_n{n}", "numpy.linalg.eigvals (LAPACK dgeev)",
                    lambda a=a: np.linalg.eigvals(a)))
    return out


def rows_eigenvectors():
    out = []
    for n in SIZES:
        a = Rng(eig_seed(n)).matrix(n, n)
        out.append((f"eigvecs_n{n}", "numpy.linalg.eig (LAPACK dgeev, right vectors)",
                    lambda a=a: np.linalg.eig(a)))
    return out


def a4():
    a = np.array([[-1.52e-2, -2.26, 0.0, -32.2],
                  [-3.16e-4, -0.877, 0.998, 0.0],
                  [1.08e-4, -9.47, -1.46, 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
    b = np.array([[20.5, 0.0], [0.0, -1.66e-4], [0.0, -12.8], [0.0, 0.0]])
    return a, b


def rows_modes():
    a, b = a4()
    sys_ = control.ss(a, b, np.eye(4), np.zeros((4, 2)))
    return [("modes_a4", "control.StateSpace.damp (poles, wn, zeta)", lambda: sys_.damp())]


def random_siso(n):
    a = Rng(eig_seed(n)).matrix(n, n)
    rng = Rng(2000 + n)
    b = rng.matrix(n, 1)
    c = np.array([[rng.next() for _ in range(n)]])
    return a, b, c, np.zeros((1, 1))


def tf_pair(a, b, c, d):
    g = control.ss2tf(a, b, c, d)
    return g.zeros(), g.poles()


def rows_transfer():
    a, b = a4()
    c = np.eye(4)

    def all_pairs():
        for i in range(4):
            for j in range(2):
                tf_pair(a, b[:, [j]], c[[i], :], np.zeros((1, 1)))

    a64, b64, c64, d64 = random_siso(64)
    return [
        ("tf_a4_8pairs", "control.ss2tf + zeros() + poles() per pair", all_pairs),
        ("tf_n64", "control.ss2tf + zeros() + poles()", lambda: tf_pair(a64, b64, c64, d64)),
    ]


def theta_elevator():
    a, b = a4()
    return control.ss2tf(a, b[:, [1]], np.array([[0.0, 0.0, 0.0, 1.0]]), np.zeros((1, 1)))


def rows_bode():
    g = theta_elevator()
    num = np.asarray(g.num[0][0], dtype=float)
    den = np.asarray(g.den[0][0], dtype=float)
    w = np.logspace(-3, 2, 1000)

    def bode():
        s = 1j * w
        h = np.polyval(num, s) / np.polyval(den, s)
        return 20.0 * np.log10(np.abs(h)), np.degrees(np.unwrap(np.angle(h)))

    return [("bode_a4_1000", "numpy polyval + unwrap", bode)]


def rows_step():
    a, b = a4()
    sys_ = control.ss(a, b[:, [1]], np.array([[0.0, 0.0, 0.0, 1.0]]), np.zeros((1, 1)))
    t = np.linspace(0.0, 100.0, 1001)
    return [("step_a4_1001", "control.step_response", lambda: control.step_response(sys_, T=t))]


def rows_simulation():
    """JSBSim flying its F-16 (the model shipped with the PyPI package) for 60 s at 120 Hz
    from a trimmed 502 ft/s, 10,000 ft start: 7200 calls of FGFDMExec.run(), the same
    number of fixed steps as phugoid's RK4 row. JSBSim's default integrators (Adams-
    Bashforth for the rates, rectangular/trapezoidal for the rest) cost fewer model
    evaluations per step than RK4's four."""
    try:
        import jsbsim
    except ImportError:
        return []

    def make():
        fdm = jsbsim.FGFDMExec(None)
        fdm.set_debug_level(0)
        fdm.load_model("f16")
        fdm.set_dt(1.0 / 120.0)
        fdm["ic/h-sl-ft"] = 10000.0
        fdm["ic/u-fps"] = 502.0
        fdm["ic/gamma-deg"] = 0.0
        fdm["propulsion/set-running"] = -1
        fdm.run_ic()
        fdm["simulation/do_simple_trim"] = 1
        return fdm

    def fly():
        fdm = make()
        for _ in range(7200):
            fdm.run()
        return fdm["position/h-sl-ft"]

    return [("f16_sim_60s_120hz", "JSBSim FGFDMExec.run x7200 (incl. load + trim)", fly)]


FAMILIES = [rows_eigenvalues, rows_eigenvectors, rows_modes, rows_transfer, rows_bode,
            rows_step, rows_simulation]


def measure(work, rounds, batch_s, clock):
    t0 = clock()
    work()
    once = max(clock() - t0, 1e-9)
    iters = max(1, min(10_000_000, int(np.ceil(batch_s / once))))
    per_call = []
    for _ in range(rounds):
        t0 = clock()
        for _ in range(iters):
            work()
        per_call.append((clock() - t0) / iters)
    per_call.sort()
    return per_call[0], per_call[len(per_call) // 2], iters


def main():
    filters = [a for a in sys.argv[1:] if not a.startswith("-")]
    rounds = max(1, int(os.environ.get("PHUGOID_COMPARE_ROUNDS", "11")))
    batch_s = int(os.environ.get("PHUGOID_COMPARE_BATCH_MS", "20")) / 1e3
    # Thread CPU time, as main.rs (PHUGOID_COMPARE_CLOCK=wall: wall time on both sides).
    wall = os.environ.get("PHUGOID_COMPARE_CLOCK") == "wall"
    clock = time.perf_counter if wall else time.thread_time
    warnings.simplefilter("ignore")
    versions = {"numpy": np.__version__, "scipy": scipy.__version__,
                "control": control.__version__}
    try:
        import jsbsim  # noqa: F401  (for the simulation rows as they land)
        versions["jsbsim"] = jsbsim.__version__
    except ImportError:
        versions["jsbsim"] = None
    try:
        blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
        versions["blas"] = f"{blas.get('name')} {blas.get('version')}"
    except Exception:  # noqa: BLE001 - older numpy: no dict mode
        versions["blas"] = None
    print(json.dumps({"peers": versions}))
    for family in FAMILIES:
        for name, peer, work in family():
            if filters and not any(f in name for f in filters):
                continue
            mn, med, iters = measure(work, rounds, batch_s, clock)
            print(json.dumps({"row": name, "peer": peer, "min_s": mn, "median_s": med,
                              "rounds": rounds, "iters": iters}), flush=True)


if __name__ == "__main__":
    main()
