"""The ablation: which factor of the paper's EDEM set-up makes its force depend on the time step.

Two reference configurations of the two-sphere test (issue 9, docs/physics.md#ablation):

- **EDEM-faithful** (``full``): EDEM's non-hysteretic JKR (``jkr.variant: edem-v1``, attractive
  across a gap down to delta_c), Hertz-Mindlin normal damping from a coefficient of restitution,
  the plate at a constant physical speed down to touching and up to a defined height, EDEM-like
  output (samples every ``output_interval_s``, the paper's read-out taken from them), both spheres
  free in the holes of their planes (``seed``), the same surface energy particle-particle and
  particle-plate;
- **clean pull-off** (``clean``): the hysteretic JKR, no damping, the accuracy-driven plate
  schedule, every step, the lower sphere held (``pulloff``), the plate contact as strong as the
  same surface energy makes it.

From ``full`` each factor is switched off alone (``full - F``); from ``clean`` each is switched
on alone (``clean + F``).  A run belongs to a configuration when its parameters carry exactly that
configuration's factor values (:func:`configuration_of`).  The force a configuration reports is
the one its own read-out gives (:func:`reported_force`): the paper's read-out from the saved
samples once the plate has reached its height (constant schedule), else the largest tensile force
of the saved samples (every step without an output interval); the largest saved sample
(:func:`largest_saved_force`, EDEM's "maximum normal contact force" read as a running maximum)
is measured beside it for every configuration.

For each configuration :func:`ablation_table` measures, at the swept surface energies and time
steps, for its read-out and for the largest saved sample: how much the force changes between the
smallest and the largest time step (the paper: 1 % and 40 % of the Rayleigh step; relative to
the larger of the two, so a force of 0 at both is no change), whether it changes steeply near
200 J/m2 and whether the paper's target forces lie inside that steep change (:func:`steep_change`:
log-log slopes between neighbouring surface energies of 100-300 J/m2 at the paper's 2 %, zero
forces kept on the log scale at the floor :func:`force_floor`; the JKR pull-off has slope 1), and
the range of the forces at 100-500 J/m2.  Data only: the report words it.
"""
import math

import numpy as np
import pandas as pd

from analysis.records.reduce import PARAM_PREFIX

#: The factors, in the issue's order: (name, parameter key, value in the EDEM-faithful set-up,
#: value in the clean pull-off).  ``None`` is a null parameter.
FACTORS = (
    ("V1 gap attraction", "jkr.variant", "edem-v1", "hysteretic"),
    ("damping", "simulation.restitution", "set", None),
    ("constant plate speed", "simulation.speed_schedule", "constant", "auto"),
    ("output interval", "simulation.output_interval_s", "set", None),
    ("free lower sphere", "simulation.protocol", "seed", "pulloff"),
    ("particle-plate adhesion", "simulation.socket_adhesion", "on", "off"),
)
#: Factors that have no "off" in the clean pull-off (its lower sphere is held, so the plate
#: adhesion there only carries the upper sphere: switching it "on" changes nothing).
NOT_IN_CLEAN = frozenset({"particle-plate adhesion"})
FULL, CLEAN = "EDEM-faithful", "clean pull-off"

#: The paper's claims the table is read against: dt fractions, the surface energies of the steep
#: change, the window of the force range shown.
PAPER_DT_FRACTIONS = (0.01, 0.40)
PAPER_MAIN_DT_FRACTION = 0.02
STEEP_RANGE_J_M2 = (100.0, 300.0)
FORCE_RANGE_J_M2 = (100.0, 500.0)
#: A local log-log slope |d ln F / d ln gamma| above this counts as a "steep change" (the JKR
#: pull-off has slope 1).
STEEP_SLOPE = 2.0
#: The floor a force of 0 takes on the log scale of the steepness test, as a fraction of the
#: smallest target force (docs/physics.md#ablation): 1e-3 x F_vdW,1 = 1.07e-9 N for the paper's
#: material, below the weight of one bead (1.28e-8 N), the smallest force the test resolves.
FORCE_FLOOR_FRACTION = 1e-3


def _value(row, key):
    v = row.get(PARAM_PREFIX + key)
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return None
    return v


