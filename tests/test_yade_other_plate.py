"""YADE runs of the seed scene with every sphere against both plates (docs/physics.md#other-plate-contacts).

(a) Non-adhesive sockets, EDEM's V1 JKR at 200 J/m2, damping, constant plate speed: the V1
    attraction snaps the lower sphere up off its socket and carries the pair up; the upper plate's
    socket faces stop it (before, it passed through them and the run ended `unstable`).  Reference:
    the lower sphere touches the 45 degree socket's lower edges at dz = -1.78815 R below the ring
    (tests/test_plate_geometry.py); it must never get above that by more than the Hertz overlap
    the impact allows (< 0.1 R here), and the run must not end unstable.
(b) plate.socket_shape hole: a sphere rests on the hole's rim at the overlap that carries its
    weight, Hertz on the rim (R* = R): (4/3) E* sqrt(R) d^1.5 nz(d) = m g, nz = sqrt((R-d)^2 - a^2)/(R-d).
"""
import csv
import json
import math

import pytest

from analysis.simulation import plate_geometry as pg

V1_NON_ADHESIVE = ["--params", "params/paper.yaml", "--protocol", "seed", "--set", "simulation.law=jkr",
                   "--set", "jkr.variant=edem-v1", "--set", "simulation.restitution=0.5",
                   "--set", "simulation.speed_schedule=constant", "--set", "simulation.output_interval_s=1e-5",
                   "--set", "simulation.socket_adhesion=off"]


def _rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_lower_sphere_is_stopped_by_the_upper_plate(tmp_path, run_pulloff, yade_exe):
    proc = run_pulloff(V1_NON_ADHESIVE + ["--set", "jkr.surface_energy_J_m2=200", "--dt-fraction", "0.2",
                                          "--set", "simulation.log_stride=1", "--out", str(tmp_path),
                                          "--run-id", "stop"])
    s = json.loads((tmp_path / "stop.json").read_text())
    assert s["outcome"] != "unstable", "expected a stable run, got unstable (%s)" % s["outcome_reason"]
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert s["other_plate_contact_steps"] > 0, "expected the lower sphere to meet the upper plate"
    R = s["params"]["particle.radius_m"]
    face = pg.SocketFace(R, 45.0)
    dz_touch = -1.78815 * R
    worst = -math.inf
    for row in _rows(tmp_path / "stop.csv"):
        dz = float(row["lower_z_m"]) - float(row["plate_z_m"])
        worst = max(worst, dz)
        assert R - face.distance(dz)[0] <= s["other_plate_max_overlap_m"] * (1 + 1e-9) + 1e-18
    assert worst > dz_touch, "expected the lower sphere to reach the upper socket (dz > -1.78815 R)"
    allowed = 0.1 * R
    assert s["other_plate_max_overlap_m"] < allowed, \
        "expected the lower sphere stopped within 0.1 R of touching the upper socket, overlap %.3g m" \
        % s["other_plate_max_overlap_m"]
    # never through the facets: a centre above the faces' lower edges (-0.919 R) would be through
    assert worst < -1.7 * R, "expected the lower sphere's centre below -1.7 R, got %.4g R" % (worst / R)


def test_hole_scene_seats_a_sphere_on_the_rim(tmp_path, run_pulloff, yade_exe):
    a, t = 3.5e-5, 1e-5
    proc = run_pulloff(["--law", "hertz", "--protocol", "seed", "--set", "simulation.socket_shape=hole",
                        "--set", "simulation.hole_radius_m=%g" % a, "--set", "simulation.plate_thickness_m=%g" % t,
                        "--set", "simulation.max_steps=400", "--set", "simulation.initial_gap_ratio=300", "--out", str(tmp_path), "--run-id", "rim"])
    assert proc.returncode in (0, 1, 3, 4, 5, 6, 7), proc.stderr[-2000:]
    s = json.loads((tmp_path / "rim.json").read_text())
    R, E_star, W = s["params"]["particle.radius_m"], s["plate_effective_modulus_Pa"], s["weight_N"]
    rim = pg.HoleRim(R, a, t)
    d = s["seat_overlap_bottom_m"]
    hertz_vertical = 4.0 / 3.0 * E_star * math.sqrt(R) * d ** 1.5 * rim.normal_z(d)
    assert hertz_vertical == pytest.approx(W, rel=1e-9), \
        "expected the seat to carry the weight %.6g N (Hertz on the rim), got %.6g N" % (W, hertz_vertical)
    rows = _rows(tmp_path / "rim.csv")
    z0 = float(rows[0]["lower_z_m"])
    assert z0 == pytest.approx(rim.seat_height(d), rel=1e-12), "expected the centre sqrt((R-d)^2 - a^2) above the rim"
    assert float(rows[0]["bottom_overlap_m"]) == pytest.approx(d, rel=1e-6, abs=1e-6 * d)
    # before the upper sphere arrives the lower one is at rest: its speed far below the free
    # fall's g t (an unbalanced weight would give exactly that)
    before = [r for r in rows if float(r["overlap_m"]) < 0.0 and r["contact"] == "0"][:150]
    assert len(before) >= 100, "expected at least 100 rows before the spheres touch, got %d" % len(before)
    g_t = 9.81 * float(before[-1]["time_s"])
    v_max = max(abs(float(r["lower_velocity_m_s"])) for r in before)
    assert v_max < 1e-6 * g_t, "expected the seated sphere at rest (|v| %.3g m/s, free fall %.3g m/s)" % (v_max, g_t)


