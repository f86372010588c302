"""The report of another powder has no leftovers (issue 17, section 4), without YADE:

- Fig 3 draws the time step run at the most surface energies (ties: the nearest to the paper's
  2 %), here 5 % and not the time-step check's one point at 2.5 %; its heading, caption and
  figure title state that step, and another material's report does not claim the paper's 2 %;
- the recommended step's stability limit is this material's (the stability map's entry at the
  file's own values, else its runs' linearised limit), not the map's worst line;
- the calibration figure's force axis, spanning less than a decade, has labelled ticks;
- the uncertainty histograms' x tick labels do not run into each other or into the neighbour's.

The figures are checked after drawing, at the size they are saved (the report shows them at about
that size).
"""
import os
import sys
import warnings

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))

from test_other_material import LIMESTONE, YAML  # noqa: E402
from test_reduce import write_run  # noqa: E402

from analysis import figures  # noqa: E402
from analysis.config import params as params_mod  # noqa: E402
from analysis.figures import calibration as calibration_fig  # noqa: E402
from analysis.figures import paper as paper_fig  # noqa: E402
from analysis.figures import style  # noqa: E402
from analysis.figures import uncertainty as uncertainty_fig  # noqa: E402
from analysis.records import reduce  # noqa: E402
from analysis.report import build as report  # noqa: E402
from analysis.report import material  # noqa: E402
from analysis.report import figures_section  # noqa: E402
from analysis.report.from_results import convergence_findings  # noqa: E402

#: The template powder's sweep as the issue met it: Fig 3's surface energies at 5 % and 10 % of
#: the Rayleigh step and one at 2.5 % (the time-step check).  5 % and 10 % tie with two surface
#: energies each; of the two, 5 % is the nearer to the paper's 2 %.
GAMMAS = (0.005, 0.01)
DT_CHECK = 0.025
DT_DRAWN = 0.05


@pytest.fixture(scope="module")
def powder(tmp_path_factory):
    base = tmp_path_factory.mktemp("powder")
    yaml_path = str(base / "params.yaml")
    with open(yaml_path, "w") as fh:
        fh.write(YAML % os.path.abspath(params_mod.DEFAULT_PARAMS))
    p = params_mod.load(yaml_path)
    runs, results = str(base / "results" / "runs"), str(base / "results")
    for g in GAMMAS:
        for dt in (0.05, 0.1):
            write_run(runs, "jkr_g%g_dt%g" % (g, dt), "jkr", parameter=g, dt_fraction=dt, extra_params=LIMESTONE)
    write_run(runs, "jkr_g%g_dt%g" % (GAMMAS[0], DT_CHECK), "jkr", parameter=GAMMAS[0], dt_fraction=DT_CHECK,
              extra_params=LIMESTONE)
    df = reduce.reduce_runs(runs)
    with warnings.catch_warnings(), style.only_formats(["png"]):
        warnings.simplefilter("ignore", figures.FigureSkipped)
        figs = figures.make_all_figures(df, os.path.join(results, "figures"), runs_dir=runs, only=["fig3"])
    paths = report.write_report(results, df, None, convergence_findings(df, 1e-2), figs, p, runs_dir=runs)
    with open(paths["markdown"], encoding="utf-8") as fh:
        md = fh.read()
    return {"df": df, "md": md, "params": p, "results": results}


def _captured(monkeypatch, module, attribute="save"):
    """Make ``module``.save keep the figure (drawn) instead of writing it; returns the list it fills."""
    kept = []

    def keep(fig, out_dir, name):
        fig.canvas.draw()
        kept.append(fig)
        return []
    monkeypatch.setattr(module, attribute, keep)
    return kept


def test_fig3_heading_and_caption_name_the_step_drawn(powder):
    steps = paper_fig.fig3_time_steps(powder["df"], powder["params"])
    assert steps == {"pulloff": pytest.approx(DT_DRAWN)}, \
        ("Fig 3 draws the step of the most surface energies, ties to the nearest of 2 %%: 5 %% (2 at 5 and "
         "10 %%, 1 at 2.5 %%); got %r" % steps)
    md = powder["md"]
    assert "### JKR at 5 % of the Rayleigh step, with the targets\n" in md, \
        "Fig 3's heading names the 5 %% drawn; headings: %s" % [ln for ln in md.splitlines() if ln.startswith("### JKR")]
    assert "at a time step of 5 % of the Rayleigh step" in md, "Fig 3's caption names 5 %"
    assert " 2 % " not in md.replace("2.5 %", ""), \
        "another material's report claims no 2 %%: %s" % [ln[:100] for ln in md.splitlines() if " 2 % " in ln]


