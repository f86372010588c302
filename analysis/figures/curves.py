"""Force against overlap of representative runs, read from their CSV logs
(analysis.records.logs), beside the analytic curve of their law.

Which runs are representative, and whether they lie in the small-strain range of contact
theory (a_0/R and delta_max/R below :data:`SMALL_STRAIN_RATIO`), is decided in
analysis.findings.strain; a run outside it is flagged in the figure."""
import warnings

import numpy as np
import pandas as pd

from analysis.figures.style import FigureSkipped, finish, panels, percent_label, save, skip, styled
from analysis.findings.selection import params_or_table
from analysis.findings.strain import SMALL_STRAIN_RATIO, outside_small_strain, pick_representative_runs, strain_ratios
from analysis.physics import contact
from analysis.physics import dmt
from analysis.physics import jkr
from analysis.physics import linear_cohesion
from analysis.physics import references
from analysis.physics.catalogue import LAW_DISPLAY_NAME
from analysis.records.logs import read_log, resolve_log_path

#: The log columns the figure draws: sphere-sphere overlap (negative: gap) and normal force.
OVERLAP, FORCE = "overlap_m", "normal_force_N"
MAX_PLOT_POINTS = 5000   # a logged curve is thinned to this many points for plotting


def _si(values, unit):
    """(scale factor, prefixed unit) that shows ``values`` with at most three integer digits."""
    v = np.nanmax(np.abs(np.asarray(values, float))) if len(values) else 1.0
    for factor, prefix in ((1e-9, "n"), (1e-6, "µ"), (1e-3, "m"), (1.0, "")):
        if not np.isfinite(v) or v < 1000 * factor:
            return factor, prefix + unit
    return 1.0, unit


def _analytic_curve(row, p, dmin, dmax):
    """(overlap grid, analytic force, label, extra horizontal lines) for a run's law."""
    law = row["law"]
    E = row.get("effective_modulus_Pa")
    Rs = row.get("effective_radius_m")
    s = references.contact_setup(p)
    E = E if isinstance(E, float) and E > 0 else s["sphere_effective_modulus_Pa"]
    Rs = Rs if isinstance(Rs, float) and Rs > 0 else s["sphere_effective_radius_m"]
    R = row.get("param.particle.radius_m")
    R = float(R) if isinstance(R, (int, float)) and R > 0 else s["radius_m"]
    par = row.get("parameter")
    if law == "jkr":
        c = jkr.JKRCurve(par, E, Rs)
        d = np.linspace(c.turning_point_overlap, max(dmax, 0.0), 400)
        lines = [(-c.pulloff_force, "k", ":", r"$-F_c = -3\pi\gamma R^*$"),
                 (-c.eq8_pullout_force, "0.5", ":", "paper's eq (8), $-1.5\\pi\\gamma R^*$")]
        return d, c.force_of_overlap_array(d), r"analytic JKR, $\gamma$ = %.3g J/m$^2$ (stable branch)" % par, lines
    d = np.linspace(min(dmin, 0.0), max(dmax, 0.0), 400)
    if law == "linear":
        c = linear_cohesion.LinearCohesionCurve(par, E, Rs, R)
        return d, c.force_array(d), "analytic Hertz + cohesion, k = %.3g J/m$^3$" % par, \
            [(c.force_minimum, "k", ":", "$F_{min}$")]
    if law == "dmt":
        return d, np.array([dmt.dmt_force(x, par, E, Rs) for x in d]), \
            r"analytic DMT (YADE), $\gamma$ = %.3g J/m$^2$" % par, []
    return d, np.array([contact.hertz_force(x, E, Rs) for x in d]), "analytic Hertz", []


