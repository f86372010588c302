"""What the shear tests show: the DEM packing's yield locus tau = C + sigma tan(phi), fitted by
least squares over its yield points (per seed and pooled), against the measured C and phi, and
the tensile strength the locus implies (eq (1): sigma_t = C / tan phi) against the bulk tensile
test's (docs/physics.md#shear-test).

Reads the shear summaries (analysis.simulation.shear.summary); no YADE, no files written.
Stresses positive in compression (normal) and against the shear (tau), as a shear tester gives them.
"""
import math

import numpy as np
import pandas as pd

from analysis.findings.bulk import spread
from analysis.physics import targets
from analysis.records.schema import MAX_STRAIN, PEAKED
from analysis.simulation.shear import SIGN_CONVENTION as SIGNS  # noqa: F401 - the loci's signs, the summaries'

SHEAR = "shear"
#: The columns of the shear table, one row per yield point (units in the names).
TABLE_COLUMNS = ("run_id", "outcome", "n_spheres", "seed", "rolling", "friction", "pair_force_N", "preshear_stress_Pa",
                 "normal_stress_ratio", "normal_stress_target_Pa", "peak_normal_stress_Pa", "peak_shear_stress_Pa",
                 "peak_shear_strain", "peak_stress_ratio", "preshear_normal_stress_Pa", "preshear_shear_stress_Pa",
                 "preshear_stress_ratio", "preshear_relative_change", "preshear_steady",
                 "normal_stress_mean_deviation", "normal_stress_max_deviation", "porosity", "coordination",
                 "inertial_number_at_peak", "quasi_static", "shear_rate_1_s", "steps", "wall_time_s")
#: One yield locus: the yield points that differ only by their normal stress (and seed).
LOCUS_KEYS = ("n_spheres", "rolling", "friction", "pair_force_N", "preshear_stress_Pa")
#: Outcomes whose largest shear stress is a yield point (max-strain: no peak, the largest tau).
POINT_OUTCOMES = (PEAKED, MAX_STRAIN)
#: A locus needs yield points at this many different normal stresses.
MIN_NORMAL_STRESSES = 3


def is_shear(summary):
    return isinstance(summary, dict) and summary.get("test") == SHEAR


def table(summaries):
    """One row per shear summary (a DataFrame with TABLE_COLUMNS); other tests are left out."""
    rows = []
    for s in summaries:
        if not is_shear(s):
            continue
        plan = s.get("plan") or {}
        row = {k: s.get(k) for k in TABLE_COLUMNS}
        row.update({k: plan.get(k) for k in ("n_spheres", "seed", "rolling", "friction", "pair_force_N")})
        rows.append(row)
    return pd.DataFrame(rows, columns=list(TABLE_COLUMNS))


