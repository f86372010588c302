"""The small-strain range of contact theory and the runs the force-overlap figure shows.

A run lies in the small-strain range when its contact radius at zero overlap a_0 (JKR:
(4 pi gamma R*^2 / E*)^(1/3), jkr.snap_in_radius) and its largest overlap delta_max are both
below :data:`SMALL_STRAIN_RATIO` of the particle radius R.  The representative run of a law
(:func:`pick_representative_runs`) lies in it when one does; :func:`strain_of_runs` gives the
ratios of those runs and :func:`small_strain_census` counts the usable runs outside the range
(the figure flags them, analysis.figures.curves; the report words them)."""
import os

import numpy as np

from analysis.findings.selection import main_breakoff, params_or_table, with_numeric_columns
from analysis.findings.stability import THEORY_OVERLAP_RATIO
from analysis.physics import jkr
from analysis.physics import references
from analysis.physics.catalogue import LAWS
from analysis.records.logs import resolve_log_path
from analysis.records.reduce import usable

#: a_0 / R and delta_max / R at or above this are outside small-strain contact theory (the
#: stability map's limit, analysis.findings.stability.THEORY_OVERLAP_RATIO).
SMALL_STRAIN_RATIO = THEORY_OVERLAP_RATIO


def _positive(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if np.isfinite(v) and v > 0 else None


def strain_ratios(row, p):
    """(a_0 / R, delta_max / R) of a reduced row: a_0 the JKR contact radius at zero overlap (None
    for the other laws), delta_max the run's largest overlap (None if unknown), R the particle
    radius."""
    s = references.contact_setup(p)
    R = _positive(row.get("param.particle.radius_m")) or s["radius_m"]
    a0 = None
    gamma = _positive(row.get("parameter"))
    if row.get("law") == "jkr" and gamma:
        E = _positive(row.get("effective_modulus_Pa")) or s["sphere_effective_modulus_Pa"]
        Rs = _positive(row.get("effective_radius_m")) or s["sphere_effective_radius_m"]
        a0 = jkr.JKRCurve(gamma, E, Rs).snap_in_radius / R
    d = _positive(row.get("max_overlap_m"))
    return a0, (d / R if d else None)


def outside_small_strain(row, p):
    """Whether a_0 / R or delta_max / R (:func:`strain_ratios`) is at or above :data:`SMALL_STRAIN_RATIO`."""
    return any(r is not None and r >= SMALL_STRAIN_RATIO for r in strain_ratios(row, p))


def _has_log(row, runs_dir):
    path = resolve_log_path(row, runs_dir)
    return bool(path) and os.path.isfile(path)


def _usable_with_params(df, params):
    """(the parameters, the usable runs of ``df`` with numeric columns)."""
    return params_or_table(df, params), with_numeric_columns(df[usable(df)])


def pick_representative_runs(df, runs_dir=None, per_law=2, params=None):
    """For each law, the usable run (pulloff protocol preferred) with the median parameter of
    those whose runs are all within the small-strain range (of all parameters if none is), at
    its smallest and largest dt fraction, whose log exists: {law: [rows]}."""
    out = {}
    if df is None or len(df) == 0:
        return out
    p, good = _usable_with_params(df, params)
    for law in LAWS:
        sub = good[good["law"] == law]
        if sub.empty:
            continue
        sub = sub[[_has_log(r, runs_dir) for r in sub.to_dict("records")]]
        if sub.empty:
            continue
        if (sub["protocol"] == "pulloff").any():
            sub = sub[sub["protocol"] == "pulloff"]
        sub, _ = main_breakoff(sub) if law == "jkr" else (sub, None)
        if sub["parameter"].notna().any():
            outside = sub.assign(_out=[outside_small_strain(r, p) for r in sub.to_dict("records")])
            inside = outside.groupby("parameter")["_out"].any()
            pars = np.asarray(sorted(inside.index[~inside.to_numpy()] if (~inside).any() else inside.index), float)
            pick = pars[len(pars) // 2]
            sub = sub[np.isclose(sub["parameter"], pick, rtol=1e-9)]
        sub = sub.sort_values("dt_fraction")
        rows = [sub.iloc[0]] + ([sub.iloc[-1]] if len(sub) > 1 and per_law > 1 else [])
        out[law] = [r.to_dict() for r in rows]
    return out


def strain_of_runs(df, runs_dir=None, params=None):
    """The representative runs of the force-overlap figure with their small-strain ratios: a list
    of {run_id, law, parameter, dt_fraction, a0_over_R, max_overlap_over_R, outside}."""
    p = params_or_table(df, params)
    out = []
    for law, rows in pick_representative_runs(df, runs_dir, params=p).items():
        for r in rows:
            a0, d = strain_ratios(r, p)
            out.append({"run_id": r["run_id"], "law": law, "parameter": r.get("parameter"),
                        "dt_fraction": r.get("dt_fraction"), "a0_over_R": a0, "max_overlap_over_R": d,
                        "outside": outside_small_strain(r, p)})
    return out


def small_strain_census(df, params=None):
    """Per law, of the usable runs: {law: (runs outside the small-strain range, usable runs,
    smallest parameter outside it or None)}."""
    out = {}
    if df is None or len(df) == 0:
        return out
    p, good = _usable_with_params(df, params)
    for law in LAWS:
        rows = good[good["law"] == law].to_dict("records")
        if rows:
            outside = [r for r in rows if outside_small_strain(r, p)]
            pars = [r["parameter"] for r in outside if r.get("parameter") is not None and np.isfinite(r["parameter"])]
            out[law] = (len(outside), len(rows), min(pars) if pars else None)
    return out
