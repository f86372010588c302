"""Run a list of pull-off runs with YADE, in parallel, resumably, with progress.

Three ways, giving the same results (tested):

- ``inprocess`` (default): the runs are split into one batch per core and each batch runs in
  ONE YADE process (``yade_scripts/run_batch.py``), so YADE's ~1 s start-up is paid once per
  core, not once per run;
- ``yade-batch``: a parameter table for YADE's own ``yade-batch`` and ``yade_scripts/pulloff.py``,
  one YADE process per run (the YADE way);
- ``dask``: the in-process runner's batches (smaller, pulled by the workers) as tasks on a Dask
  distributed cluster, the records returned to the client and written here
  (analysis/run/dask_runner.py).

A run whose summary exists and was made from the same resolved parameters is skipped (a killed
study resumes); ``force`` reruns it.  A summary made from OTHER resolved parameters is never
taken as done nor overwritten: the call is refused (the folder belongs to one parameter set,
analysis/run/identity.py) unless ``new_parameter_set`` replaces it.  A run that failed (outcome ``error``, ``crashed`` or
``wall-time``: analysis.records.schema.FAILURE_OUTCOMES) is not done: a rerun makes it again.

One run's failure stays that run's: an exception in a run is its ``error`` record
(yade_scripts/run_batch.py) and the batch goes on; a YADE process that dies (segfault, kill,
non-zero exit) with runs left is detected, the run it died in (its last ``RUN-START`` without a
``RUN-RESULT``) is retried once in a new process with the rest of its batch, and a run whose
process died on both tries gets a ``crashed`` record written here (the exit status or signal and
the batch log's tail: analysis/records/failures.py).  :func:`failure_line` is the sweep's last
line.  :func:`folder_lock` keeps two studies (or runs) off one folder.  This module never imports
YADE: it starts it.
"""
import contextlib
import datetime
import errno
import fcntl
import json
import math
import os
import queue
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

from analysis.config.params import ParamsError
from analysis.paths import ROOT, YADE_SCRIPTS_DIR, require_source_tree
from analysis.records import failures
from analysis.run import identity
from analysis.records.io import atomic_write_json
from analysis.records.schema import (CRASHED, FAILURE_OUTCOMES, HEADLINE, RESULT_PREFIX, START_PREFIX, UNSTABLE)

YADE = os.environ.get("YADE", "yade")
BATCH_SCRIPT = os.path.join(YADE_SCRIPTS_DIR, "run_batch.py")
PULLOFF_SCRIPT = os.path.join(YADE_SCRIPTS_DIR, "pulloff.py")
STABILITY_MAP_SCRIPT = os.path.join(YADE_SCRIPTS_DIR, "stability_map.py")


#: The runners: one machine (inprocess, yade-batch) or a Dask cluster (analysis/run/dask_runner.py).
RUNNERS = ("inprocess", "yade-batch", "dask")
#: How many times a run whose YADE process died is tried again in a new process.
RETRIES = 1
#: Lines of the batch log kept in a ``crashed`` record.
LOG_TAIL_LINES = 20
#: The lock file of a results (or runs) folder.
LOCK_NAME = ".lock"


class RunnerError(RuntimeError):
    pass


class FolderBusy(RunnerError):
    """Another process holds the folder's lock (:func:`folder_lock`)."""


def summary_path(runs_dir, run_id):
    return os.path.join(runs_dir, run_id + ".json")


def _same_params(summary, resolved):
    stored = summary.get("params")
    if not isinstance(stored, dict):
        return False
    for key, value in resolved.items():
        if stored.get(key) != value:
            return False
    return True


def read_summary(runs_dir, run_id, resolved):
    """The run's summary if it exists, is readable and was made from ``resolved``; else None."""
    try:
        with open(summary_path(runs_dir, run_id)) as fh:
            summary = json.load(fh)
    except (OSError, ValueError):
        return None
    return summary if isinstance(summary, dict) and _same_params(summary, resolved) else None


def is_done(runs_dir, run_id, resolved):
    """Whether the run's summary exists, is readable, was made from ``resolved`` and is a result
    (a failed run, outcome in FAILURE_OUTCOMES, is made again)."""
    summary = read_summary(runs_dir, run_id, resolved)
    return summary is not None and summary.get("outcome") not in FAILURE_OUTCOMES


