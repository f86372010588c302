"""The calibration record: the JSON the calibrate step (analysis.run.calibrate) writes through
:func:`write_calibration`, read through :func:`load_calibration`, which checks the keys its
readers (the calibration figure, the report, export) use."""
import json
import os

from analysis.errors import InputFileError, InputValueError
from analysis.records.io import atomic_write_json

#: Keys every entry of the calibration's ``results`` list carries.
CALIBRATION_RESULT_KEYS = ("law", "target", "target_force_N", "parameter_name", "analytic_parameter",
                           "simulated_parameter")


def load_calibration(calibration):
    """A calibration dict, from the dict itself or the path of its JSON; None stays None.

    Raises OSError for a missing file and ValueError for invalid JSON, for data without a
    ``results`` list, or for a result lacking one of CALIBRATION_RESULT_KEYS."""
    if calibration is None:
        return None
    if isinstance(calibration, (str, os.PathLike)):
        try:
            with open(calibration, encoding="utf-8") as fh:
                calibration = json.load(fh)
        except FileNotFoundError:
            raise InputFileError("calibration file %s does not exist" % calibration)
        except ValueError as exc:
            raise InputValueError("calibration file %s is not valid JSON: %s" % (calibration, str(exc).splitlines()[0]))
    if not isinstance(calibration, dict) or not isinstance(calibration.get("results"), list):
        raise InputValueError("calibration data must be an object with a 'results' list")
    for i, r in enumerate(calibration["results"]):
        missing = [k for k in CALIBRATION_RESULT_KEYS if not isinstance(r, dict) or k not in r]
        if missing:
            raise InputValueError("calibration result %d lacks %s" % (i, ", ".join(missing)))
    return calibration


def write_calibration(data, path):
    """Write the calibration dict ``data`` as JSON (indent 2) atomically; returns ``path``."""
    return atomic_write_json(path, data, indent=2)
