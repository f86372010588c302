"""The report's comparison with the paper: "Where and why this differs from the paper".

Four findings: the factor of two in the paper's eq (8), what γ = 170 J/m² gives, what the
``seed`` protocol measures (:mod:`analysis.report.seed_section`, from
:mod:`analysis.findings.seed`), and the time steps of 2 % and 2.5 % (from
:mod:`analysis.findings.convergence`).  The convergence verdicts used by the summary are here too.
"""
import math

import numpy as np
import pandas as pd

from analysis.findings.paper import PAPER_FIG2B_GAMMA as PAPER_GAMMA
from analysis.physics import inverse
from analysis.physics import jkr
from analysis.physics import references
from analysis.records.reduce import usable
from analysis.report import seed_section
from analysis.report.format import number

#: At most this many runs are listed in a table of runs.
MAX_LISTED_RUNS = 40

VERDICT_WORDS = {
    "consistent": "consistent with the paper",
    "consistent-upper-bound-untested": "consistent with the paper, but no larger step was tested",
    "larger-steps-suffice": "larger steps than the paper's suffice",
    "smaller-steps-needed": "even the paper's step is too large",
    "inconclusive": "inconclusive (the paper's value lies between the steps tested)",
    "untested": "not tested (no group with two or more steps)",
    "no-claim": "no claim in the paper",
}

_LAW_ORDER = ("jkr", "linear", "dmt", "hertz")


def convergence_sentences(convergence_summary, paper=True):
    """The convergence findings' sentences as Markdown bullets, law by law; without the paper's
    claims (``paper`` False: another material) each protocol's own finding."""
    laws = [l for l in _LAW_ORDER if l in convergence_summary]
    laws += sorted(l for l in convergence_summary if l not in _LAW_ORDER)
    if not paper:
        return ["- " + f.get("own_sentence", f["sentence"]) for law in laws
                for f in convergence_summary[law]["protocols"].values()]
    return ["- " + s for law in laws for s in convergence_summary[law]["sentences"]]


def _jkr_pulloff_ratios(table):
    """Converged force / reference of the JKR pulloff groups of a convergence table (finite ones)."""
    if table is None or not len(table):
        return np.array([])
    jt = table[(table["law"] == "jkr") & (table["protocol"] == "pulloff")]
    ratios = (jt["converged_force_N"] / jt["reference_force_N"]).to_numpy(float)
    return ratios[np.isfinite(ratios)]


def factor_of_two(E, Rs, table, demo_gamma):
    demo = jkr.JKRCurve(demo_gamma, E, Rs)
    out = ["### The factor of two in eq (8)", "",
           "With eqs (4)–(5) as printed (γ the surface energy per surface, work of adhesion w = 2γ), the "
           "largest tensile force of a slow pull-off is **F_c = 3πγR\\***. The paper's eq (8) gives "
           "1.5πγR\\*, half of it: eq (8) holds only if its γ means w = 2γ; with eqs (4)–(5) as printed "
           "1.5πγR\\* is the force at EDEM's cut-off contact radius a_c, a point on the unstable branch, "
           "not the largest force the contact passes through. Example (γ = %s J/m², R* = %s m, "
           "E* = %s Pa): F_c = %s N, eq (8) = %s N. This report compares every simulated force with "
           "3πγR\\* and shows eq (8) beside it, labelled."
           % (number(demo_gamma), number(Rs), number(E), number(demo.pulloff_force), number(demo.eq8_pullout_force)),
           ""]
    ratios = _jkr_pulloff_ratios(table)
    if len(ratios):
        out += ["In the simulated pull-offs (protocol `pulloff`, %d JKR groups, at the smallest step of "
                "each) the peak tensile force is %.4f–%.4f × 3πγR\\* (median %.4f), i.e. %.3f × the eq (8) "
                "value: the simulations reproduce F_c = 3πγR\\*, not eq (8)."
                % (len(ratios), ratios.min(), ratios.max(), np.median(ratios), 2 * np.median(ratios)), ""]
    return out


def _simulated_at_paper_gamma(df):
    """'protocol `p`: Fmin–Fmax N over n runs' of the usable JKR runs at γ = 170 J/m², per protocol."""
    if df is None or not len(df):
        return []
    good = df[usable(df) & (df["law"] == "jkr")]
    at170 = good[np.isclose(pd.to_numeric(good["parameter"], errors="coerce"), PAPER_GAMMA, rtol=1e-6)]
    lines = []
    for proto, sub in at170.groupby("protocol"):
        F = pd.to_numeric(sub["peak_tensile_force_N"], errors="coerce")
        lines.append("protocol `%s`: %s–%s N over %d runs" % (proto, number(F.min(), 3), number(F.max(), 3), len(sub)))
    return lines


def paper_surface_energy(df, p, E, Rs):
    t = references.target_forces(p)
    c170 = jkr.JKRCurve(PAPER_GAMMA, E, Rs)
    r1, r2 = c170.pulloff_force / t["F_vdW1_N"], c170.pulloff_force / t["F_vdW2_N"]
    out = ["### γ = 170 J/m² is not a micronewton force", "",
           "The JKR pull-off force is linear in γ and independent of E*. With R* = %s m, γ = 170 J/m² "
           "(the surface energy of the paper's Fig. 2b) gives F_c = 3πγR\\* = **%s N** (eq (8): %s N), "
           "%s and %s times the targets F_vdW,1 = %s N and F_vdW,2 = %s N: about %d orders of magnitude "
           "above the micronewton forces the paper reports near that surface energy. Whatever EDEM measured "
           "there, it was not the JKR pull-off of eqs (4)–(5). Conversely the targets need γ = %s and %s "
           "J/m² (twice these with eq (8)'s convention), the range of measured surface energies of glass, "
           "not hundreds of J/m². Check: `python -m analysis reference --law jkr --set "
           "jkr.surface_energy_J_m2=170`."
           % (number(Rs), number(c170.pulloff_force, 3), number(c170.eq8_pullout_force, 3), number(r1, 3),
              number(r2, 3), number(t["F_vdW1_N"], 3), number(t["F_vdW2_N"], 3),
              int(round(math.log10(math.sqrt(r1 * r2)))),
              number(inverse.jkr_surface_energy_for_force(t["F_vdW1_N"], Rs), 3),
              number(inverse.jkr_surface_energy_for_force(t["F_vdW2_N"], Rs), 3)), ""]
    simulated = _simulated_at_paper_gamma(df)
    if simulated:
        out += ["Simulated at γ = 170 J/m²: " + "; ".join(simulated) + ".", ""]
    return out


def time_step(convergence_summary, seed):
    out = ["### Time step: 2 % and 2.5 %", ""]
    if not convergence_summary:
        return out + ["No convergence data.", ""]
    return out + convergence_sentences(convergence_summary) + [
        "", "Convergence of the force with the step says only that the integration error is small; "
        "whether the converged force is the adhesion is the separate question answered by the error "
        "against the analytic reference in the table above%s." % seed_section.time_step_note(seed), ""]


def section(df, p, E, Rs, table, convergence_summary, seed, demo_gamma):
    """The whole section: ``demo_gamma`` is the surface energy of the worked example of eq (8)."""
    return (["## Where and why this differs from the paper", ""] + factor_of_two(E, Rs, table, demo_gamma)
            + paper_surface_energy(df, p, E, Rs) + seed_section.seed_protocol(seed)
            + time_step(convergence_summary, seed))
