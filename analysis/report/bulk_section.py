"""The report's section on the bulk tensile tests (``<results>/bulk/bulk.md``, included in
report.md by the study when it exists): sigma_DEM against eq (2) and Rumpf's form, the seed
spread, the rolling-resistance sweep, the rate check and the bulk-corrected pair force.

Every number comes from the bulk table and the calibration record (analysis.findings.bulk,
analysis/bulk_study.py); none is typed in here.  Image paths are relative to the results folder.
"""
import os

import pandas as pd

from analysis.findings import bulk as bulk_findings
from analysis.report.format import command_path, markdown_table, number, percent, relative_path

TITLE = "Close the loop: the calibrated contacts in a bulk packing"


def _pm(mean, sd, digits=3):
    if mean is None or (isinstance(mean, float) and pd.isna(mean)):
        return "–"
    if sd is None or pd.isna(sd):
        return number(mean, digits)
    return "%s ± %s" % (number(mean, digits), number(sd, 2))


def _group_rows(grouped):
    rows = []
    for _, g in grouped.iterrows():
        rolling = g["rolling"] if g["rolling"] == "none" else "%s (%s)" % (
            g["rolling"], "from the cloud on" if g["rolling_in_preparation"] else "in the test only")
        rows.append([g["test"], int(g["n_spheres"]), rolling, number(g["compaction_friction"], 3),
                     "%s / %s" % (number(g["compaction_strain_rate_1_s"], 3), number(g["unloading_strain_rate_1_s"], 3)),
                     number(g["strain_rate_factor"], 3),
                     number(g["pair_force_N"], 4), int(g["seeds"]),
                     _pm(g["porosity_mean"], g["porosity_sd"], 4), _pm(g["coordination_mean"], g["coordination_sd"]),
                     _pm(g["coordination_porosity_product_mean"], g["coordination_porosity_product_sd"]),
                     _pm(g["peak_stress_Pa_mean"], g["peak_stress_Pa_sd"]),
                     number(g["rumpf_molerus_strength_Pa_mean"], 4),
                     _pm(g["strength_ratio_mean"], g["strength_ratio_sd"]),
                     "%s–%s" % (number(g["strength_ratio_min"], 3), number(g["strength_ratio_max"], 3)),
                     _pm(g["rumpf_ratio_mean"], g["rumpf_ratio_sd"])])
    return rows


def headline(df, grouped, cal):
    """One line for the terminal: the ratio range and the correction factor."""
    if grouped is None or not len(grouped):
        return "No bulk test gave a quasi-static strength."
    line = "sigma_DEM / sigma_t(eq 2): %s to %s over %d configuration(s) (seed means)" % (
        number(grouped["strength_ratio_mean"].min(), 3), number(grouped["strength_ratio_mean"].max(), 3), len(grouped))
    if cal and cal.get("pair_force_N"):
        line += "; bulk-corrected pair force %s N = %s x F_vdW,1 (seed range %s-%s N)%s" % (
            number(cal["pair_force_N"], 4), number(cal["correction_factor"], 3), number(cal["seed_force_min_N"], 3),
            number(cal["seed_force_max_N"], 3), "" if cal.get("converged") else " (NOT converged)")
    return line


def _calibration_lines(cal, p):
    if not cal:
        return []
    out = ["### The bulk-corrected calibration", ""]
    if not cal.get("pair_force_N"):
        return out + ["The root finding found no quasi-static strength: %s." % cal.get("reason", "?"), ""]
    base = ", ".join("%s = %s" % (k, v) for k, v in sorted((cal.get("base") or {}).items()))
    out += ["The pair force for which the packing's tensile strength (mean over seeds %s; %s) equals the measured "
            "σ_t = %s Pa of eq (1), found by secant steps on bulk runs (d ln σ / d ln F = %s over the %d "
            "iteration(s); %s within %s):"
            % (", ".join(str(s) for s in cal["seeds"]), base, number(cal["target_strength_Pa"], 4),
               number(cal["loglog_slope"], 3), len(cal["iterations"]),
               "converged" if cal["converged"] else "NOT converged", percent(cal["tolerance"], 2)), ""]
    rows = [[k + 1, number(it["pair_force_N"], 4), " ".join(number(s, 3) for s in it["strengths_Pa"]),
             number(it["mean_strength_Pa"], 4)] for k, it in enumerate(cal["iterations"])]
    out += [markdown_table(["iteration", "pair force F [N]", "strength per seed [Pa]", "mean [Pa]"], rows), ""]
    lv, lo, hi, pair = cal["law_values"], cal["law_values_seed_min"], cal["law_values_seed_max"], cal["pair_law_values"]
    rows = [["pull-off force F [N]", number(cal["pair_force_F_vdW1_N"], 4), number(cal["pair_force_N"], 4),
             "%s–%s" % (number(cal["seed_force_min_N"], 3), number(cal["seed_force_max_N"], 3))]]
    for key, name in (("jkr.surface_energy_J_m2", "JKR γ [J/m²] (3πγR*)"),
                      ("dmt.surface_energy_J_m2", "DMT γ [J/m²] (4πγR*)"),
                      ("linear.energy_density_J_m3", "linear k [J/m³] (unlimited preload)")):
        rows.append([name, number(pair[key], 4), number(lv[key], 4), "%s–%s" % (number(lo[key], 3), number(hi[key], 3))])
    out += [markdown_table(["", "pair calibration (F_vdW,1, eq 2)", "bulk-corrected", "seed range"], rows), "",
            "Correction factor F_bulk / F_Rumpf–Molerus = **%s**. The pair calibration reproduces the interparticle "
            "force eq (2) infers from the measured strength; the bulk-corrected one reproduces the measured strength "
            "itself in a DEM packing of this particle size (d = %s m) at the packing's own porosity (%s), with these "
            "contacts (Hertz–Mindlin with DMT adhesion, μ = %s, rolling %s)."
            % (number(cal["correction_factor"], 3), number(2 * p["particle.radius_m"], 3),
               number(cal["iterations"][-1].get("porosity_mean"), 4) if cal["iterations"][-1].get("porosity_mean")
               else "see the table above", number(p["bulk.friction_coefficient"], 3),
               (cal.get("base") or {}).get("bulk.rolling_resistance", p["bulk.rolling_resistance"])), ""]
    return out


