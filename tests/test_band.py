"""The band beside the calibrated value (issue 17, section 1): the report's Summary and
Calibration lines for a hand-made band, the bracketing in its own column, the band record of a
results folder (analysis.findings.uncertainty.read_band), ``uncertainty --results-dir`` under the
folder's parameter-set identity, the distribution line of each input and the p50 warning.  No YADE."""
import json
import math

from analysis.cli import main
from analysis.config import params
from analysis.findings import uncertainty as unc
from analysis.report import sections
from test_uncertainty import write   # the parameter file with a material block of its own

#: A hand-made calibration result and band: the issue's fine pigment numbers.
CAL = {"tolerance": 1e-3, "results": [
    {"law": "jkr", "target": "F_vdW1", "target_force_N": 5.4e-7, "parameter_name": "surface_energy_J_m2",
     "simulated_parameter": 0.01434, "uncertainty": 1e-10, "analytic_parameter": 0.01434,
     "simulated_force_N": 5.4e-7, "relative_error": 1e-5, "sensitivity_dlnF_dlnp": 1.0, "runs": ["a"]},
    {"law": "linear", "target": "user", "target_force_N": 1e-7, "parameter_name": "energy_density_J_m3",
     "simulated_parameter": 3.0e5, "uncertainty": 20.0, "analytic_parameter": 3.0e5,
     "simulated_force_N": 1e-7, "relative_error": 1e-5, "sensitivity_dlnF_dlnp": 3.0, "runs": ["b"]}],
    "failures": []}
BAND = {"jkr": {"F_vdW1": (0.0087, 0.0143, 0.0228)}}
NO_SEED = {"runs": [], "weight_N": None}


def test_summary_shows_the_band_beside_the_value_and_names_the_bracketing():
    lines = sections.summary(CAL, {}, 1e-2, NO_SEED, 5e7, 3e-6, paper=False, band=BAND)
    want = ("- JKR, target F_vdW1 = 5.4e-07 N: **γ = 0.01434 J/m², band p2.5–p97.5 = 0.0087–0.0228 (p50 0.0143)** "
            "(bracketing 1e-10; analytic 0.01434).")
    assert want in lines, "expected the bullet %r in the summary, got %s" % (want, lines)
    linear = [ln for ln in lines if ln.startswith("- Linear")]
    assert linear and "band" not in linear[0] and "(bracketing 20; analytic 3e+05)" in linear[0], \
        "a result without a band (target 'user') shows no band and 'bracketing 20': %s" % linear
    assert not any("±" in ln for ln in lines), "no ± in the summary (the bracketing is named): %s" % lines


def test_calibration_table_has_a_bracketing_column_and_the_band_column_only_with_a_band():
    md = "\n".join(sections.calibration(CAL, 3e-6, "r/calibration.json", paper=False, band=BAND))
    header = [ln for ln in md.splitlines() if ln.startswith("| law")][0]
    cells = [c.strip() for c in header.strip("|").split("|")]
    assert cells[5:8] == ["calibrated", "bracketing", "band from the inputs"], \
        "expected columns calibrated, bracketing, band from the inputs; got %s" % cells
    row = [ln for ln in md.splitlines() if ln.startswith("| jkr")][0]
    rc = [c.strip() for c in row.strip("|").split("|")]
    assert rc[5:8] == ["0.01434", "1e-10", "p2.5–p97.5 = 0.0087–0.0228 (p50 0.0143)"], \
        "expected 0.01434 | 1e-10 | p2.5–p97.5 = 0.0087–0.0228 (p50 0.0143), got %s" % rc[5:8]
    assert ("- JKR, target F_vdW1 (5.4e-07 N): calibrated γ = 0.01434 J/m², band p2.5–p97.5 = 0.0087–0.0228 "
            "(p50 0.0143) (bracketing 1e-10; analytic 0.01434).") in md, "the calibration bullet with its band"
    assert "±" not in md, "no ± in the calibration section"
    plain = "\n".join(sections.calibration(CAL, 3e-6, "r/calibration.json", paper=False))
    header = [ln for ln in plain.splitlines() if ln.startswith("| law")][0]
    assert "| bracketing |" in header and "band" not in header, \
        "without a band: a bracketing column and no band column, got %s" % header


