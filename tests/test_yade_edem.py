"""YADE runs of the EDEM-faithful options (issue 9): EDEM's V1 JKR (jkr.variant edem-v1) and EDEM's
Hertz-Mindlin normal damping (simulation.restitution); YADE runs as a subprocess, all cases in one
process (yade_scripts/run_batch.py, as in tests/test_yade_pulloff.py).

Expected values are written out here from the closed forms (docs/physics.md), independently of
analysis/:
  JKR   F_c = 3 pi gamma R*, R* = R/2 (the peak of V1 as of the hysteretic law); V1 attracts
        across a gap down to delta_c, so the approach shows a tensile force at overlap < 0;
  damping  F_d = -2 sqrt(5/6) beta sqrt(2 E* sqrt(R* delta) m*) v_n, beta = ln e / sqrt(ln^2 e + pi^2),
        m* = m/2 sphere-sphere, v_n = d(overlap)/dt = lower - upper velocity (logged at the step's
        start, the velocities the stepper uses), 0 for overlap <= 0.  The log's normal_force_N is the
        total, elastic_force_N the elastic-adhesive part: their difference is F_d.
Tolerances are stated at each assertion; failure messages give the expected value.
"""
import math
import os

import numpy as np
import pytest

pytestmark = pytest.mark.yade

TOL = 1e-4  # simulated peak vs analytic reference, relative (the issue's acceptance)
NU = 0.25   # params/default.yaml
V1 = {"jkr.variant": "edem-v1"}
P2 = {"jkr.surface_energy_J_m2": 1.0, "particle.radius_m": 200e-6, "particle.youngs_modulus_Pa": 5e7,
      "plate.youngs_modulus_Pa": 5e7}
CASES = {
    "v1_kinematic": dict(V1, **{"simulation.protocol": "kinematic"}),
    "v1_p2_kinematic": dict(V1, **dict(P2, **{"simulation.protocol": "kinematic"})),
    "v1_pulloff": dict(V1),
    "v1_seed": dict(V1, **{"simulation.protocol": "seed"}),
    "hertz_e05_kinematic": {"simulation.law": "hertz", "simulation.protocol": "kinematic",
                            "simulation.restitution": 0.5},
    "jkr_e03_pulloff": {"simulation.restitution": 0.3},
    "v1_e05_pulloff": dict(V1, **{"simulation.restitution": 0.5}),
    "jkr_default": {},
    "jkr_explicit_defaults": {"jkr.variant": "hysteretic", "simulation.restitution": None},
}


@pytest.fixture(scope="module")
def batch(tmp_path_factory, run_yade_batch):
    """All CASES in one YADE process; returns {run_id: summary dict} and "_dir"."""
    done = run_yade_batch(CASES, tmp_path_factory.mktemp("yade_edem_runs"))
    return dict(done.summaries, _dir=done.dir)


