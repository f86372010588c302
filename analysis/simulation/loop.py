"""The run loop of one pull-off run: ``run_loop(ctx, stepper) -> RunResult``; plain Python, no YADE.

SI units.  ``ctx`` is the run context (analysis.simulation.context.resolve); the stepper makes
one step (yade_scripts/steppers.py in a run; any object with the attributes below in the tests).
The loop, every step:

1. the plate velocity of the phase (``ctx.schedule``, analysis.simulation.schedule) and
   ``stepper.advance(v, want_row)``: the stepper computes the forces and makes the step;
2. the stability guard (:class:`analysis.simulation.tracker.Guard`), the peak/break tracker
   (:class:`analysis.simulation.tracker.Tracker`: the peak tensile force of the sphere-sphere
   contact and its overlap every step, not only logged ones, the largest overlap, the break, the
   lift-off), the plate's phase (approach, brake, hold, retract, final hold:
   analysis.records.schema) and the stop as soon as the outcome is known.

The loop's state between steps is one :class:`LoopState` (named fields); the loop body runs
1e3-1e5 times per run: its constants are locals, its calls bound methods.

Schedules (analysis.simulation.schedule).  ``auto`` and ``fixed`` (:func:`_loop_ramped`): the
approach brakes onto the preload (predicted from the overlap rate; exactly in 'kinematic'), holds,
retracts; ``simulation.stop: break`` ends the run at the pull-off once the contact is lost while
the spheres separate (else once the gap exceeds the margin).  ``constant`` (the paper's steps b,
c; :func:`_loop_constant`, docs/physics.md#constant-plate-speed): down at ``plate_speed_m_s`` to
touching, up to ``plate_travel_m`` above the turning point, the final hold of ``final_hold_s``;
no early stop (``simulation.stop`` ignored), the outcome from the state at the end (``held``:
the contact still holds with every plate contact on), ``simulation.max_steps`` raised to the
planned steps.

Log rows: every ``simulation.log_stride``-th step, or with ``simulation.output_interval_s`` the
first step at or after each multiple of that simulated time (:func:`next_row_step`, EDEM-like).

Stability guard (outcome ``unstable``, no force reported): before the run, a time step above the
linearised leapfrog limit at the preload stiffness (analysis.numerics.stability; off with
``simulation.linear_stability_guard``: no step made); during it, a non-finite value, an overlap
above ``max_overlap_ratio`` R (raised to 10x the overlaps the run means to reach, at most R), a
sphere more than one radius away from its plate or from the other sphere (it left the gap; in the
constant schedule one radius plus the plate travel), or a kinetic energy above
``ke_blowup_ratio`` times the energy scale (reference force x characteristic overlap + kinetic
energy of the moving plate's speed).

The stepper contract (what the loop reads; yade_scripts/steppers.py documents the meaning):
``advance(v_plate, want_row) -> (d, F)`` makes one step and returns the sphere-sphere overlap [m]
and the normal force [N] of it; after it, ``ss_on``, ``bot_on``, ``plates_on`` (bools),
``d_top``, ``d_bot`` [m], ``ke`` [J], ``F`` [N] and, when a row was asked for, ``row_time`` [s]
and ``row_state`` (a tuple: the log columns after time_s, step, phase).  The constant schedule
reads ``two_R`` [m] and the z positions ``su.pos[2]``, ``sl.pos[2]`` (upper and lower sphere)
and ``st.pos[2]`` (top plate) [m].  At the end: ``top_tension_max``, ``bottom_tension_max``,
``curve_max_dev``, ``total_tension_max``.
"""
import math
import time

from analysis.records.schema import (APPROACH, BRAKE, FINAL_HOLD, HOLD, LIFTED_OFF, MAX_STEPS, NEVER_CONTACTED,
                                     PHASE_NAMES, PLATE_BROKE_FIRST, PULLED_OFF, RETRACT, UNSTABLE, WALL_TIME)

from . import outcomes
from .summary import RunResult
from .tracker import Guard, Tracker


def run_loop(ctx, st):
    """The loop of the run context's schedule with stepper ``st``, or the linearised guard's
    refusal (no step); returns the RunResult (its ``loop_time_s`` set, not its wall time)."""
    reason = outcomes.linear_guard_reason(ctx)
    if reason:
        return outcomes.not_run(st, reason)
    return (_loop_constant if ctx.schedule.constant else _loop_ramped)(ctx, st)


