"""The paper's set-up, whole (issue 16): the non-adhesive-hole configuration's read-outs, the state
each pair ends in, and the paper's four observations checked against them.

The configuration (params/paper_holes.yaml, docs/physics.md#the-papers-set-up-whole): both spheres
free on non-adhesive plates (``simulation.socket_adhesion: off``, the seed protocol), the plane at
a constant speed, data saved at an output interval, Hertz-Mindlin damping from e.  A run of it is
a *baseline* run when every unknown of :data:`UNKNOWNS` has its most common value among these runs
(the profile's assumed value), a *sensitivity* run of unknown U when only U differs.

The read-out is the paper's (analysis.simulation.summary.readout): the force of the last saved
sample of the final hold; only a settled one counts (docs/physics.md#settle-check).  Each run ends
``jammed`` (the lower sphere pressed against the upper plate by the pair), ``lifted-off`` (hanging
from the upper sphere, free of both plates), ``pulled-off`` or another outcome.

The observations (:func:`observations`), each a dict with ``shown`` (True, False, or None when
the runs do not allow a judgement) and the numbers behind it:

- **fig2a** "the lower the time step, the lower the force": at each surface energy with a settled
  read-out at the smallest and the largest time step, whether the smaller step's force is lower
  by more than :data:`CHANGE_TOLERANCE`; shown when it is at a majority of them and higher at none;
- **fig2b** "converged at <= 2 % of dt_R at 170 J/m2": the largest step whose read-out, and every
  smaller step's, lies within :data:`CHANGE_TOLERANCE` of the smallest step's; shown when that is
  2 % (the next step outside);
- **fig3** "a steep change near 200 J/m2 with the targets inside it" at 2 % of dt_R
  (analysis.findings.ablation.steep_change: zero and missing forces as in the ablation);
- **fig4** "linear cohesion depends on the time step, converged at <= 2.5 %": the same test as
  fig2b at each energy density; shown when the read-out changes by more than the tolerance between
  the smallest and the largest step at some density and is converged at 2 % at every density.

Data only: the report (analysis.report.holes_section) words it.
"""
import math

import numpy as np
import pandas as pd

from analysis.findings.ablation import force_floor, relative_change, steep_change
from analysis.physics import jkr
from analysis.records.reduce import PARAM_PREFIX
from analysis.simulation import plate_geometry

#: The values the paper does not give, swept one at a time: (label, parameter key).
UNKNOWNS = (
    ("final height (plate travel)", "simulation.plate_travel_m"),
    ("plane speed", "simulation.plate_speed_m_s"),
    ("save interval", "simulation.output_interval_s"),
    ("restitution", "simulation.restitution"),
    ("Young's modulus", "particle.youngs_modulus_Pa"),
    ("final hold", "simulation.final_hold_s"),
    ("hole radius", "simulation.hole_radius_m"),
    ("socket shape", "simulation.socket_shape"),
)
#: Two read-outs differ when their relative change (ablation.relative_change) exceeds this.
CHANGE_TOLERANCE = 0.01
#: The paper's time steps and surface energies of its observations.
PAPER_SMALL_DT, PAPER_LARGE_DT, PAPER_MAIN_DT = 0.01, 0.40, 0.02
FIG2B_GAMMA = 170.0
FIG2B_CONVERGED_DT, FIG4_CONVERGED_DT = 0.02, 0.025
#: "near 200 J/m2": the steep change's surface-energy interval meets this one.
NEAR_200_J_M2 = (175.0, 225.0)
STEEP_WINDOW_J_M2 = (100.0, 300.0)
JAMMED, HANGING, PULLED_OFF = "jammed", "lifted-off", "pulled-off"


def _param(df, key):
    col = PARAM_PREFIX + key
    return df[col] if col in df else pd.Series([None] * len(df), index=df.index)


def _truthy(v):
    return v is True or v == 1 or str(v).strip().lower() in ("true", "1")


def _is_set(v):
    return v is not None and not (isinstance(v, float) and math.isnan(v)) and str(v).strip().lower() not in (
        "", "none", "null", "nan")


