"""A powder other than the paper's glass beads: the report follows its parameter file.

A hand-made run set of a limestone filler (issue 10's example: d_sv 20 um, C 450 Pa, phi 35 deg,
eps 0.55, A 8e-20 J, z0 4e-10 m, E 5e7 Pa) is reduced and reported with the parameters loaded
from a YAML file: nothing of the glass beads or of the paper's findings may appear, every command
that reads parameters carries ``--params`` with that file, and the convergence recommendation
comes from the groups run at 3 or more time steps only.
"""
import json
import math
import os
import re
import sys
import warnings

import pytest

sys.path.insert(0, os.path.dirname(__file__))

from test_reduce import write_run  # noqa: E402

from analysis import figures  # noqa: E402
from analysis.figures import style  # noqa: E402
from analysis.config import params as params_mod  # noqa: E402
from analysis.findings.paper import is_paper_material  # noqa: E402
from analysis.findings.selection import fig2b_choice  # noqa: E402
from analysis.findings import convergence as conv_mod  # noqa: E402
from analysis.records import reduce  # noqa: E402
from analysis.report import build as report  # noqa: E402
from analysis.report import material  # noqa: E402
from analysis.report.from_results import convergence_findings  # noqa: E402

#: The limestone filler, SI units.
LIMESTONE = {
    "material.name": "Limestone filler", "material.sauter_diameter_m": 20e-6, "material.cohesion_Pa": 450.0,
    "material.internal_friction_angle_deg": 35.0, "material.porosity": 0.55,
    "material.hamaker_constant_J": 8e-20, "material.separation_distance_m": 4e-10,
    "material.curvature_radius_m": 10e-6, "particle.radius_m": 10e-6, "particle.density_kg_m3": 2700.0,
    "particle.youngs_modulus_Pa": 5e7, "plate.youngs_modulus_Pa": 5e7,
}
YAML = """extends: %s
profile: limestone
material:
  name: Limestone filler
  sauter_diameter_m:           {value: 20.0e-6, unit: m,   source: measured}
  cohesion_Pa:                 {value: 450.0,   unit: Pa,  source: measured}
  internal_friction_angle_deg: {value: 35.0,    unit: deg, source: measured}
  porosity:                    {value: 0.55,    unit: "-", source: measured}
  hamaker_constant_J:          {value: 8.0e-20, unit: J,   source: measured}
  separation_distance_m:       {value: 4.0e-10, unit: m,   source: measured}
  curvature_radius_m:          {value: 10.0e-6, unit: m,   source: assumed}
particle:
  radius_m:          {value: 10.0e-6, unit: m,     source: measured}
  density_kg_m3:     {value: 2700.0,  unit: kg/m3, source: measured}
  youngs_modulus_Pa: {value: 5.0e7,   unit: Pa,    source: assumed, note: softened}
  poisson_ratio:     {value: 0.25,    unit: "-",   source: assumed, note: typical of calcite}
plate:
  youngs_modulus_Pa: {value: 5.0e7,   unit: Pa,    source: assumed, note: the particle's}
  poisson_ratio:     {value: 0.25,    unit: "-",   source: assumed, note: the particle's}
"""
#: The JKR group of the recommendation: 4 time steps, force errors of 0, 0.1 %, 0.5 % and 5 %:
#: within 1 % up to 5 % of dt_R, out of band at 20 %.
SWEEP = ((0.01, 1.0), (0.02, 1.001), (0.05, 1.005), (0.2, 1.05))
GAMMA_SWEPT, GAMMA_TWO = 0.1, 0.01
#: Words of the glass beads and of the paper's findings that must not appear.
FORBIDDEN = ("glass", "170 J/m²", "Table 1", "Lupo", "Where and why this differs from the paper",
             "The paper claims")


