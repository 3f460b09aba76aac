#!/usr/bin/env python3
"""Derive every constant of dronegen-sincos's f32 functions (crates/sincos/src/single.rs).

Rerun (from the repository root, venv as in gen_constants.py):

    /tmp/sincos-venv/bin/python crates/sincos/tools/gen_constants_f32.py

It prints, in a few seconds (output: gen_constants_f32.out):

1. The largest reduced argument R_MAX: pi/4 plus the room for k rounded the
   "wrong" way, which in f32 is not negligible (x * 2/pi is rounded to 24 bits).
2. The Cody-Waite split of pi/2 into four parts: C1 and C2 of 24 - K_BITS
   significant bits, C3 of 23 - K_BITS (so k*C1, k*C2 and k*C3 are exact in f32
   for |k| < 2^K_BITS), C4 a full f32, with checks of the conditions that make
   x - k*C1 exact and the two Fast2Sums of single.rs exact.
3. A scan of every quadrant k with |k pi/2| <= BOUND: the smallest distance
   between an f32 and a multiple of pi/2 there, and the reduction's worst
   relative error.
4. Minimax polynomials for sin and cos on |r| <= R_MAX (remez.py, coefficients
   rounded to f32 one at a time), with the relative error of the rounded
   polynomials in exact arithmetic.
5. The Rust `const` lines, to paste into src/single.rs (sin coefficients
   negated, as NS0..).
"""

import math
import struct
import sys

import mpmath
from mpmath import mp, mpf

from remez import cos_f, cos_w, fit_rounded, log2, max_rel_err, round_bits, sin_f, sin_w

mp.dps = 60

BOUND = 2.0**12
K_BITS = 12
SIN_TERMS = int(sys.argv[1]) if len(sys.argv) > 1 else 3
COS_TERMS = int(sys.argv[2]) if len(sys.argv) > 2 else 3


def to_f32(v):
    """Round an mpf to the nearest f32 (normal range)."""
    with mpmath.workprec(24):
        f = float(+v)
    assert struct.unpack("<f", struct.pack("<f", f))[0] == f
    return f


def f32_literal(f):
    """The shortest decimal that reads back as the f32 `f`."""
    for digits in range(1, 10):
        s = f"{f:.{digits}e}"
        if struct.unpack("<f", struct.pack("<f", float(s)))[0] == f:
            return repr(float(s)) if "e" not in repr(float(s)) else s
    raise AssertionError(f)


def lsb(v):
    """Weight of the last significant bit of an f32 value."""
    m, e = math.frexp(abs(v))  # v = m 2^e, m in [0.5, 1)
    n = int(m * 2**24)
    while n % 2 == 0:
        n //= 2
        e += 1
    return mpf(2) ** (e - 24)


def sig_bits(v):
    m, _ = math.frexp(abs(v))
    n = int(m * 2**24)
    while n and n % 2 == 0:
        n //= 2
    return n.bit_length()


half_pi = mp.pi / 2
c = to_f32(2 / mp.pi)  # core::f32::consts::FRAC_2_PI
assert c == float(struct.unpack("<f", struct.pack("<f", 2 / math.pi))[0])

# --------------------------------------------------------------------------
# 1. Largest |r|: k = round(fl(x c)), |x c - x 2/pi| <= BOUND |c - 2/pi|, and
#    the product's rounding is at most half an ulp of BOUND c.
# --------------------------------------------------------------------------
k_max = int(BOUND * 2 / math.pi + 0.5) + 1
assert k_max < 2**K_BITS
p_ulp = mpf(2) ** (math.frexp(BOUND * c)[1] - 24)
k_slack = BOUND * abs(mpf(c) - 2 / mp.pi) + p_ulp / 2
r_bound = (mpf(1) / 2 + k_slack) * half_pi
R_MAX = mpf(math.ceil(r_bound * 10**4)) / 10**4  # rounded up to 4 digits

# --------------------------------------------------------------------------
# 2. Cody-Waite split and its exactness conditions (single.rs, `fast`)
# --------------------------------------------------------------------------
c1 = round_bits(half_pi, 24 - K_BITS)
c2 = round_bits(half_pi - c1, 24 - K_BITS)
c3 = round_bits(half_pi - c1 - c2, 23 - K_BITS)
c4 = to_f32(half_pi - c1 - c2 - c3)
parts = [to_f32(c1), to_f32(c2), to_f32(c3), c4]
assert [mpf(p) for p in parts[:3]] == [c1, c2, c3]
assert sig_bits(parts[0]) <= 24 - K_BITS and sig_bits(parts[1]) <= 24 - K_BITS
assert sig_bits(parts[2]) <= 23 - K_BITS
split_err = abs(half_pi - sum(mpf(p) for p in parts))
# t1 = x - k C1 is exact: for k != 0, |x| >= 0.5 (x c >= 1/2), so x is a multiple
# of 2^-24, as k C1 is (C1 >= 1, 12 bits); |t1| <= R_MAX + k_max |pi/2 - C1| < 1.
assert lsb(parts[0]) >= mpf(2) ** -24
t1_max = R_MAX + k_max * abs(half_pi - c1)
assert t1_max < 1
# t2 = t1 - k C2 with its error e2 exact: Fast2Sum when |t1| >= |k C2|; else
# |t1 - k C2| < 2 k_max |C2|, a multiple of lsb(C2) (t1's grid 2^-24 is one), so
# exact if that is below 2^24 lsb(C2).
assert lsb(parts[1]) <= mpf(2) ** -24
assert 2 * k_max * abs(c2) <= 2**24 * lsb(parts[1])
# hi = t2 - k C3 with its error e3 exact, the same way (t2 is a multiple of
# lsb(C2) where it is that small).
assert lsb(parts[2]) <= lsb(parts[1])
assert 2 * k_max * abs(c3) <= 2**24 * lsb(parts[2])

