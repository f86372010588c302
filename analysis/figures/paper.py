"""The paper's figures 2a, 2b, 3 and 4 redrawn from the reduced table, with the analytic
reference beside the simulated points; one panel per protocol (``pulloff``, ``seed``,
``kinematic``) present.

Each figure function takes the reduced DataFrame (analysis.records.reduce), the output folder
and the parameters, writes the figure as PNG and PDF and returns ``[png_path, pdf_path]``; when
the data for a figure are missing it warns (FigureSkipped) and returns ``[]``.  Only usable runs
(status ok, stable, pulled-off or lifted-off) are plotted; the number left out is written in the
first panel.  Analytic curves come from the physics modules (jkr, linear_cohesion), the targets
from references.target_forces.
"""
import numpy as np
import pandas as pd

from analysis.findings.paper import PAPER_FIG2B_GAMMA, PAPER_FIG3_DT_FRACTION, is_paper_material
from analysis.findings.strain import SMALL_STRAIN_RATIO
from analysis.findings.selection import (fig2b_surface_energy, main_breakoff, nearest, params_or_table,
                                         protocols_present, sphere_contact, usable_runs_of_law)
from analysis.figures.style import (dt_colors, excluded_note, finish, finish_with_residuals, log_axes, panels,
                                    panels_with_residuals, parameter_grid, percent_label, save, skip, styled)
from analysis.physics import jkr
from analysis.physics import linear_cohesion
from analysis.physics import references
from analysis.records.reduce import STATUS_OK, usable

TARGET_STYLE = {"F_vdW1_N": ("tab:red", r"$F_{vdW,1}$ (Rumpf-Molerus, eq 2)"),
                "F_vdW2_N": ("tab:blue", r"$F_{vdW,2}$ (Hamaker, eq 3)")}
GAMMA_LABEL = r"surface energy $\gamma$ [J/m$^2$]"
K_LABEL = r"cohesion energy density $k$ [J/m$^3$]"


# --- panel pieces (each returns the y values it drew, for the axis scaling) ---------------------
def _weight_line(ax, protocol, p):
    if protocol == "seed":
        w = references.contact_setup(p)["weight_N"]
        ax.axhline(w, color="0.4", ls=":", lw=1.2, label="weight of one sphere, %.3g N" % w)
        return [w]
    return []


def _target_lines(ax, p):
    t = references.target_forces(p)
    out = []
    for key, (color, label) in TARGET_STYLE.items():
        ax.axhline(t[key], color=color, lw=1.4, label="%s = %.3g N" % (label, t[key]))
        out.append(t[key])
    return out


def _jkr_analytic(ax, gammas, E, R, eq8=True):
    g = parameter_grid(gammas)
    if not len(g):
        return []
    Fc = np.array([jkr.JKRCurve(x, E, R).pulloff_force for x in g])
    ax.plot(g, Fc, "k-", lw=1.6, label=r"analytic JKR pull-off $F_c = 3\pi\gamma R^*$")
    out = list(Fc)
    if eq8:
        F8 = np.array([jkr.JKRCurve(x, E, R).eq8_pullout_force for x in g])
        ax.plot(g, F8, "k--", lw=1.2, label=r"paper's eq (8): $1.5\pi\gamma R^*$ (half of $F_c$)")
        out += list(F8)
    return out


def small_strain_limit_gamma(E, Rs, R, ratio=SMALL_STRAIN_RATIO):
    """The surface energy [J/m2] above which the JKR contact radius at zero overlap a_0 =
    (4 pi gamma R*^2 / E*)^(1/3) (jkr.JKRCurve.snap_in_radius) exceeds ``ratio`` of the particle
    radius R: gamma = (ratio R)^3 E* / (4 pi R*^2), found as a_0 grows as gamma^(1/3) from jkr's
    a_0 at 1 J/m2 (one definition of a_0)."""
    a0_unit = jkr.JKRCurve(1.0, E, Rs).snap_in_radius
    return (ratio * R / a0_unit) ** 3


def _small_strain_span(axes, gammas, E, Rs, R):
    """Shade the swept surface energies where a_0/R > SMALL_STRAIN_RATIO (JKR results there are
    formula outputs outside small-strain theory) on every axis of ``axes``, the legend entry on
    the first; the span never widens the axis (it ends at the largest gamma swept)."""
    g = np.asarray([x for x in gammas if np.isfinite(x) and x > 0], float)
    limit = small_strain_limit_gamma(E, Rs, R)
    if not len(g) or g.max() <= limit:
        return None
    for i, ax in enumerate(a for a in axes if a is not None):
        ax.axvspan(max(limit, g.min()), g.max(), color="0.5", alpha=0.12, lw=0,
                   label=(r"outside small strain ($a_0/R$ > %g: $\gamma$ > %.3g J/m$^2$)" % (SMALL_STRAIN_RATIO, limit))
                   if i == 0 else None)
    return limit


