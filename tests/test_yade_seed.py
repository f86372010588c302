"""The seed protocol with non-adhesive sockets (simulation.socket_adhesion = off).

The sockets then only support their sphere.  The JKR contact snaps in at delta = 0 with the
tension -(8/9) F_c (docs/physics.md: F(delta=0) on the stable branch), three orders of magnitude above
the lower sphere's weight, so the snap-in throws the lower sphere off its socket: the run ends
'lifted-off', and the largest tensile force it saw is the snap-in value, not the pull-off F_c.
"""
import json
import math

import pytest

pytestmark = pytest.mark.yade


def test_non_adhesive_sockets_lift_the_lower_sphere(tmp_path, run_pulloff):
    gamma, R = 0.05, 50e-6
    proc = run_pulloff(["--law", "jkr", "--protocol", "seed", "--set", "simulation.socket_adhesion=off",
                        "--set", "jkr.surface_energy_J_m2=%g" % gamma, "--out", str(tmp_path), "--run-id", "lift"])
    assert proc.returncode == 0, "expected exit 0 for a lifted-off run, got %d\n%s" % (proc.returncode, proc.stderr[-2000:])
    s = json.loads((tmp_path / "lift.json").read_text())
    assert s["outcome"] == "lifted-off", "expected outcome lifted-off, got %s (%s)" % (s["outcome"], s["outcome_reason"])
    assert s["socket_adhesion"] is False and s["lift_off_step"] is not None
    Fc = 3 * math.pi * gamma * R / 2
    snap_in = 8.0 / 9.0 * Fc
    assert s["peak_tensile_force_N"] == pytest.approx(snap_in, rel=1e-3), \
        "expected the snap-in tension (8/9) F_c = %.6g N, got %.6g N" % (snap_in, s["peak_tensile_force_N"])
    assert s["reference_force_N"] == pytest.approx(Fc, rel=1e-12)
    assert s["peak_tensile_force_N"] > 100 * s["weight_N"], "adhesion must dwarf the weight here"


def test_adhesive_sockets_measure_the_pulloff(tmp_path, run_pulloff):
    proc = run_pulloff(["--law", "jkr", "--protocol", "seed", "--set", "simulation.socket_adhesion=on",
                        "--out", str(tmp_path), "--run-id", "seated"])
    assert proc.returncode == 0, proc.stderr[-2000:]
    s = json.loads((tmp_path / "seated.json").read_text())
    Fc = 3 * math.pi * 0.05 * 25e-6
    assert s["outcome"] == "pulled-off" and s["lift_off_step"] is None
    assert s["peak_tensile_force_N"] == pytest.approx(Fc, rel=1e-4), \
        "expected F_c = 3 pi gamma R* = %.6g N" % Fc