def holes_runs(df):
    """The runs of the non-adhesive-hole configuration (any values of the unknowns) as a table:
    law, ``x`` (the law's parameter: gamma [J/m2] for jkr, k [J/m3] for linear, 0 for hertz),
    dt_fraction, outcome, ``settled``, ``readout_N`` (the settled read-out, NaN otherwise),
    ``unsettled_N`` (an unsettled run's last saved force), run_id and one column per unknown key."""
    cols = ["law", "x", "dt_fraction", "outcome", "settled", "readout_N", "unsettled_N", "run_id",
            "other_plate_contact_steps", "outcome_reason"] + [k for _, k in UNKNOWNS]
    if df is None or not len(df):
        return pd.DataFrame(columns=cols)
    mask = ((_param(df, "simulation.protocol") == "seed")
            & (_param(df, "simulation.socket_adhesion").astype(str).str.lower().isin(["off", "false"]))
            & (_param(df, "simulation.speed_schedule") == "constant")
            & _param(df, "simulation.output_interval_s").map(_is_set)
            & _param(df, "simulation.restitution").map(_is_set)
            & df["law"].isin(["jkr", "linear", "hertz"]))
    sub = df[mask]
    if not len(sub):
        return pd.DataFrame(columns=cols)
    x = np.where(sub["law"] == "jkr", pd.to_numeric(_param(sub, "jkr.surface_energy_J_m2"), errors="coerce"),
                 np.where(sub["law"] == "linear",
                          pd.to_numeric(_param(sub, "linear.energy_density_J_m3"), errors="coerce"), 0.0))
    settled = sub["readout_settled"].map(_truthy) if "readout_settled" in sub else False
    out = pd.DataFrame({
        "law": sub["law"].to_numpy(), "x": x.astype(float),
        "dt_fraction": pd.to_numeric(sub["dt_fraction"], errors="coerce").to_numpy(),
        "outcome": sub["outcome"].to_numpy(), "settled": np.asarray(settled, bool),
        "readout_N": pd.to_numeric(sub["readout_force_N"], errors="coerce").to_numpy(),
        "unsettled_N": pd.to_numeric(sub.get("unsettled_readout_force_N", pd.Series(np.nan, index=sub.index)),
                                     errors="coerce").to_numpy(),
        "run_id": sub["run_id"].to_numpy(),
        "outcome_reason": (sub["outcome_reason"] if "outcome_reason" in sub
                           else pd.Series([""] * len(sub), index=sub.index)).fillna("").astype(str).to_numpy(),
        "other_plate_contact_steps": pd.to_numeric(sub.get("other_plate_contact_steps"),
                                                   errors="coerce").to_numpy()})
    for col in GEOMETRY_COLUMNS:
        out[col] = pd.to_numeric(sub[col], errors="coerce").to_numpy() if col in sub else np.nan
    out["socket_angle_deg"] = pd.to_numeric(_param(sub, "simulation.socket_angle_deg"), errors="coerce").to_numpy()
    out["plate_thickness_m"] = pd.to_numeric(_param(sub, "simulation.plate_thickness_m"), errors="coerce").to_numpy()
    out["radius_m"] = pd.to_numeric(_param(sub, "particle.radius_m"), errors="coerce").to_numpy()
    out.loc[~out["settled"], "readout_N"] = np.nan
    for _, key in UNKNOWNS:
        v = _param(sub, key).to_numpy()
        out[key] = [None if not _is_set(a) else (a if isinstance(a, str) else float(a)) for a in v]
    return out


#: Summary columns the threshold prediction needs (sphere-sphere E*, R*; the upper sphere's seat).
GEOMETRY_COLUMNS = ("effective_modulus_Pa", "effective_radius_m", "seat_overlap_top_m")