def force_residuals(sub, x="parameter"):
    """(x values, F/F_ref - 1) of the runs ``sub``, sorted by ``x``: F and F_ref the mean peak
    tensile force and the mean analytic reference of the runs at each x (x without a positive
    reference left out).  What the residual panels draw."""
    s = sub.groupby(x, as_index=False)[["peak_tensile_force_N", "reference_force_N"]].mean().sort_values(x)
    s = s[s["reference_force_N"] > 0]
    return s[x].to_numpy(float), (s["peak_tensile_force_N"] / s["reference_force_N"] - 1.0).to_numpy(float)


def _marker_size(i, n):
    """Marker size of the i-th of n series: decreasing, so that series on top of each other all show."""
    return 4.5 if n <= 1 else 8.0 - 5.0 * i / (n - 1)


def _series_by_dt(ax, sub, dts=None, ax_res=None):
    """The simulated force per dt fraction against the parameter (and, on ``ax_res``, F/F_ref - 1)."""
    dts = sorted(sub["dt_fraction"].unique()) if dts is None else dts
    colors = dt_colors(dts)
    ys = []
    for i, d in enumerate(dts):
        s = sub[np.isclose(sub["dt_fraction"], d, rtol=1e-9)]
        if s.empty:
            continue
        style = dict(color=colors[d], ms=_marker_size(i, len(dts)), lw=1.0)
        f = s.groupby("parameter", as_index=False)["peak_tensile_force_N"].mean().sort_values("parameter")
        ax.plot(f["parameter"], f["peak_tensile_force_N"], "o-", label=r"simulated, $\Delta t$ = %s of $\Delta t_R$"
                % percent_label(d), **style)
        ys += list(f["peak_tensile_force_N"])
        if ax_res is not None:
            ax_res.plot(*force_residuals(s), "o-", **style)
    return ys


def _finish_force_panel(ax, parameters, ys, n_excluded, title, xlabel, ax_res=None):
    """Force against parameter on a log y axis (log x if it spans a decade), then finish (with
    the residual panel ``ax_res`` below, if given)."""
    log_axes(ax, parameters, ys)
    ax.set_yscale("log")
    excluded_note(ax, n_excluded)
    if ax_res is None:
        finish(ax, title, xlabel)
    else:
        finish_with_residuals(ax, ax_res, title, xlabel)


def _main_jkr_runs(df, params):
    """(usable JKR runs of the main break-off convention, number of JKR runs left out, that
    convention, the parameters, E*, R*, the protocols present); None if there is no such run."""
    good, n_out = usable_runs_of_law(df, "jkr")
    good, breakoff = main_breakoff(good)
    if good.empty:
        return None
    p = params_or_table(df, params)
    E, R, _ = sphere_contact(good, p)
    return good, n_out, breakoff, p, E, R, protocols_present(good)


# --- the figures ---------------------------------------------------------------------------------
@styled
def draw_fig2a(df, params=None):
    """(figure, None) of :func:`fig2a`, not saved; (None, why) if its data are missing."""
    runs = _main_jkr_runs(df, params)
    if runs is None:
        return None, "no usable JKR runs"
    good, n_out, breakoff, p, E, R, protos = runs
    paper = is_paper_material(p)
    fig, pairs = panels_with_residuals(len(protos), "JKR pull-off force against surface energy at several time "
                                       "steps (%sbreak-off: %s)" % ("cf. the paper's Fig. 2a; " if paper else "",
                                                                    breakoff))
    for (ax, ax_res), proto in zip(pairs, protos):
        sub = good[good["protocol"] == proto]
        ys = _series_by_dt(ax, sub, ax_res=ax_res)
        ys += _jkr_analytic(ax, sub["parameter"], E, R, eq8=paper)   # the paper's eq (8): its material only
        ys += _weight_line(ax, proto, p)
        _small_strain_span((ax, ax_res), sub["parameter"], E, R, references.contact_setup(p)["radius_m"])
        _finish_force_panel(ax, sub["parameter"], ys, n_out if proto == protos[0] else 0,
                            "protocol %s: force vs surface energy" % proto, GAMMA_LABEL, ax_res)
    return fig, None


