"""The two files a sweep's runs are written to (``python -m analysis sweep --table/--list``, and
the yade-batch runner): the yade-batch parameter table of ``yade_scripts/pulloff.py`` and the
JSON run list.  The runs themselves come from :func:`analysis.config.sweep.expand` (objects with
``run_id``, ``overrides`` and ``as_dict()``); this module only fixes the files' format and
writes them atomically.
"""
import json

import numpy as np

from analysis.errors import InputError
from analysis.records.io import atomic_write_text

#: The table's header: the script's own option names.
BATCH_TABLE_COLUMNS = ("description", "params", "out", "set")


def write_run_list(runs, path, params_path):
    """JSON list for the in-process runner: params file and each run's id and overrides."""
    data = {"params": params_path, "runs": [r.as_dict() for r in runs]}
    atomic_write_text(path, json.dumps(data, indent=1, default=_json_default))


def batch_table_text(runs, params_path, out_dir):
    """The text of a yade-batch parameter table for ``yade_scripts/pulloff.py``.

    Columns are the script's own option names: ``description`` (the run id, which yade-batch
    also uses to name the job's log), ``params``, ``out`` and ``set`` (the overrides as
    ``KEY=VALUE`` joined by ``;``: table cells cannot hold dotted names as columns).  A cell
    with white space (a path given by the user) cannot be written: :class:`InputError`.
    """
    lines = [" ".join(BATCH_TABLE_COLUMNS)]
    for r in runs:
        cell = ";".join("%s=%s" % (k, _yaml_scalar(v)) for k, v in r.overrides.items())
        for text in (r.run_id, params_path, out_dir, cell):
            if any(c.isspace() for c in text):
                raise InputError("yade-batch table cell %r contains white space" % text)
        lines.append(" ".join([r.run_id, params_path, out_dir, cell]))
    return "\n".join(lines) + "\n"


def write_batch_table(runs, path, params_path, out_dir):
    """Write :func:`batch_table_text` to ``path`` (atomically)."""
    atomic_write_text(path, batch_table_text(runs, params_path, out_dir))


def _yaml_scalar(v):
    """A value as the YAML scalar the script's ``--set`` parses back to the same value."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _json_default(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    raise TypeError(type(v))


__all__ = ["BATCH_TABLE_COLUMNS", "write_run_list", "batch_table_text", "write_batch_table"]
