"""Where a sphere on the axis touches a plate of the seed scene: its own or the other sphere's.

No YADE here (the context, the steppers and the tests use it).  SI units; z up; every length a
sphere-centre height ``dz`` is measured from the plate's reference height (a pyramid socket: the
level of its ring, where a sphere seated with zero overlap has its centre; a plate with a hole:
its top surface).  The spheres move on the common axis only (their x, y DOFs are blocked), so a
plate's contact with a sphere is a function of ``dz`` alone, and every face of a symmetric socket
sees the same contact.

``distance(dz) -> (dist, nz)``: the distance [m] from the sphere centre to the nearest point of
the plate and the z-component of the unit vector from that point to the centre (the direction of
the force a repulsive contact puts on the sphere; d dist / d dz = nz).  The overlap is
``R - dist`` (docs/physics.md#other-plate-contacts).

- :class:`SocketFace` -- one inclined face of a pyramid socket (scene.py's socket faces: an
  equilateral triangle of in-radius ``SOCKET_FACE_INRADIUS`` R, tangent at its incentre to the
  zero-overlap seated sphere, its apex up the slope).  From its own sphere's side the nearest
  point lies inside the face (the plane); from the other side of the plate (the lower sphere
  under the upper socket) it is the face's lower edge, then the plane's back.
- :class:`HoleRim` -- a flat plate of thickness ``t`` with a circular hole of radius ``a < R``
  (the paper's "plane with a central hole"): the nearest point is the top rim (a sphere above),
  the bottom rim (below) or the hole's wall (a centre inside the plate's thickness).

``reach_limit`` turns the attraction range of a contact law into the height beyond which a
plate cannot exert any force on a sphere (the steppers skip the contact there: no float
operation of a run whose spheres never come near the other plate changes).
"""
import math

#: seed sockets (scene.py): hole radius of the flat ring, ring outer radius, face in-radius (sphere radii)
RING_HOLE_RADIUS = 1.4   # hexagonal hole: its edges are 1.4 cos(30 deg) = 1.21 R from the axis
RING_OUTER_RADIUS = 4.0
SOCKET_FACE_INRADIUS = 0.3
#: a sphere on the axis never touches a socket's flat ring: its hole's edges are this far from the axis (R)
RING_EDGE_DISTANCE = RING_HOLE_RADIUS * math.cos(math.pi / 6.0)


class SocketFace:
    """One face of a pyramid socket of sphere radius ``radius_m``, inclined ``angle_deg`` from the
    horizontal, seen from a sphere centred on the axis at ``dz`` above the socket's ring.

    In the face's frame (origin: the tangent point of the zero-overlap seat; unit normal n towards
    the axis and up, n_z = cos(angle); unit up-slope vector s, s_z = sin(angle)) the centre is at
    h = R + n_z dz off the plane and u = s_z dz along the slope, on the face's mid-line, which the
    face spans from u = -r_in (the lower edge) to 2 r_in (the apex).  Beyond either end the
    nearest point is that end: dist = sqrt(h^2 + e^2), e the distance past it."""

    __slots__ = ("radius_m", "nz", "sz", "b", "u_lo", "u_hi")

    def __init__(self, radius_m, angle_deg, inradius_ratio=SOCKET_FACE_INRADIUS):
        alpha = math.radians(angle_deg)
        self.radius_m = radius_m
        self.nz, self.sz = math.cos(alpha), math.sin(alpha)
        self.b = radius_m                      # h at dz = 0: the seated sphere touches the plane
        self.u_lo, self.u_hi = -inradius_ratio * radius_m, 2.0 * inradius_ratio * radius_m

    def distance(self, dz):
        """(distance [m] from the centre at ``dz`` to the face, z-component of the unit normal)."""
        h = self.b + self.nz * dz
        u = self.sz * dz
        e = u - self.u_lo if u < self.u_lo else (u - self.u_hi if u > self.u_hi else 0.0)
        if e == 0.0:
            return abs(h), (self.nz if h >= 0.0 else -self.nz)
        dist = math.sqrt(h * h + e * e)
        return dist, (h * self.nz + e * self.sz) / dist

    def seat_height(self, overlap_m):
        """dz of a sphere seated on the face with ``overlap_m`` (the plane: R - h = overlap)."""
        return -overlap_m / self.nz


