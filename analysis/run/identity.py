"""A results folder belongs to one parameter set: ``<folder>/parameter_set.json``.

Run ids encode only the swept keys, so two parameter files (the glass beads, a limestone) give
runs of the same ids; written into one folder they would replace each other's summaries and
``reduced.csv`` would mix two materials.  The folder's first study (or ``run``) writes the
parameter set's identity; a later call with another identity is refused with one line saying
what to do (another ``--results-dir``, or ``--force-new-parameter-set`` to replace it).

The identity is the resolved base parameters without the keys any sweep varies (they differ
between runs of one set; each run's summary keeps its own, checked by planning.summary_of) and
without pure bookkeeping (a wall-clock limit changes no result).  Two identities agree when
their shared keys hold the same values: a key swept by one set and fixed in the other is not
compared, so the quick and the default profile of one material may share a folder (the runner
still refuses any summary made from other resolved parameters).
"""
import hashlib
import json
import os

from analysis.errors import InputError
from analysis.records import parameter_set
from analysis.records.parameter_set import FILE_NAME  # noqa: F401 - the record's file name, for callers
from analysis.simulation.runid import is_neutral
#: Keys that change no result (bookkeeping of the run, not physics or numerics).
BOOKKEEPING = ("simulation.max_wall_time_s",)
#: The command-line option that replaces a folder's parameter set.
REPLACE_OPTION = "--force-new-parameter-set"


class ParameterSetClash(InputError, RuntimeError):
    """The folder holds the runs of another parameter set."""


def swept_keys(p):
    """Every key a sweep of ``p`` sets or varies (all sweeps, not only those selected)."""
    keys = set()
    for sw in (getattr(p, "sweeps", None) or {}).values():
        if isinstance(sw, dict):
            keys.update((sw.get("set") or {}).keys())
            keys.update((sw.get("grid") or {}).keys())
    return keys


def identity(p):
    """The physical identity of resolved params ``p``: {key: value}, JSON-ready."""
    skip = swept_keys(p) | set(BOOKKEEPING)
    # parameters added later, at their "as before" value: earlier results folders keep their identity
    skip |= {k for k in p if is_neutral(k, p)}
    return json.loads(json.dumps({k: p[k] for k in sorted(p) if k not in skip}))


def digest(ident):
    """A short hash of an identity (12 hex digits of SHA-256 of its sorted JSON)."""
    return hashlib.sha256(json.dumps(ident, sort_keys=True).encode()).hexdigest()[:12]


def differences(a, b):
    """The keys both identities hold with different values, sorted."""
    return sorted(k for k in set(a) & set(b) if a[k] != b[k])


def _record(p):
    ident = identity(p)
    return {"hash": digest(ident), "params_file": getattr(p, "path", None),
            "profile": getattr(p, "profile", None), "identity": ident}


def _shown(path):
    if not path:
        return "?"
    rel = os.path.relpath(path)
    return path if rel.startswith("..") else rel


def claim(folder, p, replace=False, write=True):
    """Tie ``folder`` to the parameter set of ``p``: write its parameter_set.json the first time
    (or when ``replace``); raise ParameterSetClash when it holds another set.  Returns the record.
    ``write`` False: only the check (the caller writes once its own checks passed)."""
    new = _record(p)
    try:
        old = parameter_set.read_parameter_set(folder)
    except parameter_set.ParameterSetUnreadable:
        old = {}   # unreadable: refused below unless replaced (it may hide another set)
    if old is not None and not replace:
        changed = differences(old.get("identity") or {}, new["identity"]) if old else ["(unreadable file)"]
        if not changed:
            return old
        raise ParameterSetClash(
            "results folder %s holds the runs of parameter set %s (%s); these parameters are %s (%s), "
            "differing in %s: give another --results-dir, or %s to replace its parameter set (runs from "
            "other parameters are then made again)"
            % (_shown(folder), old.get("hash", "?"), _shown(old.get("params_file")), new["hash"],
               _shown(new["params_file"]), ", ".join(changed[:3]) + (" ..." if len(changed) > 3 else ""),
               REPLACE_OPTION))
    if write:
        parameter_set.write_parameter_set(folder, new)
    return new