def fit_locus(normal_stresses_Pa, shear_stresses_Pa):
    """Least squares tau = C + sigma tan(phi) over the points.  Returns {cohesion_Pa, tan_phi,
    friction_angle_deg, points, normal_stresses, residual_sd_Pa}, or None with fewer than
    MIN_NORMAL_STRESSES different normal stresses (to 1e-9 relative)."""
    x = np.asarray(normal_stresses_Pa, dtype=float)
    y = np.asarray(shear_stresses_Pa, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    distinct = len(np.unique(np.round(x / (np.abs(x).max() or 1.0), 9))) if len(x) else 0
    if distinct < MIN_NORMAL_STRESSES:
        return None
    # centred: the slope and intercept of the normal equations, exact for points on a line
    xm, ym = x.mean(), y.mean()
    slope = float(((x - xm) * (y - ym)).sum() / ((x - xm) ** 2).sum())
    intercept = float(ym - slope * xm)
    resid = y - (intercept + slope * x)
    return {"cohesion_Pa": intercept, "tan_phi": slope, "friction_angle_deg": math.degrees(math.atan(slope)),
            "points": int(len(x)), "normal_stresses": int(distinct),
            "residual_sd_Pa": float(np.sqrt((resid ** 2).sum() / (len(x) - 2))) if len(x) > 2 else None}


def implied_tensile_strength(cohesion_Pa, tan_phi):
    """Eq (1) of the paper on a locus: sigma_t = C / tan(phi)  [Pa] (None when tan phi <= 0)."""
    if tan_phi is None or not tan_phi > 0:
        return None
    return targets.tensile_strength(cohesion_Pa, math.degrees(math.atan(tan_phi)))



def usable(df):
    """The yield points a locus is fitted to: outcome a yield point and quasi-static."""
    if df is None or not len(df):
        return df
    return df[df["outcome"].isin(POINT_OUTCOMES) & (df["quasi_static"] == True)]  # noqa: E712 - a column


def _tensile_strength_at(tensile_groups, n_spheres, pair_force_N):
    """The bulk tensile test's mean strength (uniaxial, rolling none) at this N and pair force, or None."""
    if tensile_groups is None or not len(tensile_groups) or "pair_force_N" not in tensile_groups:
        return None
    g = tensile_groups[(tensile_groups["test"] == "uniaxial") & (tensile_groups["n_spheres"] == n_spheres)
                       & (tensile_groups["rolling"] == "none")
                       & (np.abs(tensile_groups["pair_force_N"] / pair_force_N - 1.0) <= 1e-6)]
    return float(g["peak_stress_Pa_mean"].iloc[0]) if len(g) else None


def loci(df, cohesion_Pa, friction_angle_deg, F_vdW1_N, tensile_groups=None):
    """One dict per locus (LOCUS_KEYS): the pooled fit, the fit of each seed with its own 3+ normal
    stresses and the seeds' spread of C and phi, the measured C and phi (Table 1 or the parameter
    file), eq (1)'s tensile strength of both loci, and the bulk tensile test's strength at the same
    pair force and N when the tensile table holds it."""
    ok = usable(df)
    if ok is None or not len(ok):
        return []
    measured_t = targets.tensile_strength(cohesion_Pa, friction_angle_deg)
    out = []
    for key, g in ok.groupby(list(LOCUS_KEYS), dropna=False):
        # plain Python numbers (the loci are written as JSON): numpy scalars have .item()
        row = {k: (v.item() if hasattr(v, "item") else v) for k, v in zip(LOCUS_KEYS, key)}
        F = row["pair_force_N"]
        row["force_label"] = "F_vdW,1" if abs(F / F_vdW1_N - 1.0) <= 1e-6 else "F = %.4g N" % F
        row["force_ratio"] = F / F_vdW1_N
        pooled = fit_locus(g["peak_normal_stress_Pa"], g["peak_shear_stress_Pa"])
        row["pooled"] = pooled
        seeds = {}
        for seed, gs in g.groupby("seed"):
            fit = fit_locus(gs["peak_normal_stress_Pa"], gs["peak_shear_stress_Pa"])
            if fit:
                seeds[int(seed)] = fit
        row["per_seed"] = seeds
        row["seeds"] = sorted(int(s) for s in g["seed"].unique())
        row["cohesion_seed"] = spread([f["cohesion_Pa"] for f in seeds.values()])
        row["friction_angle_seed"] = spread([f["friction_angle_deg"] for f in seeds.values()])
        row["points"] = [{"seed": int(r["seed"]), "normal_stress_Pa": float(r["peak_normal_stress_Pa"]),
                          "shear_stress_Pa": float(r["peak_shear_stress_Pa"]), "outcome": r["outcome"]}
                         for _, r in g.iterrows()]
        pre = g[["preshear_normal_stress_Pa", "preshear_shear_stress_Pa"]].dropna()
        row["preshear_point"] = ([float(pre.iloc[:, 0].mean()), float(pre.iloc[:, 1].mean())] if len(pre) else None)
        row["measured_cohesion_Pa"], row["measured_friction_angle_deg"] = cohesion_Pa, friction_angle_deg
        row["measured_tensile_strength_Pa"] = measured_t
        if pooled:
            row["cohesion_ratio"] = pooled["cohesion_Pa"] / cohesion_Pa
            row["friction_angle_difference_deg"] = pooled["friction_angle_deg"] - friction_angle_deg
            row["implied_tensile_strength_Pa"] = implied_tensile_strength(pooled["cohesion_Pa"], pooled["tan_phi"])
        row["tensile_test_strength_Pa"] = _tensile_strength_at(tensile_groups, row["n_spheres"], F)
        row["steady_preshears"] = int((g["preshear_steady"] == True).sum())  # noqa: E712 - a column
        row["largest_normal_stress_deviation"] = float(g["normal_stress_max_deviation"].max())
        row["mean_normal_stress_deviation"] = float(g["normal_stress_mean_deviation"].abs().max())
        out.append(row)
    return out
