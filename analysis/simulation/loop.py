"""One pull-off run: ``run(params, out_dir) -> summary``; callable many times in one process.

SI units.  The run is a function of its resolved parameters (analysis.config.params.Params):
``context.resolve`` turns them into a run context (contacts, references, schedule, guard
limits; no YADE), the driver resets YADE (``O.reset()``), builds the scene (scene.py), drives it
with an ``O.step()`` loop from Python, and writes a CSV log and a JSON summary (summary.py,
atomically through analysis.records.io).

The loop, every step
--------------------
1. the stepper (steppers.py) reads the positions, computes the overlaps, calls the user laws
   (laws.py -> analysis.physics) and applies the forces (for ``dmt`` YADE's own C++ law computes
   them during the step), sets the top plate's velocity and calls ``O.step()``;
2. the loop runs the stability guard, tracks the peak tensile force of the sphere-sphere
   contact and its overlap (every step, not only logged ones), the largest overlap, the plate
   tensions and the contact states, advances the plate's phase (approach, brake, hold,
   retract: analysis.records.schema) and stops as soon as the outcome is known.
The loop body runs 1e3-1e5 times per run: it works on local variables and bound methods only
and calls nothing but the phase's velocity function and the stepper.

Plate motion (analysis.numerics.schedule).  ``simulation.speed_schedule: auto`` (default): the
plate speed is set by the contact's natural time tau = sqrt(m/k) at the preload (fast:
``fast_speed_ratio`` characteristic overlaps per tau) and, near the overlap of the peak, by
``simulation.tolerance`` (slow enough that a time step samples the force within the tolerance of
its extremum); the approach starts at speed just short of contact (``initial_gap_ratio``), brakes
smoothly onto the preload (exactly in 'kinematic'), ramps up outwards over
``ramp_natural_times`` tau.  ``fixed``: the former one slow speed, ``speed_ratio``
characteristic overlaps per Rayleigh step, from rest, with ``ramp_time_ratio`` ramps.  The run
stops as soon as its outcome is known (``simulation.stop: break``: the pull-off once the contact
is lost while the spheres separate).  ``constant`` (the paper's steps b, c; :func:`_loop_constant`,
docs/physics.md#constant-plate-speed): down at ``plate_speed_m_s`` to touching, up to
``plate_travel_m`` above the turning point, the final hold of ``final_hold_s``; no early stop
(``simulation.stop`` ignored), the outcome from the state at the end (``held``: the contact still
holds with every plate contact on), ``simulation.max_steps`` raised to the planned steps.

Log rows: every ``simulation.log_stride``-th step, or with ``simulation.output_interval_s`` the
first step at or after each multiple of that simulated time (:func:`next_row_step`, EDEM-like).

Dynamics and damping: the sphere-sphere contact is exactly the law (no damping in it), and the
peak is taken from that contact's own force, so no damping biases it.  A free sphere (pulloff:
the upper one; seed: both) gets a linear dashpot on its *plate* contact only,
``F = -c (v_sphere - v_plate)`` while that contact is on, c = 2 zeta sqrt(m k), zeta =
``plate_damping_ratio``, k the Hertz tangent stiffness of the plate contact at the
characteristic overlap: it kills the ringing excited by the snap-in so that the slow unloading
crosses the force minimum quasi-statically.  NewtonIntegrator's (Cundall) damping is 0: it
would bias the force balance of an accelerating sphere.

Validity (outcome ``outside-validity``, no force, no scene built): before anything else, a set-up
whose overlaps or JKR contact radius are a large fraction of the radius (context.resolve,
analysis.numerics.validity, docs/physics.md#validity) is refused with the criterion in its reason.

Stability guard (outcome ``unstable``, no force reported): before the run, a time step above
the linearised leapfrog limit at the preload stiffness (analysis.numerics.stability; off with
``simulation.linear_stability_guard``); during it, a non-finite value, an overlap above
``max_overlap_ratio`` R (raised to 10x the overlaps the run means to reach, at most R), a sphere
more than one radius away from its plate or from the other sphere (it left the gap), or a
kinetic energy above ``ke_blowup_ratio`` times the energy scale (reference force x
characteristic overlap + kinetic energy of the moving plate's speed).
"""
import math
import time