def _log(batch, rid):
    """The CSV log of a run: {column: numpy array}."""
    data = np.genfromtxt(os.path.join(batch["_dir"], batch[rid]["log"]), delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def _jkr_pulloff(p):
    return 3.0 * math.pi * p["jkr.surface_energy_J_m2"] * p["particle.radius_m"] / 2.0


def _check_peak(s, what):
    expected = _jkr_pulloff(s["params"])
    assert s["outcome"] == "pulled-off", "%s: expected outcome pulled-off, got %s (%s)" % (
        what, s["outcome"], s["outcome_reason"])
    rel = abs(s["peak_tensile_force_N"] - expected) / expected
    assert rel < TOL, "%s: expected peak %.10g N within %g, got %.10g N" % (what, expected, TOL,
                                                                          s["peak_tensile_force_N"])


# --------------------------------------------------------------------------------------------
# (a) EDEM V1
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("rid", ["v1_kinematic", "v1_p2_kinematic", "v1_pulloff", "v1_seed"])
def test_v1_peak_is_3_pi_gamma_Rstar(batch, rid):
    _check_peak(batch[rid], rid)


@pytest.mark.parametrize("rid", ["v1_kinematic", "v1_p2_kinematic", "v1_pulloff"])
def test_v1_attracts_across_the_gap_on_approach(batch, rid):
    s, log = batch[rid], _log(batch, rid)
    p = s["params"]
    Es = p["particle.youngs_modulus_Pa"] / (2.0 * (1.0 - NU ** 2))
    g, Rs = p["jkr.surface_energy_J_m2"], p["particle.radius_m"] / 2.0
    # delta_c = delta(a_c), a_c = (9 pi gamma R*^2 / (2 E*) (3/4 - 1/sqrt 2))^(1/3) (eq 5 at EDEM's a_c)
    a_c = (9.0 * math.pi * g * Rs ** 2 / (2.0 * Es) * (0.75 - 1.0 / math.sqrt(2.0))) ** (1.0 / 3.0)
    delta_c = a_c ** 2 / Rs - math.sqrt(4.0 * math.pi * g * a_c / Es)
    assert s["initial_gap_m"] > -delta_c, "V1: expected the run to start beyond |delta_c| = %.6g m, gap %.6g m" % (
        -delta_c, s["initial_gap_m"])
    gap_rows = (log["phase"] == 0) & (log["overlap_m"] < 0.0)
    attract = gap_rows & (log["normal_force_N"] < 0.0)
    assert attract.any(), "V1: expected a tensile sphere-sphere force at a negative overlap during the approach"
    assert np.all(log["overlap_m"][attract] >= delta_c * (1 + 1e-9)), (
        "V1: tensile force below delta_c = %.6g m" % delta_c)
    far = gap_rows & (log["overlap_m"] < delta_c * (1 + 1e-6))
    assert far.any() and np.all(log["normal_force_N"][far] == 0.0), "V1: expected zero force below delta_c"
    # the logged force is the curve's (stable branch), also at a gap
    on = log["contact"] == 1
    dev = np.max(np.abs(log["elastic_force_N"][on] - log["curve_force_N"][on]))
    assert dev <= 1e-9 * _jkr_pulloff(p), "V1: law vs curve, expected within 1e-9 F_c, got %.3g N" % dev


# --------------------------------------------------------------------------------------------
# (b) EDEM's normal damping: normal_force_N - elastic_force_N is the Tsuji/EDEM formula
# --------------------------------------------------------------------------------------------
def _damping_expected(s, log):
    p, e = s["params"], s["params"]["simulation.restitution"]
    R = p["particle.radius_m"]
    Es, Rs = p["particle.youngs_modulus_Pa"] / (2.0 * (1.0 - NU ** 2)), R / 2.0
    m_eff = p["particle.density_kg_m3"] * 4.0 / 3.0 * math.pi * R ** 3 / 2.0
    beta = math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
    d = log["overlap_m"]
    rate = log["lower_velocity_m_s"] - log["upper_velocity_m_s"]
    S_n = 2.0 * Es * np.sqrt(Rs * np.maximum(d, 0.0))
    return np.where(d > 0.0, -2.0 * math.sqrt(5.0 / 6.0) * beta * np.sqrt(S_n * m_eff) * rate, 0.0)


@pytest.mark.parametrize("rid", ["hertz_e05_kinematic", "jkr_e03_pulloff", "v1_e05_pulloff"])
def test_damping_force_in_the_log(batch, rid):
    s, log = batch[rid], _log(batch, rid)
    expected = _damping_expected(s, log)
    got = log["normal_force_N"] - log["elastic_force_N"]
    assert np.any(np.abs(expected) > 0.0), "%s: expected a nonzero damping force somewhere" % rid
    # 1e-9 relative; the floor 1e-11 |F| covers the log's 12 significant digits of the two forces
    tol = 1e-9 * np.abs(expected) + 1e-11 * np.abs(log["normal_force_N"]) + 1e-30
    bad = np.abs(got - expected) > tol
    i = int(np.argmax(np.abs(got - expected) - tol))
    assert not bad.any(), ("%s: damping force at step %d: expected %.12g N, got %.12g N (%d rows off)"
                           % (rid, int(log["step"][i]), expected[i], got[i], int(bad.sum())))
    assert s["plate_damping_coefficient_N_s_m"] == 0.0, "restitution set: expected the plate dashpot off"
    assert any("restitution" in n for n in s["notes"]), "expected a summary note on the damping"
    assert s["peak_total_tensile_force_N"] >= s["peak_tensile_force_N"] * (1 - 1e-12), (
        "the per-step peak of the total includes the elastic peak's step: expected >= %r, got %r"
        % (s["peak_tensile_force_N"], s["peak_total_tensile_force_N"]))


@pytest.mark.parametrize("rid", ["jkr_e03_pulloff", "v1_e05_pulloff"])
def test_damped_pulloff_peak(batch, rid):
    # the elastic-adhesive peak is still 3 pi gamma R*: the damping is 0 at the negative overlap delta_F
    _check_peak(batch[rid], rid)


def test_hertz_damping_makes_tension_on_retraction(batch):
    # Hertz + damping: while the overlap shrinks (v_n < 0) F_d is tensile, so the total can be
    # tensile at a positive overlap although the elastic force never is.
    s = batch["hertz_e05_kinematic"]
    assert s["peak_tensile_force_N"] == 0.0, "hertz: expected no elastic tension"
    assert s["peak_total_tensile_force_N"] > 0.0, "hertz with damping: expected a tensile total on retraction"


# --------------------------------------------------------------------------------------------
# (c) defaults unchanged
# --------------------------------------------------------------------------------------------
#: The committed HEAD before issue 9 (f8ad672), `yade -n -x yade_scripts/pulloff.py` with the defaults.
HEAD_DEFAULT = {"steps": 572, "peak_tensile_force_N": 1.1780972450691555e-05, "outcome": "pulled-off"}


def test_defaults_unchanged(batch):
    a, b, log = batch["jkr_default"], batch["jkr_explicit_defaults"], _log(batch, "jkr_default")
    for key, value in HEAD_DEFAULT.items():
        assert a[key] == (pytest.approx(value, rel=1e-13) if isinstance(value, float) else value), (
            "default jkr pulloff: expected %s = %r (HEAD), got %r" % (key, value, a[key]))
    skip = {"run_id", "summary_path", "log", "wall_time_s", "loop_time_s", "us_per_step", "overrides"}
    diff = [k for k in a if k not in skip and a[k] != b[k]]
    assert not diff, "explicit defaults (hysteretic, restitution null): expected the same summary, differ in %s" % diff
    assert np.array_equal(log["normal_force_N"], log["elastic_force_N"]), "no damping: expected total == elastic"
    assert a["peak_total_tensile_force_N"] == a["peak_tensile_force_N"], "no damping: expected total peak == peak"