# --------------------------------------------------------------------------
# 3. Worst cancellation in the fast range, and the reduction error bound
# --------------------------------------------------------------------------
SCALE = 200
P = int(mpmath.nint(half_pi * mpf(2) ** SCALE))
best = None
worst_ratio = None  # (k, d): the k with the smallest d / k
for k in range(1, k_max + 1):
    v = k * P
    e = v.bit_length() - 1 - SCALE  # k*pi/2 lies in [2^e, 2^(e+1))
    u = 1 << (e - 23 + SCALE)  # f32 ulp there, scaled
    r = v % u
    d = min(r, u - r)
    if worst_ratio is None or d * worst_ratio[0] < worst_ratio[1] * k:
        worst_ratio = (k, d)
    if best is None or d < best[0]:
        best = (d, k)
r_min = mpf(best[0]) / mpf(2) ** SCALE
k_worst = best[1]
k_ratio, d_ratio = worst_ratio[0], mpf(worst_ratio[1]) / mpf(2) ** SCALE
# r = hi - nlo with nlo = k C4 - (e2 + e3) (single.rs): the split's truncation
# k |delta|, k C4 rounded (2^-24 relative), then two more roundings of nlo,
# so |error| <= A |k| + B (|e2| + |e3|) with
u = mpf(2) ** -24
A = split_err + (2 * u + u * u) * abs(c4)
B = 2 * u + u * u
# e2 != 0 only where |t2| >= 2^24 lsb(C2), e3 != 0 only where |hi| >= 2^24
# lsb(C3) (below, the differences are exact); |e2| <= u |t2|, |e3| <= u |hi|,
# and |t2| <= |hi| + k_max |C3| (1 + u), |hi| <= |r| + k_max |C4| (1 + u), so
# B (|e2| + |e3|) / |r| is largest at the smallest such |r|:
r_e3 = 2**24 * lsb(parts[2]) - k_max * abs(c4) * (1 + u) - A * k_max
hi_at = r_e3 + k_max * abs(c4) * (1 + u)
rel_e = B * u * (2 * hi_at + k_max * abs(c3) * (1 + u)) / r_e3
red_rel = A * k_ratio / d_ratio + rel_e

# --------------------------------------------------------------------------
# 4. Remez (remez.py)
# --------------------------------------------------------------------------
zmax = R_MAX**2
sin_c, sin_level = fit_rounded(sin_f, sin_w, SIN_TERMS - 1, mpf(0), zmax, to_f32)
cos_c, cos_level = fit_rounded(cos_f, cos_w, COS_TERMS - 1, mpf(0), zmax, to_f32)


def sin_poly(r):
    z = r * r
    return r + r * z * mpmath.polyval([mpf(c) for c in sin_c[::-1]], z)


def cos_poly(r):
    z = r * r
    return 1 - z / 2 + z * z * mpmath.polyval([mpf(c) for c in cos_c[::-1]], z)


sin_err = max_rel_err(sin_poly, mpmath.sin, R_MAX)
cos_err = max_rel_err(cos_poly, mpmath.cos, R_MAX)

# --------------------------------------------------------------------------
# 5. Report
# --------------------------------------------------------------------------
print(f"# BOUND = {BOUND:.0f}: |k| <= k_max = {k_max} < 2^{K_BITS}; "
      f"|r| <= {mpmath.nstr(r_bound, 8)} (R_MAX = {R_MAX})")
print(f"# Cody-Waite: C1, C2 of {24 - K_BITS} bits, C3 of {23 - K_BITS}, C4 a full f32; "
      f"split error |pi/2 - C1 - C2 - C3 - C4| = 2^{log2(split_err):.1f}")
print(f"#   |t1| <= {mpmath.nstr(t1_max, 6)}; lsb C1, C2, C3 = 2^{log2(lsb(parts[0])):.0f}, "
      f"2^{log2(lsb(parts[1])):.0f}, 2^{log2(lsb(parts[2])):.0f}")
print(f"#   closest f32 to a multiple of pi/2 in range: k = {k_worst}, "
      f"|x - k pi/2| = {mpmath.nstr(r_min, 6)} = 2^{log2(r_min):.2f}")
print(f"#   smallest |x - k pi/2| / |k|: k = {k_ratio}, |x - k pi/2| = 2^{log2(d_ratio):.2f}")
print(f"#   reduction error <= 2^{log2(A):.1f} |k| + 2^{log2(B):.1f} (|e2| + |e3|): "
      f"relative <= 2^{log2(red_rel):.1f}")
print(f"# sin: {SIN_TERMS} terms, minimax level 2^{log2(sin_level):.2f}, "
      f"rounded coefficients 2^{log2(sin_err):.2f} (relative, |r| <= {R_MAX})")
print(f"# cos: {COS_TERMS} terms, minimax level 2^{log2(cos_level):.2f}, "
      f"rounded coefficients 2^{log2(cos_err):.2f} (relative, |r| <= {R_MAX})")
print()
for name, p in zip(["C1", "C2", "C3", "C4"], parts):
    print(f"const {name}: f32 = {f32_literal(p)};")
for i, v in enumerate(sin_c):  # negated: single.rs computes sin r = r - r z NS(z)
    print(f"const NS{i}: f32 = {f32_literal(-v)};")
for i, v in enumerate(cos_c):
    print(f"const K{i}: f32 = {f32_literal(v)};")
