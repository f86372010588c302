"""The one reader of a results folder's uncertainty record, ``<folder>/uncertainty.json`` (made by
``python -m analysis uncertainty`` and by the study when the parameter file carries sd / interval;
its content: analysis/findings/uncertainty.py).  Standard library only.

The record says what it was made from, under ``made_from``: ``{"parameter_set_hash": the
parameter set's hash (analysis/run/identity.py; shown, not compared), "values": {key: value} of
the parameters the propagation reads, "inputs": {key: [kind, ...]} the sd / interval the parameter
file gave}``.  The sd / interval are not part of the parameter set's identity, and that identity
leaves out the keys a profile's sweeps vary: so the values and the sd / interval themselves are
compared.  :func:`read_current` gives the record only when both match the current parameter file;
otherwise (a record left by earlier inputs, or made before the record said what it came from) it
is ignored with a one-line warning naming the file, so that no report or export shows a band the
current inputs do not give.
"""
import json
import os
import sys

from analysis.errors import InputValueError
from analysis.records.io import read_json_object

#: The record's file in a results folder.
RECORD_NAME = "uncertainty.json"
#: The record's key holding what it was made from.
MADE_FROM = "made_from"


def record_path(results_dir):
    """Where the uncertainty record of a results folder lives."""
    return os.path.join(results_dir, RECORD_NAME)


def read_uncertainty_record(results_dir):
    """The uncertainty record of ``results_dir`` (a dict), None when the folder has none; a
    one-line InputValueError when it cannot be read or is not a JSON object.  It is not checked
    against any parameter file: the report and the export read it through :func:`read_current`."""
    return read_json_object(record_path(results_dir), InputValueError)


def made_from(parameter_set_hash, values, inputs):
    """The ``made_from`` entry of a record: the parameter set's hash, the ``values`` ({key: value})
    the propagation read and the file's sd / interval ``inputs`` ({key: ("normal", sd) |
    ("uniform", low, high)}), as JSON stores them."""
    return json.loads(json.dumps({"parameter_set_hash": parameter_set_hash, "values": dict(values),
                                  "inputs": dict(inputs)}))


def _changed(old, new):
    return sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))


def _why_stale(made, current):
    """Why a record's ``made_from`` does not match ``current``, in words ('' if it does)."""
    if not isinstance(made, dict):
        return "it does not say which inputs it was made from (made by an earlier version)"
    why = []
    values = _changed(made.get("values") or {}, current["values"])
    if values:
        why.append("made with other values of %s (parameter set %s, the file's is %s)" % (
            ", ".join(values), made.get("parameter_set_hash"), current["parameter_set_hash"]))
    inputs = _changed(made.get("inputs") or {}, current["inputs"])
    if inputs and not current["inputs"]:
        why.append("the parameter file gives no sd / interval now")
    elif inputs:
        why.append("the sd / interval of %s differ" % ", ".join(inputs))
    return "; ".join(why)


def read_current(results_dir, current, stream=None):
    """The uncertainty record of ``results_dir`` when it was made from ``current`` (the
    :func:`made_from` of the parameter file now: the same values and sd / interval); None when the
    folder has none, and None with one warning line on ``stream`` (default stderr) naming the file
    when it was made from other inputs."""
    record = read_uncertainty_record(results_dir)
    if record is None:
        return None
    why = _why_stale(record.get(MADE_FROM), current)
    if not why:
        return record
    (stream or sys.stderr).write(
        "Warning: %s is ignored: it was not made from the current parameter file (%s); the report and the export "
        "show no band from it (remake it with the study or 'python -m analysis uncertainty --results-dir %s', or "
        "delete it)\n" % (record_path(results_dir), why, results_dir))
    return None
