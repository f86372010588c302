"""The run loop (analysis.simulation.loop) without YADE: a fake stepper (tests/loop_fakes.py: the
upper sphere carried rigidly by its plate, the force the run context's own JKR contact, eqs 4-5)
drives it through every outcome.  References: the JKR pull-off 3 pi gamma R* (R* = R/2 of two
equal spheres, gamma per surface; docs/physics.md), and the outcomes that each scripted fault
must produce (analysis.records.schema)."""
import math
import sys

import pytest

from analysis.config import params
from analysis.records import schema
from analysis.simulation import context, loop, summary
from analysis.simulation.tracker import ENERGY_OR_FORCE, OVERLAP_OUT_OF_RANGE, Guard, Tracker
from loop_fakes import LoggingStepper, RigidStepper, StuckContact


def _ctx(**overrides):
    o = {"simulation.law": "jkr", "simulation.protocol": "kinematic", "simulation.dt_fraction": 0.05,
         "simulation.log_stride": 10 ** 9}
    o.update(overrides)
    return context.resolve(params.load(None, overrides=list(o.items())))


def test_no_yade_is_imported():
    assert not any(m == "yade" or m.startswith("yade.") for m in sys.modules), \
        "expected the loop, the context and the fakes to import no yade module"


def test_pulled_off_peak_is_the_jkr_pulloff_force():
    ctx = _ctx(**{"simulation.tolerance": 1e-9})   # the schedule samples the force minimum to 1e-9
    p = ctx.params
    expected = 3.0 * math.pi * p["jkr.surface_energy_J_m2"] * p["particle.radius_m"] / 2.0   # 3 pi gamma R*, R* = R/2
    r = loop.run_loop(ctx, RigidStepper(ctx))
    assert r.outcome == schema.PULLED_OFF, "expected pulled-off, got %s (%s)" % (r.outcome, r.reason)
    assert abs(r.peak_tension_N - expected) <= 1e-8 * expected, \
        "expected the peak 3 pi gamma R* = %.10g N within 1e-8, got %.10g N" % (expected, r.peak_tension_N)
    # the break: the last overlap in contact, above the hysteretic JKR break-off overlap
    delta_break = ctx.contacts.sphere.delta_break
    assert r.break_overlap_m is not None and r.break_overlap_m >= delta_break, \
        "expected a break overlap >= the break-off overlap %.4g m, got %r" % (delta_break, r.break_overlap_m)
    assert set(r.phase_start_steps) == {"brake", "hold", "retract"}, \
        "expected the phases brake, hold, retract, got %s" % r.phase_start_steps


def test_unstable_on_a_non_finite_force():
    ctx = _ctx()

    def blow_up(st, step):
        if step == 50:
            st.force = lambda d: math.nan
    r = loop.run_loop(ctx, RigidStepper(ctx, script=blow_up))
    assert r.outcome == schema.UNSTABLE and r.steps == 51, \
        "expected unstable at step 51 (the first NaN force), got %s at %d" % (r.outcome, r.steps)
    assert "force not finite" in r.reason, "expected the energy/force reason, got %r" % r.reason


def test_unstable_on_an_overlap_beyond_one_radius():
    ctx = _ctx()

    def leave(st, step):
        if step == 30:
            st.d_top = -2.0 * ctx.bodies.radius_m   # the sphere left its plate by two radii
    r = loop.run_loop(ctx, RigidStepper(ctx, script=leave))
    # the script runs at the end of step 30's advance: the guard sees it after that step
    assert r.outcome == schema.UNSTABLE and r.steps == 30, \
        "expected unstable after step 30, got %s after %d" % (r.outcome, r.steps)
    assert r.reason.startswith("overlap out of range"), "expected the overlap reason, got %r" % r.reason


def test_lifted_off_in_seed_without_socket_adhesion():
    ctx = _ctx(**{"simulation.protocol": "seed", "simulation.socket_adhesion": "off"})
    margin = ctx.motion.gap_margin_m

    def lift(st, step):
        if st.ss_on and step > 300:
            st.bot_on, st.d_bot = False, -2.0 * margin   # the lower sphere hangs, its socket gap open
    r = loop.run_loop(ctx, RigidStepper(ctx, script=lift))
    assert r.outcome == schema.LIFTED_OFF, "expected lifted-off, got %s (%s)" % (r.outcome, r.reason)
    assert r.lift_off_step is not None and r.lift_off_step > 300 and r.hanging_peak_tension_N > 0.0, \
        "expected a lift-off after step 300 with a tension while hanging, got %r, %r" % (
            r.lift_off_step, r.hanging_peak_tension_N)


