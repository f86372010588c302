"""Sweep tables are generated from the YAML: grids, merging of shared runs, validation."""
import textwrap

import pytest

from analysis.config import params
from analysis.config import sweep
from analysis.records import sweep_table


def load_with_sweeps(tmp_path, body):
    path = tmp_path / "s.yaml"
    path.write_text("extends: %s\nsweeps:\n%s" % (params.DEFAULT_PARAMS, textwrap.indent(textwrap.dedent(body), "  ")))
    # the file replaces the default sweeps of the same name only; drop the others for the test
    p = params.load(str(path))
    p.sweeps = {k: v for k, v in p.sweeps.items() if k.startswith("t_")}
    return p


def test_grid_forms_and_cartesian_product(tmp_path):
    p = load_with_sweeps(tmp_path, """
        t_a:
          set: {simulation.law: jkr}
          grid:
            simulation.protocol: [pulloff, kinematic]
            jkr.surface_energy_J_m2: {linspace: [1, 3, 3], logspace: [0.01, 1, 3], values: [2, 5]}
        """)
    runs = sweep.expand(p)
    gammas = sorted({r.overrides["jkr.surface_energy_J_m2"] for r in runs})
    assert gammas == [0.01, 0.1, 1.0, 2.0, 3.0, 5.0], gammas
    assert len(runs) == 2 * 6
    assert len({r.run_id for r in runs}) == len(runs), "run ids must be unique"


def test_shared_runs_merge_and_ids_are_deterministic(tmp_path):
    p = load_with_sweeps(tmp_path, """
        t_a:
          set: {simulation.law: jkr}
          grid: {simulation.dt_fraction: [0.02, 0.2]}
        t_b:
          set: {simulation.law: jkr, simulation.dt_fraction: 0.2}
          grid: {jkr.surface_energy_J_m2: [0.05, 0.1]}
        """)
    runs = sweep.expand(p)
    # t_a at 0.2 and t_b at gamma 0.05 (the default) are the same run
    assert len(runs) == 3, [r.run_id for r in runs]
    shared = [r for r in runs if len(r.sweeps) == 2]
    assert len(shared) == 1 and shared[0].sweeps == ["t_a", "t_b"]
    assert sweep.expand(p)[0].run_id == runs[0].run_id
    assert runs[0].run_id == "jkr-pulloff-surface_energy0.05-dt_fraction0.02-breakoffedem"


@pytest.mark.parametrize("body, fragment", [
    ("t_a:\n  grid: {simulation.dt_fractoin: [0.1]}\n", "sweeps.t_a: simulation.dt_fractoin: unknown key"),
    ("t_a:\n  grid: {simulation.dt_fraction: [-1]}\n", "simulation.dt_fraction = -1.0: must be > 0"),
    ("t_a:\n  grid: {simulation.dt_fraction: {linspace: [1, 2]}}\n", "expected [start, stop, n]"),
    ("t_a:\n  grid: {simulation.dt_fraction: {logspace: [0, 2, 3]}}\n", "start, stop > 0 for logspace"),
    ("t_a:\n  grid: {simulation.dt_fraction: 0.1}\n", "give a list"),
    ("t_a:\n  grdi: {}\n", "sweeps.t_a: unknown field(s) grdi"),
])
def test_bad_sweeps_are_rejected(tmp_path, body, fragment):
    p = load_with_sweeps(tmp_path, body)
    with pytest.raises(params.ParamsError) as info:
        sweep.expand(p)
    assert fragment in str(info.value), "expected %r in %r" % (fragment, str(info.value))


def test_unknown_sweep_name():
    with pytest.raises(params.ParamsError, match="no sweep named nope"):
        sweep.expand(params.load(), names=["nope"])


def test_shipped_profiles_expand_and_cover_the_papers_grids():
    runs = sweep.expand(params.load())
    dts = {r.overrides["simulation.dt_fraction"] for r in runs}
    for dt in (0.01, 0.02, 0.025, 0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0):
        assert dt in dts, "dt fraction %g missing from the default sweeps" % dt
    jkr_gammas = {r.overrides["jkr.surface_energy_J_m2"] for r in runs if r.overrides["simulation.law"] == "jkr"}
    assert min(jkr_gammas) == pytest.approx(1e-4) and max(jkr_gammas) == 500
    protocols = {r.overrides["simulation.protocol"] for r in runs}
    assert {"pulloff", "seed"} <= protocols
    quick = sweep.expand(params.load(profile="quick"))
    assert 0 < len(quick) < len(runs) / 4


def test_tables_are_written(tmp_path):
    runs = sweep.expand(params.load(profile="quick"))
    sweep_table.write_batch_table(runs, str(tmp_path / "t.table"), params.DEFAULT_PARAMS, str(tmp_path / "runs"))
    lines = (tmp_path / "t.table").read_text().splitlines()
    assert lines[0] == "description params out set"
    assert len(lines) == len(runs) + 1
    first = lines[1].split()
    assert first[0] == runs[0].run_id and "simulation.law=" in first[3]
    sweep_table.write_run_list(runs, str(tmp_path / "r.json"), params.DEFAULT_PARAMS)
    import json
    data = json.loads((tmp_path / "r.json").read_text())
    assert [r["run_id"] for r in data["runs"]] == [r.run_id for r in runs]