from analysis.numerics import validity
from analysis.records.schema import (APPROACH, BRAKE, FINAL_HOLD, HELD, HOLD, LIFTED_OFF, MAX_STEPS, NEVER_CONTACTED,
                                     OUTSIDE_VALIDITY, PHASE_NAMES, PLATE_BROKE_FIRST, PULLED_OFF, RETRACT, UNSTABLE,
                                     WALL_TIME)

from . import scene, steppers
from .context import resolve
from .runid import default_run_id
from .summary import RunResult, build_summary, summary_path, write_record


def run(p, out_dir, run_id=None, write=True, scene_hook=None):
    """Run the pull-off of resolved parameters ``p``; write the log and summary under ``out_dir``.

    Returns the summary dict (also written as ``<out_dir>/<run_id>.json`` beside
    ``<run_id>.csv`` unless ``write`` is false).  ``run_id`` defaults to
    :func:`runid.default_run_id`.  ``scene_hook(scene)``, if given, is called right after the
    scene is built (the benchmark adds engines with it).
    """
    import yade.config
    wall0 = time.monotonic()
    ctx = resolve(p)
    run_id = run_id or default_run_id(p)
    # outside the validity limits (context.resolve, docs/physics.md#validity): refused, no scene built
    result = _outside_validity(ctx) if ctx.validity else _simulate(ctx, scene_hook)
    result.wall_time_s = time.monotonic() - wall0
    result.yade_version = yade.config.version
    summary = build_summary(p, ctx, result, run_id)
    if write:
        write_record(out_dir, run_id, summary, result.rows)
    summary["summary_path"] = summary_path(out_dir, run_id)
    return summary


def _simulate(ctx, scene_hook):
    """Build the scene and run the loop (or the linearised guard's refusal); returns the RunResult."""
    import yade
    import yade.utils
    sc = build_scene(ctx, scene_hook)
    dt_rayleigh_yade = float(yade.utils.RayleighWaveTimeStep())
    st = steppers.make_stepper(ctx, sc)
    start_velocity = ctx.schedule.start_velocity
    if start_velocity and ctx.protocol != "kinematic":
        # auto schedule: the approach starts at speed, the free upper sphere moving with its plate
        yade.O.bodies[sc.upper].state.vel = (0.0, 0.0, start_velocity)
    reason = _linear_guard_reason(ctx)
    result = _not_run(ctx, st, reason) if reason else (_loop_constant if ctx.schedule.constant else _loop)(ctx, st)
    result.dt_rayleigh_yade_s = dt_rayleigh_yade
    result.scene = sc.describe()
    return result


def _outside_validity(ctx):
    """The result of a run outside the validity limits (ctx.validity): no scene, no step, no force;
    the reason names the first criterion crossed (analysis.numerics.validity)."""
    return RunResult(outcome=OUTSIDE_VALIDITY, reason=validity.reason(ctx.validity), steps=0,
                     peak_tension_N=-math.inf, peak_overlap_m=None, peak_step=None, peak_time_s=None,
                     peak_overlap_increment_m=None, max_overlap_m=-math.inf, top_plate_tension_N=None,
                     bottom_plate_tension_N=None, break_overlap_m=None, phase_start_steps={}, notes=[],
                     lift_off_step=None, hanging_peak_tension_N=-math.inf, final_tension_N=None, rows=[],
                     curve_max_deviation_N=0.0, validity=validity.summary_fields(ctx.validity))


