"""One step of the pull-off run, per protocol and law: read the state, apply the forces, O.step().

SI units; forces positive when repulsive.  ``make_stepper(ctx, scene)`` picks the class:

- user laws (jkr, linear, hertz; analysis/simulation/laws.py): the stepper computes the overlaps from the positions
  (flat plate: R - |z_sphere - z_plate|; socket face: R - b - n_z (z_sphere - z_plate), see
  scene.py), calls the contact objects and applies the forces as permanent forces
  (``O.forces.setPermF``: ForceResetter clears the others at the start of a step); one class
  per protocol (:class:`UserKinematic`, :class:`UserPulloff`, :class:`UserSeed`);
- dmt (:class:`YadeDMT`): YADE's own C++ law computes the forces during the step; the stepper
  applies only the plate dashpot and reads ``penetrationDepth`` and ``normalForce`` of the
  interactions after the step.

A free sphere's plate contact carries a linear dashpot, ``F = -c (v_sphere - v_plate)`` while it
is on (c: RunContext.contacts.damping_N_s_m).  With ``simulation.restitution`` the ``*Damped``
classes (DAMPED_STEPPERS) instead add EDEM's Hertz-Mindlin normal damping
(analysis.physics.damping.NormalDamping, in RunContext.contacts) to every contact of a free sphere
and to the sphere-sphere contact, F_d = c0 delta^(1/4) d(delta)/dt, the overlap rate taken from the
velocities at the start of the step; ``F`` is then the total (elastic + adhesive + damping, the
log's normal_force_N) and ``advance`` returns the elastic-adhesive force (the driver's peak); the
stepper tracks the total's peak in ``total_tension_max``.

After ``advance(v_plate, want_row)`` (which returns the sphere-sphere overlap and normal force):
``d`` (sphere-sphere overlap), ``F`` (its normal force), ``ss_on``, ``plates_on`` (the plate
contacts that carry the spheres are on), ``top_on``, ``bot_on``, ``ke`` (kinetic energy of the
free spheres), ``d_top``, ``d_bot``, ``F_top``, ``F_bot``; if a row was asked for, ``row_time``
(the simulated time at the start of the step) and ``row_state``, the values of the log columns
after time_s, step and phase (STATE_COLUMNS), at the start of the step.  The per-step code reads
cached attributes and bound methods only: it runs up to 1e5 times per run.
"""
import math

from analysis.records.schema import LOG_COLUMNS, LOG_INDEX

from . import scene as scene_mod

#: The log columns a stepper fills (``row_state``); the driver prepends time_s, step and phase.
STATE_COLUMNS = LOG_COLUMNS[LOG_INDEX["plate_z_m"]:]


