#!/usr/bin/env python3
"""Reference values of the LESO's exact zero-order-hold matrices, for tests/core/observers_test.cpp.

    python3 scripts/leso_zoh_reference.py > tests/core/data/leso_zoh_reference.csv

The LESO z' = M z + N (u, y), M = [[-3w, 1, 0], [-3w^2, 0, 1], [-w^3, 0, 0]],
N = [[0, 3w], [b0, 3w^2], [0, w^3]], held over dt: z+ = Phi z + Gamma (u, y) with
exp([[M, N], [0, 0]] dt) = [[Phi, Gamma], [0, I]].

Standard library only. Every input is the exact value of the double the test passes
(Fraction(float)); the arithmetic is Decimal at 200 significant digits. Two computations that
share nothing but the inputs:
  1. scaling and squaring of the 5 x 5 augmented matrix with a Taylor series (the generic
     method, which does not know that M + w I is nilpotent), and
  2. the closed form of docs/maths.md ("LESO exact discretisation").
They must agree to 1e-60 relative, entry by entry; the script stops otherwise. It prints a CSV
row per (omega0, dt): omega0, dt, Phi row-major (phi11 ... phi33), Gamma row-major (columns u,
y: gamma1u, gamma1y, ..., gamma3y), each number to 21 significant digits (the double nearest to it is the reference to within half an ulp).
"""
from decimal import Decimal, getcontext
from fractions import Fraction

getcontext().prec = 200
B0 = 1.5
OMEGAS = [1.0, 50.0, 100.0, 500.0, 5000.0]  # 100 with 1e-2: h = 1, where g2 changes method
DTS = [1e-4, 1e-3, 1e-2]


def exact(x):
    f = Fraction(x)
    return Decimal(f.numerator) / Decimal(f.denominator)


def matmul(a, b):
    n, m, p = len(a), len(b), len(b[0])
    return [[sum(a[i][k] * b[k][j] for k in range(m)) for j in range(p)] for i in range(n)]


def expm_scaling_squaring(a):
    n = len(a)
    norm = max(sum(abs(v) for v in row) for row in a)
    s = 0
    while norm > Decimal("0.5"):
        norm /= 2
        s += 1
    scaled = [[v / (Decimal(2) ** s) for v in row] for row in a]
    total = [[Decimal(int(i == j)) for j in range(n)] for i in range(n)]
    term = [row[:] for row in total]
    tiny = Decimal(10) ** (-getcontext().prec - 5)
    for k in range(1, 1000):
        term = [[v / k for v in row] for row in matmul(term, scaled)]
        total = [[total[i][j] + term[i][j] for j in range(n)] for i in range(n)]
        if max(abs(v) for row in term for v in row) < tiny:
            break
    for _ in range(s):
        total = matmul(total, total)
    return total


def generic(w, dt, b0):
    m = [[-3 * w, 1, 0], [-3 * w * w, 0, 1], [-(w**3), 0, 0]]
    nn = [[0, 3 * w], [b0, 3 * w * w], [0, w**3]]
    aug = [[Decimal(0)] * 5 for _ in range(5)]
    for i in range(3):
        for j in range(3):
            aug[i][j] = Decimal(m[i][j]) * dt
        for j in range(2):
            aug[i][3 + j] = Decimal(nn[i][j]) * dt
    e = expm_scaling_squaring(aug)
    return [e[i][j] for i in range(3) for j in range(3)], [e[i][3 + j] for i in range(3) for j in range(2)]


def closed_form(w, dt, b0):
    h = w * dt
    d = (-h).exp()
    phi = [
        d * (1 - 2 * h + h * h / 2), d * dt * (1 - h / 2), d * dt * dt / 2,
        -d * w * h * (3 - h), d * (1 + h - h * h), d * dt * (1 + h),
        -d * w * w * h * (1 - h / 2), -d * w * h * h / 2, d * (1 + h + h * h / 2),
    ]
    q21 = -(1 - d * (1 + h + h * h / 2))
    gamma = [
        b0 * d * dt * dt / 2, 1 - phi[0],
        b0 * d * dt * (1 + h), -phi[3],
        b0 * q21, -phi[6],
    ]
    return phi, gamma


def text(v):
    return format(v, ".20e")


def main():
    b0 = exact(B0)
    print("omega0,dt," + ",".join(f"phi{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)) + "," +
          ",".join(f"gamma{i}{c}" for i in (1, 2, 3) for c in "uy"))
    for w_f in OMEGAS:
        for dt_f in DTS:
            w, dt = exact(w_f), exact(dt_f)
            g_phi, g_gamma = generic(w, dt, b0)
            c_phi, c_gamma = closed_form(w, dt, b0)
            for g, c in zip(g_phi + g_gamma, c_phi + c_gamma):
                if abs(g - c) > Decimal("1e-60") * abs(c):
                    raise SystemExit(f"disagree at omega0 = {w_f}, dt = {dt_f}: {g} vs {c}")
            print(",".join([repr(w_f), repr(dt_f)] + [text(v) for v in c_phi + c_gamma]))


if __name__ == "__main__":
    main()
