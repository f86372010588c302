"""The ``dask`` runner: the in-process runner's batches sent to a Dask distributed cluster.

Each task is ONE batch of runs in ONE YADE process on a worker (:func:`run_batch_task`:
``yade -n -x yade_scripts/run_batch.py BATCH.json OUT_DIR``, the batch passed as data and written
with OUT_DIR into a temporary folder of the worker).  The task returns the run records (every
summary JSON and log CSV, as text), the RUN-START/RUN-RESULT lines, the process's log and exit;
the client writes the records into the runs folder (analysis.records.io, atomic), so the workers
need YADE and this source tree, not a filesystem shared with the client.

Pull-based: the runs are split into about :data:`BATCHES_PER_WORKER` batches per worker (at least
:data:`MIN_RUNS_PER_BATCH` runs each, so YADE's ~1 s start-up is paid rarely), all submitted at
once; the scheduler hands them to the workers as they free up, and :func:`distributed.as_completed`
collects them.  Failures as in the in-process runner (analysis.run.accounting.BatchAccounting):
a YADE process that died with runs left sends them to a new task, the run it died in twice is
``crashed``; a task that raises or whose worker dies is retried by distributed (``retries=1``)
and, failing again, its runs are ``crashed``.  Resumability, progress and the failure line are
the runner's (analysis/run/planning.py, progress.py, runner.py).
"""
import math
import os
import sys
import tempfile

from analysis.paths import ROOT
from analysis.records import batches, failures, summaries
from analysis.records.io import atomic_write_text
from analysis.run import processes
from analysis.run.accounting import BatchAccounting
from analysis.run.errors import RunnerError
from analysis.run.progress import Progress

#: Batches per worker: more than one, so a fast worker pulls more and none waits at the end.
BATCHES_PER_WORKER = 4
#: Runs per batch at least (one YADE start-up, ~1 s, per batch).
MIN_RUNS_PER_BATCH = 3
#: What ``--runner dask`` says when distributed is not installed.
MISSING = ("--runner dask needs the Python package distributed: apt-get install python3-distributed, "
           "or pip install -e .[dask]")


def available():
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def _params_ref(path):
    """The parameter file relative to the source tree when inside it (the worker's own checkout
    has it there when the client's path does not exist on the worker), else None."""
    if path is None:
        return None
    rel = os.path.relpath(os.path.abspath(path), ROOT)
    return None if rel.startswith("..") else rel


def run_batch_task(batch, yade=None):
    """On a worker: run ``batch`` (run_batch.py's JSON as a dict) in one YADE process in a
    temporary folder; returns {"lines": [(kind, payload)], "files": {name: text}, "log", "exit"}."""
    tree_path = batch.pop("params_in_tree", None)
    if batch.get("params") and not os.path.exists(batch["params"]) and tree_path:
        batch["params"] = tree_path
    with tempfile.TemporaryDirectory(prefix="cohesive-dem-task-") as tmp:
        path, out_dir = batches.write_batch(os.path.join(tmp, "batch.json"), batch), os.path.join(tmp, "out")
        os.makedirs(out_dir)
        proc = processes.run([yade or processes.YADE, "-n", "-x", processes.BATCH_SCRIPT, path, out_dir], cwd=ROOT,
                             own_group=False)
        lines, log = [], [proc.stderr]
        for line in proc.stdout.splitlines(keepends=True):
            parsed = batches.parse_line(line)
            if parsed is not None:
                lines.append(parsed)
            else:
                log.append(line)
        files = {}
        for name in sorted(os.listdir(out_dir)):
            if name.endswith((".json", ".csv")) and not name.startswith("."):
                with open(os.path.join(out_dir, name), encoding="utf-8", newline="") as fh:
                    files[name] = fh.read()
    return {"lines": lines, "files": files, "log": "".join(log), "exit": proc.returncode}


