"""The one reader and writer of ``<folder>/parameter_set.json``: the record tying a results (or
runs) folder to one parameter set (what it means and when it is written: analysis/run/identity.py).

The record: ``{"hash": 12 hex digits, "params_file": path or null, "profile": name or null,
"identity": {dotted key: value}}``.  Standard library only.
"""
import os

from analysis.errors import InputValueError
from analysis.records.io import atomic_write_json, read_json_object

FILE_NAME = "parameter_set.json"


class ParameterSetUnreadable(InputValueError):
    """A parameter_set.json that exists but cannot be read or is not a JSON object (one line)."""


def parameter_set_path(folder):
    """The parameter set record of ``folder``."""
    return os.path.join(folder, FILE_NAME)


def read_parameter_set(folder):
    """The parameter set record of ``folder`` (a dict), None when the folder has none;
    :class:`ParameterSetUnreadable` when it exists but cannot be read or is not an object."""
    return read_json_object(parameter_set_path(folder), ParameterSetUnreadable)


def write_parameter_set(folder, record):
    """Write ``record`` as the parameter set of ``folder``, atomically; returns the path."""
    return atomic_write_json(parameter_set_path(folder), record)


def params_file_of(folder):
    """The parameter file ``folder`` was made from (its record's ``params_file``) when that file
    exists; None otherwise (no record, an unreadable one, or a file gone)."""
    try:
        record = read_parameter_set(folder)
    except ParameterSetUnreadable:
        return None
    path = (record or {}).get("params_file")
    return path if isinstance(path, str) and path and os.path.isfile(path) else None
