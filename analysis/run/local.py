"""The runners of one machine: ``inprocess`` (:func:`run_inprocess`, the default) and
``yade-batch`` (:func:`run_yade_batch`), and the stability map's YADE process.

- ``inprocess``: the runs are split into one batch per core and each batch runs in ONE YADE
  process (``yade_scripts/run_batch.py``), so YADE's ~1 s start-up is paid once per core, not
  once per run;
- ``yade-batch``: a parameter table for YADE's own ``yade-batch`` and ``yade_scripts/pulloff.py``,
  one YADE process per run (the YADE way).

One run's failure stays that run's (analysis/run/accounting.py).  Interrupted (Ctrl-C), a runner
ends the YADE processes it started before the interrupt goes on (analysis/run/processes.py).
"""
import os
import queue
import shutil
import subprocess
import sys
import threading

from analysis.config.params import ParamsError
from analysis.records import batches, failures
from analysis.records.schema import CRASHED
from analysis.run import processes
from analysis.run.accounting import RETRIES, BatchAccounting
from analysis.run.errors import RunnerError
from analysis.run.planning import summary_of
from analysis.run.processes import YADE, describe_exit, log_tail
from analysis.run.progress import Progress


def _reader(batch, proc, log, q):
    """Pass the process's RUN-START / RUN-RESULT lines to the queue (the rest to its log), then its exit."""
    for line in proc.stdout:
        parsed = batches.parse_line(line)
        if parsed is not None:
            q.put((parsed[0], batch, parsed[1]))
            continue
        log.write(line)
        log.flush()
    q.put(("exit", batch, processes.wait(proc)))


class LocalBatch(BatchAccounting):
    """A batch whose YADE processes run here, one after the other."""

    def __init__(self, *args):
        super().__init__(*args)
        self.log, self.proc = None, None

    def start(self, q):
        """Start a YADE process on the pending runs; its lines go to ``q``."""
        name, data = self.next_try()
        path = batches.write_batch(os.path.join(self.batch_dir, name + ".json"), data)
        self.log = open(self.log_path, "a")
        self.proc = processes.start([YADE, "-n", "-x", processes.BATCH_SCRIPT, path, self.runs_dir],
                                    stdout=subprocess.PIPE, stderr=self.log, text=True)
        threading.Thread(target=_reader, args=(self, self.proc, self.log, q), daemon=True).start()

    def exited(self, code):
        self.log.close()
        return super().exited(code)

    def stop(self):
        """End the live process, if any (an interrupted sweep)."""
        if self.proc is not None and self.proc.poll() is None:
            processes.end(self.proc)


def run_inprocess(p, todo, runs_dir, jobs=None, stream=sys.stderr, total=None, skipped=0):
    """Run ``todo`` (list of (RunSpec, Params)) in ``jobs`` YADE processes; returns results (the
    RUN-RESULT lines and the ``crashed`` records, one per run)."""
    if not todo:
        return []
    if not processes.yade_available():
        raise RunnerError("'%s' not found: install YADE (apt-get install -y yade) or run ./run_all.sh setup" % YADE)
    jobs = max(1, min(jobs or processes.default_jobs(), len(todo)))
    batch_dir = os.path.join(runs_dir, ".batches")
    os.makedirs(batch_dir, exist_ok=True)
    q = queue.Queue()
    progress = Progress(total or len(todo), skipped, stream)
    group = [LocalBatch(i, todo[i::jobs], p, runs_dir, batch_dir) for i in range(jobs)]
    try:
        for b in group:
            b.start(q)
        return _collect(q, group, progress, stream)
    finally:   # interrupted: no YADE process of this sweep outlives it
        for b in group:
            b.stop()


def _collect(q, group, progress, stream):
    """The results of the batches' processes as they come, restarting a batch with runs left."""
    results, running = [], len(group)
    while running:
        kind, b, payload = q.get()
        if kind == batches.START:
            b.started = payload
        elif kind == batches.RESULT:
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
            results[r.run_id] = invalid_record(p, r, runs_dir)
        else:
            left.append((r, resolved))
    for attempt in range(1 + RETRIES):
        if not left:
            break
        exits.append(_yade_batch_pass(exe, [r for r, _ in left], p, runs_dir, batch_dir, jobs, attempt, stream))
        for r, resolved in left:
            s = summary_of(runs_dir, r.run_id, resolved)
            if s is not None:
                s.setdefault("run_id", r.run_id)
                results[r.run_id] = s
        left = [(r, res) for r, res in left if r.run_id not in results]
    for r, resolved in left:
        reason = ("no summary after %d yade-batch passes (yade-batch: %s); see %s"
                  % (len(exits), "; ".join(exits), os.path.join(".batches", r.run_id + ".log")))
        s = failures.failure_summary(r.run_id, CRASHED, reason, resolved, process_exits=exits, attempts=len(exits),
                                     batch_log_tail=log_tail(os.path.join(batch_dir, r.run_id + ".log")))
        s["summary_path"] = failures.write_failure(runs_dir, s)
        results[r.run_id] = s
    return [results[r.run_id] for r, _ in todo]


def _yade_batch_pass(exe, specs, p, runs_dir, batch_dir, jobs, attempt, stream):
    """One yade-batch over ``specs``; returns its exit in words."""
    from analysis.records import sweep_table
    table = os.path.join(batch_dir, "yade-batch%s.table" % ("-retry%d" % attempt if attempt else ""))
    sweep_table.write_batch_table(specs, table, p.path, runs_dir)
    cmd = [exe, "-j", str(jobs or processes.default_jobs()), "--log", os.path.join(batch_dir, "@.log"), table,
           processes.PULLOFF_SCRIPT]
    stream.write("yade-batch: %d runs%s: %s\n" % (len(specs), " (retry)" if attempt else "", " ".join(cmd)))
    proc = processes.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    return describe_exit(proc.returncode)


def invalid_record(p, spec, runs_dir):
    """The ``error`` record of a run whose parameters do not load."""
    try:
        p.with_overrides(list(spec.overrides.items()))
        reason = "invalid parameters"
    except ParamsError as exc:
        reason = "invalid parameters: " + "; ".join(exc.lines)
    return failures.record_error(runs_dir, spec.run_id, reason)


def run_stability_map(results_dir, params_path=None, quick=False, stream=sys.stderr):
    """Run the stability map (``yade_scripts/stability_map.py``, one YADE process) into
    ``results_dir``; returns the path of its CSV (stability_map.csv), or None (the reason written
    to ``stream``) when YADE is missing or the map failed."""
    if not processes.yade_available():
        stream.write("  stability map skipped: '%s' not found\n" % YADE)
        return None
    cmd = [YADE, "-n", "-x", processes.STABILITY_MAP_SCRIPT, "--out", results_dir] + (["--quick"] if quick else [])
    if params_path:
        cmd += ["--params", params_path]
    proc = processes.run(cmd)
    csv_path = os.path.join(results_dir, "stability_map.csv")
    if proc.returncode != 0 or not os.path.isfile(csv_path):
        stream.write("  stability map failed (exit %d): %s\n" % (proc.returncode, proc.stderr.strip()[-500:]))
        return None
    return csv_path

