"""Tests of the constant plate speed schedule (simulation.speed_schedule: constant), the EDEM-like
output (simulation.output_interval_s) and the paper's read-out (readout_force_N).

All constant-schedule cases run in ONE YADE process (yade_scripts/run_batch.py, a module fixture):
a JKR pull-off at the default small surface energy (0.05 J/m2), the plate at 0.01 m/s (three
times the auto schedule's fast speed there), 0.3 um of travel (about 16 characteristic overlaps:
past the break) and a 3 us final hold, so every run is a few thousand steps at most.

Expected values come from the plate's kinematics alone, independent of the code under test: the
plate moves at V until the step at whose end the spheres touch, then up at V to plate_travel_m
above that turning point, then stands.  The turning point is the first step end at or after the
touch, so between two time steps it moves by less than V dt_max, and so does the final height;
the retraction, both of whose legs move with the turning point, by less than 2 V dt_max.
The default (auto) schedule is compared, run by run and key by key, with the stored reference
tests/data/constant_speed_reference.json (made from the base commit's code; its provenance and the
command that regenerates it are in the file and in tests/data/regenerate.py).
"""
import json
import math
import os

import numpy as np
import pytest

pytestmark = pytest.mark.yade

V = 0.01            # m/s, plate speed
TRAVEL = 3e-7       # m, final height above the turning point
HOLD = 3e-6         # s, final hold
DT_FRACTIONS = (0.01, 0.05, 0.2, 0.4)
INTERVAL = 5e-7     # s, output interval (about 12 steps at 5 % of dt_R)
FINAL_HOLD_PHASE = 4

BASE = {"simulation.protocol": "pulloff", "simulation.speed_schedule": "constant",
        "simulation.plate_speed_m_s": V, "simulation.plate_travel_m": TRAVEL, "simulation.final_hold_s": HOLD}


def _cases():
    cases = {"traj_%g" % f: dict(BASE, **{"simulation.dt_fraction": f}) for f in DT_FRACTIONS}
    cases["interval"] = dict(BASE, **{"simulation.dt_fraction": 0.05, "simulation.output_interval_s": INTERVAL})
    # 2 nm of travel: the contact still holds, in tension, at the final height (a non-zero read-out)
    cases["held"] = dict(BASE, **{"simulation.plate_travel_m": 2e-9, "simulation.output_interval_s": INTERVAL})
    cases["max_steps"] = dict(BASE, **{"simulation.max_steps": 100})
    return cases


CASES = _cases()
REFERENCE_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "constant_speed_reference.json")
with open(REFERENCE_FILE) as _fh:
    REFERENCE = json.load(_fh)
#: default (auto) runs compared with the stored reference (the cases are the file's)
DEFAULT_CASES = REFERENCE["cases"]


@pytest.fixture(scope="module")
def batch(tmp_path_factory, run_yade_batch):
    done = run_yade_batch(dict(CASES, **DEFAULT_CASES), tmp_path_factory.mktemp("constant_runs"))
    return dict(done.summaries, _dir=done.dir)


def _log(batch, rid):
    path = os.path.join(batch["_dir"], batch[rid]["log"])
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def _dt_max(batch):
    return max(batch["traj_%g" % f]["dt_s"] for f in DT_FRACTIONS)


def test_plate_trajectory_is_the_same_at_every_time_step(batch):
    """Logged plate position against time at 1, 5, 20 and 40 % of dt_R, interpolated onto common
    times (the plate moves linearly within a step and every step is logged: the interpolation
    is exact): within 2 V dt_max of the finest run (module doc)."""
    dt_max = _dt_max(batch)
    bound = 2.0 * V * dt_max
    ref = _log(batch, "traj_0.01")
    t_end = min(_log(batch, "traj_%g" % f)["time_s"][-1] for f in DT_FRACTIONS)
    times = np.linspace(0.0, t_end, 2000)
    z_ref = np.interp(times, ref["time_s"], ref["plate_z_m"])
    for f in DT_FRACTIONS[1:]:
        log = _log(batch, "traj_%g" % f)
        dev = np.max(np.abs(np.interp(times, log["time_s"], log["plate_z_m"]) - z_ref))
        assert dev < bound, ("dt fraction %g: plate position differs from the 1 %% run by %.3g m, expected "
                             "< 2 V dt_max = %.3g m" % (f, dev, bound))
    # the plate really went down, up by the travel and stood: the first and last positions
    assert ref["plate_velocity_m_s"][0] == pytest.approx(-V, rel=1e-12), "expected the approach at -V"
    assert np.max(ref["plate_velocity_m_s"]) == pytest.approx(V, rel=1e-12), "expected the retraction at +V"
    assert np.all(ref["plate_velocity_m_s"][ref["phase"] == FINAL_HOLD_PHASE] == 0.0), "expected a still plate"


