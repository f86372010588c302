"""The report's ablation section: the measured verdict per factor of the paper's set-up
(analysis.findings.ablation), the tables and the sentences they support."""
from analysis.findings import ablation
from analysis.physics import references
from analysis.report.format import markdown_table, number, percent

#: A force that changes by more than this between the smallest and the largest time step
#: "depends on the time step" (the paper's Figs 2a and 4 change by factors).
DT_DEPENDENT = 0.1


def _missing(v):
    return v is None or (isinstance(v, float) and v != v)


def _true(v):
    """A table cell that holds a yes (a pandas column of booleans holds numpy booleans: not ``is True``)."""
    return not _missing(v) and bool(v)


def _yes_no(v):
    return "–" if _missing(v) else ("yes" if v else "no")


def _pair(v, digits=3):
    return "–" if v is None or _missing(v) else "%s – %s" % (number(v[0], digits), number(v[1], digits))


def _cells(r, name):
    change = r["dt_change_max_" + name]
    lower = r["lower_at_small_dt_" + name]
    steep = ("%s (%s)" % (number(r["steepest_slope_" + name], 3), _yes_no(r["steep_near_200_" + name])))
    if _true(r["steep_near_200_" + name]):
        steep += ", γ %s: F %s N" % (_pair(r["steep_gamma_" + name], 4), _pair(r["steep_force_N_" + name]))
    rng = ("–" if _missing(r["force_min_N_" + name])
           else "%s – %s" % (number(r["force_min_N_" + name], 3), number(r["force_max_N_" + name], 3)))
    return ["%s%s" % (percent(change, 3), "" if _missing(change) or not change
                      else " (lower at small dt: %d)" % lower),
            steep, _yes_no(r["targets_in_steep_change_" + name]), rng]


#: The paper's observations the table is read for: (what it says, test on a row and a read-out).
OBSERVATIONS = (
    ("the force changes by more than %s between the smallest and the largest time step" % percent(DT_DEPENDENT),
     lambda r, n: not _missing(r["dt_change_max_" + n]) and r["dt_change_max_" + n] > DT_DEPENDENT),
    ("a steep change near 200 J/m² (|d ln F / d ln γ| > %g between neighbouring surface energies of 100–300 J/m²)"
     % ablation.STEEP_SLOPE, lambda r, n: _true(r["steep_near_200_" + n])),
    ("the target forces F_vdW,1 and F_vdW,2 lie inside that steep change",
     lambda r, n: _true(r["targets_in_steep_change_" + n])),
)


def _observed(r, name):
    """The paper's three observations at once, for one read-out of one configuration."""
    return all(bool(test(r, name)) for _, test in OBSERVATIONS)


def _findings(table):
    hits = [r["configuration"] for _, r in table.iterrows() if _observed(r, "readout") or _observed(r, "largest")]
    out = []
    if hits:
        out.append("Configurations that show all three of the paper's observations at once: %s (table above)."
                   % ", ".join(hits))
    else:
        out.append("**No configuration shows the paper's three observations at once** (%s), with either "
                   "read-out: the paper's Figs 2–3 are not reproduced by any of these set-ups (measured: every "
                   "row of the table above)." % "; ".join(what for what, _ in OBSERVATIONS))
    for name, _, what in ablation.READOUTS:
        for observation, test in OBSERVATIONS:
            shown = [r["configuration"] for _, r in table.iterrows() if test(r, name)]
            out.append("With %s, %s in: %s (table above)." % (what, observation, ", ".join(shown) if shown else "none"))
    return out


def _travel_lines(df):
    t = ablation.readout_by_travel(df)
    if t.empty:
        return []
    rows = [[number(r["surface_energy_J_m2"]), percent(r["dt_fraction"], 3), number(r["plate_travel_m"], 3),
             number(r["readout_force_N"], 4), number(r["readout_over_reference"], 4), r["outcome"]]
            for _, r in t.iterrows()]
    return ["### The read-out against the height the plane stops at", "",
            "The paper's read-out (at the final height) of the EDEM-faithful set-up, for plane travels above the "
            "touching position from inside the V1 cut-off gap to beyond it:", "",
            markdown_table(["γ [J/m²]", "dt", "plate travel [m]", "read-out [N]", "read-out / 3πγR*", "outcome"],
                           rows), ""]


