"""Independent numerics shared by the physics tests: bisection and golden-section search,
written here so that no closed form of analysis/ is used to locate anything."""
import math

import numpy as np


def bisect(f, lo, hi):
    """Root of f in [lo, hi] (sign change required), bisected until the bracket is one ulp."""
    flo, fhi = f(lo), f(hi)
    assert flo * fhi <= 0.0, "no sign change in [%r, %r]: f = %r, %r" % (lo, hi, flo, fhi)
    if flo == 0.0:
        return lo
    if fhi == 0.0:
        return hi
    while True:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            return mid
        fm = f(mid)
        if fm == 0.0:
            return mid
        if (fm < 0.0) == (flo < 0.0):
            lo, flo = mid, fm
        else:
            hi = mid


def golden_min(f, lo, hi, iters=120):
    """Golden-section minimisation of a unimodal f on [lo, hi]: (x_min, f(x_min))."""
    r = (math.sqrt(5.0) - 1.0) / 2.0
    x1, x2 = hi - r * (hi - lo), lo + r * (hi - lo)
    f1, f2 = f(x1), f(x2)
    for _ in range(iters):
        if f1 < f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - r * (hi - lo)
            f1 = f(x1)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + r * (hi - lo)
            f2 = f(x2)
    return (x1, f1) if f1 < f2 else (x2, f2)


def sampled_min(f, lo, hi, n=4001):
    """Minimum of f on [lo, hi]: dense sampling, golden refinement around an interior minimum."""
    x = np.linspace(lo, hi, n)
    y = np.array([f(v) for v in x])
    i = int(np.argmin(y))
    if 0 < i < n - 1:
        return min(golden_min(f, x[i - 1], x[i + 1])[1], y[i])
    return y[i]
