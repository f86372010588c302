"""A bulk test's record: ``<run_id>.csv`` (the tension stage's rows) beside ``<run_id>.json``
(the summary: analysis.simulation.bulk.summary), in the runs folder of a bulk study
(``<results>/bulk/runs``).  Standard library only: YADE's interpreter writes it.

The summary's ``kind`` is ``bulk``; the runner's accounting reads only its ``run_id`` and
``outcome`` (analysis/run), the reader here the rest.
"""
import os

from analysis.records.io import atomic_write_json, atomic_write_text, log_csv_text
from analysis.records.summaries import log_path, read_summary, summary_path  # noqa: F401 - one naming of the files

#: The tension stage's log columns, with unit and meaning (stresses positive in tension).
BULK_LOG_COLUMN_DOC = {
    "time_s": "s; simulated time at the end of the row's samples",
    "step": "-; step index at the end of the row's samples",
    "strain": "-; strain of the cell along z since the start of the tension (L_z / L_z0 - 1)",
    "loading_stress_Pa": "Pa; the test's stress: sigma_zz (uniaxial) or the mean stress tr(sigma)/3 (isotropic), "
                         "mean of the row's bulk.smoothing_samples samples of utils.getStress()",
    "stress_xx_Pa": "Pa; sigma_xx, mean of the row's samples",
    "stress_yy_Pa": "Pa; sigma_yy, mean of the row's samples",
    "stress_zz_Pa": "Pa; sigma_zz, mean of the row's samples",
    "contacts": "-; number of contacts at the end of the row",
    "unbalanced_force": "-; YADE's utils.unbalancedForce() at the end of the row",
}
BULK_LOG_COLUMNS = tuple(BULK_LOG_COLUMN_DOC)
#: The summary's kind (a pull-off summary has none).
BULK_KIND = "bulk"


def write_bulk_record(out_dir, run_id, summary, rows):
    """Write the log, then the summary, each atomically; returns the summary's path."""
    os.makedirs(out_dir, exist_ok=True)
    atomic_write_text(log_path(out_dir, run_id), log_csv_text(BULK_LOG_COLUMNS, rows))
    return atomic_write_json(summary_path(out_dir, run_id), summary)


def is_bulk_summary(summary):
    """Whether a summary dict is a bulk test's."""
    return isinstance(summary, dict) and summary.get("kind") == BULK_KIND


def read_bulk_summaries(runs_dir):
    """Every bulk summary in ``runs_dir`` (sorted by run id); unreadable files are skipped and
    returned apart: (summaries, [(path, reason), ...])."""
    out, bad = [], []
    if not os.path.isdir(runs_dir):
        return out, bad
    for name in sorted(os.listdir(runs_dir)):
        if not name.endswith(".json") or name == "parameter_set.json":
            continue
        path = os.path.join(runs_dir, name)
        try:
            s = read_summary(path)
        except Exception as exc:   # noqa: BLE001 - one unreadable file is reported, not fatal
            bad.append((path, str(exc)))
            continue
        if is_bulk_summary(s):
            out.append(s)
    return out, bad


def read_bulk_log(runs_dir, run_id):
    """A bulk test's log as a pandas DataFrame."""
    import pandas as pd
    return pd.read_csv(log_path(runs_dir, run_id))