def test_plate_broke_first():
    ctx = _ctx(**{"simulation.protocol": "pulloff"})

    def plate_breaks(st, step):
        st.plates_on = st.su.pos[2] < st.sl.pos[2] + st.two_R   # off once the plate moves the sphere up past touching
    r = loop.run_loop(ctx, RigidStepper(ctx, script=plate_breaks))
    assert r.outcome == schema.PLATE_BROKE_FIRST, "expected plate-broke-first, got %s (%s)" % (r.outcome, r.reason)


def test_never_contacted():
    ctx = _ctx()

    def no_contact(st, step):
        st.su.pos[2] = st.two_R + 10.0 * ctx.motion.initial_gap_m   # the sphere never comes down
    r = loop.run_loop(ctx, RigidStepper(ctx, script=no_contact))
    assert r.outcome == schema.NEVER_CONTACTED, "expected never-contacted, got %s" % r.outcome
    assert r.reason.startswith("no sphere-sphere contact after a plate travel"), \
        "expected the travel-cap reason, got %r" % r.reason


def test_max_steps():
    ctx = _ctx(**{"simulation.max_steps": 500})
    r = loop.run_loop(ctx, RigidStepper(ctx, contact=StuckContact(1e-7)))
    assert (r.outcome, r.steps) == (schema.MAX_STEPS, 500), \
        "expected max-steps after 500 steps, got %s after %d" % (r.outcome, r.steps)


def test_wall_time():
    ctx = _ctx(**{"simulation.max_steps": 100000, "simulation.max_wall_time_s": 1e-9})
    r = loop.run_loop(ctx, RigidStepper(ctx, contact=StuckContact(1e-7)))
    # the clock is read every 1024 steps: the first reading after step 0 ends the run
    assert (r.outcome, r.steps) == (schema.WALL_TIME, 1024), \
        "expected wall-time after 1024 steps, got %s after %d" % (r.outcome, r.steps)


def _constant(**overrides):
    o = {"simulation.speed_schedule": "constant", "simulation.plate_speed_m_s": 1e-3,
         "simulation.final_hold_s": 1e-6}
    o.update(overrides)
    return _ctx(**o)


def test_constant_schedule_held():
    ctx = _constant(**{"simulation.plate_travel_m": 1e-6})
    st = RigidStepper(ctx, contact=StuckContact(-1e-7))
    r = loop.run_loop(ctx, st)
    assert r.outcome == schema.HELD, "expected held, got %s (%s)" % (r.outcome, r.reason)
    final = r.constant
    assert abs(final["final_plate_z_m"] - final["final_plate_z_target_m"]) <= 1e-8 * ctx.bodies.radius_m, \
        "expected the plate on its final height %r, got %r" % (final["final_plate_z_target_m"],
                                                             final["final_plate_z_m"])
    assert r.phase_start_steps["final-hold"] + ctx.schedule.hold_steps == r.steps, \
        "expected the run to end after the %d hold steps" % ctx.schedule.hold_steps


def test_constant_schedule_pulled_off_at_the_jkr_force():
    ctx = _constant(**{"simulation.plate_speed_m_s": 1e-4, "simulation.plate_travel_m": 1e-6})
    p = ctx.params
    expected = 3.0 * math.pi * p["jkr.surface_energy_J_m2"] * p["particle.radius_m"] / 2.0
    r = loop.run_loop(ctx, RigidStepper(ctx))
    assert r.outcome == schema.PULLED_OFF, "expected pulled-off, got %s (%s)" % (r.outcome, r.reason)
    assert abs(r.peak_tension_N - expected) <= 1e-4 * expected, \
        "expected the peak within 1e-4 of 3 pi gamma R* = %.6g N (one constant speed, no slowing), got %.6g" % (
            expected, r.peak_tension_N)


