"""The figures of the non-adhesive-hole configuration (analysis.findings.holes): the paper's Figs 2a,
2b, 3 and 4 drawn from its read-outs, the end state of every run, and the sensitivity to the
unknowns.

A settled read-out is a filled marker; an unsettled run (the pair still moving at the end of the
hold, docs/physics.md#settle-check) is a hollow marker at its last saved force, never joined by a
line: it is no constant force.  Forces of 0 are drawn at the floor of the steepness test
(analysis.findings.ablation.force_floor) on the log axis, and the floor is drawn.  The targets
F_vdW,1, F_vdW,2 and one sphere's weight m g are the horizontal lines.
"""
import matplotlib
import numpy as np
import pandas as pd

from analysis.findings import holes as holes_mod
from analysis.findings.ablation import force_floor
from analysis.figures.style import dt_colors, finish, panels, percent_label, save, skip, styled
from analysis.physics import references

GAMMA_LABEL = r"surface energy $\gamma$ [J/m$^2$]"
K_LABEL = r"cohesion energy density $k$ [J/m$^3$]"
READOUT_LABEL = "read-out: last saved force of the hold [N]"
STATE_STYLE = {holes_mod.JAMMED: ("tab:red", "s", "jammed against the upper plate"),
               holes_mod.HANGING: ("tab:blue", "o", "hanging (lifted off)"),
               holes_mod.PULLED_OFF: ("tab:green", "^", "pulled off"),
               "unstable": ("0.45", "x", "stopped by the guard: a sphere left the scene")}
OTHER_STATE = ("0.5", "x", "other outcome")


def _targets(p):
    t = references.target_forces(p)
    return [t["F_vdW1_N"], t["F_vdW2_N"]]


def _reference_lines(ax, p):
    t = references.target_forces(p)
    ax.axhline(t["F_vdW1_N"], color="tab:red", lw=1.2, label=r"$F_{vdW,1}$ = %.3g N" % t["F_vdW1_N"])
    ax.axhline(t["F_vdW2_N"], color="tab:blue", lw=1.2, label=r"$F_{vdW,2}$ = %.3g N" % t["F_vdW2_N"])
    w = references.contact_setup(p)["weight_N"]
    ax.axhline(w, color="0.4", ls=":", lw=1.2, label="one sphere's weight m g = %.3g N" % w)
    floor = force_floor(_targets(p))
    ax.axhline(floor, color="0.6", ls="-.", lw=0.9, label="0 N drawn at %.2g N" % floor)
    return floor


def _series(ax, runs, x_col, group_col, colors, labels, floor):
    """Settled read-outs joined per group (filled), unsettled ones hollow at their last force."""
    base_hold = pd.to_numeric(runs["hold_s"], errors="coerce").min() if "hold_s" in runs else None
    for g in sorted(runs[group_col].dropna().unique()):
        s = runs[runs[group_col] == g].sort_values(x_col)
        ok = s[s["settled"]]
        # NaN at the unsettled points: the line breaks there instead of bridging them
        y = np.where(s["settled"].to_numpy(bool), np.maximum(s["readout_N"].to_numpy(float), floor), np.nan)
        ax.plot(s[x_col], y, "o-", color=colors[g], ms=4.5, lw=1.0, label=labels(g))
        if base_hold is not None and len(ok):
            longer = ok[pd.to_numeric(ok["hold_s"], errors="coerce") > base_hold]
            if len(longer):
                ax.plot(longer[x_col], np.maximum(longer["readout_N"], floor), "D", mfc="none", mec="k", ms=7)
        bad = s[~s["settled"]]
        if len(bad):
            ax.plot(bad[x_col], np.maximum(bad["unsettled_N"].fillna(0.0), floor), "o", mfc="none",
                    color=colors[g], ms=6)


def _unsettled_legend(ax, runs=None):
    ax.plot([], [], "o", mfc="none", color="0.3", label="unsettled at the end of the hold (no constant force)")
    if runs is not None and "hold_s" in runs and pd.to_numeric(runs["hold_s"], errors="coerce").nunique() > 1:
        ax.plot([], [], "D", mfc="none", mec="k", ms=7,
                label="settled only with the longer hold %.3g s" % pd.to_numeric(runs["hold_s"]).max())