@styled
def fig2a(df, out_dir, params=None, name="fig2a"):
    """JKR: pull-off force against surface energy at every dt fraction, with 3 pi gamma R*
    and the paper's eq (8) line (log y), and below each panel F/F_ref - 1 against the analytic
    reference; one panel per protocol."""
    fig, why = draw_fig2a(df, params)
    return skip(name, why) if fig is None else save(fig, out_dir, name)


#: Markers of the break-off series of fig2b, largest first so that coinciding series all show.
BREAKOFF_MARKERS = (("o", 9.0, "none"), ("s", 6.0, None), ("^", 3.5, None))


def _fig2b_panel(ax, ax_res, sub, others, curve, tolerance):
    """One protocol of fig2b: force against dt per break-off convention (F/F_ref - 1 below),
    the tolerance band around the smallest-step force, the completed runs that are not pull-offs
    (``others``, marked by outcome), the analytic forces and the paper's time step; returns the
    forces drawn."""
    ys = []
    for i, (b, sb) in enumerate(sub.groupby(sub["breakoff"].fillna("-"))):
        marker, ms, mfc = BREAKOFF_MARKERS[i % len(BREAKOFF_MARKERS)]
        style = dict(marker=marker, ms=ms, mfc=mfc, ls="-", color="C%d" % i)
        s = sb.groupby("dt_fraction", as_index=False)["peak_tensile_force_N"].mean().sort_values("dt_fraction")
        ax.plot(s["dt_fraction"], s["peak_tensile_force_N"], label="simulated, break-off %s" % b, **style)
        ax_res.plot(*force_residuals(sb, "dt_fraction"), **style)
        F0 = s["peak_tensile_force_N"].iloc[0]
        ax.axhspan(F0 * (1 - tolerance), F0 * (1 + tolerance), color="tab:green", alpha=0.12)
        ys += list(s["peak_tensile_force_N"])
    for j, (outcome, so) in enumerate(others.groupby("outcome")):
        style = dict(marker="xP"[j % 2], ms=8, ls="none", color="tab:red" if j == 0 else "tab:purple")
        ax.plot(so["dt_fraction"], so["peak_tensile_force_N"], label="outcome %s (not a pull-off)" % outcome, **style)
        ax_res.plot(*force_residuals(so, "dt_fraction"), **style)
        ys += list(so["peak_tensile_force_N"])
    ax.axhline(curve.pulloff_force, color="k", lw=1.6,
               label=r"analytic $F_c = 3\pi\gamma R^*$ = %.3g N" % curve.pulloff_force)
    ax.axhline(curve.eq8_pullout_force, color="k", ls="--", lw=1.2,
               label=r"paper's eq (8), $1.5\pi\gamma R^*$ = %.3g N" % curve.eq8_pullout_force)
    for a in (ax, ax_res):
        a.axvline(PAPER_FIG3_DT_FRACTION, color="tab:orange", ls="-.", lw=1.2,
                  label=r"paper's choice: 2 % of $\Delta t_R$" if a is ax else None)
    ax.fill_between([], [], [], color="tab:green", alpha=0.12,
                    label="±%g %% of the smallest-step force" % (100 * tolerance))
    return ys + [curve.pulloff_force, curve.eq8_pullout_force]


def _completed_not_pulled_off(df, gamma):
    """The JKR runs at ``gamma`` of status ok with a positive force that are not usable
    pull-offs (a seed run's lower sphere lifted off, a plate contact broke first)."""
    jkr_runs = df[df["law"] == "jkr"].copy()
    for c in ("peak_tensile_force_N", "reference_force_N", "parameter", "dt_fraction"):
        jkr_runs[c] = pd.to_numeric(jkr_runs[c], errors="coerce")
    keep = ((jkr_runs["status"] == STATUS_OK) & ~usable(jkr_runs) & (jkr_runs["peak_tensile_force_N"] > 0)
            & np.isclose(jkr_runs["parameter"], gamma, rtol=1e-9))
    return jkr_runs[keep]


def shared_force_limits(ys):
    """(scale, (low, high)) shared by fig2b's force panels: log if the positive forces span more
    than a decade, else linear, with a margin either side."""
    y = np.asarray([v for v in ys if np.isfinite(v) and v > 0], float)
    lo, hi = float(y.min()), float(y.max())
    if hi / lo > 10:
        return "log", (lo / 1.5, hi * 1.5)
    pad = 0.06 * (hi - lo) if hi > lo else 0.05 * hi
    return "linear", (lo - pad, hi + pad)


