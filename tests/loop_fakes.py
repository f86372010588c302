"""Fake steppers for the run loop (analysis.simulation.loop): no YADE, a closed-form force.

The stepper contract is in analysis/simulation/loop.py's module doc.  :class:`RigidStepper` is the
kinematic protocol in closed form: the upper sphere moves rigidly with the top plate (the overlap
falls by v dt per step), the sphere-sphere force is the run context's own contact object
(analysis.physics.jkr.JKRContact for jkr: eqs 4-5 with break-off).  ``script(stepper, step)``,
if given, is called after each step and may change any attribute (a plate contact that breaks, a
blow-up, a lower sphere that lifts off)."""
import math


class _Body:
    """A body state with ``pos`` (x, y, z) [m], as YADE's State offers it."""

    def __init__(self, z):
        self.pos = [0.0, 0.0, z]


class RigidStepper:
    """Upper sphere rigidly carried by the top plate; lower sphere and bottom plate fixed."""

    def __init__(self, ctx, script=None, contact=None):
        R = ctx.bodies.radius_m
        self.two_R = 2.0 * R
        self.dt = ctx.time.dt_s
        self.contact = ctx.contacts.sphere if contact is None else contact
        self.force = self.contact.force
        self.sl = _Body(0.0)
        self.su = _Body(self.two_R + ctx.motion.initial_gap_m)   # overlap 2R - (zu - zl) = -gap
        self.st = _Body(self.su.pos[2] + R)
        self.script = script
        self.steps = 0
        self.time = 0.0
        self.d = self.F = 0.0
        self.ss_on, self.plates_on, self.top_on, self.bot_on = False, True, True, True
        self.d_top = self.d_bot = 0.0
        self.ke = 0.0
        self.row_time, self.row_state = None, None
        self.top_tension_max = self.bottom_tension_max = 0.0
        self.curve_max_dev, self.total_tension_max = None, None

    def advance(self, v, want_row):
        su = self.su
        d = self.two_R - (su.pos[2] - self.sl.pos[2])
        F = self.force(d)
        self.d, self.F, self.ss_on = d, F, self.contact.in_contact
        if want_row:
            self.row_time = self.time
            self.row_state = (self.st.pos[2], v, su.pos[2], 0.0, v, 0.0, d)
        su.pos[2] += v * self.dt    # the step: the sphere moves with its plate
        self.st.pos[2] += v * self.dt
        self.time += self.dt
        self.steps += 1
        if self.script is not None:
            self.script(self, self.steps)
        return d, F


class StuckContact:
    """A contact that is always on at a constant force [N] (it never lets go)."""

    in_contact = True
    contact_radius = math.nan

    def __init__(self, force_N):
        self.force_N = force_N

    def force(self, delta_m):
        return self.force_N


class LoggingStepper(RigidStepper):
    """RigidStepper whose log rows carry every log column (analysis.records.schema.LOG_COLUMNS), so
    that the summary's read-out and settle check can read them: the total force is the contact's,
    the upper sphere's velocity the plate's plus ``extra_velocity`` [m/s] (a script may set it:
    a pair that still moves), the lower sphere's ``lower_velocity`` [m/s]."""

    extra_velocity = 0.0
    lower_velocity = 0.0

    def advance(self, v, want_row):
        d, F = RigidStepper.advance(self, v, want_row)
        if want_row:
            plate_z, su_z = self.row_state[0], self.row_state[2]
            self.row_state = (plate_z, v, su_z, self.sl.pos[2], v + self.extra_velocity, self.lower_velocity, d,
                              0.0, 0.0, F, F, F, 0.0, 0.0, int(self.ss_on), math.nan, 1, 1)
        return d, F