class HoleRim:
    """A flat plate of thickness ``thickness_m`` with a circular hole of radius ``hole_radius_m``
    (< R), seen from a sphere centred on the axis ``dz`` above its top surface:

        dz >= 0:        dist = sqrt(a^2 + dz^2),        nz = dz / dist   (the top rim)
        dz <= -t:       dist = sqrt(a^2 + (dz + t)^2),  nz = (dz + t) / dist   (the bottom rim)
        -t < dz < 0:    dist = a,                        nz = 0          (the hole's wall)
    """

    __slots__ = ("radius_m", "a", "t")

    def __init__(self, radius_m, hole_radius_m, thickness_m):
        if not 0.0 < hole_radius_m < radius_m:
            raise ValueError("hole radius %r m must lie in (0, R = %r m): a sphere must rest on the rim"
                             % (hole_radius_m, radius_m))
        if not thickness_m > 0.0:
            raise ValueError("plate thickness %r m must be > 0" % thickness_m)
        self.radius_m, self.a, self.t = radius_m, hole_radius_m, thickness_m

    def distance(self, dz):
        """(distance [m] from the centre at ``dz`` to the plate, z-component of the unit normal)."""
        if dz >= 0.0:
            w = dz
        elif dz <= -self.t:
            w = dz + self.t
        else:
            return self.a, 0.0
        dist = math.sqrt(self.a * self.a + w * w)
        return dist, w / dist

    def seat_height(self, overlap_m):
        """dz of a sphere resting on the top rim with ``overlap_m``."""
        r = self.radius_m - overlap_m
        return math.sqrt(r * r - self.a * self.a)

    def normal_z(self, overlap_m):
        """z-component of the rim contact's normal for a sphere on the top rim at ``overlap_m``."""
        return self.seat_height(overlap_m) / (self.radius_m - overlap_m)


def overlap(geometry, dz):
    """(overlap R - dist [m], normal z-component) of ``geometry`` with the sphere centred at ``dz``."""
    dist, nz = geometry.distance(dz)
    return geometry.radius_m - dist, nz


def reach_limit(geometry, reach_m, dz_far, dz_end, step_ratio=1e-3):
    """The height beyond which (towards ``dz_far``) the plate is farther than ``reach_m`` from the
    sphere's surface: overlap < -reach_m at every dz on that side of the returned value; None if
    the plate stays out of reach all the way from ``dz_far`` to ``dz_end``.

    A scan from ``dz_far`` towards ``dz_end`` in steps of ``step_ratio`` R, checking that the
    overlap grows monotonically on the way (a sphere coming at a plate from one side; beyond
    ``dz_far`` it only recedes), then bisection in the step that first comes within reach; the
    outer end of the final bracket, moved a further 1e-9 R outwards, is returned (conservative)."""
    R = geometry.radius_m
    sign = 1.0 if dz_end > dz_far else -1.0
    step = sign * step_ratio * R
    n = int(math.ceil(abs(dz_end - dz_far) / abs(step)))
    prev_dz, prev_ov = dz_far, R - geometry.distance(dz_far)[0]
    if prev_ov >= -reach_m:
        raise ValueError("reach_limit: the plate is within reach already at dz_far = %r m" % dz_far)
    for k in range(1, n + 1):
        dz = dz_far + k * step if k < n else dz_end
        ov = R - geometry.distance(dz)[0]
        if ov < prev_ov:
            raise ValueError("reach_limit: the overlap is not monotonic between %r and %r m" % (dz_far, dz_end))
        if ov >= -reach_m:
            out, inside = prev_dz, dz
            for _ in range(200):
                mid = 0.5 * (out + inside)
                if mid == out or mid == inside:
                    break
                if R - geometry.distance(mid)[0] < -reach_m:
                    out = mid
                else:
                    inside = mid
            return out - sign * 1e-9 * R
        prev_dz, prev_ov = dz, ov
    return None


def socket_clearance(radius_m, angle_deg, top_seat_m):
    """Gap [m] between the lower sphere and the upper socket's faces when the spheres just touch,
    the upper sphere seated with ``top_seat_m``: the lower centre 2R below the upper one."""
    face = SocketFace(radius_m, angle_deg)
    return face.distance(face.seat_height(top_seat_m) - 2.0 * radius_m)[0] - radius_m


def hole_clearance(radius_m, hole_radius_m, thickness_m, top_seat_m):
    """Gap [m] between the lower sphere and the upper plate (its bottom rim) when the spheres just
    touch, the upper sphere resting on the top rim with ``top_seat_m``: closed form
    sqrt(a^2 + w^2) - R with w = 2R - t - sqrt((R - seat)^2 - a^2) (docs/physics.md#hole-plates)."""
    rim = HoleRim(radius_m, hole_radius_m, thickness_m)
    return rim.distance(rim.seat_height(top_seat_m) - 2.0 * radius_m)[0] - radius_m


def jam_overlap(geometry, top_seat_m):
    """The sphere-sphere overlap [m] at which the lower sphere, hanging on the axis 2R - overlap
    below the upper sphere seated with ``top_seat_m``, first touches the upper plate (its socket
    faces or its hole's bottom rim): a pair whose overlap at zero force exceeds this cannot hang
    free of the upper plate, it jams against it (docs/physics.md#the-papers-set-up-whole).
    Bisection on the overlap in [0, R]: the lower sphere's overlap with the plate grows with it."""
    R = geometry.radius_m
    seat = geometry.seat_height(top_seat_m)
    gap = lambda d: geometry.distance(seat - 2.0 * R + d)[0] - R
    lo, hi = 0.0, R
    if gap(lo) <= 0.0:
        return 0.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid == lo or mid == hi:
            break
        if gap(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return hi