def _logged_curve(row, runs_dir, name):
    """The (overlap, force) rows of a run's log, thinned for plotting with the peak row kept;
    None (with a FigureSkipped warning) if the log cannot be read."""
    try:
        log = read_log(resolve_log_path(row, runs_dir), needed=(OVERLAP, FORCE))
    except (ValueError, OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        warnings.warn("%s: %s: %s" % (name, row["run_id"], exc), FigureSkipped, stacklevel=3)
        return None
    log = log[[OVERLAP, FORCE]].dropna().reset_index(drop=True)
    if len(log) > MAX_PLOT_POINTS:
        keep = np.linspace(0, len(log) - 1, MAX_PLOT_POINTS).astype(int)
        keep = np.unique(np.append(keep, int(log[FORCE].to_numpy().argmin())))
        log = log.iloc[keep]
    return log


def _strain_label(row, p):
    """'a_0/R = 0.04, delta_max/R = 0.003' of a run (the ratios it has)."""
    a0, d = strain_ratios(row, p)
    parts = ([r"a$_0$/R = %.2g" % a0] if a0 is not None else []) + (
        [r"$\delta_{max}$/R = %.2g" % d] if d is not None else [])
    return ", ".join(parts) or "strain unknown"


def _draw_law_panel(ax, law, curves, p):
    dall = np.concatenate([c[1][OVERLAP].to_numpy() for c in curves])
    fall = np.concatenate([c[1][FORCE].to_numpy() for c in curves])
    d, F, label, lines = _analytic_curve(curves[0][0], p, float(dall.min()), float(dall.max()))
    fx, xunit = _si(np.concatenate([dall, d]), "m")
    fy, yunit = _si(np.concatenate([fall, F[np.isfinite(F)]]), "N")
    flagged = []
    for r, log in curves:
        ax.plot(log[OVERLAP] / fx, log[FORCE] / fy, "-", lw=1.4, alpha=0.8,
                label=r"simulated, $\Delta t$ = %s of $\Delta t_R$;" "\n%s" % (percent_label(r["dt_fraction"]),
                                                                          _strain_label(r, p)))
        if outside_small_strain(r, p):
            flagged.append(percent_label(r["dt_fraction"]))
    if flagged:
        ax.text(0.02, 0.98, "outside small-strain range (a$_0$/R or $\\delta_{max}$/R $\\geq$ %g): "
                "$\\Delta t$ = %s" % (SMALL_STRAIN_RATIO, ", ".join(flagged)), transform=ax.transAxes,
                ha="left", va="top", fontsize=8, color="tab:red")
    ax.plot(d / fx, F / fy, "k--", lw=1.3, label=label)
    for y, color, ls, lab in lines:
        ax.axhline(y / fy, color=color, ls=ls, lw=1.0, label=lab)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.axvline(0.0, color="0.6", lw=0.6)
    finish(ax, "%s: sphere-sphere normal force vs overlap" % LAW_DISPLAY_NAME.get(law, law),
           r"overlap $\delta$ [%s] (negative: gap)" % xunit,
           "normal force [%s] (positive repulsive, negative tensile)" % yunit, legend_below=True)


@styled
def fig_force_overlap(df, out_dir, runs_dir=None, params=None, name="force_overlap"):
    """Force against overlap of representative runs (from their CSV logs) beside the analytic
    curve of their law: one panel per law."""
    p = params_or_table(df, params)
    reps = pick_representative_runs(df, runs_dir, params=p)
    if not reps:
        return skip(name, "no usable run with a readable log")
    law_curves = []
    for law, rows in reps.items():
        curves = [(r, log) for r, log in ((r, _logged_curve(r, runs_dir, name)) for r in rows)
                  if log is not None and len(log) >= 2]
        if curves:
            law_curves.append((law, curves))
    if not law_curves:
        return skip(name, "the logs lack the columns %s, %s or usable rows" % (OVERLAP, FORCE))
    fig, axes = panels(len(law_curves), "Force against overlap: simulated runs (logs) and the analytic law")
    for ax, (law, curves) in zip(axes, law_curves):
        _draw_law_panel(ax, law, curves, p)
    return save(fig, out_dir, name)