def _weight_in_range(ax, protocol, p, limits):
    """The weight line of a seed panel if it lies within the force limits; else a legend entry
    saying it lies below the axis."""
    if protocol != "seed":
        return
    w = references.contact_setup(p)["weight_N"]
    if limits[0] <= w <= limits[1]:
        ax.axhline(w, color="0.4", ls=":", lw=1.2, label="weight of one sphere, %.3g N" % w)
    else:
        ax.plot([], [], color="0.4", ls=":", lw=1.2, label="weight of one sphere, %.3g N (below the axis)" % w)


@styled
def draw_fig2b(df, params=None, gamma=PAPER_FIG2B_GAMMA, tolerance=1e-2):
    """(figure, None) of :func:`fig2b`, not saved; (None, why) if its data are missing."""
    good, n_out = usable_runs_of_law(df, "jkr")
    if good.empty:
        return None, "no usable JKR runs"
    p = params_or_table(df, params)
    paper = is_paper_material(p)
    g0 = fig2b_surface_energy(df, gamma, paper)
    if g0 is None:
        return None, "no JKR surface energy was run at two or more time steps"
    sel = good[np.isclose(good["parameter"], g0, rtol=1e-9)]
    others = _completed_not_pulled_off(df, g0)
    E, R, _ = sphere_contact(sel, p)
    curve = jkr.JKRCurve(g0, E, R)
    protos = protocols_present(sel)
    fig, pairs = panels_with_residuals(len(protos), r"JKR pull-off force against time step at $\gamma$ = %.4g "
                                       "J/m$^2$ (%s)" % (g0, "cf. the paper's Fig. 2b, %.4g J/m$^2$" % gamma if paper
                                                         else "the surface energy run at the most time steps"))
    ys = []
    for (ax, ax_res), proto in zip(pairs, protos):
        ys += _fig2b_panel(ax, ax_res, sel[sel["protocol"] == proto], others[others["protocol"] == proto],
                           curve, tolerance)
    scale, limits = shared_force_limits(ys)
    for (ax, ax_res), proto in zip(pairs, protos):
        _weight_in_range(ax, proto, p, limits)
        ax.set_xscale("log")
        ax.set_yscale(scale)
        ax.set_ylim(*limits)
        excluded_note(ax, n_out if proto == protos[0] else 0)
        finish_with_residuals(ax, ax_res, "protocol %s: force vs time step" % proto,
                              r"time step $\Delta t$ / Rayleigh step $\Delta t_R$ [-]")
    return fig, None


@styled
def fig2b(df, out_dir, params=None, gamma=PAPER_FIG2B_GAMMA, tolerance=1e-2, name="fig2b"):
    """JKR: pull-off force against dt fraction at gamma = 170 J/m2 (or the nearest surface
    energy swept at two or more dt fractions), with the analytic reference, the completed runs
    that are not pull-offs marked, the same force scale on every panel and F/F_ref - 1 below
    each; one panel per protocol."""
    fig, why = draw_fig2b(df, params, gamma, tolerance)
    return skip(name, why) if fig is None else save(fig, out_dir, name)


def fig3_time_steps(df, params=None, dt_fraction=PAPER_FIG3_DT_FRACTION):
    """{protocol: the dt fraction :func:`fig3` draws}: per protocol, of the usable JKR runs (the
    main break-off convention), the dt fraction at which the most surface energies were run, so
    that the panel shows the user's surface-energy sweep and not a time-step check's one point;
    among ties the one nearest ``dt_fraction`` (the paper's 2 %, in log).  {} when there are no
    such runs.  The report names these in Fig 3's heading and caption."""
    runs = _main_jkr_runs(df, params)
    if runs is None:
        return {}
    good, protos = runs[0], runs[-1]
    out = {}
    for proto in protos:
        n_gamma = good[good["protocol"] == proto].groupby("dt_fraction")["parameter"].nunique()
        out[proto] = nearest([float(d) for d in n_gamma[n_gamma == n_gamma.max()].index], dt_fraction)
    return out


def fig3_step_words(steps):
    """The time step(s) drawn as words: '2.5 % of the Rayleigh step', or per protocol when they differ."""
    unit = "of the Rayleigh step"
    values = sorted(set(steps.values()))
    if len(values) == 1:
        return "%s %s" % (percent_label(values[0]), unit)
    return "%s %s" % (", ".join("%s (%s)" % (percent_label(d), proto) for proto, d in steps.items()), unit)


