#!/usr/bin/env python3
"""Prints the constants of src/portable_math.cpp (pavise::pm), computed here with mpmath at 200 bits.

  python3 host_tools/scripts/portable_math_constants.py

- the Cody-Waite split of pi/2: three 33-bit parts (k * part is exact for |k| < 2^20) and a rounded 53-bit tail;
- pi/2 and pi as double-double (hi + lo);
- atan(i / 16), i = 1..16, as double-double;
- the Taylor coefficients 1/n! and 1/(2k+1), rounded to nearest (they are exact rationals, printed for reference).
Doubles are printed with repr(), which round-trips exactly.
"""
from fractions import Fraction

import mpmath

mpmath.mp.prec = 200


def frac(v):
    m, e = mpmath.mpf(v).man_exp
    return Fraction(int(m)) * (Fraction(2) ** int(e))


def top_bits(v, nbits):
    """v (> 0, a Fraction) truncated to its nbits leading bits."""
    e = 0
    while Fraction(2) ** (e + 1) <= v:
        e += 1
    while Fraction(2) ** e > v:
        e -= 1
    scale = Fraction(2) ** (nbits - 1 - e)
    return Fraction(int(v * scale)) / scale


def dd(v):
    hi = float(v)
    lo = float(v - Fraction(hi))
    return hi, lo


half_pi = frac(mpmath.pi / 2)
rest = half_pi
parts = []
for _ in range(3):
    p = top_bits(rest, 33)
    assert float(p) == p
    parts.append(p)
    rest -= p
parts.append(Fraction(float(rest)))
for i, p in enumerate(parts):
    print(f"kPio2Part{i + 1} = {float(p)!r}")
print("representation error of pi/2:", float(abs(half_pi - sum(parts))))
print("pi/2 hi, lo =", dd(half_pi))
print("pi hi, lo =", dd(frac(mpmath.pi)))
print("2/pi =", float(frac(2 / mpmath.pi)))
for i in range(1, 17):
    h, l = dd(frac(mpmath.atan(mpmath.mpf(i) / 16)))
    print(f"  {{{h!r}, {l!r}}},  // atan({i}/16)")
for n in range(3, 21):
    print(f"1/{n}! = {float(Fraction(1, mpmath.factorial(n).__int__()))!r}")
for k in range(1, 8):
    print(f"1/{2 * k + 1} = {float(Fraction(1, 2 * k + 1))!r}")
