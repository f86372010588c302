"""The report's headline sections, each a function that turns given data into a list of Markdown
lines: the title, Summary, Runs, Parameters, Targets, Calibration (with the inputs' band), the
sections other steps wrote, and Reproduce.

Paths arrive already shown (``*_shown``: as a command would name them, see
:func:`analysis.report.format.command_path`).  The other sections have their own modules: the
time-step convergence :mod:`analysis.report.timestep_section`, the figures
:mod:`analysis.report.figures_section`, the comparison with the paper
:mod:`analysis.report.differences`.
"""
import os

import pandas as pd

from analysis.config import params as params_mod
from analysis.physics import catalogue
from analysis.physics import inverse
from analysis.physics import jkr
from analysis.physics import references
from analysis.records.reduce import PARAM_PREFIX, STATUS_OK, status_counts, usable
from analysis.report import differences
from analysis.report import seed_section
from analysis.report.figures_section import strain_note  # noqa: F401 - the force-overlap note, for callers
from analysis.report.format import command_path, markdown_table, number, percent
from analysis.report.names import law_name, symbol

#: At most this many runs are listed in a table of runs.
MAX_LISTED_RUNS = differences.MAX_LISTED_RUNS


#: The paper, cited once at the top of every report: for the glass beads the report reproduces and
#: corrects it; for another powder it is the method's source only (its findings are not repeated).
CITATION = ("M. Lupo, D. Sofia, D. Barletta, M. Poletto (2019), *Calibration of DEM Simulation of Cohesive "
            "Particles*, Chem. Eng. Trans. 74, 379–384 (doi:10.3303/CET1974064)")


def params_option(params):
    """`` --params FILE`` of the parameter file the report was made with ('' if it has no file)."""
    path = getattr(params, "path", None)
    return " --params %s" % command_path(path) if path else ""


def title(n_runs, reduced_shown, paper=True, material_name=None):
    if paper:
        what = "Reproduction and correction of %s" % CITATION
    else:
        what = "Calibration of %s by the method of %s" % (material_name or "the material", CITATION)
    return ["# Calibration of cohesive DEM contact laws: study report", "",
            "%s, with YADE and the `analysis` package of cohesive-dem-calibration. Built from %d run records "
            "(`%s`). SI units; forces are magnitudes of the largest tensile force." % (what, n_runs, reduced_shown), ""]


def band_of_result(band, r):
    """(p2.5, p50, p97.5) of calibration result ``r`` in ``band`` (analysis.findings.uncertainty.read_band),
    None without one."""
    return ((band or {}).get(r["law"]) or {}).get(r["target"])


def band_text(b):
    """'p2.5–p97.5 = lo–hi (p50 m)' of a band, '–' without one."""
    return "p2.5–p97.5 = %s–%s (p50 %s)" % (number(b[0], 3), number(b[2], 3), number(b[1], 3)) if b else "–"


def _value_with_band(r, band):
    """'γ = 0.01434 J/m²' and, with a band, ', band p2.5–p97.5 = ...' (bold in the bullets)."""
    unit = catalogue.PARAMETER_UNIT.get(r["parameter_name"], "")
    text = "%s = %s %s" % (symbol(r["parameter_name"]), number(r.get("simulated_parameter")), unit)
    b = band_of_result(band, r)
    return text.rstrip() + (", band %s" % band_text(b) if b else "")


def _band_words(band):
    """How the band was made, for the bullets; '' without one."""
    return (" The band is the spread of the calibrated parameter from the uncertainties (sd / interval) of the "
            "measured inputs (`uncertainty.json`, `python -m analysis uncertainty`); the bracketing is the "
            "calibration's numerical bracketing only." if band else "")


