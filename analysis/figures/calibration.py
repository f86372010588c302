"""The calibration figure: force against the law parameter for each calibrated law, from the
calibration record (analysis.records.calibration)."""
import numpy as np

from analysis.figures.style import (PARAMETER_AXIS_LABEL, PARAMETER_MATHTEXT, finish, panels, parameter_grid,
                                    percent_label, save, skip, styled)
from analysis.physics import inverse
from analysis.records.calibration import load_calibration
from analysis.physics.catalogue import COHESIVE_LAWS, LAW_DISPLAY_NAME

#: Colour and mathtext label of each target force (the calibration's target names).
TARGET_COLOR = {"F_vdW1": "tab:red", "F_vdW2": "tab:blue"}
TARGET_LABEL = {"F_vdW1": r"$F_{vdW,1}$", "F_vdW2": r"$F_{vdW,2}$"}


def _calibration_runs(ax, results):
    """The simulated runs of the calibration as grey points; returns their (x, y)."""
    pts = {}
    for r in results:
        for run in r.get("runs") or []:
            if run.get("parameter") is not None and run.get("peak_tensile_force_N") is not None:
                pts[float(run["parameter"])] = float(run["peak_tensile_force_N"])
    if not pts:
        return [], []
    px = sorted(pts)
    ax.plot(px, [pts[x] for x in px], "o", color="0.45", ms=5, label="simulated runs of the calibration")
    return px, [pts[x] for x in px]


def _target_result(ax, r):
    """One target: its force, the analytic parameter (diamond) and the calibrated one (star,
    with its uncertainty); returns the (x, y) drawn."""
    color = TARGET_COLOR.get(r["target"], "tab:purple")
    F = float(r["target_force_N"])
    ax.axhline(F, color=color, lw=1.3, label="target %s = %.3g N" % (TARGET_LABEL.get(r["target"], r["target"]), F))
    sym = PARAMETER_MATHTEXT.get(r["parameter_name"], r["parameter_name"])
    ax.plot([r["analytic_parameter"]], [F], "D", mfc="none", mec=color, ms=8,
            label="analytic %s = %.4g" % (sym, r["analytic_parameter"]))
    xs, ys = [], []
    sp = r.get("simulated_parameter")
    if sp is not None and np.isfinite(sp):
        sf = r.get("simulated_force_N")
        sf = F if sf is None or not np.isfinite(sf) else sf
        unc = r.get("uncertainty")
        ax.errorbar([sp], [sf], xerr=None if unc is None or not np.isfinite(unc) else [[unc], [unc]],
                    fmt="*", color=color, ms=13, mec="k", capsize=4,
                    label="calibrated %s = %.4g ± %.2g" % (sym, sp, unc or 0.0))
        xs.append(sp)
        ys.append(sf)
    return xs + [r["analytic_parameter"]], ys + [F]


def _law_panel(ax, law, results):
    xs, ys = _calibration_runs(ax, results)
    ref = results[0]
    try:
        slope = inverse.sensitivity_log_log(law)
    except KeyError:
        slope = None
    for r in results:
        x, y = _target_result(ax, r)
        xs += x
        ys += y
    if slope is not None and ref["analytic_parameter"] > 0:
        grid = parameter_grid(xs)
        Fa = ref["target_force_N"] * (grid / ref["analytic_parameter"]) ** slope
        ax.plot(grid, Fa, "k--", lw=1.1, label=r"analytic: $F \propto p^{%g}$" % slope)
    ax.set_xscale("log")
    ax.set_yscale("log")
    finish(ax, "%s: calibrated parameter for each target" % LAW_DISPLAY_NAME.get(law, law),
           PARAMETER_AXIS_LABEL.get(ref["parameter_name"], ref["parameter_name"]), legend_below=True)


@styled
def fig_calibration(calibration, out_dir, name="calibration"):
    """Force against law parameter for each calibrated law: the simulated runs of the
    calibration, the targets, the calibrated parameters (with their uncertainty) and the
    analytic ones, and the analytic curve F proportional to p^(d ln F / d ln p).

    ``calibration``: the calibration dict or the path of its JSON."""
    cal = load_calibration(calibration)
    if not cal or not cal["results"]:
        return skip(name, "no calibration results")
    laws = [l for l in COHESIVE_LAWS if any(r["law"] == l for r in cal["results"])]
    laws += sorted({r["law"] for r in cal["results"]} - set(laws))
    tolerance = cal.get("tolerance")
    fig, axes = panels(len(laws), "Calibration: pull-off force against the law parameter, with the targets "
                       "(tolerance %s)" % (percent_label(tolerance) if isinstance(tolerance, (int, float)) else "-"))
    for ax, law in zip(axes, laws):
        _law_panel(ax, law, [r for r in cal["results"] if r["law"] == law])
    return save(fig, out_dir, name)
