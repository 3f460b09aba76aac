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

Only mpmath and the Python standard library are used.
"""

import math
import sys

import mpmath
from mpmath import mp, mpf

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


def round_bits(v, bits):
    """v rounded to `bits` significant bits."""
    if v == 0:
        return mpf(0)
    e = int(mpmath.floor(mpmath.log(abs(v), 2)))
    scale = mpf(2) ** (bits - 1 - e)
    return mpmath.nint(v * scale) / scale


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
# 3. Remez
# --------------------------------------------------------------------------


def golden_max(g, a, b, iters=60):
    """Maximise g on [a, b] (unimodal near the grid extremum)."""
    phi = (mpmath.sqrt(5) - 1) / 2
    x1 = b - phi * (b - a)
    x2 = a + phi * (b - a)
    f1, f2 = g(x1), g(x2)
    for _ in range(iters):
        if f1 > f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - phi * (b - a)
            f1 = g(x1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + phi * (b - a)
            f2 = g(x2)
    return (x1, f1) if f1 > f2 else (x2, f2)


def remez(f, w, n, a, b, grid=3000, tol=mpf("1e-12")):
    """Coefficients c_0..c_n minimising max |w(z) (f(z) - sum c_j z^j)| on [a, b].

    w may vanish at a (then a is never a reference point: the error is 0 there).
    """
    m = n + 2
    ref = [a + (b - a) * (1 - mpmath.cos(mp.pi * (i + 1) / m)) / 2 for i in range(m)]
    xs = [a + (b - a) * (1 - mpmath.cos(mp.pi * i / (grid - 1))) / 2 for i in range(grid)]
    xs = [x for x in xs if w(x) != 0]
    fx = [f(x) for x in xs]
    wx = [w(x) for x in xs]
    for _ in range(60):
        mat = mpmath.matrix(m, m)
        rhs = mpmath.matrix(m, 1)
        for i, z in enumerate(ref):
            for j in range(n + 1):
                mat[i, j] = z**j
            mat[i, n + 1] = (-1) ** i / w(z)
            rhs[i] = f(z)
        sol = mpmath.lu_solve(mat, rhs)
        c = [sol[j] for j in range(n + 1)]

        def err(z, c=c):
            return w(z) * (f(z) - mpmath.polyval(c[::-1], z))

        ex = [wx[i] * (fx[i] - mpmath.polyval(c[::-1], x)) for i, x in enumerate(xs)]
        # local extrema of the sampled error (endpoints included)
        cand = []
        for i in range(len(xs)):
            left = ex[i - 1] if i > 0 else None
            right = ex[i + 1] if i + 1 < len(xs) else None
            v = abs(ex[i])
            if (left is None or v >= abs(left)) and (right is None or v >= abs(right)):
                cand.append(i)
        pts = []
        for i in cand:
            if 0 < i < len(xs) - 1:
                z, _ = golden_max(lambda t: abs(err(t)), xs[i - 1], xs[i + 1])
            else:
                z = xs[i]
            pts.append((z, err(z)))
        # keep the largest of each run of equal signs
        alt = []
        for z, e in pts:
            if alt and (alt[-1][1] > 0) == (e > 0):
                if abs(e) > abs(alt[-1][1]):
                    alt[-1] = (z, e)
            else:
                alt.append((z, e))
        while len(alt) > m:
            if abs(alt[0][1]) < abs(alt[-1][1]):
                alt.pop(0)
            else:
                alt.pop()
        if len(alt) < m:
            raise RuntimeError("Remez: lost alternation")
        ref = [z for z, _ in alt]
        hi = max(abs(e) for _, e in alt)
        lo = min(abs(e) for _, e in alt)
        if (hi - lo) / hi < tol:
            break
    return c, hi


def fit_rounded(f, w, n, a, b):
    """Minimax fit, then round c_0, refit c_1.., round c_1, ... (all f64)."""
    fixed = []
    for j in range(n + 1):
        def fj(z, j=j):
            return (f(z) - sum(mpf(c) * z**i for i, c in enumerate(fixed))) / z**j

        def wj(z, j=j):
            return w(z) * z**j

        c, lev = remez(fj, wj, n - j, a, b)
        if j == 0:
            level = lev
        fixed.append(to_f64(c[0]))
    return fixed, level


def sin_f(z):
    r = mpmath.sqrt(z)
    return (mpmath.sin(r) / r - 1) / z


def sin_w(z):
    r = mpmath.sqrt(z)
    return r * z / mpmath.sin(r) if z != 0 else mpf(0)


def cos_f(z):
    r = mpmath.sqrt(z)
    return (mpmath.cos(r) - 1 + z / 2) / z**2


def cos_w(z):
    return z**2 / mpmath.cos(mpmath.sqrt(z)) if z != 0 else mpf(0)


def max_rel_err(poly, exact, samples=4000):
    worst = mpf(0)
    for i in range(1, samples + 1):
        r = R_MAX * i / samples
        worst = max(worst, abs(poly(r) / exact(r) - 1))
    return worst


zmax = R_MAX**2
sin_c, sin_level = fit_rounded(sin_f, sin_w, SIN_TERMS - 1, mpf(0), zmax)
cos_c, cos_level = fit_rounded(cos_f, cos_w, COS_TERMS - 1, mpf(0), zmax)


def sin_poly(r):
    z = r * r
    return r + r * z * mpmath.polyval([mpf(c) for c in sin_c[::-1]], z)


def cos_poly(r):
    z = r * r
    return 1 - z / 2 + z * z * mpmath.polyval([mpf(c) for c in cos_c[::-1]], z)


sin_err = max_rel_err(sin_poly, mpmath.sin)
cos_err = max_rel_err(cos_poly, mpmath.cos)


def log2(v):
    return float(mpmath.log(v, 2)) if v > 0 else float("-inf")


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
