#!/usr/bin/env python3
"""The steady (error/σ)² per state of a Kalman filter whose process noise is
r × its own on the truth, observed in position (docs/fusion.md, "Session 28").

The filter's P from the Riccati recursion, its error's covariance Σ from the
Lyapunov recursion with the truth's noise r·Q; the ratio diag Σ / diag P.
n = 2: white acceleration; n = 3: white jerk (random-walk acceleration).
Usage: python3 floor.py  (numpy only; prints the table)
"""
from math import factorial

import numpy as np

SIGMA_M = 50.0  # position noise, m
DT_S = 0.5  # measurement interval, s
ITERATIONS = 40_000


def ratios(n, q, r):
    f = np.eye(n)
    for i in range(n):
        for j in range(i + 1, n):
            f[i, j] = DT_S ** (j - i) / factorial(j - i)
    qd = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            a, b = n - 1 - i, n - 1 - j
            qd[i, j] = q * DT_S ** (a + b + 1) / ((a + b + 1) * factorial(a) * factorial(b))
    h = np.zeros((1, n))
    h[0, 0] = 1.0
    rr = SIGMA_M**2
    p = np.eye(n) * 1e4
    for _ in range(ITERATIONS):
        pp = f @ p @ f.T + qd
        k = pp @ h.T / (h @ pp @ h.T + rr)
        p = (np.eye(n) - k @ h) @ pp
    a = np.eye(n) - k @ h
    s = np.zeros((n, n))
    for _ in range(ITERATIONS):
        s = a @ (f @ s @ f.T + r * qd) @ a.T + k @ k.T * rr
    return np.diag(s) / np.diag(p)


def main():
    for n, q in ((2, 1e-2), (2, 1.0), (3, 1e-4), (3, 1e-2)):
        cells = []
        for r in (0.0, 0.1, 0.25, 0.5, 1.0):
            v = ratios(n, q, r)
            cells.append(f"r={r:g}: " + "/".join(f"{x:.2f}" for x in v))
        print(f"n={n} q={q:g}: " + " | ".join(cells))


if __name__ == "__main__":
    main()
