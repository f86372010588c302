"""Time-step convergence of the simulated pull-off force.

For each group of runs that differ only in the time step (same law, protocol, law parameter,
JKR break-off convention and any other swept parameter), the pull-off force is followed
against the time-step fraction of the Rayleigh step (eq 11):

- the *converged* value is the force at the smallest dt fraction of the group (the mean, when
  that step was repeated);
- the *largest converged dt fraction* is the largest dt fraction whose force, and the force of
  every smaller dt fraction too, lies within ``tolerance`` (relative) of the converged value;
- beside it the analytic reference (from the summaries) and the error of the converged value
  against it, and the *largest accurate dt fraction*: the same criterion against the reference
  instead of the converged value (NaN if even the smallest step misses the reference).

:func:`summarise_convergence` turns the groups into per-law findings that test the paper's
claims that 2 % of dt_R is needed with JKR and 2.5 % with linear cohesion.

Only usable runs count (:func:`analysis.records.reduce.usable`: status ok, stable,
pulled-off).
"""
import json
import math

import numpy as np
import pandas as pd

from analysis.config import params as params_mod
from analysis.errors import InputValueError
from analysis.records.io import atomic_write_json, atomic_write_text
from analysis.records.reduce import PARAM_PREFIX, usable

DEFAULT_TOLERANCE = 1e-2
#: A group needs this many time steps before its convergence is judged: with two, the force at
#: the larger step agreeing with the smaller says nothing about the steps in between, nor
#: whether the smaller one is itself converged (a group of 2 % and 20 % only is "not enough
#: steps to judge", and does not set the law's verdict or the recommended step).
MIN_DT_TO_JUDGE = 3

#: The paper's time-step claims (fractions of the Rayleigh step).
PAPER_CLAIMS = {"jkr": 0.02, "linear": 0.025}

#: Parameter keys that never define a group: the time step itself, what is derived from it or
#: only bookkeeping, and what is already a group key.
NON_GROUP_KEYS = frozenset({
    "simulation.dt_fraction", "simulation.dt_s", "simulation.max_steps", "simulation.log_stride",
    "simulation.law", "simulation.protocol", "jkr.breakoff",
    "jkr.surface_energy_J_m2", "linear.energy_density_J_m3", "dmt.surface_energy_J_m2",
})
BASE_GROUP_KEYS = ("law", "protocol", "parameter_name", "parameter", "breakoff")
_MISSING = "-"
_REL_SLACK = 1e-12


def _group_param_columns(sub):
    """The param.* columns (schema keys only) that vary within ``sub`` and define groups."""
    cols = []
    for col in sub.columns:
        if not col.startswith(PARAM_PREFIX):
            continue
        key = col[len(PARAM_PREFIX):]
        if key in NON_GROUP_KEYS or key not in params_mod.SCHEMA:
            continue
        values = sub[col].map(_norm_key)
        if values.nunique(dropna=False) > 1:
            cols.append(col)
    return cols


