"""The shear test in YADE, on a small packing (60 spheres, short strains): what has a closed form
or is bookkeeping (docs/physics.md#shear-test) - the shear stress read from utils.getStress equals
our own Love-Weber sum over the contacts of the sheared cell, the normal stress is held at its
target over the shear to failure, the log's stages and columns, reproducibility with a fixed seed.
C and phi themselves are findings, not tests."""
import json
import os
import subprocess
import textwrap

import pytest

from analysis.records.bulk_record import SHEAR_LOG_COLUMNS
from analysis.simulation import shear as shear_sim

pytestmark = pytest.mark.yade
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SMALL = ["bulk.test=shear", "bulk.n_spheres=60", "bulk.seed=3", "bulk.inertial_number=2.5e-3",
         "bulk.compaction_strain_rate_1_s=40.0", "bulk.preshear_strain=0.1", "bulk.max_shear_strain=0.05",
         "bulk.peak_confirm_strain=0.02", "bulk.peak_window_strain=0.005", "bulk.normal_stress_ratio=0.5"]
#: The normal stress's mean over the shear to failure lies within this of its target (the PI
#: control has no steady offset; 60 spheres fluctuate, so the single rows are not held to it).
MEAN_TOLERANCE = 0.05

SCRIPT = textwrap.dedent("""
    import json, sys
    sys.path.insert(0, %(root)r)
    from analysis.config import params
    from yade_scripts import driver
    from yade import utils
    s = driver.run(params.load(overrides=%(ov)r), %(out)r, run_id="t")
    # our own Love-Weber sum over the contacts of the sheared cell: sigma_ij = -1/V sum f_i l_j,
    # l from body 1 to body 2 across the periodic boundary (hSize * cellDist)
    own = [[0.0] * 3 for _ in range(3)]
    for I in O.interactions:
        if not I.isReal:
            continue
        f = I.phys.normalForce + I.phys.shearForce
        l = O.bodies[I.id2].state.pos + O.cell.hSize * I.cellDist - O.bodies[I.id1].state.pos
        for p in range(3):
            for q in range(3):
                own[p][q] -= f[p] * l[q] / O.cell.volume
    st = utils.getStress()
    print("SHEAR " + json.dumps({"stress": [[float(st[p, q]) for q in range(3)] for p in range(3)], "own": own,
                                 "cell_shear": float(O.cell.hSize[0, 2])}))
""")


def _run(yade_exe, tmp_path, name):
    out = tmp_path / name
    path = tmp_path / (name + ".py")
    path.write_text(SCRIPT % {"root": ROOT, "ov": SMALL, "out": str(out)})
    proc = subprocess.run([yade_exe, "-n", "-x", str(path)], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert proc.returncode == 0, "expected the shear test to run; stderr: %s" % proc.stderr[-1500:]
    line = [x for x in proc.stdout.splitlines() if x.startswith("SHEAR ")]
    assert line, "expected the SHEAR line; stdout: %s" % proc.stdout[-1500:]
    with open(out / "t.json") as fh:
        summary = json.load(fh)
    import pandas as pd
    return summary, json.loads(line[0][len("SHEAR "):]), pd.read_csv(out / "t.csv")


def test_small_shear_test_stress_control_bookkeeping_and_reproducibility(yade_exe, tmp_path):
    a, sa, log = _run(yade_exe, tmp_path, "a")
    b, _, _ = _run(yade_exe, tmp_path, "b")
    for key in ("peak_shear_stress_Pa", "peak_normal_stress_Pa", "peak_shear_strain", "porosity", "steps"):
        assert a[key] == b[key], "expected %s identical with a fixed seed, got %r and %r" % (key, a[key], b[key])
    # the shear stress of getStress is our Love-Weber sum (the sheared cell's branch vectors included)
    scale = abs(sa["stress"][2][2])
    for p in range(3):
        for q in range(3):
            assert sa["own"][p][q] == pytest.approx(sa["stress"][p][q], rel=1e-9, abs=1e-9 * scale), \
                "expected our Love-Weber sum to equal utils.getStress, got %r vs %r" % (sa["own"], sa["stress"])
    assert abs(sa["stress"][0][2]) > 1e-3 * scale, "expected a sheared packing to carry a shear stress"
    assert tuple(log.columns) == SHEAR_LOG_COLUMNS, "expected the shear log's columns"
    assert sorted(set(log["stage"])) == [0, 1, 2, 3], "expected rows of the four stages"
    # the shear strain is the integral of L_xz dt: the pre-shear's rows end at bulk.preshear_strain
    pre = log[log["stage"] == 0]
    row_strain = a["plan"]["row_strain"]
    assert pre["shear_strain"].iloc[-1] == pytest.approx(0.1, abs=row_strain * 1.0001), \
        "expected the pre-shear to stop within one row (%r) past 0.1" % row_strain
    assert a["stages"]["preshear"]["ended"] and a["stages"]["relief"]["ended"] and a["stages"]["reduction"]["ended"], \
        "expected every stage to end by its criterion, got %r" % {k: v.get("ended") for k, v in a["stages"].items()}
    assert a["outcome"] in ("peaked", "max-strain"), "expected a yield point, got %r" % a["outcome"]
    target = 0.5 * a["params"]["bulk.consolidation_stress_Pa"]
    assert a["normal_stress_target_Pa"] == pytest.approx(target, rel=1e-12), "expected the target ratio x sigma_pre"
    shear_rows = log[log["stage"] == 3]
    mean = float(shear_rows["normal_stress_Pa"].mean())
    assert abs(mean / target - 1.0) <= MEAN_TOLERANCE, \
        "expected the mean normal stress over the shear within %s of %r Pa, got %r" % (MEAN_TOLERANCE, target, mean)
    assert a["normal_stress_mean_deviation"] == pytest.approx(mean / target - 1.0, rel=1e-9, abs=1e-12), \
        "expected the summary's mean deviation to be the log's"
    tau = [shear_sim.shear_stress([[r["stress_xx_Pa"], 0, r["stress_xz_Pa"]], [0, 0, 0],
                                   [r["stress_zx_Pa"], 0, r["stress_zz_Pa"]]]) for _, r in shear_rows.iterrows()]
    assert tau == pytest.approx(list(shear_rows["shear_stress_Pa"]), rel=1e-9), \
        "expected tau = (s_xz + s_zx) / 2 (the log holds 12 digits)"