@styled
def fig_gamma(runs, out_dir, p, name="holes_fig2a_fig3"):
    """Figs 2a and 3: the JKR read-out against gamma at every time step, and at 2 % with the targets."""
    jk = holes_mod.with_long_holds(runs)
    jk = jk[jk["law"] == "jkr"]
    if jk.empty:
        return skip(name, "no baseline JKR run of the non-adhesive-hole configuration")
    fig, (a, b) = panels(2, "Non-adhesive holes: the paper's read-out against surface energy "
                         "(cf. the paper's Figs 2a and 3)")
    # the time steps of the surface-energy grid (not those run at one surface energy only, Fig 2b's)
    counts = jk.groupby("dt_fraction")["x"].nunique()
    dts = sorted(counts[counts > 2].index)
    jk = jk[jk["dt_fraction"].isin(dts)]
    colors = dt_colors(dts)
    lab = lambda d: r"$\Delta t$ = %s of $\Delta t_R$" % percent_label(d)
    for ax, sub, title in ((a, jk, "every time step (Fig 2a)"),
                           (b, jk[np.isclose(jk["dt_fraction"], holes_mod.PAPER_MAIN_DT)],
                            r"$\Delta t$ = 2 % of $\Delta t_R$, with the targets (Fig 3)")):
        floor = _reference_lines(ax, p)
        _series(ax, sub, "x", "dt_fraction", colors, lab, floor)
        _unsettled_legend(ax, sub)
        ax.axvspan(*holes_mod.NEAR_200_J_M2, color="0.9", zorder=0, label="near 200 J/m² (the paper's steep change)")
        ax.set_yscale("log")
        finish(ax, title, GAMMA_LABEL, READOUT_LABEL)
    return save(fig, out_dir, name)


