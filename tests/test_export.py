"""Export to the DEM codes (analysis/report/export.py): for a hand-made calibration, each code's
printed value equals the conversion written here from the code's documented convention, and each
line names the code's parameter.  No YADE."""
import math

import pytest

from analysis.cli import main
from analysis.config import params
from analysis.records.calibration import write_calibration
from analysis.records.parameter_set import write_parameter_set
from analysis.report import export

R = 50e-6            # particle radius of params/default.yaml
R_EFF = R / 2.0      # sphere-sphere R*
E_EFF = 2.5e8 / (2.0 * (1.0 - 0.25 ** 2))   # eq (6), equal spheres (the plate has the same E, nu)
F = 1.0e-6           # a target force
FACTOR = 2.0         # simulation.plate_strength_factor: the plate pull-off is 2 F
GAMMA = F / (3.0 * math.pi * R_EFF)          # our JKR gamma, per surface
K = (3.0 * F * E_EFF ** 2 * R_EFF / (2.0 * math.pi ** 3 * R ** 3)) ** (1.0 / 3.0)   # our linear k
K_PLATE = (3.0 * FACTOR * F * E_EFF ** 2 * R / (2.0 * math.pi ** 3 * R ** 3)) ** (1.0 / 3.0)  # R* = R
GAMMA_DMT = F / (4.0 * math.pi * R_EFF)


def calibration():
    def result(law, name, value):
        return {"law": law, "target": "F_test", "target_force_N": F, "parameter_name": name,
                "analytic_parameter": value, "simulated_parameter": value}
    return {"results": [result("jkr", "surface_energy_J_m2", GAMMA), result("linear", "energy_density_J_m3", K),
                        result("dmt", "surface_energy_J_m2", GAMMA_DMT)]}


def rows_for(code, law, **kw):
    return [r for r in export.export_rows(calibration(), params.load(), code, **kw) if r["law"] == law]


def test_lammps_jkr_gamma_is_ours_its_pulloff_3_pi_gamma_R():
    (row,) = rows_for("lammps", "jkr")
    # LAMMPS pair granular jkr: F = 4Ea^3/(3R) - 2 pi a^2 sqrt(4 gamma E/(pi a)), pull-off 3 pi gamma R_eff
    assert row["value"] == pytest.approx(F / (3.0 * math.pi * R_EFF), rel=1e-12)
    assert row["parameter"] == "gamma"
    # its wall (R* = R) carries the plate pull-off 2 F
    assert row["wall_value"] == pytest.approx(FACTOR * F / (3.0 * math.pi * R), rel=1e-9)
    (dmt_row,) = rows_for("lammps", "dmt")
    assert dmt_row["value"] == pytest.approx(F / (4.0 * math.pi * R_EFF), rel=1e-12)
    assert dmt_row["wall_value"] == pytest.approx(FACTOR * F / (4.0 * math.pi * R), rel=1e-9)


def test_edem_surface_energy_is_not_doubled():
    (row,) = rows_for("edem", "jkr")
    # EDEM's eqs (4)-(5) peak at 3 pi gamma R*: the printed 1.5 pi gamma R* (eq 8) would give 2 GAMMA
    assert row["value"] == pytest.approx(GAMMA, rel=1e-12) and row["parameter"] == "Surface Energy"
    (lin,) = rows_for("edem", "linear")
    assert lin["value"] == pytest.approx(K, rel=1e-12) and lin["wall_value"] == pytest.approx(K_PLATE, rel=1e-9)


def test_liggghts_sjkr2_and_sjkr_areas():
    rows = {r["model"].split()[-1]: r for r in rows_for("liggghts", "linear")}
    # sjkr2: A = 2 pi delta (2R*) = pi (2 R delta) for equal spheres; on a wall LIGGGHTS 3.8 gives eq (10)'s area
    # too (measured in tests/test_export_peers.py), so the plate k
    assert rows["sjkr2"]["value"] == pytest.approx(K, rel=1e-12)
    assert rows["sjkr2"]["wall_value"] == pytest.approx(K_PLATE, rel=1e-9)
    # sjkr: the intersection circle pi (R delta - delta^2/4) ~ pi R delta for equal spheres: twice the k
    assert rows["sjkr"]["value"] == pytest.approx(2.0 * K, rel=1e-3)   # delta^2 term: a little above 2K
    assert all(r["parameter"] == "cohesionEnergyDensity" for r in rows.values())


def test_yade_mindlin_gamma_is_dmt_with_facet_radius():
    rows = rows_for("yade", "jkr")
    mindlin = [r for r in rows if r["parameter"] == "gamma"][0]
    assert mindlin["value"] == pytest.approx(F / (4.0 * math.pi * R_EFF), rel=1e-12)   # 3/4 of GAMMA
    assert mindlin["wall_value"] == pytest.approx(FACTOR * F / (4.0 * math.pi * 2.0 * R / 3.0), rel=1e-9)
    own = [r for r in rows if r["parameter"] == "jkr.surface_energy_J_m2"][0]
    assert own["value"] == pytest.approx(GAMMA, rel=1e-12)


