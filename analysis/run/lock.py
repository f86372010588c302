"""The lock of a results (or runs) folder: two studies (or runs) never write into one folder.

``<folder>/.lock`` is flock'ed for the block of :func:`folder_lock` (a killed holder's lock is
released by the OS) and holds the holder's pid, host, start time and command, which a second
caller's one-line refusal names (:class:`analysis.run.errors.FolderBusy`)."""
import contextlib
import datetime
import errno
import fcntl
import json
import os
import socket

from analysis.run.errors import FolderBusy

#: The lock file of a results (or runs) folder.
LOCK_NAME = ".lock"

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
            holder = json.load(fh)   # the lock's holder line (not a run record)
    except (OSError, ValueError):
        holder = {}
    noun = "results folder" if option == "--results-dir" else "runs folder"
    host = holder.get("host")
    return ("%s %s is in use by %s pid %s%s (started %s); wait for it, or give another %s"
            % (noun, folder, holder.get("command", "another study"), holder.get("pid", "?"),
               " on %s" % host if host and host != socket.gethostname() else "", holder.get("started", "?"),
               option))
