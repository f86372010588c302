"""The report's time-step convergence section: the findings of analysis.findings.convergence,
the recommended step per law and the table of groups with each group's verdict."""
import numpy as np

from analysis.findings import convergence as conv_mod
from analysis.report import differences
from analysis.report.format import markdown_table, number, percent


def _signed(x):
    return "%+.2e" % x if np.isfinite(x) else "–"


def convergence(table, convergence_summary, tolerance, reduced_shown, paper=True, recommendations=()):
    """The convergence findings (analysis.findings.convergence), the recommended step per law
    and the per-group table with each group's verdict."""
    out = ["## Time-step convergence", "",
           "For each group of usable runs that differ only in the time step, the pull-off force is "
           "compared with its value at the smallest time step run; a time step counts as converged when "
           "its force and the forces of all smaller steps are within %s of that value. *Accurate* applies "
           "the same test against the analytic reference instead. A group run at fewer than %d time steps "
           "is not enough to judge and sets neither the verdict nor the recommended step.%s "
           "Regenerate: `python -m analysis convergence %s --tolerance %g`."
           % (percent(tolerance), conv_mod.MIN_DT_TO_JUDGE,
              " The paper claims 2 % of the Rayleigh step is needed with JKR and 2.5 % with linear cohesion "
              "(where EDEM suggests 10–40 %)." if paper else "", reduced_shown, tolerance), ""]
    if table is None or table.empty:
        return out + ["No group of usable runs: convergence not tested.", ""]
    out += differences.convergence_sentences(convergence_summary, paper) + [""]
    if recommendations:
        out += list(recommendations) + [""]
    rows = [[r["law"], r["protocol"], number(r["parameter"]), r["breakoff"] or "–", r["group"] or "", r["n_dt"],
             number(r["converged_force_N"]), number(r["reference_force_N"]), _signed(r["converged_error_vs_reference"]),
             percent(r["largest_converged_dt_fraction"]), percent(r["first_divergent_dt_fraction"]),
             percent(r["largest_accurate_dt_fraction"]), r.get("verdict") or "–"] for r in table.to_dict("records")]
    out += [markdown_table(["law", "protocol", "parameter", "break-off", "other keys", "steps run",
                            "F at smallest step [N]", "reference [N]", "error vs reference",
                            "largest converged step", "first step out of band", "largest accurate step",
                            "verdict"], rows), ""]
    return out

