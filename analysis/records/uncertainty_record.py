"""The one reader of a results folder's uncertainty record, ``<folder>/uncertainty.json`` (made by
``python -m analysis uncertainty`` and by the study when the parameter file carries sd / interval;
its content: analysis/findings/uncertainty.py).  Standard library only."""
import os

from analysis.errors import InputValueError
from analysis.records.io import read_json_object

#: The record's file in a results folder.
RECORD_NAME = "uncertainty.json"


def record_path(results_dir):
    """Where the uncertainty record of a results folder lives."""
    return os.path.join(results_dir, RECORD_NAME)


def read_uncertainty_record(results_dir):
    """The uncertainty record of ``results_dir`` (a dict), None when the folder has none; a
    one-line InputValueError when it cannot be read or is not a JSON object."""
    return read_json_object(record_path(results_dir), InputValueError)
