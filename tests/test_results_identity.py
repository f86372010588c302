"""A results folder belongs to one parameter set (analysis/run/identity.py, runner.plan).

- two parameter sets sharing a folder cannot overwrite each other: the second call is refused
  with one line naming both sets and what to do, and the first set's summaries are
  byte-identical afterwards (also in a folder written before parameter_set.json existed);
- the same set resumes as before (its finished runs are skipped);
- ``--force-new-parameter-set`` replaces the folder's set;
- the identity leaves out the swept keys and the bookkeeping, and the default study's run ids
  do not depend on it.
The fast tests write the first set's summaries themselves (no YADE); the last one runs YADE.
"""
import io
import json
import os

import pytest

from analysis import cli
from analysis.config import params, sweep
from analysis.records import summaries
from analysis.run import identity, runner

LIMESTONE = [("material.cohesion_Pa", 450.0), ("material.sauter_diameter_m", 20e-6),
             ("material.internal_friction_angle_deg", 35.0), ("material.porosity", 0.55)]


def _glass():
    p = params.load(None, profile="quick")
    p.sweeps = {k: v for k, v in p.sweeps.items() if k == "hertz_baseline"}
    return p


def _limestone():
    p = params.load(None, profile="quick", overrides=LIMESTONE)
    p.sweeps = {k: v for k, v in p.sweeps.items() if k == "hertz_baseline"}
    return p


def _fake_finished_runs(p, runs_dir):
    """The summaries a finished run of ``p`` leaves (outcome a result, its resolved params), and
    the folder's parameter_set.json, as runner.run writes it; returns {path: bytes}."""
    runs = sweep.expand(p)
    for r in runs:
        resolved = p.with_overrides(list(r.overrides.items()))
        summaries.write_summary(runs_dir, r.run_id,
                                {"run_id": r.run_id, "law": resolved["simulation.law"], "outcome": "pulled-off",
                                 "peak_tensile_force_N": 1.0, "params": dict(resolved)})
    return runs, _snapshot(runs_dir)


def _snapshot(folder):
    out = {}
    for base, _, names in os.walk(folder):
        for name in names:
            if name != runner.LOCK_NAME:   # the lock file holds its last holder's pid
                path = os.path.join(base, name)
                out[os.path.relpath(path, folder)] = open(path, "rb").read()
    return out


def test_second_parameter_set_is_refused_and_the_first_is_untouched(tmp_path):
    d = str(tmp_path / "runs")
    glass, lime = _glass(), _limestone()
    identity.claim(d, glass)
    runs, before = _fake_finished_runs(glass, d)
    with pytest.raises(identity.ParameterSetClash) as exc:
        runner.run(lime, sweep.expand(lime), d, jobs=1, stream=io.StringIO())
    text = str(exc.value)
    assert len(text.splitlines()) == 1, text
    for word in (identity.digest(identity.identity(glass)), identity.digest(identity.identity(lime)),
                 "--results-dir", "--force-new-parameter-set", "material.cohesion_Pa"):
        assert word in text, "the refusal must name %r: %s" % (word, text)
    assert _snapshot(d) == before, "the first parameter set's files must be byte-identical after the refusal"
    # the same set resumes: every finished run is skipped, nothing is started
    made, skipped = runner.run(glass, runs, d, jobs=1, stream=io.StringIO())
    assert (made, skipped) == ([], len(runs)), "the same parameter set must resume (all runs done)"
    assert _snapshot(d) == before


def test_a_folder_without_parameter_set_json_is_protected_by_its_summaries(tmp_path):
    d = str(tmp_path / "runs")
    glass, lime = _glass(), _limestone()
    runs, before = _fake_finished_runs(glass, d)   # a folder from before parameter_set.json
    with pytest.raises(runner.RunnerError, match="made from other parameters"):
        runner.run(lime, sweep.expand(lime), d, jobs=1, stream=io.StringIO())
    assert _snapshot(d) == before, "no summary overwritten and no parameter_set.json claimed for the intruder"
    made, skipped = runner.run(glass, runs, d, jobs=1, stream=io.StringIO())
    assert (made, skipped) == ([], len(runs))
    stored = json.load(open(os.path.join(d, identity.FILE_NAME)))
    assert stored["hash"] == identity.digest(identity.identity(glass)), "the resumed set claims the folder"