def test_read_band_of_a_results_folder_and_dmt_from_the_force(tmp_path, capsys):
    f = write(tmp_path, "cohesion_Pa: {value: 75.0, unit: Pa, source: table1, sd: 7.5}\n")
    res = tmp_path / "res"
    assert main(["uncertainty", "--params", f, "--samples", "300", "--results-dir", str(res)]) == 0
    band = unc.read_band(str(res))
    data = json.loads((res / "uncertainty.json").read_text())
    g = data["percentiles"]["gamma_F_vdW1_J_m2"]
    assert band["jkr"]["F_vdW1"] == (g[0], g[2], g[4]), \
        "jkr F_vdW1 band = (p2.5, p50, p97.5) of gamma = %s, got %s" % ((g[0], g[2], g[4]), band["jkr"]["F_vdW1"])
    for got, jkr_gamma in zip(band["dmt"]["F_vdW1"], band["jkr"]["F_vdW1"]):
        # 3 pi gamma_jkr R* = F = 4 pi gamma_dmt R*: gamma_dmt = 3/4 gamma_jkr
        assert math.isclose(got, 0.75 * jkr_gamma, rel_tol=1e-12), "dmt band %g = 0.75 x jkr %g" % (got, jkr_gamma)
    assert unc.read_band(str(tmp_path / "empty")) is None, "a folder without uncertainty.json has no band"


def test_results_dir_is_claimed_and_another_parameter_set_refused(tmp_path, capsys):
    f1 = write(tmp_path, "cohesion_Pa: {value: 75.0, unit: Pa, source: table1, sd: 7.5}\n", "a.yaml")
    f2 = write(tmp_path, "cohesion_Pa: {value: 90.0, unit: Pa, source: table1, sd: 7.5}\n", "b.yaml")
    res = tmp_path / "res"
    assert main(["uncertainty", "--params", f1, "--samples", "200", "--results-dir", str(res)]) == 0
    assert (res / "parameter_set.json").exists() and (res / "uncertainty.json").exists() \
        and (res / "uncertainty.png").exists(), "the record, its figure and the folder's parameter set in --results-dir"
    before = (res / "uncertainty.json").read_text()
    capsys.readouterr()
    assert main(["uncertainty", "--params", f2, "--samples", "200", "--results-dir", str(res)]) == 2, \
        "another parameter set's folder: exit 2"
    err = capsys.readouterr().err
    assert "holds the runs of parameter set" in err and "material.cohesion_Pa" in err, \
        "expected the one-line refusal naming material.cohesion_Pa, got %r" % err
    assert (res / "uncertainty.json").read_text() == before, "the refused call writes nothing"
    assert main(["uncertainty", "--params", f2, "--samples", "200", "--results-dir", str(res),
                 "--force-new-parameter-set"]) == 0, "--force-new-parameter-set replaces the folder's set"


def test_distribution_lines_and_the_p50_warning_of_an_asymmetric_interval(tmp_path, capsys):
    # A uniform on [6e-20, 1.4e-19] has its median at 1e-19, 25 % above the value 8e-20: F_vdW,2 = A r / (12 z0^2)
    # and its gamma move by the same +25 %.
    f = write(tmp_path, "hamaker_constant_J: {value: 8.0e-20, unit: J, source: assumed, interval: [6.0e-20, 1.4e-19]}\n"
                        "cohesion_Pa: {value: 75.0, unit: Pa, source: table1, sd: 7.5}\n")
    assert main(["uncertainty", "--params", f, "--samples", "2000", "--results-dir", str(tmp_path / "r")]) == 0
    text = capsys.readouterr().out
    want = ("A (material.hamaker_constant_J): uniform on [6e-20, 1.4e-19] (an interval is sampled as uniform); "
            "ASYMMETRIC: its midpoint 1e-19 is +25.0 % from the file's value 8e-20")
    assert want in text, "expected the distribution line %r in:\n%s" % (want, text)
    assert "C (material.cohesion_Pa): normal, mean 75 (the file's value), sd 7.5" in text, "the normal's line"
    warn = [ln for ln in text.splitlines() if ln.startswith("Warning: ")]
    assert len(warn) == 2 and all(" F_vdW2: p50 = " in w for w in warn), \
        "expected one warning for jkr F_vdW2 and one for linear F_vdW2 (the moved A), got %s" % warn
    assert "by +2" in [w for w in warn if w.startswith("Warning: jkr")][0], \
        "gamma's p50 about +25 %% from the analytic value: %s" % warn
    assert "from the analytic " in warn[0], \
        "without calibration.json the p50 is compared with the analytic value: %s" % warn


