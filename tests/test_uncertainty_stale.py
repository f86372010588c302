"""A results folder's uncertainty record is used only when it was made from the current parameter
file (analysis.records.uncertainty_record.read_current): the record says what it was made from
(``made_from``: the parameter set's hash, the values the propagation reads, the sd / interval);
a record an earlier file left (one that lost its sd, changed one, or changed a value) is ignored
by the report and by read_band (what the export reads) with one warning line naming the file.
No YADE: the records are made by ``python -m analysis uncertainty``."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))

from test_reduce import write_run  # noqa: E402
from test_uncertainty import write  # noqa: E402 - a parameter file with a material block of its own

from analysis.cli import main  # noqa: E402
from analysis.config import params  # noqa: E402
from analysis.findings import uncertainty as unc  # noqa: E402
from analysis.records import reduce  # noqa: E402
from analysis.records.parameter_set import read_parameter_set  # noqa: E402
from analysis.report import build  # noqa: E402
from analysis.report.from_results import convergence_findings  # noqa: E402

WITH_SD = "cohesion_Pa: {value: 75.0, unit: Pa, source: table1, sd: 7.5}\n"
NO_SD = "cohesion_Pa: {value: 75.0, unit: Pa, source: table1}\n"
OTHER_SD = "cohesion_Pa: {value: 75.0, unit: Pa, source: table1, sd: 5.0}\n"
OTHER_VALUE = "cohesion_Pa: {value: 80.0, unit: Pa, source: table1, sd: 7.5}\n"
#: A JKR calibration result at target F_vdW1, for the Summary's band bullet.
CAL = {"tolerance": 1e-3, "failures": [], "results": [
    {"law": "jkr", "target": "F_vdW1", "target_force_N": 5.4e-7, "parameter_name": "surface_energy_J_m2",
     "simulated_parameter": 0.01434, "uncertainty": 1e-10, "analytic_parameter": 0.01434,
     "simulated_force_N": 5.4e-7, "relative_error": 1e-5, "sensitivity_dlnF_dlnp": 1.0, "runs": ["a"]}]}


def _record(tmp_path, capsys, extra=()):
    """A results folder whose uncertainty.json was made from the file WITH_SD; (folder, file)."""
    f = write(tmp_path, WITH_SD, "with_sd.yaml")
    res = str(tmp_path / "res")
    assert main(["uncertainty", "--params", f, "--samples", "200", "--results-dir", res] + list(extra)) == 0
    capsys.readouterr()
    return res, f


def _warnings(err):
    return [ln for ln in err.splitlines() if ln.startswith("Warning: ")]


def test_a_fresh_record_is_read_and_says_what_it_was_made_from(tmp_path, capsys):
    res, f = _record(tmp_path, capsys)
    p = params.load(f)
    made = json.loads(open(os.path.join(res, "uncertainty.json")).read())["made_from"]
    assert made["inputs"] == {"material.cohesion_Pa": ["normal", 7.5]}, \
        "made_from.inputs: the file's sd 7.5 of C as normal; got %r" % made["inputs"]
    assert made["values"]["material.cohesion_Pa"] == 75.0, "made_from.values: C = 75 Pa; got %r" % made["values"]
    assert made["parameter_set_hash"] == read_parameter_set(res)["hash"], \
        "made_from's hash is the folder's parameter set %s; got %s" % (read_parameter_set(res)["hash"],
                                                                      made["parameter_set_hash"])
    band = unc.read_band(res, p)
    assert band is not None and band == unc.read_band(res), "the current file's record gives its band"
    assert _warnings(capsys.readouterr().err) == [], "no warning for a record of the current file"


def test_a_record_of_a_file_that_lost_its_sd_is_ignored_with_one_warning(tmp_path, capsys):
    res, _ = _record(tmp_path, capsys)
    p = params.load(write(tmp_path, NO_SD, "no_sd.yaml"))
    assert unc.read_band(res, p) is None, "a record made with C's sd, read with a file without it: no band"
    warn = _warnings(capsys.readouterr().err)
    path = os.path.join(res, "uncertainty.json")
    assert len(warn) == 1 and warn[0].startswith("Warning: %s is ignored" % path) \
        and "gives no sd / interval now" in warn[0], \
        "expected one warning line naming %s and saying the file gives no sd / interval; got %s" % (path, warn)


def test_a_changed_sd_or_value_makes_the_record_stale(tmp_path, capsys):
    res, _ = _record(tmp_path, capsys)
    for name, text, why in (("other_sd.yaml", OTHER_SD, "the sd / interval of material.cohesion_Pa differ"),
                            ("other_value.yaml", OTHER_VALUE, "made with other values of material.cohesion_Pa")):
        assert unc.read_band(res, params.load(write(tmp_path, text, name))) is None, "%s: no band" % name
        warn = _warnings(capsys.readouterr().err)
        assert len(warn) == 1 and why in warn[0], "%s: expected one warning saying %r; got %s" % (name, why, warn)


def test_a_record_that_does_not_say_what_it_was_made_from_is_ignored(tmp_path, capsys):
    res, f = _record(tmp_path, capsys)
    path = os.path.join(res, "uncertainty.json")
    record = json.loads(open(path).read())
    del record["made_from"]
    with open(path, "w") as fh:
        json.dump(record, fh)
    assert unc.read_band(res, params.load(f)) is None, "a record of an earlier version, without made_from: no band"
    warn = _warnings(capsys.readouterr().err)
    assert len(warn) == 1 and "does not say which inputs" in warn[0], "one warning saying why; got %s" % warn


def test_a_record_made_with_a_porosity_range_belongs_to_its_file(tmp_path, capsys):
    res, f = _record(tmp_path, capsys, ["--porosity-range", "0.36", "0.40"])
    assert unc.read_band(res, params.load(f)) is not None, \
        "--porosity-range overrides the porosity's distribution for this run only: the record is the file's"
    assert _warnings(capsys.readouterr().err) == [], "no warning"


def _report(res, p):
    runs = os.path.join(res, "runs")
    write_run(runs, "jkr_g0.05_dt0.02", "jkr", parameter=0.05, dt_fraction=0.02)
    df = reduce.reduce_runs(runs)
    return build.build_markdown(res, df, CAL, convergence_findings(df, 1e-2), {}, p, runs_dir=runs)


def test_the_report_shows_the_band_of_a_fresh_record_and_ignores_a_stale_one(tmp_path, capsys):
    res, f = _record(tmp_path, capsys)
    fresh = _report(res, params.load(f))
    assert "**γ = 0.01434 J/m², band p2.5–p97.5 = " in fresh, "the current record's band in the Summary"
    assert _warnings(capsys.readouterr().err) == [], "no warning for the current record"
    stale = _report(res, params.load(write(tmp_path, NO_SD, "no_sd.yaml")))
    assert "band p2.5–p97.5" not in stale and "**γ = 0.01434 J/m²**" in stale, \
        "a stale record: the Summary shows the value without a band"
    warn = _warnings(capsys.readouterr().err)
    assert len(warn) == 1 and os.path.join(res, "uncertainty.json") in warn[0], \
        "the report warns once, naming the file; got %s" % warn