def summary(cal, convergence_summary, tolerance, seed, E, Rs, paper=True, recommendations=(), band=None):
    """The headline findings: calibrated parameters (with the inputs' band when ``band``:
    analysis.findings.uncertainty.read_band), the JKR factor, the time step, the seed runs."""
    out = ["## Summary", ""]
    for r in (cal or {}).get("results") or []:
        out.append("- %s, target %s = %s N: **%s** (bracketing %s; analytic %s)."
                   % (law_name(r["law"]), r["target"], number(r["target_force_N"], 3), _value_with_band(r, band),
                      number(r.get("uncertainty"), 2), number(r["analytic_parameter"])))
    if band and (cal or {}).get("results"):
        out.append("-" + _band_words(band))
    if paper:
        out.append("- The JKR pull-off is F_c = 3πγR\\*, twice the paper's eq (8); γ = 170 J/m² gives %s N, "
                   "orders of magnitude above the paper's micronewton forces."
                   % number(jkr.JKRCurve(differences.PAPER_GAMMA, E, Rs).pulloff_force, 3))
    for law in ("jkr", "linear"):
        if law in convergence_summary and not paper:
            f = convergence_summary[law]
            proto = "pulloff" if "pulloff" in f["protocols"] else next(iter(f["protocols"]))
            req = f["protocols"][proto]["required_dt_fraction"]
            out.append("- Time step, %s (protocol %s): %s." % (
                catalogue.LAW_DISPLAY_NAME[law], proto, "converged within %s up to %s of the Rayleigh step" % (
                    percent(tolerance), percent(req)) if req == req else "convergence not tested (one time step)"))
        elif law in convergence_summary:
            f = convergence_summary[law]
            proto = "pulloff" if "pulloff" in f["protocols"] else next(iter(f["protocols"]))
            out.append("- Time step, %s (protocol %s): converged within %s up to %s of the Rayleigh step; "
                       "paper: %s needed; %s." % (
                           catalogue.LAW_DISPLAY_NAME[law], proto, percent(tolerance),
                           percent(f["protocols"][proto]["required_dt_fraction"]),
                           percent(f["claim_dt_fraction"]), differences.VERDICT_WORDS.get(f["verdict"], f["verdict"])))
    out += list(recommendations)
    out += seed_section.seed_summary(seed) + [""]
    return out


def constant_speed_lines(cal):
    """One bullet on the calibrated results with the calibration's constant-speed keys: the time
    step for a DEM code that moves the plane at one speed (docs/physics.md#time-step-per-schedule);
    none for a calibration without them."""
    items = []
    for r in (cal or {}).get("results") or []:
        if not r.get("constant_speed_dt_s"):
            continue
        items.append("%s at %s = %s %s (%s, V = %s m/s): **dt ≤ %s s (%s of the Rayleigh step)**, V·dt ≤ %s m" % (
            catalogue.LAW_DISPLAY_NAME.get(r["law"], r["law"]), symbol(r["parameter_name"]),
            number(r.get("simulated_parameter")), catalogue.PARAMETER_UNIT.get(r["parameter_name"], ""), r["target"],
            number(r["constant_speed_plate_speed_m_s"]), number(r["constant_speed_dt_s"], 3),
            percent(r["constant_speed_dt_fraction"], 3), number(r["constant_speed_increment_m"], 3)))
    if not items:
        return []
    tol = percent(next(r["constant_speed_tolerance"] for r in cal["results"] if r.get("constant_speed_dt_s")))
    return ["- Time step with the plane at a constant speed: a user whose DEM code moves the plane at V keeps the "
            "pull-off within %s at the calibrated parameter with %s (the sampling bound, "
            "docs/physics.md#time-step-per-schedule; the recommended step above is the adaptive schedule's, which "
            "slows the plate near the peak)." % (tol, "; ".join(items))]