def predicted_threshold(runs):
    """The surface energy [J/m2] above which a JKR pair cannot hang free of the upper plate, from
    the first run of ``runs`` (one geometry): the zero-force overlap of the pair's curve
    (analysis.physics.jkr) equal to the jam overlap of the geometry
    (analysis.simulation.plate_geometry.jam_overlap), with the jam overlap [m];
    (None, None) without the geometry's parameters."""
    if runs is None or not len(runs):
        return None, None
    r = runs.iloc[0]
    try:
        R, E, Rs = float(r["radius_m"]), float(r["effective_modulus_Pa"]), float(r["effective_radius_m"])
        seat = float(r["seat_overlap_top_m"]) if np.isfinite(r["seat_overlap_top_m"]) else 0.0
        if r["simulation.socket_shape"] == "hole":
            geometry = plate_geometry.HoleRim(R, float(r["simulation.hole_radius_m"]), float(r["plate_thickness_m"]))
        else:
            geometry = plate_geometry.SocketFace(R, float(r["socket_angle_deg"]))
        d = plate_geometry.jam_overlap(geometry, seat)
        return jkr.surface_energy_for_zero_force_overlap(d, E, Rs), d
    except (TypeError, ValueError, KeyError):
        return None, None


def baseline_values(runs):
    """{unknown key: its most common value among ``runs``} (the profile's assumed value)."""
    out = {}
    for _, key in UNKNOWNS:
        vals = runs[key].dropna()
        out[key] = vals.mode().iloc[0] if len(vals) else None
    return out


def _same(a, b):
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, str) or isinstance(b, str):
        return str(a) == str(b)
    return math.isclose(float(a), float(b), rel_tol=1e-9)


def variant_of(row, base):
    """None for a baseline run, (key, value) for a run that differs from ``base`` in one unknown
    only, "other" for a run that differs in more."""
    diff = [(k, row[k]) for _, k in UNKNOWNS if not _same(row[k], base[k])]
    if not diff:
        return None
    return diff[0] if len(diff) == 1 else "other"


def split_variants(runs):
    """(baseline runs, {(key, value): runs of that sensitivity variant}, base values)."""
    base = baseline_values(runs)
    tags = [variant_of(r, base) for _, r in runs.iterrows()]
    is_base = np.array([t is None for t in tags], bool)
    variants = {}
    for t, (_, r) in zip(tags, runs.iterrows()):
        if t is not None and t != "other":
            variants.setdefault(t, []).append(r)
    return runs[is_base], {k: pd.DataFrame(v) for k, v in variants.items()}, base


def with_long_holds(runs):
    """The baseline runs, each unsettled one replaced by its settled twin with a longer final hold
    (the same law, parameter and time step, every other unknown at its assumed value), when the
    runs hold one: the read-out the configuration settles to, which the assumed hold was too short
    to show.  Column ``hold_s`` says which hold each row's read-out comes from."""
    base_runs, variants, base = split_variants(runs)
    out = base_runs.copy()
    out["hold_s"] = base["simulation.final_hold_s"]
    hold0 = base["simulation.final_hold_s"]
    longer = [g for (k, v), g in variants.items() if k == "simulation.final_hold_s" and hold0 is not None
              and float(v) > float(hold0)]
    if not longer:
        return out
    long_runs = pd.concat(longer)
    long_runs = long_runs[long_runs["settled"]]
    for i, r in out[~out["settled"]].iterrows():
        twin = long_runs[(long_runs["law"] == r["law"]) & np.isclose(long_runs["x"], r["x"])
                         & np.isclose(long_runs["dt_fraction"], r["dt_fraction"])]
        if len(twin):
            t = twin.sort_values("simulation.final_hold_s").iloc[0]
            for col in ("outcome", "settled", "readout_N", "unsettled_N", "run_id"):
                out.at[i, col] = t[col]
            out.at[i, "hold_s"] = t["simulation.final_hold_s"]
    return out


#: The guard's words for a sphere that left the scene (analysis.simulation.outcomes).
LEFT_SCENE_WORDS = "left the scene"


def left_scene(runs):
    """The runs the guard stopped because a sphere left the gap between the plates."""
    return runs[(runs["outcome"] == "unstable") & runs["outcome_reason"].str.contains(LEFT_SCENE_WORDS)]


def end_states(runs):
    """{outcome: runs} and how many of them settled: {"by_outcome": {o: n}, "settled": {o: n}}."""
    by, settled = {}, {}
    for o, g in runs.groupby("outcome"):
        by[o], settled[o] = int(len(g)), int(g["settled"].sum())
    return {"by_outcome": by, "settled": settled, "runs": int(len(runs))}


