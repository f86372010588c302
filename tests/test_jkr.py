"""Tests of analysis.physics.jkr against independent numerics of eqs (4), (5) (Lupo et al. 2019;
docs/physics.md#jkr).

Every closed form of the module is compared with a value found here numerically from the
parametric curve F(a), delta(a) as printed in the paper: dense sampling + golden-section
minimisation, and bisection (tests/numerics.py, run to floating-point resolution, itself tested
against SciPy in tests/test_numerics.py) on the curve or on its derivative, which is derived here
by hand.  Where a test types a formula (3 pi gamma R*), it is the theory's value on the expected
side of the comparison, never a copy of the module's code.

Parameter grid: gamma 1e-4 .. 500 J/m2, R* 1e-6 .. 1e-3 m, E* 1e6 .. 1e11 Pa.
Tolerances are stated at each assertion; they are a few orders of magnitude above the
floating-point error of the respective numerical route.
"""
import functools
import itertools
import math

import numpy as np
import pytest

from numerics import bisect, golden_min

from analysis.physics import jkr
from analysis.physics.jkr import BREAKOFF_CONVENTIONS, DEFAULT_BREAKOFF, JKRContact, JKRContactV1, JKRCurve

GAMMAS = [1e-4, 2.87e-2, 1.0, 500.0]          # J/m2
RADII = [1e-6, 25e-6, 1e-4, 1e-3]             # m (R*)
MODULI = [1e6, 4e8 / 3, 5e9, 1e11]            # Pa (E*)
GRID = list(itertools.product(GAMMAS, RADII, MODULI))
# The extremes (plus the worked example of docs/physics.md#worked-numbers) for the
# time-stepping sweeps, which are costlier.
SWEEP_GRID = list(itertools.product([1e-4, 500.0], [1e-6, 1e-3], [1e6, 1e11])) + [(0.05, 25e-6, 4e8 / 3)]


# --------------------------------------------------------------------------------------------
# Independent numerics
# --------------------------------------------------------------------------------------------
def F_eq4(a, g, E, R):
    """Eq (4) as printed: F(a) = 4 E* a^3 / (3 R*) - 4 sqrt(pi gamma E*) a^(3/2)."""
    return 4.0 * E * a ** 3 / (3.0 * R) - 4.0 * np.sqrt(np.pi * g * E) * a ** 1.5


def d_eq5(a, g, E, R):
    """Eq (5) as printed: delta(a) = a^2 / R* - sqrt(4 pi gamma a / E*)."""
    return a ** 2 / R - np.sqrt(4.0 * np.pi * g * a / E)


def dF_da(a, g, E, R):
    """d/da of eq (4), by hand: 4 E* a^2 / R* - 6 sqrt(pi gamma E*) a^(1/2)."""
    return 4.0 * E * a * a / R - 6.0 * math.sqrt(math.pi * g * E) * math.sqrt(a)


def dd_da(a, g, E, R):
    """d/da of eq (5), by hand: 2 a / R* - sqrt(pi gamma / (E* a))."""
    return 2.0 * a / R - math.sqrt(math.pi * g / (E * a))


class Numerics:
    """Characteristic points of the JKR curve found numerically from eqs (4), (5)."""

    def __init__(self, g, E, R):
        self.g, self.E, self.R = g, E, R
        F = lambda a: float(F_eq4(a, g, E, R))
        D = lambda a: float(d_eq5(a, g, E, R))
        self.F, self.D = F, D
        # Bracket the interesting range without any closed form: double a until both the
        # force and the overlap have become positive (both are negative for small a).
        a_hi = 1e-30
        while F(a_hi) <= 0.0 or D(a_hi) <= 0.0:
            a_hi *= 2.0
        self.a_hi = a_hi
        a = np.linspace(0.0, a_hi, 20001)

        # Force minimum: dense sampling, then golden section (value) and bisection of the
        # hand-derived derivative (location).
        Fs = F_eq4(a, g, E, R)
        i = int(np.argmin(Fs))
        assert 0 < i < len(a) - 1
        self.a_F_golden, Fmin = golden_min(F, a[i - 1], a[i + 1])
        self.F_c = -Fmin
        self.F_c_sampled = -float(Fs[i])
        self.a_F = bisect(lambda x: dF_da(x, g, E, R), a[i - 1], a[i + 1])
        self.delta_F = D(self.a_F)

        # Turning point of delta(a): same two routes.
        Ds = d_eq5(a, g, E, R)
        j = int(np.argmin(Ds))
        assert 0 < j < len(a) - 1
        self.a_t_golden, self.delta_min = golden_min(D, a[j - 1], a[j + 1])
        self.delta_min_sampled = float(Ds[j])
        self.a_t = bisect(lambda x: dd_da(x, g, E, R), a[j - 1], a[j + 1])
        self.F_t = F(self.a_t)

        # Zero overlap on the stable branch.
        self.a_0 = bisect(D, self.a_t, a_hi)
        self.F_0 = F(self.a_0)

        # EDEM cut-off: the radius on the unstable branch (a < a_F) where F = eq (8)'s value.
        self.F_eq8 = 1.5 * math.pi * g * R
        self.a_c = bisect(lambda x: F(x) + self.F_eq8, 0.0, self.a_F)
        self.delta_c = D(self.a_c)
        self.a_c_stable = self.a_stable(self.delta_c)
        self.F_before_edem = F(self.a_c_stable)

    def a_stable(self, delta):
        """Contact radius on the stable branch (a >= a_t) for overlap delta, by bisection."""
        hi = self.a_hi
        while self.D(hi) <= delta:
            hi *= 2.0
        return bisect(lambda x: self.D(x) - delta, self.a_t, hi)

    def F_stable(self, delta):
        return self.F(self.a_stable(delta))

    def breakoff_overlap(self, breakoff):
        return {"edem": self.delta_c, "force-minimum": self.delta_F,
                "turning-point": self.delta_min}[breakoff]

    def force_before_breakoff(self, breakoff):
        return {"edem": self.F_before_edem, "force-minimum": -self.F_c,
                "turning-point": self.F_t}[breakoff]


