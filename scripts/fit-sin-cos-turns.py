#!/usr/bin/env python3
"""Coefficients of judder-det's sin_cos_turns (crates/det/src/turns.rs).

sin 2πr = 2πr + r·r²·S(r²) and cos 2πr = 1 + r²·C(r²) on |r| ≤ 1/8, with S of
degree 5 and C of degree 6 fitted near-minimax (Chebyshev fit, 50 digits) to
(sin 2πr / r − 2π)/r² and (cos 2πr − 1)/r². Prints the coefficients, lowest
power first, in their shortest round-trip form, and the worst relative error of
the rounded polynomials (exact arithmetic) over |r| ≤ 1/8 in ulp.
Needs mpmath (Debian: python3-mpmath). Not run by the tests or CI.
"""
import mpmath as mp

mp.mp.dps = 50
TAU = 2 * mp.pi
Z_MAX = mp.mpf(1) / 64  # (1/8)²


def sin_tail(z):
    if z == 0:
        return -TAU**3 / 6
    r = mp.sqrt(z)
    return (mp.sin(TAU * r) / r - TAU) / z


def cos_tail(z):
    if z == 0:
        return -TAU**2 / 2
    r = mp.sqrt(z)
    return (mp.cos(TAU * r) - 1) / z


def worst_ulps(name, coefficients):
    worst = mp.mpf(0)
    for i in range(1, 4001):
        r = mp.mpf(i) / 4000 / 8
        z = r * r
        p = mp.mpf(0)
        for c in reversed(coefficients):
            p = p * z + mp.mpf(c)
        if name == "sin":
            approx, exact = r * (TAU + z * p), mp.sin(TAU * r)
        else:
            approx, exact = 1 + z * p, mp.cos(TAU * r)
        worst = max(worst, abs(approx - exact) / exact)
    return worst / mp.mpf(2) ** -53


for name, tail, terms in [("sin", sin_tail, 6), ("cos", cos_tail, 7)]:
    poly = mp.chebyfit(tail, [0, Z_MAX], terms)
    coefficients = [float(c) for c in reversed(poly)]
    print(f"{name.upper()}_TAIL = [{', '.join(repr(c) for c in coefficients)}]")
    print(f"  worst error {mp.nstr(worst_ulps(name, coefficients), 3)} ulp")
print(f"TAU_TAIL = {float(TAU - mp.mpf(float(TAU)))!r}")
