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
    """The loop's state: the outcome once known (None: not yet), the phase, the time in it [s], its
    velocity function and end time [s], the steps made, the plate travel [m], the approach's
    previous overlap and overlap rate (its preload prediction), the last overlap and force, the
    guard's verdict, the log rows, the notes, the phase start steps, the step of the next log
    row; the constant schedule's steps left in its phase and touching (step, plate z).

    The loop body keeps the fields it changes every step (step, phase, time in phase, velocity,
    overlap, force, travel, next row) in local variables, for speed, and stores them here when a
    phase starts (:meth:`enter`) and when the loop ends (:meth:`end`).  Measured with a fake
    stepper (min of 300 interleaved runs): every field read and written here each step cost
    ~1 us per step more than the former all-locals loop; the locals leave ~0.2 us per step, the
    calls of the one Tracker and the one Guard."""

    __slots__ = ("outcome", "phase", "t_phase", "velocity", "t_end", "step", "travel", "q_prev", "rate",
                 "d", "F", "guard_failure", "rows", "notes", "phase_steps", "next_row", "left", "touch")

    def __init__(self, ctx):
        self.outcome, self.phase, self.t_phase, self.t_end = None, APPROACH, 0.0, 0.0
        self.velocity = ctx.schedule.velocities[APPROACH]
        self.step, self.travel, self.q_prev, self.rate = 0, 0.0, None, 0.0
        self.d, self.F, self.guard_failure = -ctx.motion.initial_gap_m, None, None
        self.rows, self.notes, self.phase_steps, self.next_row = [], [], {}, 0
        self.left, self.touch = 0, None

    def enter(self, phase, step, velocities=None):
        """Start ``phase`` at ``step`` (its time 0; its velocity function from ``velocities``, the
        schedule's per-phase functions, if given); returns the velocity function."""
        self.phase_steps[PHASE_NAMES[phase]] = self.step = step
        self.phase, self.t_phase = phase, 0.0
        if velocities is not None:
            self.velocity = velocities[phase]
        return self.velocity

    def end(self, outcome, step, phase, d, F, travel, max_steps):
        """The loop ended after ``step`` steps in ``phase`` (overlap ``d``, force ``F``, plate
        travel ``travel``) with ``outcome``; None: no outcome, the step cap or the clock ended it."""
        if outcome is None:
            outcome = MAX_STEPS if step >= max_steps else WALL_TIME
        self.outcome, self.step, self.phase, self.d, self.F, self.travel = outcome, step, phase, d, F, travel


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
    outcome, phase, t_ph, velocity, t_end, step, travel, d, F, next_row = \
        None, APPROACH, 0.0, s.velocity, 0.0, 0, 0.0, s.d, None, 0
    loop0, deadline = _wall_clock(ctx)
    while step < max_steps and (step & 1023 or not step or time.monotonic() < deadline):   # clock: every 1024
        v = velocity(t_ph, d)
        want = step == next_row
        d, F = advance(v, want)
        if want:
            append((st.row_time, step, phase) + st.row_state)
            next_row = step + stride if interval is None else next_row_step(step, dt, interval)
        step += 1
        t_ph += dt
        failure = check(d, F, st)
        if failure:
            s.guard_failure, outcome = failure, UNSTABLE
            break
        ss_on = st.ss_on
        lifted = lift_possible and ss_on and not st.bot_on
        observe(d, F, step, phase, ss_on, lifted)
        if lifted and -st.d_bot > margin:
            outcome = LIFTED_OFF
            break
        if phase == RETRACT:
            if ss_on:
                if not st.plates_on and not lifted:
                    outcome = PLATE_BROKE_FIRST
                    break
            elif -d > margin or (stop_at_break and tr.break_overlap is not None and d < tr.break_overlap):
                outcome = PULLED_OFF
                break
        elif phase == APPROACH:
            travel -= v * dt
            if tr.ever:
                if not use_force:
                    rate = 0.0 if s.q_prev is None else (d - s.q_prev) / dt
                    s.q_prev = d
                    s.rate = rate = 0.0 if rate < 0.0 else (-3.0 * v if rate > -3.0 * v else rate)
                if (F if use_force else d + s.rate * half_ramp) >= q_target:   # the predicted preload
                    phase, t_ph, velocity = BRAKE, 0.0, s.enter(BRAKE, step, velocities)
                    t_end = (start_brake(v) if use_force else
                             start_brake(v, q_target - d - s.rate * dt, s.rate)) - 0.5 * dt
            if phase == APPROACH and travel > travel_cap:
                if not tr.ever:
                    outcome = NEVER_CONTACTED
                    break
                s.notes.append("preload not reached within the approach travel cap %.4g m (step %d): braked there"
                               % (travel_cap, step))
                phase, t_ph, velocity = BRAKE, 0.0, s.enter(BRAKE, step, velocities)
                t_end = start_brake(v) - 0.5 * dt
        elif t_ph >= t_end:   # the brake (t_end: its time less half a step) or the hold (t_hold) is over
            phase = HOLD if phase == BRAKE else RETRACT
            t_ph, velocity, t_end = 0.0, s.enter(phase, step, velocities), t_hold
            if phase == RETRACT and not tr.ever:
                outcome = NEVER_CONTACTED
                break
    s.end(outcome, step, phase, d, F, travel, max_steps)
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
    observe, append = tr.observe, s.rows.append
    outcome, phase, v, step, next_row, left, travel, d, F = None, APPROACH, -V, 0, 0, 0, 0.0, s.d, None
    loop0, deadline = _wall_clock(ctx)
    while step < max_steps and (step & 1023 or not step or time.monotonic() < deadline):   # clock: every 1024
        want = step == next_row
        d, F = advance(v, want)
        if want:   # the row of the step just made
            append((st.row_time, step, phase) + st.row_state)
            next_row = step + stride if interval is None else next_row_step(step, dt, interval)
        step += 1
        failure = check(d, F, st)
        if failure:
            s.guard_failure, outcome = failure, UNSTABLE
            break
        observe(d, F, step, phase, st.ss_on, lift_possible and st.ss_on and not st.bot_on)
        if phase == APPROACH:
            travel += V * dt
            if two_R - (su.pos[2] - sl.pos[2]) >= 0.0:    # touched, judged from the spheres
                phase = RETRACT
                s.enter(RETRACT, step)
                left, s.touch = sched.plan_retract(), (step, plate.pos[2])
                v = retract(0.0, d)
            elif travel > cap:
                outcome = NEVER_CONTACTED
                break
        elif phase == RETRACT:
            left -= 1
            v = retract(0.0, d)
            if left <= 0:
                phase = FINAL_HOLD
                s.enter(FINAL_HOLD, step)
                left, v = sched.hold_steps, 0.0
        else:
            left -= 1
        if phase == FINAL_HOLD and left <= 0:
            outcome = outcomes.final_outcome(st, lift_possible)
            break
    s.end(outcome, step, phase, d, F, travel, max_steps)
    s.left = left
    final = outcomes.constant_fields(ctx, s.touch, plate.pos[2], dt)
    return RunResult(loop_time_s=time.monotonic() - loop0, outcome=s.outcome, steps=s.step,
                     reason=outcomes.constant_reason(s, ctx, st, final, max_steps, loop0),
                     phase_start_steps=s.phase_steps, notes=s.notes, rows=s.rows, constant=final,
                     **tr.fields(dt), **outcomes.stepper_totals(st))