@styled
def fig_time_step(runs, out_dir, p, name="holes_fig2b"):
    """Fig 2b: the JKR read-out against the time step at 170 J/m2 (and the neighbouring energies run)."""
    jk = holes_mod.with_long_holds(runs)
    jk = jk[jk["law"] == "jkr"]
    g170 = jk[np.isclose(jk["x"], holes_mod.FIG2B_GAMMA)]
    if g170.empty:
        return skip(name, "no baseline JKR run at 170 J/m2")
    fig, (ax,) = panels(1, "Non-adhesive holes: the read-out against the time step (cf. the paper's Fig. 2b)")
    floor = _reference_lines(ax, p)
    gammas = [g for g in (150.0, 170.0, 200.0, 300.0) if np.isclose(jk["x"], g).any()]
    cmap = matplotlib.colormaps["plasma"]
    colors = {g: cmap(0.85 * i / max(1, len(gammas) - 1)) for i, g in enumerate(gammas)}
    _series(ax, jk[jk["x"].isin(gammas)], "dt_fraction", "x", colors,
            lambda g: r"$\gamma$ = %g J/m$^2$" % g, floor)
    _unsettled_legend(ax, jk)
    ax.axvline(holes_mod.FIG2B_CONVERGED_DT, color="k", ls="--", lw=0.9, label="2 % (the paper: converged below)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    finish(ax, "read-out against the time step", r"time step $\Delta t / \Delta t_R$", READOUT_LABEL)
    return save(fig, out_dir, name)


@styled
def fig_linear(runs, out_dir, p, name="holes_fig4"):
    """Fig 4: the linear-cohesion read-out against k at every time step."""
    lin = holes_mod.split_variants(runs)[0]
    lin = lin[lin["law"] == "linear"]
    if lin.empty:
        return skip(name, "no baseline linear-cohesion run of the non-adhesive-hole configuration")
    fig, (ax,) = panels(1, "Non-adhesive holes: the linear-cohesion read-out against energy density "
                        "(cf. the paper's Fig. 4)")
    floor = _reference_lines(ax, p)
    dts = sorted(lin["dt_fraction"].unique())
    _series(ax, lin, "x", "dt_fraction", dt_colors(dts), lambda d: r"$\Delta t$ = %s of $\Delta t_R$"
            % percent_label(d), floor)
    _unsettled_legend(ax)
    ax.set_xscale("log")
    ax.set_yscale("log")
    finish(ax, "every time step", K_LABEL, READOUT_LABEL)
    return save(fig, out_dir, name)


@styled
def fig_states(runs, out_dir, p, name="holes_states"):
    """The end state of every baseline run: outcome (colour, marker) and settled (filled) over
    (law parameter, time step), one panel per law."""
    base = holes_mod.split_variants(runs)[0]
    laws = [l for l in ("jkr", "linear") if (base["law"] == l).any()]
    if not laws:
        return skip(name, "no baseline run of the non-adhesive-hole configuration")
    fig, axes = panels(len(laws), "Non-adhesive holes: how each run ends (filled: settled at the end of the hold)")
    for ax, law in zip(axes, laws):
        sub = base[base["law"] == law]
        for outcome, g in sub.groupby("outcome"):
            color, marker, label = STATE_STYLE.get(outcome, OTHER_STATE)
            for settled, h in g.groupby("settled"):
                ax.plot(h["x"], h["dt_fraction"], marker, color=color, mfc=color if settled else "none", ms=6,
                        ls="none", label="%s, %s (%d)" % (label, "settled" if settled else "unsettled", len(h)))
        ax.set_yscale("log")
        if law == "linear":
            ax.set_xscale("log")
        finish(ax, "JKR (EDEM V1)" if law == "jkr" else "linear cohesion", GAMMA_LABEL if law == "jkr" else K_LABEL,
               r"time step $\Delta t / \Delta t_R$")
    return save(fig, out_dir, name)


def _value_label(key, value):
    if key is None:
        return "assumed values"
    if isinstance(value, str):
        return "%s = %s" % (key.split(".")[-1], value)
    return "%s = %.3g" % (key.split(".")[-1], value)


@styled
def fig_sensitivity(runs, out_dir, p, name="holes_sensitivity"):
    """One panel per unknown: the JKR read-out against gamma for each value swept, at the larger
    of the sensitivity time steps present in every variant (settled filled, unsettled hollow), the
    assumed values in black."""
    base_runs, variants, base = holes_mod.split_variants(runs)
    base_runs = base_runs[base_runs["law"] == "jkr"]
    keys = [k for _, k in holes_mod.UNKNOWNS if any(v[0] == k and (g["law"] == "jkr").any()
                                                    for v, g in variants.items())]
    if not keys or base_runs.empty:
        return skip(name, "no JKR sensitivity runs of the non-adhesive-hole configuration")
    labels = dict((k, l) for l, k in holes_mod.UNKNOWNS)
    fig, axes = panels(len(keys), "Non-adhesive holes: sensitivity of the JKR read-out to the unknowns, "
                       "one at a time", max_cols=3)
    dt_all = [set(g["dt_fraction"]) for (k, _), g in variants.items() if k in keys]
    common = sorted(set.intersection(*dt_all, set(base_runs["dt_fraction"]))) if dt_all else []
    dt = common[-1] if common else float(base_runs["dt_fraction"].max())
    for ax, key in zip(axes, keys):
        floor = _reference_lines(ax, p)
        groups = [(None, base_runs)] + sorted(((v, g[g["law"] == "jkr"]) for (k, v), g in variants.items()
                                               if k == key), key=lambda t: str(t[0]))
        cmap = matplotlib.colormaps["tab10"]
        for i, (value, g) in enumerate(groups):
            g = g[np.isclose(g["dt_fraction"], dt)].copy()
            g["group"] = 0
            color = "k" if value is None else cmap(i % 10)
            _series(ax, g, "x", "group", {0: color},
                    lambda _g, v=value: _value_label(None if v is None else key, v if v is not None else base[key]),
                    floor)
        ax.set_yscale("log")
        finish(ax, "%s (assumed %s), $\\Delta t$ = %s" % (labels[key], base[key], percent_label(dt)), GAMMA_LABEL,
               READOUT_LABEL)
    return save(fig, out_dir, name)


_COMMON = ("Filled: settled read-outs (the last saved force of the final hold, the pair at rest), joined per "
           "series; hollow: unsettled runs at their last saved force, no constant force; 0 N drawn at the floor "
           "line; the targets and one sphere's weight as horizontal lines.")
#: Figure name -> the report's caption.
CAPTIONS = {
    "holes_fig2a_fig3": "Non-adhesive holes (params/paper_holes.yaml, assumed values): the paper's read-out against "
                        "surface energy at every time step (left, cf. Fig. 2a) and at 2 % of the Rayleigh step with "
                        "the targets (right, cf. Fig. 3); the band marks 175–225 J/m². " + _COMMON,
    "holes_fig2b": "Non-adhesive holes: the read-out against the time step at 170 J/m² and its neighbours "
                   "(cf. the paper's Fig. 2b), the paper's 2 % dashed. " + _COMMON,
    "holes_fig4": "Non-adhesive holes: the linear-cohesion read-out against energy density at every time step "
                  "(cf. the paper's Fig. 4). " + _COMMON,
    "holes_states": "Non-adhesive holes: how every run of the assumed values ends — jammed against the upper "
                    "plate, hanging from the upper sphere (lifted off), pulled off — filled when the pair is at "
                    "rest at the end of the hold.",
    "holes_sensitivity": "Non-adhesive holes: the JKR read-out against surface energy for each value of each "
                         "unknown, one at a time (the assumed values in black). " + _COMMON,
}

FIGURES = {"holes_fig2a_fig3": fig_gamma, "holes_fig2b": fig_time_step, "holes_fig4": fig_linear,
           "holes_states": fig_states, "holes_sensitivity": fig_sensitivity}


def make_holes_figures(reduced_df, out_dir, p):
    """Every figure of this module into ``out_dir``: {name: [png, pdf]}; {} when the table holds
    no run of the non-adhesive-hole configuration."""
    runs = holes_mod.holes_runs(reduced_df)
    if runs.empty:
        return {}
    return {name: draw(runs, out_dir, p) for name, draw in FIGURES.items()}
