"""Reduce a directory of YADE run records to one tidy table (one row per run).

A runs directory holds, possibly in sub-folders, one JSON *summary* per run and its CSV log
beside it.  A summary is any ``*.json`` whose top-level object has the keys ``law`` and
``outcome``; other JSON files are ignored.  A ``*.json`` that is not valid JSON at all is taken
to be a damaged summary: it gets a row flagged ``summary-unreadable`` (nothing is dropped).

Besides the fixed columns (:data:`BASE_COLUMNS`) and the ``param.<dotted key>`` columns, every
other scalar top-level key of a summary (``outcome_reason``, ``weight_N``, ...) becomes a column of
its own name.

Every row carries a ``status``: ``ok`` or a ';'-joined list of flags (see :data:`FLAGS`), and a
``status_detail`` with the reasons in words.  Incomplete or inconsistent runs are flagged, never
silently dropped; the analyses downstream (convergence, figures, calibration) pick the runs they
can trust with :func:`usable`.

Paths in the table (``summary_path``, ``log_path``) are relative to the runs directory, which is
in the ``runs_dir`` column as it was given, so that a reduced table stays valid when the results
folder is moved as a whole.
"""
import csv
import json
import math
import os

import pandas as pd

from analysis.config import params as params_mod
from analysis.errors import InputFileError, InputValueError
from analysis.records import summaries
from analysis.records.io import atomic_write_text
from analysis.records.schema import (COHESIVE_LAWS, COMPLETED_OUTCOMES, LAW_PARAMETER_NAME, LAWS, NOT_RUN_OUTCOMES,
                                     OUTCOMES, PROTOCOLS, PULLOFF_OUTCOMES, UNSTABLE)

#: The flags a row's ``status`` may carry, in the order they are listed.
FLAGS = (
    "summary-unreadable",  # the *.json is not valid JSON: the row holds what the file name tells
    "log-missing",         # no 'log' key, or the CSV it names does not exist
    "log-truncated",       # too few rows for steps/log_stride, malformed or partial last line,
                           # or no newline at the end of the file
    "log-malformed",       # a row before the last one has the wrong number of fields
    "inconsistent",        # the summary contradicts itself (see status_detail)
)
STATUS_OK = "ok"

PARAM_PREFIX = "param."

#: Base columns of the reduced table, in order; the ``param.<dotted key>`` columns follow.
BASE_COLUMNS = (
    "run_id", "summary_path", "log_path", "runs_dir", "law", "protocol", "outcome", "stable",
    "peak_tensile_force_N", "reference_force_N", "relative_error", "parameter", "parameter_name",
    "breakoff", "dt_fraction", "dt_s", "dt_rayleigh_s", "steps", "wall_time_s",
    "peak_overlap_m", "effective_radius_m", "effective_modulus_Pa", "yade_version",
    "summary_run_id", "log_rows", "status", "status_detail",
)

#: Tolerance of the relative_error consistency check: |rel - |peak-ref|/ref|.
RELATIVE_ERROR_TOL = 1e-9

#: Slack of the row-count check: a log may legitimately miss the last partial stride and the
#: first row, so a log is short only with fewer than steps // log_stride - LOG_ROW_SLACK rows.
LOG_ROW_SLACK = 1
DEFAULT_LOG_STRIDE = 1


# --- small helpers ---------------------------------------------------------------------------
def _num(value, name, problems):
    """JSON value -> float (NaN for null/missing); non-numbers are reported in ``problems``."""
    if value is None:
        return math.nan
    if isinstance(value, bool):
        problems.append("%s = %r is not a number" % (name, value))
        return math.nan
    if isinstance(value, (int, float)):
        return float(value)
    try:
        return float(value)
    except (TypeError, ValueError):
        problems.append("%s = %r is not a number" % (name, value))
        return math.nan


def _is_num(x):
    return isinstance(x, float) and not math.isnan(x)


def _flatten_params(params, prefix=""):
    """The summary's params (flat dotted keys, or nested dicts) -> {dotted key: scalar}."""
    out = {}
    if not isinstance(params, dict):
        return out
    for key, value in params.items():
        dotted = prefix + str(key)
        if isinstance(value, dict):
            out.update(_flatten_params(value, dotted + "."))
        elif isinstance(value, (list, tuple)):
            out[dotted] = json.dumps(value)
        else:
            out[dotted] = value
    return out


