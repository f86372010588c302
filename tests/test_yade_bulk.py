"""The bulk tensile test in YADE: the stress measurement on a lattice with known contact forces,
and a small packing's bookkeeping and reproducibility (docs/physics.md#bulk-tensile-test).
What has a closed form is asserted; the strength ratio itself is a finding, not a test."""
import json
import os
import subprocess
import textwrap

import pytest

from analysis.physics import bulk as bulk_physics
from analysis.physics import contact
from analysis.records.bulk_record import BULK_LOG_COLUMNS

pytestmark = pytest.mark.yade
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

LATTICE = textwrap.dedent("""
    import json, sys
    from yade import *
    from yade import utils
    R, a, n = %(R)r, %(a)r, 4
    O.periodic = True
    O.cell.hSize = Matrix3(n * a, 0, 0, 0, n * a, 0, 0, 0, n * a)
    mat = O.materials.append(FrictMat(young=%(E)r, poisson=%(nu)r, density=2500.0, frictionAngle=0.0))
    for i in range(n):
        for j in range(n):
            for k in range(n):
                O.bodies.append(utils.sphere(((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), R, material=mat))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()], [Ip2_FrictMat_FrictMat_MindlinPhys(gamma=0.0)],
                                 [Law2_ScGeom_MindlinPhys_Mindlin(includeAdhesion=True)]), NewtonIntegrator(damping=0.0)]
    O.dt = 1e-9
    O.step()
    s = utils.getStress()
    # our own Love-Weber sum over the contacts: sigma_ij = 1/V sum f_i l_j, l from body 1 to body 2
    own = [[0.0] * 3 for _ in range(3)]
    forces = []
    for I in O.interactions:
        if not I.isReal:
            continue
        f = I.phys.normalForce + I.phys.shearForce
        l = O.bodies[I.id2].state.pos + O.cell.hSize * I.cellDist - O.bodies[I.id1].state.pos
        forces.append(f.norm())
        for p in range(3):
            for q in range(3):
                own[p][q] -= f[p] * l[q] / O.cell.volume
    print("LATTICE " + json.dumps({"stress": [[float(s[p, q]) for q in range(3)] for p in range(3)], "own": own,
                                   "contacts": len(forces), "force_min": min(forces), "force_max": max(forces)}))
""")


def _yade(yade_exe, script, tmp_path):
    path = tmp_path / "script.py"
    path.write_text(script)
    proc = subprocess.run([yade_exe, "-n", "-x", str(path)], capture_output=True, text=True, timeout=600, cwd=ROOT)
    return proc


def test_love_weber_stress_of_a_compressed_lattice(yade_exe, tmp_path):
    """64 spheres on a simple cubic lattice of spacing a = 2R - delta: each of the 192 contacts
    carries the Hertz force f(delta) (R* = R/2), and YADE's utils.getStress gives -f/a^2 on each
    axis (compression negative), 0 off the diagonal, and equals our own Love-Weber sum."""
    R, E, nu, delta = 50e-6, 2.5e8, 0.25, 1e-7
    a = 2 * R - delta
    proc = _yade(yade_exe, LATTICE % {"R": R, "a": a, "E": E, "nu": nu}, tmp_path)
    line = [x for x in proc.stdout.splitlines() if x.startswith("LATTICE ")]
    assert line, "expected the LATTICE line; stderr: %s" % proc.stderr[-1500:]
    got = json.loads(line[0][len("LATTICE "):])
    f = contact.hertz_force(delta, contact.effective_modulus(E, nu, E, nu), R / 2)
    expected = -bulk_physics.simple_cubic_stress(f, a)
    assert got["contacts"] == 192, "expected 3 contacts per sphere, 192 in all, got %d" % got["contacts"]
    assert got["force_min"] == pytest.approx(f, rel=1e-6) and got["force_max"] == pytest.approx(f, rel=1e-6), \
        "expected every contact force to be Hertz's %r N, got %r-%r" % (f, got["force_min"], got["force_max"])
    for k in range(3):
        assert got["stress"][k][k] == pytest.approx(expected, rel=1e-6), \
            "expected sigma_%d%d = -f/a^2 = %r Pa (compression negative), got %r" % (k, k, expected, got["stress"][k][k])
        for q in range(3):
            if q != k:
                assert abs(got["stress"][k][q]) <= 1e-9 * abs(expected), "expected no shear stress, got %r" % got
            assert got["own"][k][q] == pytest.approx(got["stress"][k][q], rel=1e-9, abs=1e-9 * abs(expected)), \
                "expected our Love-Weber sum to equal utils.getStress, got %r vs %r" % (got["own"], got["stress"])


SMALL = ["bulk.test=uniaxial", "bulk.n_spheres=60", "bulk.seed=7", "bulk.max_strain=0.004"]


