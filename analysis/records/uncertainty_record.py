"""The one reader of a results folder's uncertainty record, ``<folder>/uncertainty.json`` (made by
``python -m analysis uncertainty`` and by the study when the parameter file carries sd / interval;
its content: analysis/findings/uncertainty.py).  Standard library only."""
import json
import os

from analysis.errors import InputValueError

#: The record's file in a results folder.
RECORD_NAME = "uncertainty.json"


def record_path(results_dir):
    """Where the uncertainty record of a results folder lives."""
    return os.path.join(results_dir, RECORD_NAME)


def read_uncertainty_record(results_dir):
    """The uncertainty record of ``results_dir`` (a dict), None when the folder has none; a
    one-line InputValueError when it is not a JSON object."""
    path = record_path(results_dir)
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        return None
    except (ValueError, UnicodeDecodeError) as exc:
        raise InputValueError("%s: not valid JSON: %s" % (path, str(exc).splitlines()[0])) from None
    if not isinstance(data, dict):
        raise InputValueError("%s: not a JSON object" % path)
    return data
