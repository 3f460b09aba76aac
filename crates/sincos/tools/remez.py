"""The minimax machinery shared by gen_constants.py (f64) and
gen_constants_f32.py (f32): a Remez exchange on the relative error, the
coefficients rounded one at a time (each rounding followed by a refit of the
remaining ones), and the functions fitted for sin and cos.

The callers set mpmath's working precision (mp.dps) before calling.
"""

import mpmath
from mpmath import mp, mpf


def round_bits(v, bits):
    """v rounded to `bits` significant bits."""
    if v == 0:
        return mpf(0)
    e = int(mpmath.floor(mpmath.log(abs(v), 2)))
    scale = mpf(2) ** (bits - 1 - e)
    return mpmath.nint(v * scale) / scale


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


def fit_rounded(f, w, n, a, b, to_float):
    """Minimax fit, then round c_0 with `to_float`, refit c_1.., round c_1, ..."""
    fixed = []
    for j in range(n + 1):
        def fj(z, j=j):
            return (f(z) - sum(mpf(c) * z**i for i, c in enumerate(fixed))) / z**j

        def wj(z, j=j):
            return w(z) * z**j

        c, lev = remez(fj, wj, n - j, a, b)
        if j == 0:
            level = lev
        fixed.append(to_float(c[0]))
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


def max_rel_err(poly, exact, r_max, samples=4000):
    """Largest |poly(r) / exact(r) - 1| sampled on (0, r_max]."""
    worst = mpf(0)
    for i in range(1, samples + 1):
        r = r_max * i / samples
        worst = max(worst, abs(poly(r) / exact(r) - 1))
    return worst



def log2(v):
    return float(mpmath.log(v, 2)) if v > 0 else float("-inf")