def test_one_break_definition():
    """A break is an on -> off step at or after the retraction; the last one is kept."""
    notes = []
    tr = Tracker(-1.0, notes)
    seq = [(schema.APPROACH, 0.5, True), (schema.APPROACH, 0.1, False),     # off during the approach: no break
           (schema.HOLD, 0.4, True), (schema.HOLD, 0.3, False),             # nor during the hold
           (schema.RETRACT, 0.2, True), (schema.RETRACT, -0.1, False),      # a break: last on 0.2
           (schema.RETRACT, 0.05, True), (schema.FINAL_HOLD, -0.2, False)]  # a second: last on 0.05
    seen = []
    for step, (phase, d, on) in enumerate(seq, start=1):
        tr.observe(d, 0.0, step, phase, on, False)
        seen.append(tr.break_overlap)
    assert seen == [None, None, None, None, None, 0.2, 0.2, 0.05], \
        "expected breaks only from the retraction on, the last kept: got %s" % seen


def test_tracker_peak_and_increments():
    tr = Tracker(0.0, [])
    for step, (d, F) in enumerate([(-0.1, -1.0), (-0.3, -3.0), (-0.6, -2.0), (-0.7, -2.5)], start=1):
        tr.observe(d, F, step, schema.RETRACT, True, False)
    f = tr.fields(0.5)
    assert (f["peak_tension_N"], f["peak_overlap_m"], f["peak_step"], f["peak_time_s"]) == (3.0, -0.3, 1, 0.5), \
        "expected the peak 3 N at overlap -0.3 m, step index 1, 0.5 s; got %s" % f
    assert f["peak_overlap_increment_m"] == pytest.approx(0.3, abs=1e-15), \
        "expected the larger increment beside the peak, |-0.6 - -0.3| = 0.3 m, got %r" % f["peak_overlap_increment_m"]


class _St:
    d_top = d_bot = 0.0
    ke = 0.0


@pytest.mark.parametrize("d,F,d_top,ke,expected", [
    (0.0, 0.0, 0.0, 0.0, None), (1.0, 0.0, 0.0, 0.0, OVERLAP_OUT_OF_RANGE), (-2.0, 0.0, 0.0, 0.0, OVERLAP_OUT_OF_RANGE),
    (0.0, 0.0, math.nan, 0.0, OVERLAP_OUT_OF_RANGE), (0.0, 0.0, 0.0, 11.0, ENERGY_OR_FORCE),
    (0.0, math.nan, 0.0, 0.0, ENERGY_OR_FORCE), (0.0, 0.0, 0.0, 10.0, None)])
def test_guard(d, F, d_top, ke, expected):
    st = _St()
    st.d_top, st.ke = d_top, ke
    got = Guard(-1.0, 0.5, 10.0).check(d, F, st)
    assert got == expected, "gap limit -1, overlap limit 0.5, energy limit 10 J: expected %r, got %r" % (expected, got)


# --- the settle check of the constant schedule's read-out (analysis.simulation.summary.settle_check)
def _hold_row(F_N, vu=0.0, vl=0.0):
    """A log row of the final hold with total force ``F_N`` and sphere velocities [m/s]."""
    r = [0.0] * len(schema.LOG_COLUMNS)
    r[schema.LOG_INDEX["phase"]] = schema.FINAL_HOLD
    r[schema.LOG_INDEX["normal_force_N"]] = F_N
    r[schema.LOG_INDEX["upper_velocity_m_s"]], r[schema.LOG_INDEX["lower_velocity_m_s"]] = vu, vl
    return tuple(r)