def _join_flags(flags):
    ordered = [f for f in FLAGS if f in flags] + sorted(f for f in flags if f not in FLAGS)
    return ";".join(ordered) if ordered else STATUS_OK


# --- discovery -------------------------------------------------------------------------------
def find_summaries(runs_dir):
    """Every run summary under ``runs_dir``: list of (path, data or None, error or None).

    ``data`` is the parsed object of a summary; a ``*.json`` that does not parse is returned
    with ``data = None`` and the parse error (a damaged summary).  Valid JSON without the keys
    ``law`` and ``outcome`` is not a summary and is left out, and so are hidden files and
    folders (the runner's ``.batches``).
    """
    if not os.path.isdir(runs_dir):
        raise InputFileError("runs directory %r does not exist or is not a directory" % runs_dir)
    found = []
    for folder, dirs, files in os.walk(runs_dir):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))   # .batches etc.: machinery
        for name in sorted(files):
            if not name.endswith(".json") or name.startswith("."):
                continue
            path = os.path.join(folder, name)
            try:
                data = summaries.read_summary(path)
            except summaries.SummaryUnreadable as exc:
                if exc.reason != summaries.NOT_AN_OBJECT:   # valid JSON but no object: not a summary
                    found.append((path, None, exc.reason))
                continue
            if summaries.is_summary(data):
                found.append((path, data, None))
    return found


def check_log(path, steps=None, stride=None, empty_ok=False):
    """Completeness of one CSV log.

    Returns a dict: ``rows`` (data rows), ``columns`` (header names), ``last_step`` (the last
    row's ``step`` when it parses), ``flags`` (subset of log-truncated / log-malformed) and
    ``problems`` (the reasons, in words).  ``steps``/``stride``: the summary's step count and
    the steps per logged row (the log stride, or output interval / dt), for the row-count check
    (skipped when either is unknown).  ``empty_ok``: a header without data rows is complete (a
    run refused before its first step, schema.NOT_RUN_OUTCOMES).
    """
    flags, problems = set(), []
    with open(path, "rb") as fh:
        raw = fh.read()
    text = raw.decode("utf-8", errors="replace")
    if not text:
        return {"rows": 0, "columns": [], "last_step": math.nan,
                "flags": {"log-truncated"}, "problems": ["log is empty"]}
    if not text.endswith("\n"):
        flags.add("log-truncated")
        problems.append("log does not end with a newline (partial last line)")
    lines = [ln for ln in text.splitlines() if ln.strip()]
    header = next(csv.reader([lines[0]])) if lines else []
    header = [h.strip() for h in header]
    rows = lines[1:]
    n_bad_middle = 0
    last_step = math.nan
    step_col = header.index("step") if "step" in header else None
    n_commas = len(header) - 1
    for line in rows[:-1]:
        # numeric logs have no quoted fields: counting separators is enough (and fast)
        if line.count(",") != n_commas and len(next(csv.reader([line]))) != len(header):
            n_bad_middle += 1
    if rows:
        fields = next(csv.reader([rows[-1]]))
        ok = len(fields) == len(header)
        if ok:
            try:
                values = [float(f) for f in fields]
            except ValueError:
                ok = False
            else:
                if step_col is not None:
                    last_step = values[step_col]
        if not ok:
            flags.add("log-truncated")
            problems.append("last log row is malformed (%d fields, header has %d)" % (len(fields), len(header)))
    if n_bad_middle:
        flags.add("log-malformed")
        problems.append("%d log row(s) before the last have the wrong number of fields" % n_bad_middle)
    if not rows and not empty_ok:
        flags.add("log-truncated")
        problems.append("log has a header but no data rows")
    elif steps is not None and stride and _is_num(float(steps)) and steps > 0:
        expected = int(int(steps) / float(stride))
        if len(rows) < expected - LOG_ROW_SLACK:
            flags.add("log-truncated")
            problems.append("log has %d data rows, expected about %d (steps %d / steps per row %.6g)"
                            % (len(rows), expected, int(steps), stride))
    return {"rows": len(rows), "columns": header, "last_step": last_step,
            "flags": flags, "problems": problems}


