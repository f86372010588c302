"""The third-party packages the analysis needs, and the one-line message when one is missing.

Standard library only: this is what ``python -m analysis`` can still import under an interpreter
that lacks the packages (on some machines the first ``python3`` on PATH is such a one).  The
message names another interpreter of this machine that has them all (Debian's ``/usr/bin/python3``,
which ``./run_all.sh`` and YADE use), when there is one.
"""
import os
import subprocess
import sys

#: Import name -> (Debian package, pip distribution).
REQUIRED = {"numpy": ("python3-numpy", "numpy"), "pandas": ("python3-pandas", "pandas"),
            "matplotlib": ("python3-matplotlib", "matplotlib"), "yaml": ("python3-yaml", "pyyaml"),
            "scipy": ("python3-scipy", "scipy"), "markdown": ("python3-markdown", "markdown")}

#: The interpreter ./run_all.sh installs the packages for (Debian's, YADE's own).
DEBIAN_PYTHON = "/usr/bin/python3"


def missing_package(exc):
    """The top-level name of a required package an ImportError is about, else None."""
    name = (getattr(exc, "name", None) or "").split(".")[0]
    return name if name in REQUIRED else None


def has_required_packages(python):
    """Whether the interpreter ``python`` imports every package of REQUIRED (in this environment,
    PYTHONPATH included); False when it cannot be run."""
    try:
        proc = subprocess.run([python, "-c", "import " + ", ".join(sorted(REQUIRED))], capture_output=True,
                              timeout=60, stdin=subprocess.DEVNULL)
    except (OSError, subprocess.SubprocessError):
        return False
    return proc.returncode == 0


def interpreter_with_packages():
    """Another interpreter of this machine that has every required package: ``$PYTHON`` (as
    run_all.sh reads it), Debian's /usr/bin/python3, then each ``python3`` on PATH; None if none.
    Only called on the way to an error, so its few subprocesses cost nothing in a working run."""
    candidates = [os.environ.get("PYTHON"), DEBIAN_PYTHON]
    candidates += [os.path.join(d, "python3") for d in os.environ.get("PATH", "").split(os.pathsep) if d]
    seen = {os.path.realpath(sys.executable)}
    for python in candidates:
        if not python or not os.access(python, os.X_OK):
            continue
        real = os.path.realpath(python)
        if real in seen:
            continue
        seen.add(real)
        if has_required_packages(python):
            return python
    return None


def missing_package_message(name):
    """One line naming the missing package, the interpreter, and the ways out: the interpreter
    that has the packages when there is one, else ./run_all.sh setup; pip install -e . always."""
    debian, pip = REQUIRED[name]
    other = interpreter_with_packages()
    if other is not None:
        uses = " (./run_all.sh uses it)" if other in (DEBIAN_PYTHON, os.environ.get("PYTHON")) else ""
        way = "%s has every package the analysis needs: run '%s -m analysis ...'%s" % (other, other, uses)
    else:
        way = "run ./run_all.sh setup (installs %s for %s)" % (debian, DEBIAN_PYTHON)
    return ("Error: the analysis needs the Python package %r, which %s cannot import: %s, or pip install -e . "
            "(installs %s into this interpreter)" % (name, sys.executable, way, pip))
