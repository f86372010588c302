"""The seed steppers for plates with a circular hole (``simulation.socket_shape: hole``).

SI units; forces positive when repulsive.  As steppers.UserSeed / UserSeedDamped (both spheres
free, gravity, each sphere also against the other plate), but each sphere rests on the exact
circular rim of its plate's hole (analysis.simulation.plate_geometry.HoleRim): one contact whose
overlap is R - sqrt(a^2 + dz^2) and whose vertical force is F(overlap) dz / dist, dz the centre's
height above the plate's top surface (docs/physics.md#hole-plates).  The scene's facets only draw
the plates.  Separate classes, so that the pyramid sockets' per-step code is untouched.
"""
from .steppers import UserSeed, UserSeedDamped, seat_user_contacts


def make_stepper(ctx, sc):
    """The hole-rim seed stepper of the run context (the driver calls it for socket_shape hole)."""
    seat_user_contacts(ctx)
    return (UserSeedHole if ctx.contacts.sphere_damping is None else UserSeedHoleDamped)(ctx, sc)


class UserSeedHole(UserSeed):
    """UserSeed on hole rims, with the plate dashpot on the own-plate contacts."""

    def __init__(self, ctx, sc):
        UserSeed.__init__(self, ctx, sc)
        self.rim = ctx.bodies.plate_geometry.distance

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su, sl, R = self.su, self.sl, self.R
        zu, zl = su.pos[2], sl.pos[2]
        zt, zb = self.st.pos[2], self.z_bot
        vu, vl = su.vel[2], sl.vel[2]
        d = self.two_R - (zu - zl)
        F = self.f(d)
        dist_t, nzt = self.rim(zu - zt)
        dist_b, nzb = self.rim(zl - zb)
        dt_, db_ = R - dist_t, R - dist_b
        Ft, Fb = self.ft(dt_), self.fb(db_)
        fu = F + Ft * nzt
        fl = -F + Fb * nzb
        top_on, bot_on = self.top.in_contact, self.bot.in_contact
        if top_on:
            fu -= self.c * (vu - v)
        if bot_on:
            fl -= self.c * vl
        if zl - zt > self.x_lt_lim or self.x_lt.in_contact:
            fl += self._other(self.x_lt_f, None, zl - zt, vl - v)
        if zu - zb < self.x_ub_lim or self.x_ub.in_contact:
            fu += self._other(self.x_ub_f, None, zu - zb, vu)
        setF = self.forces.setPermF
        setF(self.id_u, (0.0, 0.0, fu))
        setF(self.id_l, (0.0, 0.0, fl))
        self.d, self.F = d, F
        self.d_top, self.d_bot, self.F_top, self.F_bot = dt_, db_, Ft, Fb
        if -Ft > self.top_tension_max:
            self.top_tension_max = -Ft
        if -Fb > self.bottom_tension_max:
            self.bottom_tension_max = -Fb
        self.ss_on = self.ss.in_contact
        self.top_on, self.bot_on = top_on, bot_on
        self.plates_on = top_on and bot_on
        self.ke = 0.5 * self.m * (vu * vu + vl * vl)
        if want_row:
            self._log(self.O.time, zt, v, zu, zl, vu, vl, F)
        self.O.step()
        return d, F


class UserSeedHoleDamped(UserSeedDamped):
    """UserSeedDamped on hole rims: EDEM's normal damping on every contact, the overlap rates
    -nz (v_sphere - v_plate) of the rim contacts from the velocities at the start of the step."""

    def __init__(self, ctx, sc):
        UserSeedDamped.__init__(self, ctx, sc)
        self.rim = ctx.bodies.plate_geometry.distance

    def advance(self, v, want_row):
        self.te.velocity = v   # read by the TranslationEngine during O.step()
        su, sl, R = self.su, self.sl, self.R
        zu, zl, vu, vl = su.pos[2], sl.pos[2], su.vel[2], sl.vel[2]
        zt, zb = self.st.pos[2], self.z_bot
        d = self.two_R - (zu - zl)
        Fe = self.f(d)
        F = Fe + self.fd(d, vl - vu)
        dist_t, nzt = self.rim(zu - zt)
        dist_b, nzb = self.rim(zl - zb)
        dt_, db_ = R - dist_t, R - dist_b
        F_top = self.ft(dt_) + self.fdt(dt_, nzt * (v - vu))
        F_bot = self.fb(db_) + self.fdb(db_, -nzb * vl)   # the bottom plate is fixed
        fu, fl = F + nzt * F_top, -F + nzb * F_bot
        if zl - zt > self.x_lt_lim or self.x_lt.in_contact:
            fl += self._other(self.x_lt_f, self.fdt, zl - zt, vl - v)
        if zu - zb < self.x_ub_lim or self.x_ub.in_contact:
            fu += self._other(self.x_ub_f, self.fdb, zu - zb, vu)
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
