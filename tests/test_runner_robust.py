"""One run's failure stays that run's, and two studies cannot share a results folder (issue 11).

Faults are injected without hooks in the product code: tests/fault_injection/sitecustomize.py is
put first on PYTHONPATH, the runner passes the environment to its YADE processes
(analysis.run.runner.yade_env), and COHESIVE_DEM_FAULTS tells it which runs raise in
driver.run, or SIGKILL their process (once, or every time).

- a batch with a raising run in the middle: the others finish right (3 pi gamma R*), the raising
  one is an ``error`` record (message, traceback tail, its parameters), ``python -m analysis run``
  ends with the failure line and exits 1; rerun without the fault, only that run is made and
  the exit is 0;
- a batch process killed mid-way: the run it died in and the ones after it go to a new process
  and finish; a run that kills its process every time is ``crashed`` (exit signal, log tail),
  the others done, and a rerun makes it again;
- simulation.max_wall_time_s ends a run with ``wall-time`` and no force (both loops);
- pulloff.py: an exception is one ``Error:`` line, exit status 5 and the run's error record;
- two studies on one folder: the second stops at once, exit 2, one line naming the holder, and
  writes nothing; a killed holder's lock is released.
"""
import io
import json
import math
import os
import signal
import subprocess
import sys
import textwrap

import pytest

from analysis.config import params, sweep
from analysis.paths import ROOT
from analysis.records import failures
from analysis.records.schema import CRASHED, ERROR, EXIT_STATUS, FAILURE_OUTCOMES, PULLED_OFF, WALL_TIME, recorded_params
from analysis.run import runner

FAULTS_DIR = os.path.join(ROOT, "tests", "fault_injection")
R_STAR_M = 25e-6   # the default sphere radius 50 um: R* = R/2

SWEEP = """
sweeps:
  robust:
    set: {simulation.law: jkr, simulation.protocol: pulloff, simulation.dt_fraction: 0.4}
    grid:
      jkr.surface_energy_J_m2: [0.01, 0.1, 1.0, 3.0]
"""


@pytest.fixture
def sweep_file(tmp_path):
    path = tmp_path / "robust.yaml"
    path.write_text("extends: %s\nprofile: robust\n%s" % (params.DEFAULT_PARAMS, textwrap.dedent(SWEEP)))
    p = params.load(str(path))
    p.sweeps = {"robust": p.sweeps["robust"]}
    return str(path), p, sweep.expand(p)


def _with_faults(monkeypatch, tmp_path, **faults):
    """The environment of the YADE processes started from here: the fault injector first on PYTHONPATH."""
    monkeypatch.setenv("COHESIVE_DEM_FAULTS", json.dumps(dict(faults, marker_dir=str(tmp_path))))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([FAULTS_DIR, ROOT]))


def _summary(runs_dir, run_id):
    with open(os.path.join(runs_dir, run_id + ".json")) as fh:
        return json.load(fh)


def _assert_right(runs_dir, run_id):
    s = _summary(runs_dir, run_id)
    gamma = s["params"]["jkr.surface_energy_J_m2"]
    expected = 3 * math.pi * gamma * R_STAR_M
    assert s["outcome"] == PULLED_OFF, "%s: expected pulled-off, got %s (%s)" % (run_id, s["outcome"],
                                                                               s.get("outcome_reason"))
    assert s["peak_tensile_force_N"] == pytest.approx(expected, rel=1e-4), \
        "%s: expected 3 pi gamma R* = %.6g N, got %r" % (run_id, expected, s["peak_tensile_force_N"])


# ---------------------------------------------------------------- no YADE ---------------------
def test_failure_line_counts_failures_by_outcome_and_unstable_apart():
    results = [{"outcome": o} for o in ("pulled-off", "error", "crashed", "error", "unstable", "wall-time",
                                        "never-contacted")]
    assert runner.failure_counts(results) == {"error": 2, "crashed": 1, "wall-time": 1}
    assert runner.failure_line(results, 3) == ("7 run(s) made, 3 skipped: 4 failed (error 2, crashed 1, wall-time 1); "
                                               "1 unstable (a result, no force)")
    assert runner.failure_line([{"outcome": "pulled-off"}], 0) == ("1 run(s) made, 0 skipped: none failed; "
                                                                   "0 unstable (a result, no force)")
    progress = runner.Progress(len(results), 0, io.StringIO())
    for r in results:
        progress.update(dict(r, run_id="x"))
    assert progress.failures == 4, "the progress line counts error, crashed and wall-time only"