def test_fig3_title_names_the_step_drawn(powder, monkeypatch, tmp_path):
    kept = _captured(monkeypatch, paper_fig)
    paper_fig.fig3(powder["df"], str(tmp_path), powder["params"])
    title = kept[0]._suptitle.get_text()
    assert "at 5 % of the Rayleigh step" in title and "paper's time step" not in title, \
        "the title states the 5 %% drawn, not 'the paper's time step': %r" % title
    panel = kept[0].axes[0]
    assert len(panel.get_lines()[0].get_xdata()) == len(GAMMAS), \
        "the panel draws the sweep's %d surface energies, not the time-step check's one; got %r" % (
            len(GAMMAS), list(panel.get_lines()[0].get_xdata()))
    assert "paper" not in title, "another material's Fig 3 title cites no paper: %r" % title


def test_paper_material_heading_says_why_the_step_is_not_the_papers():
    heading, caption = figures_section.fig3_heading_and_caption("fig3", "2.5 % of the Rayleigh step", paper=True)
    assert heading == ("JKR at 2.5 % of the Rayleigh step, with the targets (paper's Fig. 3), the step run "
                       "at the most surface energies, not the paper's 2 %"), heading
    heading, _ = figures_section.fig3_heading_and_caption("fig3", "2 % of the Rayleigh step", paper=True)
    assert heading == "JKR at 2 % of the Rayleigh step, with the targets (paper's Fig. 3)", heading


def test_stability_limit_is_this_materials_not_the_maps_worst(powder, tmp_path):
    """The map's lines at other E, R or k (the E = 1e6 Pa line is the worst, 1.3) are not this
    material's: the plate-speed line at the runs' own speed ratio (0.2) is, 2.6."""
    from analysis.records.stability_map import write_map
    from analysis.findings import stability
    rows = []
    for name, law, axis_value, stable_max in (("Young's modulus", "jkr", 1e6, 1.3), ("plate speed", "jkr", 0.2, 2.6),
                                              ("plate speed", "jkr", 1.0, 2.5)):
        for dtf, outcome in ((stable_max, "pulled-off"), (stable_max * 1.05, "unstable")):
            rows.append({"map": name, "axis": "x", "axis_value": axis_value, "law": law, "protocol": "pulloff",
                         "dt_fraction": dtf, "outcome": outcome,
                         "status": stability.classify(outcome, dtf, 1.0), "outside_theory": False,
                         "relative_error": 1e-6 if outcome != "unstable" else float("nan"),
                         "lin_dtf_preload": 1.0, "lin_dtf_peak": 1.3, "lin_dtf_preload_undamped": 1.3})
    write_map(os.path.join(str(tmp_path), material.STABILITY_MAP_CSV), rows, list(stability.MAP_COLUMNS))
    df = powder["df"].assign(**{material.SPEED_RATIO_COLUMN: 0.2, "linearised_dt_crit_fraction": 1.1})
    limit, source = material.stability_limit(str(tmp_path), df, "jkr")
    assert limit == pytest.approx(2.6) and "own values" in source, \
        "the plate-speed line at the runs' speed ratio 0.2: 2.6, not the E = 1e6 line's 1.3; got %r (%s)" % (
            limit, source)
    limit, source = material.stability_limit(str(tmp_path), df.assign(law="linear"), "linear")
    assert limit == pytest.approx(1.1) and "linearised" in source and "this material" in source, \
        "no linear line at the material's own values: its runs' linearised limit, 1.1; got %r (%s)" % (limit, source)


def _calibration(force_lo_N=2.5e-7, force_hi_N=4.05e-7):
    """A JKR calibration of the fine pigment of issue 17 (targets 2.5e-7 and 4.05e-7 N)."""
    results = []
    for target, F, gamma in (("F_vdW2", force_lo_N, 0.008842), ("F_vdW1", force_hi_N, 0.01434)):
        results.append({"law": "jkr", "target": target, "target_force_N": F, "parameter_name": "surface_energy_J_m2",
                        "analytic_parameter": gamma, "simulated_parameter": gamma, "simulated_force_N": F,
                        "uncertainty": 1e-10, "runs": [{"parameter": gamma, "peak_tensile_force_N": F}]})
    return {"tolerance": 1e-3, "results": results}


@pytest.mark.parametrize("forces", [(2.5e-7, 4.05e-7), (3.14e-7, 4.17e-7), (4.1e-7, 4.3e-7)])
def test_calibration_force_axis_has_tick_labels(forces, monkeypatch, tmp_path):
    kept = _captured(monkeypatch, calibration_fig)
    calibration_fig.fig_calibration(_calibration(*forces), str(tmp_path))
    ax = kept[0].axes[0]
    lo, hi = ax.get_ylim()
    shown = [t.get_text() for t in ax.get_yticklabels() if t.get_text() and lo <= t.get_position()[1] <= hi]
    assert len(shown) >= 3, "a force axis of %.3g-%.3g N has 3 or more labelled ticks; got %r" % (lo, hi, shown)
    xshown = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
    assert len(xshown) >= 2, "the surface-energy axis has 2 or more labelled ticks; got %r" % xshown


