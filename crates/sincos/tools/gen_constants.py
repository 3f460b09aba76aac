#!/usr/bin/env python3
"""Derive every constant of dronegen-sincos (crates/sincos/src/lib.rs).

Rerun (from the repository root):

    python3 -m venv /tmp/sincos-venv
    /tmp/sincos-venv/bin/pip install mpmath==1.3.0
    /tmp/sincos-venv/bin/python crates/sincos/tools/gen_constants.py

It prints, in a few seconds:

1. The Cody-Waite split of pi/2 into three parts: C1 of 53 - K_BITS
   significant bits and C2 of 52 - K_BITS (so k*C1 and k*C2 are exact in f64
   for |k| < 2^K_BITS, and x - k*C1 - k*C2 is an exact Fast2Sum, see lib.rs),
   and C3, a full double.
2. A scan of every quadrant k with |k * pi/2| <= BOUND: the smallest distance
   between a double and a multiple of pi/2 there (how much cancellation the
   reduction has to survive), and the reduction's worst relative error.
3. Minimax polynomials for sin and cos on |r| <= R_MAX (a Remez exchange on the
   relative error, the coefficients rounded to f64 one at a time, each rounding
   followed by a refit of the remaining ones), with the achieved relative
   error of the rounded polynomials evaluated in exact arithmetic.
4. The Rust `const` lines, to paste into src/lib.rs (the sin coefficients
   negated, as NS0..NS5).

Only mpmath and the Python standard library are used (and remez.py, beside it).
"""

import math
import sys

import mpmath
from mpmath import mp, mpf

from remez import cos_f, cos_w, fit_rounded, log2, max_rel_err, round_bits, sin_f, sin_w

mp.dps = 90

# |k| < 2^K_BITS for every |x| <= BOUND (k = nearest integer to x * 2/pi).
K_BITS = 17
BOUND = 2.0**17
C1_BITS = 53 - K_BITS
C2_BITS = 52 - K_BITS
# Polynomial interval: pi/4 plus room for k rounded the "wrong" way when
# x*2/pi is within a rounding error (< 2^-35 here) of a half-integer.
R_MAX = mpf("0.7854")
# Terms of S(z) and K(z) (see section 3); `gen_constants.py 5 5` shows what one
# term fewer would give (sin 2^-47.5, cos 2^-53.3: too coarse).
SIN_TERMS = int(sys.argv[1]) if len(sys.argv) > 1 else 6
COS_TERMS = int(sys.argv[2]) if len(sys.argv) > 2 else 6


def to_f64(v):
    """Round an mpf to the nearest double (mpmath rounds correctly at 53 bits)."""
    with mpmath.workprec(53):
        return float(+v)


def sig_bits(f):
    """Number of significant bits of a double."""
    m, _ = math.frexp(abs(f))
    n = int(m * 2**53)
    while n and n % 2 == 0:
        n //= 2
    return n.bit_length()


# --------------------------------------------------------------------------
# 1. Cody-Waite split
# --------------------------------------------------------------------------
half_pi = mp.pi / 2
c1 = round_bits(half_pi, C1_BITS)
c2 = round_bits(half_pi - c1, C2_BITS)
c3 = to_f64(half_pi - c1 - c2)
parts = [to_f64(c1), to_f64(c2), c3]
assert mpf(parts[0]) == c1 and mpf(parts[1]) == c2
assert sig_bits(parts[0]) <= C1_BITS and sig_bits(parts[1]) <= C2_BITS
assert abs(BOUND * 2 / math.pi) + 1 < 2**K_BITS
split_err = abs(half_pi - sum(mpf(p) for p in parts))
two_over_pi = to_f64(2 / mp.pi)
assert two_over_pi == 2 / math.pi  # the same double as core's FRAC_2_PI

# --------------------------------------------------------------------------
# 2. Worst cancellation in the fast range, and the reduction error bound
# --------------------------------------------------------------------------
SCALE = 320
P = int(mpmath.nint(half_pi * mpf(2) ** SCALE))
k_max = int(BOUND / (math.pi / 2)) + 1
best = None
worst_ratio = None  # (k, d): the k with the smallest d / k
for k in range(1, k_max + 1):
    v = k * P
    e = v.bit_length() - 1 - SCALE  # k*pi/2 lies in [2^e, 2^(e+1))
    u = 1 << (e - 52 + SCALE)  # ulp there, scaled
    r = v % u
    d = min(r, u - r)
    if worst_ratio is None or d * worst_ratio[0] < worst_ratio[1] * k:
        worst_ratio = (k, d)
    if best is None or d < best[0]:
        best = (d, k)