def runs(df, runs_shown, reduced_shown):
    c = status_counts(df)
    out = ["## Runs", "",
           "%d run records under `%s`; %d are usable (status ok, stable, pulled off with a positive force) "
           "and are the only ones the figures and the convergence analysis count (the seed analysis below reads "
           "every `seed` run of status ok with a positive force, whatever its outcome). Incomplete or "
           "inconsistent runs are kept in the table with their flags, never dropped."
           % (c["runs"], runs_shown or "(runs directory)", c["usable"]), ""]
    rows = []
    g = df.assign(_usable=usable(df)).groupby([df["law"].fillna("?"), df["protocol"].fillna("?")])
    for (law, proto), sub in g:
        outcomes = sub["outcome"].fillna("?").value_counts()
        rows.append([law, proto, len(sub), int(sub["_usable"].sum()),
                     ", ".join("%s %d" % (k, v) for k, v in outcomes.sort_index().items())])
    out += [markdown_table(["law", "protocol", "runs", "usable", "outcomes"], rows), ""]
    out += [markdown_table(["status", "runs"], [[k, v] for k, v in c["by_status"].items()]), ""]
    out += ["Regenerate: `python -m analysis reduce %s -o %s`." % (runs_shown or "RUNS_DIR", reduced_shown), ""]
    flagged = df[df["status"] != STATUS_OK]
    if len(flagged):
        out += ["Flagged runs%s:" % (" (first %d)" % MAX_LISTED_RUNS if len(flagged) > MAX_LISTED_RUNS else ""), ""]
        out += [markdown_table(["run", "status", "why"],
                               [[r["run_id"], r["status"], r["status_detail"]] for r in
                                flagged.head(MAX_LISTED_RUNS).to_dict("records")]), ""]
    return out


def _swept_note(df, key):
    """What the runs varied of parameter ``key``: '' if one value, else the range or the values."""
    col = PARAM_PREFIX + key
    if df is None or col not in df:
        return ""
    values = df[col].dropna().unique()
    if len(values) <= 1:
        return ""
    num = pd.to_numeric(pd.Series(values), errors="coerce")
    if num.notna().all():
        return "swept: %d values, %s … %s" % (len(values), number(num.min()), number(num.max()))
    return "swept: " + ", ".join(sorted(str(x) for x in values))


#: What the report says of the sources of the values, for the paper's beads and for another powder.
_SOURCES_PAPER = ("`table1` (Table 1 of the paper), `paper` (its text), `derived` (computed; the note says how), "
                  "**assumed** (our choice), `default` (the schema's default), `setting` (a simulation setting of "
                  "the file). **Table 2 of the paper, the particle and wall properties of its simulations, is "
                  "missing from its text**: every value marked assumed stands in for it.")
_SOURCES_OTHER = ("`measured` (a measurement of this material), `derived` (computed; the note says how), "
                  "**assumed** (a choice, not a measurement), `default` (the schema's default), `setting` (a "
                  "simulation setting of the file).")


#: The bulk tensile test's keys (analysis/config/bulk_schema.py): not in the pull-off parameter table.
BULK_PREFIX = "bulk."


def parameters(params, df, paper=True):
    """The resolved parameters with the source of each value and what the sweeps varied."""
    prov = getattr(params, "provenance", {}) or {}
    path_shown = command_path(getattr(params, "path", None))
    out = ["## Parameters", "",
           "The resolved parameters (`%s`, profile `%s`) with the source of each value: %s The last column "
           "shows what the sweeps varied in the runs." % (path_shown or "params", getattr(params, "profile", "?"),
                                                         _SOURCES_PAPER if paper else _SOURCES_OTHER), ""]
    rows = []
    n_assumed = 0
    for key in params_mod.SCHEMA:
        if key not in params or key.startswith(BULK_PREFIX):
            continue   # the bulk test's keys change no pull-off run: its own section gives them
        pr = prov.get(key, {})
        src = pr.get("source") or "setting"
        if src == "assumed":
            n_assumed += 1
            src = "**assumed**"
        value = params[key] if isinstance(params[key], str) else number(params[key], 6)
        rows.append([key, value, pr.get("unit") or params_mod.SCHEMA[key].unit, src, pr.get("note") or "",
                     _swept_note(df, key)])
    out += [markdown_table(["key", "value", "unit", "source", "note", "in the runs"], rows), ""]
    out += ["%d values are assumptions (marked **assumed** above). Check the file with `python -m analysis "
            "validate %s`; `python -m analysis schema` lists every key with its unit and default."
            % (n_assumed, path_shown or "params/default.yaml"), ""]
    return out