class Stepper:
    """State shared by the steppers (see the module doc); subclasses define ``advance``."""

    def __init__(self, ctx, sc):
        from yade import O
        self.O = O
        self.su = O.bodies[sc.upper].state
        self.sl = O.bodies[sc.lower].state
        self.st = O.bodies[sc.top_ref].state
        self.sb = O.bodies[sc.bottom_ref].state
        self.forces = O.forces
        self.te = sc.translation
        R = ctx.bodies.radius_m
        self.two_R = 2.0 * R
        self.R = R
        tc, bc = sc.top_contact, sc.bottom_contact
        self.t_Rb, self.t_nz, self.t_nf = R - tc.b, tc.nz, tc.faces
        self.b_Rb, self.b_nz, self.b_nf = R - bc.b, bc.nz, bc.faces
        self.z_bot = self.sb.pos[2]
        self.c = ctx.contacts.damping_N_s_m
        self.m = ctx.bodies.mass_kg
        self.id_u, self.id_l = sc.upper, sc.lower
        self.d = self.F = 0.0
        #: largest tensile total (elastic + adhesive + damping) sphere-sphere force [N]; None: no
        #: damping, the total is the law's force (the driver's peak)
        self.total_tension_max = None
        self.d_top = self.d_bot = 0.0
        self.F_top = self.F_bot = 0.0
        self.ss_on = False
        self.plates_on = True
        self.top_on = self.bot_on = True
        self.ke = 0.0
        #: largest tension of the top / bottom plate contact so far [N] (tracked by the stepper,
        #: where the force is a local variable; 0 for a plate contact that carries no free sphere)
        self.top_tension_max = self.bottom_tension_max = 0.0
        self.row_time = None
        self.row_state = None
        self.ss = None   # the user-law sphere-sphere contact object (None: YADE's law)
        self.curve = ctx.contacts.sphere_curve_force
        #: largest |F - analytic curve| over every step [N] (dmt only; user laws are the curve)
        self.curve_max_dev = None

    def _log(self, t, zt, v, zu, zl, vu, vl, Fe):
        """Set the log row: ``row_time`` = t, ``row_state`` = the STATE_COLUMNS values (``self.F`` the
        total sphere-sphere force, ``Fe`` its elastic-adhesive part)."""
        d = self.d
        cf = self.curve(d) if self.ss_on else 0.0
        a = self.ss.contact_radius if self.ss is not None else math.nan
        self.row_time = t
        self.row_state = (zt, v, zu, zl, vu, vl, d, self.d_top, self.d_bot, self.F, Fe, cf, self.F_top, self.F_bot,
                          1 if self.ss_on else 0, a, 1 if self.top_on else 0, 1 if self.bot_on else 0)


class UserKinematic(Stepper):
    """Upper sphere moved rigidly with the top plate; no dynamics (the exactness reference)."""

    def __init__(self, ctx, sc):
        Stepper.__init__(self, ctx, sc)
        self.ss = ctx.contacts.sphere
        self.f = self.ss.force
        self.zl = self.sl.pos[2]
        self.top_on = self.bot_on = True  # rigid links, not contacts

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su = self.su
        zu = su.pos[2]
        d = self.two_R - (zu - self.zl)
        F = self.f(d)
        self.d, self.F = d, F
        self.ss_on = self.ss.in_contact
        if want_row:
            self.d_top, self.d_bot = self.t_Rb - self.t_nz * (zu - self.st.pos[2]), 0.0
            self._log(self.O.time, self.st.pos[2], v, zu, self.zl, su.vel[2], 0.0, F)
        self.O.step()
        return d, F


class UserPulloff(Stepper):
    """Lower sphere held; upper sphere free, carried by its adhesive top-plate contact."""

    def __init__(self, ctx, sc):
        Stepper.__init__(self, ctx, sc)
        self.ss, self.top = ctx.contacts.sphere, ctx.contacts.top
        self.f, self.ft = self.ss.force, self.top.force
        self.zl = self.sl.pos[2]
        self.bot_on = True  # the lower sphere is held, not in contact

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su = self.su
        zu = su.pos[2]
        zt = self.st.pos[2]
        vu = su.vel[2]
        d = self.two_R - (zu - self.zl)
        F = self.f(d)
        dt_ = self.t_Rb - self.t_nz * (zu - zt)
        Ft = self.ft(dt_)
        fz = F + self.t_nf * self.t_nz * Ft
        top_on = self.top.in_contact
        if top_on:
            fz -= self.c * (vu - v)
        self.forces.setPermF(self.id_u, (0.0, 0.0, fz))
        F_top = self.t_nf * Ft
        self.d, self.F, self.d_top, self.F_top = d, F, dt_, F_top
        if -F_top > self.top_tension_max:
            self.top_tension_max = -F_top
        self.ss_on = self.ss.in_contact
        self.top_on = self.plates_on = top_on
        self.ke = 0.5 * self.m * vu * vu
        if want_row:
            self._log(self.O.time, zt, v, zu, self.zl, vu, 0.0, F)
        self.O.step()
        return d, F