def test_each_line_names_the_parameter_and_warnings():
    for code, name in (("edem", "Surface Energy"), ("lammps", "gamma"), ("liggghts", "cohesionEnergyDensity"),
                       ("yade", "gamma")):
        lines = export.format_rows(export.export_rows(calibration(), params.load(), code))
        values = [ln for ln in lines if "(particle-particle)" in ln]
        assert values and any(ln.strip().startswith(name + " = ") for ln in values), (code, values)
    rows = rows_for("edem", "linear", material_modulus_Pa=6.3e10)
    k_real = K * ((6.3e10 / 2.5e8) ** (2.0 / 3.0))      # k ~ E*^(2/3)
    assert any("softened E" in w and ("%.4g" % k_real) in w for w in rows[0]["warnings"]), rows[0]["warnings"]
    jk = rows_for("edem", "jkr", material_modulus_Pa=6.3e10)
    assert any("Tabor parameter" in w for w in jk[0]["warnings"])


def test_preload_limited_warning():
    p = params.load(overrides=["simulation.preload_value=0.5"])
    (row,) = [r for r in export.export_rows(calibration(), p, "edem") if r["law"] == "linear"]
    assert any(w.startswith("preload-limited k") for w in row["warnings"])


def test_cli_export(tmp_path, capsys):
    path = tmp_path / "calibration.json"
    write_calibration(calibration(), str(path))
    assert main(["export", "--code", "lammps", "--results-dir", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "gamma = %.6g J/m2" % GAMMA in text
    assert main(["export", "--code", "edem", "--calibration", str(tmp_path / "none.json")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_cli_export_takes_the_material_of_the_calibrations_results_folder(tmp_path, capsys):
    """Without --params, export uses the parameter file the results folder was made from (its
    parameter_set.json), not the glass beads: the softened-E warning names that file's E."""
    yaml_path = tmp_path / "other.yaml"
    yaml_path.write_text("extends: %s\nparticle:\n  youngs_modulus_Pa: {value: 5.0e+7, unit: Pa, source: measured}\n"
                         % params.DEFAULT_PARAMS)
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    write_parameter_set(str(tmp_path), {"params_file": str(yaml_path)})
    assert main(["export", "--code", "edem", "--calibration", str(tmp_path / "calibration.json")]) == 0
    text = capsys.readouterr().out
    assert "parameters %s" % yaml_path in text, "expected the folder's parameter file %s in: %s" % (yaml_path, text)
    assert "E = 5e+07 Pa" in text, "expected the softened-E warning with that file's E = 5e+07 Pa in: %s" % text


def test_bond_number_by_hand():
    """Bo = F / ((4/3) pi R^3 rho g): F = 1e-6 N, R = 5e-5 m, rho = 2500, g = 9.81: m g = 1.2841e-8 N,
    Bo = 77.87; the same F on a particle of radius 6.25e-5 m: ratio (6.25/5)^3 = 1.953."""
    from analysis.physics import targets
    b = targets.bond_check(1e-6, 5e-5, 6.25e-5, 2500.0, 9.81)
    w = 4.0 / 3.0 * math.pi * 5e-5 ** 3 * 2500.0 * 9.81
    assert b["dem"] == pytest.approx(1e-6 / w, rel=1e-12), "Bo = F / m g = %.6g expected" % (1e-6 / w)
    assert b["ratio"] == pytest.approx(1.25 ** 3, rel=1e-12) and not b["mismatch"], \
        "ratio (6.25/5)^3 = 1.953, within 10x expected; got %s" % b
    assert targets.bond_check(1e-6, 6e-3, 6e-6, 2500.0)["mismatch"], "a ratio of 1e-9 is a mismatch"


def test_export_warns_when_the_dem_particle_is_far_larger_than_the_powders(tmp_path, capsys):
    """The issue's case: a DEM radius of 6e-3 m for d_sv = 12 um: Bo ratio (6e-6 / 6e-3)^3 = 1e-9."""
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    cal = str(tmp_path / "calibration.json")
    assert main(["export", "--code", "edem", "--calibration", cal]) == 0
    text = capsys.readouterr().out
    assert "Bond number at" in text and "Warning: the DEM particle's Bond number" not in text, \
        "the beads (R = 50 um, d_sv / 2 = 62.5 um): the Bond numbers printed, no warning expected:\\n%s" % text
    assert main(["export", "--code", "edem", "--calibration", cal, "--set", "particle.radius_m=6e-3",
                 "--set", "material.sauter_diameter_m=12e-6"]) == 0
    text = capsys.readouterr().out
    assert "Warning: the DEM particle's Bond number is 1e-09 x the real particle's" in text, \
        "ratio (6e-6 / 6e-3)^3 = 1e-09 expected in the warning:\\n%s" % text
