"""The export prints the bulk-corrected values beside the pair ones when the results folder holds a
bulk calibration (python -m analysis bulk; docs/physics.md#bulk-tensile-test).  Reference: the
hand-made calibration of tests/test_export.py (R = 50 um, equal spheres: R* = R/2) and a bulk
record whose pair force is 1e-5 N: JKR gamma = F / (3 pi R*), DMT gamma = F / (4 pi R*), by hand."""
import json
import math
import os

import pytest

from analysis.bulk_study import law_values
from analysis.cli import main
from analysis.config import params
from analysis.records.calibration import write_calibration
from test_export import R, calibration

F_BULK = 1.0e-5


def _bulk_record(folder, converged=True):
    p = params.load()
    os.makedirs(os.path.join(folder, "bulk"), exist_ok=True)
    rec = {"pair_force_N": F_BULK, "converged": converged, "correction_factor": F_BULK / 1.07e-6,
           "law_values": law_values(p, F_BULK), "law_values_seed_min": law_values(p, 0.9 * F_BULK),
           "law_values_seed_max": law_values(p, 1.1 * F_BULK)}
    with open(os.path.join(folder, "bulk", "bulk_calibration.json"), "w") as fh:
        json.dump(rec, fh)


def test_export_json_carries_the_bulk_corrected_rows(tmp_path, capsys):
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    _bulk_record(str(tmp_path))
    assert main(["export", "--code", "lammps", "--calibration", str(tmp_path / "calibration.json"), "--json"]) == 0
    rows = [r for r in json.loads(capsys.readouterr().out) if r["target"] == "F_bulk"]
    by_law = {r["law"]: r for r in rows}
    jkr = F_BULK / (3 * math.pi * R / 2)
    dmt = F_BULK / (4 * math.pi * R / 2)
    assert by_law["jkr"]["ours"] == pytest.approx(jkr, rel=1e-12), "expected JKR gamma %r for F_bulk" % jkr
    assert by_law["dmt"]["ours"] == pytest.approx(dmt, rel=1e-12), "expected DMT gamma %r for F_bulk" % dmt
    assert by_law["jkr"]["target_force_N"] == F_BULK, "expected the row's target force to be F_bulk"
    lo, hi = by_law["jkr"]["bulk_band"]
    assert lo == pytest.approx(0.9 * jkr, rel=1e-12) and hi == pytest.approx(1.1 * jkr, rel=1e-12), \
        "expected the seed range 0.9-1.1 x the value, got %r" % ((lo, hi),)


def test_export_text_says_which_value_reproduces_which_measurement(tmp_path, capsys):
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    assert main(["export", "--code", "edem", "--calibration", str(tmp_path / "calibration.json")]) == 0
    assert "Bulk-corrected values: none in this results folder" in capsys.readouterr().out, \
        "expected the export to say how to get bulk-corrected values"
    _bulk_record(str(tmp_path), converged=False)
    assert main(["export", "--code", "edem", "--calibration", str(tmp_path / "calibration.json")]) == 0
    out = capsys.readouterr().out
    assert "target F_bulk = 1e-05 N" in out and "NOT converged" in out, "expected F_bulk and the warning, got %s" % out
    assert "reproduce the measured strength itself" in out, "expected the sentence on what each value reproduces"