def test_touching_position_and_final_height_agree(batch):
    """Turning point and final height: within V dt_max of each other at every dt; the final height
    is the turning point + plate_travel_m (to rounding, 1e-12 m); the spheres touch there."""
    dt_max = _dt_max(batch)
    bound = V * dt_max
    runs = [batch["traj_%g" % f] for f in DT_FRACTIONS]
    for s in runs:
        assert s["outcome"] == "pulled-off", "expected pulled-off at the final height, got %s (%s)" % (
            s["outcome"], s["outcome_reason"])
        assert abs(s["final_plate_z_m"] - (s["touch_plate_z_m"] + TRAVEL)) < 1e-12, (
            "dt fraction %g: final plate z %.12g m, expected turning point + travel = %.12g m"
            % (s["dt_fraction"], s["final_plate_z_m"], s["touch_plate_z_m"] + TRAVEL))
        assert s["steps"] == s["phase_start_steps"]["final-hold"] + math.ceil(HOLD / s["dt_s"] - 1e-9), (
            "expected the run to end after the final hold of %g s (no early stop)" % HOLD)
        log = _log(batch, "traj_%g" % s["dt_fraction"])
        k = s["touch_step"]
        assert log["overlap_m"][k - 1] < 0.0 <= log["overlap_m"][k], (
            "expected the first logged overlap >= 0 at the turning step %d" % k)
    for key in ("touch_plate_z_m", "final_plate_z_m"):
        values = [s[key] for s in runs]
        spread = max(values) - min(values)
        assert spread < bound, "%s spreads %.3g m over the dt fractions, expected < V dt_max = %.3g m" % (
            key, spread, bound)


def test_output_interval_spaces_the_rows(batch):
    """With output_interval_s the log keeps the first step at or after each multiple of it: row j
    starts in [j I, j I + dt)."""
    s = batch["interval"]
    log = _log(batch, "interval")
    t, dt = log["time_s"], s["dt_s"]
    j = np.arange(len(t))
    assert len(t) == math.floor((s["steps"] - 1) * dt / INTERVAL) + 1, "expected one row per interval reached"
    assert np.all(t >= j * INTERVAL - 1e-15) and np.all(t < j * INTERVAL + dt + 1e-15), (
        "expected row j at a time in [j x %g s, j x %g s + dt); worst offset %.3g s (dt %.3g s)"
        % (INTERVAL, INTERVAL, np.max(t - j * INTERVAL), dt))


@pytest.mark.parametrize("rid", ["interval", "held", "traj_0.05"])
def test_readout_is_the_last_saved_tension_of_the_final_hold(batch, rid):
    """readout_force_N: the tensile normal_force_N of the last saved final-hold row (0 if not
    tensile), readout_hold_peak_force_N the largest over those rows, both recomputed here from
    the CSV; readout_samples: their number."""
    s = batch[rid]
    log = _log(batch, rid)
    hold = log["phase"] == FINAL_HOLD_PHASE
    expected = max(0.0, float(-log["normal_force_N"][hold][-1]))
    expected_peak = max(0.0, float(np.max(-log["normal_force_N"][hold])))
    assert s["readout_samples"] == int(np.sum(hold)), "expected %d read-out samples" % np.sum(hold)
    assert s["readout_force_N"] == pytest.approx(expected, rel=1e-9, abs=1e-30), (
        "%s: expected readout_force_N = %.10g N (the CSV's last hold row), got %r" % (rid, expected, s["readout_force_N"]))
    assert s["readout_hold_peak_force_N"] == pytest.approx(expected_peak, rel=1e-9, abs=1e-30), (
        "%s: expected readout_hold_peak_force_N = %.10g N (from the CSV), got %r"
        % (rid, expected_peak, s["readout_hold_peak_force_N"]))
    assert s["readout_window_s"] == pytest.approx(math.ceil(HOLD / s["dt_s"] - 1e-9) * s["dt_s"], rel=1e-12)
    assert s["sampled_peak_tensile_force_N"] == pytest.approx(max(0.0, float(np.max(-log["normal_force_N"]))),
                                                              rel=1e-9, abs=1e-30)
    assert s["peak_tensile_force_N"] >= s["readout_hold_peak_force_N"] >= s["readout_force_N"], \
        "the per-step peak bounds the hold's peak, which bounds the read-out"


def test_held_contact_gives_a_tensile_readout(batch):
    s = batch["held"]
    assert s["outcome"] == "held", "2 nm of travel: expected outcome held, got %s (%s)" % (
        s["outcome"], s["outcome_reason"])
    assert s["exit_status"] == 0
    assert s["readout_force_N"] > 0.0, "expected a tensile read-out while the contact holds"


def test_max_steps_is_raised_to_the_planned_run(batch):
    s = batch["max_steps"]
    assert s["outcome"] == "pulled-off", "max_steps 100: expected the cap raised and pulled-off, got %s (%s)" % (
        s["outcome"], s["outcome_reason"])
    assert s["steps"] > 100 and s["planned_steps"] >= s["steps"]


#: documentation of the log's columns, not a record: not compared
NOT_COMPARED = {"log_columns", "params"}


@pytest.mark.parametrize("rid", sorted(DEFAULT_CASES))
def test_default_schedule_matches_the_stored_reference(batch, rid):
    """The auto schedule's summary equals the stored reference key by key, exactly (forces bit
    for bit; tolerance and provenance: the file's "provenance"); keys the reference does not have
    are new and not compared.  Regenerate only for an intended change:
    /usr/bin/python3 tests/data/regenerate.py constant_speed"""
    old, new = REFERENCE["summaries"][rid], batch[rid]
    prov = REFERENCE["provenance"]
    for key, value in old.items():
        if key in NOT_COMPARED:
            continue
        assert key in new, "%s: summary key %s missing; the reference (commit %s) has %r" % (
            rid, key, prov["commit"][:10], value)
        assert new[key] == value, "%s: summary key %s: expected %r (reference, commit %s), got %r" % (
            rid, key, value, prov["commit"][:10], new[key])
    for key, value in old["params"].items():
        assert new["params"].get(key) == value, "%s: parameter %s: expected %r (reference), got %r" % (
            rid, key, value, new["params"].get(key))
    assert new["outcome"] == "pulled-off", "%s: expected pulled-off, got %s" % (rid, new["outcome"])
