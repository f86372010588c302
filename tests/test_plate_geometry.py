"""The other-plate and hole-rim geometry (analysis.simulation.plate_geometry) against hand values,
and the run context's cross contacts (no YADE).

References (hand-computed, R = 1, 45 degree socket, face in-radius 0.3):
- a sphere centred on the axis 2R below the upper socket's ring: the nearest point of a face is
  the midpoint of its lower edge, at 0.7071 - 0.2121 = 0.4950 R from the axis and
  0.7071 + 0.2121 = 0.9192 R below the ring, so dist = sqrt(0.4950^2 + 1.0808^2) = 1.18872 R
  (the issue's "about 0.19 R" clearance);
- the lower sphere touches that edge where (1 + x)^2 + (x + 0.3)^2 = 1, x = dz cos45 / R:
  x = (-2.6 - sqrt(6.04)) / 4, dz = -1.78815 R;
- a rim of radius a = 0.6 at dz = 0.8: dist = 1 exactly (the 3-4-5 triangle), nz = 0.8.
"""
import math

import pytest

from analysis.config import params as params_mod
from analysis.simulation import context
from analysis.simulation import plate_geometry as pg
from analysis.errors import InputValueError


def test_socket_face_from_its_own_sphere_is_the_plane():
    face = pg.SocketFace(1.0, 45.0)
    dist, nz = face.distance(0.0)
    assert dist == pytest.approx(1.0, abs=1e-15), "expected the zero-overlap seat at dist R = 1, got %r" % dist
    assert nz == pytest.approx(math.sqrt(0.5), abs=1e-15), "expected nz = cos 45 = 0.70711"
    dist, _ = face.distance(-0.01)
    assert 1.0 - dist == pytest.approx(0.01 * math.sqrt(0.5), rel=1e-12), "expected overlap 0.01 cos 45"


def test_lower_sphere_under_the_upper_socket_sees_the_lower_edge():
    face = pg.SocketFace(1.0, 45.0)
    dist, nz = face.distance(-2.0)
    edge_r, edge_z = math.sqrt(0.5) - 0.3 * math.sqrt(0.5), -(math.sqrt(0.5) + 0.3 * math.sqrt(0.5))
    expected = math.hypot(edge_r, -2.0 - edge_z)
    assert expected == pytest.approx(1.18872, abs=1e-5)
    assert dist == pytest.approx(expected, rel=1e-12), "expected dist 1.18872 R to the lower edge, got %r" % dist
    assert nz == pytest.approx((-2.0 - edge_z) / expected, rel=1e-12), "expected the force to point down"
    assert nz < 0.0
    assert pg.socket_clearance(1.0, 45.0, 0.0) == pytest.approx(expected - 1.0, rel=1e-12), \
        "expected the clearance 0.18872 R at touching"


def test_lower_sphere_touches_the_upper_socket_at_the_hand_height():
    x = (-2.6 - math.sqrt(6.04)) / 4.0
    dz_touch = x / math.sqrt(0.5)
    assert dz_touch == pytest.approx(-1.78815, abs=1e-5)
    dist, _ = pg.SocketFace(1.0, 45.0).distance(dz_touch)
    assert dist == pytest.approx(1.0, rel=1e-12), "expected dist = R at dz = -1.78815 R, got %r" % dist
    lim = pg.reach_limit(pg.SocketFace(1.0, 45.0), 0.0, -4.0, 1.0)
    assert lim == pytest.approx(dz_touch, abs=1e-8), "expected the reach limit at the touching height"
    assert lim < dz_touch, "expected the limit on the far side (conservative)"


def test_hole_rim_hand_values():
    rim = pg.HoleRim(1.0, 0.6, 0.2)
    assert rim.distance(0.8) == pytest.approx((1.0, 0.8), rel=1e-15), "expected (1, 0.8) on the top rim"
    assert rim.distance(-1.0) == pytest.approx((1.0, -0.8), rel=1e-15), "expected (1, -0.8) under the bottom rim"
    assert rim.distance(-0.1) == (0.6, 0.0), "expected the wall: dist a = 0.6, nz 0"
    assert rim.seat_height(0.0) == pytest.approx(0.8, rel=1e-15)
    # overlap R - sqrt(a^2 + dz^2): at dz = 0.75, 1 - sqrt(0.36 + 0.5625) = 1 - 0.960469
    assert pg.overlap(rim, 0.75)[0] == pytest.approx(1.0 - math.sqrt(0.9225), rel=1e-14)


def test_hole_clearance_closed_form():
    R, a, t = 1.0, 0.6, 0.2
    # at touching the lower centre is 2R - 0.8 = 1.2 below the top surface, 1.0 below the bottom rim
    assert pg.hole_clearance(R, a, t, 0.0) == pytest.approx(math.hypot(0.6, 1.0) - 1.0, rel=1e-14), \
        "expected sqrt(0.36 + 1) - 1 = 0.16619"
    # a plate thicker than 2 (R - sqrt(R^2 - a^2)) = 0.4 blocks the lower sphere before touching
    assert pg.hole_clearance(R, a, 0.41, 0.0) < 0.0 < pg.hole_clearance(R, a, 0.39, 0.0)