def threshold(series_runs):
    """Where a series of one law at one time step over its parameter x turns from hanging to
    jammed: {"hanging_max": the largest x of a settled hanging run below every settled jammed run,
    "jammed_min": the smallest x from which every settled run is jammed} (None where absent)."""
    s = series_runs[series_runs["settled"]].sort_values("x")
    jam = s["outcome"].to_numpy() == JAMMED
    if not len(s) or not jam.any():
        return {"hanging_max": float(s[s["outcome"] == HANGING]["x"].max()) if len(s) and (
            s["outcome"] == HANGING).any() else None, "jammed_min": None}
    k = len(jam)
    while k > 0 and jam[k - 1]:
        k -= 1
    jam_min = float(s["x"].iloc[k]) if k < len(jam) else None
    below = s.iloc[:k]
    hang = below[below["outcome"] == HANGING]
    return {"hanging_max": float(hang["x"].max()) if len(hang) else None, "jammed_min": jam_min}


def _series(runs, dt):
    sel = runs[np.isclose(runs["dt_fraction"], dt)]
    return sel.set_index("x")["readout_N"].sort_index()


def _dt_fractions(runs):
    return sorted(set(float(d) for d in runs["dt_fraction"].dropna()))


def fig2a(jkr_runs):
    """The paper's Fig 2a in these runs (see the module docstring)."""
    dts = _dt_fractions(jkr_runs)
    out = {"shown": None, "dt_small": None, "dt_large": None, "compared": 0, "lower": 0, "higher": 0, "equal": 0,
           "median_change": None, "max_change": None, "gammas_lower": [], "gammas_higher": []}
    if len(dts) < 2:
        return out
    lo, hi = dts[0], dts[-1]
    small, large = _series(jkr_runs, lo), _series(jkr_runs, hi)
    both = small.dropna().index.intersection(large.dropna().index)
    changes = []
    for g in both:
        c = relative_change(float(small[g]), float(large[g]))
        changes.append(c)
        if c > CHANGE_TOLERANCE:
            key = "lower" if small[g] < large[g] else "higher"
            out[key] += 1
            out["gammas_" + key].append(float(g))
        else:
            out["equal"] += 1
    out.update(dt_small=lo, dt_large=hi, compared=len(both))
    if changes:
        out.update(median_change=float(np.median(changes)), max_change=float(np.max(changes)),
                   shown=bool(out["lower"] > len(both) / 2 and out["higher"] == 0))
    return out


def convergence_step(forces_by_dt, tolerance=CHANGE_TOLERANCE):
    """{"converged_dt": the largest time-step fraction whose read-out, and every smaller one's, lies
    within ``tolerance`` of the smallest step's (None without two settled read-outs),
    "next_dt": the next larger step, "next_change": its relative change, "changes": {dt: change}}."""
    f = pd.Series(forces_by_dt, dtype=float).sort_index()
    out = {"converged_dt": None, "next_dt": None, "next_change": None, "changes": {}, "missing": []}
    out["missing"] = [float(d) for d in f.index[f.isna()]]
    f = f.dropna()
    if len(f) < 2:
        return out
    ref = float(f.iloc[0])
    changes = {float(d): relative_change(ref, float(v)) for d, v in f.items()}
    out["changes"] = changes
    conv = None
    for d, c in changes.items():
        if c > tolerance:
            out["next_dt"], out["next_change"] = d, c
            break
        conv = d
    out["converged_dt"] = conv
    return out


def fig2b(jkr_runs, gamma=FIG2B_GAMMA):
    """The paper's Fig 2b in these runs: convergence of the read-out with the time step at ``gamma``."""
    sel = jkr_runs[np.isclose(jkr_runs["x"], gamma)]
    forces = sel.set_index("dt_fraction")["readout_N"]
    out = convergence_step(forces)
    out.update(gamma=gamma, forces={float(k): float(v) for k, v in forces.items()},
               outcomes={float(d): o for d, o in zip(sel["dt_fraction"], sel["outcome"])})
    conv = out["converged_dt"]
    out["shown"] = None if conv is None else bool(math.isclose(conv, FIG2B_CONVERGED_DT)
                                                 and out["next_dt"] is not None)
    return out


