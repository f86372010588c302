"""Tests of the constant-speed sampling bound (analysis/numerics/sampling.py,
docs/physics.md#time-step-per-schedule).

The worst case W(h) is compared with an independent route: the dimensionless curves typed here
(JKR: delta/delta_s = u^4 - 4u, F/F_s = u^6/3 - 2u^3 on u >= 1; linear cohesion:
F/|F_min| = 2 t^1.5 - 3 t with t = delta/delta*; DMT: F + F_c = Hertz), the sample grid walked
over 20 001 phases, and bisection (tests/numerics.py).  Hand values: kappa = 9/64 (JKR) and 3/4
(linear cohesion) give the small-step forms; |delta_c| = 2.07290 |delta_F| (docs/physics.md).
One YADE test checks the bound's 1 % step against runs (protocol pulloff, 0.05 m/s).
"""
import math

import numpy as np
import pytest

from numerics import bisect

from analysis.config import params
from analysis.numerics import sampling
from analysis.physics import references

E_EFF, R_EFF, R_PART = 4e8 / 3, 25e-6, 50e-6     # the default glass beads' sphere-sphere contact
GAMMA_CAL = 4.541e-3                              # J/m2, the default study's JKR calibration (F_vdW,1)
DELTA_C_OVER_F = 2.98961456121 / 3.0 ** (1.0 / 3.0)   # |delta_c| / |delta_F|, docs/physics.md


def jkr_error(x):
    """Shortfall 1 - |F|/F_c of a JKR sample at delta = x |delta_F| (independent of the module)."""
    d = x * 3.0 ** (1.0 / 3.0)                      # in delta_s
    if d < -2.98961456121:                          # below delta_c: no contact
        return 1.0
    u = bisect(lambda u: u ** 4 - 4.0 * u - d, 1.0, 10.0 + abs(d))
    return min(1.0, max(0.0, 1.0 + (u ** 6 / 3.0 - 2.0 * u ** 3) / 3.0))


def linear_error(t):
    """Shortfall of a linear-cohesion sample at delta = t delta* (0 force at t <= 0)."""
    if t <= 0.0:
        return 1.0
    return min(1.0, max(0.0, 1.0 + 2.0 * t ** 1.5 - 3.0 * t))


def walked_worst_case(error, peak, h, phases=20001):
    """W(h) by brute force: samples at peak + (phi - k) h, k = 0, 1, ..., for phases phi in
    [0, 1); the sampled peak is the best sample; the worst phase is returned."""
    worst = 0.0
    for phi in np.linspace(0.0, 1.0, phases, endpoint=False):
        best = min(error(peak + (phi - k) * h) for k in range(-1, int(3.0 / h) + 3))
        worst = max(worst, best)
    return worst


def _jkr_peak(breakoff="edem", variant="hysteretic", gamma=GAMMA_CAL):
    return sampling.peak_sampling("jkr", gamma, E_EFF, R_EFF, R_PART, breakoff, variant)


@pytest.mark.parametrize("h", [0.3, 1.0, 2.0, 2.5, 4.0])
def test_jkr_worst_case_against_the_walked_sample_grid(h):
    """JKR (edem break-off) W(h) against the brute-force phase walk, h in |delta_F|, in both
    regimes (h below and above 2b): the walk's largest value is below the supremum W by at most
    one phase step times the slope (1e-3 here), never above it (1e-9)."""
    peak = _jkr_peak()
    expected = walked_worst_case(jkr_error, -1.0, h, phases=2001)
    got = sampling.worst_case_error(peak, h * peak.characteristic_overlap_m)
    assert -1e-9 <= got - expected <= 1e-3, "W(%g |delta_F|): expected %.6g (walked) to 1e-3 below, got %.6g" % (
        h, expected, got)


@pytest.mark.parametrize("h", [0.2, 0.7, 1.5])
def test_linear_worst_case_against_the_walked_sample_grid(h):
    """Linear cohesion W(h), h in delta*: the walked value to 1e-3 below (as for JKR)."""
    peak = sampling.peak_sampling("linear", 5.688e5, E_EFF, R_EFF, R_PART)
    expected = walked_worst_case(linear_error, 1.0, h, phases=2001)
    got = sampling.worst_case_error(peak, h * peak.characteristic_overlap_m)
    assert -1e-9 <= got - expected <= 1e-3, "W(%g delta*): expected %.6g (walked) to 1e-3 below, got %.6g" % (
        h, expected, got)