def scene_spec(ctx):
    """The scene.SceneSpec of the run context."""
    p, b, m = ctx.params, ctx.bodies, ctx.motion
    return scene.SceneSpec(law=ctx.law, protocol=ctx.protocol, radius=b.radius_m, density=p["particle.density_kg_m3"],
                           E=p["particle.youngs_modulus_Pa"], nu=p["particle.poisson_ratio"],
                           plate_E=p["plate.youngs_modulus_Pa"], plate_nu=p["plate.poisson_ratio"],
                           gravity=b.gravity_m_s2, dt=ctx.time.dt_s, gap0=m.initial_gap_m, top_seat=m.top_seat_m,
                           bottom_seat=m.bottom_seat_m, socket_faces=b.socket_faces, socket_angle_deg=b.socket_angle_deg,
                           dmt_gamma=ctx.reference.sphere_parameter if ctx.law == "dmt" else None)


def build_scene(ctx, scene_hook=None):
    """O.reset() and build the scene of the run context (scene.py); returns the scene.Scene.
    ``scene_hook(scene)``, if given, is called right after the build."""
    b = ctx.bodies
    sc = scene.build(scene_spec(ctx))   # MATERIAL, GEOMETRY, ENGINES: see scene.py
    if scene_hook is not None:
        scene_hook(sc)
    if abs(sc.top_contact.nz - b.top_normal_z) > 1e-12 or abs(sc.bottom_contact.nz - b.bottom_normal_z) > 1e-12:
        raise RuntimeError("scene geometry disagrees with the driver's plate normals")
    return sc


def _linear_guard_reason(ctx):
    """Why the run is not made (time step above the linearised limit), or None."""
    g, t = ctx.guard, ctx.time
    if not (g.linear_guard_on and g.dt_crit_s is not None and t.dt_s > g.dt_crit_s):
        return None
    return ("time step %.4g s (%.3g dt_R) above the linearised stability limit %.4g s (%.3g dt_R) of the "
            "leapfrog at the preload stiffness: not run (simulation.linear_stability_guard)"
            % (t.dt_s, t.dt_s / t.dt_rayleigh_s, g.dt_crit_s, g.dt_crit_s / t.dt_rayleigh_s))


def _not_run(ctx, st, reason):
    """The result of a run the linearised guard rejected: no step made."""
    return RunResult(outcome=UNSTABLE, reason=reason, steps=0, peak_tension_N=-math.inf, peak_overlap_m=None,
                     peak_step=None, peak_time_s=None, peak_overlap_increment_m=None, max_overlap_m=-math.inf,
                     break_overlap_m=None, phase_start_steps={}, notes=[], lift_off_step=None,
                     hanging_peak_tension_N=-math.inf, rows=[], **_stepper_totals(st))


def _loop_constants(ctx, st):
    """The loop's constants, in the order ``_loop`` unpacks them."""
    p, m, g, sched = ctx.params, ctx.motion, ctx.guard, ctx.schedule
    use_force = m.target_force_N is not None
    return (st.advance, sched.start_brake, sched.velocities, p["simulation.log_stride"], p["simulation.max_steps"],
            ctx.time.dt_s, ctx.time.hold_time_s, m.gap_margin_m, g.overlap_limit_m, ctx.bodies.radius_m,
            g.kinetic_energy_limit_J, 0.5 * ctx.ramp_time_s, m.travel_cap_m, use_force,
            m.target_force_N if use_force else m.target_overlap_m,
            ctx.protocol == "seed" and not ctx.bodies.socket_adhesion, p["simulation.stop"] == "break",
            p["simulation.output_interval_s"])


def _initial_state(ctx):
    """The loop's variables at the start, in the order ``_loop`` unpacks them: the outcome if
    nothing else ends the run (max-steps: the loop ends without a break); the phase (approach,
    time in it 0, its velocity function, end time), step 0, plate travel 0, the approach's
    previous overlap and overlap rate; the peak (none yet: tension -inf, its overlap, step,
    increment, whether its next step is still to come); the largest overlap and the hanging peak
    (-inf); contact ever made / on at the step before (no); the break overlap, the last overlap
    in contact, the lift-off step (none); the overlap and the overlap of the step before (the
    initial gap); the log rows, the run's notes and the phase start steps (empty)."""
    d0 = -ctx.motion.initial_gap_m
    return (MAX_STEPS, APPROACH, 0.0, ctx.schedule.velocities[APPROACH], 0.0, 0, 0.0, None, 0.0,
            -math.inf, None, None, None, False, -math.inf, -math.inf, False, False, None, None, None, d0, d0,
            [], [], {})