def test_reach_limit_counts_the_attraction_range():
    rim = pg.HoleRim(1.0, 0.6, 0.2)
    lim = pg.reach_limit(rim, 0.05, -4.0, 1.0)
    # dist(dz) = 1.05 below the bottom rim: dz + 0.2 = -sqrt(1.05^2 - 0.36)
    assert lim == pytest.approx(-0.2 - math.sqrt(1.05 ** 2 - 0.36), abs=1e-8)
    assert pg.reach_limit(rim, 0.0, 4.0, 3.0) is None, "expected None: never within reach"


def _seed_context(*overrides):
    p = params_mod.load(None, overrides=["simulation.protocol=seed"] + list(overrides))
    return context.resolve(p)


def test_context_non_adhesive_hole_cross_contacts_are_hertz():
    ctx = _seed_context("simulation.socket_adhesion=off", "jkr.variant=edem-v1", "simulation.restitution=0.5")
    c, b = ctx.contacts, ctx.bodies
    assert type(c.lower_top).__name__ == "HertzUserContact", "expected Hertz on the other plate, no adhesion"
    assert type(c.upper_bottom).__name__ == "HertzUserContact"
    R = b.radius_m
    assert b.other_plate_clearance_m == pytest.approx(pg.socket_clearance(R, 45.0, ctx.motion.top_seat_m), rel=1e-12)
    assert b.other_plate_clearance_m == pytest.approx(0.18872 * R, rel=1e-4), "expected about 0.189 R"
    assert b.lower_reaches_top_above_m == pytest.approx(-1.78815 * R, rel=1e-5), "expected the touching height"


def test_context_adhesive_v1_cross_contacts_reach_across_the_gap():
    ctx = _seed_context("simulation.socket_adhesion=on", "jkr.variant=edem-v1")
    c, b = ctx.contacts, ctx.bodies
    assert type(c.lower_top) is type(c.top), "expected the own plate's law on the other plate"
    reach = -c.lower_top.curve.edem_cutoff_overlap
    assert reach > 0.0
    assert b.lower_reaches_top_above_m < -1.78815 * b.radius_m, "expected the V1 reach to start farther away"


def test_context_hole_shape_seats_on_the_rim_with_hertz():
    R = 50e-6
    ctx = _seed_context("simulation.socket_shape=hole", "simulation.hole_radius_m=3.5e-5",
                        "simulation.plate_thickness_m=1e-5", "simulation.socket_adhesion=off")
    b, m = ctx.bodies, ctx.motion
    assert b.plate_faces == 1
    rim = b.plate_geometry
    d = m.top_seat_m
    # Hertz on the rim, R* = R: (4/3) E* sqrt(R) d^1.5 nz(d) = m g
    Fv = 4.0 / 3.0 * b.plate_modulus_Pa * math.sqrt(b.plate_radius_m) * d ** 1.5 * rim.normal_z(d)
    assert Fv == pytest.approx(b.weight_N, rel=1e-9), "expected the rim seat to carry the weight %.6g N" % b.weight_N
    a, t = 3.5e-5, 1e-5
    w = 2 * R - t - math.sqrt((R - d) ** 2 - a * a)
    assert b.other_plate_clearance_m == pytest.approx(math.hypot(a, w) - R, rel=1e-12)


def test_context_refuses_a_plate_that_blocks_the_spheres():
    with pytest.raises(InputValueError, match="blocks the lower sphere"):
        _seed_context("simulation.socket_shape=hole", "simulation.hole_radius_m=3.5e-5",
                      "simulation.plate_thickness_m=4e-5")
    with pytest.raises(InputValueError, match="below the sphere radius"):
        _seed_context("simulation.socket_shape=hole", "simulation.hole_radius_m=6e-5",
                      "simulation.plate_thickness_m=1e-6")


def test_jam_overlap_of_the_hole_and_the_pyramid():
    """The pair overlap at which the lower sphere, hanging from the seated upper sphere, touches
    the upper plate.  Hole (a = 0.5 R, t = 0.05 R, seat 0): the lower centre at R from the bottom
    rim, 2R - d = t + 2 sqrt(R^2 - a^2): d = (2 - 0.05 - sqrt 3) R = 0.2179492 R.  Pyramid (45 deg):
    the faces' lower edges touched at dz = -1.78815 R (above): d = 0.21185 R."""
    R = 5e-5
    d = pg.jam_overlap(pg.HoleRim(R, 0.5 * R, 0.05 * R), 0.0)
    assert d / R == pytest.approx(2.0 - 0.05 - math.sqrt(3.0), rel=1e-9), \
        "hole: jam overlap (2 - 0.05 - sqrt 3) R = 0.2179492 R expected, got %.7f R" % (d / R)
    d = pg.jam_overlap(pg.SocketFace(R, 45.0), 0.0)
    assert d / R == pytest.approx(2.0 - 1.78815, abs=1e-5), "pyramid: 0.21185 R expected, got %.6f R" % (d / R)