def test_no_warning_where_the_p50_stays_within_the_bracketing_or_the_noise():
    result = {"samples": 1000, "dropped": 0, "band": {"jkr": {"F_vdW1": (0.9, 1.0 + 5e-4, 1.1)}},
              "percentiles": {"gamma_F_vdW1_J_m2": [0.9, 0.95, 1.0 + 5e-4, 1.05, 1.1]}}
    # noise = 3 sqrt(pi/2) (1.05 - 0.95) / 2 / sqrt(1000) = 5.95e-3 > the 5e-4 shift
    rows = [{"law": "jkr", "target": "F_vdW1", "value": 1.0, "bracketing": 1e-10}]
    assert unc.median_warnings(result, rows) == [], "a shift of 5e-4 is within the noise 5.95e-3: no warning"
    result["band"]["jkr"]["F_vdW1"] = (0.9, 1.02, 1.1)
    result["percentiles"]["gamma_F_vdW1_J_m2"][2] = 1.02
    warn = unc.median_warnings(result, rows)
    assert len(warn) == 1 and "p50 = 1.02 differs from the calibrated 1 by +2 %" in warn[0], \
        "a shift of 2e-2 > noise 5.95e-3 and bracketing 1e-10: one warning, got %s" % warn


def test_curvature_radius_line_when_d_sv_has_an_sd_and_r_none(tmp_path):
    p = params.load(write(tmp_path, "sauter_diameter_m: {value: 50.0e-6, unit: m, source: table1, sd: 2.0e-6}\n"))
    lines = unc.distribution_lines(p, unc.distributions(p))
    assert any(ln.startswith("r (material.curvature_radius_m) = ") and "does not reach F_vdW,2" in ln
               for ln in lines), "expected the line saying d_sv's sd does not reach F_vdW,2, got %s" % lines


def test_calibration_section_lists_the_p50_warnings_with_the_band():
    warning = "Warning: jkr F_vdW1: p50 = 0.0143 differs from the calibrated 0.01434 by -0.28 %"
    md = sections.calibration(CAL, 3e-6, "r/calibration.json", paper=False, band=BAND, band_warnings=[warning])
    assert "- %s." % warning in md, "expected the bullet '- %s.' in the calibration section" % warning
    md = sections.calibration(CAL, 3e-6, "r/calibration.json", paper=False, band_warnings=[warning])
    assert not any(ln.startswith("- Warning") for ln in md), "no band, no warning bullet: %s" % md


def test_export_prints_the_band_beside_each_value(tmp_path, capsys):
    """export reads the calibration's results folder's uncertainty record: the band of our
    parameter beside the value (read_band's p2.5, p50, p97.5), in the text and in --json."""
    from analysis.records.calibration import write_calibration
    f = write(tmp_path, "cohesion_Pa: {value: 75.0, unit: Pa, source: table1, sd: 7.5}\n")
    res = tmp_path / "res"
    assert main(["uncertainty", "--params", f, "--samples", "300", "--results-dir", str(res)]) == 0
    write_calibration(CAL, str(res / "calibration.json"))
    capsys.readouterr()
    band = unc.read_band(str(res))["jkr"]["F_vdW1"]
    assert main(["export", "--code", "lammps", "--params", f, "--calibration", str(res / "calibration.json")]) == 0
    text = capsys.readouterr().out
    expected = "Band of our jkr F_vdW1 value 0.01434 (from the inputs' uncertainty): %s" % sections.band_text(band)
    assert expected in text, "expected %r in the export, got:\n%s" % (expected, text)
    assert main(["export", "--code", "lammps", "--params", f, "--calibration", str(res / "calibration.json"),
                 "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    jkr = [r for r in rows if r["law"] == "jkr" and r["target"] == "F_vdW1"]
    assert jkr and all(tuple(r["band"]) == tuple(band) for r in jkr), "--json rows carry band %s" % (band,)
    empty = tmp_path / "nounc"
    empty.mkdir()
    write_calibration(CAL, str(empty / "calibration.json"))
    assert main(["export", "--code", "edem", "--params", f, "--calibration", str(empty / "calibration.json")]) == 0
    assert "Band: none in this results folder" in capsys.readouterr().out, "without a record: say how to get one"
