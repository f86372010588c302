"""Runners, calibration and the quick study end to end (YADE runs as subprocesses).

- the in-process runner and yade-batch give identical tables on a small sweep;
- a finished run is skipped on the next call (a killed study resumes), --force reruns it;
- calibration round trip: calibrate to a force, simulate with the result, recover the force;
- the ``quick`` profile end to end: runs, reduce, calibrate, figures and report exist and the
  report contains the calibrated values.
"""
import io
import json
import math
import os
import subprocess
import textwrap

import pytest

from analysis.run import calibrate
from analysis.config import params
from analysis.records import reduce, summaries
from analysis.run import runner
from analysis import study
from analysis.config import sweep

pytestmark = pytest.mark.yade

SMALL_SWEEP = """
sweeps:
  small:
    set: {simulation.law: jkr, simulation.dt_fraction: 0.4}
    grid:
      simulation.protocol: [kinematic, pulloff]
      jkr.surface_energy_J_m2: [0.01, 1.0]
  lin:
    set: {simulation.law: linear, simulation.protocol: kinematic, simulation.dt_fraction: 0.4}
    grid: {linear.energy_density_J_m3: [3.0e+5]}
"""


@pytest.fixture(scope="module")
def small_params(tmp_path_factory):
    d = tmp_path_factory.mktemp("small")
    path = d / "small.yaml"
    path.write_text("extends: %s\nprofile: small\n%s" % (params.DEFAULT_PARAMS, textwrap.dedent(SMALL_SWEEP)))
    p = params.load(str(path))
    p.sweeps = {k: v for k, v in p.sweeps.items() if k in ("small", "lin")}
    return p


def _peaks(runs_dir):
    df = reduce.reduce_runs(str(runs_dir))
    return {r.run_id: (r.outcome, r.peak_tensile_force_N, r.steps) for r in df.itertuples()}, df


def test_inprocess_and_yade_batch_give_identical_tables(small_params, tmp_path):
    runs = sweep.expand(small_params)
    assert len(runs) == 5
    a, b = tmp_path / "inprocess", tmp_path / "yade-batch"
    log = io.StringIO()
    res_a, _ = runner.run(small_params, runs, str(a), jobs=2, mode="inprocess", stream=log)
    res_b, _ = runner.run(small_params, runs, str(b), jobs=2, mode="yade-batch", stream=log)
    assert len(res_a) == len(res_b) == 5, log.getvalue()
    peaks_a, df_a = _peaks(a)
    peaks_b, df_b = _peaks(b)
    assert set(peaks_a) == {r.run_id for r in runs}, "in-process runner: expected one summary per run"
    assert peaks_a == peaks_b, "yade-batch and the in-process runner must give identical results"
    assert (df_a["status"] == "ok").all() and (df_a["outcome"] == "pulled-off").all(), df_a[["run_id", "status", "outcome"]]
    # and the runs are right: the JKR ones at 3 pi gamma R* within 1e-4
    for r in df_a.itertuples():
        if r.law == "jkr":
            expected = 3 * math.pi * r.parameter * 25e-6
            assert r.peak_tensile_force_N == pytest.approx(expected, rel=1e-4), \
                "%s: expected 3 pi gamma R* = %.6g N" % (r.run_id, expected)


def test_resume_skips_finished_runs_and_force_reruns(small_params, tmp_path):
    runs = sweep.expand(small_params, names=["lin"])
    d = str(tmp_path / "runs")
    log = io.StringIO()
    made, skipped = runner.run(small_params, runs, d, jobs=1, stream=log)
    assert (len(made), skipped) == (1, 0)
    made, skipped = runner.run(small_params, runs, d, jobs=1, stream=log)
    assert (len(made), skipped) == (0, 1), "a run whose summary exists must be skipped"
    # a summary made from other parameters is not taken as done, and not overwritten (refused)
    # unless the caller replaces the parameter set (--force-new-parameter-set)
    path = runner.summary_path(d, runs[0].run_id)
    s = summaries.read_summary(path)
    s["params"]["particle.radius_m"] = 1.0
    summaries.write_summary(d, runs[0].run_id, s)
    assert not runner.is_done(d, runs[0].run_id, small_params.with_overrides(list(runs[0].overrides.items())))
    before = open(path, "rb").read()
    with pytest.raises(runner.RunnerError, match="made from other parameters"):
        runner.run(small_params, runs, d, jobs=1, stream=log)
    assert open(path, "rb").read() == before, "a summary from other parameters must not be overwritten"
    made, skipped = runner.run(small_params, runs, d, jobs=1, stream=log, new_parameter_set=True)
    assert (len(made), skipped) == (1, 0), "--force-new-parameter-set must remake it"
    made, skipped = runner.run(small_params, runs, d, jobs=1, force=True, stream=log)
    assert (len(made), skipped) == (1, 0), "--force must rerun"