@styled
def fig3(df, out_dir, params=None, dt_fraction=PAPER_FIG3_DT_FRACTION, name="fig3"):
    """JKR at the time step of :func:`fig3_time_steps` (the one of the most surface energies run,
    ties to the nearest of the paper's 2 % of dt_R; named in the title): pull-off force against
    surface energy with the targets F_vdW,1 and F_vdW,2; one panel per protocol."""
    runs = _main_jkr_runs(df, params)
    if runs is None:
        return skip(name, "no usable JKR runs")
    good, n_out, _, p, E, R, protos = runs
    steps = fig3_time_steps(df, params, dt_fraction)
    paper_words = (" (cf. the paper's Fig. 3, at %s)" % percent_label(dt_fraction)) if is_paper_material(p) else ""
    fig, axes = panels(len(protos), "JKR pull-off force against surface energy at %s, with the target forces%s"
                       % (fig3_step_words(steps), paper_words))
    for ax, proto in zip(axes, protos):
        sub = good[good["protocol"] == proto]
        d = steps[proto]
        sub = sub[np.isclose(sub["dt_fraction"], d, rtol=1e-9)]
        ys = _series_by_dt(ax, sub)
        ys += _jkr_analytic(ax, sub["parameter"], E, R, eq8=is_paper_material(p))
        ys += _target_lines(ax, p) + _weight_line(ax, proto, p)
        _small_strain_span((ax,), sub["parameter"], E, R, references.contact_setup(p)["radius_m"])
        _finish_force_panel(ax, sub["parameter"], ys, n_out if proto == protos[0] else 0,
                            r"protocol %s, $\Delta t$ = %s of $\Delta t_R$" % (proto, percent_label(d)), GAMMA_LABEL)
    return save(fig, out_dir, name)


def _linear_analytic(ax, sub, E, Rs, R):
    """|F_min| of linear cohesion over the swept k, and the runs' own references where they
    differ from it (a preload-limited reference)."""
    k = parameter_grid(sub["parameter"])
    if not len(k):
        return []
    Fmin = np.array([-linear_cohesion.LinearCohesionCurve(x, E, Rs, R).force_minimum for x in k])
    ax.plot(k, Fmin, "k-", lw=1.6, label=r"analytic $|F_{min}| = \frac{2}{3}\pi^3 k^3 R^3/(E^{*2} R^*)$")
    ref = sub.groupby("parameter")["reference_force_N"].median()
    fm = np.array([-linear_cohesion.LinearCohesionCurve(x, E, Rs, R).force_minimum for x in ref.index])
    if len(ref) and np.any(np.abs(ref.to_numpy() / fm - 1) > 1e-3):
        ax.plot(ref.index, ref.to_numpy(), "ks", mfc="none", ms=6, label="reference of the runs (preload-limited)")
    return list(Fmin)


@styled
def draw_fig4(df, params=None):
    """(figure, None) of :func:`fig4`, not saved; (None, why) if its data are missing."""
    good, n_out = usable_runs_of_law(df, "linear")
    if good.empty:
        return None, "no usable linear-cohesion runs"
    p = params_or_table(df, params)
    E, Rs, R = sphere_contact(good, p)
    protos = protocols_present(good)
    fig, pairs = panels_with_residuals(len(protos), "Linear cohesion: pull-off force against energy density at "
                                       "several time steps, with the target forces (cf. the paper's Fig. 4)")
    for (ax, ax_res), proto in zip(pairs, protos):
        sub = good[good["protocol"] == proto]
        ys = _series_by_dt(ax, sub, ax_res=ax_res)
        ys += _linear_analytic(ax, sub, E, Rs, R)
        ys += _target_lines(ax, p) + _weight_line(ax, proto, p)
        _finish_force_panel(ax, sub["parameter"], ys, n_out if proto == protos[0] else 0,
                            "protocol %s: force vs energy density" % proto, K_LABEL, ax_res)
    return fig, None


@styled
def fig4(df, out_dir, params=None, name="fig4"):
    """Linear cohesion: pull-off force against energy density at every dt fraction, with the
    targets and the analytic F_min = (2/3) pi^3 k^3 R^3 / (E*^2 R*), and below each panel
    F/F_ref - 1 against the runs' references; one panel per protocol."""
    fig, why = draw_fig4(df, params)
    return skip(name, why) if fig is None else save(fig, out_dir, name)