def _uncertainty_result(seed=1):
    """Monte Carlo samples shaped like the pigment's: gamma near 0.0143 and 0.0088 J/m2, k near
    5.8e5 and 4.9e5 J/m3 (six-digit tick values)."""
    rng = np.random.default_rng(seed)
    centres = {"gamma_F_vdW1_J_m2": 0.0143, "gamma_F_vdW2_J_m2": 0.0088, "k_F_vdW1_J_m3": 5.8e5,
               "k_F_vdW2_J_m3": 4.9e5}
    samples = {q: c * (1 + 0.06 * rng.standard_normal(2000)) for q, c in centres.items()}
    levels = [2.5, 16.0, 50.0, 84.0, 97.5]
    return {"_samples": samples, "samples": 2000, "seed": seed, "percentile_levels": levels,
            "percentiles": {q: list(np.percentile(a, levels)) for q, a in samples.items()}}


def _overlapping(boxes):
    return [(i, j) for i in range(len(boxes)) for j in range(i + 1, len(boxes)) if boxes[i].overlaps(boxes[j])]


def test_uncertainty_x_labels_do_not_overlap(monkeypatch, tmp_path):
    kept = _captured(monkeypatch, style)
    uncertainty_fig.plot(_uncertainty_result(), str(tmp_path))
    fig = kept[0]
    renderer = fig.canvas.get_renderer()
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 4, "four histograms; got %d" % len(axes)
    for ax in axes:
        lo, hi = ax.get_xlim()
        labels = [t for t in ax.get_xticklabels() if t.get_text() and t.get_visible() and lo <= t.get_position()[0] <= hi]
        boxes = [t.get_window_extent(renderer) for t in labels]
        assert not _overlapping(boxes), "the x tick labels of %r overlap each other: %s" % (
            ax.get_title(), [t.get_text() for t in labels])
    for left, right in ((axes[0], axes[1]), (axes[2], axes[3])):
        lbox = left.xaxis.get_tightbbox(renderer)
        rbox = right.xaxis.get_tightbbox(renderer)
        assert not lbox.overlaps(rbox), "the x labels of neighbouring panels %r and %r overlap (%s, %s)" % (
            left.get_title(), right.get_title(), lbox, rbox)
    for upper, lower in ((axes[0], axes[2]), (axes[1], axes[3])):
        xbox, tbox = upper.xaxis.get_tightbbox(renderer), lower.title.get_window_extent(renderer)
        assert not xbox.overlaps(tbox), "the x label of %r runs into the title of %r below it" % (
            upper.get_title(), lower.get_title())


def test_another_materials_fig3_draws_no_paper_eq8_line(powder, monkeypatch, tmp_path):
    """The paper's eq (8), 1.5 pi gamma R*, belongs to its glass beads: another material's Fig 3
    legend has the analytic F_c = 3 pi gamma R* and no eq (8) line."""
    kept = _captured(monkeypatch, paper_fig)
    paper_fig.fig3(powder["df"], str(tmp_path), powder["params"])
    labels = [t.get_text() for ax in kept[0].axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert any("3\\pi" in l or "3π" in l for l in labels), "the analytic F_c line expected in %s" % labels
    assert not any("eq (8)" in l for l in labels), "no paper's eq (8) line for another material; got %s" % labels


def test_paper_material_fig3_keeps_the_papers_step(tmp_path):
    """The default study's grid shape: the surface-energy sweep at 1, 2, 5, 20 and 40 % of the
    Rayleigh step, one more surface energy (the break-off sweep's) at 2 % and 20 %, and 170 J/m2
    alone at 2.5 % and 10 % (the time-step sweep).  2 % and 20 % tie with the most surface
    energies; 2 % is the paper's own, so Fig 3 stays at 2 %, as before the rule counted them."""
    runs = str(tmp_path / "runs")
    for dt in (0.01, 0.02, 0.05, 0.2, 0.4):
        for g in (1e-3, 0.1, 170.0):
            write_run(runs, "jkr_g%g_dt%g" % (g, dt), "jkr", parameter=g, dt_fraction=dt)
    for dt in (0.02, 0.2):
        write_run(runs, "jkr_g0.05_dt%g" % dt, "jkr", parameter=0.05, dt_fraction=dt)
    for dt in (0.025, 0.1):
        write_run(runs, "jkr_g170_dt%g" % dt, "jkr", parameter=170.0, dt_fraction=dt)
    steps = paper_fig.fig3_time_steps(reduce.reduce_runs(runs), params_mod.load(None))
    assert steps == {"pulloff": pytest.approx(0.02)}, \
        "the paper's beads: 2 %% (4 surface energies, tied with 20 %%, nearer to 2 %%); got %r" % steps