@functools.lru_cache(maxsize=None)
def numerics(g, E, R):
    return Numerics(g, E, R)


def approx_msg(name, expected, got):
    return "%s: expected %r, got %r (rel diff %.3g)" % (
        name, expected, got, abs(got - expected) / abs(expected) if expected else abs(got))


# --------------------------------------------------------------------------------------------
# Sanity of the independent numerics themselves (against docs/physics.md#worked-numbers)
# --------------------------------------------------------------------------------------------
def test_numerics_reproduce_physics_md_example():
    # docs/physics.md#worked-numbers: E* = 1.333e8 Pa, R* = 25 um, gamma = 0.05 J/m2:
    # F_c = 1.178e-5 N, delta_F = -1.867e-8 m, delta_min = -3.883e-8 m (4 s.f.).
    n = numerics(0.05, 4e8 / 3, 25e-6)
    assert n.F_c == pytest.approx(1.178e-5, abs=0.0005e-5), approx_msg("F_c", 1.178e-5, n.F_c)
    assert n.delta_F == pytest.approx(-1.867e-8, abs=0.0005e-8), approx_msg("delta_F", -1.867e-8, n.delta_F)
    assert n.delta_min == pytest.approx(-3.883e-8, abs=0.0005e-8), approx_msg("delta_min", -3.883e-8, n.delta_min)
    # The sampled and refined minima agree (the grid is fine enough to locate them).
    assert n.F_c_sampled == pytest.approx(n.F_c, rel=1e-6)
    assert n.delta_min_sampled == pytest.approx(n.delta_min, rel=1e-6)
    # Golden-section argmin and derivative root agree to ~sqrt(machine eps).
    assert n.a_F_golden == pytest.approx(n.a_F, rel=1e-6)
    assert n.a_t_golden == pytest.approx(n.a_t, rel=1e-6)


def test_pulloff_independent_of_modulus_and_physics_md_numbers():
    # docs/physics.md#worked-numbers: gamma = 170 J/m2 gives 0.040 N with R* = 25 um, 0.050 N
    # with R* = 31.25 um (3 pi 170 25e-6 = 0.04006 N; 3 pi 170 31.25e-6 = 0.05007 N).
    Fs = [numerics(170.0, E, 25e-6).F_c for E in (1e6, 1e11)]
    assert Fs[0] == pytest.approx(Fs[1], rel=1e-12), "F_c depends on E*: %r vs %r" % tuple(Fs)
    assert Fs[0] == pytest.approx(0.040, abs=0.0005)
    assert numerics(170.0, 1e8, 31.25e-6).F_c == pytest.approx(0.050, abs=0.0005)


# --------------------------------------------------------------------------------------------
# Closed forms vs numerics over the whole grid
# --------------------------------------------------------------------------------------------
# Maugis (2000), Contact, Adhesion and Rupture of Elastic Solids, ch. 5 (JKR), in his reduced
# variables: A = a / (pi w R^2 / K)^(1/3), P = F / (pi w R), D = delta / (pi^2 w^2 R / K^2)^(1/3),
# with K = 4 E* / 3 and the work of adhesion w = 2 gamma (Lupo's gamma is per surface); the
# curve is P = A^3 - sqrt(6 A^3), D = A^2 - (2/3) sqrt(6 A), the same for every material.
MAUGIS_POINTS = {  # A: (P, D), by hand from the reduced curve
    1.0: (1.0 - math.sqrt(6.0), 1.0 - 2.0 / 3.0 * math.sqrt(6.0)),       # -1.449489742783178, -0.632993161855452
    1.5 ** (1.0 / 3.0): (-1.5, 1.5 ** (2.0 / 3.0) - 2.0 / 3.0 * math.sqrt(6.0) * 1.5 ** (1.0 / 6.0)),  # force minimum
    6.0 ** (1.0 / 3.0): (0.0, 6.0 ** (2.0 / 3.0) - 2.0 / 3.0 * 6.0 ** (2.0 / 3.0)),  # F = 0: P = 0, D = 6^(2/3) / 3
    2.0: (8.0 - 4.0 * math.sqrt(3.0), 4.0 - 4.0 / math.sqrt(3.0)),
}


