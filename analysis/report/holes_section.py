"""The report's section on the paper's set-up, whole: the non-adhesive-hole configuration, how its
runs end, the paper's four observations checked against its read-outs, and the sensitivity to the
unknowns (analysis.findings.holes).  Every number comes from the findings."""
from analysis.findings import holes
from analysis.findings.ablation import force_floor
from analysis.physics import references
from analysis.report.format import markdown_table, number, percent

OUTCOME_WORDS = {holes.JAMMED: "jammed against the upper plate", holes.HANGING: "hanging (lifted off)",
                 holes.PULLED_OFF: "pulled off", "unstable": "stopped by the guard"}
RUNS_WORDS = "runs: `reduced.csv`, sweep %s of params/paper_holes.yaml"


def _verdict(v):
    return "**not judged** (too few settled read-outs)" if v is None else ("**shown**" if v else "**not shown**")


def _span(values, digits=4):
    values = [v for v in values if v is not None]
    if not values:
        return "–"
    lo, hi = min(values), max(values)
    return number(lo, digits) if lo == hi else "%s – %s" % (number(lo, digits), number(hi, digits))


def _states_lines(base):
    jk = base[base["law"] == "jkr"]
    counts_x = jk.groupby("dt_fraction")["x"].nunique()
    jk = jk[jk["dt_fraction"].isin(counts_x[counts_x > 2].index)]   # the grid's steps, not Fig 2b's extra ones
    rows = []
    for dt, g in sorted(jk.groupby("dt_fraction"), key=lambda t: t[0]):
        th = holes.threshold(g)
        counts = g.groupby(["outcome", "settled"]).size()
        cell = lambda o, s: int(counts.get((o, s), 0))
        jam = g[(g["outcome"] == holes.JAMMED) & g["settled"]]["readout_N"]
        hang = g[(g["outcome"] == holes.HANGING) & g["settled"]]["readout_N"]
        rows.append([percent(dt, 3), len(g), "%d / %d" % (cell(holes.JAMMED, True), cell(holes.JAMMED, False)),
                     "%d / %d" % (cell(holes.HANGING, True), cell(holes.HANGING, False)),
                     int(len(g) - sum(cell(o, s) for o in (holes.JAMMED, holes.HANGING) for s in (True, False))),
                     number(th["hanging_max"]), number(th["jammed_min"]),
                     _span(list(hang)), _span(list(jam))])
    return markdown_table(["dt / dt_R", "runs", "jammed: settled / unsettled", "hanging: settled / unsettled",
                           "other outcomes", "largest γ hanging below the jams [J/m²]",
                           "γ from which every settled run is jammed [J/m²]", "settled hanging read-outs [N]",
                           "settled jammed read-outs [N]"], rows)


def _mechanism(base):
    """The jam criterion and its prediction for the assumed geometry."""
    gamma_star, jam = holes.predicted_threshold(base[base["law"] == "jkr"])
    if gamma_star is None:
        return ""
    R = float(base["radius_m"].iloc[0])
    return ("A pair hanging from the seated upper sphere comes to rest at the overlap of zero force of its JKR "
            "curve, δ₀ = 3.634 δ_s ∝ γ^(2/3) (analysis.physics.jkr); the lower sphere then touches the upper plate "
            "when δ₀ reaches the geometry's jam overlap, here %s m = %s R (analysis.simulation.plate_geometry."
            "jam_overlap). Below the predicted γ* = %s J/m² the pair can hang free of the upper plate (read-out: "
            "one sphere's weight); above it the pair pulls the lower sphere against the upper plate and the "
            "read-out is the static tension that the plate's push balances (jammed). The table shows where the "
            "runs actually end." % (number(jam, 4), number(jam / R, 4), number(gamma_star, 4)))