def _loop(ctx, st):
    """The O.step() loop from the approach to the outcome (see the module doc); returns the RunResult."""
    (advance, start_brake, velocities, stride, max_steps, dt, t_hold, margin, lim, R, ke_limit, half_ramp, travel_cap,
     use_force, q_target, lift_possible, stop_at_break, interval) = _loop_constants(ctx, st)
    (outcome, phase, t_ph, velocity, t_end, step, travel, q_prev, rate, peak, peak_d, peak_step, peak_inc, peak_open,
     d_max, hang_peak, ever, was_on, break_overlap, d_last_on, lift_step, d, d_prev, rows, notes, phase_steps
     ) = _initial_state(ctx)
    append, next_row = rows.append, 0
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
        if not (-R < d < lim and -R < st.d_top < lim and -R < st.d_bot < lim and st.ke <= ke_limit) or F != F:
            outcome = UNSTABLE
            break
        if -F > peak:
            peak, peak_d, peak_step, peak_inc, peak_open = -F, d, step - 1, abs(d - d_prev), True
        elif peak_open:
            peak_open, peak_inc = False, max(peak_inc, abs(d - peak_d))
        d_prev = d
        if d > d_max:
            d_max = d
        ss_on = st.ss_on
        if ss_on:
            ever, d_last_on = True, d
        elif was_on and break_overlap is None and phase == RETRACT:
            break_overlap = d_last_on   # last overlap in contact before the break
        was_on = ss_on
        lifted = lift_possible and ss_on and not st.bot_on
        if lifted:
            if lift_step is None:
                lift_step = _lift_off(notes, step, phase)
            if -F > hang_peak:
                hang_peak = -F
            if -st.d_bot > margin:
                outcome = LIFTED_OFF
                break
        if phase == RETRACT:
            if ss_on:
                if not st.plates_on and not lifted:
                    outcome = PLATE_BROKE_FIRST
                    break
            elif -d > margin or (stop_at_break and break_overlap is not None and d < break_overlap):
                outcome = PULLED_OFF
                break
        elif phase == APPROACH:
            travel -= v * dt
            if ever:
                if not use_force:
                    rate = 0.0 if q_prev is None else (d - q_prev) / dt
                    q_prev = d
                    rate = 0.0 if rate < 0.0 else (-3.0 * v if rate > -3.0 * v else rate)
                if (F if use_force else d + rate * half_ramp) >= q_target:   # the predicted preload
                    phase, t_ph, velocity = _enter(BRAKE, step, phase_steps, velocities)
                    t_end = (start_brake(v) if use_force else start_brake(v, q_target - d - rate * dt, rate)) - 0.5 * dt
            if phase == APPROACH and travel > travel_cap:
                if not ever:
                    outcome = NEVER_CONTACTED
                    break
                phase, t_ph, velocity, t_end = _brake_at_travel_cap(step, v, travel_cap, dt, start_brake, notes,
                                                                    phase_steps, velocities)
        elif t_ph >= t_end:   # the brake (t_end: its time less half a step) or the hold (t_hold) is over
            phase, t_ph, velocity = _enter(HOLD if phase == BRAKE else RETRACT, step, phase_steps, velocities)
            t_end = t_hold
            if phase == RETRACT and not ever:
                outcome = NEVER_CONTACTED
                break
    outcome = WALL_TIME if outcome == MAX_STEPS and step < max_steps else outcome   # the while's clock ended it
    return RunResult(loop_time_s=time.monotonic() - loop0, outcome=outcome, steps=step, peak_tension_N=peak,
                     reason=_reason(outcome, ctx, st, d, F, phase, travel, break_overlap, loop0), peak_overlap_m=peak_d,
                     peak_step=peak_step, peak_time_s=None if peak_step is None else peak_step * dt,
                     peak_overlap_increment_m=peak_inc, max_overlap_m=d_max, break_overlap_m=break_overlap,
                     phase_start_steps=phase_steps, notes=notes, lift_off_step=lift_step,
                     hanging_peak_tension_N=hang_peak, rows=rows, **_stepper_totals(st))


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