class _OtherPlates:
    """Mixin of the seed steppers: each sphere's contact with the other sphere's plate (the lower
    sphere under the top plate, the upper sphere over the bottom one; docs/physics.md#other-plate-contacts).

    The overlap is R - dist from analysis.simulation.plate_geometry (the exact geometry of the
    plate seen from the axis), the force ``faces * F(overlap) * nz`` along the line from the
    plate's nearest point to the centre, with the plate law of the configuration
    (RunContext.contacts.lower_top / upper_bottom) and the damping of a plate contact (dashpot
    or EDEM's).  It is computed only while the sphere is within the law's reach of the plate
    (RunContext.bodies.lower_reaches_top_above_m, upper_reaches_bottom_below_m) or still in
    contact with it: elsewhere it is exactly zero and no float operation of the step changes."""

    def _init_other_plates(self, ctx):
        b, c = ctx.bodies, ctx.contacts
        self.x_dist, self.x_faces = b.plate_geometry.distance, b.plate_faces
        self.x_lt, self.x_ub = c.lower_top, c.upper_bottom
        self.x_lt_f, self.x_ub_f = c.lower_top.force, c.upper_bottom.force
        lim = b.lower_reaches_top_above_m
        self.x_lt_lim = math.inf if lim is None else lim
        lim = b.upper_reaches_bottom_below_m
        self.x_ub_lim = -math.inf if lim is None else lim
        #: largest overlap of a sphere with the other plate over the steps it was computed [m]
        #: (-inf: never within reach) and the steps it was in contact
        self.other_plate_overlap_max = -math.inf
        self.other_plate_contact_steps = 0

    @property
    def lower_against_top_plate(self):
        """Whether the lower sphere's contact with the top plate is on (after the last step)."""
        return self.x_lt.in_contact

    def _other(self, force, damping, dz, v_rel):
        """Vertical force [N] of the other plate on a sphere ``dz`` above it moving at ``v_rel``
        relative to it (``damping``: EDEM's normal damping object, None: the plate dashpot)."""
        dist, nz = self.x_dist(dz)
        d = self.R - dist
        F = force(d)
        if damping is not None:
            F += damping(d, -nz * v_rel)      # overlap rate -d(dist)/dt = -nz v_rel
        if d > self.other_plate_overlap_max:
            self.other_plate_overlap_max = d
        fz = self.x_faces * F * nz
        if d > 0.0:
            self.other_plate_contact_steps += 1
            if damping is None:
                fz -= self.c * v_rel
        return fz


class UserSeed(_OtherPlates, Stepper):
    """Both spheres free, each seated in the socket of its plate, gravity on; each also against
    the other plate (:class:`_OtherPlates`).  The own-plate geometry is :meth:`own_plates` (the
    pyramid socket's faces here; hole_steppers.py overrides it for the hole rims)."""

    def __init__(self, ctx, sc):
        Stepper.__init__(self, ctx, sc)
        c = ctx.contacts
        self.ss, self.top, self.bot = c.sphere, c.top, c.bottom
        self.f, self.ft, self.fb = c.sphere.force, c.top.force, c.bottom.force
        self._init_other_plates(ctx)

    def own_plates(self, zu, zl, zt):
        """Each sphere against its own plate: (top overlap [m], the vertical component of its
        contact normal, its number of faces, the same three of the bottom plate)."""
        return (self.t_Rb - self.t_nz * (zu - zt), self.t_nz, self.t_nf,
                self.b_Rb - self.b_nz * (zl - self.z_bot), self.b_nz, self.b_nf)

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su, sl = self.su, self.sl
        zu, zl = su.pos[2], sl.pos[2]
        zt = self.st.pos[2]
        vu, vl = su.vel[2], sl.vel[2]
        d = self.two_R - (zu - zl)
        F = self.f(d)
        dt_, t_nz, t_nf, db_, b_nz, b_nf = self.own_plates(zu, zl, zt)
        Ft = self.ft(dt_)
        Fb = self.fb(db_)
        fu = F + t_nf * t_nz * Ft
        fl = -F + b_nf * b_nz * Fb
        top_on, bot_on = self.top.in_contact, self.bot.in_contact
        if top_on:
            fu -= self.c * (vu - v)
        if bot_on:
            fl -= self.c * vl
        if zl - zt > self.x_lt_lim or self.x_lt.in_contact:
            fl += self._other(self.x_lt_f, None, zl - zt, vl - v)
        if zu - self.z_bot < self.x_ub_lim or self.x_ub.in_contact:
            fu += self._other(self.x_ub_f, None, zu - self.z_bot, vu)
        setF = self.forces.setPermF
        setF(self.id_u, (0.0, 0.0, fu))
        setF(self.id_l, (0.0, 0.0, fl))
        F_top, F_bot = t_nf * Ft, b_nf * Fb
        self.d, self.F = d, F
        self.d_top, self.d_bot, self.F_top, self.F_bot = dt_, db_, F_top, F_bot
        if -F_top > self.top_tension_max:
            self.top_tension_max = -F_top
        if -F_bot > self.bottom_tension_max:
            self.bottom_tension_max = -F_bot
        self.ss_on = self.ss.in_contact
        self.top_on, self.bot_on = top_on, bot_on
        self.plates_on = top_on and bot_on
        self.ke = 0.5 * self.m * (vu * vu + vl * vl)
        if want_row:
            self._log(self.O.time, zt, v, zu, zl, vu, vl, F)
        self.O.step()
        return d, F