class LoopState:
    """The loop's state between steps: the outcome once known (None: not yet), the phase, the time
    in it [s], its velocity function and end time [s], the steps made, the plate travel [m], the
    approach's previous overlap and overlap rate (its preload prediction), the last overlap and
    force, the guard's verdict, the log rows, the notes, the phase start steps, the step of the
    next log row; the constant schedule's steps left in its phase and touching (step, plate z)."""

    __slots__ = ("outcome", "phase", "t_phase", "velocity", "t_end", "step", "travel", "q_prev", "rate",
                 "d", "F", "guard_failure", "rows", "notes", "phase_steps", "next_row", "left", "touch")

    def __init__(self, ctx):
        self.outcome, self.phase, self.t_phase, self.t_end = None, APPROACH, 0.0, 0.0
        self.velocity = ctx.schedule.velocities[APPROACH]
        self.step, self.travel, self.q_prev, self.rate = 0, 0.0, None, 0.0
        self.d, self.F, self.guard_failure = -ctx.motion.initial_gap_m, None, None
        self.rows, self.notes, self.phase_steps, self.next_row = [], [], {}, 0
        self.left, self.touch = 0, None

    def enter(self, phase, velocities):
        """Start ``phase`` at the current step (its time 0, its velocity function)."""
        self.phase_steps[PHASE_NAMES[phase]] = self.step
        self.phase, self.t_phase = phase, 0.0
        if velocities is not None:
            self.velocity = velocities[phase]


def _wall_clock(ctx):
    """(the loop's start, the monotonic time it stops at: simulation.max_wall_time_s later; inf: no limit).

    The loops read the clock when ``step & 1023`` is 0 (step 0 apart), every 1024 steps (a step costs ~7 us:
    the limit is overshot by ~10 ms at most): one integer AND per step, no call; the loop that ends
    so ends with outcome wall-time."""
    loop0, limit = time.monotonic(), ctx.params["simulation.max_wall_time_s"]
    return loop0, math.inf if limit is None else loop0 + limit


def next_row_step(step, dt, interval):
    """With an output interval [s]: the step of the log row after the one of ``step``, the first
    step whose start time (step x dt) reaches the next multiple of the interval (EDEM writes at
    fixed simulated times; a run samples them at the step that first reaches each one)."""
    k = math.floor(step * dt / interval + 1e-9) + 1
    return max(step + 1, int(math.ceil(k * interval / dt - 1e-6)))


def _loop_ramped(ctx, st):
    """The auto and fixed schedules' loop, from the approach to the outcome (module doc)."""
    p, m, g, sched, dt = ctx.params, ctx.motion, ctx.guard, ctx.schedule, ctx.time.dt_s
    advance, start_brake, velocities = st.advance, sched.start_brake, sched.velocities
    stride, max_steps, interval = p["simulation.log_stride"], p["simulation.max_steps"], p["simulation.output_interval_s"]
    t_hold, margin, half_ramp, travel_cap = ctx.time.hold_time_s, m.gap_margin_m, 0.5 * ctx.ramp_time_s, m.travel_cap_m
    use_force = m.target_force_N is not None
    q_target = m.target_force_N if use_force else m.target_overlap_m
    lift_possible = ctx.protocol == "seed" and not ctx.bodies.socket_adhesion
    stop_at_break = p["simulation.stop"] == "break"
    s = LoopState(ctx)
    tr = Tracker(s.d, s.notes)
    observe, check, append = tr.observe, Guard(-ctx.bodies.radius_m, g.overlap_limit_m,
                                               g.kinetic_energy_limit_J).check, s.rows.append
    loop0, deadline = _wall_clock(ctx)
    while s.step < max_steps and (s.step & 1023 or not s.step or time.monotonic() < deadline):   # clock: every 1024
        step, phase = s.step, s.phase
        v = s.velocity(s.t_phase, s.d)
        want = step == s.next_row
        d, F = advance(v, want)
        s.d, s.F = d, F
        if want:
            append((st.row_time, step, phase) + st.row_state)
            s.next_row = step + stride if interval is None else next_row_step(step, dt, interval)
        s.step = step = step + 1
        s.t_phase += dt
        failure = check(d, F, st)
        if failure:
            s.guard_failure = failure
            s.outcome = UNSTABLE
            break
        ss_on = st.ss_on
        lifted = lift_possible and ss_on and not st.bot_on
        observe(d, F, step, phase, ss_on, lifted)
        if lifted and -st.d_bot > margin:
            s.outcome = LIFTED_OFF
            break
        if phase == RETRACT:
            if ss_on:
                if not st.plates_on and not lifted:
                    s.outcome = PLATE_BROKE_FIRST
                    break
            elif -d > margin or (stop_at_break and tr.break_overlap is not None and d < tr.break_overlap):
                s.outcome = PULLED_OFF
                break
        elif phase == APPROACH:
            s.travel -= v * dt
            if tr.ever:
                if not use_force:
                    rate = 0.0 if s.q_prev is None else (d - s.q_prev) / dt
                    s.q_prev = d
                    s.rate = rate = 0.0 if rate < 0.0 else (-3.0 * v if rate > -3.0 * v else rate)
                if (F if use_force else d + s.rate * half_ramp) >= q_target:   # the predicted preload
                    s.enter(BRAKE, velocities)
                    s.t_end = (start_brake(v) if use_force else
                               start_brake(v, q_target - d - s.rate * dt, s.rate)) - 0.5 * dt
            if s.phase == APPROACH and s.travel > travel_cap:
                if not tr.ever:
                    s.outcome = NEVER_CONTACTED
                    break
                s.notes.append("preload not reached within the approach travel cap %.4g m (step %d): braked there"
                               % (travel_cap, step))
                s.enter(BRAKE, velocities)
                s.t_end = start_brake(v) - 0.5 * dt
        elif s.t_phase >= s.t_end:   # the brake (t_end: its time less half a step) or the hold (t_hold) is over
            s.enter(HOLD if phase == BRAKE else RETRACT, velocities)
            s.t_end = t_hold
            if s.phase == RETRACT and not tr.ever:
                s.outcome = NEVER_CONTACTED
                break
    if s.outcome is None:   # no break: the step cap, or the while's clock
        s.outcome = MAX_STEPS if s.step >= max_steps else WALL_TIME
    return RunResult(loop_time_s=time.monotonic() - loop0, outcome=s.outcome, steps=s.step,
                     reason=outcomes.reason(s, ctx, st, tr.break_overlap, loop0), phase_start_steps=s.phase_steps,
                     notes=s.notes, rows=s.rows, **tr.fields(dt), **outcomes.stepper_totals(st))