def _loop_constant(ctx, st):
    """The constant schedule's loop (analysis.numerics.schedule): down at V to touching (the
    overlap from the spheres' positions after a step >= 0), up at V to the final height, the
    final hold; no early stop (``simulation.stop`` is ignored), the outcome from the state at the
    end (:func:`_final_outcome`).  The stability guard is that of :func:`_loop`, with the gaps
    allowed to open to the plate's travel.  Returns the RunResult."""
    sched, p, g, dt = ctx.schedule, ctx.params, ctx.guard, ctx.time.dt_s
    advance, retract, stride, interval = st.advance, sched.retract, p["simulation.log_stride"], \
        p["simulation.output_interval_s"]
    max_steps = max(p["simulation.max_steps"], sched.planned_steps)
    lim, ke_limit, cap, V = g.overlap_limit_m, g.kinetic_energy_limit_J, ctx.motion.travel_cap_m, sched.v_fast
    # a gap up to the plate's travel plus one radius is the motion, not a sphere that left the scene
    lo = -(ctx.bodies.radius_m + sched.final_travel)
    lift_possible = ctx.protocol == "seed" and not ctx.bodies.socket_adhesion
    su, sl, plate, two_R = st.su, st.sl, st.st, st.two_R
    rows, notes, phase_steps, track = [], [], {}, _Track(-ctx.motion.initial_gap_m)
    append, observe = rows.append, track.observe
    outcome, phase, v, step, next_row, left, travel, touch = None, APPROACH, -V, 0, 0, 0, 0.0, None
    loop0, deadline = _wall_clock(ctx)
    while step < max_steps and (step & 1023 or not step or time.monotonic() < deadline):   # clock: every 1024
        want = step == next_row
        d, F = advance(v, want)
        step += 1
        if want:   # the row of the step just made (index step - 1)
            append((st.row_time, step - 1, phase) + st.row_state)
            next_row = step - 1 + stride if interval is None else next_row_step(step - 1, dt, interval)
        if not (lo < d < lim and lo < st.d_top < lim and lo < st.d_bot < lim and st.ke <= ke_limit) or F != F:
            outcome = UNSTABLE
            break
        observe(d, F, step, phase, st.ss_on, lift_possible and st.ss_on and not st.bot_on, notes)
        if phase == APPROACH:
            travel += V * dt
            if two_R - (su.pos[2] - sl.pos[2]) >= 0.0:    # touched, judged from the spheres
                phase_steps[PHASE_NAMES[RETRACT]] = step
                phase, left, touch = RETRACT, sched.plan_retract(), (step, plate.pos[2])
                v = retract(0.0, d)
            elif travel > cap:
                outcome = NEVER_CONTACTED
                break
        elif phase == RETRACT:
            left -= 1
            v = retract(0.0, d)
            if left <= 0:
                phase_steps[PHASE_NAMES[FINAL_HOLD]] = step
                phase, left, v = FINAL_HOLD, sched.hold_steps, 0.0
        else:
            left -= 1
        if phase == FINAL_HOLD and left <= 0:
            outcome = _final_outcome(st, lift_possible)
            break
    outcome = outcome or (MAX_STEPS if step >= max_steps else WALL_TIME)   # no break: the step cap or the clock
    final = _constant_fields(ctx, touch, plate.pos[2], dt)
    return RunResult(loop_time_s=time.monotonic() - loop0, outcome=outcome, steps=step,
                     reason=_constant_reason(outcome, ctx, st, d, F, phase, travel, final, max_steps, loop0),
                     phase_start_steps=phase_steps, notes=notes, rows=rows, constant=final,
                     **track.fields(dt), **_stepper_totals(st))