def _linear_lines(df):
    t = ablation.linear_under_paper_conditions(df)
    if t.empty:
        return []
    rows = [[number(r["energy_density_J_m3"], 3), number(r["reference_N"], 3),
             "%s / %s" % (number(r["force_small_dt_N"], 3), number(r["force_large_dt_N"], 3)),
             percent(r["change"], 3), "%s – %s" % (number(r["force_range_N"][0], 3), number(r["force_range_N"][1], 3)),
             number(r["largest_saved_N"], 3)] for _, r in t.iterrows()]
    blind = int((t["largest_saved_N"] == 0).sum())
    return ["### Linear cohesion under the paper's conditions", "",
            "The EDEM-faithful set-up with the linear cohesion law (the same k particle-particle and "
            "particle-plane): the largest tensile total force of every step at the smallest and the largest time "
            "step, its change, its range over every time step swept, and the largest force any saved sample "
            "holds. %d of %d energy densities have no tensile force in any saved sample: their pull-off lasts "
            "less than one output interval, so EDEM-like output does not see it (table below)." % (blind, len(t)), "",
            markdown_table(["k [J/m³]", "F_min (analytic) [N]", "F at dt %s / %s [N]" % (
                percent(t["dt_small"].min()), percent(t["dt_large"].max())), "change", "range over dt [N]",
                "largest saved sample [N]"], rows), ""]


def section(df, p, command=None):
    """Markdown lines of the ablation section, or [] when the table holds no EDEM-faithful run; ``p``
    the parameters the target forces come from (analysis.physics.references.target_forces)."""
    t = references.target_forces(p)
    targets_N = (t["F_vdW1_N"], t["F_vdW2_N"])
    table = ablation.ablation_table(df, targets_N)
    if table.empty or ablation.FULL not in set(table["configuration"]):
        return []
    header = ["configuration", "runs", "outcomes"]
    for _, _, what in ablation.READOUTS:
        header += ["%s: F change dt %s → %s" % (what, percent(ablation.PAPER_DT_FRACTIONS[0]),
                                                 percent(ablation.PAPER_DT_FRACTIONS[1])),
                   "steepest slope (steep?; its γ [J/m²] and F)", "F_vdW,1 and F_vdW,2 inside the steep change?",
                   "F at 100–500 J/m² [N]"]
    rows = [[r["configuration"], r["runs"], r["outcomes"]] + _cells(r, "readout") + _cells(r, "largest")
            for _, r in table.iterrows()]
    lines = ["## What makes the paper's force depend on the time step: the ablation", "",
             "From the EDEM-faithful set-up (%s) one factor is switched off at a time; from the clean pull-off "
             "one is switched on at a time (docs/physics.md#ablation). Two forces are measured per run: the "
             "configuration's own read-out (the paper's, at the final height, for the constant plate speed; else "
             "the largest saved sample) and the largest saved sample (EDEM's \"maximum normal contact force\" as "
             "a running maximum). For each: the largest change over the surface energies between the smallest "
             "and the largest time step (relative to the larger force; in brackets, for how many surface "
             "energies the force is lower at the smaller step, as the paper reports), the steepest "
             "d ln F / d ln γ between neighbouring surface energies of 100–300 J/m² at %s of the Rayleigh step "
             "(the JKR pull-off has 1; a magnitude above %g counts as steep; a force of 0 is taken at the floor "
             "%s N = %g × the smaller target force on the log scale, so a jump from 0 to F is the steepest change "
             "there is), the surface energies and forces of the steep change (the neighbouring steps steeper than "
             "%g, in one direction, around the steepest), whether both target forces, F_vdW,1 = %s N and "
             "F_vdW,2 = %s N, lie inside it (the paper: the targets lie in the steep change), and the range of the "
             "forces at 100–500 J/m² at that step. Unstable runs report no force; a read-out that fails the settle "
             "check (the pair still moving at the end of the final hold, docs/physics.md#settle-check) is no "
             "constant force: it is left out of the read-out's measures and counted in the outcomes as "
             "\"read-out unsettled\"."
             % (", ".join(f[0] for f in ablation.FACTORS), percent(ablation.PAPER_MAIN_DT_FRACTION),
                ablation.STEEP_SLOPE, number(ablation.force_floor(targets_N), 3), ablation.FORCE_FLOOR_FRACTION,
                ablation.STEEP_SLOPE, number(targets_N[0], 4), number(targets_N[1], 4)), "",
             markdown_table(header, rows), ""]
    lines += [s + "\n" for s in _findings(table)]
    lines += _travel_lines(df)
    lines += _linear_lines(df)
    if command:
        lines += ["Regenerate: `%s`." % command, ""]
    return lines
