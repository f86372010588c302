"""The seed steppers for plates with a circular hole (``simulation.socket_shape: hole``).

SI units; forces positive when repulsive.  steppers.UserSeed / UserSeedDamped (both spheres free,
gravity, each sphere also against the other plate) with their own-plate geometry replaced: each
sphere rests on the exact circular rim of its plate's hole
(analysis.simulation.plate_geometry.HoleRim), one contact whose overlap is R - sqrt(a^2 + dz^2)
and whose normal has the vertical component dz / dist, dz the centre's height above the plate's
top surface (docs/physics.md#hole-plates).  The scene's facets only draw the plates.
"""
from .steppers import UserSeed, UserSeedDamped, seat_user_contacts


def make_stepper(ctx, sc):
    """The hole-rim seed stepper of the run context (the driver calls it for socket_shape hole)."""
    seat_user_contacts(ctx)
    return (UserSeedHole if ctx.contacts.sphere_damping is None else UserSeedHoleDamped)(ctx, sc)


class _HoleRims:
    """The own-plate geometry of hole plates (replaces UserSeed.own_plates): one rim contact each."""

    def _init_rims(self, ctx):
        self.rim = ctx.bodies.plate_geometry.distance

    def own_plates(self, zu, zl, zt):
        dist_t, nzt = self.rim(zu - zt)
        dist_b, nzb = self.rim(zl - self.z_bot)
        return self.R - dist_t, nzt, 1.0, self.R - dist_b, nzb, 1.0


class UserSeedHole(_HoleRims, UserSeed):
    """UserSeed on hole rims, with the plate dashpot on the own-plate contacts."""

    def __init__(self, ctx, sc):
        UserSeed.__init__(self, ctx, sc)
        self._init_rims(ctx)


class UserSeedHoleDamped(_HoleRims, UserSeedDamped):
    """UserSeedDamped on hole rims: EDEM's normal damping on every contact, the overlap rates
    -nz (v_sphere - v_plate) of the rim contacts from the velocities at the start of the step."""

    def __init__(self, ctx, sc):
        UserSeedDamped.__init__(self, ctx, sc)
        self._init_rims(ctx)
