"""Figures under the paper's conditions (analysis.figures.make_all_figures with EDEM-faithful
runs in the table): drawn apart from the clean pull-off ones, from the total per-step peak."""
import os
import sys

import matplotlib.figure
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_reduce import write_run  # noqa: E402

from analysis import figures  # noqa: E402
from analysis.figures import style  # noqa: E402
from analysis.findings import ablation  # noqa: E402
from analysis.records import reduce  # noqa: E402

PAPER = {"jkr.variant": "edem-v1", "simulation.restitution": 0.5, "simulation.speed_schedule": "constant",
         "simulation.output_interval_s": 1e-5, "simulation.protocol": "seed", "simulation.socket_adhesion": "on"}


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    root = tmp_path_factory.mktemp("mixed")
    runs = root / "runs"
    for g in (100.0, 170.0, 300.0):
        for dt in (0.02, 0.2):
            write_run(str(runs), "clean_%g_%g" % (g, dt), parameter=g, dt_fraction=dt)
            write_run(str(runs), "paper_%g_%g" % (g, dt), protocol="seed", parameter=g, dt_fraction=dt,
                      extra_params=PAPER,
                      summary_changes={"peak_total_tensile_force_N": 1e-6 * g, "readout_force_N": 0.0,
                                       "sampled_peak_tensile_force_N": 0.0})
    return root, reduce.reduce_runs(str(runs))


def test_conditions_are_split_and_the_paper_force_is_the_total_peak(mixed):
    _, df = mixed
    clean, paper = ablation.split_conditions(df)
    assert len(clean) == 6 and len(paper) == 6, "expected 6 clean and 6 paper-condition runs, got %d, %d" % (
        len(clean), len(paper))
    for _, r in paper.iterrows():
        assert r["peak_tensile_force_N"] == pytest.approx(1e-6 * r["parameter"], rel=1e-12), \
            "the paper figures must show the total per-step peak (1e-6 gamma N here)"


@pytest.fixture(scope="module")
def plotted(mixed):
    """fig2a and fig2a_paper drawn, and what they plot read back: {name: {line label: (x, y)}},
    taken from the matplotlib figures as they are saved (matplotlib's Figure.savefig, not
    analysis/)."""
    root, df = mixed
    out = {}
    real = matplotlib.figure.Figure.savefig
    for name in ("fig2a", "fig2a_paper"):
        seen = out[name] = {}

        def savefig(fig, *args, **kwargs):
            for ax in fig.axes:
                for line in ax.get_lines():
                    seen[line.get_label()] = (list(line.get_xdata()), list(line.get_ydata()))
            return real(fig, *args, **kwargs)
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(matplotlib.figure.Figure, "savefig", savefig)
            with style.only_formats(["png"]):
                figs = figures.make_all_figures(df, str(root / name), only=[name])
        assert figs[name] and all(os.path.isfile(p) for p in figs[name]), "%s not written: %s" % (name, figs)
    return out


@pytest.mark.parametrize("dt_label, dt", [("2 %", 0.02), ("20 %", 0.2)])
def test_paper_condition_figures_are_drawn_beside_the_clean_ones(mixed, plotted, dt_label, dt):
    """fig2a plots the clean runs' peak (the reduced table's peak_tensile_force_N), fig2a_paper the
    paper-condition runs' total per-step peak, 1e-6 gamma N as written, at gamma = 100, 170, 300."""
    _, df = mixed
    label = r"simulated, $\Delta t$ = %s of $\Delta t_R$" % dt_label
    clean = df[df["run_id"].str.startswith("clean_") & (df["dt_fraction"] == dt)].sort_values("parameter")
    for name, want in (("fig2a", list(clean["peak_tensile_force_N"])), ("fig2a_paper", [1e-4, 1.7e-4, 3e-4])):
        lines = plotted[name]
        assert label in lines, "%s: expected a line %r, got %s" % (name, label, sorted(lines))
        x, y = lines[label]
        assert x == [100.0, 170.0, 300.0], "%s: expected gamma = 100, 170, 300 J/m2 plotted, got %s" % (name, x)
        assert y == pytest.approx(want, rel=1e-12), "%s, dt %s: expected forces %s N, got %s" % (name, dt_label, want, y)
