"""filterpy on the linearised radar problem that `peer_replay dump` wrote.

Usage: python peer.py PROBLEM.csv RUST_STATES.csv RUST_NS_PER_ROW [REPEATS]

Runs filterpy's KalmanFilter (dim_x = 9, dim_z = 3) over the rows: predict
with the row's Φ and Q, then, if the Rust filter's gate let the vector in,
update with the row's y, H and R. Compares the estimates with the Rust
replay's (fails above the tolerance) and prints both timings and the ratio.
"""

import sys
import time

import numpy as np
from filterpy.kalman import KalmanFilter

N = 9
# Largest allowed difference, relative to max(1, |value|), between filterpy's
# and Rust's x̂⁺ and diag P⁺ over every row (the two differ only in rounding:
# Joseph form through the gain's rank-3 structure and Cholesky solves in
# Rust, explicit I − KH and inv(S) in filterpy).
TOLERANCE = 1e-10


def load(path):
    p0 = None
    with open(path) as f:
        for line in f:
            if line.startswith("# p0_diag:"):
                p0 = np.array([float(v) for v in line.split(":", 1)[1].split()])
                break
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("t_s"):
                continue
            rows.append([float(v) for v in line.split(",")])
    data = np.array(rows)
    at = 3
    def take(n, shape):
        nonlocal at
        block = data[:, at:at + n].reshape((len(data),) + shape)
        at += n
        return block
    problem = {
        "used": data[:, 2] != 0.0,
        "y": take(3, (3, 1)),
        "h": take(3 * N, (3, N)),
        "r": take(9, (3, 3)),
        "phi": take(N * N, (N, N)),
        "q": take(N * N, (N, N)),
        "x_run": take(N, (N,)),
    }
    return p0, problem


def run(p0, pr):
    kf = KalmanFilter(dim_x=N, dim_z=3)
    kf.x = np.zeros((N, 1))
    kf.P = np.diag(p0)
    used, y, h, r, phi, q = pr["used"], pr["y"], pr["h"], pr["r"], pr["phi"], pr["q"]
    xs = np.empty((len(used), N))
    ps = np.empty((len(used), N))
    start = time.perf_counter()
    for i in range(len(used)):
        kf.predict(F=phi[i], Q=q[i])
        if used[i]:
            kf.update(y[i], R=r[i], H=h[i])
        xs[i] = kf.x[:, 0]
        ps[i] = np.diag(kf.P)
    return time.perf_counter() - start, xs, ps


def main():
    problem_path, rust_path, rust_ns = sys.argv[1], sys.argv[2], float(sys.argv[3])
    repeats = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    p0, pr = load(problem_path)
    rust = np.loadtxt(rust_path, delimiter=",", skiprows=1, ndmin=2)
    rust_x, rust_p = rust[:, :N], rust[:, N:]
    best = float("inf")
    for _ in range(repeats):
        elapsed, xs, ps = run(p0, pr)
        best = min(best, elapsed)
    rows = len(pr["used"])
    scale_x = np.maximum(1.0, np.abs(rust_x))
    scale_p = np.maximum(1.0, np.abs(rust_p))
    dx = np.max(np.abs(xs - rust_x) / scale_x)
    dp = np.max(np.abs(ps - rust_p) / scale_p)
    dx_run = np.max(np.abs(xs - pr["x_run"]) / np.maximum(1.0, np.abs(pr["x_run"])))
    py_ns = best * 1e9 / rows
    print(f"rows {rows} ({int(pr['used'].sum())} updates)")
    print(f"max relative difference filterpy - Rust: x {dx:.2e}, diag P {dp:.2e} "
          f"(x vs the original run {dx_run:.2e}); tolerance {TOLERANCE:.0e}")
    print(f"filterpy {py_ns / 1e3:.1f} us per row, Rust {rust_ns / 1e3:.3f} us per row "
          f"(best of {repeats} and of the Rust repeats)")
    print(f"ratio filterpy / Rust: {py_ns / rust_ns:.0f}x")
    if not (dx <= TOLERANCE and dp <= TOLERANCE and dx_run <= TOLERANCE):
        print("FAIL: the peers disagree beyond the tolerance", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
