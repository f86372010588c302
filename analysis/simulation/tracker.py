"""What the run loop watches every step, the same for every schedule: the peak and the break of
the sphere-sphere contact (:class:`Tracker`) and the stability guard (:class:`Guard`).

SI units; forces positive repulsive, the peak and the plate tensions as positive magnitudes.
Both loops of analysis.simulation.loop (the ramped schedules and the constant one) call
``Tracker.observe`` and ``Guard.check`` once per step, so that they cannot disagree on what a
peak, a break or an unstable step is.  No YADE here.

One definition of a break: a step at or after the start of the retraction (phase >= RETRACT:
the retraction and the constant schedule's final hold) whose sphere-sphere contact is off while
it was on at the step before.  Its overlap (``break_overlap``) is the last overlap in contact
before it; after several breaks (the contact re-formed in between) the last one is kept, the
break that ended the contact.  The early stop of the ramped schedules (``simulation.stop:
break``) ends the run at the step of the first break (the overlap falls below the last one in
contact as the contact is lost), so there the first break is the last.
"""
import math

from analysis.records.schema import PHASE_NAMES, RETRACT

#: Guard.check's verdicts: None (stable), or which test failed.
OVERLAP_OUT_OF_RANGE = "overlap"
ENERGY_OR_FORCE = "energy"


class Tracker:
    """The peak tension (its overlap, step, the overlap increments around it), the largest
    overlap, the contact's history (made, last overlap on, the break), the lower sphere's lift-off
    and its hanging peak.  ``d0``: the overlap before the first step (minus the initial gap);
    ``notes``: the run's notes (the lift-off is noted there)."""

    __slots__ = ("peak", "peak_d", "peak_step", "peak_inc", "peak_open", "d_prev", "d_max", "hang_peak",
                 "ever", "was_on", "d_last_on", "break_overlap", "lift_step", "notes")

    def __init__(self, d0, notes):
        self.peak, self.peak_d, self.peak_step, self.peak_inc, self.peak_open = -math.inf, None, None, None, False
        self.d_prev, self.d_max, self.hang_peak = d0, -math.inf, -math.inf
        self.ever, self.was_on, self.d_last_on, self.break_overlap, self.lift_step = False, False, None, None, None
        self.notes = notes

    def observe(self, d, F, step, phase, ss_on, lifted):
        """One step made (``step``: the steps made so far, this one included): its overlap ``d``
        [m] and force ``F`` [N], its phase, whether the sphere-sphere contact is on and whether the
        lower sphere hangs from the upper one (``lifted``)."""
        tension = -F
        if tension > self.peak:
            self.peak, self.peak_d, self.peak_step = tension, d, step - 1
            self.peak_inc, self.peak_open = abs(d - self.d_prev), True
        elif self.peak_open:
            self.peak_open, self.peak_inc = False, max(self.peak_inc, abs(d - self.peak_d))
        self.d_prev = d
        if d > self.d_max:
            self.d_max = d
        if ss_on:
            self.ever, self.d_last_on = True, d
        elif self.was_on and phase >= RETRACT:
            self.break_overlap = self.d_last_on    # a break (module doc): the last overlap in contact
        self.was_on = ss_on
        if lifted:
            if self.lift_step is None:
                self.lift_step = step
                self.notes.append("lower sphere lifted off its socket at step %d (phase %s)"
                                  % (step, PHASE_NAMES[phase]))
            if tension > self.hang_peak:
                self.hang_peak = tension

    def fields(self, dt):
        """The RunResult fields of what was tracked (``dt``: the time step [s])."""
        return {"peak_tension_N": self.peak, "peak_overlap_m": self.peak_d, "peak_step": self.peak_step,
                "peak_time_s": None if self.peak_step is None else self.peak_step * dt,
                "peak_overlap_increment_m": self.peak_inc, "max_overlap_m": self.d_max,
                "break_overlap_m": self.break_overlap, "lift_off_step": self.lift_step,
                "hanging_peak_tension_N": self.hang_peak}


class Guard:
    """The run-time stability guard: every overlap (sphere-sphere, top, bottom) inside
    (``gap_limit_m``, ``overlap_limit_m``), the kinetic energy at most ``kinetic_energy_limit_J``,
    the force finite.  ``gap_limit_m`` (< 0): minus one radius (a sphere farther than that from
    its plate or the other sphere left the gap), minus the plate travel too in the constant
    schedule (whose gaps open by that travel)."""

    __slots__ = ("lo", "lim", "ke_limit")

    def __init__(self, gap_limit_m, overlap_limit_m, kinetic_energy_limit_J):
        self.lo, self.lim, self.ke_limit = gap_limit_m, overlap_limit_m, kinetic_energy_limit_J

    def check(self, d, F, st):
        """None if the step is stable, else which test failed (OVERLAP_OUT_OF_RANGE: an overlap
        out of range or not finite, checked first; ENERGY_OR_FORCE).  ``d``, ``F``: the
        sphere-sphere overlap and force; ``st``: the stepper (``d_top``, ``d_bot``, ``ke``)."""
        lo, lim = self.lo, self.lim
        if not (lo < d < lim and lo < st.d_top < lim and lo < st.d_bot < lim):
            return OVERLAP_OUT_OF_RANGE
        if not st.ke <= self.ke_limit or F != F:
            return ENERGY_OR_FORCE
        return None