class _Track:
    """What the constant loop tracks every step: the peak tension (its overlap, step, the overlap
    increments around it), the largest overlap, the contact's history (made, last overlap on,
    the overlap before a break), the lower sphere's lift-off and hanging peak."""

    def __init__(self, d0):
        self.peak, self.peak_d, self.peak_step, self.peak_inc, self.peak_open = -math.inf, None, None, None, False
        self.d_prev, self.d_max, self.hang_peak = d0, -math.inf, -math.inf
        self.was_on, self.d_last_on, self.break_overlap, self.lift_step = False, None, None, None

    def observe(self, d, F, step, phase, ss_on, lifted, notes):
        """One step made (``step``: steps made so far): overlap d, force F, contact states."""
        tension = -F
        if tension > self.peak:
            self.peak, self.peak_d, self.peak_step = tension, d, step - 1
            self.peak_inc, self.peak_open = abs(d - self.d_prev), True
        elif self.peak_open:
            self.peak_open, self.peak_inc = False, max(self.peak_inc, abs(d - self.peak_d))
        self.d_prev, self.d_max = d, max(self.d_max, d)
        if ss_on:
            self.d_last_on = d
        elif self.was_on and phase != APPROACH:
            self.break_overlap = self.d_last_on    # the last overlap in contact before the (last) break
        self.was_on = ss_on
        if lifted:
            if self.lift_step is None:
                self.lift_step = _lift_off(notes, step, phase)
            self.hang_peak = max(self.hang_peak, tension)

    def fields(self, dt):
        """The RunResult fields of what was tracked."""
        return {"peak_tension_N": self.peak, "peak_overlap_m": self.peak_d, "peak_step": self.peak_step,
                "peak_time_s": None if self.peak_step is None else self.peak_step * dt,
                "peak_overlap_increment_m": self.peak_inc, "max_overlap_m": self.d_max,
                "break_overlap_m": self.break_overlap, "lift_off_step": self.lift_step,
                "hanging_peak_tension_N": self.hang_peak}


def _final_outcome(st, lift_possible):
    """The constant schedule's outcome from the state at the end of the final hold."""
    if not st.ss_on:
        return PULLED_OFF
    if lift_possible and not st.bot_on:
        return LIFTED_OFF      # the lower sphere hangs from the upper one
    if not st.plates_on:
        return PLATE_BROKE_FIRST
    return HELD


def _constant_fields(ctx, touch, plate_z, dt):
    """The constant schedule's summary fields: touching step and plate position, final height."""
    sched = ctx.schedule
    step, z = touch if touch is not None else (None, None)
    return {"touch_step": step, "touch_time_s": None if step is None else step * dt, "touch_plate_z_m": z,
            "final_plate_z_target_m": None if z is None else z + sched.final_travel, "final_plate_z_m": plate_z}


def _constant_reason(outcome, ctx, st, d, F, phase, travel, final, max_steps, loop0=None):
    """The one sentence of the summary saying why the constant schedule's run ended with ``outcome``."""
    at = "at the final height (plate %.4g m above its touching position, held %.4g s)" % (
        ctx.schedule.final_travel, ctx.schedule.final_hold)
    if outcome == PULLED_OFF:
        return "sphere-sphere contact broken %s, gap %.4g m" % (at, -d)
    if outcome == LIFTED_OFF:
        return "the lower sphere hangs from the upper one %s, socket gap %.4g m" % (at, -st.d_bot)
    if outcome == PLATE_BROKE_FIRST:
        return "the sphere-sphere contact holds %s but a plate contact carrying a sphere is off" % at
    if outcome == HELD:
        return "the sphere-sphere contact still holds %s with every plate contact on" % at
    if outcome == MAX_STEPS:
        return "%d steps (simulation.max_steps raised to the planned steps) reached in phase %s" % (
            max_steps, PHASE_NAMES[phase])
    lo, lim = -(ctx.bodies.radius_m + ctx.schedule.final_travel), ctx.guard.overlap_limit_m
    if outcome == UNSTABLE and not (lo < d < lim and lo < st.d_top < lim and lo < st.d_bot < lim):
        return ("overlap out of range or not finite: sphere-sphere %r, top %r, bottom %r m (limit %.3g m; a gap "
                "up to %.3g m, one radius plus the plate travel: the sphere left the scene's gap)"
                % (d, st.d_top, st.d_bot, lim, -lo))
    return _reason(outcome, ctx, st, d, F, phase, travel, None, loop0)