class DaskBatch(BatchAccounting):
    """A batch whose YADE processes run as tasks on the cluster."""

    def start(self, client, owners):
        name, data = self.next_try(params_in_tree=_params_ref(self.p.path))
        future = client.submit(run_batch_task, data, pure=False, retries=1, key="%s-%s" % (name, os.urandom(4).hex()))
        owners[future.key] = self
        return future

    def take(self, answer, progress, results):
        """Write the task's records and log here; the results to ``results`` and the progress."""
        for name, text in answer["files"].items():
            atomic_write_text(os.path.join(self.runs_dir, name), text)
        with open(self.log_path, "a") as log:
            log.write(answer["log"])
        for kind, payload in answer["lines"]:
            if kind == batches.START:
                self.started = payload
            else:
                self.finished(payload.get("run_id"))
                payload["summary_path"] = summaries.summary_path(self.runs_dir, payload.get("run_id") or "?")
                results.append(payload)
                progress.update(payload)
        for line in self.exited(answer["exit"]):
            results.append(line)
            progress.update(line)

    def lost(self, exc, progress, results):
        """The task failed on every try (it raised, or its worker died): its pending runs are crashed."""
        with open(self.log_path, "a") as fh:
            fh.write("task failed: %r\n" % (exc,))
        reason = "the dask task of its batch failed on every try: %s" % (failures.one_line(exc),)
        for r, res in self.pending:
            line = self.crashed(r, res, reason, [reason])
            results.append(line)
            progress.update(line)
        self.pending = []


def _client(scheduler, jobs):
    """A distributed Client: a LocalCluster (``local``: ``jobs`` worker processes, one thread each)
    or the scheduler at ``scheduler``; returns (client, cluster or None, workers)."""
    from distributed import Client, LocalCluster
    cluster = None
    if scheduler in (None, "local"):
        cluster = LocalCluster(n_workers=jobs or processes.default_jobs(), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(scheduler)
    workers = sum(client.nthreads().values()) or 1
    return client, cluster, workers


def batches_for(todo, workers):
    """``todo`` split into about BATCHES_PER_WORKER batches per worker of at least MIN_RUNS_PER_BATCH
    runs, interleaved (neighbouring runs, of similar cost, go to different batches)."""
    n = max(1, min(BATCHES_PER_WORKER * workers, math.ceil(len(todo) / MIN_RUNS_PER_BATCH)))
    return [todo[i::n] for i in range(n)]


def run_dask(p, todo, runs_dir, scheduler="local", jobs=None, stream=sys.stderr, total=None, skipped=0):
    """Run ``todo`` (list of (RunSpec, Params)) on the cluster; returns the results (RUN-RESULT
    lines and ``crashed`` records, one per run), as analysis.run.local.run_inprocess."""
    if not todo:
        return []
    if not available():
        raise RunnerError(MISSING)
    from distributed import as_completed
    client, cluster, workers = _client(scheduler, jobs)
    try:
        batch_dir = os.path.join(runs_dir, ".batches")
        os.makedirs(batch_dir, exist_ok=True)
        groups = batches_for(todo, workers)
        stream.write("  dask: %d batch(es) of ~%d run(s) on %d worker(s) (%s)\n" % (
            len(groups), math.ceil(len(todo) / len(groups)), workers, scheduler or "local"))
        progress = Progress(total or len(todo), skipped, stream)
        results = []
        owners = {}
        pending = as_completed([DaskBatch(i, g, p, runs_dir, batch_dir).start(client, owners)
                                for i, g in enumerate(groups)])
        for future in pending:
            b = owners.pop(future.key)
            try:
                answer = future.result()
            except Exception as exc:   # noqa: BLE001 - a task that failed twice is its runs' crashed records
                b.lost(exc, progress, results)
                continue
            b.take(answer, progress, results)
            if b.pending:
                stream.write("  YADE batch process %d ended (%s) with %d run(s) left: they go to a new task\n"
                             % (b.index, processes.describe_exit(answer["exit"]), len(b.pending)))
                pending.add(b.start(client, owners))
        return results
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
