"""The ``run`` and ``study`` commands' exit status: 1 when a run failed (fast: the YADE runner
replaced by a stub that writes the runs' ``error`` records through the real writer), and 130 with
one line, no traceback and no YADE process left when interrupted by SIGINT (YADE).

References: the exit statuses documented in analysis/cli/run_commands.py (1 failed runs, 130
interrupted, 0 otherwise).
"""
import io
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest

from analysis.cli import main
from analysis.paths import ROOT
from analysis.records import batches, failures, summaries
from analysis.run import local


def _error_runner(failed_ids):
    """A stand-in for local.run_inprocess: every run gets an ``error`` record (the real writer)
    when its id is in ``failed_ids`` (True: all), else a result record without a force."""
    def run_inprocess(p, todo, runs_dir, jobs=None, stream=None, total=None, skipped=0):
        out = []
        for spec, resolved in todo:
            if failed_ids is True or spec.run_id in failed_ids:
                out.append(failures.record_error(runs_dir, spec.run_id, "RuntimeError: stub", resolved))
            else:
                s = failures.failure_summary(spec.run_id, "never-contacted", "stub", resolved)
                summaries.write_summary(runs_dir, spec.run_id, s)
                out.append(batches.headline(s))
        return out
    return run_inprocess


def test_run_exits_1_when_a_run_failed(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(local, "run_inprocess", _error_runner({"hertz-kinematic-dt_fraction0.2"}))
    status = main(["run", "--profile", "quick", "--name", "hertz_baseline", "--runs-dir", str(tmp_path / "runs")],
                  out=io.StringIO())
    assert status == 1, "expected exit 1 for a failed run, got %r" % status
    assert summaries.read_run(str(tmp_path / "runs"), "hertz-kinematic-dt_fraction0.2")["outcome"] == "error", \
        "expected the stub's error record"


def test_run_exits_0_when_no_run_failed(tmp_path, monkeypatch):
    monkeypatch.setattr(local, "run_inprocess", _error_runner(set()))
    status = main(["run", "--profile", "quick", "--name", "hertz_baseline", "--runs-dir", str(tmp_path / "runs")],
                  out=io.StringIO())
    assert status == 0, "expected exit 0 without a failed run, got %r" % status


def test_study_exits_1_when_a_run_failed(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(local, "run_inprocess", _error_runner(True))
    monkeypatch.setattr(local, "run_stability_map", lambda *a, **k: None)
    out = io.StringIO()
    status = main(["study", "--profile", "quick", "--results-dir", str(tmp_path)], out=out)
    assert status == 1, "expected exit 1 when every run failed, got %r" % status
    assert "FAILED (error " in out.getvalue(), "expected the study's last line to count the errors: %r" % (
        out.getvalue())


# ------------------------------------------------------------------ Ctrl-C (YADE) ------------
def _children(pid):
    """The pids of the direct children of ``pid`` (every thread's)."""
    kids = set()
    try:
        for task in os.listdir("/proc/%d/task" % pid):
            with open("/proc/%d/task/%s/children" % (pid, task)) as fh:
                kids.update(int(k) for k in fh.read().split())
    except OSError:
        pass
    return kids


def _alive(pid):
    try:
        with open("/proc/%d/stat" % pid) as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _group_alive(pgid):
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.yade
@pytest.mark.skipif(shutil.which("yade") is None, reason="'yade' is not on PATH")
def test_sigint_during_a_study_ends_its_yade_processes_and_exits_130(tmp_path):
    env = dict(os.environ, PYTHONPATH=ROOT)
    env.pop("VIRTUAL_ENV", None)
    proc = subprocess.Popen([sys.executable, "-m", "analysis", "study", "--profile", "quick", "--jobs", "2",
                             "--results-dir", str(tmp_path)], cwd=ROOT, env=env, text=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    err_lines, first_result = [], threading.Event()

    def read_err():
        for line in proc.stderr:
            err_lines.append(line)
            if line.startswith("[ 1/"):
                first_result.set()
    reader = threading.Thread(target=read_err, daemon=True)
    reader.start()
    try:
        assert first_result.wait(240), "expected a first finished run within 240 s:\n" + "".join(err_lines)
        time.sleep(0.5)
        yade = _children(proc.pid)
        assert yade, "expected the study to have YADE processes running"
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    reader.join(10)
    err = "".join(err_lines)
    assert proc.returncode == 130, "expected exit 130, got %r:\n%s" % (proc.returncode, err[-3000:])
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, "expected no traceback:\n" + err[-3000:]
    last = err_lines[-1]
    kept = len(summaries.run_ids(str(tmp_path / "runs")))
    assert last.startswith("Interrupted:") and ("%d in %s" % (kept, tmp_path / "runs")) in last, (
        "expected one last line naming the %d records kept, got %r" % (kept, last))
    assert kept >= 1, "expected at least the first finished run's record kept"
    time.sleep(0.5)
    left = sorted(pid for pid in yade if _alive(pid) or _group_alive(pid))
    assert left == [], "expected no YADE process (nor its process group) left, found %s" % left