class _DampedTotals:
    """Mixin of the damped steppers: the total forces and their peaks."""

    def _track(self, F, F_top, F_bot):
        """Set ``F``, ``F_top``, ``F_bot`` (totals, N) and update their largest tensions."""
        self.F, self.F_top, self.F_bot = F, F_top, F_bot
        if -F > self.total_tension_max:
            self.total_tension_max = -F
        if -F_top > self.top_tension_max:
            self.top_tension_max = -F_top
        if -F_bot > self.bottom_tension_max:
            self.bottom_tension_max = -F_bot


class UserKinematicDamped(_DampedTotals, UserKinematic):
    """UserKinematic with EDEM's normal damping on the sphere-sphere contact (simulation.restitution)."""

    def __init__(self, ctx, sc):
        UserKinematic.__init__(self, ctx, sc)
        self.fd = ctx.contacts.sphere_damping.force
        self.total_tension_max = -math.inf

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su = self.su
        zu, vu = su.pos[2], su.vel[2]
        d = self.two_R - (zu - self.zl)
        Fe = self.f(d)
        # overlap rate d(2R - zu + zl)/dt = -vu: the lower sphere does not move
        F = Fe + self.fd(d, -vu)
        self.d, self.ss_on = d, self.ss.in_contact
        self._track(F, 0.0, 0.0)
        if want_row:
            self.d_top, self.d_bot = self.t_Rb - self.t_nz * (zu - self.st.pos[2]), 0.0
            self._log(self.O.time, self.st.pos[2], v, zu, self.zl, vu, 0.0, Fe)
        self.O.step()
        return d, Fe


class UserPulloffDamped(_DampedTotals, UserPulloff):
    """UserPulloff with EDEM's normal damping on the sphere-sphere and top plate contacts instead of
    the plate dashpot (simulation.restitution).  Overlap rates from the velocities at the start of
    the step (leapfrog: mid-step velocities of the step before)."""

    def __init__(self, ctx, sc):
        UserPulloff.__init__(self, ctx, sc)
        c = ctx.contacts
        self.fd, self.fdt = c.sphere_damping.force, c.top_damping.force
        self.total_tension_max = -math.inf

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su = self.su
        zu, vu = su.pos[2], su.vel[2]
        zt = self.st.pos[2]
        d = self.two_R - (zu - self.zl)
        Fe = self.f(d)
        F = Fe + self.fd(d, -vu)   # the lower sphere is held
        dt_ = self.t_Rb - self.t_nz * (zu - zt)
        # per face: elastic-adhesive + damping at the face's overlap rate -n_z (vu - v)
        F_top = self.t_nf * (self.ft(dt_) + self.fdt(dt_, self.t_nz * (v - vu)))
        self.forces.setPermF(self.id_u, (0.0, 0.0, F + self.t_nz * F_top))
        self.d, self.d_top = d, dt_
        self._track(F, F_top, 0.0)
        self.ss_on, self.top_on = self.ss.in_contact, self.top.in_contact
        self.plates_on, self.ke = self.top_on, 0.5 * self.m * vu * vu
        if want_row:
            self._log(self.O.time, zt, v, zu, self.zl, vu, 0.0, Fe)
        self.O.step()
        return d, Fe