@pytest.mark.parametrize("g,R,E", GRID)
def test_curve_collapses_onto_maugis_reduced_jkr_curve(g, R, E):
    """The module's F(a), delta(a) in Maugis' reduced variables: his curve at four hand-evaluated
    points (rel 1e-12, the reduction costs a few ulps), and the force minimum P = -1.5 at
    A = 1.5^(1/3)."""
    c = JKRCurve(g, E, R)
    w, K = 2.0 * g, 4.0 * E / 3.0
    a_unit, F_unit, d_unit = (math.pi * w * R * R / K) ** (1 / 3), math.pi * w * R, (math.pi ** 2 * w * w * R / K ** 2) ** (1 / 3)
    for A, (P, D) in MAUGIS_POINTS.items():
        got_P = float(c.force_of_radius(A * a_unit)) / F_unit
        got_D = float(c.overlap_of_radius(A * a_unit)) / d_unit
        assert got_P == pytest.approx(P, rel=1e-12, abs=1e-12), "A = %.6g: expected P = %r (Maugis), got %r" % (A, P, got_P)
        assert got_D == pytest.approx(D, rel=1e-12), "A = %.6g: expected D = %r (Maugis), got %r" % (A, D, got_D)
    assert c.pulloff_force / F_unit == pytest.approx(1.5, rel=1e-12), \
        "expected the pull-off 1.5 pi w R* (Maugis), got %r pi w R*" % (c.pulloff_force / F_unit)


