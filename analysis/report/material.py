"""What the report says depends on the material studied: the paper's glass beads (params/default.yaml's
material and particle values, :func:`analysis.findings.paper.is_paper_material`) get the
comparison with the paper; any other powder gets its own words ("the particle (R = 10 µm)") and
none of the paper's.  Also the recommended time step for this material: the convergence verdict of
the user's own dt sweep (analysis.findings.convergence) capped by this material's stability limit
(the stability map of the results folder where it has an entry at the material's own values, else
the runs' linearised limit at the preload, analysis.numerics.stability, as the runs' summaries
record it; the map's other lines vary E, R, gamma or k over fixed ranges: not this material).
"""
import math
import os

import pandas as pd

from analysis.findings.convergence import MIN_DT_TO_JUDGE
from analysis.findings.paper import is_paper_material
from analysis.findings.stability import measured_limits
from analysis.physics import catalogue
from analysis.records.reduce import usable
from analysis.records.stability_map import read_map
from analysis.report.format import number, percent

__all__ = ["is_paper_material", "particle_phrase", "stability_limit", "recommended_step", "recommendation_lines"]

#: The paper's particle, as its text names it.
PAPER_PARTICLE = "one 100 µm glass bead"
STABILITY_MAP_CSV = "stability_map.csv"


def particle_phrase(p):
    """How the text names one particle: the paper's words for its beads, else 'the particle (R = ... µm)'."""
    if is_paper_material(p):
        return PAPER_PARTICLE
    return "one particle (R = %s µm)" % number(1e6 * float(p["particle.radius_m"]), 4)


#: The stability map's line at the parameter file's own values: every line of
#: yade_scripts/stability_map.py keeps the other values of the file it is given (the study gives
#: it the folder's), the plate-speed line varies only the speed ratio, so its entry at the file's
#: own speed ratio is this material's (JKR, at the file's starting surface energy); the other
#: lines vary E, R, gamma or k over ranges that are the same for every material.
OWN_MAP_LINE = "plate speed"
SPEED_RATIO_COLUMN = "param.simulation.fast_speed_ratio"


def _own_speed_ratio(df):
    """The runs' fast_speed_ratio when they share one (None otherwise, or without the column)."""
    if df is None or not len(df) or SPEED_RATIO_COLUMN not in df:
        return None
    v = pd.to_numeric(df[SPEED_RATIO_COLUMN], errors="coerce").dropna().unique()
    return float(v[0]) if len(v) == 1 else None


def _map_limit(results_dir, law, df=None):
    """The largest stable dt fraction of ``law`` measured by the folder's stability map at this
    material's own values (:data:`OWN_MAP_LINE` at the runs' speed ratio, bracketed, within
    small-strain theory); None without a map or without such an entry (the map's worst line is
    not this material's)."""
    path = os.path.join(results_dir or "", STABILITY_MAP_CSV)
    ratio = _own_speed_ratio(df)
    if not results_dir or ratio is None or not os.path.isfile(path):
        return None
    try:
        limits = measured_limits(read_map(path))
    except (OSError, KeyError, ValueError):
        return None
    values = [x["stable_max_dtf"] for x in limits
              if x["map"] == OWN_MAP_LINE and x["law"] == law and math.isclose(float(x["axis_value"]), ratio)
              and not x["outside_theory"] and x["status"] == "bracketed" and x["stable_max_dtf"]]
    return min(values) if values else None


def _linearised_limit(df, law):
    """The smallest linearised critical dt fraction at the preload of the usable runs of ``law``
    (the summaries' ``linearised_dt_crit_fraction``); None if no run records it."""
    if df is None or not len(df) or "linearised_dt_crit_fraction" not in df:
        return None
    sub = df[usable(df) & (df["law"] == law)]
    v = pd.to_numeric(sub["linearised_dt_crit_fraction"], errors="coerce").dropna()
    v = v[v > 0]
    return float(v.min()) if len(v) else None


def stability_limit(results_dir, df, law):
    """(dt fraction, source in words) of the stability limit of ``law`` for this material; (None,
    None) if unknown.  The folder's stability map gives it where it has an entry at the material's
    own values, else the runs' own linearised limit (the map's other lines are other materials)."""
    m = _map_limit(results_dir, law, df)
    if m is not None:
        return m, ("measured by the stability map of this folder at this parameter file's own values: its %s "
                   "line at the runs' speed ratio %s" % (OWN_MAP_LINE, number(_own_speed_ratio(df))))
    lin = _linearised_limit(df, law)
    if lin is not None:
        return lin, ("the linearised limit at the preload of this material's runs, analysis.numerics.stability; "
                     "the stability section compares it with measured limits")
    return None, None


def recommended_step(finding, limit):
    """The recommended dt fraction: the finding's converged one (groups with enough steps only),
    capped by ``limit``; NaN when the sweep cannot support one."""
    conv = finding.get("recommended_dt_fraction", math.nan) if finding else math.nan
    if conv is None or not conv == conv:
        return math.nan
    return min(conv, limit) if limit else conv


def recommendation_lines(convergence_summary, results_dir, df):
    """One bullet per law of the summary: the recommended time step and what sets it."""
    out = []
    for law, f in (convergence_summary or {}).items():
        proto = "pulloff" if "pulloff" in f["protocols"] else next(iter(f["protocols"]))
        finding = f["protocols"][proto]
        limit, source = stability_limit(results_dir, df, law)
        rec = recommended_step(finding, limit)
        name = catalogue.LAW_DISPLAY_NAME.get(law, law)
        lim_text = ("stability limit %s (%s)" % (percent(limit), source)) if limit else "no stability limit known"
        if not rec == rec:
            out.append("- Recommended time step, %s: none: no group of this law was run at %d or more time "
                       "steps (not enough steps to judge); %s." % (name, MIN_DT_TO_JUDGE, lim_text))
            continue
        by = "the stability limit" if limit and rec < finding["recommended_dt_fraction"] else "the dt sweep"
        out.append("- Recommended time step, %s (protocol %s): **%s of the Rayleigh step** (set by %s): converged "
                   "up to %s in the %d group(s) run at %d or more steps%s; %s." % (
                       name, proto, percent(rec), by, percent(finding["recommended_dt_fraction"]),
                       finding.get("n_judged_groups", 0), MIN_DT_TO_JUDGE,
                       "; %d group(s) with fewer steps not judged" % finding["n_groups_too_few_steps"]
                       if finding.get("n_groups_too_few_steps") else "", lim_text))
    return out