def test_settle_check_reads_the_last_samples_against_its_thresholds():
    ctx = _constant(**{"simulation.plate_travel_m": 1e-6})
    V = ctx.params["simulation.plate_speed_m_s"]
    # defaults: the last 5 rows, force change <= 1e-2, kinetic energy <= 1e-4 x 1/2 m V^2
    early = [_hold_row(-5e-7)]   # an earlier row outside the window does not count
    c = summary.settle_check(ctx, early + [_hold_row(-1e-7)] * 5)
    assert c["readout_settled"] and c["readout_force_change"] == 0.0 and c["readout_settle_samples"] == 5, \
        "five equal forces at rest (the window's rows): settled, change 0, expected; got %s" % c
    c = summary.settle_check(ctx, [_hold_row(-1e-7)] * 4 + [_hold_row(-1.02e-7)])
    assert c["readout_force_change"] == pytest.approx(0.02e-7 / 1.02e-7, rel=1e-12) and not c["readout_settled"], \
        "change (1.02 - 1) / 1.02 = 0.0196 > 1e-2: unsettled expected; got %s" % c
    c = summary.settle_check(ctx, [_hold_row(-1e-7)] * 4 + [_hold_row(-1.005e-7)])
    assert c["readout_settled"], "change 0.005 / 1.005 = 0.005 <= 1e-2: settled expected; got %s" % c
    c = summary.settle_check(ctx, [_hold_row(-1e-7, vu=0.02 * V)] + [_hold_row(-1e-7)] * 4)
    assert c["readout_kinetic_energy_ratio"] == pytest.approx(4e-4, rel=1e-12) and not c["readout_settled"], \
        "an upper sphere at 2 %% of V: kinetic energy ratio 0.02^2 = 4e-4 > 1e-4, unsettled expected; got %s" % c
    c = summary.settle_check(ctx, [_hold_row(-1e-7, vl=0.005 * V)] * 5)
    assert c["readout_kinetic_energy_ratio"] == pytest.approx(2.5e-5, rel=1e-12) and c["readout_settled"], \
        "a lower sphere at 0.5 %% of V: ratio 2.5e-5 <= 1e-4, settled expected; got %s" % c
    weight = ctx.bodies.mass_kg * ctx.params["simulation.gravity_m_s2"]
    c = summary.settle_check(ctx, [_hold_row(0.0)] * 4 + [_hold_row(-1e-10)])
    assert c["readout_force_change"] == pytest.approx(1e-10 / weight, rel=1e-12) and c["readout_settled"], \
        "forces near 0: the change relative to one weight %.4g N, 1e-10 / weight = %.3g, settled" % (
            weight, 1e-10 / weight)
    c = summary.settle_check(ctx, [_hold_row(-1e-7)])
    assert c["readout_settled"] is False and c["readout_settle_samples"] == 1, \
        "one saved row cannot show a constant force: unsettled expected; got %s" % c


def _constant_logged(**overrides):
    # saved rows every 1e-7 s: about ten in the 1e-6 s final hold
    o = {"simulation.plate_travel_m": 1e-6, "simulation.output_interval_s": 1e-7}
    o.update(overrides)
    return _constant(**o)


def test_a_pair_at_rest_in_the_hold_gives_a_settled_read_out():
    ctx = _constant_logged()
    r = loop.run_loop(ctx, LoggingStepper(ctx, contact=StuckContact(-1e-7)))
    out = summary.readout(ctx, r, unstable=False)
    assert r.outcome == schema.HELD and out["readout_force_N"] == pytest.approx(1e-7, rel=1e-15), \
        "held, read-out 1e-7 N expected; got %s, %s" % (r.outcome, out["readout_force_N"])
    assert out["readout_settled"] is True and out["readout_force_change"] == 0.0 \
        and out["readout_kinetic_energy_J"] == 0.0 and out["readout_settle_samples"] == 5, \
        "a constant force at rest: settled over the last 5 rows, change 0, kinetic energy 0 expected; got %s" % out


def test_a_pair_still_moving_in_the_hold_is_unsettled():
    ctx = _constant_logged()
    V = ctx.params["simulation.plate_speed_m_s"]
    hold = ctx.schedule.hold_steps

    def keep_moving(st, step):
        st.extra_velocity = 0.05 * V      # the upper sphere still moves at 5 % of V
    r = loop.run_loop(ctx, LoggingStepper(ctx, script=keep_moving, contact=StuckContact(-1e-7)))
    out = summary.readout(ctx, r, unstable=False)
    assert out["readout_kinetic_energy_ratio"] == pytest.approx(0.05 ** 2, rel=1e-12) and not out["readout_settled"], \
        "a sphere at 5 %% of V in the hold: kinetic energy ratio 2.5e-3 > 1e-4, unsettled expected; got %s" % out

    def oscillate(st, step):     # a force that swings by +-50 % over ~3 saved rows
        st.force = lambda d, s=step: -1e-7 * (1.0 + 0.5 * math.sin(2.0 * math.pi * s * st.dt / 3.3e-7))
    r = loop.run_loop(ctx, LoggingStepper(ctx, script=oscillate, contact=StuckContact(-1e-7)))
    out = summary.readout(ctx, r, unstable=False)
    assert hold > 0 and out["readout_force_change"] > 0.5 and not out["readout_settled"], \
        "a force swinging by +-50 %% in the hold: change > 0.5 (about 2/3 over a period), unsettled; got %s" % out