def _write_runs(runs):
    for dt, factor in SWEEP:
        write_run(runs, "jkr_g%g_dt%g" % (GAMMA_SWEPT, dt), "jkr", parameter=GAMMA_SWEPT, dt_fraction=dt,
                  force_factor=factor, extra_params=LIMESTONE)
    for dt in (0.01, 0.02):     # two steps only: no verdict, whatever they show
        write_run(runs, "jkr_g%g_dt%g" % (GAMMA_TWO, dt), "jkr", parameter=GAMMA_TWO, dt_fraction=dt,
                  extra_params=LIMESTONE)
    for k in (1e5, 1e6):
        write_run(runs, "lin_k%g" % k, "linear", parameter=k, dt_fraction=0.02, extra_params=LIMESTONE)
    # refused by the stability guard before its first step: 0 steps, unstable, a header-only log
    write_run(runs, "refused", "jkr", parameter=GAMMA_SWEPT, dt_fraction=1.0, outcome="unstable", stable=False,
              extra_params=LIMESTONE, summary_changes={"steps": 0})
    with open(os.path.join(runs, "refused.csv")) as fh:
        header = fh.readline()
    with open(os.path.join(runs, "refused.csv"), "w") as fh:
        fh.write(header)


@pytest.fixture(scope="module")
def limestone(tmp_path_factory):
    base = tmp_path_factory.mktemp("limestone")
    yaml_path = str(base / "params.yaml")
    with open(yaml_path, "w") as fh:
        fh.write(YAML % os.path.abspath(params_mod.DEFAULT_PARAMS))
    p = params_mod.load(yaml_path)
    runs, results = str(base / "results" / "runs"), str(base / "results")
    _write_runs(runs)
    df = reduce.reduce_runs(runs)
    reduce.write_reduced(df, os.path.join(results, "reduced.csv"))
    with warnings.catch_warnings(), style.only_formats(["png"]):   # the report embeds the PNGs only
        warnings.simplefilter("ignore", figures.FigureSkipped)
        figs = figures.make_all_figures(df, os.path.join(results, "figures"), runs_dir=runs)
    findings = convergence_findings(df, 1e-2)
    paths = report.write_report(results, df, None, findings, figs, p, runs_dir=runs,
                                reduced_path=os.path.join(results, "reduced.csv"))
    with open(paths["markdown"], encoding="utf-8") as fh:
        md = fh.read()
    return {"params": p, "yaml": yaml_path, "df": df, "md": md, "findings": findings, "results": results}


def test_the_parameter_file_is_not_the_papers(limestone):
    assert limestone["params"]["material.cohesion_Pa"] == 450.0, "the YAML's cohesion, 450 Pa"
    assert not is_paper_material(limestone["params"]), "limestone is not the paper's material"
    assert is_paper_material(params_mod.load()), "params/default.yaml is the paper's material"
    assert is_paper_material(params_mod.load(overrides=["particle.youngs_modulus_Pa=1e9"])), \
        "the beads with another assumed modulus are still the paper's material (Table 2 is missing)"


def test_refused_run_is_not_log_truncated(limestone):
    row = limestone["df"].set_index("run_id").loc["refused"]
    assert row["status"] == reduce.STATUS_OK, \
        "a run refused before its first step (0 steps, unstable, header-only log) is status ok, got %r: %s" % (
            row["status"], row["status_detail"])


def test_report_has_nothing_of_the_glass_beads(limestone):
    md = limestone["md"]
    lines = md.splitlines()
    citation = [i for i, ln in enumerate(lines) if "Lupo" in ln]
    assert citation == [2], "the paper is cited once, in the line under the title; found in lines %s" % citation
    assert lines[2].startswith("Calibration of Limestone filler by the method of"), lines[2][:80]
    rest = "\n".join(lines[:2] + lines[3:])
    for word in FORBIDDEN:
        assert word not in rest, "the report of limestone must not contain %r: %s" % (
            word, [ln[:120] for ln in lines if word in ln][:3])
    assert "100 µm" not in md, "the paper's 100 µm beads must not appear"
    assert material.particle_phrase(limestone["params"]) == "one particle (R = 10 µm)", \
        "another material's particle is named by its radius, 10 µm"
    assert material.particle_phrase(params_mod.load()) == "one 100 µm glass bead", "the paper's own words"