def test_small_step_forms_are_the_hand_values():
    """h -> 0: JKR edem W = (9/64)(h / 2|delta_F|)^2, JKR force-minimum (9/64)(h/|delta_F|)^2,
    linear (3/4)(h / 2 delta*)^2, DMT (h/delta_H)^1.5, each within 0.5 % at h = 0.01 char."""
    cases = [(_jkr_peak(), 9.0 / 64.0 * 0.005 ** 2), (_jkr_peak("force-minimum"), 9.0 / 64.0 * 0.01 ** 2),
             (sampling.peak_sampling("linear", 5.688e5, E_EFF, R_EFF, R_PART), 0.75 * 0.005 ** 2),
             (sampling.peak_sampling("dmt", 0.05, E_EFF, R_EFF, R_PART), 0.01 ** 1.5)]
    for peak, expected in cases:
        got = sampling.worst_case_error(peak, 0.01 * peak.characteristic_overlap_m)
        assert abs(got / expected - 1.0) <= 5e-3, "%s %s: expected W = %.6g, got %.6g" % (
            peak.law, peak.shape, expected, got)


def test_one_percent_increment_of_each_law_and_breakoff():
    """The 1 % increment h: JKR edem and turning-point (16/3) sqrt(0.01) |delta_F| = 0.5333 |delta_F|
    within 0.5 % (the curve's cubic asymmetry), i.e. 0.2573 |delta_c|; EDEM V1 the same as edem;
    JKR force-minimum, linear and DMT equal to the bisected root of the walked-free closed forms."""
    for breakoff, variant in (("edem", "hysteretic"), ("turning-point", "hysteretic"), ("edem", "edem-v1")):
        peak = _jkr_peak(breakoff, variant)
        x = sampling.largest_increment(peak, 0.01) / peak.characteristic_overlap_m
        assert abs(x / (16.0 / 3.0 * 0.1) - 1.0) <= 5e-3, "%s/%s: expected h = 0.5333 |delta_F|, got %.5f" % (
            breakoff, variant, x)
        assert abs(x / DELTA_C_OVER_F - 0.2573) <= 2e-3, "expected h = 0.2573 |delta_c|, got %.5f" % (x / DELTA_C_OVER_F)
    # force-minimum: the sample above delta_F alone, so e(delta_F + h) = 1 %
    expected = bisect(lambda x: jkr_error(-1.0 + x) - 0.01, 0.0, 1.0)
    peak = _jkr_peak("force-minimum")
    got = sampling.largest_increment(peak, 0.01) / peak.characteristic_overlap_m
    assert abs(got - expected) <= 1e-6, "force-minimum: expected h = %.6f |delta_F|, got %.6f" % (expected, got)
    # linear: the worst phase puts e(1 + a) = e(1 - (h - a)) = 1 %
    up = bisect(lambda a: linear_error(1.0 + a) - 0.01, 0.0, 1.0)
    down = bisect(lambda a: linear_error(1.0 - a) - 0.01, 0.0, 1.0)
    peak = sampling.peak_sampling("linear", 5.688e5, E_EFF, R_EFF, R_PART)
    got = sampling.largest_increment(peak, 0.01) / peak.characteristic_overlap_m
    assert abs(got - (up + down)) <= 1e-6, "linear: expected h = %.6f delta*, got %.6f" % (up + down, got)
    peak = sampling.peak_sampling("dmt", 0.05, E_EFF, R_EFF, R_PART)
    got = sampling.largest_increment(peak, 0.01) / peak.characteristic_overlap_m
    assert abs(got - 0.01 ** (2.0 / 3.0)) <= 1e-9, "dmt: expected h = 0.0464159 delta_H, got %.7f" % got