def _observation_lines(obs, weight_N, targets_N):
    a, b, c, d = obs["fig2a"], obs["fig2b"], obs["fig3"], obs["fig4"]
    out = []
    out.append("- **Fig 2a, \"the lower the time step, the lower the force\"**: %s. Of the %d surface energies with a "
               "settled read-out at both %s and %s of dt_R, the force is lower at the smaller step at %d (%s J/m²), "
               "higher at %d (%s J/m²) and the same within %s at %d; the median change is %s, the largest %s (%s)."
               % (_verdict(a["shown"]), a["compared"], percent(a["dt_small"]), percent(a["dt_large"]), a["lower"],
                  ", ".join(number(g) for g in a["gammas_lower"]) or "–", a["higher"],
                  ", ".join(number(g) for g in a["gammas_higher"]) or "–", percent(holes.CHANGE_TOLERANCE), a["equal"],
                  percent(a["median_change"], 3), percent(a["max_change"], 3), RUNS_WORDS % "holes_jkr_surface_energy"))
    forces = ", ".join("%s: %s N (%s)" % (percent(dt), number(f, 4), b["outcomes"].get(dt, "?"))
                       for dt, f in sorted(b["forces"].items()))
    out.append("- **Fig 2b, \"converged at ≤ 2 %% at 170 J/m²\"** (the paper: and different above): %s. The read-out "
               "is within %s of the smallest step's up to %s of dt_R%s. Read-outs (settled only; – unsettled): %s (%s)."
               % (_verdict(b["shown"]), percent(holes.CHANGE_TOLERANCE), percent(b["converged_dt"]),
                  "" if b["next_dt"] is None else ", and changes by %s at %s" % (percent(b["next_change"], 3),
                                                                                  percent(b["next_dt"])),
                  forces or "none", RUNS_WORDS % "holes_jkr_time_step"))
    steep = c.get("steep_gamma")
    out.append("- **Fig 3, \"a steep change near 200 J/m² with the targets inside\"** (at %s of dt_R, 100–300 J/m², "
               "0 N at the floor %s N): %s. Steepest d ln F / d ln γ %s%s; the targets F_vdW,1 = %s N and "
               "F_vdW,2 = %s N %s inside it; %d of the %d surface energies there have no settled read-out (%s)."
               % (percent(c["dt_fraction"]), number(force_floor(targets_N), 3), _verdict(c["shown"]),
                  number(c["steepest_slope"], 3),
                  "" if not steep else ", steep between γ = %s and %s J/m² (F %s – %s N)" % (
                      number(steep[0]), number(steep[1]), number(c["steep_force_N"][0], 3),
                      number(c["steep_force_N"][1], 3)),
                  number(targets_N[0], 4), number(targets_N[1], 4), "lie" if c["targets_inside"] else "do not lie",
                  c["unsettled"], c["points"], RUNS_WORDS % "holes_jkr_surface_energy"))
    if d["shown"] is None:
        lin = obs["linear_runs"]
        gone = holes.left_scene(lin)
        out.append("- **Fig 4, linear cohesion**: not judged: no energy density has two settled read-outs. Of the %d "
                   "runs, %d (k = %s J/m³) end with a sphere out of the scene (the guard's \"left the scene\"; inferred "
                   "from the logs of the γ = 0 Hertz runs, where the plane's reversal from −V to +V throws the upper "
                   "sphere off its rim at about 2V: too little cohesion to hold it), %d are still moving at the end "
                   "of the hold (%s)."
                   % (len(lin), len(gone), _span(list(gone["x"]), 3), int((~lin["settled"]).sum()) - len(gone),
                      RUNS_WORDS % "holes_linear_energy_density"))
    else:
        out.append("- **Fig 4, \"linear cohesion depends on the time step, converged at ≤ 2.5 %%\"**: %s. The read-out "
                   "changes by more than %s over the time steps at %d of %d energy densities; the convergence step "
                   "(every smaller step within %s of the smallest) is %s – %s of dt_R (%s)."
                   % (_verdict(d["shown"]), percent(holes.CHANGE_TOLERANCE), len(d["depends_at"]),
                      sum(1 for c_ in d["per_k"].values() if c_["changes"]), percent(holes.CHANGE_TOLERANCE),
                      percent(d["converged_dt_min"]), percent(d["converged_dt_max"]),
                      RUNS_WORDS % "holes_linear_energy_density"))
    return out