def targets(p, E, Rs, R, paper=True, params_opt=""):
    """The target forces and the law parameters that give them analytically."""
    t = references.target_forces(p)
    out = ["## Targets", "",
           "The interparticle forces to reproduce, from the bulk measurements of %s: "
           % ("Table 1" if paper else "the material (`material.*`)") +
           "σ_t = C / tan φ = %s Pa (eq 1); F_vdW,1 from the Rumpf–Molerus eq (2) with porosity %s; "
           "F_vdW,2 from the Hamaker eq (3). The law parameters that give them analytically "
           "(R* = %s m, E* = %s Pa):"
           % (number(t["tensile_strength_Pa"]), number(p["material.porosity"]), number(Rs), number(E)), ""]
    rows = []
    for key, label in (("F_vdW1_N", "F_vdW,1"), ("F_vdW2_N", "F_vdW,2")):
        F = t[key]
        rows.append([label, number(F), number(inverse.jkr_surface_energy_for_force(F, Rs)),
                     number(inverse.eq8_surface_energy_for_force(F, Rs)),
                     number(inverse.linear_energy_density_for_force(F, E, Rs, R))])
    out += [markdown_table(["target", "force [N]", "JKR γ = F/(3πR*) [J/m²]", "γ with eq (8) [J/m²]",
                            "linear k (preload ≥ δ*) [J/m³]"], rows), ""]
    out += ["Regenerate: `python -m analysis targets%s`." % params_opt, ""]
    return out


def _calibrate_command(cal, cal_shown, params_opt=""):
    """The command that rewrites the calibration file with the report's parameter file (its runs go
    beside it, in calibration_runs/, as in the study's layout)."""
    out = cal_shown or "results/calibration.json"
    cmd = "python -m analysis calibrate%s --runs-dir %s/calibration_runs -o %s" % (
        params_opt, os.path.dirname(out) or ".", out)
    if isinstance(cal.get("tolerance"), (int, float)):
        cmd += " --tolerance %g" % cal["tolerance"]
    if cal.get("protocol"):
        cmd += " --set simulation.protocol=%s" % cal["protocol"]
    if isinstance(cal.get("dt_fraction"), (int, float)):
        cmd += " --set simulation.dt_fraction=%g" % cal["dt_fraction"]
    return cmd


def _calibration_rows(cal, Rs, band=None):
    rows = []
    for r in cal["results"]:
        unit = catalogue.PARAMETER_UNIT.get(r["parameter_name"], "")
        eq8 = ""
        if r["law"] == "jkr" and r.get("target_force_N"):
            eq8 = number(inverse.eq8_surface_energy_for_force(r["target_force_N"], Rs))
        rows.append([r["law"], r["target"], number(r["target_force_N"]),
                     "%s [%s]" % (r["parameter_name"], unit) if unit else r["parameter_name"],
                     number(r["analytic_parameter"]), number(r.get("simulated_parameter")),
                     number(r.get("uncertainty"), 2)] + ([band_text(band_of_result(band, r))] if band else []) +
                    [eq8 or "–", number(r.get("sensitivity_dlnF_dlnp"), 3), number(r.get("simulated_force_N")),
                     number(r.get("relative_error"), 3), len(r.get("runs") or [])])
    return markdown_table(["law", "target", "target force [N]", "parameter", "analytic", "calibrated", "bracketing"] +
                          (["band from the inputs"] if band else []) +
                          ["eq (8) convention", "d ln F / d ln p", "simulated force [N]", "rel. error", "runs"], rows)


