"""What every test shares: the repository on sys.path, the ``yade`` marker, the skips, and the
helpers that start YADE or ``python -m analysis`` as a subprocess.

The rule, enforced here: a test that starts YADE is marked ``yade``, so that
``pytest -m "not yade"`` starts no YADE process and stays fast.  A test is marked ``yade`` when it

- requests the ``yade_exe`` fixture (directly, or through a fixture that requests it: the helpers
  ``run_yade_batch``, ``run_pulloff`` and ``yade_batch_exe`` do), or
- sits in a module that says ``pytestmark = pytest.mark.yade`` (or carries the marker itself);

such a test is skipped when ``yade`` is not on PATH, and one that requests ``yade_batch_exe``
also when ``yade-batch`` is not.  A test NOT marked ``yade`` that starts ``yade`` or ``yade-batch``
fails: at once when it starts it itself (``subprocess.Popen`` is wrapped for the session), after
the test when a process it started did (``yade`` and ``yade-batch`` on its PATH are stand-ins
that refuse to run and leave a note).
"""
import os
import shutil
import subprocess
import sys
import tempfile
import types

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

from analysis.records import batches, summaries  # noqa: E402  (the records' own readers and writers)

# YADE adds an active virtual environment's site-packages to its Debian interpreter, whose numpy
# they may not match: the YADE subprocesses these tests start must not see VIRTUAL_ENV.
os.environ.pop("VIRTUAL_ENV", None)

YADE = shutil.which("yade")
YADE_BATCH = shutil.which("yade-batch")
NO_YADE_REASON = "'yade' is not on PATH (Debian: apt-get install yade); the YADE tests need it, the others do not"
NO_YADE_BATCH_REASON = "'yade-batch' is not on PATH (Debian: apt-get install yade)"
YADE_NAMES = ("yade", "yade-batch")
PULLOFF = os.path.join(ROOT, "yade_scripts", "pulloff.py")
RUN_BATCH = os.path.join(ROOT, "yade_scripts", "run_batch.py")
#: the fixtures that make a test need YADE (the marker follows them through fixture dependencies)
YADE_FIXTURES = ("yade_exe", "yade_batch_exe")
NOT_MARKED = "starts YADE but is not marked yade: request the yade_exe fixture"


# ------------------------------------------------------------------ the marker and the skips --
def pytest_collection_modifyitems(config, items):
    for item in items:
        names = set(getattr(item, "fixturenames", ()))
        if names & set(YADE_FIXTURES) and item.get_closest_marker("yade") is None:
            item.add_marker(pytest.mark.yade)
        if item.get_closest_marker("yade") is not None and YADE is None:
            item.add_marker(pytest.mark.skip(reason=NO_YADE_REASON))
        elif "yade_batch_exe" in names and YADE_BATCH is None:
            item.add_marker(pytest.mark.skip(reason=NO_YADE_BATCH_REASON))


@pytest.fixture(scope="session")
def yade_exe():
    """Path of the ``yade`` executable; requesting it marks the test ``yade``."""
    if YADE is None:
        pytest.skip(NO_YADE_REASON)
    return YADE


@pytest.fixture(scope="session")
def yade_batch_exe(yade_exe):
    """Path of YADE's ``yade-batch``; requesting it marks the test ``yade``."""
    if YADE_BATCH is None:
        pytest.skip(NO_YADE_BATCH_REASON)
    return YADE_BATCH


# ------------------------------------------------------------------ the guard -----------------
_current = {"item": None}


def _starts_yade(args):
    """The YADE command line ``args`` (a Popen argument) is, or None."""
    argv = [args] if isinstance(args, (str, bytes, os.PathLike)) else list(args or ())
    if not argv:
        return None
    first = os.fsdecode(argv[0])
    exe = first.split()[0] if isinstance(args, (str, bytes)) else first
    if os.path.basename(exe) in YADE_NAMES:
        return " ".join(os.fsdecode(a) for a in argv)
    return None


def _is_yade_test(item):
    return item is not None and item.get_closest_marker("yade") is not None


class _GuardedPopen(subprocess.Popen):
    """subprocess.Popen that refuses to start YADE for a test not marked ``yade``."""

    def __init__(self, args, *a, **kw):
        item = _current["item"]
        cmd = _starts_yade(args)
        if cmd is not None and item is not None and not _is_yade_test(item):
            pytest.fail("%s %s; command: %s" % (item.nodeid, NOT_MARKED, cmd), pytrace=False)
        super().__init__(args, *a, **kw)


@pytest.fixture(scope="session", autouse=True)
def _popen_guard():
    """Wrap subprocess.Popen (and so subprocess.run) for the whole session."""
    real = subprocess.Popen
    subprocess.Popen = _GuardedPopen
    yield
    subprocess.Popen = real


_STAND_IN = """#!/bin/sh
# stand-in for %(name)s on the PATH of a test not marked yade (tests/conftest.py)
echo "%(name)s $*" >> "$%(notes)s"
echo "Error: %(msg)s" >&2
exit 97
"""
NOTES_ENV = "COHESIVE_DEM_TEST_YADE_NOTES"