class UserSeedDamped(_DampedTotals, UserSeed):
    """UserSeed with EDEM's normal damping on the sphere-sphere and both plate contacts instead of
    the plate dashpots (simulation.restitution)."""

    def __init__(self, ctx, sc):
        UserSeed.__init__(self, ctx, sc)
        c = ctx.contacts
        self.fd, self.fdt, self.fdb = c.sphere_damping.force, c.top_damping.force, c.bottom_damping.force
        self.total_tension_max = -math.inf

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su, sl = self.su, self.sl
        zu, zl, vu, vl = su.pos[2], sl.pos[2], su.vel[2], sl.vel[2]
        zt = self.st.pos[2]
        d = self.two_R - (zu - zl)
        Fe = self.f(d)
        F = Fe + self.fd(d, vl - vu)
        dt_, t_nz, t_nf, db_, b_nz, b_nf = self.own_plates(zu, zl, zt)
        F_top = t_nf * (self.ft(dt_) + self.fdt(dt_, t_nz * (v - vu)))
        F_bot = b_nf * (self.fb(db_) + self.fdb(db_, -b_nz * vl))   # the bottom plate is fixed
        fu, fl = F + t_nz * F_top, -F + b_nz * F_bot
        if zl - zt > self.x_lt_lim or self.x_lt.in_contact:
            fl += self._other(self.x_lt_f, self.fdt, zl - zt, vl - v)
        if zu - self.z_bot < self.x_ub_lim or self.x_ub.in_contact:
            fu += self._other(self.x_ub_f, self.fdb, zu - self.z_bot, vu)
        setF = self.forces.setPermF
        setF(self.id_u, (0.0, 0.0, fu))
        setF(self.id_l, (0.0, 0.0, fl))
        self.d, self.d_top, self.d_bot = d, dt_, db_
        self._track(F, F_top, F_bot)
        self.ss_on, self.top_on, self.bot_on = self.ss.in_contact, self.top.in_contact, self.bot.in_contact
        self.plates_on, self.ke = self.top_on and self.bot_on, 0.5 * self.m * (vu * vu + vl * vl)
        if want_row:
            self._log(self.O.time, zt, v, zu, zl, vu, vl, Fe)
        self.O.step()
        return d, Fe


def _plate_force(phys, geoms):
    """Sum of the signed normal forces Fn (normalForce = Fn * normal, |normal| = 1)."""
    total = 0.0
    for ph, g in zip(phys, geoms):
        n = g.normal
        f = ph.normalForce
        total += f[0] * n[0] + f[1] * n[1] + f[2] * n[2]
    return total