def _timed_hold_row(t_s, F_N, vu, vl):
    r = list(_hold_row(F_N, vu, vl))
    r[schema.LOG_INDEX["time_s"]] = t_s
    return tuple(r)


def test_a_pair_in_free_flight_is_unsettled_however_slow():
    """Near the top of its flight a pair is slow and its force a constant 0, but it falls at g: the
    acceleration test |v(last) - v(first)| / span <= 1e-2 g flags it (docs/physics.md#settle-check)."""
    ctx = _constant(**{"simulation.plate_travel_m": 1e-6, "simulation.gravity": "on"})
    g, V = ctx.bodies.gravity_m_s2, ctx.params["simulation.plate_speed_m_s"]
    assert g == pytest.approx(9.81), "gravity on: 9.81 m/s2 expected, got %r" % g
    t = [i * 1e-7 for i in range(5)]
    flight = [_timed_hold_row(x, 0.0, 2e-6 - g * x, 2e-6 - g * x) for x in t]
    c = summary.settle_check(ctx, flight)
    assert c["readout_kinetic_energy_ratio"] < 1e-4 and c["readout_force_change"] == 0.0, \
        "the flight window is slow (|v| <= 2e-6 m/s, 0.2 %% of V = %g m/s) with a constant force: %s" % (V, c)
    assert c["readout_acceleration_ratio"] == pytest.approx(1.0, rel=1e-9) and not c["readout_settled"], \
        "falling at g: acceleration ratio 1 > 1e-2, unsettled expected; got %s" % c
    at_rest = [_timed_hold_row(x, -1e-7, 0.0, 1e-9 * (1 if i == 4 else -1)) for i, x in enumerate(t)]
    c = summary.settle_check(ctx, at_rest)
    assert c["readout_acceleration_ratio"] == pytest.approx(2e-9 / 4e-7 / g, rel=1e-9) and c["readout_settled"], \
        "a change of 2e-9 m/s over 4e-7 s: ratio 5.1e-4 <= 1e-2, settled expected; got %s" % c


def test_a_supported_sphere_vibrating_in_place_is_not_taken_for_a_fall():
    """The velocities sampled every output interval alias a contact vibration far faster than it:
    their change over the window is no mean acceleration.  With the upper sphere on its plate and
    the lower one held by the pair (top_contact 1, contact 1) the acceleration test is not applied:
    a change of 4e-6 m/s over 4e-7 s (ratio 1.02 g) stays settled when force and kinetic energy are."""
    ctx = _constant(**{"simulation.plate_travel_m": 1e-6, "simulation.gravity": "on"})
    g = ctx.bodies.gravity_m_s2
    rows = []
    for i in range(5):
        r = list(_timed_hold_row(i * 1e-7, -1e-7, 2e-6 if i == 0 else -2e-6, 0.0))
        r[schema.LOG_INDEX["contact"]], r[schema.LOG_INDEX["top_contact"]] = 1, 1
        rows.append(tuple(r))
    c = summary.settle_check(ctx, rows)
    assert c["readout_acceleration_ratio"] == pytest.approx(4e-6 / 4e-7 / g, rel=1e-9) and c["readout_settled"], \
        "supported: ratio %.3g reported, settled expected; got %s" % (4e-6 / 4e-7 / g, c)
    free = [tuple(list(r[:schema.LOG_INDEX["top_contact"]]) + [0] + list(r[schema.LOG_INDEX["top_contact"] + 1:]))
            for r in rows]
    c = summary.settle_check(ctx, free)
    assert not c["readout_settled"], "the same velocities with no plate contact: a fall, unsettled expected; got %s" % c