def test_study_and_run_cli_refuse_with_one_line(tmp_path, capsys):
    results = tmp_path / "results"
    identity.claim(str(results), params.load(None))
    before = _snapshot(str(results))
    other = tmp_path / "mine.yaml"
    other.write_text("extends: %s\nmaterial:\n  cohesion_Pa: {value: 450.0, unit: Pa, source: measured}\n"
                     % params.DEFAULT_PARAMS)
    for argv in (["study", "--params", str(other), "--results-dir", str(results)],
                 ["run", "--params", str(other), "--runs-dir", str(results)]):
        status = cli.main(argv)
        err = capsys.readouterr().err.strip().splitlines()
        assert status == 2 and len(err) == 1 and err[0].startswith("Error: results folder"), (argv, err)
        assert "mine.yaml" in err[0] and "params/default.yaml" in err[0], err
    assert _snapshot(str(results)) == before


def test_force_new_parameter_set_replaces_the_record(tmp_path):
    d = str(tmp_path)
    glass, lime = _glass(), _limestone()
    identity.claim(d, glass)
    with pytest.raises(identity.ParameterSetClash):
        identity.claim(d, lime)
    assert identity.claim(d, lime, replace=True)["hash"] == identity.digest(identity.identity(lime))
    assert json.load(open(os.path.join(d, identity.FILE_NAME)))["hash"] == identity.digest(identity.identity(lime))


def test_identity_leaves_out_swept_keys_and_bookkeeping():
    p = params.load(None)
    ident = identity.identity(p)
    for key in ("jkr.surface_energy_J_m2", "simulation.dt_fraction", "simulation.law", "simulation.max_wall_time_s"):
        assert key not in ident, key
    assert ident["material.cohesion_Pa"] == 75.0 and ident["particle.radius_m"] == 50e-6
    # bookkeeping and a swept key change nothing; a physical value does
    same = p.with_overrides([("simulation.max_wall_time_s", 100.0), ("simulation.dt_fraction", 0.4)])
    assert identity.digest(identity.identity(same)) == identity.digest(ident)
    assert identity.digest(identity.identity(p.with_overrides([("particle.youngs_modulus_Pa", 1e9)]))) != \
        identity.digest(ident)
    # the quick profile (other sweeps, same material) may share the default's folder
    assert identity.differences(ident, identity.identity(params.load(None, profile="quick"))) == []


def test_default_run_ids_are_unchanged():
    """Resume depends on them: the default study's count and a few ids, as they were before."""
    ids = [r.run_id for r in sweep.expand(params.load(None))]
    assert len(ids) == len(set(ids)) == 328, "the default study has 328 runs, got %d" % len(ids)
    for rid in ("dmt-pulloff-surface_energy0.001-dt_fraction0.02", "hertz-kinematic-dt_fraction0.2"):
        assert rid in ids, "expected the run id %r; got e.g. %s" % (rid, sorted(ids)[:3])


def test_real_runs_of_two_sets_do_not_mix(tmp_path, yade_exe):
    d = str(tmp_path / "runs")
    glass, lime = _glass(), _limestone()
    runs = sweep.expand(glass)
    made, skipped = runner.run(glass, runs, d, jobs=1, stream=io.StringIO())
    assert len(made) == len(runs) and skipped == 0
    before = _snapshot(d)
    with pytest.raises(identity.ParameterSetClash):
        runner.run(lime, sweep.expand(lime), d, jobs=1, stream=io.StringIO())
    assert _snapshot(d) == before, "the glass runs must be byte-identical after the limestone call"
    made, skipped = runner.run(glass, runs, d, jobs=1, stream=io.StringIO())
    assert (made, skipped) == ([], len(runs)), "the same set resumes"