def test_every_regenerate_command_follows_the_parameter_file(limestone):
    md, results = limestone["md"], limestone["results"]
    commands = re.findall(r"Regenerate: `([^`]*)`", md)
    fenced = re.search(r"```sh\n(.*?)```", md, re.S).group(1).splitlines()
    commands += [c.split("#")[0].strip() for c in fenced if c.strip()]
    shown = os.path.relpath(limestone["yaml"]) if not limestone["yaml"].startswith(os.getcwd()) else limestone["yaml"]
    assert len(commands) >= 8, "expected the report's commands, got %s" % commands
    # the commands that read parameters carry the file; the others read the reduced table, whose
    # rows carry each run's parameters, and name this study's folder
    reads_params = ("analysis targets", "analysis calibrate", "analysis report", "analysis study", "stability_map")
    for c in commands:
        if any(k in c for k in reads_params):
            assert "--params " in c and c.split("--params ")[1].split()[0] in (limestone["yaml"], shown), \
                "%r must carry --params %s" % (c, limestone["yaml"])
        elif "schema" not in c:
            assert results in c, "%r must name this study's results folder %s" % (c, results)
    assert any("analysis study --params" in c and "--results-dir %s" % results in c for c in
               re.findall(r"`(python -m analysis study[^`]*)`", md)), "the study command with --results-dir"


def test_convergence_recommendation_from_the_users_sweep(limestone):
    table, summary = limestone["findings"]["table"], limestone["findings"]["summary"]
    jkr_rows = table[table["law"] == "jkr"].set_index("parameter")
    assert jkr_rows.loc[GAMMA_SWEPT, "n_dt"] == 4 and bool(jkr_rows.loc[GAMMA_SWEPT, "judged"]), \
        "the swept group has 4 time steps and is judged"
    assert jkr_rows.loc[GAMMA_SWEPT, "largest_converged_dt_fraction"] == pytest.approx(0.05), \
        "forces within 1 % up to 5 % of dt_R (errors 0.1 %, 0.5 %), 5 % out at 20 %: expected 0.05"
    assert not bool(jkr_rows.loc[GAMMA_TWO, "judged"]) and \
        jkr_rows.loc[GAMMA_TWO, "verdict"].startswith("not enough steps to judge"), \
        "a group of 2 steps is not judged: %r" % jkr_rows.loc[GAMMA_TWO, "verdict"]
    f = summary["jkr"]["protocols"]["pulloff"]
    # the 2-step group (0.01, 0.02) alone would give 2 %: it must not set the recommendation
    assert f["recommended_dt_fraction"] == pytest.approx(0.05), \
        "recommended: 5 %% (the 4-step group), not 2 %% (the 2-step group); got %r" % f["recommended_dt_fraction"]
    assert f["n_judged_groups"] == 1 and f["n_groups_too_few_steps"] == 1, f
    assert material.recommended_step(f, 0.03) == pytest.approx(0.03), "capped by a stability limit of 3 %"
    assert material.recommended_step(f, 0.5) == pytest.approx(0.05), "a stability limit of 50 % does not bind"
    assert math.isnan(material.recommended_step(summary["linear"]["protocols"]["pulloff"], 0.5)), \
        "linear cohesion was run at one step: no recommendation"
    assert "**5 % of the Rayleigh step**" in limestone["md"], "the report states the recommended 5 %"
    df = limestone["df"].assign(linearised_dt_crit_fraction=0.04)
    limit, source = material.stability_limit(limestone["results"], df, "jkr")
    assert limit == pytest.approx(0.04) and "linearised" in source, \
        "no stability map in the folder: the runs' linearised limit, 0.04; got %r (%s)" % (limit, source)


def test_fig2b_shows_the_users_dt_sweep(limestone):
    gamma, why = fig2b_choice(limestone["df"], paper_material=False)
    assert gamma == GAMMA_SWEPT, "fig2b shows the surface energy run at the most time steps, %g; got %r" % (
        GAMMA_SWEPT, gamma)
    assert "most time steps (4)" in why, why
    assert "γ = 0.1 J/m² (the surface energy run at the most time steps (4))" in limestone["md"], \
        "the caption says which surface energy and why"


def test_convergence_summary_is_written_as_json(limestone, tmp_path):
    path = conv_mod.write_convergence_summary(limestone["findings"]["summary"], str(tmp_path / "s.json"))
    with open(path) as fh:
        back = json.load(fh)
    assert back["jkr"]["protocols"]["pulloff"]["recommended_dt_fraction"] == pytest.approx(0.05), back["jkr"]
