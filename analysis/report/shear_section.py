"""The report's fragment on the shear test (appended to ``<results>/bulk/bulk.md``): the DEM
packing's yield locus for each pair force against the measured C and phi, and the tensile
strength each locus implies (docs/physics.md#shear-test).

Every number comes from the shear table and the loci (analysis.findings.shear); none is typed in.
"""
import os

from analysis.report.format import command_path, markdown_table, number, percent, relative_path


def _pm(spread, digits=3):
    if not spread or spread.get("mean") is None:
        return "–"
    if spread.get("sd") is None:
        return number(spread["mean"], digits)
    return "%s ± %s" % (number(spread["mean"], digits), number(spread["sd"], 2))


def headline(loci):
    """One line for the terminal per locus: C and phi against the measured ones."""
    if not loci:
        return "Shear test: no locus (a locus needs quasi-static yield points at 3 or more normal stresses)."
    parts = []
    for loc in loci:
        fit = loc.get("pooled")
        if not fit:
            parts.append("%s: too few normal stresses" % loc["force_label"])
            continue
        parts.append("%s (N %d): C = %s Pa, phi = %s deg" % (loc["force_label"], loc["n_spheres"],
                                                             number(fit["cohesion_Pa"], 3),
                                                             number(fit["friction_angle_deg"], 3)))
    return "Shear test yield loci (measured C = %s Pa, phi = %s deg): %s" % (
        number(loci[0]["measured_cohesion_Pa"], 3), number(loci[0]["measured_friction_angle_deg"], 3),
        "; ".join(parts))


def section(p, df, loci, figs, results_dir):
    """The Markdown fragment (a ``###`` subsection of the bulk section)."""
    popt = " --params %s" % command_path(p.path) if getattr(p, "path", None) else ""
    out = ["### The shear test: yield locus against the measured C and φ", "",
           "The test the powder was measured with (a ring shear tester), made on the DEM packing "
           "(`python -m analysis bulk%s`; docs/physics.md#shear-test): the packing of the tensile test (compaction, "
           "adhesion on), a simple-shear pre-shear at the pre-shear stress to the steady state, the shear reversed "
           "until τ = 0, the normal stress lowered, then shear to the peak of τ: one yield point per run. Normal "
           "stress positive in compression (σ_n = −σ_zz of YADE's getStress), τ = (σ_xz + σ_zx)/2. The locus "
           "τ = C + σ tan φ is fitted by least squares to the points of each pair force (pooled, and per seed "
           "where a seed has 3 normal stresses or more); eq (1) gives the tensile strength C / tan φ it implies."
           % popt, ""]
    if df is None or not len(df):
        return "\n".join(out + ["No shear test in this results folder.", ""])
    bad = len(df) - sum(len(loc["points"]) for loc in loci)
    out += ["%d yield points; %d give no quasi-static yield point and are left out." % (len(df), bad), ""]
    rows = []
    for loc in loci:
        fit = loc.get("pooled") or {}
        rows.append([loc["force_label"], number(loc["pair_force_N"], 4), int(loc["n_spheres"]),
                     ",".join(map(str, loc["seeds"])), len(loc["points"]), number(loc["preshear_stress_Pa"], 4),
                     number(fit.get("cohesion_Pa"), 3), _pm(loc["cohesion_seed"]),
                     number(fit.get("friction_angle_deg"), 3), _pm(loc["friction_angle_seed"]),
                     number(loc.get("cohesion_ratio"), 3), number(loc.get("friction_angle_difference_deg"), 3),
                     number(loc.get("implied_tensile_strength_Pa"), 3),
                     number(loc.get("tensile_test_strength_Pa"), 3)])
    if rows:
        m = loci[0]
        out += [markdown_table(["pair force", "F [N]", "N", "seeds", "points", "σ_pre [Pa]", "C [Pa]",
                                "C per seed [Pa]", "φ [°]", "φ per seed [°]", "C / C_meas", "φ − φ_meas [°]",
                                "C / tan φ [Pa]", "σ_t tensile test [Pa]"], rows), "",
                "Measured (%s): C = %s Pa, φ = %s°, so σ_t = C / tan φ = %s Pa (eq 1). Per seed: mean ± standard "
                "deviation of the seeds' own fits. σ_t tensile test: the uniaxial bulk test's mean strength at the "
                "same pair force and N (– where the tensile sweeps do not hold that force; at the bulk-corrected force "
                "it is the measured σ_t by construction, within the calibration's tolerance)."
                % (p.path and os.path.basename(p.path) or "the parameter file", number(m["measured_cohesion_Pa"], 4),
                   number(m["measured_friction_angle_deg"], 4), number(m["measured_tensile_strength_Pa"], 4)), ""]
        steady = sum(loc["steady_preshears"] for loc in loci)
        out += ["Checks: %d of %d pre-shears steady (τ/σ of the last quarter within bulk.steady_tolerance = %s of "
                "the quarter before); over the shear to failure the normal stress stayed within %s of its target "
                "on average (largest single row %s)."
                % (steady, len(df), percent(p["bulk.steady_tolerance"], 2),
                   percent(max(loc["mean_normal_stress_deviation"] for loc in loci), 2),
                   percent(max(loc["largest_normal_stress_deviation"] for loc in loci), 2)), ""]
    path = (figs or {}).get("shear_yield_locus")
    if path:
        caption = "Yield points, pre-shear points (squares) and fitted loci of the DEM packings; dashed: measured."
        out += ["![%s](%s)" % (caption, relative_path(path, results_dir).replace(os.sep, "/")), "", caption, ""]
    out += ["Tables: %s, %s." % tuple(command_path(os.path.join(results_dir, "bulk", f))
                                      for f in ("shear.csv", "shear_locus.json")), ""]
    return "\n".join(out)