def test_constant_speed_step_at_the_calibrated_gamma():
    """gamma = 4.541e-3 J/m2, V = 0.05 m/s, the default material: |delta_F| =
    (1/2)(3/2)^(1/3) R*^(1/3) (pi gamma/E*)^(2/3) = 3.772e-9 m, dt = 0.5325 |delta_F| / V = 4.017e-8 s,
    4.69 % of dt_R = 8.560e-7 s; ten times faster, ten times shorter."""
    p = params.load(None)
    dF = 0.5 * 1.5 ** (1.0 / 3.0) * R_EFF ** (1.0 / 3.0) * (math.pi * GAMMA_CAL / E_EFF) ** (2.0 / 3.0)
    dt_R = references.contact_setup(p)["dt_rayleigh_s"]
    h = sampling.largest_increment(_jkr_peak(), 0.01)
    r = sampling.constant_speed_recommendation(p, "jkr", GAMMA_CAL, 0.05)
    assert r["dt_s"] == pytest.approx(h / 0.05, rel=1e-12), "expected dt = h / V = %.6g s" % (h / 0.05)
    assert r["dt_s"] == pytest.approx(0.5325 * dF / 0.05, rel=1e-3), "expected dt = %.4g s" % (0.5325 * dF / 0.05)
    assert r["dt_fraction"] == pytest.approx(r["dt_s"] / dt_R, rel=1e-12), "expected dt / dt_R"
    assert 0.0468 < r["dt_fraction"] < 0.0470, "expected 4.69 %% of dt_R, got %.4f %%" % (100 * r["dt_fraction"])
    fast = sampling.constant_speed_recommendation(p, "jkr", GAMMA_CAL, 0.5)
    assert fast["dt_s"] == pytest.approx(r["dt_s"] / 10.0, rel=1e-12), "expected a tenth of %.4g s" % r["dt_s"]
    assert sampling.constant_speed_recommendation(p, "hertz", None) is None, "hertz has no peak: expected None"
    with pytest.raises(ValueError):
        sampling.largest_increment(_jkr_peak(), 1.5)


def test_bound_holds_at_its_step_and_fails_at_four_times_it(run_yade_batch, tmp_path):
    """YADE, protocol pulloff, constant plate speed 0.05 m/s, gamma = 4.541e-3 J/m2: at the bound's
    1 % step (4.69 % of dt_R) the pull-off error is within 1 % (measured 5.5e-3), at four times
    that step (18.8 %) outside it (measured 2.1e-2, the bound's worst case there 0.17)."""
    p = params.load(None)
    dt = sampling.constant_speed_recommendation(p, "jkr", GAMMA_CAL, 0.05)["dt_s"]
    base = {"simulation.speed_schedule": "constant", "simulation.plate_speed_m_s": 0.05,
            "jkr.surface_energy_J_m2": GAMMA_CAL}
    done = run_yade_batch({"at_bound": dict(base, **{"simulation.dt_s": dt}),
                           "four_times": dict(base, **{"simulation.dt_s": 4.0 * dt})}, tmp_path)
    at, four = done.summaries["at_bound"], done.summaries["four_times"]
    assert at["outcome"] == "pulled-off" and four["outcome"] == "pulled-off", "expected both pulled-off, got %s, %s" % (
        at["outcome"], four["outcome"])
    assert at["relative_error"] <= 0.01, "at dt = %.4g s: expected error <= 1e-2 (5.5e-3), got %.3g" % (
        dt, at["relative_error"])
    assert four["relative_error"] > 0.01, "at 4 dt = %.4g s: expected error > 1e-2 (2.1e-2), got %.3g" % (
        4 * dt, four["relative_error"])


def test_calibration_keys_and_the_report_sentence():
    """The calibration's constant-speed keys (analysis.records.calibration.CONSTANT_SPEED_KEYS) at the
    calibrated gamma: dt = 4.017e-8 s, 4.69 % of dt_R at 0.05 m/s; the report's bullet says them."""
    from analysis.records.calibration import CONSTANT_SPEED_KEYS
    from analysis.report.sections import constant_speed_lines
    from analysis.run.calibrate import constant_speed_keys
    p = params.load(None)
    keys = constant_speed_keys(p, "jkr", GAMMA_CAL)
    assert set(keys) == set(CONSTANT_SPEED_KEYS), "expected the keys %s, got %s" % (sorted(CONSTANT_SPEED_KEYS),
                                                                                   sorted(keys))
    want = sampling.constant_speed_recommendation(p, "jkr", GAMMA_CAL, 0.05)
    assert keys["constant_speed_dt_s"] == want["dt_s"], "expected dt = %.6g s" % want["dt_s"]
    assert keys["constant_speed_plate_speed_m_s"] == 0.05, "expected V = 0.05 m/s (the default plate speed)"
    cal = {"results": [dict(law="jkr", target="F_vdW1", parameter_name="surface_energy_J_m2",
                            simulated_parameter=GAMMA_CAL, **keys), {"law": "hertz"}]}
    lines = constant_speed_lines(cal)
    assert len(lines) == 1, "expected one bullet, got %s" % lines
    assert "dt ≤ 4.02e-08 s (4.69 % of the Rayleigh step)" in lines[0], "expected dt <= 4.02e-08 s (4.69 %%): %s" % (
        lines[0])
    assert constant_speed_lines({"results": [{"law": "jkr"}]}) == [], "expected no bullet without the keys"
