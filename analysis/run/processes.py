"""Starting YADE and ending it: the executable and scripts, the environment of a YADE
subprocess, and the processes this runner started.

Each YADE process (and yade-batch with its children) is started in a process group of its own
(:func:`start`), so that a Ctrl-C at the terminal reaches only this Python process, which then
ends the groups it started (:func:`end_all`, :func:`end`): none is left running with parent 1.
This module never imports YADE: it starts it.
"""
import os
import shutil
import signal
import subprocess
import threading

from analysis.paths import ROOT, YADE_SCRIPTS_DIR, require_source_tree

YADE = os.environ.get("YADE", "yade")
BATCH_SCRIPT = os.path.join(YADE_SCRIPTS_DIR, "run_batch.py")
PULLOFF_SCRIPT = os.path.join(YADE_SCRIPTS_DIR, "pulloff.py")
STABILITY_MAP_SCRIPT = os.path.join(YADE_SCRIPTS_DIR, "stability_map.py")
#: Lines of a batch log kept in a ``crashed`` record.
LOG_TAIL_LINES = 20
#: Seconds a process group has after SIGTERM before SIGKILL.
TERM_GRACE_S = 2.0

_LIVE = set()            # the processes started here and not yet reaped
_LIVE_LOCK = threading.Lock()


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


def start(cmd, own_group=True, **popen_args):
    """Popen ``cmd`` in the source tree with yade_env() and no stdin, registered for
    :func:`end_all`; ``own_group``: in a new session (its own process group), out of reach of the
    terminal's Ctrl-C (this process ends it).  A dask worker's process stays in the worker's
    group (``own_group`` False): the worker, not this module, is what a Ctrl-C ends."""
    popen_args.setdefault("cwd", ROOT)
    popen_args.setdefault("env", yade_env())
    popen_args.setdefault("stdin", subprocess.DEVNULL)   # not the terminal's: it is in another group
    proc = subprocess.Popen(cmd, start_new_session=own_group, **popen_args)
    proc.own_group = own_group
    with _LIVE_LOCK:
        _LIVE.add(proc)
    return proc


def wait(proc):
    """Wait for ``proc`` to end (and forget it); returns its return code."""
    code = proc.wait()
    with _LIVE_LOCK:
        _LIVE.discard(proc)
    return code


def run(cmd, own_group=True, **popen_args):
    """:func:`start` ``cmd`` and wait for it, its output captured as text; returns a
    subprocess.CompletedProcess.  Interrupted (Ctrl-C, any exception), the process group is
    ended before the exception goes on."""
    popen_args.setdefault("stdout", subprocess.PIPE)
    popen_args.setdefault("stderr", subprocess.PIPE)
    proc = start(cmd, own_group, text=True, **popen_args)
    try:
        out, err = proc.communicate()
    except BaseException:
        end(proc)
        raise
    wait(proc)
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


def end(proc):
    """End ``proc``'s process group (SIGTERM; SIGKILL to what is left after TERM_GRACE_S, the
    leader's children too) and reap ``proc``; a process in its parent's group (``own_group``
    False) is signalled alone."""
    grouped = getattr(proc, "own_group", False)
    for sig, grace in ((signal.SIGTERM, TERM_GRACE_S), (signal.SIGKILL, None)):
        try:
            if grouped:
                os.killpg(proc.pid, sig)
            elif proc.poll() is None:
                proc.send_signal(sig)
        except (ProcessLookupError, PermissionError):   # the group is gone
            pass
        try:
            proc.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            pass
    with _LIVE_LOCK:
        _LIVE.discard(proc)


def end_all():
    """End every process group started here that is still running; returns how many there were."""
    with _LIVE_LOCK:
        live = list(_LIVE)
    for proc in live:
        end(proc)
    return len(live)


def describe_exit(code):
    """A process's return code in words: 'signal 9 (SIGKILL)' or 'exit status 1'."""
    if code is not None and code < 0:
        try:
            return "signal %d (%s)" % (-code, signal.Signals(-code).name)
        except ValueError:
            return "signal %d" % -code
    return "exit status %s" % code


def log_tail(path, lines=LOG_TAIL_LINES):
    """The last ``lines`` lines of the log at ``path`` ([] when it cannot be read)."""
    try:
        with open(path, errors="replace") as fh:
            return fh.read().splitlines()[-lines:]
    except OSError:
        return []