class YadeDMT(Stepper):
    """YADE's built-in Law2_ScGeom_MindlinPhys_Mindlin(includeAdhesion=True); any protocol.

    Forces come from YADE; the stepper reads them after each step from the interactions, created
    before the first step (scene.create_dmt_interactions) and kept (neverErase)."""

    def __init__(self, ctx, sc):
        Stepper.__init__(self, ctx, sc)
        self.protocol = ctx.protocol
        self.upper_free = self.protocol != "kinematic"
        self.lower_free = self.protocol == "seed"
        ss, top, bot = scene_mod.create_dmt_interactions(sc, ctx.contacts.plate_adhesion_force_N, self.upper_free,
                                                         self.lower_free)
        self.g_ss, self.p_ss = ss.geom, ss.phys
        # Signed normal force: normalForce = Fn * normal, and the normal is along +-z here.
        self.s_ss = 1.0 if ss.geom.normal[2] > 0 else -1.0
        self.g_top = [i.geom for i in top]
        self.p_top = [i.phys for i in top]
        self.g_bot = [i.geom for i in bot]
        self.p_bot = [i.phys for i in bot]
        self.n_top, self.n_bot = len(top), len(bot)
        self.g_top0 = self.g_top[0] if top else None
        self.g_bot0 = self.g_bot[0] if bot else None
        self.top_on = self.g_top0.penetrationDepth > 0.0 if top else True
        self.bot_on = self.g_bot0.penetrationDepth > 0.0 if bot else True
        self.curve_max_dev = 0.0

    def advance(self, v, want_row):
        su, sl = self.su, self.sl
        zu, zl = su.pos[2], sl.pos[2]
        zt = self.st.pos[2]
        vu, vl = su.vel[2], sl.vel[2]
        setF = self.forces.setPermF
        if self.upper_free:
            setF(self.id_u, (0.0, 0.0, -self.c * (vu - v) if self.top_on else 0.0))
        if self.lower_free:
            setF(self.id_l, (0.0, 0.0, -self.c * vl if self.bot_on else 0.0))
        if want_row:
            t0 = self.O.time
        self.te.velocity = v
        self.O.step()
        d = self.g_ss.penetrationDepth
        F = self.p_ss.normalForce[2] * self.s_ss
        self.d, self.F = d, F
        self.ss_on = d > 0.0
        dev = abs(F - self.curve(d)) if d > 0.0 else abs(F)
        if dev > self.curve_max_dev:
            self.curve_max_dev = dev
        # Plate contacts: the first face every step (all faces of a socket are equal: the
        # spheres move on the axis only), every face at logged steps.
        if self.upper_free:
            self.d_top = self.g_top0.penetrationDepth
            self.top_on = self.d_top > 0.0
            self.F_top = self.n_top * _plate_force(self.p_top[:1], self.g_top[:1])
        if self.lower_free:
            self.d_bot = self.g_bot0.penetrationDepth
            self.bot_on = self.d_bot > 0.0
            self.F_bot = self.n_bot * _plate_force(self.p_bot[:1], self.g_bot[:1])
        if self.protocol == "pulloff":
            self.plates_on = self.top_on
        elif self.protocol == "seed":
            self.plates_on = self.top_on and self.bot_on
        self.ke = 0.5 * self.m * ((vu * vu if self.upper_free else 0.0) + (vl * vl if self.lower_free else 0.0))
        if want_row:
            self.F_top = _plate_force(self.p_top, self.g_top)
            self.F_bot = _plate_force(self.p_bot, self.g_bot)
            self._log(t0, zt, v, zu, zl, vu, vl, F)
        if -self.F_top > self.top_tension_max:
            self.top_tension_max = -self.F_top
        if -self.F_bot > self.bottom_tension_max:
            self.bottom_tension_max = -self.F_bot
        return d, F


USER_STEPPERS = {"kinematic": UserKinematic, "pulloff": UserPulloff, "seed": UserSeed}
#: With simulation.restitution: a class of its own, so that the default steppers' per-step code
#: is untouched (no per-step test of whether damping is on).
DAMPED_STEPPERS = {"kinematic": UserKinematicDamped, "pulloff": UserPulloffDamped, "seed": UserSeedDamped}


def make_stepper(ctx, sc):
    """The stepper of the run's law and protocol; seats the user laws' plate contacts first."""
    if ctx.law == "dmt":
        return YadeDMT(ctx, sc)
    seat_user_contacts(ctx)
    steppers = USER_STEPPERS if ctx.contacts.sphere_damping is None else DAMPED_STEPPERS
    return steppers[ctx.protocol](ctx, sc)


def seat_user_contacts(ctx):
    """Put the user laws' plate contacts of the free spheres into their seated state."""
    c, m = ctx.contacts, ctx.motion
    if ctx.protocol != "kinematic":
        c.top.seat(m.top_seat_m)
    if ctx.protocol == "seed":
        c.bottom.seat(m.bottom_seat_m)