def _sensitivity_lines(rows, base):
    labels = dict((k, l) for l, k in holes.UNKNOWNS)
    table = []
    for r in rows:
        if r["law"] != "jkr":
            continue
        what = "assumed values" if r["key"] is None else "%s = %s" % (labels[r["key"]], number(r["value"], 4))
        table.append([what, percent(r["dt_fraction"], 3), r["runs"], r["unsettled"], r["other"], r["jammed"], r["hanging"],
                      number(r["hanging_max"]), number(r["jammed_min"]), number(r["predicted_threshold_J_m2"], 4),
                      number(r["F200_N"], 3), number(r["F300_N"], 3),
                      "–" if not r["steep_gamma"] else "%s – %s" % (number(r["steep_gamma"][0]),
                                                                    number(r["steep_gamma"][1])),
                      number(r["targets_inside"])])
    assumed = ", ".join("%s %s" % (labels[k], number(v, 4)) for k, v in base.items())
    return ["Each unknown swept alone around the assumed values (%s), JKR at the sensitivity time steps "
            "(sweeps holes_sens_* of params/paper_holes.yaml):" % assumed, "",
            markdown_table(["set-up", "dt / dt_R", "runs", "unsettled", "other outcomes", "jammed", "hanging",
                            "largest γ hanging below the jams", "γ from which all settled are jammed",
                            "predicted γ* [J/m²]", "F at 200 J/m² [N]", "F at 300 J/m² [N]", "steep change γ [J/m²]", "targets inside?"],
                           table), ""]


def section(df, p):
    """Markdown lines of the section, or [] when the table holds no run of the configuration."""
    runs = holes.holes_runs(df)
    if runs.empty:
        return []
    t = references.target_forces(p)
    targets_N = (t["F_vdW1_N"], t["F_vdW2_N"])
    weight_N = references.contact_setup(p)["weight_N"]
    base_runs, _, base = holes.split_variants(runs)
    obs = holes.observations(runs, targets_N)
    obs["linear_runs"] = base_runs[base_runs["law"] == "linear"]
    sens, _ = holes.sensitivity(runs, targets_N)
    states = holes.end_states(base_runs)
    lines = ["## The paper's set-up, whole: non-adhesive holes", "",
             "Both spheres free on flat plates with a central hole, each resting on its hole's rim, every sphere "
             "in contact with both plates, no particle–plate surface energy (the holes only hold their particles: "
             "Hertz with the same normal damping), EDEM's V1 JKR, damping from e, the plane at a constant speed, "
             "data saved at an output interval (docs/physics.md#hole-plates, #other-plate-contacts). The read-out "
             "is the last saved force of the final hold, counted only when the pair is at rest there "
             "(docs/physics.md#settle-check). %d runs, of which %d at the assumed values; how those end: %s "
             "(settled: %s). One sphere's weight m g = %s N."
             % (len(runs), len(base_runs), ", ".join("%s %d" % (OUTCOME_WORDS.get(o, o), n)
                                                     for o, n in sorted(states["by_outcome"].items())),
                ", ".join("%s %d" % (OUTCOME_WORDS.get(o, o), n) for o, n in sorted(states["settled"].items())),
                number(weight_N, 4)), "",
             "### How the runs end, per time step (JKR, assumed values)", "", _mechanism(base_runs), "",
             _states_lines(base_runs), "",
             "### The paper's observations in this configuration", ""]
    merged = holes.with_long_holds(runs)
    replaced = merged[merged["hold_s"] > base["simulation.final_hold_s"]]
    if len(replaced):
        lines += ["Read-outs unsettled at the assumed %s s hold are replaced by the same run with a longer hold where "
                  "that one settled (sweeps holes_long_hold*): %d of them, at %s; they end %s, read-outs %s N (one "
                  "sphere's weight %s N)." % (number(base["simulation.final_hold_s"]), len(replaced),
                                              ", ".join(sorted("%s s" % number(h) for h in set(replaced["hold_s"]))),
                                              ", ".join("%s %d" % (OUTCOME_WORDS.get(o, o), n) for o, n in
                                                        replaced["outcome"].value_counts().items()),
                                              _span(list(replaced["readout_N"])), number(weight_N, 4)), ""]
    lines += _observation_lines(obs, weight_N, targets_N) + [""]
    lines += ["### Sensitivity to the unknowns", ""] + _sensitivity_lines(sens, base)
    lines += ["Regenerate: `python -m analysis study --profile paper_holes --results-dir results/paper_holes`.", ""]
    return lines
