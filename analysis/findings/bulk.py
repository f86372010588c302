"""What the bulk tensile tests show: sigma_DEM against eq (2) and Rumpf's form, per configuration,
with the seed spread; and the bulk-corrected pair force (docs/physics.md#bulk-tensile-test).

Reads the bulk summaries (analysis.records.bulk_record); no YADE, no files written.
"""
import math

import numpy as np
import pandas as pd

from analysis.records.schema import MAX_STRAIN, PEAKED

#: The columns of the bulk table, one row per test (units in the names).
TABLE_COLUMNS = ("run_id", "test", "outcome", "n_spheres", "seed", "rolling", "rolling_in_preparation", "friction",
                 "compaction_friction", "compaction_strain_rate_1_s", "unloading_strain_rate_1_s",
                 "pair_force_N", "porosity", "coordination", "mechanical_coordination", "rattlers",
                 "peak_stress_Pa", "peak_strain", "rumpf_molerus_strength_Pa", "rumpf_strength_Pa",
                 "strength_ratio", "rumpf_ratio", "coordination_porosity_product", "inertial_number_at_peak",
                 "quasi_static", "strain_rate_1_s", "strain_rate_factor", "steps", "wall_time_s",
                 "adhesion_relative_difference")
#: A configuration: the tests that differ only by their seed.
GROUP_KEYS = ("test", "n_spheres", "rolling", "rolling_in_preparation", "friction", "compaction_friction",
              "compaction_strain_rate_1_s", "unloading_strain_rate_1_s", "pair_force_N", "strain_rate_factor")
#: Outcomes whose peak is a strength (max-strain: a lower bound, still shown).
STRENGTH_OUTCOMES = (PEAKED, MAX_STRAIN)


def table(summaries):
    """One row per bulk summary (a DataFrame with TABLE_COLUMNS)."""
    rows = []
    for s in summaries:
        if s.get("test") == "shear":   # a yield point of the shear test: analysis.findings.shear
            continue
        plan = s.get("plan") or {}
        unload = (s.get("stages") or {}).get("unloading") or {}
        params = s.get("params") or {}
        peak, rumpf = s.get("peak_stress_Pa"), s.get("rumpf_strength_Pa")
        rows.append({
            "run_id": s.get("run_id"), "test": s.get("test"), "outcome": s.get("outcome"),
            "n_spheres": plan.get("n_spheres"), "seed": plan.get("seed"), "rolling": plan.get("rolling"),
            # keys added after the first bulk study: its summaries lack them, at the "as before" value
            "rolling_in_preparation": bool(params.get("bulk.rolling_in_preparation", True)),
            "friction": plan.get("friction"), "compaction_friction": plan.get("compaction_friction"),
            "compaction_strain_rate_1_s": params.get("bulk.compaction_strain_rate_1_s"),
            "unloading_strain_rate_1_s": params.get("bulk.unloading_strain_rate_1_s"),
            "pair_force_N": plan.get("pair_force_N"), "porosity": s.get("porosity"),
            "coordination": s.get("coordination"), "mechanical_coordination": s.get("mechanical_coordination"),
            "rattlers": s.get("rattlers"), "peak_stress_Pa": peak, "peak_strain": s.get("peak_strain"),
            "rumpf_molerus_strength_Pa": s.get("rumpf_molerus_strength_Pa"), "rumpf_strength_Pa": rumpf,
            "strength_ratio": s.get("strength_ratio"),
            "rumpf_ratio": peak / rumpf if peak is not None and rumpf else None,
            "coordination_porosity_product": s.get("coordination_porosity_product"),
            "inertial_number_at_peak": s.get("inertial_number_at_peak"), "quasi_static": s.get("quasi_static"),
            "strain_rate_1_s": plan.get("strain_rate_1_s"),
            "strain_rate_factor": params.get("bulk.strain_rate_factor", 1.0),
            "steps": s.get("steps"), "wall_time_s": s.get("wall_time_s"),
            "adhesion_relative_difference": unload.get("adhesion_relative_difference"),
        })
    return pd.DataFrame(rows, columns=list(TABLE_COLUMNS))


