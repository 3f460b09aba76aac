#!/usr/bin/env python3
"""Correctly rounded sin and cos at hard and random points, for tests/reference.rs.

std's f64::sin / f64::cos are the crate's yardstick, but not the truth: on
glibc 2.36, cos(6381956970095103 * 2^797) is 8 ulp from the correctly rounded
value. tests/reference.rs checks the crate against these values instead.

Rerun (from the repository root, venv as in gen_constants.py):

    /tmp/sincos-venv/bin/python crates/sincos/tools/reference_values.py \
        > crates/sincos/tests/common/reference.rs
"""

import math
import random
import struct

import mpmath
from mpmath import mp, mpf

mp.dps = 800  # x up to 1.8e308: 309 digits of integer part, then ~490 to spare


def bits(f):
    return struct.unpack("<Q", struct.pack("<d", f))[0]


def f64(v):
    with mpmath.workprec(53):
        return float(+v)


def nearest_multiple(k):
    return f64(k * mp.pi / 2)


points = []
# the closest double to a multiple of pi/2 of all (Kahan-McDonald; Muller)
worst = math.ldexp(6381956970095103, 797)
points += [worst, math.nextafter(worst, 0), math.nextafter(worst, math.inf)]
# gen_constants.py: the closest approach in the fast range, the smallest |r|/|k|
for k in (29, 1081409, 1, 2, 3, 4, 1000000, -29):
    x = nearest_multiple(k)
    points += [x, math.nextafter(x, -math.inf), math.nextafter(x, math.inf)]
points += [
    1.0, 0.5, 2.0, 3.0, -3.0, 0.7853981633974483, 2097152.0, math.nextafter(2097152.0, math.inf),
    1e22, -1e22, 1e300, math.ldexp(1, 1023), 1.7976931348623157e308, -1.7976931348623157e308,
    2.0**-26, 1e-8, 1e-5, 0.1, 1e6, 1e10, 1e15, 1e100, 1e200,
]
rng = random.Random(20240)
for _ in range(60):
    points.append(rng.uniform(-4 * math.pi, 4 * math.pi))
for _ in range(40):
    points.append(math.copysign(10 ** rng.uniform(-10, 308), rng.choice((-1, 1))))

print("//! Correctly rounded `(x, sin x, cos x)` as bit patterns, from")
print("//! `tools/reference_values.py` (mpmath, 800 digits). Do not edit.")
print()
print("pub const REFERENCE: &[(u64, u64, u64)] = &[")
for x in points:
    xm = mpf(x)
    s, c = f64(mpmath.sin(xm)), f64(mpmath.cos(xm))
    print(f"    (0x{bits(x):016x}, 0x{bits(s):016x}, 0x{bits(c):016x}), // {x!r}")
print("];")