def factor_state(row, factor):
    """'full' / 'clean' / None: which reference value of ``factor`` a reduced row carries."""
    name, key, full_value, clean_value = factor
    v = _value(row, key)
    if full_value == "set":
        return "full" if v is not None else "clean"
    if key == "simulation.socket_adhesion" and _value(row, "simulation.protocol") != "seed":
        return "full"    # outside the seed protocol the plate adhesion is on whatever the flag says
    if v == full_value:
        return "full"
    if v == clean_value:
        return "clean"
    return None


def configuration_of(row):
    """The ablation configuration of a reduced row (a Series or dict), or None: ``full``,
    ``clean``, ``full - <factor>`` or ``clean + <factor>``."""
    if row.get("law") != "jkr":
        return None
    states = [factor_state(row, f) for f in FACTORS]
    if any(s is None for s in states):
        return None
    off = [f[0] for f, s in zip(FACTORS, states) if s == "clean"]
    on = [f[0] for f, s in zip(FACTORS, states) if s == "full" and f[0] not in NOT_IN_CLEAN]
    if not off:
        return FULL
    if len(off) == 1:
        return "%s - %s" % (FULL, off[0])
    if any(s != "full" for f, s in zip(FACTORS, states) if f[0] in NOT_IN_CLEAN):
        return None      # the clean pull-off keeps its plate adhesion
    if not on:
        return CLEAN
    if len(on) == 1:
        return "%s + %s" % (CLEAN, on[0])
    return None


def configurations():
    """Every configuration of the ablation, in table order."""
    out = [FULL] + ["%s - %s" % (FULL, f[0]) for f in FACTORS] + [CLEAN]
    out += ["%s + %s" % (CLEAN, f[0]) for f in FACTORS if f[0] not in NOT_IN_CLEAN]
    return out


def _num(row, key):
    try:
        return float(row.get(key))
    except (TypeError, ValueError):
        return math.nan


def largest_saved_force(row):
    """The largest tensile sphere-sphere force (EDEM's total) over the run's saved samples [N]
    (every step when no output interval is set); the per-step peak for records without it."""
    f = _num(row, "sampled_peak_tensile_force_N")
    return f if not math.isnan(f) else _num(row, "peak_tensile_force_N")


def readout_unsettled(row):
    """Whether the run's read-out failed the settle check (``readout_settled`` false: the pair still
    moved at the end of the final hold); a missing flag (records from before the check) is not."""
    v = row.get("readout_settled")
    return v is not None and not (isinstance(v, float) and math.isnan(v)) and str(v).strip().lower() in (
        "false", "0", "0.0")


def reported_force(row):
    """The force a run reports by its own read-out [N] (NaN where it has none): the paper's
    read-out at the final height for the constant plate speed, else the largest saved sample.  An
    unsettled read-out (:func:`readout_unsettled`) is no constant force: NaN, not counted."""
    if _value(row, "simulation.speed_schedule") == "constant":
        return math.nan if readout_unsettled(row) else _num(row, "readout_force_N")
    return largest_saved_force(row)


#: The two forces the table measures: (column suffix, function, what it is).
READOUTS = (("readout", reported_force, "the configuration's own read-out"),
            ("largest", largest_saved_force, "the largest saved sample"))


#: Set-up values that are not factors: an ablation run must carry the most common value of each
#: (a run at another plate travel, say, is a sensitivity run, not an ablation one).
FIXED_KEYS = ("simulation.plate_speed_m_s", "simulation.plate_travel_m", "simulation.final_hold_s",
              "simulation.plate_strength_factor", "particle.radius_m", "particle.youngs_modulus_Pa")


def _common_setup(df):
    """Mask of the rows whose FIXED_KEYS values are the most common ones of ``df``."""
    mask = pd.Series(True, index=df.index)
    for key in FIXED_KEYS:
        col = PARAM_PREFIX + key
        if col in df and df[col].notna().any():
            mask &= (df[col] == df[col].mode().iloc[0]) | df[col].isna()
    return mask


