"""The exported LAMMPS and LIGGGHTS blocks run in the codes themselves (analysis/report/peers.py):
on the two-sphere pull-off and the sphere-wall pull-off each code's most tensile force is the
target within 1e-4 (reference: the hand-made calibration of tests/test_export.py, target 1e-6 N,
plate 2e-6 N).  Skipped, with the install command, where the code is not installed; .ci/run
installs both."""
import shutil

import pytest

from analysis.cli import main
from analysis.config import params
from analysis.records.calibration import write_calibration
from analysis.report import export, peers
from test_export import F, FACTOR, calibration

needs_lammps = pytest.mark.skipif(peers.executable("lammps") is None, reason=peers.install_hint("lammps"))
needs_liggghts = pytest.mark.skipif(peers.executable("liggghts") is None, reason=peers.install_hint("liggghts"))


def _rows(code, law):
    return [r for r in export.export_rows(calibration(), params.load(), code) if r["law"] == law]


def _check(row, scenes):
    results = peers.verify(row, params.load())
    assert [v["scene"] for v in results] == scenes
    for v in results:
        expected = F if v["scene"] == "sphere-sphere" else FACTOR * F
        assert v["target_N"] == pytest.approx(expected, rel=1e-9)
        assert abs(v["force_N"] / expected - 1.0) < 1e-4, "%s %s %s: %.8g N, expected %.8g N within 1e-4" % (
            row["code"], row["model"], v["scene"], v["force_N"], expected)


@needs_lammps
@pytest.mark.parametrize("law", ["jkr", "dmt"])
def test_lammps_reproduces_the_target(law):
    (row,) = _rows("lammps", law)
    _check(row, ["sphere-sphere", "sphere-wall"])


@needs_liggghts
def test_liggghts_sjkr2_and_sjkr_reproduce_the_target():
    rows = {r["model"].split()[-1]: r for r in _rows("liggghts", "linear")}
    _check(rows["sjkr2"], ["sphere-sphere", "sphere-wall"])
    _check(rows["sjkr"], ["sphere-sphere"])      # sjkr: no documented wall area, no wall line


@needs_liggghts
def test_liggghts_thornton_ning_reproduces_the_jkr_target():
    """LIGGGHTS's JKR-like model is the normal model thornton_ning (surfaceEnergy = 2 gamma, the work of
    adhesion): F = 3 pi gamma R* = 1e-6 N sphere-sphere, the plate's 2e-6 N on the wall, within 1e-4."""
    (row,) = _rows("liggghts", "jkr")
    assert row["model"].endswith("thornton_ning")
    _check(row, ["sphere-sphere", "sphere-wall"])


def test_block_names_target_time_step_and_wall():
    cal = calibration()
    for r in cal["results"]:
        r.update({"constant_speed_plate_speed_m_s": 0.05, "constant_speed_tolerance": 0.01,
                  "constant_speed_dt_s": 1.25e-8, "constant_speed_dt_fraction": 0.3})
    (row,) = [r for r in export.export_rows(cal, params.load(), "lammps") if r["law"] == "jkr"]
    text = "\n".join(peers.block(row, params.load()))
    assert "dt <= 1.25e-08 s (0.3 of the Rayleigh step)" in text and "plane speed 0.05 m/s" in text
    assert "target F_test = 1e-06 N" in text and "recommended target: F_vdW1" in text
    # LAMMPS needs a tangential model; JKR's touch flag needs a history one
    assert "tangential mindlin" in text and "fix peer_wall all wall/gran granular jkr" in text


def test_verify_without_the_code_says_how_to_install_and_exits_2(tmp_path, capsys, monkeypatch):
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    monkeypatch.setattr(peers, "executable", lambda code: None)
    assert main(["export", "--code", "lammps", "--calibration", str(tmp_path / "calibration.json"),
                 "--verify"]) == 2
    assert "apt-get install -y lammps" in capsys.readouterr().err


@needs_lammps
def test_cli_verify_prints_the_relative_difference(tmp_path, capsys):
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    assert main(["export", "--code", "lammps", "--calibration", str(tmp_path / "calibration.json"),
                 "--verify"]) == 0
    lines = [x for x in capsys.readouterr().out.splitlines() if x.startswith("verify LAMMPS")]
    assert len(lines) == 4, "jkr and dmt, sphere-sphere and sphere-wall: 4 lines, got %r" % lines
    assert all(abs(float(x.rsplit(" ", 1)[1])) < 1e-4 and "pass within 0.0001" in x for x in lines), lines