def test_failed_records_are_not_done(tmp_path):
    p = params.load(None)
    for outcome in FAILURE_OUTCOMES:
        s = failures.failure_summary("r", outcome, "why", p)
        failures.write_failure(str(tmp_path), s)
        assert not runner.is_done(str(tmp_path), "r", p), "a %s record must be made again" % outcome
        assert s["exit_status"] == EXIT_STATUS[outcome] and s["peak_tensile_force_N"] is None


def test_second_study_on_a_locked_folder_stops_at_once_writing_nothing(tmp_path, run_cli):
    results = tmp_path / "results"
    with runner.folder_lock(str(results), "study", "--results-dir"):
        before = sorted((f.name, f.stat().st_mtime_ns, f.read_bytes()) for f in results.iterdir())
        study = run_cli("study", "--profile", "quick", "--results-dir", str(results))
        run = run_cli("run", "--profile", "quick", "--runs-dir", str(results))
        after = sorted((f.name, f.stat().st_mtime_ns, f.read_bytes()) for f in results.iterdir())
    assert study.returncode == 2, "the second study: expected exit 2, got %d: %s" % (study.returncode, study.stderr)
    lines = study.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "Error: results folder %s is in use by study pid %d (started " % (results, os.getpid())) and lines[0].endswith(
        "); wait for it, or give another --results-dir"), "expected the one-line message, got %r" % study.stderr
    assert run.returncode == 2 and "runs folder %s is in use by study pid %d" % (results, os.getpid()) in run.stderr, \
        "a run on the locked folder: expected exit 2 and the message, got %d: %s" % (run.returncode, run.stderr)
    assert after == before, "the second study and run must write nothing into the locked folder"


def test_a_killed_holders_lock_is_released(tmp_path):
    folder = str(tmp_path / "results")
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; from analysis.run import runner\n"
                               "with runner.folder_lock(sys.argv[1]):\n    print('held', flush=True)\n"
                               "    time.sleep(60)\n", folder], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(runner.FolderBusy, match="in use by study pid %d" % holder.pid):
            with runner.folder_lock(folder):
                pass
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    with runner.folder_lock(folder) as path:   # the OS released the dead holder's flock
        assert json.load(open(path))["pid"] == os.getpid()


# ---------------------------------------------------------------- with YADE -------------------
@pytest.mark.yade
def test_a_raising_run_is_its_record_and_the_batch_goes_on(sweep_file, tmp_path, monkeypatch, run_cli):
    path, p, runs = sweep_file
    runs_dir = str(tmp_path / "runs")
    bad = runs[1].run_id
    _with_faults(monkeypatch, tmp_path, **{"raise": [bad]})
    proc = run_cli("run", "--params", path, "--name", "robust", "--runs-dir", runs_dir, "-j", "1")
    assert proc.returncode == 1, "a failed run: expected exit 1, got %d: %s" % (proc.returncode, proc.stderr[-2000:])
    assert proc.stdout.strip().splitlines()[-1] == ("4 run(s) made, 0 skipped: 1 failed (error 1); "
                                                    "0 unstable (a result, no force)"), proc.stdout
    for r in runs:
        if r.run_id != bad:
            _assert_right(runs_dir, r.run_id)
    s = _summary(runs_dir, bad)
    assert s["outcome"] == ERROR and s["exit_status"] == EXIT_STATUS[ERROR] and s["peak_tensile_force_N"] is None
    assert s["outcome_reason"] == "RuntimeError: injected fault: run %s raises" % bad, s["outcome_reason"]
    assert s["traceback_tail"][-1] == s["outcome_reason"] and any("driver.run" in t for t in s["traceback_tail"])
    assert s["params"] == recorded_params(p.with_overrides(list(runs[1].overrides.items()))), \
        "expected the resolved parameters a pull-off record keeps (no bulk key)"
    assert not os.path.exists(os.path.join(runs_dir, bad + ".csv")), "an error record has no log"
    monkeypatch.delenv("COHESIVE_DEM_FAULTS")
    again = run_cli("run", "--params", path, "--name", "robust", "--runs-dir", runs_dir, "-j", "1")
    assert again.returncode == 0, "no failed run: expected exit 0, got %d: %s" % (again.returncode, again.stderr)
    assert again.stdout.strip().splitlines()[-1].startswith("1 run(s) made, 3 skipped: none failed"), again.stdout
    _assert_right(runs_dir, bad)


