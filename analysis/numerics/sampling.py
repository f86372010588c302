"""The time step of the constant-speed schedule: the sampling bound of the pull-off.

SI units; no YADE (the law's curve from analysis.physics).  docs/physics.md#time-step-per-schedule.

With the plane at one physical speed V (``simulation.speed_schedule: constant``) nothing slows the
plate near the peak: the sphere-sphere overlap moves by h = c V dt per step there (c the overlap
rate over V; measured 0.79-0.99 in the pulloff protocol, bench/constant_speed_dt.py, so c = 1
bounds it), and the recorded peak is the most tensile of the samples F(delta_n) of the law
itself, each a shortfall e(delta) = 1 - |F(delta)| / F_c (F_c the law's largest tensile force,
delta_p its overlap).  The samples near the peak are h apart; the one just above delta_p lies at
delta_p + a, the next at delta_p - (h - a), which counts only if it is still in contact
(h - a <= b, b the distance from the peak to the break).  Over the phase a the worst case is

    W(h) = sup_{0 <= a < h} min(e(delta_p + a), e(delta_p - (h - a)) if h - a <= b else 1)

(:func:`worst_case_error`).  Near the peak e = kappa (D / delta_char)^2 (docs/physics.md's
sampling error of the peak), so

- JKR, break-off ``edem`` (also EDEM V1) or ``turning-point``: a smooth maximum with the break
  b = 1.0729 |delta_F| (resp. 1.0801 |delta_F|) beyond it; second order, the nearest sample
  within h/2 while h <= 2b: W = kappa (h / (2 |delta_F|))^2, kappa = 9/64, so
  h <= (16/3) sqrt(tol) |delta_F| = 0.5333 |delta_F| = 0.2573 |delta_c| for tol = 1 %
  (|delta_c| = 2.0729 |delta_F|).  For h > 2b the nearest sample may be h - b off: one-sided.
- JKR, break-off ``force-minimum``: cut at the peak itself, where dF/d(delta) = 0: second order
  but one-sided (b = 0): W = kappa (h / |delta_F|)^2, four times the smooth case.
- linear cohesion: a smooth minimum at delta*, the force going continuously to 0 at delta = 0
  (b = delta*, e = 1 there): W = (3/4) (h / (2 delta*))^2, h <= 0.2309 delta* at 1 %.
  A preload below delta* (the peak at the turnaround) is not covered (None).
- DMT (YADE's): the peak is the end point delta -> 0+, F + F_c = Hertz(delta): order 3/2,
  one-sided: W = (h / delta_H)^1.5, delta_H the Hertz overlap under F_c.

No pull-off peak is cut where its slope is finite (which would make the error first order in h).

The exact W is evaluated from the curve (the quadratic forms above are its small-h limits) and
inverted by bisection (:func:`largest_increment`); ``constant_speed_step`` turns the increment
into the largest dt = h / (c V) and its fraction of the Rayleigh step.
"""

from analysis.physics import contact
from analysis.physics import dmt
from analysis.physics import jkr
from analysis.physics import linear_cohesion
from analysis.physics import references

#: Default tolerance on the relative pull-off error (1 %).
DEFAULT_TOLERANCE = 1e-2
#: Overlap rate near the peak over the plate speed assumed by default: the measured rates are
#: 0.79-0.99 V (pulloff protocol, bench/constant_speed_dt.py), so 1 bounds them.
DEFAULT_OVERLAP_RATE_RATIO = 1.0
#: Orders of the error in h (the exponent of the small-h form).
ORDER = {"smooth": 2.0, "one-sided": 2.0, "endpoint": 1.5}
_BISECTIONS = 100


class PeakSampling:
    """The pull-off peak of one law's sphere-sphere curve and the shortfall of a sample near it.

    Attributes (SI): ``law``, ``shape`` ('smooth' two-sided, 'one-sided' cut at the peak,
    'endpoint' DMT), ``peak_overlap_m`` (delta_p), ``break_distance_m`` (b >= 0: samples below
    delta_p - b carry no force), ``characteristic_overlap_m`` (|delta_F|, delta*, delta_H),
    ``break_overlap_m`` (delta_p - b), ``peak_force_N`` (F_c > 0), ``order``.
    """

    def __init__(self, law, shape, force, peak_overlap_m, break_distance_m, char_m, peak_force_N):
        self.law, self.shape, self._force = law, shape, force
        self.peak_overlap_m, self.break_distance_m = peak_overlap_m, break_distance_m
        self.characteristic_overlap_m, self.peak_force_N = char_m, peak_force_N
        self.break_overlap_m = peak_overlap_m - break_distance_m
        self.order = ORDER[shape]

    def sample_error(self, delta_m):
        """Relative shortfall 1 - |F| / F_c of one sample at overlap ``delta_m``, in [0, 1]
        (1 out of contact or where the force is repulsive)."""
        if delta_m < self.break_overlap_m:
            return 1.0
        F = self._force(delta_m)
        return min(1.0, max(0.0, 1.0 + F / self.peak_force_N))

    def error_above(self, distance_m):
        """Shortfall of a sample ``distance_m`` >= 0 above the peak (the compressive side)."""
        return self.sample_error(self.peak_overlap_m + distance_m)

    def error_below(self, distance_m):
        """Shortfall of a sample ``distance_m`` >= 0 below the peak (1 beyond the break)."""
        if distance_m > self.break_distance_m:
            return 1.0
        return self.sample_error(self.peak_overlap_m - distance_m)