def _parameter_lines(p):
    """The bulk keys of the parameter file, with unit and source (the sweeps vary some per test)."""
    from analysis.config.bulk_schema import BULK_SCHEMA
    prov = getattr(p, "provenance", {}) or {}
    rows = []
    for key, spec in BULK_SCHEMA.items():
        if key == "bulk.test":
            continue
        pr = prov.get(key, {})
        value = p[key] if isinstance(p[key], (str, bool)) or p[key] is None else number(p[key], 6)
        src = pr.get("source") or "default"
        rows.append([key, value, spec.unit, "**assumed**" if src == "assumed" else src, pr.get("note") or ""])
    return ["### The test's parameters", "", "Base values (a bulk sweep sets or varies some per test: the table "
            "above names them); `python -m analysis schema` gives each key's meaning.", "",
            markdown_table(["key", "value", "unit", "source", "note"], rows), ""]


def section(p, df, grouped, cal, figs, results_dir):
    """The section's Markdown (without its ``##`` heading: the report adds it)."""
    popt = " --params %s" % command_path(p.path) if getattr(p, "path", None) else ""
    out = ["Does a periodic packing of spheres whose contacts pull off at exactly the calibrated force reach the "
           "tensile strength the powder was measured to have? Each test (`python -m analysis bulk%s`; "
           "docs/physics.md#bulk-tensile-test): a random cloud of equal spheres (R = %s m) compacted without "
           "adhesion to %s Pa, then adhesion on (DMT through YADE's Mindlin law: every contact pulls off at F, "
           "checked on every contact) and unloaded to zero stress; then tension at a strain rate set by the "
           "inertial number, the peak of the averaged stress taken as the strength. Compared with eq (2) read as "
           "a strength, σ_t = F (1 − ε) / (ε d²), and Rumpf's form (1 − ε) z F / (π d²) with the measured z, "
           "both at the packing's own ε and d." % (popt, number(p["particle.radius_m"], 3),
                                                    number(p["bulk.consolidation_stress_Pa"], 4)), ""]
    if df is None or not len(df):
        return "\n".join(out + ["No bulk test in this results folder.", ""])
    bad = df[~df["outcome"].isin(bulk_findings.STRENGTH_OUTCOMES) | (df["quasi_static"] != True)]  # noqa: E712
    out += ["%d tests; %d give no quasi-static strength (outcome or inertial number above bulk.max_inertial_number "
            "= %s) and are left out of the means." % (len(df), len(bad), number(p["bulk.max_inertial_number"], 3)), ""]
    if len(grouped):
        out += [markdown_table(["test", "N", "rolling", "μ compaction", "rates [1/s]", "rate ×", "F [N]", "seeds", "ε", "z", "z ε",
                                "σ_DEM [Pa]", "σ_t eq (2) [Pa]", "σ_DEM / σ_t", "range", "σ_DEM / Rumpf(z)"],
                               _group_rows(grouped)), "",
                "Means ± standard deviation over the seeds; σ_t of eq (2) at each packing's porosity; rates: the "
                "compaction's and the unloading's largest strain rates; rate ×: the tension's strain rate over the default "
                "(bulk.strain_rate_factor). Eq (2) and "
                "Rumpf's form agree only where z ε = π (here z ε is %s–%s)."
                % (number(df["coordination_porosity_product"].min(), 3),
                   number(df["coordination_porosity_product"].max(), 3)), ""]
    rc = bulk_findings.rate_check(df)
    if rc:
        out += ["Rate halving (same seeds, bulk.strain_rate_factor 0.5): " + "; ".join(
            "%s, rolling %s, N %d: %s → %s Pa (%s)" % (r["test"], r["rolling"], r["n_spheres"],
                                                     number(r["full_rate_Pa"], 4), number(r["half_rate_Pa"], 4),
                                                     percent(r["relative_change"], 2)) for r in rc) + ".", ""]
    adh = df["adhesion_relative_difference"].dropna()
    if len(adh):
        out += ["Every contact's adhesion force equals the pair force to %s (largest relative difference over all "
                "tests' contacts after the unloading)." % number(adh.max(), 2), ""]
    for name, caption in (("bulk_stress_strain", "Stress against strain of every test, over eq (2)'s strength."),
                          ("bulk_ratio", "σ_DEM / σ_t(eq 2) against the packing's porosity."),
                          ("bulk_calibration", "The bulk calibration's iterations.")):
        path = (figs or {}).get(name)
        if path:
            out += ["![%s](%s)" % (caption, relative_path(path, results_dir).replace(os.sep, "/")), "", caption, ""]
    out += _calibration_lines(cal, p)
    out += _parameter_lines(p)
    out += ["Tables: %s, %s; calibration: %s." % tuple(
        command_path(os.path.join(results_dir, "bulk", f)) for f in ("bulk.csv", "bulk_groups.csv",
                                                                       "bulk_calibration.json")), ""]
    return "\n".join(out)