def fig3(jkr_runs, targets_N, dt=PAPER_MAIN_DT):
    """The paper's Fig 3 in these runs: the steep change at ``dt`` over STEEP_WINDOW_J_M2."""
    s = _series(jkr_runs, dt)
    s = s[(s.index >= STEEP_WINDOW_J_M2[0]) & (s.index <= STEEP_WINDOW_J_M2[1])]
    out = steep_change(s.to_dict(), force_floor(targets_N), targets_N)
    out.update(dt_fraction=dt, unsettled=int(s.isna().sum()), points=int(len(s)))
    g = out.get("steep_gamma")
    near = bool(g is not None and g[0] <= NEAR_200_J_M2[1] and g[1] >= NEAR_200_J_M2[0])
    out["near_200"] = near
    out["shown"] = None if out["steepest_slope"] is None else bool(out["steep"] and near and out["targets_inside"])
    return out


def fig4(linear_runs):
    """The paper's Fig 4 in these runs: per energy density, the change between the smallest and the
    largest time step and the convergence step."""
    per_k = {}
    for k, g in linear_runs.groupby("x"):
        c = convergence_step(g.set_index("dt_fraction")["readout_N"])
        per_k[float(k)] = c
    out = {"per_k": per_k, "shown": None}
    judged = {k: c for k, c in per_k.items() if c["changes"]}
    if not judged:
        return out
    depends = [k for k, c in judged.items() if max(c["changes"].values()) > CHANGE_TOLERANCE]
    conv = [c["converged_dt"] for c in judged.values()]
    out.update(depends_at=depends, converged_dt_min=min(conv), converged_dt_max=max(conv),
               shown=bool(depends and min(conv) >= PAPER_MAIN_DT))
    return out


def observations(runs, targets_N):
    """The four observations (module docstring) for the baseline runs of ``runs`` (holes_runs),
    their unsettled read-outs replaced by a longer hold's where one settled (:func:`with_long_holds`)."""
    base = with_long_holds(runs)
    jkr_ = base[base["law"] == "jkr"]
    lin = base[base["law"] == "linear"]
    return {"fig2a": fig2a(jkr_), "fig2b": fig2b(jkr_), "fig3": fig3(jkr_, targets_N), "fig4": fig4(lin)}


def sensitivity(runs, targets_N):
    """Per unknown and value (the baseline's included), per law and time step: the hanging-to-jammed
    threshold (:func:`threshold`), the settled read-out at 200 and 300 J/m2 (jkr), the steep change
    at that step and the unsettled runs.  A list of dicts, one per (key, value, law, dt)."""
    base_runs, variants, base = split_variants(runs)
    rows = []
    groups = [(None, None, base_runs)] + [(k, v, g) for (k, v), g in sorted(variants.items(), key=str)]
    for key, value, g in groups:
        for law, gl in g.groupby("law"):
            for dt, gd in gl.groupby("dt_fraction"):
                s = gd.set_index("x")["readout_N"].sort_index()
                window = s[(s.index >= STEEP_WINDOW_J_M2[0]) & (s.index <= STEEP_WINDOW_J_M2[1])]
                steep = steep_change(window.to_dict(), force_floor(targets_N), targets_N) if law == "jkr" else {}
                gamma_star, jam = predicted_threshold(gd) if law == "jkr" else (None, None)
                rows.append({"key": key, "value": value if key else None, "law": law, "dt_fraction": float(dt),
                             "predicted_threshold_J_m2": gamma_star, "jam_overlap_m": jam,
                             "runs": int(len(gd)),
                             "unsettled": int((~gd["settled"] & gd["outcome"].isin([JAMMED, HANGING])).sum()),
                             "other": int((~gd["outcome"].isin([JAMMED, HANGING])).sum()),
                             "jammed": int((gd["outcome"] == JAMMED).sum()),
                             "hanging": int((gd["outcome"] == HANGING).sum()),
                             **threshold(gd),
                             "F200_N": _at(s, 200.0), "F300_N": _at(s, 300.0),
                             "steep_gamma": steep.get("steep_gamma"), "targets_inside": steep.get("targets_inside")})
    return rows, base


def _at(series, x):
    hit = series[np.isclose(series.index.to_numpy(float), x)] if len(series) else series
    return float(hit.iloc[0]) if len(hit) and not math.isnan(hit.iloc[0]) else None