def pytest_configure(config):
    d = tempfile.mkdtemp(prefix="yade_stand_ins_")
    for name in YADE_NAMES:
        path = os.path.join(d, name)
        with open(path, "w") as fh:
            fh.write(_STAND_IN % {"name": name, "notes": NOTES_ENV, "msg": NOT_MARKED})
        os.chmod(path, 0o755)
    config._yade_stand_ins = d


def pytest_unconfigure(config):
    d = getattr(config, "_yade_stand_ins", None)
    if d:
        shutil.rmtree(d, ignore_errors=True)


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    """Before the test's fixtures: for a test not marked ``yade``, the stand-ins first on PATH
    (every process it starts, and theirs, inherits them) and a fresh notes file."""
    _current["item"] = item
    _current["path"] = os.environ.get("PATH", "")
    os.environ.pop(NOTES_ENV, None)
    if not _is_yade_test(item):
        notes = os.path.join(item.config._yade_stand_ins, "called-%d" % id(item))
        if os.path.exists(notes):
            os.remove(notes)
        os.environ["PATH"] = item.config._yade_stand_ins + os.pathsep + _current["path"]
        os.environ[NOTES_ENV] = notes


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_teardown(item, nextitem):
    yield
    if "path" in _current:
        os.environ["PATH"] = _current.pop("path")
    os.environ.pop(NOTES_ENV, None)
    _current["item"] = None


@pytest.fixture(autouse=True)
def _no_yade_unless_marked(request):
    """After a test not marked ``yade``: fail it if a process it started ran a YADE stand-in."""
    yield
    notes = os.environ.get(NOTES_ENV)
    if notes and os.path.exists(notes):
        with open(notes) as fh:
            called = fh.read().strip()
        pytest.fail("%s %s; a process it started ran: %s" % (request.node.nodeid, NOT_MARKED, called),
                    pytrace=False)


# ------------------------------------------------------------------ subprocess helpers --------
def subprocess_env(**extra):
    """os.environ for a subprocess: without VIRTUAL_ENV, one OpenMP thread (two cores are shared),
    the repository first on PYTHONPATH, the Agg backend; ``extra`` on top."""
    env = dict(os.environ, OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    env.pop("VIRTUAL_ENV", None)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (ROOT, os.environ.get("PYTHONPATH", "")) if p)
    env.update(extra)
    return env


@pytest.fixture
def run_cli():
    """``run_cli(*args, python_path=(), timeout=600)``: ``python -m analysis ARGS`` in a subprocess
    from the repository root, environment subprocess_env() (as the test has set it) with the
    folders ``python_path`` first on PYTHONPATH; the CompletedProcess."""
    def run(*args, python_path=(), timeout=600):
        env = subprocess_env()
        env["PYTHONPATH"] = os.pathsep.join([str(p) for p in python_path] + [env["PYTHONPATH"]])
        return subprocess.run([sys.executable, "-m", "analysis"] + list(args), cwd=ROOT, capture_output=True,
                              text=True, timeout=timeout, env=env)
    return run


@pytest.fixture(scope="session")
def run_pulloff(yade_exe):
    """``run_pulloff(args, exit_after=True, cwd=ROOT, timeout=300, env=None)``: ``yade -n [-x]
    yade_scripts/pulloff.py ARGS`` (stdin closed); the CompletedProcess."""
    def run(args, exit_after=True, cwd=ROOT, timeout=300, env=None):
        cmd = [yade_exe, "-n"] + (["-x"] if exit_after else []) + [PULLOFF] + list(args)
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                              stdin=subprocess.DEVNULL, env=env or subprocess_env())
    return run


@pytest.fixture(scope="session")
def run_yade_batch(yade_exe):
    """``run_yade_batch(cases, out_dir, check=True, timeout=600)``: the runs ``cases`` ({run_id:
    overrides}) in ONE YADE process (yade_scripts/run_batch.py), the default parameters; with
    ``check``, assert that it exits 0.  Returns a namespace: ``proc`` (CompletedProcess),
    ``summaries`` ({run_id: summary dict, or None where no summary was written}), ``results``
    ({run_id: its RUN-RESULT line}, in the order printed), ``dir`` (out_dir as a str)."""
    def run(cases, out_dir, check=True, timeout=600):
        out_dir = str(out_dir)
        spec = os.path.join(out_dir, "batch.json")
        batches.write_batch(spec, {"params": None, "runs": [{"run_id": k, "overrides": v} for k, v in cases.items()]})
        proc = subprocess.run([yade_exe, "-n", "-x", RUN_BATCH, spec, out_dir], cwd=ROOT, capture_output=True,
                              text=True, timeout=timeout, env=subprocess_env())
        assert not check or proc.returncode == 0, "run_batch.py: expected exit 0, got %d\n%s" % (
            proc.returncode, proc.stderr[-3000:])
        results = {}
        for line in proc.stdout.splitlines():
            parsed = batches.parse_line(line)
            if parsed and parsed[0] == batches.RESULT:
                results[parsed[1]["run_id"]] = parsed[1]
        found = {}
        for rid in cases:
            path = summaries.summary_path(out_dir, rid)
            found[rid] = summaries.read_summary(path) if os.path.exists(path) else None
        return types.SimpleNamespace(proc=proc, summaries=found, results=results, dir=out_dir)
    return run