def _stepper_totals(st):
    """The RunResult fields the stepper tracked itself."""
    return {"top_plate_tension_N": st.top_tension_max, "bottom_plate_tension_N": st.bottom_tension_max,
            "final_tension_N": -st.F, "curve_max_deviation_N": st.curve_max_dev,
            "total_tension_N": st.total_tension_max}


def _enter(phase, step, phase_steps, velocities):
    """Start ``phase`` at ``step``: (phase, time in phase, its velocity function)."""
    phase_steps[PHASE_NAMES[phase]] = step
    return phase, 0.0, velocities[phase]


def _brake_at_travel_cap(step, v, travel_cap, dt, start_brake, notes, phase_steps, velocities):
    """The approach reached its travel cap in contact: brake there (phase, time, velocity function, end time)."""
    notes.append("preload not reached within the approach travel cap %.4g m (step %d): braked there"
                 % (travel_cap, step))
    phase, t_ph, velocity = _enter(BRAKE, step, phase_steps, velocities)
    return phase, t_ph, velocity, start_brake(v) - 0.5 * dt


def _lift_off(notes, step, phase):
    """Note the lift-off of the lower sphere at ``step``; returns the step."""
    notes.append("lower sphere lifted off its socket at step %d (phase %s)" % (step, PHASE_NAMES[phase]))
    return step


def _reason(outcome, ctx, st, d, F, phase, travel, break_overlap, loop0=None):
    """The one sentence of the summary saying why the loop ended with ``outcome`` (``loop0``: the
    loop's start on the monotonic clock, for wall-time)."""
    if outcome == WALL_TIME:
        return ("wall-clock limit simulation.max_wall_time_s = %.4g s reached after %.4g s of the loop, in phase "
                "%s: no force reported" % (ctx.params["simulation.max_wall_time_s"], time.monotonic() - loop0,
                                           PHASE_NAMES[phase]))
    R, lim, margin = ctx.bodies.radius_m, ctx.guard.overlap_limit_m, ctx.motion.gap_margin_m
    if outcome == UNSTABLE:
        if not (-R < d < lim and -R < st.d_top < lim and -R < st.d_bot < lim):
            return ("overlap out of range or not finite: sphere-sphere %r, top %r, bottom %r m (limit %.3g m, "
                    "one radius %.3g m)" % (d, st.d_top, st.d_bot, lim, R))
        return ("kinetic energy %.4g J above the limit %.4g J, or force not finite (%r)"
                % (st.ke, ctx.guard.kinetic_energy_limit_J, F))
    if outcome == LIFTED_OFF:
        return ("the lower sphere left its non-adhesive socket (gap %.4g m) while the sphere-sphere contact held"
                % -st.d_bot)
    if outcome == PLATE_BROKE_FIRST:
        return "a plate contact carrying a sphere broke while the sphere-sphere contact held"
    if outcome == PULLED_OFF:
        if -d > margin:
            return "contact broken and gap %.4g m above the margin %.4g m" % (-d, margin)
        return ("contact lost at overlap %.4g m, the spheres separating (no law re-forms a contact below "
                "overlap 0)" % break_overlap)
    if outcome == NEVER_CONTACTED:
        if phase == APPROACH:
            return "no sphere-sphere contact after a plate travel of %.4g m" % travel
        return "no sphere-sphere contact during the approach"
    return "simulation.max_steps = %d reached in phase %s" % (ctx.params["simulation.max_steps"], PHASE_NAMES[phase])