def _loop_constant(ctx, st):
    """The constant schedule's loop (analysis.simulation.schedule): down at V to touching (the
    overlap from the spheres' positions after a step >= 0), up at V to the final height, the
    final hold; no early stop (``simulation.stop`` is ignored), the outcome from the state at the
    end (outcomes.final_outcome).  The guard is that of the ramped loop, with the gaps allowed to
    open to the plate's travel.  Returns the RunResult."""
    sched, p, g, dt = ctx.schedule, ctx.params, ctx.guard, ctx.time.dt_s
    advance, retract, stride, interval = st.advance, sched.retract, p["simulation.log_stride"], \
        p["simulation.output_interval_s"]
    max_steps = max(p["simulation.max_steps"], sched.planned_steps)
    cap, V = ctx.motion.travel_cap_m, sched.v_fast
    lift_possible = ctx.protocol == "seed" and not ctx.bodies.socket_adhesion
    su, sl, plate, two_R = st.su, st.sl, st.st, st.two_R
    s = LoopState(ctx)
    tr = Tracker(s.d, s.notes)
    # a gap up to the plate's travel plus one radius is the motion, not a sphere that left the scene
    check = Guard(-(ctx.bodies.radius_m + sched.final_travel), g.overlap_limit_m, g.kinetic_energy_limit_J).check
    observe, append, v = tr.observe, s.rows.append, -V
    loop0, deadline = _wall_clock(ctx)
    while s.step < max_steps and (s.step & 1023 or not s.step or time.monotonic() < deadline):   # clock: every 1024
        step, phase = s.step, s.phase
        want = step == s.next_row
        d, F = advance(v, want)
        s.d, s.F = d, F
        if want:   # the row of the step just made
            append((st.row_time, step, phase) + st.row_state)
            s.next_row = step + stride if interval is None else next_row_step(step, dt, interval)
        s.step = step = step + 1
        failure = check(d, F, st)
        if failure:
            s.guard_failure = failure
            s.outcome = UNSTABLE
            break
        observe(d, F, step, phase, st.ss_on, lift_possible and st.ss_on and not st.bot_on)
        if phase == APPROACH:
            s.travel += V * dt
            if two_R - (su.pos[2] - sl.pos[2]) >= 0.0:    # touched, judged from the spheres
                s.enter(RETRACT, None)
                s.left, s.touch = sched.plan_retract(), (step, plate.pos[2])
                v = retract(0.0, d)
            elif s.travel > cap:
                s.outcome = NEVER_CONTACTED
                break
        elif phase == RETRACT:
            s.left -= 1
            v = retract(0.0, d)
            if s.left <= 0:
                s.enter(FINAL_HOLD, None)
                s.left, v = sched.hold_steps, 0.0
        else:
            s.left -= 1
        if s.phase == FINAL_HOLD and s.left <= 0:
            s.outcome = outcomes.final_outcome(st, lift_possible)
            break
    if s.outcome is None:   # no break: the step cap or the clock
        s.outcome = MAX_STEPS if s.step >= max_steps else WALL_TIME
    final = outcomes.constant_fields(ctx, s.touch, plate.pos[2], dt)
    return RunResult(loop_time_s=time.monotonic() - loop0, outcome=s.outcome, steps=s.step,
                     reason=outcomes.constant_reason(s, ctx, st, final, max_steps, loop0),
                     phase_start_steps=s.phase_steps, notes=s.notes, rows=s.rows, constant=final,
                     **tr.fields(dt), **outcomes.stepper_totals(st))