# --- one run ---------------------------------------------------------------------------------
def _consistency(s, law, outcome, stable, peak, ref, rel, parameter, problems):
    """Self-consistency checks of one summary; appends reasons to ``problems``."""
    if law not in LAWS:
        problems.append("unknown law %r" % (law,))
    if outcome not in OUTCOMES:
        problems.append("unknown outcome %r" % (outcome,))
    protocol = s.get("protocol")
    if protocol is not None and protocol not in PROTOCOLS:
        problems.append("unknown protocol %r" % (protocol,))
    if not isinstance(stable, bool):
        problems.append("stable = %r is not true/false" % (stable,))
    has_peak = _is_num(peak)
    if stable is False and has_peak:
        problems.append("stable is false but a peak force %.6g N is given" % peak)
    if outcome == UNSTABLE and has_peak:
        problems.append("outcome unstable with a peak force %.6g N" % peak)
    if outcome == UNSTABLE and stable is True:
        problems.append("outcome unstable but stable is true")
    if outcome in COMPLETED_OUTCOMES and not has_peak:
        problems.append("outcome %s but the peak force is null" % outcome)
    if has_peak and (not math.isfinite(peak) or peak < 0.0):
        problems.append("peak force %r N is not a finite magnitude >= 0" % peak)
    if has_peak and _is_num(ref) and ref > 0.0:
        expected = abs(peak - ref) / ref
        if not _is_num(rel):
            problems.append("relative_error is null although peak and reference are given "
                            "(expected %.6g)" % expected)
        elif abs(rel - expected) > RELATIVE_ERROR_TOL * max(1.0, abs(expected)):
            problems.append("relative_error %.10g disagrees with |peak-ref|/ref = %.10g" % (rel, expected))
    elif _is_num(rel) and not has_peak:
        problems.append("relative_error %.6g given without a peak force" % rel)
    if law in COHESIVE_LAWS and not _is_num(parameter):
        problems.append("the law parameter (%s) is missing" % LAW_PARAMETER_NAME[law])


def _steps_per_row(pdict, dt_s):
    """Steps per logged row: the log stride, or output interval / dt with EDEM-like output
    (one row per interval); None when unknown."""
    stride = pdict.get("simulation.log_stride", DEFAULT_LOG_STRIDE)
    interval = pdict.get("simulation.output_interval_s")
    if isinstance(interval, (int, float)) and interval > 0 and _is_num(dt_s) and dt_s > 0:
        return max(1.0, interval / dt_s)
    return stride if isinstance(stride, (int, float)) and stride >= 1 else None


def reduce_summary(path, data, runs_dir, error=None):
    """One row (a dict) of the reduced table for a summary file and its parsed ``data``."""
    rel_summary = os.path.relpath(path, runs_dir)
    folder = os.path.dirname(path)
    stem = os.path.splitext(os.path.basename(path))[0]
    row = {c: None for c in BASE_COLUMNS}
    row.update(run_id=stem, summary_path=rel_summary, runs_dir=runs_dir)
    flags, problems = set(), []
    if data is None:
        flags.add("summary-unreadable")
        problems.append(error or "summary unreadable")
        guess = os.path.join(folder, stem + ".csv")
        if os.path.isfile(guess):
            row["log_path"] = os.path.relpath(guess, runs_dir)
        row.update(status=_join_flags(flags), status_detail="; ".join(problems))
        return row

    law = data.get("law")
    pdict = _flatten_params(data.get("params") or {})
    if data.get("params") is not None and not isinstance(data.get("params"), dict):
        problems.append("params is not a mapping")
    outcome = data.get("outcome")
    stable = data.get("stable")
    peak = _num(data.get("peak_tensile_force_N"), "peak_tensile_force_N", problems)
    ref = _num(data.get("reference_force_N"), "reference_force_N", problems)
    rel = _num(data.get("relative_error"), "relative_error", problems)
    pname = LAW_PARAMETER_NAME[law] if law in LAWS else None
    parameter = math.nan
    if pname is not None:
        raw = data.get(pname)
        if raw is None:
            raw = pdict.get("%s.%s" % (law, pname))
        parameter = _num(raw, pname, problems)
    dt_fraction = _num(data.get("dt_fraction", pdict.get("simulation.dt_fraction")), "dt_fraction", problems)
    breakoff = data.get("breakoff", pdict.get("jkr.breakoff")) if law == "jkr" else None
    row.update(
        law=law, protocol=data.get("protocol", pdict.get("simulation.protocol")), outcome=outcome,
        stable=stable if isinstance(stable, bool) else None,
        peak_tensile_force_N=peak, reference_force_N=ref, relative_error=rel,
        parameter=parameter, parameter_name=pname, breakoff=breakoff, dt_fraction=dt_fraction,
        dt_s=_num(data.get("dt_s"), "dt_s", problems),
        dt_rayleigh_s=_num(data.get("dt_rayleigh_s"), "dt_rayleigh_s", problems),
        steps=_num(data.get("steps"), "steps", problems),
        wall_time_s=_num(data.get("wall_time_s"), "wall_time_s", problems),
        peak_overlap_m=_num(data.get("peak_overlap_m"), "peak_overlap_m", problems),
        effective_radius_m=_num(data.get("effective_radius_m"), "effective_radius_m", problems),
        effective_modulus_Pa=_num(data.get("effective_modulus_Pa"), "effective_modulus_Pa", problems),
        yade_version=data.get("yade_version"), summary_run_id=data.get("run_id"),
    )
    _consistency(data, law, outcome, stable, peak, ref, rel, parameter, problems)
    if problems:
        flags.add("inconsistent")

    log_name = data.get("log")
    if not log_name or not isinstance(log_name, str):
        flags.add("log-missing")
        problems.append("the summary names no log")
    else:
        log_path = log_name if os.path.isabs(log_name) else os.path.join(folder, log_name)
        row["log_path"] = os.path.relpath(log_path, runs_dir)
        if not os.path.isfile(log_path):
            flags.add("log-missing")
            problems.append("log %s does not exist" % row["log_path"])
        else:
            steps = row["steps"]
            info = check_log(log_path, None if not _is_num(steps) else steps, _steps_per_row(pdict, row["dt_s"]),
                             empty_ok=_refused_before_running(outcome, steps))
            row["log_rows"] = info["rows"]
            flags |= info["flags"]
            problems += info["problems"]
    row.update(status=_join_flags(flags), status_detail="; ".join(problems))
    # any other scalar the summary carries (outcome_reason, weight_N, ...), under its own name
    for key, value in data.items():
        if (key not in row and key not in _NOT_COPIED and not key.startswith(PARAM_PREFIX)
                and (value is None or isinstance(value, (str, int, float, bool)))):
            row[key] = value
    for key, value in pdict.items():
        row[PARAM_PREFIX + key] = value
    _flag_unsettled(row, data)
    return row


