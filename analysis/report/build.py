"""The study's report: ``results/report.md`` and a self-contained ``results/report.html``.

The report is derived data: it is rebuilt from the reduced table, the convergence findings
(:mod:`analysis.findings.convergence`), the seed findings (:mod:`analysis.findings.seed`), the
calibration results and the figures, and states the command that regenerates each of them.
The sections are written by :mod:`analysis.report.sections` (the headline ones),
:mod:`analysis.report.timestep_section`, :mod:`analysis.report.figures_section`,
:mod:`analysis.report.differences` and the other ``*_section`` modules, the HTML by
:mod:`analysis.report.html`.

Every physical number in the text comes from the physics modules (``references``, ``jkr``,
``inverse``, ``targets``) or the findings; none is typed in here.
"""
import os

import pandas as pd

from analysis.config import params as params_mod
from analysis.findings import convergence as conv_mod
from analysis.figures import PAPER_SUFFIX
from analysis.figures.paper import fig3_step_words, fig3_time_steps
from analysis.findings.ablation import split_conditions
from analysis.findings.seed import seed_analysis
from analysis.findings.selection import fig2b_choice
from analysis.findings import uncertainty as unc
from analysis.findings.strain import small_strain_census, strain_of_runs
from analysis.physics import references
from analysis.records.calibration import load_calibration
from analysis.records.io import atomic_write_text
from analysis.records.reduce import params_from_table
from analysis.report import ablation_section
from analysis.report import differences
from analysis.report import figures_section
from analysis.report import holes_section
from analysis.report import material
from analysis.report import sections
from analysis.report import seed_section
from analysis.report import tabor_section
from analysis.report import timestep_section
from analysis.report.format import command_path, number
from analysis.report.html import markdown_to_html

REPORT_MD = "report.md"
REPORT_HTML = "report.html"
HTML_TITLE = "Cohesive DEM calibration: study report"
#: The laws whose runs give the effective modulus and radius the text uses.
SETUP_LAWS = ("jkr", "linear")


def _effective_properties(df, p):
    """E* and R* [Pa, m] of the sphere-sphere contact: the medians over ``df``'s runs where it
    has them, else from the parameters."""
    s = references.contact_setup(p)
    E, Rs = s["sphere_effective_modulus_Pa"], s["sphere_effective_radius_m"]
    if df is not None and len(df):
        e = pd.to_numeric(df.get("effective_modulus_Pa"), errors="coerce")
        r = pd.to_numeric(df.get("effective_radius_m"), errors="coerce")
        if e is not None and e.notna().any():
            E = float(e.median())
        if r is not None and r.notna().any():
            Rs = float(r.median())
    return E, Rs


def _convergence_parts(convergence, tolerance):
    """(table, summary, tolerance) of the convergence findings ``{"table", "summary",
    "tolerance"}`` made by analysis.findings.convergence (tolerance: the dict's, else the
    argument, else the table's)."""
    if not isinstance(convergence, dict) or "table" not in convergence or "summary" not in convergence:
        raise ValueError("the report needs the convergence findings {'table': convergence_table(...), "
                         "'summary': summarise_convergence(...), 'tolerance': ...} of "
                         "analysis.findings.convergence, got %r" % type(convergence).__name__)
    table, summary = convergence["table"], convergence["summary"] or {}
    tolerance = convergence.get("tolerance", tolerance)
    if tolerance is None and table is not None and len(table):
        tolerance = float(table["tolerance"].iloc[0])
    return table, summary, tolerance or conv_mod.DEFAULT_TOLERANCE


def build_markdown(results_dir, reduced_df, calibration, convergence, figures, params, reduced_path=None,
                   runs_dir=None, calibration_path=None, tolerance=None, extra_sections=None):
    """The report as Markdown text (see :func:`write_report`)."""
    if params is None:
        params = params_mod.load()
    cal = load_calibration(calibration)
    df = reduced_df
    p = params_from_table(df, fallback=params)
    s = references.contact_setup(p)
    E, Rs = _effective_properties(df[df["law"].isin(SETUP_LAWS)] if df is not None and len(df) else None, p)
    table, summary, tolerance = _convergence_parts(convergence, tolerance)
    if runs_dir is None and df is not None and len(df) and "runs_dir" in df and df["runs_dir"].notna().any():
        runs_dir = str(df["runs_dir"].dropna().iloc[0])
    reduced_shown = command_path(reduced_path or os.path.join(results_dir, "reduced.csv"))
    runs_shown = command_path(runs_dir) if runs_dir else None
    cal_shown = command_path(calibration_path) if calibration_path else (
        command_path(os.path.join(results_dir, "calibration.json")) if cal else None)
    fig_dirs = [os.path.dirname(x[0]) for x in (figures or {}).values() if x]
    fig_dir_shown = command_path(fig_dirs[0] if fig_dirs else os.path.join(results_dir, "figures"))
    seed = seed_analysis(df, p, runs_dir)
    paper = material.is_paper_material(p)
    popt = sections.params_option(params)
    rec = material.recommendation_lines(summary, results_dir, df) + sections.constant_speed_lines(cal)
    md = sections.title(len(df) if df is not None else 0, reduced_shown, paper,
                        params.get("material.name") or p.get("material.name"))
    # the folder's uncertainty record, if made from these parameters (else ignored, with a warning)
    unc_record = unc.current_record(results_dir, params)
    band = unc.band_of_record(unc_record)
    md += sections.summary(cal, summary, tolerance, seed, E, Rs, paper, rec, band=band)
    md += sections.runs(df, runs_shown, reduced_shown)
    md += sections.parameters(params, df, paper)
    md += sections.targets(p, E, Rs, s["radius_m"], paper, popt)
    md += sections.calibration(cal, Rs, cal_shown, paper, popt, band=band,
                                band_warnings=(unc_record or {}).get("warnings") or ())
    md += tabor_section.tabor(cal, df, p, E, Rs, paper)
    md += timestep_section.convergence(table, summary, tolerance, reduced_shown, paper, rec)
    report_cmd = "python -m analysis report %s --results %s%s%s" % (
        reduced_shown, command_path(results_dir), " --runs %s" % runs_shown if runs_shown else "", popt)
    md += _material_sections(df, p, E, Rs, table, summary, seed, params, paper, report_cmd)
    notes = {}
    if (figures or {}).get("force_overlap"):
        notes["force_overlap"] = figures_section.strain_note(strain_of_runs(df, runs_dir, p),
                                                             small_strain_census(df, p))
    captions, headings = _fig3_words(df, p, paper, figures or {})
    captions["fig2b"] = _fig2b_caption(df, paper)
    md += figures_section.figures(figures or {}, results_dir, reduced_shown, cal_shown, runs_shown, notes, paper,
                           captions, headings)
    md += sections.extra(extra_sections)
    md += sections.reproduce(results_dir, reduced_shown, runs_shown, cal_shown, fig_dir_shown, tolerance, popt)
    return "\n".join(md)