def foreign_summary(runs_dir, run_id, resolved):
    """The run's summary if it was made from other resolved parameters (a params dict that
    differs from ``resolved``); None if there is none, or it is this run's, or it has no params."""
    try:
        with open(summary_path(runs_dir, run_id)) as fh:
            summary = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(summary, dict) or not isinstance(summary.get("params"), dict):
        return None
    return None if _same_params(summary, resolved) else summary


def plan(p, runs, runs_dir, force=False, replace=False):
    """Split ``runs`` into (todo, done) lists of (RunSpec, resolved Params); a run whose
    parameters do not load is to do (resolved None): its batch records the error.  A summary made
    from other resolved parameters is never overwritten: RunnerError, unless ``replace`` (the
    caller's --force-new-parameter-set), when it is made again."""
    todo, done, foreign = [], [], []
    for r in runs:
        try:
            resolved = p.with_overrides(list(r.overrides.items()))
        except ParamsError:
            todo.append((r, None))
            continue
        if not replace and foreign_summary(runs_dir, r.run_id, resolved) is not None:
            foreign.append(r.run_id)
        elif not force and is_done(runs_dir, r.run_id, resolved):
            done.append((r, resolved))
        else:
            todo.append((r, resolved))
    if foreign:
        raise RunnerError("%s holds %d summary(ies) made from other parameters (first: %s.json): not overwritten; "
                          "give another --results-dir (or --runs-dir), or --force-new-parameter-set to replace them"
                          % (runs_dir, len(foreign), foreign[0]))
    return todo, done


def yade_available():
    require_source_tree()   # the YADE scripts are started from the source tree
    return shutil.which(YADE) is not None


def yade_env():
    """The environment for a YADE subprocess: one OpenMP thread (this scene is slower with more),
    and no VIRTUAL_ENV, because YADE adds an active virtual environment's site-packages to its
    Debian interpreter, whose numpy they may not match."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env.pop("VIRTUAL_ENV", None)
    return env


def default_jobs():
    return max(1, os.cpu_count() or 1)


class Progress:
    """done/total, failed runs (FAILURE_OUTCOMES: error, crashed, wall-time) and ETA, one line per
    finished run."""

    def __init__(self, total, skipped, stream):
        self.total, self.skipped, self.stream = total, skipped, stream
        self.done = 0
        self.failures = 0
        self.start = time.monotonic()

    def update(self, result):
        self.done += 1
        if result.get("outcome") in FAILURE_OUTCOMES:
            self.failures += 1
        elapsed = time.monotonic() - self.start
        rate = elapsed / self.done
        eta = rate * (self.total - self.done)
        force = result.get("peak_tensile_force_N")
        err = result.get("relative_error")
        self.stream.write("[%*d/%d] %-60s %-18s F=%-11s err=%-9s | failed: %d | ETA %s\n" % (
            len(str(self.total)), self.done, self.total, (result.get("run_id") or "?")[:60],
            result.get("outcome", "?"), "%.4g" % force if force is not None else "-",
            "%.2g" % err if err is not None else "-", self.failures, _fmt_time(eta)))
        self.stream.flush()


def failure_counts(results):
    """{outcome: runs} of the failed runs (FAILURE_OUTCOMES) among ``results``, in that order."""
    outcomes = [r.get("outcome") for r in results]
    return {o: outcomes.count(o) for o in FAILURE_OUTCOMES if o in outcomes}


def failure_line(results, skipped):
    """The sweep's last line: runs made and skipped, how many failed and why, and the unstable
    ones apart (a result: the time step is too large for the law, no force)."""
    counts = failure_counts(results)
    failed = ("%d failed (%s)" % (sum(counts.values()), ", ".join("%s %d" % kv for kv in counts.items()))
              if counts else "none failed")
    unstable = sum(1 for r in results if r.get("outcome") == UNSTABLE)
    return "%d run(s) made, %d skipped: %s; %d unstable (a result, no force)" % (
        len(results), skipped, failed, unstable)


def _fmt_time(seconds):
    if not math.isfinite(seconds):
        return "?"
    if seconds < 60:
        return "%.0f s" % seconds
    return "%dm%02ds" % (seconds // 60, seconds % 60)


def _reader(batch, proc, log, q):
    """Pass the process's RUN-START / RUN-RESULT lines to the queue (the rest to its log), then its exit."""
    for line in proc.stdout:
        if line.startswith(RESULT_PREFIX) or line.startswith(START_PREFIX):
            kind = "result" if line.startswith(RESULT_PREFIX) else "start"
            try:
                q.put((kind, batch, json.loads(line[len(RESULT_PREFIX if kind == "result" else START_PREFIX):])))
                continue
            except ValueError:
                pass
        log.write(line)
        log.flush()
    proc.wait()
    q.put(("exit", batch, proc.returncode))