def spread(values):
    """mean, sd (ddof 1; None for one value), min, max and n of the finite values."""
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if not len(v):
        return {"mean": None, "sd": None, "min": None, "max": None, "n": 0}
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if len(v) > 1 else None,
            "min": float(v.min()), "max": float(v.max()), "n": int(len(v))}


def groups(df):
    """One row per configuration (GROUP_KEYS): the seeds' mean, sd, min and max of the strength,
    its ratios to eq (2) and to Rumpf's form, the porosity and the coordination; only tests whose
    outcome is a strength (STRENGTH_OUTCOMES) and that passed the quasi-static check."""
    if df is None or not len(df):
        return pd.DataFrame()
    ok = df[df["outcome"].isin(STRENGTH_OUTCOMES) & (df["quasi_static"] == True)]  # noqa: E712 - a column
    out = []
    for key, g in ok.groupby(list(GROUP_KEYS), dropna=False):
        row = dict(zip(GROUP_KEYS, key if isinstance(key, tuple) else (key,)))
        row["seeds"] = int(len(g))
        for col in ("peak_stress_Pa", "strength_ratio", "rumpf_ratio", "porosity", "coordination",
                    "coordination_porosity_product"):
            sp = spread(g[col].tolist())
            row[col + "_mean"], row[col + "_sd"] = sp["mean"], sp["sd"]
            row[col + "_min"], row[col + "_max"] = sp["min"], sp["max"]
        row["rumpf_molerus_strength_Pa_mean"] = spread(g["rumpf_molerus_strength_Pa"].tolist())["mean"]
        out.append(row)
    return pd.DataFrame(out)


def rate_check(df):
    """Rate halving: for each configuration run at strain_rate_factor 1 and 0.5 (same seeds), the
    relative change of the mean strength; a list of dicts."""
    if df is None or not len(df):
        return []
    g = groups(df)
    if not len(g):
        return []
    keys = [k for k in GROUP_KEYS if k != "strain_rate_factor"]
    out = []
    for key, sub in g.groupby(keys, dropna=False):
        by = {float(r["strain_rate_factor"]): r for _, r in sub.iterrows()}
        if 1.0 in by and 0.5 in by:
            full, half = by[1.0]["peak_stress_Pa_mean"], by[0.5]["peak_stress_Pa_mean"]
            out.append(dict(zip(keys, key if isinstance(key, tuple) else (key,)),
                            full_rate_Pa=full, half_rate_Pa=half, relative_change=(half - full) / full))
    return out


def loglog_slope(forces_N, strengths_Pa):
    """d ln sigma / d ln F between the points given (least squares); 1.0 with fewer than two forces."""
    x = np.log(np.asarray(forces_N, dtype=float))
    y = np.log(np.asarray(strengths_Pa, dtype=float))
    if len(x) < 2 or float(x.max() - x.min()) < 1e-9:
        return 1.0   # one force (or forces equal to 1e-9): no slope to measure
    return float(np.polyfit(x - x.mean(), y, 1)[0])


def next_force(history, target_Pa):
    """The secant step in log-log of the bulk calibration: from ``history`` [(F, mean sigma), ...]
    (sorted by when they were run) the pair force whose packing should reach ``target_Pa``; the
    slope of the last two points (1.0, sigma proportional to F, with one point)."""
    F, s = history[-1]
    slope = loglog_slope([h[0] for h in history[-2:]], [h[1] for h in history[-2:]]) if len(history) > 1 else 1.0
    if not (slope > 0.1):
        slope = 1.0   # a flat or inverted secant (seed noise) would jump far: take proportionality
    return F * math.exp((math.log(target_Pa) - math.log(s)) / slope)


def seed_roots(force_N, strengths_Pa, target_Pa, slope):
    """Per seed, the pair force that seed's packing needs for ``target_Pa`` (from its strength at
    ``force_N`` and the log-log slope): the seed spread of the bulk-corrected force."""
    return [force_N * (target_Pa / s) ** (1.0 / slope) for s in strengths_Pa if s and s > 0]