#: A hold long enough for the pair to settle (docs/physics.md#settle-check; at 5e-5 s every
#: non-adhesive run of the paper profile is unsettled, at 2e-3 s the probe's runs settle).
LONG_HOLD = ["--set", "simulation.final_hold_s=2e-3", "--dt-fraction", "0.4"]


def _end_state(tmp_path, run_pulloff, gamma, rid):
    proc = run_pulloff(V1_NON_ADHESIVE + LONG_HOLD + ["--set", "jkr.surface_energy_J_m2=%g" % gamma,
                                                      "--out", str(tmp_path), "--run-id", rid])
    assert proc.returncode == 0, proc.stderr[-2000:]
    s = json.loads((tmp_path / ("%s.json" % rid)).read_text())
    return s, _rows(tmp_path / ("%s.csv" % rid))[-1]


def test_large_surface_energy_jams_the_lower_sphere_against_the_upper_plate(tmp_path, run_pulloff, yade_exe):
    """300 J/m2: the snap lifts the lower sphere into the upper socket, where the pair holds it.
    At rest the lower sphere's forces balance: the pair's tension = its weight + the upper socket
    faces' push, computed here from the final positions (pyramid geometry, Hertz with the plate's
    E*, R* = R, per face) independently of the stepper."""
    s, last = _end_state(tmp_path, run_pulloff, 300.0, "jam")
    assert s["outcome"] == "jammed", "expected outcome jammed, got %s (%s)" % (s["outcome"], s["outcome_reason"])
    assert s["readout_settled"], "expected a settled read-out after a 2e-3 s hold: %s" % s["readout_force_change"]
    R, faces = s["params"]["particle.radius_m"], s["params"]["simulation.socket_faces"]
    dist, nz = pg.SocketFace(R, 45.0).distance(float(last["lower_z_m"]) - float(last["plate_z_m"]))
    overlap = R - dist
    assert overlap > 0.0, "expected the lower sphere in contact with the upper socket, overlap %.4g m" % overlap
    push = faces * 4.0 / 3.0 * s["plate_effective_modulus_Pa"] * math.sqrt(R) * overlap ** 1.5 * abs(nz)
    expected = push + s["weight_N"]
    assert s["readout_force_N"] == pytest.approx(expected, rel=1e-3), (
        "jammed at rest: read-out = weight %.4g N + socket push %.4g N = %.6g N expected, got %.6g N"
        % (s["weight_N"], push, expected, s["readout_force_N"]))


def test_moderate_surface_energy_leaves_the_lower_sphere_hanging(tmp_path, run_pulloff, yade_exe):
    """150 J/m2: the lower sphere meets the upper plate, falls back off it and hangs from the upper
    sphere free of both plates: at rest the pair carries exactly its weight m g."""
    s, _ = _end_state(tmp_path, run_pulloff, 150.0, "hang")
    assert s["outcome"] == "lifted-off", "expected outcome lifted-off (hanging), got %s (%s)" % (
        s["outcome"], s["outcome_reason"])
    assert s["readout_settled"], "expected a settled read-out after a 2e-3 s hold"
    assert s["readout_force_N"] == pytest.approx(s["weight_N"], rel=1e-3), (
        "hanging at rest: read-out = one sphere's weight %.6g N expected, got %.6g N"
        % (s["weight_N"], s["readout_force_N"]))