def _flag_unsettled(row, data):
    """An unsettled read-out (the summary's ``readout_settled`` false: the pair still moved at the
    end of the final hold) is no constant force: ``readout_force_N`` is nulled, its value kept as
    ``unsettled_readout_force_N``, and status_detail says so (the status stays ok: the per-step
    measurements of the run hold)."""
    if data.get("readout_settled") is not False:
        return
    row["unsettled_readout_force_N"], row["readout_force_N"] = row.get("readout_force_N"), None
    note = ("read-out unsettled (force change %s, kinetic energy ratio %s over the last %s saved rows): no "
            "constant force" % (data.get("readout_force_change"), data.get("readout_kinetic_energy_ratio"),
                               data.get("readout_settle_samples")))
    row["status_detail"] = "; ".join(x for x in (row.get("status_detail"), note) if x)


_NOT_COPIED = {"params", "log", "run_id"}


def _refused_before_running(outcome, steps):
    """A run that never stepped: refused by a validity criterion (schema.NOT_RUN_OUTCOMES) or by
    the stability guard before its first step (outcome unstable, 0 steps).  Its log is its header
    alone, which is complete, not truncated."""
    return steps == 0 and (outcome in NOT_RUN_OUTCOMES or outcome == UNSTABLE)


# --- the table -------------------------------------------------------------------------------
def reduce_runs(runs_dir):
    """One tidy row per run under ``runs_dir`` (a pandas DataFrame); see the module doc.

    Raises OSError if ``runs_dir`` is not a directory and ValueError if it holds no summary.
    """
    found = find_summaries(runs_dir)
    if not found:
        raise InputValueError("no run summaries (*.json with keys 'law' and 'outcome') under %s" % runs_dir)
    rows = [reduce_summary(path, data, runs_dir, err) for path, data, err in found]
    # run_id is the summary's file stem; where stems repeat (runs/<id>/summary.json) it is the
    # summary's path relative to runs_dir, without '.json'.
    stems = pd.Series([r["run_id"] for r in rows])
    dup = set(stems[stems.duplicated(keep=False)])
    for r in rows:
        if r["run_id"] in dup:
            r["run_id"] = os.path.splitext(r["summary_path"])[0].replace(os.sep, "/")
    df = pd.DataFrame(rows)
    param_cols = sorted(c for c in df.columns if c.startswith(PARAM_PREFIX))
    extra_cols = sorted(c for c in df.columns if c not in BASE_COLUMNS and not c.startswith(PARAM_PREFIX))
    df = df.reindex(columns=list(BASE_COLUMNS) + extra_cols + param_cols)
    _none_for_missing(df)
    return df.sort_values("summary_path", kind="stable").reset_index(drop=True)