def describe_exit(code):
    """A process's return code in words: 'signal 9 (SIGKILL)' or 'exit status 1'."""
    if code is not None and code < 0:
        try:
            return "signal %d (%s)" % (-code, signal.Signals(-code).name)
        except ValueError:
            return "signal %d" % -code
    return "exit status %s" % code


def _tail(path, lines=LOG_TAIL_LINES):
    try:
        with open(path, errors="replace") as fh:
            return fh.read().splitlines()[-lines:]
    except OSError:
        return []


class _Batch:
    """The runs of one core and the YADE processes that make them, one after the other: the runs
    still without a result (in order), the run the live process started last, and the process
    deaths each run (None: before any run) has seen."""

    def __init__(self, index, runs, p, runs_dir, batch_dir):
        self.index, self.pending, self.p, self.runs_dir, self.batch_dir = index, list(runs), p, runs_dir, batch_dir
        self.started, self.deaths, self.tries, self.log_path, self.log = None, {}, 0, None, None

    def start(self, q):
        """Start a YADE process on the pending runs."""
        name = "batch-%d" % self.index + ("-retry%d" % self.tries if self.tries else "")
        path = os.path.join(self.batch_dir, name + ".json")
        p = self.p
        data = {"params": p.path, "base_overrides": [list(o) if not isinstance(o, str) else o for o in p.overrides],
                "runs": [{"run_id": r.run_id, "overrides": r.overrides} for r, _ in self.pending]}
        atomic_write_json(path, data, indent=None)
        self.log_path = os.path.join(self.batch_dir, name + ".log")
        self.log = open(self.log_path, "a")
        proc = subprocess.Popen([YADE, "-n", "-x", BATCH_SCRIPT, path, self.runs_dir], stdout=subprocess.PIPE,
                                stderr=self.log, text=True, cwd=ROOT, env=yade_env())
        self.tries, self.started = self.tries + 1, None
        threading.Thread(target=_reader, args=(self, proc, self.log, q), daemon=True).start()

    def finished(self, run_id):
        self.pending = [(r, res) for r, res in self.pending if r.run_id != run_id]

    def exited(self, code):
        """The process is over: the ``crashed`` records of the runs it gives up (lines for the
        progress); the runs still pending are for a new process."""
        self.log.close()
        if not self.pending:
            return []
        ids = [r.run_id for r, _ in self.pending]
        culprit = self.started if self.started in ids else None
        deaths = self.deaths.setdefault(culprit, [])
        deaths.append("%s (%s)" % (describe_exit(code), os.path.relpath(self.log_path, self.runs_dir)))
        if len(deaths) <= RETRIES:
            return []
        lost = [(r, res) for r, res in self.pending if culprit is None or r.run_id == culprit]
        self.pending = [(r, res) for r, res in self.pending if culprit is not None and r.run_id != culprit]
        where = "during this run" if culprit is not None else "outside any run (start-up or between runs)"
        return [self._crashed(r, res, "the YADE process died %s on every try: %s" % (where, "; ".join(deaths)),
                              deaths) for r, res in lost]

    def _crashed(self, spec, resolved, reason, deaths):
        s = failures.failure_summary(spec.run_id, CRASHED, reason, resolved, process_exits=list(deaths),
                                     attempts=len(deaths), batch_log_tail=_tail(self.log_path))
        line = {k: s.get(k) for k in HEADLINE}
        line.update(outcome_reason=reason, summary_path=failures.write_failure(self.runs_dir, s))
        return line