@pytest.mark.parametrize("g,R,E", GRID)
def test_force_minimum(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    # F_c = 3 pi gamma R*: golden-section minimum of eq (4); its error is O(eps): rel 1e-12.
    assert c.pulloff_force == pytest.approx(n.F_c, rel=1e-12), approx_msg("F_c", n.F_c, c.pulloff_force)
    # a_F: root of the hand-derived dF/da by bisection: rel 1e-12.
    assert c.radius_at_force_minimum == pytest.approx(n.a_F, rel=1e-12), \
        approx_msg("a_F", n.a_F, c.radius_at_force_minimum)
    # delta_F = delta(a_F) from eq (5); eq (5) loses ~1 digit to cancellation there: rel 1e-11.
    assert c.overlap_at_force_minimum == pytest.approx(n.delta_F, rel=1e-11), \
        approx_msg("delta_F", n.delta_F, c.overlap_at_force_minimum)
    assert c.overlap_at_force_minimum < 0.0
    # The stable-branch solve at delta_F gives the force minimum: rel 1e-11.
    assert c.force_of_overlap(n.delta_F) == pytest.approx(-n.F_c, rel=1e-11)


@pytest.mark.parametrize("g,R,E", GRID)
def test_zero_overlap_point(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    # a_0: bisection of eq (5) = 0 on the stable branch: rel 1e-12.
    assert c.snap_in_radius == pytest.approx(n.a_0, rel=1e-12), approx_msg("a_0", n.a_0, c.snap_in_radius)
    # F(a_0) = -(8/9) F_c, both sides numerical: rel 1e-11.
    assert n.F_0 / n.F_c == pytest.approx(-8.0 / 9.0, rel=1e-11), approx_msg("F(0)/F_c", -8 / 9, n.F_0 / n.F_c)
    assert c.snap_in_force == pytest.approx(n.F_0, rel=1e-11), approx_msg("F(delta=0)", n.F_0, c.snap_in_force)
    assert c.force_of_overlap(0.0) == pytest.approx(n.F_0, rel=1e-11)
    assert c.radius_of_overlap(0.0) == pytest.approx(n.a_0, rel=1e-12)


@pytest.mark.parametrize("g,R,E", GRID)
def test_turning_point(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    # a_t: bisection of the hand-derived d delta/da: rel 1e-12.
    assert c.turning_point_radius == pytest.approx(n.a_t, rel=1e-12), \
        approx_msg("a_t", n.a_t, c.turning_point_radius)
    # delta_min: golden-section minimum of eq (5): rel 1e-12.
    assert c.turning_point_overlap == pytest.approx(n.delta_min, rel=1e-12), \
        approx_msg("delta_min", n.delta_min, c.turning_point_overlap)
    # F at the turning point = -(5/9) F_c: rel 1e-11.
    assert n.F_t / n.F_c == pytest.approx(-5.0 / 9.0, rel=1e-11), approx_msg("F_t/F_c", -5 / 9, n.F_t / n.F_c)
    assert c.turning_point_force == pytest.approx(n.F_t, rel=1e-11), approx_msg("F_t", n.F_t, c.turning_point_force)
    # The stable solve at the closed-form delta_min lands on the turning point.  There F and a
    # move like sqrt(delta - delta_min): an error e ~ 1e-14 of delta/delta_s + 3 (rounding of
    # the two routes to delta_min) gives s = u - 1 ~ sqrt(e/6) ~ 4e-8, i.e. ~1e-7 relative.
    assert c.force_of_overlap(c.turning_point_overlap) == pytest.approx(n.F_t, rel=1e-7)
    assert c.radius_of_overlap(c.turning_point_overlap) == pytest.approx(n.a_t, rel=1e-7)


@pytest.mark.parametrize("g,R,E", GRID)
def test_edem_cutoff(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    # a_c: bisection of F(a) = -1.5 pi gamma R* on the unstable branch (0, a_F): rel 1e-12.
    assert c.edem_cutoff_radius == pytest.approx(n.a_c, rel=1e-12), approx_msg("a_c", n.a_c, c.edem_cutoff_radius)
    # F(a_c) from eq (4) with the module's a_c equals eq (8)'s value (magnitude): rel 1e-11.
    F_ac = float(F_eq4(c.edem_cutoff_radius, g, E, R))
    assert F_ac == pytest.approx(-c.eq8_pullout_force, rel=1e-11), approx_msg("F(a_c)", -c.eq8_pullout_force, F_ac)
    assert c.eq8_pullout_force == pytest.approx(0.5 * n.F_c, rel=1e-12)
    # delta_c = delta(a_c): rel 1e-11.
    assert c.edem_cutoff_overlap == pytest.approx(n.delta_c, rel=1e-11), \
        approx_msg("delta_c", n.delta_c, c.edem_cutoff_overlap)
    # a_c lies on the unstable branch and delta_c just above delta_min, below delta_F.
    assert c.edem_cutoff_radius < n.a_t
    assert n.delta_min < c.edem_cutoff_overlap < n.delta_F < 0.0
    assert (c.edem_cutoff_overlap - n.delta_min) / abs(n.delta_min) < 0.01


@pytest.mark.parametrize("breakoff", BREAKOFF_CONVENTIONS)
@pytest.mark.parametrize("g,R,E", GRID)
def test_breakoff_overlap_and_force(g, R, E, breakoff):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    exp_d = n.breakoff_overlap(breakoff)
    got_d = c.breakoff_overlap(breakoff)
    assert got_d == pytest.approx(exp_d, rel=1e-11), approx_msg("break-off overlap (%s)" % breakoff, exp_d, got_d)
    exp_F = n.force_before_breakoff(breakoff)
    got_F = c.force_before_breakoff(breakoff)
    # Numerical route: stable-branch bisection of eq (5) at the break-off overlap, then eq (4).
    assert got_F == pytest.approx(exp_F, rel=1e-10), approx_msg("force before break-off (%s)" % breakoff, exp_F, got_F)
    pts = c.points(breakoff)
    assert pts["breakoff"] == breakoff
    assert pts["breakoff_overlap_m"] == got_d and pts["force_before_breakoff_N"] == got_F


def F_hat(u):
    """Eq (4) with a = a_t u^2, a_t^3 = pi gamma R*^2 / (4 E*), in units of F_s = pi gamma R*:
    4 E* a^3 / (3 R*) = F_s u^6 / 3 and 4 sqrt(pi gamma E*) a^(3/2) = 2 F_s u^3."""
    return u ** 6 / 3.0 - 2.0 * u ** 3


def delta_hat(u):
    """Eq (5) with a = a_t u^2, in units of delta_s = a_t^2 / R*: a^2 / R* = delta_s u^4 and
    sqrt(4 pi gamma a / E*) = 4 delta_s u."""
    return u ** 4 - 4.0 * u


def edem_breakoff_fraction():
    """F/F_c on the stable branch at EDEM's cut-off overlap, from the dimensionless eqs (4)-(5)
    (docs/physics.md#jkr-characteristic-points), every point found numerically:
    F_c = -min F_hat (golden section); u_c: F_hat(u_c) = -1.5 (eq 8) on the unstable branch
    (0, 1) (bisection); delta_c = delta_hat(u_c); u_s >= 1: delta_hat(u_s) = delta_c (bisection
    on [1, 2], where delta_hat runs from -3 to 8)."""
    _, F_hat_min = golden_min(F_hat, 0.0, 2.0)
    u_c = bisect(lambda u: F_hat(u) + 1.5, 0.0, 1.0)
    delta_c = delta_hat(u_c)
    u_s = bisect(lambda u: delta_hat(u) - delta_c, 1.0, 2.0)
    return F_hat(u_s) / -F_hat_min, u_c, delta_c, u_s


# docs/physics.md#jkr-characteristic-points: -0.61072576122303114 (40-digit evaluation of the
# same three steps), quoted there to 12 figures.
EDEM_BREAKOFF_FRACTION = -0.610725761223


def test_edem_breakoff_force_fraction():
    ratio, u_c, delta_c, u_s = edem_breakoff_fraction()
    # The bisections end at one ulp in u.  delta_c carries the error of u_c times
    # |d delta_hat/du| ~ 3.5 (~1e-15); at u_s the stable branch has d delta_hat/du = 4 u_s^3 - 4
    # ~ 0.51, so u_s is good to ~1e-14 and F_hat (slope ~ -2.7) to ~5e-14 of F_c.  The golden
    # minimum value is exact to rounding (flat minimum).  Tolerance 1e-12 absolute on F/F_c:
    # the 12-figure literal is rounded by at most 5e-13, the solver adds ~5e-14.
    assert ratio == pytest.approx(EDEM_BREAKOFF_FRACTION, abs=1e-12), \
        approx_msg("EDEM break-off F/F_c (dimensionless)", EDEM_BREAKOFF_FRACTION, ratio)
    # Side facts of the derivation: a_c is on the unstable branch, delta_c just above delta_min.
    assert u_c < 1.0 < u_s, "expected u_c < 1 < u_s, got u_c = %r, u_s = %r" % (u_c, u_s)
    assert -3.0 < delta_c < -3.0 * (1 - 0.004), "expected delta_c/delta_s just above -3, got %r" % delta_c
    # The dimensional numerics of eqs (4)-(5) (bisections in a, at the worked example) agree:
    # they carry eq (5)'s cancellation near the turning point (~1e-11, see test_force_minimum).
    n = numerics(0.05, 4e8 / 3, 25e-6)
    assert n.F_before_edem / n.F_c == pytest.approx(ratio, rel=1e-10), \
        approx_msg("EDEM break-off F/F_c (eqs 4-5 in a)", ratio, n.F_before_edem / n.F_c)
    # And so does the module, over the whole grid (the fraction is free of gamma, E*, R*).
    for g, R, E in GRID:
        c = JKRCurve(g, E, R)
        got = c.force_before_breakoff() / c.pulloff_force
        assert got == pytest.approx(ratio, rel=1e-10), \
            approx_msg("module EDEM break-off F/F_c at gamma=%g, R*=%g, E*=%g" % (g, R, E), ratio, got)
    assert DEFAULT_BREAKOFF == "edem", "expected the default break-off 'edem', got %r" % DEFAULT_BREAKOFF


# --------------------------------------------------------------------------------------------
# Stable branch: a(delta), delta(a), warm starts, vectorised
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("g,R,E", GRID)
def test_round_trip_delta_a_delta(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    scale = abs(n.delta_min)
    deltas = np.concatenate([n.delta_min + scale * np.logspace(-14, 0, 15),
                             np.linspace(n.delta_min, 0.0, 11), np.linspace(0.0, 200 * scale, 21)])
    for d in deltas:
        a = c.radius_of_overlap(float(d))
        assert a >= n.a_t * (1 - 1e-13), "a(delta) = %r left the stable branch (a_t = %r)" % (a, n.a_t)
        back = float(d_eq5(a, g, E, R))
        # delta(a(delta)) = delta; absolute part covers the cancellation of eq (5) near delta = 0
        # (terms up to ~ 250 |delta_min| at the top of the range): rel 1e-12, abs 1e-12 |delta_min|.
        assert back == pytest.approx(float(d), rel=1e-12, abs=1e-12 * scale), approx_msg("delta(a(delta))", d, back)


@pytest.mark.parametrize("g,R,E", GRID)
def test_round_trip_a_delta_a(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    # Away from the turning point (u = sqrt(a/a_t) >= 1.01): a(delta(a)) = a, rel 1e-10.
    for u in np.concatenate([np.linspace(1.01, 1.2, 8), np.linspace(1.2, 6.0, 13)]):
        a = n.a_t * u * u
        back = c.radius_of_overlap(float(d_eq5(a, g, E, R)))
        assert back == pytest.approx(a, rel=1e-10), approx_msg("a(delta(a)) at u=%.3f" % u, a, back)
    # Closer to the turning point a(delta) is ill-conditioned (d delta/da = 0 at u = 1): with
    # s = u - 1 the overlap changes by ~6 s^2 delta_s, so an O(eps |delta_min|) error of delta
    # moves a by ~ eps / s.  Tolerance rel 1e-13 / s.
    for s in np.logspace(-6, -2, 5):
        a = n.a_t * (1 + s) ** 2
        back = c.radius_of_overlap(float(d_eq5(a, g, E, R)))
        assert back == pytest.approx(a, rel=1e-13 / s), approx_msg("a(delta(a)) at s=%.1e" % s, a, back)


@pytest.mark.parametrize("g,R,E", GRID[::5])
def test_force_of_overlap_vs_bisection(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    for d in np.linspace(n.delta_min * (1 - 1e-3), 50 * abs(n.delta_min), 17):
        exp = n.F_stable(float(d))
        got = c.force_of_overlap(float(d))
        assert got == pytest.approx(exp, rel=1e-10, abs=1e-12 * n.F_c), approx_msg("F(delta=%r)" % d, exp, got)


@pytest.mark.parametrize("g,R,E", GRID[::3])
def test_warm_start_matches_cold(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    scale = abs(n.delta_min)
    deltas = [n.delta_min, n.delta_min * (1 - 1e-9), n.delta_F, 0.0, 3 * scale, 1000 * scale]
    guesses = [0.5, 1.0, 1.0 + 1e-12, 1.5, 3.0, 100.0, math.inf, math.nan]
    for d in deltas:
        cold = c.stable_u(d)
        assert cold >= 1.0
        for ug in guesses + [cold * (1 - 1e-3), cold * (1 + 1e-3)]:
            warm = c.stable_u(d, ug)
            # Same root from any start: rel 1e-14 on u.
            assert warm == pytest.approx(cold, rel=1e-14), \
                "delta=%r, guess %r: warm %r vs cold %r" % (d, ug, warm, cold)
        a_cold = c.radius_of_overlap(d)
        assert c.radius_of_overlap(d, a_guess=a_cold * 1.3) == pytest.approx(a_cold, rel=1e-13)


@pytest.mark.parametrize("g,R,E", GRID[::3])
def test_vectorised_force_matches_scalar(g, R, E):
    c = JKRCurve(g, E, R)
    n = numerics(g, E, R)
    scale = abs(n.delta_min)
    d = np.concatenate([n.delta_min + scale * np.logspace(-12, 0, 7), np.linspace(n.delta_min, 500 * scale, 60)])
    vec = c.force_of_overlap_array(d)
    scal = np.array([c.force_of_overlap(float(x)) for x in d])
    np.testing.assert_allclose(vec, scal, rtol=1e-13, atol=1e-14 * n.F_c)
    # Below the turning point: NaN in the array form, ValueError in the scalar form.
    below = np.array([n.delta_min * 1.01, n.delta_min * 10])
    assert np.all(np.isnan(c.force_of_overlap_array(below)))
    with pytest.raises(ValueError):
        c.force_of_overlap(float(below[0]))
    # Shapes are kept.
    assert c.force_of_overlap_array(d.reshape(-1, 1)).shape == (len(d), 1)


def test_invalid_inputs():
    for bad in [(0.0, 1e8, 1e-5), (-1.0, 1e8, 1e-5), (math.nan, 1e8, 1e-5), (0.05, 0.0, 1e-5), (0.05, 1e8, -1e-5)]:
        with pytest.raises(ValueError):
            JKRCurve(*bad)
    c = JKRCurve(0.05, 1e8, 25e-6)
    with pytest.raises(ValueError):
        c.breakoff_overlap("lammps")
    with pytest.raises(ValueError):
        c.force_before_breakoff("nope")
    with pytest.raises(ValueError):
        JKRContact(0.05, 1e8, 25e-6, breakoff="nope")
    with pytest.raises(ValueError):
        c.stable_u(2 * c.turning_point_overlap)


# --------------------------------------------------------------------------------------------
# JKRContact: the hysteretic per-step law
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("breakoff", BREAKOFF_CONVENTIONS)
@pytest.mark.parametrize("g,R,E", SWEEP_GRID)
def test_contact_hysteresis(g, R, E, breakoff):
    n = numerics(g, E, R)
    c = JKRContact(g, E, R, breakoff)
    scale = abs(n.delta_min)
    d_break = n.breakoff_overlap(breakoff)
    assert c.delta_break == pytest.approx(d_break, rel=1e-11), approx_msg("delta_break", d_break, c.delta_break)

    # Approach from far: no force for delta < 0.
    for d in np.linspace(-5 * scale, -1e-9 * scale, 40):
        assert c.force(float(d)) == 0.0, "force on approach at delta=%r" % d
        assert not c.in_contact and c.contact_radius == 0.0

    # Jump onto the curve at delta = 0: F = -(8/9) F_c at a_0.
    F0 = c.force(0.0)
    assert F0 == pytest.approx(-8.0 / 9.0 * n.F_c, rel=1e-11), approx_msg("snap-in force", -8 / 9 * n.F_c, F0)
    assert c.in_contact and c.contact_radius == pytest.approx(n.a_0, rel=1e-12)

    # Loading, then unloading into negative overlap: on the stable branch (bisection values).
    load = np.linspace(0.0, 4 * scale, 15)
    unload = np.linspace(4 * scale, d_break + 1e-3 * abs(d_break), 40)
    for d in np.concatenate([load, unload]):
        got = c.force(float(d))
        exp = n.F_stable(float(d))
        assert got == pytest.approx(exp, rel=1e-10, abs=1e-12 * n.F_c), approx_msg("F(delta=%r)" % d, exp, got)
        assert c.in_contact

    # Just above the break-off overlap: still in contact, force = force before break-off.
    # (Turning point: F moves like sqrt(delta - delta_min), so 1e-12 relative in delta is
    # ~2e-6 relative in F there: tolerance 1e-5; elsewhere 1e-8.)
    F_last = c.force(d_break * (1 - 1e-12))
    tol = 1e-5 if breakoff == "turning-point" else 1e-8
    exp = n.force_before_breakoff(breakoff)
    assert c.in_contact
    assert F_last == pytest.approx(exp, rel=tol), approx_msg("force before break-off (%s)" % breakoff, exp, F_last)

    # Just below: the contact is lost, force 0; it stays lost in negative overlap, also when
    # the overlap grows back towards 0 through the range where it used to be in contact.
    assert c.force(d_break * (1 + 1e-9)) == 0.0
    assert not c.in_contact
    for d in np.concatenate([np.linspace(d_break * 1.01, 3 * d_break, 5),
                             np.linspace(3 * d_break, -1e-12 * scale, 20)]):
        assert c.force(float(d)) == 0.0, "re-contact at negative overlap %r" % d
        assert not c.in_contact

    # Re-contact only at delta >= 0, onto the curve again.
    F0b = c.force(0.0)
    assert c.in_contact
    assert F0b == pytest.approx(-8.0 / 9.0 * n.F_c, rel=1e-11), approx_msg("second snap-in", -8 / 9 * n.F_c, F0b)


def curvature_at_force_minimum(n):
    """d^2F/d delta^2 at the force minimum, by central differences of eqs (4), (5) in a.

    At dF/da = 0 the chain rule leaves F'' = F_aa / delta_a^2.
    """
    a, h = n.a_F, 1e-4 * n.a_F
    F_aa = (n.F(a + h) - 2 * n.F(a) + n.F(a - h)) / h ** 2
    d_a = (n.D(a + h) - n.D(a - h)) / (2 * h)
    return F_aa / d_a ** 2


def sweep_peak(c, deltas):
    return -min(c.force(float(d)) for d in deltas)


@pytest.mark.parametrize("breakoff", BREAKOFF_CONVENTIONS)
@pytest.mark.parametrize("g,R,E", SWEEP_GRID)
def test_fine_sweep_peak_equals_pulloff(g, R, E, breakoff):
    """A fine loading-unloading sweep of JKRContact peaks at 3 pi gamma R* within 1e-6.

    Near the force minimum F ~ -F_c + F''/2 (delta - delta_F)^2.  A sweep with step h has a
    sample within h of delta_F (within h/2 unless the break-off falls inside the last step),
    so the peak is short by at most F'' h^2 / 2.  Choosing h = (1/2) sqrt(2e-6 F_c / F'')
    bounds the shortfall at 2.5e-7 F_c.  (It is ~2e-3 |delta_min|: ~3000 steps per sweep.)
    """
    n = numerics(g, E, R)
    Fpp = curvature_at_force_minimum(n)
    assert Fpp > 0
    h = 0.5 * math.sqrt(2e-6 * n.F_c / Fpp)
    scale = abs(n.delta_min)
    # Not aligned with delta_F: start at an "odd" offset.
    loading = np.arange(-2 * scale, 2 * scale, h) + 0.3737 * h
    unloading = np.arange(2 * scale, -2 * scale, -h) - 0.1234 * h
    c = JKRContact(g, E, R, breakoff)
    peak = sweep_peak(c, np.concatenate([loading, unloading]))
    F_c = 3 * math.pi * g * R
    assert peak == pytest.approx(F_c, rel=1e-6), approx_msg("sweep peak (%s)" % breakoff, F_c, peak)
    assert peak <= F_c * (1 + 1e-12), "peak %r exceeds F_c %r" % (peak, F_c)
    assert not c.in_contact  # it broke off on the way down


def test_coarse_sweep_misses_peak_by_quadratic_amount():
    """Shows the step criterion above is needed: a coarse sweep whose nearest sample sits at a
    known distance from delta_F falls short by ~F'' dist^2 / 2 (10 % tolerance: cubic terms)."""
    g, E, R = 0.05, 4e8 / 3, 25e-6
    n = numerics(g, E, R)
    Fpp = curvature_at_force_minimum(n)
    dist = 0.05 * abs(n.delta_min)
    c = JKRContact(g, E, R, "edem")
    deltas = [0.0, 0.5 * abs(n.delta_min), n.delta_F + dist, n.delta_F - dist * 1.000001, n.delta_min]
    # Both samples near delta_F are ~dist away; the shortfall is set by the better of the two.
    peak = sweep_peak(c, deltas)
    shortfall = n.F_c - peak
    assert shortfall > 1e-4 * n.F_c
    assert shortfall == pytest.approx(0.5 * Fpp * dist ** 2, rel=0.1), \
        approx_msg("coarse-sweep shortfall", 0.5 * Fpp * dist ** 2, shortfall)


@pytest.mark.parametrize("g,R,E", SWEEP_GRID[:4])
def test_contact_warm_start_sequence_matches_cold(g, R, E):
    n = numerics(g, E, R)
    scale = abs(n.delta_min)
    c = JKRContact(g, E, R, "turning-point")
    curve = JKRCurve(g, E, R)
    c.force(0.0)
    # Big jumps as well as small ones: the warm start must never change the answer.
    seq = [0.0, 100 * scale, 1e-3 * scale, -0.5 * scale, 50 * scale, n.delta_F, n.delta_min * (1 - 1e-6), 0.0]
    for d in seq:
        got = c.force(float(d))
        exp = curve.force_of_overlap(float(d))
        assert got == pytest.approx(exp, rel=1e-13, abs=1e-15 * n.F_c), approx_msg("warm F(%r)" % d, exp, got)
        assert c.contact_radius == pytest.approx(curve.radius_of_overlap(float(d)), rel=1e-13)


# --------------------------------------------------------------------------------------------
# JKRContactV1: EDEM's non-hysteretic V1 (docs/physics.md#jkr-edem-v1)
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("g,R,E", SWEEP_GRID)
def test_v1_attracts_across_a_gap_down_to_delta_c(g, R, E):
    """On approach, delta_c < delta < 0: F = the stable-branch value (bisection of eq 5, then eq 4),
    nonzero and attractive; below delta_c exactly 0; the cut-off is EDEM's delta_c = delta(a_c)."""
    n = numerics(g, E, R)
    c = JKRContactV1(g, E, R)
    assert c.delta_break == pytest.approx(n.delta_c, rel=1e-11), approx_msg("V1 cut-off", n.delta_c, c.delta_break)
    for d in np.linspace(3 * n.delta_c, n.delta_c * (1 + 1e-9), 30):
        assert c.force(float(d)) == 0.0, "V1: expected 0 below delta_c = %r at delta = %r" % (n.delta_c, d)
        assert not c.in_contact and c.contact_radius == 0.0
    for d in np.linspace(n.delta_c * (1 - 1e-9), -1e-6 * abs(n.delta_c), 40):
        got = c.force(float(d))
        exp = n.F_stable(float(d))
        assert c.in_contact
        assert got < 0.0, "V1 at a gap: expected an attractive force at delta = %r, got %r" % (d, got)
        assert got == pytest.approx(exp, rel=1e-10, abs=1e-12 * n.F_c), approx_msg("V1 F(delta=%r)" % d, exp, got)
        assert c.contact_radius == pytest.approx(n.a_stable(float(d)), rel=1e-10)
    # At delta = 0 the same value as the hysteretic snap-in, -(8/9) F_c: no jump there.
    assert c.force(0.0) == pytest.approx(-8.0 / 9.0 * n.F_c, rel=1e-11), "V1 F(0): expected -(8/9) F_c"
    # Just above delta_c the force before EDEM's break-off, -0.6107 F_c (docs/physics.md#jkr-characteristic-points)
    assert c.force(n.delta_c * (1 - 1e-12)) == pytest.approx(n.F_before_edem, rel=1e-8)


@pytest.mark.parametrize("g,R,E", SWEEP_GRID)
def test_v1_same_curve_loading_and_unloading(g, R, E):
    """A sweep in and out (from beyond delta_c to a compression and back) gives identical forces at
    identical overlaps (F is a function of the overlap only; rel 1e-13, the warm-started Newton
    solve differing in the last bits), equal to the stateless curve_force (rel 1e-13)."""
    n = numerics(g, E, R)
    scale = abs(n.delta_min)
    grid = [float(d) for d in np.linspace(1.5 * n.delta_c, 4 * scale, 301)]
    c = JKRContactV1(g, E, R)
    f_in = [c.force(d) for d in grid]
    f_out = [c.force(d) for d in reversed(grid)][::-1]
    for d, a, b in zip(grid, f_in, f_out):
        assert a == pytest.approx(b, rel=1e-13, abs=1e-15 * n.F_c), "V1: loading %r N, unloading %r N at %r" % (a, b, d)
        assert (a == 0.0) == (d < n.delta_c * (1 + 1e-9)), "V1: zero force only below delta_c, at %r: %r" % (d, a)
    for d, f in zip(grid[::10], f_in[::10]):
        exp = c.curve_force(d)
        assert f == pytest.approx(exp, rel=1e-13, abs=1e-15 * n.F_c), approx_msg("V1 warm vs cold F(%r)" % d, exp, f)


@pytest.mark.parametrize("g,R,E", SWEEP_GRID)
def test_v1_fine_sweep_peak_equals_pulloff(g, R, E):
    """The peak of a dense kinematic sweep of V1 is 3 pi gamma R* (rel 1e-6; step as in
    test_fine_sweep_peak_equals_pulloff), reached on approach as well as on unloading."""
    n = numerics(g, E, R)
    h = 0.5 * math.sqrt(2e-6 * n.F_c / curvature_at_force_minimum(n))
    scale = abs(n.delta_min)
    approach = np.arange(-2 * scale, 2 * scale, h) + 0.3737 * h
    retract = np.arange(2 * scale, -2 * scale, -h) - 0.1234 * h
    F_c = 3 * math.pi * g * R
    for part in (approach, retract):
        peak = sweep_peak(JKRContactV1(g, E, R), part)
        assert peak == pytest.approx(F_c, rel=1e-6), approx_msg("V1 sweep peak", F_c, peak)
        assert peak <= F_c * (1 + 1e-12), "peak %r exceeds F_c %r" % (peak, F_c)


def test_zero_force_overlap_and_its_inverse():
    """u^3 = 6 on the stable branch: delta_0 = (6^(4/3) - 4 x 6^(1/3)) delta_s = 3.634 delta_s, the
    force there 0; surface_energy_for_zero_force_overlap inverts it (delta_0 grows as gamma^(2/3))."""
    c = jkr.JKRCurve(200.0, 1.3333333e8, 2.5e-5)
    expected = (6.0 ** (4.0 / 3.0) - 4.0 * 6.0 ** (1.0 / 3.0)) * c.delta_s
    assert c.zero_force_overlap == pytest.approx(expected, rel=1e-12), "3.634 delta_s expected"
    assert abs(c.force_of_overlap(c.zero_force_overlap)) < 1e-12 * c.pulloff_force, \
        "zero force at delta_0 expected, got %r N" % c.force_of_overlap(c.zero_force_overlap)
    g = jkr.surface_energy_for_zero_force_overlap(c.zero_force_overlap, 1.3333333e8, 2.5e-5)
    assert g == pytest.approx(200.0, rel=1e-12), "200 J/m2 expected back, got %r" % g
    assert jkr.JKRCurve(400.0, 1.3333333e8, 2.5e-5).zero_force_overlap == pytest.approx(
        c.zero_force_overlap * 2.0 ** (2.0 / 3.0), rel=1e-12), "delta_0 proportional to gamma^(2/3) expected"
