"""Histograms of the Monte Carlo gamma and k (analysis/findings/uncertainty.py) with their
percentiles marked: one panel per law and target."""
import matplotlib.ticker
import numpy as np

from analysis.figures import style

NAME = "uncertainty"
#: At most this many labelled x ticks per panel, written with a shared power of ten beyond
#: 1e-3..1e4: six-digit labels (420000 440000 ...) run into each other at the report's width.
MAX_X_TICKS = 5
SCI_LIMITS = (-3, 4)
#: Space between the rows (style.panels leaves room for legends below the panels; these have theirs inside).
HSPACE = 0.35
PANELS = (("gamma_F_vdW1_J_m2", r"JKR $\gamma$, F$_{vdW,1}$", r"$\gamma$ [J/m$^2$]"),
          ("gamma_F_vdW2_J_m2", r"JKR $\gamma$, F$_{vdW,2}$", r"$\gamma$ [J/m$^2$]"),
          ("k_F_vdW1_J_m3", r"linear $k$, F$_{vdW,1}$", r"$k$ [J/m$^3$]"),
          ("k_F_vdW2_J_m3", r"linear $k$, F$_{vdW,2}$", r"$k$ [J/m$^3$]"))


@style.styled
def plot(result, out_dir):
    """Draw the four histograms into ``out_dir``/uncertainty.{png,pdf}; returns the paths."""
    samples = result.get("_samples") or {}
    if not samples or not len(next(iter(samples.values()))):
        return style.skip(NAME, "no Monte Carlo samples")
    fig, axes = style.panels(len(PANELS), "Calibrated parameters from the measured inputs' uncertainty "
                             "(%d samples, seed %d)" % (result["samples"], result["seed"]))
    if not style.CONSTRAINED:
        fig.subplots_adjust(hspace=HSPACE)   # the legends are inside the panels: no room below needed
    for ax, (q, title, label) in zip(np.ravel(axes), PANELS):
        a = np.asarray(samples[q])
        if np.ptp(a) > 0:
            ax.hist(a, bins=60, color="0.6")
        else:
            ax.axvspan(a[0] * 0.999, a[0] * 1.001, color="0.6")
        for level, v in zip(result["percentile_levels"], result["percentiles"][q]):
            ax.axvline(v, color="C3" if level == 50.0 else "C0", lw=1.2 if level == 50.0 else 0.8,
                       ls="-" if level in (50.0,) else "--", label="%g %%: %.3g" % (level, v))
        style.finish(ax, title, label, ylabel="samples", legend_below=False)
        _readable_x_ticks(ax)
    return style.save(fig, out_dir, NAME)


def _readable_x_ticks(ax):
    """Few x ticks, with a shared power of ten (offset text) for large or small values."""
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(nbins=MAX_X_TICKS, steps=[1, 2, 2.5, 5, 10]))
    ax.ticklabel_format(axis="x", style="sci", scilimits=SCI_LIMITS, useOffset=False)
