#!/usr/bin/env python3
"""Fits the polynomials of src/core/fast_math.h (near-minimax Chebyshev fits, mpmath).

Prints each polynomial's coefficients (lowest degree first, as the header lists them)
and the fit's maximum absolute error; the header's figures come from this script:
    python3 scripts/fit_fast_math.py
"""
import mpmath as mp

mp.mp.dps = 40


def fit(name, f, interval, n):
    coeffs, err = mp.chebyfit(f, interval, n, error=True)
    print(f"{name}: {n} coefficients on [{mp.nstr(interval[0], 6)}, "
          f"{mp.nstr(interval[1], 6)}], max error {mp.nstr(err, 3)}")
    for c in reversed(coeffs):  # chebyfit lists the highest degree first
        print(f"    {mp.nstr(c, 12, strip_zeros=False)}f,")


def safe(f, at_zero):
    return lambda x: f(x) if x != 0 else mp.mpf(at_zero)


# atan(t) = t * A(t^2) for t in [0, 1].
fit("atan: A(s) = atan(sqrt s) / sqrt s", safe(lambda s: mp.atan(mp.sqrt(s)) / mp.sqrt(s), 1),
    [0, 1], 9)
# acos(x) = sqrt(1 - x) * C(x) for x in [0, 1].
fit("acos: C(x) = acos(x) / sqrt(1 - x)",
    lambda x: mp.acos(x) / mp.sqrt(1 - x) if x < 1 else mp.sqrt(2), [0, 1], 8)
# sin(r) = r * S(r^2), cos(r) = K(r^2) for |r| <= pi / 4.
q = (mp.pi / 4) ** 2
fit("sin: S(s) = sin(sqrt s) / sqrt s", safe(lambda s: mp.sin(mp.sqrt(s)) / mp.sqrt(s), 1),
    [0, q], 5)
fit("cos: K(s) = cos(sqrt s)", lambda s: mp.cos(mp.sqrt(s)), [0, q], 5)