def peak_sampling(law, parameter, E_eff, R_eff, R_particle, breakoff=jkr.DEFAULT_BREAKOFF,
                  variant=jkr.DEFAULT_VARIANT):
    """The :class:`PeakSampling` of ``law`` (jkr, linear, dmt) with cohesion ``parameter``
    (gamma J/m2 or k J/m3) for the sphere-sphere contact E*, R* (R_particle: linear cohesion's
    R); None for a law without a tensile peak (hertz).  EDEM V1 (``variant``) breaks at delta_c
    as the ``edem`` break-off does."""
    if law == "jkr":
        curve = jkr.JKRCurve(parameter, E_eff, R_eff)
        if variant == "edem-v1":
            breakoff = "edem"
        dF = curve.overlap_at_force_minimum
        b = dF - curve.breakoff_overlap(breakoff)
        if breakoff == "force-minimum":
            b = 0.0
        shape = "one-sided" if b <= 0.0 else "smooth"
        return PeakSampling(law, shape, curve.force_of_overlap, dF, max(0.0, b), -dF, curve.pulloff_force)
    if law == "linear":
        curve = linear_cohesion.LinearCohesionCurve(parameter, E_eff, R_eff, R_particle)
        d_star = curve.overlap_at_force_minimum
        return PeakSampling(law, "smooth", curve.force, d_star, d_star, d_star, -curve.force_minimum)
    if law == "dmt":
        Fc = dmt.dmt_pulloff_force(parameter, R_eff)
        d_h = contact.hertz_overlap_for_force(Fc, E_eff, R_eff)
        return PeakSampling(law, "endpoint", lambda d: dmt.dmt_force(max(d, 1e-300), parameter, E_eff, R_eff),
                            0.0, 0.0, d_h, Fc)
    return None


def worst_case_error(peak, increment_m):
    """W(h): the largest relative shortfall of the sampled peak over the phase of the samples,
    overlap increment ``increment_m`` per step near the peak (module doc)."""
    h = float(increment_m)
    if h <= 0.0:
        return 0.0

    def below(a):   # the sample h - a below the peak, given the one a above it
        return peak.error_below(h - a)

    lo, hi = 0.0, h   # error_above(a) - below(a) rises from <= 0 at a = 0 to >= 0 at a = h
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if peak.error_above(mid) < below(mid):
            lo = mid
        else:
            hi = mid
    return max(min(peak.error_above(lo), below(lo)), min(peak.error_above(hi), below(hi)))


def small_increment_error(peak, increment_m):
    """The small-h form of W: kappa (h / 2 char)^2 (smooth), kappa (h / char)^2 (one-sided),
    (h / char)^1.5 (endpoint), kappa from the curve's second difference at the peak."""
    x = increment_m / peak.characteristic_overlap_m
    if peak.shape == "endpoint":
        return x ** 1.5
    kappa = curvature(peak)
    return kappa * (0.5 * x if peak.shape == "smooth" else x) ** 2


def curvature(peak):
    """kappa = F'' char^2 / (2 F_c) at the peak (9/64 for JKR, 3/4 for linear cohesion)."""
    c = peak.characteristic_overlap_m
    e = 1e-3 * c
    d = peak.peak_overlap_m
    f = peak._force
    return (f(d + e) - 2.0 * f(d) + f(d - e)) / (e * e) * c * c / (2.0 * peak.peak_force_N)


def largest_increment(peak, tolerance=DEFAULT_TOLERANCE):
    """The largest overlap increment h per step near the peak with W(h) <= ``tolerance``  [m]
    (W increases with h; bisection to 1e-12 relative)."""
    if not 0.0 < tolerance < 1.0:
        raise ValueError("tolerance %r: must lie in (0, 1)" % tolerance)
    lo, hi = 0.0, peak.characteristic_overlap_m
    while worst_case_error(peak, hi) <= tolerance:
        lo, hi = hi, 2.0 * hi
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if worst_case_error(peak, mid) <= tolerance:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-12 * hi:
            break
    return lo


def constant_speed_step(peak, plate_speed_m_s, dt_rayleigh_s, tolerance=DEFAULT_TOLERANCE,
                        overlap_rate_ratio=DEFAULT_OVERLAP_RATE_RATIO):
    """The largest time step that keeps the pull-off within ``tolerance`` with the plane at
    ``plate_speed_m_s``: dt = h / (c V), h = :func:`largest_increment`; a dict (SI) with its
    fraction of ``dt_rayleigh_s`` (may exceed 1: then sampling does not limit the step)."""
    if not plate_speed_m_s > 0.0:
        raise ValueError("plate speed %r m/s: must be positive" % plate_speed_m_s)
    h = largest_increment(peak, tolerance)
    dt = h / (overlap_rate_ratio * plate_speed_m_s)
    return {"dt_s": dt, "dt_fraction": dt / dt_rayleigh_s, "increment_m": h, "plate_speed_m_s": plate_speed_m_s,
            "tolerance": tolerance, "overlap_rate_ratio": overlap_rate_ratio, "shape": peak.shape,
            "order": peak.order, "characteristic_overlap_m": peak.characteristic_overlap_m,
            "break_overlap_m": peak.break_overlap_m}


def constant_speed_recommendation(p, law, parameter, plate_speed_m_s=None, tolerance=DEFAULT_TOLERANCE):
    """:func:`constant_speed_step` for resolved parameters ``p`` (material, particle, jkr break-off
    and variant; plate speed ``simulation.plate_speed_m_s`` unless given) and ``law`` at cohesion
    ``parameter``; None for a law without a tensile peak."""
    s = references.contact_setup(p)
    peak = peak_sampling(law, parameter, s["sphere_effective_modulus_Pa"], s["sphere_effective_radius_m"],
                         s["radius_m"], p["jkr.breakoff"], p["jkr.variant"])
    if peak is None:
        return None
    V = p["simulation.plate_speed_m_s"] if plate_speed_m_s is None else plate_speed_m_s
    return constant_speed_step(peak, V, s["dt_rayleigh_s"], tolerance)