def run_inprocess(p, todo, runs_dir, jobs=None, stream=sys.stderr, total=None, skipped=0):
    """Run ``todo`` (list of (RunSpec, Params)) in ``jobs`` YADE processes; returns results (the
    RUN-RESULT lines and the ``crashed`` records, one per run)."""
    if not todo:
        return []
    if not yade_available():
        raise RunnerError("'%s' not found: install YADE (apt-get install -y yade) or run ./run_all.sh setup" % YADE)
    jobs = max(1, min(jobs or default_jobs(), len(todo)))
    batch_dir = os.path.join(runs_dir, ".batches")
    os.makedirs(batch_dir, exist_ok=True)
    q = queue.Queue()
    progress = Progress(total or len(todo), skipped, stream)
    batches = [_Batch(i, todo[i::jobs], p, runs_dir, batch_dir) for i in range(jobs)]
    for b in batches:
        b.start(q)
    results, running = [], len(batches)
    while running:
        kind, b, payload = q.get()
        if kind == "start":
            b.started = payload
        elif kind == "result":
            b.finished(payload.get("run_id"))
            results.append(payload)
            progress.update(payload)
        else:
            for line in b.exited(payload):
                results.append(line)
                progress.update(line)
            if b.pending:
                stream.write("  YADE batch process %d ended (%s) with %d run(s) left: they go to a new process\n"
                             % (b.index, describe_exit(payload), len(b.pending)))
                b.start(q)
            else:
                running -= 1
    return results


def run_yade_batch(p, todo, runs_dir, jobs=None, stream=sys.stderr):
    """Run ``todo`` through ``yade-batch`` with a generated table; returns the summaries.  The runs
    that left no summary of their parameters (their process died) go through yade-batch once more;
    those still without one get a ``crashed`` record."""
    if not todo:
        return []
    exe = shutil.which("yade-batch")
    if exe is None:
        raise RunnerError("'yade-batch' not found: install YADE (apt-get install -y yade)")
    if p.overrides:
        raise RunnerError("the yade-batch runner takes the parameter file as it is: put the --set overrides "
                          "into the file or use the in-process runner")
    batch_dir = os.path.join(runs_dir, ".batches")
    os.makedirs(batch_dir, exist_ok=True)
    results, left, exits = {}, [], []
    for r, resolved in todo:
        if resolved is None:   # pulloff.py would refuse it and write nothing: the error record is made here
            results[r.run_id] = _invalid_record(p, r, runs_dir)
        else:
            left.append((r, resolved))
    for attempt in range(1 + RETRIES):
        if not left:
            break
        exits.append(_yade_batch_pass(exe, [r for r, _ in left], p, runs_dir, batch_dir, jobs, attempt, stream))
        for r, resolved in left:
            s = read_summary(runs_dir, r.run_id, resolved)
            if s is not None:
                s.setdefault("run_id", r.run_id)
                results[r.run_id] = s
        left = [(r, res) for r, res in left if r.run_id not in results]
    for r, resolved in left:
        reason = ("no summary after %d yade-batch passes (yade-batch: %s); see %s"
                  % (len(exits), "; ".join(exits), os.path.join(".batches", r.run_id + ".log")))
        s = failures.failure_summary(r.run_id, CRASHED, reason, resolved, process_exits=exits, attempts=len(exits),
                                     batch_log_tail=_tail(os.path.join(batch_dir, r.run_id + ".log")))
        s["summary_path"] = failures.write_failure(runs_dir, s)
        results[r.run_id] = s
    return [results[r.run_id] for r, _ in todo]


def _yade_batch_pass(exe, specs, p, runs_dir, batch_dir, jobs, attempt, stream):
    """One yade-batch over ``specs``; returns its exit in words."""
    from analysis.config import sweep
    table = os.path.join(batch_dir, "yade-batch%s.table" % ("-retry%d" % attempt if attempt else ""))
    sweep.write_batch_table(specs, table, p.path, runs_dir)
    cmd = [exe, "-j", str(jobs or default_jobs()), "--log", os.path.join(batch_dir, "@.log"), table, PULLOFF_SCRIPT]
    stream.write("yade-batch: %d runs%s: %s\n" % (len(specs), " (retry)" if attempt else "", " ".join(cmd)))
    proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          env=yade_env())
    return describe_exit(proc.returncode)


def _invalid_record(p, spec, runs_dir):
    """The ``error`` record of a run whose parameters do not load."""
    try:
        p.with_overrides(list(spec.overrides.items()))
        reason = "invalid parameters"
    except ParamsError as exc:
        reason = "invalid parameters: " + "; ".join(exc.lines)
    return failures.record_error(runs_dir, spec.run_id, reason)