def _runs(df):
    """The rows of ``df`` that belong to a configuration, with columns configuration,
    surface_energy_J_m2, dt_fraction, outcome, run_id, unsettled (the read-out failed the settle
    check) and force_readout / force_largest [N] (NaN for unstable runs: no force is reported for
    them; force_readout NaN for an unsettled read-out)."""
    rows = []
    jkr = df[df["law"] == "jkr"] if len(df) else df
    for _, r in jkr[_common_setup(jkr)].iterrows():
        conf = configuration_of(r)
        if conf is None:
            continue
        unstable = r.get("outcome") == "unstable"
        item = {"configuration": conf, "surface_energy_J_m2": float(r["parameter"]),
                "dt_fraction": float(r["dt_fraction"]), "outcome": r.get("outcome"), "run_id": r.get("run_id"),
                "unsettled": not unstable and readout_unsettled(r)}
        for name, func, _ in READOUTS:
            item["force_" + name] = math.nan if unstable else func(r)
        rows.append(item)
    return pd.DataFrame(rows, columns=["configuration", "surface_energy_J_m2", "dt_fraction", "outcome", "run_id",
                                       "unsettled"] + ["force_" + name for name, _, _ in READOUTS])


def relative_change(f_small, f_large):
    """|F_large - F_small| / max(|F_small|, |F_large|): 0 when both are 0, at most 1 (NaN when
    either is missing)."""
    if not (np.isfinite(f_small) and np.isfinite(f_large)):
        return math.nan
    scale = max(abs(f_small), abs(f_large))
    return 0.0 if scale == 0.0 else abs(f_large - f_small) / scale


def _dt_change(sub, col):
    """(median, largest) over gamma of the relative change of the force between the smallest and
    the largest dt, how many gammas have the smaller force at the smaller dt, and the two dt."""
    dts = sorted(sub["dt_fraction"].unique())
    if len(dts) < 2:
        return None, None, None, None, None
    lo, hi = dts[0], dts[-1]
    changes, lower_at_small = [], 0
    for _, g in sub.groupby("surface_energy_J_m2"):
        f_lo = g.loc[g["dt_fraction"] == lo, col].mean()
        f_hi = g.loc[g["dt_fraction"] == hi, col].mean()
        c = relative_change(f_lo, f_hi)
        if np.isfinite(c):
            changes.append(c)
            lower_at_small += int(f_lo < f_hi and c > 0.0)
    if not changes:
        return None, None, None, lo, hi
    return float(np.median(changes)), float(np.max(changes)), lower_at_small, lo, hi


def force_floor(targets_N):
    """The force a 0 takes on the log scale of the steepness test [N]: FORCE_FLOOR_FRACTION x the
    smallest target force."""
    return FORCE_FLOOR_FRACTION * min(targets_N)


def steep_change(forces_by_gamma, floor_N, targets_N):
    """The steep change of a force series ``{gamma [J/m2]: F [N]}`` (missing forces left out), as a
    dict: ``steepest_slope`` (the signed d ln F / d ln gamma of largest magnitude between
    neighbouring gammas, F clipped below at ``floor_N`` so that a jump from 0 to F is the steepest
    change there is; None with fewer than two forces), ``steep`` (its magnitude above STEEP_SLOPE),
    ``steep_gamma`` (the first and last gamma of the steep change: the run of neighbouring steps
    steeper than STEEP_SLOPE, in the same direction, that holds the steepest step), ``steep_force_N``
    (the smallest and largest unclipped force at those ends) and ``targets_inside`` (every target
    force within that closed interval; False when nothing is steep)."""
    g = pd.Series(forces_by_gamma, dtype=float).dropna().sort_index()
    out = {"steepest_slope": None, "steep": None, "steep_gamma": None, "steep_force_N": None,
           "targets_inside": None}
    if len(g) < 2:
        return out
    x = np.log(g.index.to_numpy(float))
    y = np.log(np.maximum(g.to_numpy(float), floor_N))
    slopes = np.diff(y) / np.diff(x)
    i = int(np.argmax(np.abs(slopes)))
    out["steepest_slope"] = float(slopes[i])
    out["steep"] = bool(abs(slopes[i]) > STEEP_SLOPE)
    if not out["steep"]:
        out["targets_inside"] = False
        return out
    same = lambda j: abs(slopes[j]) > STEEP_SLOPE and np.sign(slopes[j]) == np.sign(slopes[i])
    lo, hi = i, i
    while lo > 0 and same(lo - 1):
        lo -= 1
    while hi < len(slopes) - 1 and same(hi + 1):
        hi += 1
    ends = g.iloc[[lo, hi + 1]]
    f_lo, f_hi = float(ends.min()), float(ends.max())
    out["steep_gamma"] = (float(ends.index[0]), float(ends.index[1]))
    out["steep_force_N"] = (f_lo, f_hi)
    out["targets_inside"] = bool(all(f_lo <= t <= f_hi for t in targets_N))
    return out