_TEXT_COLUMNS = ("breakoff", "law", "protocol", "outcome", "parameter_name")


def _none_for_missing(df):
    """Missing text cells as None, not NaN (object dtype: pandas >= 3 would make str columns
    that turn None back into NaN)."""
    for c in _TEXT_COLUMNS:
        col = df[c].astype(object)
        df[c] = col.where(col.notna(), None)


def usable(df, outcomes=PULLOFF_OUTCOMES):
    """Boolean mask of the runs an analysis may trust: status ok, stable, an outcome in
    ``outcomes`` (default: pulled-off; COMPLETED_OUTCOMES adds the seed protocol's lifted-off),
    with a finite positive peak force and a positive dt fraction."""
    if df is None or len(df) == 0:
        return pd.Series([], dtype=bool)
    stable = df["stable"].map(lambda v: v is True or v == 1 or str(v).lower() == "true")
    peak = pd.to_numeric(df["peak_tensile_force_N"], errors="coerce")
    dt = pd.to_numeric(df["dt_fraction"], errors="coerce")
    return ((df["status"] == STATUS_OK) & stable & df["outcome"].isin(list(outcomes))
            & (peak > 0) & (dt > 0)).fillna(False).astype(bool)


def write_reduced(df, path):
    """Write the reduced table as CSV atomically (analysis.records.io); returns path."""
    atomic_write_text(path, df.to_csv(index=False, float_format="%.17g"))
    return path


def read_reduced(path):
    """Read a reduced table written by :func:`write_reduced` (types normalised)."""
    if not os.path.isfile(path):
        raise InputFileError("reduced table %r does not exist" % path)
    try:
        df = pd.read_csv(path, low_memory=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputValueError("%s: not a readable CSV table: %s" % (path, str(exc).splitlines()[0]))
    missing = [c for c in ("run_id", "law", "outcome", "status", "peak_tensile_force_N") if c not in df.columns]
    if missing:
        raise InputValueError("%s: not a reduced table (missing column(s) %s)" % (path, ", ".join(missing)))
    for c in BASE_COLUMNS:
        if c not in df.columns:
            df[c] = None

    def to_bool(v):
        if isinstance(v, bool):
            return v
        s = str(v).strip().lower()
        return True if s in ("true", "1", "1.0") else False if s in ("false", "0", "0.0") else None
    df["stable"] = df["stable"].map(to_bool).astype(object)
    df["status"] = df["status"].fillna("").astype(str)
    _none_for_missing(df)
    return df


def load_table(path):
    """A reduced table from a CSV written by :func:`write_reduced`, or reduced afresh from a
    runs directory."""
    if os.path.isdir(path):
        return reduce_runs(path)
    return read_reduced(path)


def params_from_table(df, fallback=None):
    """The resolved parameters the runs shared, as a dict of dotted keys.

    For each ``param.<key>`` column the most common value among the rows (sweeps vary some
    keys; the physical constants are shared); keys no run recorded come from ``fallback``
    (default: ``params/default.yaml``).
    """
    base = dict(fallback if fallback is not None else params_mod.load())
    if df is not None and len(df):
        for col in df.columns:
            if not col.startswith(PARAM_PREFIX):
                continue
            values = df[col].dropna()
            if len(values):
                v = values.mode().iloc[0] if len(values.unique()) > 1 else values.iloc[0]
                if hasattr(v, "item"):
                    v = v.item()
                base[col[len(PARAM_PREFIX):]] = v
    return base


def status_counts(df):
    """Counts by status and by outcome: dict of dicts (for the CLI and the report)."""
    return {"runs": int(len(df)),
            "by_status": {str(k): int(v) for k, v in df["status"].fillna("").value_counts().sort_index().items()},
            "by_outcome": {str(k): int(v) for k, v in df["outcome"].fillna("(unknown)").value_counts().sort_index().items()},
            "by_law": {str(k): int(v) for k, v in df["law"].fillna("(unknown)").value_counts().sort_index().items()},
            "usable": int(usable(df).sum())}
