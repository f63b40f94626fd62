#!/usr/bin/python3
"""The closed loop of bench/loop_bench (a) written as a plain-Python user would: scalar
floats, the math module, a function per block.

Paper's unmatched plant x1' = x2 + sin(x1), x2' = 10 sin(0.5 x1) + cos(x2) + u (b = 1,
x(0) = 0); BRL (c1 = 10, eps = 30, a = 0.5) + RESO (w0 = 10, forward Euler, z-form);
xd = sin(t); T = 1 ms; one classic RK4 step a period; 10 s = 10000 samples.

    peer_python.py [MIN_SECONDS]

Runs once for the result, then times runs until MIN_SECONDS (default 1) have passed, and
prints final_e1 (e1 of the last sample, 17 significant digits), seconds_per_sample (fastest
run / 10000) and runs.
"""
import math

import peer_timing  # bench/peers/peer_timing.py

T = 1e-3  # sample time [s]
N = 10000  # samples (10 s)
C1, EPS, A = 10.0, 30.0, 0.5  # surface slope, BRL gain, cycloid radius
W0, B0, B = 10.0, 1.0, 1.0  # RESO bandwidth, nominal and true input gain


def brachistochrone(s, a):
    """B(s): sqrt(m (2a - m)) + 2a asin(sqrt(m / 2a)) below 2a, (pi/2) m above; odd."""
    m = abs(s)
    two_a = 2.0 * a
    if m >= two_a:
        b = math.pi / 2.0 * m
    else:
        b = math.sqrt(m * (two_a - m)) + two_a * math.asin(math.sqrt(m / two_a))
    return b * ((s > 0.0) - (s < 0.0))


def plant(x1, x2, u):
    return x2 + math.sin(x1), 10.0 * math.sin(0.5 * x1) + math.cos(x2) + B * u


def run():
    x1 = x2 = 0.0
    z = 0.0
    e1 = 0.0
    h = T
    for k in range(N):
        t = k * T
        xd, xd_dot, xd_ddot = math.sin(t), math.cos(t), -math.sin(t)
        y, y_dot = x1, x2 + math.sin(x1)
        e1 = xd - y
        e2 = xd_dot - y_dot
        s = C1 * e1 + e2
        if k == 0:
            z = -W0 * e2  # e3_hat(0) = 0
        e3_hat = z + W0 * e2
        u = (C1 * e2 + xd_ddot + e3_hat + EPS * brachistochrone(s, A)) / B0
        z += T * (-W0 * z + (-W0 * W0 * e2 + W0 * (B0 * u - xd_ddot)))
        k1a, k1b = plant(x1, x2, u)
        k2a, k2b = plant(x1 + 0.5 * h * k1a, x2 + 0.5 * h * k1b, u)
        k3a, k3b = plant(x1 + 0.5 * h * k2a, x2 + 0.5 * h * k2b, u)
        k4a, k4b = plant(x1 + h * k3a, x2 + h * k3b, u)
        x1 += h / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a)
        x2 += h / 6.0 * (k1b + 2.0 * k2b + 2.0 * k3b + k4b)
    return e1


if __name__ == "__main__":
    peer_timing.report(run, N)