def _measures(sub, col, dt_main, targets_N):
    """The table's measures of one force column of one configuration."""
    med, worst, lower, dt_lo, dt_hi = _dt_change(sub, col)
    at_main = sub[sub["dt_fraction"] == dt_main]
    series = at_main[at_main["surface_energy_J_m2"].between(*STEEP_RANGE_J_M2)].groupby("surface_energy_J_m2")[col]
    steep = steep_change(series.mean(), force_floor(targets_N), targets_N)
    window = at_main[at_main["surface_energy_J_m2"].between(*FORCE_RANGE_J_M2)][col].dropna()
    return {"dt_small": dt_lo, "dt_large": dt_hi, "dt_change_median": med, "dt_change_max": worst,
            "lower_at_small_dt": lower, "steepest_slope": steep["steepest_slope"],
            "steep_near_200": steep["steep"], "steep_gamma": steep["steep_gamma"],
            "steep_force_N": steep["steep_force_N"], "targets_in_steep_change": steep["targets_inside"],
            "force_min_N": float(window.min()) if len(window) else None,
            "force_max_N": float(window.max()) if len(window) else None}


def ablation_table(df, targets_N):
    """One row per configuration present in the reduced table ``df`` (see the module doc): its
    runs and outcomes, and for each read-out of READOUTS the measures of :func:`_measures` as
    columns ``<measure>_<read-out>``; ``targets_N`` the paper's target forces (F_vdW,1, F_vdW,2)
    [N], the floor of the steepness test is :func:`force_floor` of them."""
    runs = _runs(df)
    out = []
    for conf in configurations():
        sub = runs[runs["configuration"] == conf]
        if sub.empty:
            continue
        dts = sub["dt_fraction"].unique()
        dt_main = min(dts, key=lambda d: abs(math.log(d / PAPER_MAIN_DT_FRACTION)))
        unsettled = int(sub["unsettled"].sum())
        row = {"configuration": conf, "runs": int(len(sub)), "dt_main": dt_main, "unsettled_readouts": unsettled,
               "outcomes": ", ".join("%s %d" % kv for kv in sorted(sub["outcome"].value_counts().items()))
               + ("; read-out unsettled %d" % unsettled if unsettled else "")}
        for name, _, _ in READOUTS:
            for key, value in _measures(sub, "force_" + name, dt_main, targets_N).items():
                row["%s_%s" % (key, name)] = value
        out.append(row)
    return pd.DataFrame(out)


def readout_by_travel(df):
    """The paper's read-out against the height the plate stops at: the EDEM-faithful runs at
    each swept ``simulation.plate_travel_m`` (rows: gamma, dt fraction, travel [m], read-out [N],
    read-out / the analytic pull-off, outcome), sorted; empty without such runs."""
    col = PARAM_PREFIX + "simulation.plate_travel_m"
    rows = []
    for _, r in df[df["law"] == "jkr"].iterrows() if len(df) else []:
        if configuration_of(r) != FULL or col not in r or r.get(col) is None:
            continue
        ref = _num(r, "reference_force_N")
        f = math.nan if r.get("outcome") == "unstable" else reported_force(r)
        rows.append({"surface_energy_J_m2": float(r["parameter"]), "dt_fraction": float(r["dt_fraction"]),
                     "plate_travel_m": float(r[col]), "readout_force_N": f,
                     "readout_over_reference": f / ref if ref > 0 else math.nan, "outcome": r.get("outcome")})
    out = pd.DataFrame(rows, columns=["surface_energy_J_m2", "dt_fraction", "plate_travel_m", "readout_force_N",
                                      "readout_over_reference", "outcome"])
    if out.empty:
        return out
    swept = out.groupby(["surface_energy_J_m2", "dt_fraction"])["plate_travel_m"].transform("nunique") > 1
    out = out[swept]
    return out.sort_values(["surface_energy_J_m2", "dt_fraction", "plate_travel_m"]).reset_index(drop=True)


