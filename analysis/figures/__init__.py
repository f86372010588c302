"""Figures of the study, drawn with matplotlib from the reduced table, the run logs and the
calibration: the paper's Figs 2a, 2b, 3, 4 (paper), force against overlap from the logs
(curves), the calibration (calibration), the stability map (stability; drawn by the report's
stability section).  The shared look is style; which runs are shown is decided in
analysis.findings (selection, strain).

:func:`make_all_figures` draws every figure of :data:`FIGURE_NAMES`; :data:`CAPTIONS` are the
report's captions.
"""
from analysis.figures.calibration import fig_calibration
from analysis.figures.curves import fig_force_overlap
from analysis.figures.paper import fig2a, fig2b, fig3, fig4
from analysis.figures import holes as holes_figures
from analysis.errors import InputValueError
from analysis.figures.style import FigureSkipped  # noqa: F401  (re-exported: callers catch it)
from analysis.findings.ablation import split_conditions
from analysis.findings import holes as holes_findings
from analysis.findings.selection import params_or_table
from analysis.findings.strain import SMALL_STRAIN_RATIO

#: The sentence of the JKR force-against-gamma captions on the shaded range (analysis.figures.paper).
SMALL_STRAIN_SENTENCE = ("Where shaded, γ is outside small strain: the JKR contact radius at zero overlap a₀ "
                         "exceeds %g of the particle radius there, so the JKR results are formula outputs beyond the "
                         "theory's range." % SMALL_STRAIN_RATIO)

#: Figure name -> caption (the report uses these).
CAPTIONS = {
    "fig2a": "JKR pull-off force against surface energy at several time steps (fractions of the Rayleigh "
             "step), with the analytic pull-off F_c = 3πγR* (solid) and the paper's eq (8), 1.5πγR* "
             "(dashed); below each panel F/F_ref − 1 against the analytic reference; cf. the paper's Fig. 2a. "
             + SMALL_STRAIN_SENTENCE,
    "fig2b": "JKR pull-off force against the time-step fraction at γ = 170 J/m² (or the nearest surface "
             "energy swept), with the analytic reference, the band of ±tolerance around the smallest-step "
             "force, and the paper's 2 %; the same force scale on both panels, the completed runs that are not "
             "pull-offs (e.g. lifted off) marked, F/F_ref − 1 below; cf. the paper's Fig. 2b.",
    "fig3": "JKR pull-off force against surface energy at a time step of 2 % of the Rayleigh step, with the "
            "targets F_vdW,1 and F_vdW,2; cf. the paper's Fig. 3. " + SMALL_STRAIN_SENTENCE,
    "fig4": "Linear-cohesion pull-off force against energy density at several time steps, with the targets "
            "and the analytic F_min ∝ k³; below each panel F/F_ref − 1 against the runs' references; cf. the "
            "paper's Fig. 4.",
    "force_overlap": "Sphere-sphere normal force against overlap of representative runs (from their logs), "
                     "at the smallest and largest time step run, beside the analytic curve of the law; the "
                     "representative parameter lies in the small-strain range (a₀/R and δ_max/R below 0.1) when "
                     "one does, a run outside it is flagged.",
    "calibration": "Calibration: simulated force against the law parameter, the targets, the calibrated "
                   "parameters (stars, with their uncertainty) and the analytic ones (diamonds).",
}
#: The paper's figures drawn again from the runs made under the paper's conditions (the
#: EDEM-faithful set-up, analysis.findings.ablation), when the table holds such runs.
PAPER_CONDITION_FIGURES = ("fig2a", "fig2b", "fig3", "fig4")
PAPER_SUFFIX = "_paper"
for _name in PAPER_CONDITION_FIGURES:
    CAPTIONS[_name + PAPER_SUFFIX] = (
        "Under the paper's conditions (EDEM's V1 JKR or linear cohesion, damping, the plane at a constant "
        "speed, EDEM-like output, both particles free in their holes): the largest tensile total "
        "sphere-sphere force of every step (elastic + adhesive + damping; the paper's read-outs from the saved "
        "samples are in the ablation table). " + CAPTIONS[_name])
#: The non-adhesive-hole configuration's figures (analysis.figures.holes), when the table holds its runs.
CAPTIONS.update(holes_figures.CAPTIONS)
FIGURE_NAMES = tuple(CAPTIONS)


def make_all_figures(reduced_df, out_dir, calibration=None, runs_dir=None, params=None, only=None,
                     tolerance=1e-2):
    """Every figure into ``out_dir``: {name: [png, pdf]} ([] for a figure skipped for lack of
    data, with a FigureSkipped warning).  ``only``: a subset of :data:`FIGURE_NAMES`;
    ``calibration``: the calibration dict or its JSON path; ``runs_dir``: where the logs are
    (default: the table's runs_dir column); ``tolerance``: the band drawn in fig2b."""
    names = list(FIGURE_NAMES if not only else only)
    bad = [n for n in names if n not in FIGURE_NAMES]
    if bad:
        raise InputValueError("unknown figure(s) %s (choose from %s)" % (", ".join(bad), ", ".join(FIGURE_NAMES)))
    p = params_or_table(reduced_df, params)
    clean, paper = split_conditions(reduced_df)
    makers = {
        "fig2a": lambda: fig2a(clean, out_dir, p),
        "fig2b": lambda: fig2b(clean, out_dir, p, tolerance=tolerance),
        "fig3": lambda: fig3(clean, out_dir, p),
        "fig4": lambda: fig4(clean, out_dir, p),
        "force_overlap": lambda: fig_force_overlap(clean, out_dir, runs_dir, p),
        "calibration": lambda: fig_calibration(calibration, out_dir),
    }
    hole_runs = holes_findings.holes_runs(reduced_df)
    if not hole_runs.empty:
        for n, draw_holes in holes_figures.FIGURES.items():
            makers[n] = lambda draw_holes=draw_holes: draw_holes(hole_runs, out_dir, p)
    elif not only:
        names = [n for n in names if n not in holes_figures.FIGURES]
    if paper is not None:
        draw = {"fig2a": fig2a, "fig3": fig3, "fig4": fig4}
        for n in PAPER_CONDITION_FIGURES:
            name = n + PAPER_SUFFIX
            if n == "fig2b":
                makers[name] = lambda name=name: fig2b(paper, out_dir, p, tolerance=tolerance, name=name)
            else:
                makers[name] = lambda n=n, name=name: draw[n](paper, out_dir, p, name=name)
    elif not only:
        names = [n for n in names if not n.endswith(PAPER_SUFFIX)]
    return {n: makers[n]() if n in makers else [] for n in names}