@pytest.mark.yade
def test_killed_batch_process_retries_its_runs_and_records_a_crash(sweep_file, tmp_path, monkeypatch):
    _, p, runs = sweep_file
    runs_dir = str(tmp_path / "runs")
    once, always = runs[1].run_id, runs[2].run_id
    _with_faults(monkeypatch, tmp_path, kill_once=[once], kill=[always])
    log = io.StringIO()
    results, skipped = runner.run(p, runs, runs_dir, jobs=1, stream=log)
    text = log.getvalue()
    assert [r["run_id"] for r in results if r["outcome"] == PULLED_OFF] == [runs[0].run_id, once, runs[3].run_id], text
    for r in (runs[0], runs[1], runs[3]):
        _assert_right(runs_dir, r.run_id)
    assert "ended (signal 9 (SIGKILL)) with 3 run(s) left" in text, text
    s = _summary(runs_dir, always)
    assert s["outcome"] == CRASHED and s["attempts"] == 2 and s["peak_tensile_force_N"] is None, s
    assert all(e.startswith("signal 9 (SIGKILL)") for e in s["process_exits"]), s["process_exits"]
    assert "during this run on every try" in s["outcome_reason"] and isinstance(s["batch_log_tail"], list)
    assert text.strip().splitlines()[-1] == "4 run(s) made, 0 skipped: 1 failed (crashed 1); 0 unstable (a result, " \
                                            "no force)", text
    todo, done = runner.plan(p, runs, runs_dir)
    assert [r.run_id for r, _ in todo] == [always], "a crashed run is made again on the next call"


@pytest.mark.yade
def test_wall_clock_limit_ends_a_run_with_wall_time_and_no_force(tmp_path):
    p = params.load(None, overrides=[("simulation.max_wall_time_s", 1e-6)])
    specs = [sweep.RunSpec("t", {"simulation.law": "jkr", "simulation.dt_fraction": 0.02}, "auto-schedule"),
             sweep.RunSpec("t", {"simulation.law": "jkr", "simulation.speed_schedule": "constant",
                                 "simulation.plate_speed_m_s": 0.001}, "constant-schedule")]
    results, _ = runner.run(p, specs, str(tmp_path), jobs=1, stream=io.StringIO())
    for r in results:
        s = _summary(str(tmp_path), r["run_id"])
        assert s["outcome"] == WALL_TIME and s["exit_status"] == EXIT_STATUS[WALL_TIME], (r["run_id"], s["outcome"])
        assert s["peak_tensile_force_N"] is None and s["readout_force_N"] is None and s["stable"] is True
        assert s["steps"] == 1024, "the clock is read every 1024 steps: expected 1024 steps, got %d" % s["steps"]
        assert s["outcome_reason"].startswith("wall-clock limit simulation.max_wall_time_s = 1e-06 s reached after "), \
            s["outcome_reason"]
    assert runner.failure_counts(results) == {WALL_TIME: 2}


@pytest.mark.yade
def test_pulloff_exception_is_one_error_line_and_its_record(tmp_path, monkeypatch, run_pulloff):
    _with_faults(monkeypatch, tmp_path, **{"raise": ["boom"]})
    proc = run_pulloff(["--out", str(tmp_path), "--run-id", "boom"], env=runner.yade_env())
    assert proc.returncode == EXIT_STATUS[ERROR], "expected exit %d, got %d: %s" % (
        EXIT_STATUS[ERROR], proc.returncode, proc.stderr)
    errors = [ln for ln in proc.stderr.splitlines() if ln.startswith("Error") or "Traceback" in ln]
    assert errors == ["Error: RuntimeError: injected fault: run boom raises; record: %s" % (tmp_path / "boom.json")], \
        "expected one Error line and no traceback (besides YADE's banner), got %r" % proc.stderr
    s = _summary(str(tmp_path), "boom")
    assert s["outcome"] == ERROR and s["params"]["simulation.law"] == "jkr" and s["traceback_tail"]


def test_yade_batch_runner_retries_a_dead_run_then_records_it_crashed(sweep_file, tmp_path, monkeypatch,
                                                                     yade_batch_exe):
    _, p, runs = sweep_file
    runs_dir = str(tmp_path / "runs")
    dead = runs[0].run_id
    _with_faults(monkeypatch, tmp_path, kill=[dead])
    log = io.StringIO()
    results, _ = runner.run(p, runs[:2], runs_dir, jobs=2, mode="yade-batch", stream=log)
    assert [r["outcome"] for r in results] == [CRASHED, PULLED_OFF], log.getvalue()
    _assert_right(runs_dir, runs[1].run_id)
    s = _summary(runs_dir, dead)
    assert s["attempts"] == 2 and s["outcome_reason"].startswith("no summary after 2 yade-batch passes"), s
    assert "(retry)" in log.getvalue(), "the dead run goes through yade-batch once more"