def linear_under_paper_conditions(df):
    """Linear cohesion under the EDEM-faithful set-up, one row per energy density k [J/m3]: the
    smallest and largest dt fraction, the total per-step peak at each (N) and their relative
    change, the analytic reference at the smallest dt (N), and the largest saved sample of all its
    runs (N: what EDEM-like output saw).  Empty without such runs."""
    if df is None or not len(df):
        return pd.DataFrame()
    lin = df[(df["law"] == "linear") & (df["outcome"] != "unstable")]
    lin = lin[lin.apply(is_paper_conditions, axis=1)] if len(lin) else lin
    rows = []
    for k, g in lin.groupby("parameter"):
        g = g.sort_values("dt_fraction")
        lo, hi = g.iloc[0], g.iloc[-1]
        f_lo, f_hi = total_peak_force(lo), total_peak_force(hi)
        rows.append({"energy_density_J_m3": float(k), "dt_small": float(lo["dt_fraction"]),
                     "dt_large": float(hi["dt_fraction"]), "force_small_dt_N": f_lo, "force_large_dt_N": f_hi,
                     "change": relative_change(f_lo, f_hi),
                     "force_range_N": (float(min(total_peak_force(r) for _, r in g.iterrows())),
                                       float(max(total_peak_force(r) for _, r in g.iterrows()))),
                     "reference_N": _num(lo, "reference_force_N"),
                     "largest_saved_N": float(max(largest_saved_force(r) for _, r in g.iterrows()))})
    return pd.DataFrame(rows)


def _law_factors(row):
    """The factors that apply to the run's law (the V1 variant is JKR's only)."""
    return [f for f in FACTORS if row.get("law") == "jkr" or f[1] != "jkr.variant"]


def is_paper_conditions(row):
    """Whether a run was made under the EDEM-faithful set-up (every factor of its law at its
    EDEM-faithful value)."""
    return all(factor_state(row, f) == "full" for f in _law_factors(row))


def total_peak_force(row):
    """The largest tensile sphere-sphere force of every step, EDEM's total (elastic + adhesive +
    damping) [N]; the per-step elastic peak for records without it."""
    f = _num(row, "peak_total_tensile_force_N")
    return f if not math.isnan(f) else _num(row, "peak_tensile_force_N")


#: The factors that change the model or its read-out (not the protocol of the test).
MODEL_FACTORS = ("V1 gap attraction", "damping", "constant plate speed", "output interval")


def is_clean_model(row):
    """Whether a run used the clean model and read-out (no V1, no damping, the accuracy-driven
    schedule, every step saved), in whatever protocol: the runs of the clean figures."""
    return all(factor_state(row, f) == "clean" for f in _law_factors(row) if f[0] in MODEL_FACTORS)


def split_conditions(df):
    """(clean-model runs, EDEM-faithful runs) of a reduced table, or (``df``, None) when it holds
    no EDEM-faithful run.  In the EDEM-faithful table ``peak_tensile_force_N`` is replaced by the
    largest tensile total force of every step (:func:`total_peak_force`: the force the EDEM
    contact carried, whatever the output interval saw; the read-outs from the saved samples are
    the ablation table's), the elastic per-step peak kept as ``per_step_peak_tensile_force_N``."""
    if df is None or not len(df):
        return df, None
    paper = df.apply(is_paper_conditions, axis=1)
    if not paper.any():
        return df, None
    clean = df[df.apply(is_clean_model, axis=1)].copy()
    full = df[paper].copy()
    # per law, the runs of the common set-up (a plate-travel sensitivity run is not a paper run)
    full = pd.concat([g[_common_setup(g)] for _, g in full.groupby("law")]) if len(full) else full
    full["per_step_peak_tensile_force_N"] = full["peak_tensile_force_N"]
    full["peak_tensile_force_N"] = [total_peak_force(r) for _, r in full.iterrows()]
    return clean, full