def calibration(cal, Rs, cal_shown, paper=True, params_opt="", band=None, band_warnings=()):
    """The calibrated parameters against the analytic ones (with the inputs' band when ``band``:
    analysis.findings.uncertainty.read_band, and its p50 warnings), the failures, the command."""
    out = ["## Calibration", ""]
    if not cal or not cal.get("results"):
        return out + ["No calibration results were given (they are written by `python -m analysis calibrate`).", ""]
    out += ["The law parameter whose simulated pull-off force meets each target, within the calibration "
            "tolerance %s (from `%s`). *Analytic* is the closed-form inversion; *calibrated* is found from "
            "the simulated runs. *Bracketing* is the numerical bracketing only: the remaining "
            "mismatch of the closest simulated force and the simulation's discretisation error, mapped "
            "through d ln F / d ln p; it does not include the uncertainty of the target force, of the "
            "assumed material constants or of the choice of contact law (see the Tabor parameter below). "
            "%sFor JKR the surface energy with the paper's eq (8) convention (twice ours) is shown beside it."
            % (percent(cal.get("tolerance")) if isinstance(cal.get("tolerance"), (int, float)) else "–",
               cal_shown or "calibration data",
               "*Band from the inputs* is the 95 % band (p2.5–p97.5, and its p50) of the calibrated parameter from "
               "the measured inputs' uncertainties (sd / interval in the parameter file; `uncertainty.json`, "
               "`python -m analysis uncertainty`). " if band else ""), ""]
    setting = []
    if cal.get("protocol"):
        setting.append("protocol `%s`" % cal["protocol"])
    if isinstance(cal.get("dt_fraction"), (int, float)):
        setting.append("time step %s of the Rayleigh step" % percent(cal["dt_fraction"]))
    if setting:
        out += ["The calibration runs used %s." % " and ".join(setting), ""]
    out += [_calibration_rows(cal, Rs, band), ""]
    for r in cal["results"]:
        out.append("- %s, target %s (%s N): calibrated %s (bracketing %s; analytic %s)."
                   % (law_name(r["law"]), r["target"], number(r["target_force_N"]), _value_with_band(r, band),
                      number(r.get("uncertainty"), 2), number(r["analytic_parameter"])))
    out += ["- %s." % w.rstrip(".") for w in (band_warnings if band else ())]
    out.append("")
    for f in cal.get("failures") or []:
        out.append("- **Not calibrated**: %s, target %s (%s N): %s." % (
            f.get("law"), f.get("target"), number(f.get("target_force_N")), f.get("reason")))
    if cal.get("failures"):
        out.append("")
    out += ["Regenerate: `%s`." % _calibrate_command(cal, cal_shown, params_opt), ""]
    if any(r["law"] == "linear" for r in cal["results"]):
        out += ["With linear cohesion the force grows as k³ (d ln F / d ln k = 3): a relative error e of "
                "k gives about 3e in the force%s." % (
                    ". This, not a numerical effect, is why the paper finds that small changes of the energy "
                    "density change the force a lot" if paper else ""), ""]
    return out



def extra(sections):
    """Sections written by other steps (e.g. the stability map): (title, Markdown path, command)
    triples; each file's Markdown is included as it is, under its own heading, and a file that
    cannot be read is left out."""
    out = []
    for heading, path, command in sections or ():
        try:
            with open(path, encoding="utf-8") as fh:
                text = fh.read().strip()
        except OSError:
            continue
        out += ["## %s" % heading, "", text, ""]
        if command:
            out += ["Regenerate: `%s`" % command, ""]
    return out


def reproduce(results_dir, reduced_shown, runs_shown, cal_shown, fig_dir_shown, tolerance, params_opt=""):
    """The commands that rebuild every table and figure of the report, with its parameter file
    (``params_opt``: `` --params FILE``) where the command reads parameters."""
    cal_opt = " --calibration %s" % cal_shown if cal_shown else ""
    runs_opt = " --runs %s" % runs_shown if runs_shown else ""
    return ["## Reproduce", "",
            "Every table and figure above is derived from the run records and can be rebuilt with:", "",
            "```sh",
            "python -m analysis reduce %s -o %s" % (runs_shown or "RUNS_DIR", reduced_shown),
            "python -m analysis convergence %s --tolerance %g" % (reduced_shown, tolerance),
            "python -m analysis plot %s --out %s%s%s" % (reduced_shown, fig_dir_shown, cal_opt, runs_opt),
            "python -m analysis report %s --results %s%s%s --tolerance %g%s"
            % (reduced_shown, command_path(results_dir), cal_opt, runs_opt, tolerance, params_opt),
            "python -m analysis targets%s          # the target forces and the parameters they need" % params_opt,
            "python -m analysis schema           # every parameter key, unit and default",
            "```", "",
            "The calibration comes from `python -m analysis calibrate` (the command is under the calibration "
            "table), the runs themselves from the YADE scripts (`yade_scripts/`, run by `python -m analysis "
            "run`); `python -m analysis study%s --results-dir %s` runs every step." % (
                params_opt, command_path(results_dir)), ""]