def run(p, runs, runs_dir, jobs=None, force=False, mode="inprocess", stream=sys.stderr, scheduler="local",
        new_parameter_set=False):
    """Plan and run under the lock of ``runs_dir`` (:func:`folder_lock`), which belongs to one
    parameter set (analysis/run/identity.py; ``new_parameter_set`` replaces it and the summaries
    made from other parameters); returns (results of the runs made, number skipped).  The last line written to ``stream`` is :func:`failure_line`.
    ``scheduler``: the dask runner's (analysis/run/dask_runner.py) scheduler address or ``local``."""
    if mode not in RUNNERS:
        raise ValueError("unknown runner %r (choose %s)" % (mode, ", ".join(RUNNERS)))
    if mode == "dask":
        from analysis.run import dask_runner
        if not dask_runner.available():
            raise RunnerError(dask_runner.MISSING)
    with folder_lock(runs_dir, "run", "--runs-dir"):
        # the folder's set first (the clearer error), then plan: a legacy folder (no
        # parameter_set.json) holding other runs is refused before it is claimed for these.
        identity.claim(runs_dir, p, replace=new_parameter_set, write=False)
        todo, done = plan(p, runs, runs_dir, force, replace=new_parameter_set)
        identity.claim(runs_dir, p, replace=new_parameter_set)
        stream.write("%d runs: %d to run, %d already done (skipped; --force reruns them), %d job(s), %s runner\n"
                     % (len(runs), len(todo), len(done), jobs or default_jobs(), mode))
        stream.flush()
        if mode == "inprocess":
            results = run_inprocess(p, todo, runs_dir, jobs, stream, total=len(todo), skipped=len(done))
        elif mode == "dask":
            results = dask_runner.run_dask(p, todo, runs_dir, scheduler, jobs, stream, total=len(todo),
                                           skipped=len(done))
        else:
            results = run_yade_batch(p, todo, runs_dir, jobs, stream)
    stream.write(failure_line(results, len(done)) + "\n")
    stream.flush()
    return results, len(done)


# ---------------------------------------------------------------- the folder lock ------------
_HELD = set()   # real paths of the folders this process holds the lock of (the lock is re-entrant)


@contextlib.contextmanager
def folder_lock(folder, command="study", option="--results-dir"):
    """Hold the exclusive lock of ``folder`` (created if missing) for the block: ``<folder>/.lock``,
    flock'ed (a killed holder's lock is released by the OS) and holding the holder's pid, host,
    start time and command.  A second holder stops at once with :class:`FolderBusy` (one line, and
    nothing written); in the process that holds it the lock is re-entrant."""
    real = os.path.realpath(folder)
    if real in _HELD:
        yield os.path.join(folder, LOCK_NAME)
        return
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, LOCK_NAME)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            raise
        raise FolderBusy(_busy_message(folder, path, option)) from None
    try:
        holder = {"pid": os.getpid(), "host": socket.gethostname(), "command": command,
                  "started": datetime.datetime.now().astimezone().isoformat(timespec="seconds")}
        os.ftruncate(fd, 0)
        os.write(fd, (json.dumps(holder) + "\n").encode())
        _HELD.add(real)
        yield path
    finally:
        _HELD.discard(real)
        os.close(fd)   # releases the flock


def _busy_message(folder, path, option):
    try:
        with open(path) as fh:
            holder = json.load(fh)
    except (OSError, ValueError):
        holder = {}
    noun = "results folder" if option == "--results-dir" else "runs folder"
    host = holder.get("host")
    return ("%s %s is in use by %s pid %s%s (started %s); wait for it, or give another %s"
            % (noun, folder, holder.get("command", "another study"), holder.get("pid", "?"),
               " on %s" % host if host and host != socket.gethostname() else "", holder.get("started", "?"),
               option))


def run_stability_map(results_dir, params_path=None, quick=False, stream=sys.stderr):
    """Run the stability map (``yade_scripts/stability_map.py``, one YADE process) into
    ``results_dir``; returns the path of its CSV (stability_map.csv), or None (the reason written
    to ``stream``) when YADE is missing or the map failed."""
    if not yade_available():
        stream.write("  stability map skipped: '%s' not found\n" % YADE)
        return None
    cmd = [YADE, "-n", "-x", STABILITY_MAP_SCRIPT, "--out", results_dir] + (["--quick"] if quick else [])
    if params_path:
        cmd += ["--params", params_path]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=yade_env())
    csv_path = os.path.join(results_dir, "stability_map.csv")
    if proc.returncode != 0 or not os.path.isfile(csv_path):
        stream.write("  stability map failed (exit %d): %s\n" % (proc.returncode, proc.stderr.strip()[-500:]))
        return None
    return csv_path