r_min = mpf(best[0]) / mpf(2) ** SCALE
k_worst = best[1]
# Error of the reduced argument hi + lo against x - k*pi/2 (see lib.rs,
# `fast`): k*C1, x - k*C1, k*C2 and the Fast2Sum (hi, e) of x - k*C1 - k*C2
# are exact; what is not:
#   k*C3 rounded:                 |k| |C3| 2^-53
#   the split's truncation:       |k| |pi/2 - C1 - C2 - C3|
#   lo = e - k*C3 rounded:        2^-53 (|e| + |k C3|), |e| <= 2^-53 |hi|,
#                                 |hi| <= |R| + |k C3| (1 + 2^-52)
# so |error| <= A |k| + 2^-105 |R| with
A = (mpf(2) ** -52 * (1 + mpf(2) ** -51) * abs(mpf(c3)) + split_err)
# and the relative error is at most A |k| / |R| + 2^-105, largest where |R| / |k|
# is smallest:
k_ratio, d_ratio = worst_ratio[0], mpf(worst_ratio[1]) / mpf(2) ** SCALE
red_rel = A * k_ratio / d_ratio + mpf(2) ** -105

# --------------------------------------------------------------------------
# 3. Remez (remez.py)
# --------------------------------------------------------------------------
zmax = R_MAX**2
sin_c, sin_level = fit_rounded(sin_f, sin_w, SIN_TERMS - 1, mpf(0), zmax, to_f64)
cos_c, cos_level = fit_rounded(cos_f, cos_w, COS_TERMS - 1, mpf(0), zmax, to_f64)


def sin_poly(r):
    z = r * r
    return r + r * z * mpmath.polyval([mpf(c) for c in sin_c[::-1]], z)


def cos_poly(r):
    z = r * r
    return 1 - z / 2 + z * z * mpmath.polyval([mpf(c) for c in cos_c[::-1]], z)


sin_err = max_rel_err(sin_poly, mpmath.sin, R_MAX)
cos_err = max_rel_err(cos_poly, mpmath.cos, R_MAX)

# --------------------------------------------------------------------------
# 4. Report
# --------------------------------------------------------------------------
out = sys.stdout
print(f"# Cody-Waite: |k| < 2^{K_BITS}, C1 of {C1_BITS} bits, C2 of {C2_BITS}, BOUND = {BOUND:.0f}", file=out)
print(f"#   split error |pi/2 - C1 - C2 - C3| = 2^{log2(split_err):.1f}", file=out)
print(f"#   k_max = {k_max}; closest double to a multiple of pi/2 in range:", file=out)
print(f"#   k = {k_worst}, |x - k pi/2| = {mpmath.nstr(r_min, 6)} = 2^{log2(r_min):.2f}", file=out)
print(f"#   smallest |x - k pi/2| / |k|: k = {k_ratio}, |x - k pi/2| = 2^{log2(d_ratio):.2f}", file=out)
print(f"#   reduction error <= 2^{log2(A):.1f} |k| + 2^-105 |r|: relative <= 2^{log2(red_rel):.1f}", file=out)
print(f"# sin: {SIN_TERMS} terms, minimax level 2^{log2(sin_level):.2f}, "
      f"rounded coefficients 2^{log2(sin_err):.2f} (relative, |r| <= {R_MAX})", file=out)
print(f"# cos: {COS_TERMS} terms, minimax level 2^{log2(cos_level):.2f}, "
      f"rounded coefficients 2^{log2(cos_err):.2f} (relative, |r| <= {R_MAX})", file=out)
print()
names = ["C1", "C2", "C3"]
for name, p in zip(names, parts):
    print(f"const {name}: f64 = {p!r};")
for i, c in enumerate(sin_c):  # negated: lib.rs computes sin r = r - r z NS(z)
    print(f"const NS{i}: f64 = {-c!r};")
for i, c in enumerate(cos_c):
    print(f"const K{i}: f64 = {c!r};")
