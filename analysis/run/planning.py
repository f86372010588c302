"""Resume planning: which runs of a list are done, which to make, and which summaries belong to
other parameters.

A run whose summary exists and was made from the same resolved parameters is done (skipped: a
killed study resumes); ``force`` makes it again.  A run that failed (outcome ``error``,
``crashed`` or ``wall-time``: analysis.records.schema.FAILURE_OUTCOMES) is not done.  A summary
made from OTHER resolved parameters is never taken as done nor overwritten: :func:`plan` refuses
(the folder belongs to one parameter set, analysis/run/identity.py) unless ``replace``.
"""
from analysis.config.params import ParamsError
from analysis.records import summaries
from analysis.records.schema import FAILURE_OUTCOMES
from analysis.run.errors import RunnerError
from analysis.simulation.runid import is_neutral


def same_params(summary, resolved):
    """Whether ``summary`` was made from the resolved parameters ``resolved`` (a key the summary
    lacks counts as equal when it is neutral: analysis.simulation.runid.is_neutral)."""
    stored = summary.get("params")
    if not isinstance(stored, dict):
        return False
    for key, value in resolved.items():
        if key not in stored and is_neutral(key, resolved):
            continue   # a key added after the summary was written, at its "as before" value
        if stored.get(key) != value:
            return False
    return True


def _stored(runs_dir, run_id):
    try:
        return summaries.read_run(runs_dir, run_id)
    except summaries.SummaryUnreadable:   # missing or damaged: not done, made again
        return None


def summary_of(runs_dir, run_id, resolved):
    """The run's summary if it exists, is readable and was made from ``resolved``; else None."""
    summary = _stored(runs_dir, run_id)
    return summary if summary is not None and same_params(summary, resolved) else None


def is_done(runs_dir, run_id, resolved):
    """Whether the run's summary exists, is readable, was made from ``resolved`` and is a result
    (a failed run, outcome in FAILURE_OUTCOMES, is made again)."""
    summary = summary_of(runs_dir, run_id, resolved)
    return summary is not None and summary.get("outcome") not in FAILURE_OUTCOMES


def foreign_summary(runs_dir, run_id, resolved):
    """The run's summary if it was made from other resolved parameters (a params dict that
    differs from ``resolved``); None if there is none, or it is this run's, or it has no params."""
    summary = _stored(runs_dir, run_id)
    if summary is None or not isinstance(summary.get("params"), dict):
        return None
    return None if same_params(summary, resolved) else summary


def plan(p, runs, runs_dir, force=False, replace=False):
    """Split ``runs`` into (todo, done) lists of (RunSpec, resolved Params); a run whose
    parameters do not load is to do (resolved None): its batch records the error.  A summary made
    from other resolved parameters is never overwritten: RunnerError, unless ``replace`` (the
    caller's --force-new-parameter-set), when it is made again."""
    todo, done, foreign = [], [], []
    for r in runs:
        try:
            resolved = p.with_overrides(list(r.overrides.items()))
        except ParamsError:
            todo.append((r, None))
            continue
        if not replace and foreign_summary(runs_dir, r.run_id, resolved) is not None:
            foreign.append(r.run_id)
        elif not force and is_done(runs_dir, r.run_id, resolved):
            done.append((r, resolved))
        else:
            todo.append((r, resolved))
    if foreign:
        raise RunnerError("%s holds %d summary(ies) made from other parameters (first: %s.json): not overwritten; "
                          "give another --results-dir (or --runs-dir), or --force-new-parameter-set to replace them"
                          % (runs_dir, len(foreign), foreign[0]))
    return todo, done
