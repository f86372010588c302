"""The report's Figures section: each figure under its heading with its caption, its notes and the
command that redraws it; Fig 3's heading and caption at the time step it draws
(analysis.figures.paper.fig3_time_steps), and another material's titles without the paper's
figure numbers.  Paths arrive already shown (see :mod:`analysis.report.sections`)."""
import os
import re

from analysis.figures import CAPTIONS
from analysis.findings.paper import PAPER_FIG3_DT_FRACTION
from analysis.findings.strain import SMALL_STRAIN_RATIO
from analysis.report.format import command_path, markdown_table, number, percent, relative_path
from analysis.report.names import law_name

FIGURE_TITLES = {
    "fig2a": "JKR: force against surface energy (paper's Fig. 2a)",
    "fig2b": "JKR: force against time step (paper's Fig. 2b)",
    "fig3": "JKR at 2 % of the Rayleigh step, with the targets (paper's Fig. 3)",
    "fig4": "Linear cohesion: force against energy density (paper's Fig. 4)",
    "force_overlap": "Force against overlap of representative runs",
    "calibration": "Calibration",
}
FIGURE_TITLES.update({n + "_paper": FIGURE_TITLES[n] + ", under the paper's conditions"
                      for n in ("fig2a", "fig2b", "fig3", "fig4")})
FIGURE_TITLES.update({"holes_fig2a_fig3": "Non-adhesive holes: read-out against surface energy (paper's Figs 2a, 3)",
                      "holes_fig2b": "Non-adhesive holes: read-out against time step (paper's Fig. 2b)",
                      "holes_fig4": "Non-adhesive holes: linear cohesion against energy density (paper's Fig. 4)",
                      "holes_states": "Non-adhesive holes: how each run ends",
                      "holes_sensitivity": "Non-adhesive holes: sensitivity to the unknowns"})



def _plot_command(name, reduced_shown, fig_dir_shown, cal_shown, runs_shown):
    cmd = "python -m analysis plot %s --out %s --only %s" % (reduced_shown, fig_dir_shown, name)
    if name == "calibration" and cal_shown:
        cmd += " --calibration %s" % cal_shown
    if name == "force_overlap" and runs_shown:
        cmd += " --runs %s" % runs_shown
    return cmd


def strain_note(strain, census=None):
    """The lines under the force-overlap figure: each representative run's small-strain ratios
    (analysis.findings.strain.strain_of_runs) and, from ``census``
    (analysis.findings.strain.small_strain_census), how many usable runs lie outside the range."""
    if not strain:
        return []
    rows = [[x["run_id"], x["law"], number(x["parameter"]), percent(x["dt_fraction"]), number(x["a0_over_R"], 3),
             number(x["max_overlap_over_R"], 3), "**outside**" if x["outside"] else "within"] for x in strain]
    out = ["The runs shown and their strain: a₀/R, a₀ the JKR contact radius at zero overlap, (4πγR\\*²/E\\*)^(1/3), "
           "and δ_max/R, the largest overlap of the run, over the particle radius R. Small-strain contact theory "
           "needs both below %g; the representative parameter is the median of those whose runs all are (of all "
           "parameters if none is), and a run outside the range is flagged in the figure."
           % SMALL_STRAIN_RATIO, "",
           markdown_table(["run", "law", "parameter", "step", "a₀/R", "δ_max/R", "small strain"], rows), ""]
    n_out = sum(1 for x in strain if x["outside"])
    if n_out:
        out += ["%d of the %d runs shown lie outside the small-strain range: no run of their law is within it."
                % (n_out, len(strain)), ""]
    flagged = ["%s: %d of %d (parameter %s and above)" % (law_name(law), n, total, number(first))
               for law, (n, total, first) in (census or {}).items() if n]
    if census:
        out += ["Usable runs outside the small-strain range: %s." % ("; ".join(flagged) if flagged else "none"), ""]
    return out


_PAPER_REFERENCE = re.compile(r"([;,] | )\(?(cf\. )?(the )?paper's (Fig\. \w+|2 %)\)?")


def own_title(text):
    """A figure title or caption without its reference to the paper's figures (another material)."""
    return _PAPER_REFERENCE.sub("", text).replace(" ()", "").replace(" , ", ", ").strip()


#: Fig 3's heading and the words of its caption that state its time step (the caption's other
#: words are analysis.figures.CAPTIONS'): the step is the one drawn, not the paper's 2 %.
FIG3_HEADING = "JKR at %s, with the targets (paper's Fig. 3)"
FIG3_CAPTION_STEP = "at a time step of 2 % of the Rayleigh step"


def fig3_heading_and_caption(name, step_words, paper=True, paper_step=PAPER_FIG3_DT_FRACTION):
    """(heading, caption) of Fig 3 (``name``: fig3 or fig3_paper) at the time step it draws,
    ``step_words`` (analysis.figures.paper.fig3_step_words: '5 % of the Rayleigh step'); for the
    paper's material, where the step drawn is not the paper's, the heading says why (the rule of
    analysis.figures.paper.fig3_time_steps: the step run at the most surface energies)."""
    heading = FIG3_HEADING % step_words
    if paper and not step_words.startswith(percent(paper_step) + " "):
        heading += ", the step run at the most surface energies, not the paper's %s" % percent(paper_step)
    if name.endswith("_paper"):
        heading += ", under the paper's conditions"
    caption = CAPTIONS.get(name, CAPTIONS["fig3"]).replace(FIG3_CAPTION_STEP, "at a time step of " + step_words)
    return heading, caption


def figures(figure_paths, results_dir, reduced_shown, cal_shown, runs_shown, notes=None, paper=True, captions=None,
            headings=None):
    """Each figure (``{name: [png, pdf]}``) as an image relative to ``results_dir``, under its
    heading (``headings`` {name: text} first, else :data:`FIGURE_TITLES`), with its caption
    (``captions`` {name: text} first, else analysis.figures.CAPTIONS; without the paper's figure
    numbers for another material), the lines of ``notes`` ({name: [Markdown lines]}) and the
    command that redraws it."""
    out = ["## Figures", ""]
    if not figure_paths:
        return out + ["No figures were made.", ""]
    fig_dirs = [os.path.dirname(p[0]) for p in figure_paths.values() if p]
    fig_dir_shown = command_path(fig_dirs[0]) if fig_dirs else "results/figures"
    for name, paths in figure_paths.items():
        heading = (headings or {}).get(name) or FIGURE_TITLES.get(name, name)
        out += ["### %s" % (heading if paper else own_title(heading)), ""]
        png = [p for p in paths or [] if p.endswith(".png")]
        if not png:
            out += ["Not drawn: this data set has no usable data for it.", ""]
            continue
        cap = (captions or {}).get(name) or CAPTIONS.get(name, name)
        cap = cap if paper else own_title(cap)
        pdf = [p for p in paths if p.endswith(".pdf")]
        out += ["![%s](%s)" % (cap, relative_path(png[0], results_dir).replace(os.sep, "/")), "",
                "%s%s" % (cap, (" PDF: `%s`." % relative_path(pdf[0], results_dir).replace(os.sep, "/")) if pdf else ""),
                ""] + list((notes or {}).get(name) or [])
        out += ["Regenerate: `%s`" % _plot_command(name, reduced_shown, fig_dir_shown, cal_shown, runs_shown), ""]
    return out

