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
#: Keys a result may carry besides (records written before them lack them): the time step for a DEM
#: code that moves the plane at one constant speed, at the calibrated parameter (the calibrate step,
#: analysis.numerics.sampling.constant_speed_recommendation; docs/physics.md#time-step-per-schedule).
CONSTANT_SPEED_KEYS = {
    "constant_speed_plate_speed_m_s": "m/s; the plane speed V (the study's simulation.plate_speed_m_s)",
    "constant_speed_tolerance": "-; the relative pull-off error the step keeps (1e-2)",
    "constant_speed_dt_s": "s; the largest time step whose worst-placed sample misses the pull-off by "
                           "at most the tolerance at V",
    "constant_speed_dt_fraction": "-; constant_speed_dt_s / the Rayleigh step (above 1: sampling does not "
                                  "limit the step)",
    "constant_speed_increment_m": "m; V constant_speed_dt_s, the overlap increment per step at the bound",
}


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
