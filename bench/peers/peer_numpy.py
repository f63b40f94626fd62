#!/usr/bin/python3
"""The closed loop of bench/loop_bench (a) written as a NumPy user would: the plant state
is an array, the plant a vector function, RK4 in vector form, NumPy's functions throughout.

Paper's unmatched plant x1' = x2 + sin(x1), x2' = 10 sin(0.5 x1) + cos(x2) + u (b = 1,
x(0) = 0); BRL (c1 = 10, eps = 30, a = 0.5) + RESO (w0 = 10, forward Euler, z-form);
xd = sin(t); T = 1 ms; one classic RK4 step a period; 10 s = 10000 samples.

    peer_numpy.py [MIN_SECONDS]

Prints final_e1 (17 significant digits), seconds_per_sample (fastest run / 10000), runs.
"""

import numpy as np

import peer_timing  # bench/peers/peer_timing.py

T = 1e-3
N = 10000
C1, EPS, A = 10.0, 30.0, 0.5
W0, B0, B = 10.0, 1.0, 1.0


def brachistochrone(s, a):
    m = np.abs(s)
    two_a = 2.0 * a
    if m >= two_a:
        b = np.pi / 2.0 * m
    else:
        b = np.sqrt(m * (two_a - m)) + two_a * np.arcsin(np.sqrt(m / two_a))
    return b * np.sign(s)


def plant(x, u):
    return np.array([x[1] + np.sin(x[0]), 10.0 * np.sin(0.5 * x[0]) + np.cos(x[1]) + B * u])


def rk4_step(f, x, u, h):
    k1 = f(x, u)
    k2 = f(x + 0.5 * h * k1, u)
    k3 = f(x + 0.5 * h * k2, u)
    k4 = f(x + h * k3, u)
    return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def run():
    x = np.zeros(2)
    z = 0.0
    e1 = 0.0
    for k in range(N):
        t = k * T
        xd, xd_dot, xd_ddot = np.sin(t), np.cos(t), -np.sin(t)
        e1 = xd - x[0]
        e2 = xd_dot - (x[1] + np.sin(x[0]))
        s = C1 * e1 + e2
        if k == 0:
            z = -W0 * e2
        e3_hat = z + W0 * e2
        u = (C1 * e2 + xd_ddot + e3_hat + EPS * brachistochrone(s, A)) / B0
        z = z + T * (-W0 * z + (-W0 * W0 * e2 + W0 * (B0 * u - xd_ddot)))
        x = rk4_step(plant, x, u, T)
    return float(e1)


if __name__ == "__main__":
    peer_timing.report(run, N)