def test_calibration_round_trip(tmp_path):
    p = params.load(overrides=["simulation.dt_fraction=0.4"])
    target = 3.0e-6
    tol = 1e-4
    log = io.StringIO()
    data = calibrate.calibrate(p, str(tmp_path / "cal"), laws=("jkr", "linear"), targets={"user": target},
                               tolerance=tol, jobs=2, stream=log)
    assert not data["failures"], data["failures"]
    assert {r["law"] for r in data["results"]} == {"jkr", "linear"}
    for r in data["results"]:
        # simulate again with the calibrated parameter: the force must come back
        over = {"simulation.law": r["law"], r["parameter_key"]: r["simulated_parameter"]}
        spec = sweep.RunSpec("check", over, "check-%s" % r["law"])
        res, _ = runner.run(p, [spec], str(tmp_path / "check"), jobs=1, stream=log)
        F = res[0]["peak_tensile_force_N"]
        assert F == pytest.approx(target, rel=tol), \
            "%s: calibrated %s = %.6g should give %.6g N, gave %.6g N" % (
                r["law"], r["parameter_name"], r["simulated_parameter"], target, F)
        assert r["sensitivity_dlnF_dlnp"] == pytest.approx(r["sensitivity_analytic"], rel=1e-2), \
            "simulated d ln F / d ln p should match the analytic %g" % r["sensitivity_analytic"]
        assert r["uncertainty"] >= 0


def _run_all(*args):
    proc = subprocess.run(["bash", os.path.join(params.ROOT, "run_all.sh")] + list(args), cwd=params.ROOT,
                          capture_output=True, text=True, timeout=1500)
    assert proc.returncode == 0, "./run_all.sh %s: exit %d\n%s\n%s" % (
        " ".join(args), proc.returncode, proc.stdout[-3000:], proc.stderr[-3000:])
    return proc


def test_quick_study_end_to_end(tmp_path):
    """./run_all.sh --profile quick, as a user runs it: every output exists and holds the values."""
    p = params.load(profile="quick")
    results = str(tmp_path / "results")
    _run_all("--profile", "quick", "--results-dir", results, "--jobs", "2")
    where = study.paths(results)
    where.update(markdown=os.path.join(results, "report.md"), html=os.path.join(results, "report.html"))
    for key in ("reduced", "convergence", "calibration", "markdown", "html"):
        assert os.path.isfile(where[key]), "study did not write %s (%s)" % (key, where[key])
    df = reduce.read_reduced(where["reduced"])
    n_runs = len(sweep.expand(p))
    assert len(df) == n_runs, "reduced table: expected %d runs, got %d" % (n_runs, len(df))
    with open(where["calibration"]) as fh:
        cal = json.load(fh)
    assert not cal["failures"], cal["failures"]
    laws_targets = {(r["law"], r["target"]) for r in cal["results"]}
    assert laws_targets == {(l, t) for l in calibrate.LAWS for t in ("F_vdW1", "F_vdW2")}
    md = open(where["markdown"]).read()
    html = open(where["html"]).read()
    for r in cal["results"]:
        text = "%.4g" % r["simulated_parameter"]
        assert text in md, "report should state the calibrated %s %s = %s" % (r["law"], r["target"], text)
    figs = sorted(os.listdir(where["figures"]))
    for name in ("fig2a", "fig2b", "fig3", "fig4", "force_overlap", "calibration"):
        assert name + ".png" in figs and name + ".pdf" in figs, "missing figure %s in %s" % (name, figs)
        assert os.path.getsize(os.path.join(where["figures"], name + ".png")) > 10000
        assert "%s.png" % name in md
    assert html.count("data:image/png;base64,") >= 6, "the HTML report must embed every figure"
    # resumable: a second study makes no new run
    proc = _run_all("--profile", "quick", "--results-dir", results, "--jobs", "2")
    assert "(0 made, %d skipped)" % n_runs in proc.stdout, proc.stdout