def _run_small(yade_exe, tmp_path, name):
    out = tmp_path / name
    script = textwrap.dedent("""
        import sys
        sys.path.insert(0, %r)
        from analysis.config import params
        from yade_scripts import driver
        driver.run(params.load(overrides=%r), %r, run_id="t")
    """) % (ROOT, SMALL, str(out))
    proc = _yade(yade_exe, script, tmp_path)
    assert proc.returncode == 0, "expected the bulk test to run; stderr: %s" % proc.stderr[-1500:]
    with open(out / "t.json") as fh:
        return json.load(fh)


def test_small_packing_bookkeeping_and_reproducibility(yade_exe, tmp_path):
    """Two runs with the same seed give the same numbers; the porosity is 1 - N (4/3) pi R^3 / V of
    the recorded cell; z = 2 N_c / N; every contact's adhesion is the pair force."""
    a = _run_small(yade_exe, tmp_path, "a")
    b = _run_small(yade_exe, tmp_path, "b")
    for key in ("peak_stress_Pa", "porosity", "coordination", "peak_strain", "steps"):
        assert a[key] == b[key], "expected %s identical with a fixed seed, got %r and %r" % (key, a[key], b[key])
    un = a["stages"]["unloading"]
    R = a["params"]["particle.radius_m"]
    eps = 1.0 - 60 * bulk_physics.sphere_volume(R) / un["cell_volume_m3"]
    assert a["porosity"] == pytest.approx(eps, rel=1e-12), "expected the porosity %r from the cell volume" % eps
    sizes = un["cell_size_m"]
    assert un["cell_volume_m3"] == pytest.approx(sizes[0] * sizes[1] * sizes[2], rel=1e-9), \
        "expected the cell volume to be the product of its (orthogonal) edges"
    assert a["coordination"] == pytest.approx(2 * un["contacts"] / 60, rel=1e-12), "expected z = 2 N_c / N"
    assert un["adhesion_relative_difference"] <= 1e-12, "expected every contact to pull off at the pair force"
    assert a["outcome"] in ("peaked", "max-strain") and a["peak_stress_Pa"] > 0, \
        "expected a tensile strength, got %r %r" % (a["outcome"], a["peak_stress_Pa"])
    assert a["strength_ratio"] == pytest.approx(a["peak_stress_Pa"] / a["rumpf_molerus_strength_Pa"], rel=1e-12), \
        "expected the ratio to be strength / eq (2)"
    log = os.path.join(str(tmp_path / "a"), "t.csv")
    with open(log) as fh:
        header = fh.readline().strip().split(",")
    assert tuple(header) == BULK_LOG_COLUMNS, "expected the bulk log's columns %r, got %r" % (BULK_LOG_COLUMNS, header)


def test_bulk_command_quick_profile_end_to_end(yade_exe, tmp_path):
    """`python -m analysis bulk --profile quick --name bulk_uniaxial --no-calibration`: the quick
    profile's two 150-sphere tensile tests through the runner (its shear sweeps, 18 runs, are left
    to tests/test_yade_shear.py's small one); the table, the groups, the figures and the report
    section agree with the summaries."""
    import pandas as pd
    from analysis.records import bulk_record
    res = tmp_path / "res"
    proc = subprocess.run(["/usr/bin/python3", "-m", "analysis", "bulk", "--profile", "quick", "--name", "bulk_uniaxial",
                           "--no-calibration",
                           "--results-dir", str(res)], capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert proc.returncode == 0, "expected exit 0; stderr: %s" % proc.stderr[-2000:]
    summaries, bad = bulk_record.read_bulk_summaries(str(res / "bulk" / "runs"))
    assert len(summaries) == 2 and not bad, "expected the quick profile's 2 tests, got %d (%r)" % (len(summaries), bad)
    df = pd.read_csv(res / "bulk" / "bulk.csv")
    for s in summaries:
        row = df[df["run_id"] == s["run_id"]].iloc[0]
        assert row["peak_stress_Pa"] == pytest.approx(s["peak_stress_Pa"], rel=1e-12), \
            "expected the table's strength to be the summary's"
        assert row["n_spheres"] == 150 and s["plan"]["n_spheres"] == 150, "expected 150 spheres"
    groups = pd.read_csv(res / "bulk" / "bulk_groups.csv")
    mean = sum(s["peak_stress_Pa"] for s in summaries) / 2
    assert len(groups) == 1 and groups["peak_stress_Pa_mean"].iloc[0] == pytest.approx(mean, rel=1e-12), \
        "expected one configuration whose mean is the two seeds' mean %r" % mean
    md = (res / "bulk" / "bulk.md").read_text()
    assert md.count("2 tests;") == 1, "expected the section to count the 2 tests once"
    assert (res / "bulk" / "figures" / "bulk_ratio.png").exists(), "expected the ratio figure"
    assert not (res / "bulk" / "bulk_calibration.json").exists(), "expected no calibration with --no-calibration"
