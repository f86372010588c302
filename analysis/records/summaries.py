"""The one writer and the one reader of a run record: ``<run_id>.csv`` (the log) beside
``<run_id>.json`` (the summary, its keys: analysis.records.summary_fields).  Standard library
only: YADE's interpreter writes every run's record through :func:`write_record`.

Every other module reads a summary through :func:`read_summary` (or :func:`read_run`), which
raises :class:`SummaryUnreadable`, one line, for a file that cannot be read or is not a JSON
object: no caller parses a summary on its own.
"""
import json
import os

from analysis.errors import InputValueError
from analysis.records.io import atomic_write_json, atomic_write_text, log_csv_text
from analysis.records.schema import LOG_COLUMNS
from analysis.records.summary_fields import SUMMARY_FIELD_DOC, SUMMARY_FIELDS  # noqa: F401 - re-exported

SUMMARY_SUFFIX = ".json"
LOG_SUFFIX = ".csv"
#: The reason of a :class:`SummaryUnreadable` for valid JSON that is not an object.
NOT_AN_OBJECT = "not a JSON object"


class SummaryUnreadable(InputValueError):
    """A run summary that cannot be read, is not JSON, or is not a JSON object.

    ``path`` is the file, ``reason`` the cause in words ("not valid JSON: ...", "cannot read:
    ...", "not a JSON object"); ``str()`` is one line naming both."""

    def __init__(self, path, reason):
        super().__init__("run summary %s: %s" % (path, reason))
        self.path, self.reason = path, reason


def summary_path(out_dir, run_id):
    """The summary file of run ``run_id`` in ``out_dir``."""
    return os.path.join(out_dir, run_id + SUMMARY_SUFFIX)


def log_path(out_dir, run_id):
    """The log file of run ``run_id`` in ``out_dir``."""
    return os.path.join(out_dir, run_id + LOG_SUFFIX)


def write_record(out_dir, run_id, summary, rows):
    """Write ``<out_dir>/<run_id>.csv`` (the log: ``rows`` in LOG_COLUMNS order) and then
    ``<run_id>.json`` (the summary), each atomically (analysis.records.io): a reader that finds
    the summary finds its whole log.  Returns the summary's path."""
    atomic_write_text(log_path(out_dir, run_id), log_csv_text(LOG_COLUMNS, rows))
    return write_summary(out_dir, run_id, summary)


def write_summary(out_dir, run_id, summary):
    """Write the summary ``<out_dir>/<run_id>.json`` alone, atomically; returns its path."""
    return atomic_write_json(summary_path(out_dir, run_id), summary)


def read_summary(path):
    """The summary at ``path`` as a dict; :class:`SummaryUnreadable` (one line) when the file
    cannot be read, is not valid JSON or not a JSON object.  (Whether an object is a run summary,
    keys ``law`` and ``outcome``, is the caller's question: :func:`is_summary`.)"""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (ValueError, UnicodeDecodeError) as exc:
        raise SummaryUnreadable(path, "not valid JSON: %s" % str(exc).splitlines()[0]) from None
    except OSError as exc:
        raise SummaryUnreadable(path, "cannot read: %s" % exc) from None
    if not isinstance(data, dict):
        raise SummaryUnreadable(path, NOT_AN_OBJECT)
    return data


def read_run(out_dir, run_id):
    """The summary of run ``run_id`` in ``out_dir`` (:func:`read_summary`)."""
    return read_summary(summary_path(out_dir, run_id))


def is_summary(data):
    """Whether parsed JSON ``data`` is a run summary: an object with the keys ``law`` and ``outcome``."""
    return isinstance(data, dict) and "law" in data and "outcome" in data


def run_ids(folder):
    """The run ids of the readable summaries directly in ``folder`` (sorted; [] for no folder)."""
    try:
        names = sorted(os.listdir(folder))
    except OSError:
        return []
    ids = []
    for name in names:
        if name.endswith(SUMMARY_SUFFIX) and not name.startswith("."):
            try:
                data = read_summary(os.path.join(folder, name))
            except SummaryUnreadable:
                continue
            if is_summary(data):
                ids.append(name[:-len(SUMMARY_SUFFIX)])
    return ids