def _norm_key(v):
    """A hashable, rounding-tolerant group key for a cell (NaN/None -> '-')."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return _MISSING
    if isinstance(v, (float, np.floating)):
        return float("%.12g" % v)
    if isinstance(v, (np.integer,)):
        return int(v)
    return v


def convergence_points(df, tolerance=DEFAULT_TOLERANCE):
    """Long table: one row per (group, dt fraction), with the group's converged value.

    Columns: the group keys (``law``, ``protocol``, ``parameter_name``, ``parameter``,
    ``breakoff``, ``group`` = the other swept keys as text, and those param.* columns),
    ``dt_fraction``, ``force_N`` (mean over repeats), ``force_std_N``, ``n_runs``,
    ``reference_force_N``, ``converged_force_N``, ``deviation`` (|F - F_conv| / F_conv),
    ``within_tolerance``, ``error_vs_reference`` ((F - ref) / ref), ``accurate`` (|error| <= tol),
    ``run_ids``.
    """
    if not tolerance > 0:
        raise InputValueError("tolerance must be > 0, got %r" % tolerance)
    cols = ["law", "protocol", "parameter_name", "parameter", "breakoff", "group", "dt_fraction",
            "force_N", "force_std_N", "n_runs", "reference_force_N", "converged_force_N",
            "deviation", "within_tolerance", "error_vs_reference", "accurate", "run_ids"]
    if df is None or len(df) == 0:
        return pd.DataFrame(columns=cols)
    good = df[usable(df)].copy()
    if good.empty:
        return pd.DataFrame(columns=cols)
    for c in ("peak_tensile_force_N", "reference_force_N", "dt_fraction", "parameter"):
        good[c] = pd.to_numeric(good[c], errors="coerce")
    rows = []
    for (law, protocol), sub in good.groupby(["law", "protocol"], sort=True, dropna=False):
        extra = _group_param_columns(sub)
        keyed = sub.copy()
        keys = ["parameter_name", "parameter", "breakoff"] + extra
        for k in keys:
            keyed["_k_" + k] = keyed[k].map(_norm_key)
        for kvals, g in keyed.groupby(["_k_" + k for k in keys], sort=False):
            kvals = dict(zip(keys, kvals if isinstance(kvals, tuple) else (kvals,)))
            group = "; ".join("%s=%s" % (c[len(PARAM_PREFIX):], kvals[c]) for c in extra)
            per_dt = g.groupby(g["dt_fraction"].map(_norm_key), sort=True)
            pts = []
            for dt, gd in per_dt:
                F = gd["peak_tensile_force_N"].to_numpy(float)
                ref = gd["reference_force_N"].to_numpy(float)
                ref = ref[np.isfinite(ref)]
                pts.append({"dt_fraction": float(dt), "force_N": float(F.mean()),
                            "force_std_N": float(F.std(ddof=1)) if len(F) > 1 else 0.0,
                            "n_runs": int(len(F)),
                            "reference_force_N": float(np.median(ref)) if len(ref) else math.nan,
                            "run_ids": ";".join(str(r) for r in gd["run_id"])})
            F0 = pts[0]["force_N"]
            for p in pts:
                dev = abs(p["force_N"] - F0) / F0
                ref = p["reference_force_N"]
                err = (p["force_N"] - ref) / ref if ref > 0 else math.nan
                row = {"law": law, "protocol": protocol,
                       "parameter_name": None if kvals["parameter_name"] == _MISSING else kvals["parameter_name"],
                       "parameter": math.nan if kvals["parameter"] == _MISSING else kvals["parameter"],
                       "breakoff": None if kvals["breakoff"] == _MISSING else kvals["breakoff"],
                       "group": group}
                for c in extra:
                    row[c] = None if kvals[c] == _MISSING else kvals[c]
                row.update(p, converged_force_N=F0, deviation=dev,
                           within_tolerance=bool(dev <= tolerance * (1 + _REL_SLACK)),
                           error_vs_reference=err,
                           accurate=bool(abs(err) <= tolerance * (1 + _REL_SLACK)) if np.isfinite(err) else False)
                rows.append(row)
    out = pd.DataFrame(rows)
    out = out.sort_values(["law", "protocol", "parameter", "breakoff", "group", "dt_fraction"],
                          kind="stable", na_position="first").reset_index(drop=True)
    extra_cols = [c for c in out.columns if c not in cols]
    return out.reindex(columns=cols[:6] + extra_cols + cols[6:])


def _prefix_extent(flags):
    """Index of the last True of the leading run of Trues in ``flags`` (-1 if it starts False)."""
    k = -1
    for f in flags:
        if not f:
            break
        k += 1
    return k


def convergence_table(df, tolerance=DEFAULT_TOLERANCE):
    """One row per group: the pull-off force against dt fraction and where it converges.

    Columns: ``law``, ``protocol``, ``parameter_name``, ``parameter``, ``breakoff``, ``group``
    (other swept keys), ``n_runs``, ``n_dt``, ``dt_fractions`` and ``forces_N`` (lists,
    ascending dt), ``converged_dt_fraction`` (the smallest), ``converged_force_N``,
    ``reference_force_N``, ``converged_error_vs_reference`` ((F_conv - ref) / ref),
    ``largest_converged_dt_fraction``, ``first_divergent_dt_fraction`` (the next dt fraction
    tested, whose force leaves the band; NaN if none does), ``max_deviation``,
    ``largest_accurate_dt_fraction``, ``resolved`` (at least two dt fractions), ``judged`` (at
    least :data:`MIN_DT_TO_JUDGE`), ``verdict`` (the group's, in words), ``tolerance``.
    """
    pts = convergence_points(df, tolerance)
    cols = ["law", "protocol", "parameter_name", "parameter", "breakoff", "group", "n_runs", "n_dt",
            "dt_fractions", "forces_N", "converged_dt_fraction", "converged_force_N",
            "reference_force_N", "converged_error_vs_reference", "largest_converged_dt_fraction",
            "first_divergent_dt_fraction", "max_deviation", "largest_accurate_dt_fraction",
            "resolved", "judged", "verdict", "tolerance"]
    if pts.empty:
        return pd.DataFrame(columns=cols)
    keys = ["law", "protocol", "parameter_name", "parameter", "breakoff", "group"]
    extra = [c for c in pts.columns if c.startswith(PARAM_PREFIX)]
    cols = cols[:6] + extra + cols[6:]
    rows = []
    for _, g in pts.groupby([pts[k].map(_norm_key) for k in keys], sort=False):
        g = g.sort_values("dt_fraction")
        dts = g["dt_fraction"].tolist()
        k = _prefix_extent(g["within_tolerance"].tolist())
        ka = _prefix_extent(g["accurate"].tolist())
        first = g.iloc[0]
        rows.append({
            "law": first["law"], "protocol": first["protocol"], "parameter_name": first["parameter_name"],
            "parameter": first["parameter"], "breakoff": first["breakoff"], "group": first["group"],
            **{c: first[c] for c in extra},
            "n_runs": int(g["n_runs"].sum()), "n_dt": len(dts), "dt_fractions": dts,
            "forces_N": g["force_N"].tolist(),
            "converged_dt_fraction": dts[0], "converged_force_N": first["force_N"],
            "reference_force_N": first["reference_force_N"],
            "converged_error_vs_reference": first["error_vs_reference"],
            "largest_converged_dt_fraction": dts[k],
            "first_divergent_dt_fraction": dts[k + 1] if k + 1 < len(dts) else math.nan,
            "max_deviation": float(g["deviation"].max()),
            "largest_accurate_dt_fraction": dts[ka] if ka >= 0 else math.nan,
            "resolved": len(dts) >= 2, "judged": len(dts) >= MIN_DT_TO_JUDGE,
            "verdict": group_verdict(dts, k), "tolerance": tolerance,
        })
    return pd.DataFrame(rows, columns=cols)


def group_verdict(dts, k):
    """One group's verdict in words: ``dts`` its ascending dt fractions, ``k`` the index of its
    largest converged one."""
    if len(dts) < MIN_DT_TO_JUDGE:
        return "not enough steps to judge (%d)" % len(dts)
    if k == len(dts) - 1:
        return "converged at every step run (up to %g %%)" % (100 * dts[k])
    return "converged up to %g %%, out of band at %g %%" % (100 * dts[k], 100 * dts[k + 1])


def _same(a, b):
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b))


def _finding(law, protocol, groups, claim, tolerance):
    """The finding of one (law, protocol): a dict with a verdict and a sentence."""
    res = groups[groups["resolved"]]
    # only the groups with enough steps set the verdict; the two-step ones when none has
    judged = groups[groups["judged"]] if "judged" in groups else groups.iloc[0:0]
    n_short = int(len(res) - len(judged))
    if len(judged):
        res = judged
    tested = sorted({d for lst in groups["dt_fractions"] for d in lst})
    f = {"law": law, "protocol": protocol, "claim_dt_fraction": claim, "tolerance": tolerance,
         "n_groups": int(len(groups)), "n_resolved_groups": int(len(res)),
         "dt_fractions_tested": tested, "required_dt_fraction": math.nan,
         "first_divergent_dt_fraction": math.nan, "largest_converged_min": math.nan,
         "largest_converged_median": math.nan, "largest_converged_max": math.nan,
         "limiting_parameter": math.nan, "n_judged_groups": int(len(judged)),
         "n_groups_too_few_steps": n_short, "recommended_dt_fraction": math.nan,
         "max_abs_error_vs_reference": float(np.nanmax(np.abs(groups["converged_error_vs_reference"].to_numpy(float))))
         if groups["converged_error_vs_reference"].notna().any() else math.nan}
    name = {"jkr": "JKR", "linear": "linear cohesion", "dmt": "DMT", "hertz": "Hertz"}.get(law, law)
    head = "%s, protocol %s" % (name, protocol)
    if res.empty:
        f["verdict"] = "untested"
        f["sentence"] = f["own_sentence"] = ("%s: no group of usable runs has two or more time steps; convergence "
                                             "not tested." % head)
        return f
    lc = res["largest_converged_dt_fraction"].to_numpy(float)
    fd = res["first_divergent_dt_fraction"].to_numpy(float)
    required = float(lc.min())
    diverge = float(np.nanmin(fd)) if np.isfinite(fd).any() else math.nan
    limiting = res.iloc[int(np.argmin(lc))]
    f.update(required_dt_fraction=required, first_divergent_dt_fraction=diverge,
             largest_converged_min=required, largest_converged_median=float(np.median(lc)),
             largest_converged_max=float(lc.max()), limiting_parameter=float(limiting["parameter"]),
             recommended_dt_fraction=required if len(judged) else math.nan)
    band = ("the force stays within %g %% of its smallest-step value for every dt <= %g %% of dt_R "
            "in all %d group%s%s" % (100 * tolerance, 100 * required, len(res), "s" if len(res) != 1 else "",
                                     " with %d or more steps" % MIN_DT_TO_JUDGE if len(judged) else
                                     " (each with fewer than %d steps: not enough to judge)" % MIN_DT_TO_JUDGE))
    if len(judged) and n_short:
        band += " (%d group%s with fewer steps not judged)" % (n_short, "s" if n_short != 1 else "")
    band += ("" if math.isnan(diverge) else "; it first leaves that band at %g %%" % (100 * diverge))
    # the finding without the paper's claim, for a material other than the paper's
    f["own_sentence"] = "%s: %s." % (head, band)
    if claim is None:
        f["verdict"] = "no-claim"
        f["sentence"] = "%s: %s (the paper makes no claim for this law)." % (head, band)
        return f
    paper = "the paper says %g %% is needed" % (100 * claim)
    if required > claim and not _same(required, claim):
        f["verdict"] = "larger-steps-suffice"
        verdict = "steps larger than the paper's suffice"
    elif _same(required, claim):
        if math.isnan(diverge):
            f["verdict"] = "consistent-upper-bound-untested"
            verdict = "consistent, but no larger step was tested"
        else:
            f["verdict"] = "consistent"
            verdict = "consistent with the paper"
    elif not math.isnan(diverge) and (diverge < claim or _same(diverge, claim)):
        f["verdict"] = "smaller-steps-needed"
        verdict = "even the paper's step is too large"
    else:
        f["verdict"] = "inconclusive"
        verdict = "inconclusive: the paper's value lies between the tested steps"
    f["sentence"] = "%s: %s; %s -> %s." % (head, band, paper, verdict)
    return f


def summarise_convergence(table, claims=None, tolerance=None):
    """Per-law findings from a :func:`convergence_table`, testing the paper's claims.

    Returns ``{law: {"law", "claim_dt_fraction", "protocols": {protocol: finding}, "sentences",
    "verdict"}}``; a finding holds ``required_dt_fraction`` (the largest dt fraction that is
    converged in every group), ``first_divergent_dt_fraction``, the spread over groups, the
    largest |error| of the converged values against the analytic reference, a ``verdict``
    (consistent, consistent-upper-bound-untested, larger-steps-suffice, smaller-steps-needed,
    inconclusive, untested, no-claim) and a ``sentence``.  The law's ``verdict`` is that of the
    ``pulloff`` protocol when it was run, else of the first protocol.
    """
    claims = PAPER_CLAIMS if claims is None else claims
    out = {}
    if table is None or len(table) == 0:
        return out
    if tolerance is None:
        tolerance = float(table["tolerance"].iloc[0]) if "tolerance" in table else DEFAULT_TOLERANCE
    order = {law: i for i, law in enumerate(("jkr", "linear", "dmt", "hertz"))}
    groups = sorted(table.groupby("law", sort=True), key=lambda kv: (order.get(kv[0], len(order)), kv[0]))
    for law, lt in groups:
        claim = claims.get(law)
        protos = {}
        for protocol, pt in lt.groupby("protocol", sort=True):
            protos[protocol] = _finding(law, protocol, pt, claim, tolerance)
        main = protos.get("pulloff") or next(iter(protos.values()))
        out[law] = {"law": law, "claim_dt_fraction": claim, "protocols": protos,
                    "verdict": main["verdict"], "sentences": [p["sentence"] for p in protos.values()]}
    return out


def write_convergence(table, path):
    """Write a convergence table as CSV atomically (list cells as JSON); returns path."""
    t = table.copy()
    for c in ("dt_fractions", "forces_N"):
        if c in t:
            t[c] = t[c].map(json.dumps)
    atomic_write_text(path, t.to_csv(index=False, float_format="%.12g"))
    return path


def jsonable(obj):
    """``obj`` with numpy scalars as Python numbers and NaN as None (for json.dump)."""
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        return None if math.isnan(obj) else float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_convergence_summary(summary, path):
    """Write the per-law findings of :func:`summarise_convergence` as JSON atomically; returns path."""
    return atomic_write_json(path, jsonable(summary), indent=2)