def _material_sections(df, p, E, Rs, table, summary, seed, params, paper, command):
    """The comparison with the paper and the ablation of its set-up for the paper's material; for
    another, the seed protocol's findings alone (when it was run), in its own words."""
    if paper:
        return (differences.section(df, p, E, Rs, table, summary, seed, params["jkr.surface_energy_J_m2"])
                + ablation_section.section(df, p, command) + holes_section.section(df, p))
    if not seed.get("runs"):
        return []
    return ["## The `seed` protocol", ""] + seed_section.seed_protocol(seed, material.particle_phrase(p))


def _fig3_words(df, p, paper, figures):
    """({name: caption}, {name: heading}) of Fig 3 (and of fig3_paper) at the time step it draws
    (analysis.figures.paper.fig3_time_steps: the step run at the most surface energies, ties to the
    nearest of the paper's 2 %) in the same runs as analysis.figures.make_all_figures gives it."""
    captions, headings = {}, {}
    if df is None or not len(df):
        return captions, headings
    clean, under_paper = split_conditions(df)
    for name, runs in (("fig3", clean), ("fig3" + PAPER_SUFFIX, under_paper)):
        steps = fig3_time_steps(runs, p) if name in figures and runs is not None and len(runs) else {}
        if steps:
            headings[name], captions[name] = figures_section.fig3_heading_and_caption(name, fig3_step_words(steps),
                                                                                     paper)
    return captions, headings


def _fig2b_caption(df, paper):
    """Fig 2b's caption with the surface energy it shows and why (analysis.findings.selection.fig2b_choice)."""
    gamma, why = fig2b_choice(df, paper_material=paper)
    if gamma is None:
        return None
    return ("JKR pull-off force against the time-step fraction at γ = %s J/m² (%s), with the analytic "
            "reference, the band of ±tolerance around the smallest-step force%s; the same force scale on every "
            "panel, the completed runs that are not pull-offs (e.g. lifted off) marked, F/F_ref − 1 below%s."
            % (number(gamma), why, ", and the paper's 2 %" if paper else "",
               "; cf. the paper's Fig. 2b" if paper else ""))


def write_report(results_dir, reduced_df, calibration, convergence, figures, params, reduced_path=None,
                 runs_dir=None, calibration_path=None, tolerance=None, extra_sections=None):
    """Write ``<results_dir>/report.md`` and the self-contained ``report.html``, each atomically
    (both are rendered before either is written).

    ``reduced_df``: the reduced table; ``calibration``: the calibration dict (or its JSON path, or
    None); ``convergence``: the findings of :mod:`analysis.findings.convergence`, ``{"table":
    convergence_table(...), "summary": summarise_convergence(...), "tolerance": ...}``;
    ``figures``: {name: [png, pdf]} from :func:`analysis.figures.paper.make_all_figures`;
    ``params``: the resolved :class:`Params` (for the provenance table; None loads
    ``params/default.yaml``).  The optional paths are only used to print the regenerating
    commands.  ``extra_sections``: (title, markdown path, command) triples included before the
    reproduction section (their images relative to ``results_dir``).
    Returns {"markdown": path, "html": path}.
    """
    if reduced_df is None:
        raise ValueError("write_report needs the reduced table")
    if calibration_path is None and isinstance(calibration, (str, os.PathLike)):
        calibration_path = str(calibration)
    md = build_markdown(results_dir, reduced_df, calibration, convergence, figures, params,
                        reduced_path, runs_dir, calibration_path, tolerance, extra_sections)
    page = markdown_to_html(md, results_dir, HTML_TITLE)
    md_path = os.path.join(results_dir, REPORT_MD)
    html_path = os.path.join(results_dir, REPORT_HTML)
    atomic_write_text(md_path, md + "\n")
    atomic_write_text(html_path, page)
    return {"markdown": md_path, "html": html_path}
