"""The bulk study: ``python -m analysis bulk`` (docs/physics.md#bulk-tensile-test).

Does a packing of particles whose contacts pull off at exactly the calibrated force reach the
tensile strength the powder was measured to have?  An orchestrator like analysis/study.py (above
every layer; only the CLI imports it):

    params (bulk sweeps) ──► <results>/bulk/runs/ (YADE: one periodic packing per run)
                         ──► bulk.csv (one row per test), bulk_groups.csv (seeds pooled)
                         ──► calibration runs: the pair force whose packing reaches sigma_t of eq (1)
                             (<results>/bulk/calibration_runs/, bulk_calibration.json)
                         ──► figures/bulk_*.png ──► bulk.md (the report's section)

The runs go through the same runner as the pull-off runs (analysis.run.runner: one YADE process
per core, resumable, ``--runner dask``), in their own runs folders, which belong to the
parameter set (analysis/run/identity.py) like the study's.
"""
import json
import os
import sys

from analysis.config import sweep
from analysis.findings import bulk as bulk_findings
from analysis.physics import inverse, references
from analysis.records import bulk_record
from analysis.records.io import atomic_write_json, atomic_write_text
from analysis.run import runner
from analysis.records.schema import FAILURE_OUTCOMES
from analysis.run.progress import failure_counts
from analysis.simulation.bulk import compaction_friction

#: The bulk calibration stops once the seeds' mean strength is within this of the target
#: (relative; the seed spread of 500 spheres is larger), or after CALIBRATION_MAX_ITERATIONS.
CALIBRATION_TOLERANCE = 0.05
CALIBRATION_MAX_ITERATIONS = 5


def _plain(obj):
    """``obj`` with numpy scalars (the sweeps' grid values) made plain Python for JSON."""
    return json.loads(json.dumps(obj, default=lambda x: x.item() if hasattr(x, "item") else str(x)))


def paths(results_dir):
    root = os.path.join(results_dir, "bulk")
    return {"root": root, "runs": os.path.join(root, "runs"), "calibration_runs": os.path.join(root, "calibration_runs"),
            "table": os.path.join(root, "bulk.csv"), "groups": os.path.join(root, "bulk_groups.csv"),
            "calibration": os.path.join(root, "bulk_calibration.json"), "figures": os.path.join(root, "figures"),
            "markdown": os.path.join(root, "bulk.md"), "findings": os.path.join(root, "bulk.json")}


def _summaries(runs_dir, run_ids):
    out = []
    for rid in run_ids:
        try:
            s = bulk_record.read_summary(bulk_record.summary_path(runs_dir, rid))
        except Exception:   # noqa: BLE001 - a missing record is a failed run, counted by the runner
            continue
        if bulk_record.is_bulk_summary(s):
            out.append(s)
    return out


def calibration_base(p, runs):
    """The calibration's test (overrides without the seed) and its seeds: the first bulk run's
    configuration, every seed the sweeps give it."""
    if not runs:
        return None, []
    first = dict(runs[0].overrides)
    first.pop("bulk.seed", None)
    seeds = sorted({dict(r.overrides).get("bulk.seed", p["bulk.seed"]) for r in runs
                    if {k: v for k, v in r.overrides.items() if k != "bulk.seed"} == first})
    return first, seeds


def _calibration_specs(base, seeds, force_N):
    specs = []
    for seed in seeds:
        ov = dict(base)
        ov["bulk.seed"] = seed
        ov["bulk.pair_force_N"] = float("%.6g" % force_N)
        specs.append(sweep.RunSpec("bulk_calibration", ov, sweep.bulk_run_id_for(ov)))
    return specs


def calibrate(p, base, seeds, runs_dir, target_Pa, start_force_N, jobs, force, mode, stream, scheduler,
              new_parameter_set=False, tolerance=CALIBRATION_TOLERANCE, max_iterations=CALIBRATION_MAX_ITERATIONS):
    """Root finding on bulk runs: the pair force whose packing's mean strength (over ``seeds``)
    equals ``target_Pa``, secant steps in log-log (analysis.findings.bulk.next_force) until the
    mean is within ``tolerance`` (relative).  Returns the record (a dict)."""
    history, iterations, F, failed = [], [], start_force_N, []
    for it in range(max_iterations):
        specs = _calibration_specs(base, seeds, F)
        stream.write("bulk calibration, iteration %d: pair force %.4g N, %d seed(s)\n" % (it + 1, F, len(specs)))
        results, _ = runner.run(p, specs, runs_dir, jobs=jobs, force=force, mode=mode, stream=stream,
                                scheduler=scheduler, new_parameter_set=new_parameter_set)
        failed += [r for r in results if r.get("outcome") in FAILURE_OUTCOMES]
        got = [s for s in _summaries(runs_dir, [s.run_id for s in specs])
               if s.get("outcome") in bulk_findings.STRENGTH_OUTCOMES and s.get("quasi_static")]
        strengths = [s["peak_stress_Pa"] for s in got if s.get("peak_stress_Pa")]
        if not strengths:
            return {"converged": False, "reason": "no quasi-static strength at %.4g N" % F, "iterations": iterations}
        mean = sum(strengths) / len(strengths)
        history.append((F, mean))
        porosities = [s["porosity"] for s in got if s.get("porosity") is not None]
        iterations.append({"pair_force_N": F, "strengths_Pa": strengths, "mean_strength_Pa": mean,
                           "porosity_mean": sum(porosities) / len(porosities) if porosities else None,
                           "run_ids": [s["run_id"] for s in got]})
        if abs(mean / target_Pa - 1.0) <= tolerance:
            break
        F = bulk_findings.next_force(history, target_Pa)
    slope = bulk_findings.loglog_slope([h[0] for h in history], [h[1] for h in history])
    last = iterations[-1]
    roots = bulk_findings.seed_roots(last["pair_force_N"], last["strengths_Pa"], target_Pa, slope if slope > 0.1 else 1.0)
    best = bulk_findings.next_force(history[-1:], target_Pa)   # the last mean, moved onto the target
    return {"converged": abs(last["mean_strength_Pa"] / target_Pa - 1.0) <= tolerance, "target_strength_Pa": target_Pa,
            "tolerance": tolerance, "pair_force_N": best, "seed_forces_N": roots,
            "seed_force_min_N": min(roots), "seed_force_max_N": max(roots), "loglog_slope": slope,
            "iterations": iterations, "failed_runs": len(failed), "base": base, "seeds": seeds}


def law_values(p, force_N):
    """The pair laws' parameters for a pull-off force: JKR gamma (3 pi gamma R*), DMT gamma
    (4 pi gamma R*), linear-cohesion k (unlimited preload), sphere-sphere."""
    s = references.contact_setup(p)
    E, Rs, R = s["sphere_effective_modulus_Pa"], s["sphere_effective_radius_m"], s["radius_m"]
    return {"jkr.surface_energy_J_m2": inverse.jkr_surface_energy_for_force(force_N, Rs),
            "dmt.surface_energy_J_m2": inverse.dmt_surface_energy_for_force(force_N, Rs),
            "linear.energy_density_J_m3": inverse.linear_energy_density_for_force(force_N, E, Rs, R)}


def base_tensile_groups(p, groups):
    """The tensile configurations prepared and pulled as the parameter file's base values say
    (friction, compaction friction, preparation rates, strain rate factor): the ones a shear
    locus's tensile strength is compared with, not a denser or slower variant (the rolling
    resistance is chosen by analysis.findings.shear: none)."""
    if groups is None or not len(groups):
        return groups
    keep = ((groups["compaction_friction"] == compaction_friction(p)) & (groups["strain_rate_factor"] == p["bulk.strain_rate_factor"])
            & (groups["compaction_strain_rate_1_s"] == p["bulk.compaction_strain_rate_1_s"])
            & (groups["unloading_strain_rate_1_s"] == p["bulk.unloading_strain_rate_1_s"])
            & (groups["friction"] == p["bulk.friction_coefficient"]))
    return groups[keep]


def shear_part(p, summaries, tensile_groups, where, results_dir, out=sys.stdout):
    """The shear tests among ``summaries`` (docs/physics.md#shear-test): shear.csv, the loci
    (shear_locus.json), the figure, and their fragment appended to bulk.md; nothing without them."""
    from analysis.findings import shear as shear_findings
    df = shear_findings.table(summaries)
    if not len(df):
        return
    F1 = references.target_forces(p)["F_vdW1_N"]
    loci = shear_findings.loci(df, p["material.cohesion_Pa"], p["material.internal_friction_angle_deg"], F1,
                               base_tensile_groups(p, tensile_groups))
    atomic_write_text(os.path.join(where["root"], "shear.csv"), df.to_csv(index=False))
    atomic_write_json(os.path.join(where["root"], "shear_locus.json"), {"loci": loci, "sign": shear_findings.SIGNS})
    from analysis.figures import shear as shear_figures
    from analysis.report import shear_section
    figs = shear_figures.draw(loci, where["figures"])
    with open(where["markdown"], "a", encoding="utf-8") as fh:
        fh.write("\n" + shear_section.section(p, df, loci, figs, results_dir))
    out.write(shear_section.headline(loci) + "\n")


def run_bulk(p, results_dir, jobs=None, force=False, runner_mode="inprocess", stream=sys.stderr, out=sys.stdout,
             scheduler="local", new_parameter_set=False, names=None, do_calibrate=True):
    """The whole bulk study; returns the paths written and ``failed_runs``."""
    where = paths(results_dir)
    specs = sweep.expand(p, names, kind="bulk")
    if not specs:
        raise sweep.params_mod.ParamsError(["%s: no bulk sweep (a sweep whose set gives bulk.test: uniaxial or "
                                            "isotropic); see params/default.yaml" % p.path])
    os.makedirs(where["root"], exist_ok=True)
    results, skipped = runner.run(p, specs, where["runs"], jobs=jobs, force=force, mode=runner_mode, stream=stream,
                                  scheduler=scheduler, new_parameter_set=new_parameter_set)
    failed = sum(failure_counts(results).values())
    summaries = _summaries(where["runs"], [s.run_id for s in specs])
    df = bulk_findings.table(summaries)
    atomic_write_text(where["table"], df.to_csv(index=False))
    grouped = bulk_findings.groups(df)
    atomic_write_text(where["groups"], grouped.to_csv(index=False))
    cal = None
    tensile = [s for s in specs if s.overrides.get("bulk.test") != "shear"]
    if do_calibrate and tensile:
        base, seeds = calibration_base(p, tensile)
        target = references.target_forces(p)["tensile_strength_Pa"]
        first = df[df["run_id"].isin([s.run_id for s in specs if {k: v for k, v in s.overrides.items()
                                                                   if k != "bulk.seed"} == base])]
        ratio = first["strength_ratio"].dropna()
        start = references.target_forces(p)["F_vdW1_N"]
        strengths = first["peak_stress_Pa"].dropna()
        if len(strengths) and strengths.mean() > 0:
            start = float(first["pair_force_N"].dropna().iloc[0]) * target / float(strengths.mean())
        cal = calibrate(p, base, seeds, where["calibration_runs"], target, start, jobs, force, runner_mode, stream,
                        scheduler, new_parameter_set)
        cal["pair_force_F_vdW1_N"] = references.target_forces(p)["F_vdW1_N"]
        if cal.get("pair_force_N"):
            cal["correction_factor"] = cal["pair_force_N"] / cal["pair_force_F_vdW1_N"]
            cal["law_values"] = law_values(p, cal["pair_force_N"])
            cal["law_values_seed_min"] = law_values(p, cal["seed_force_min_N"])
            cal["law_values_seed_max"] = law_values(p, cal["seed_force_max_N"])
        cal["pair_law_values"] = law_values(p, cal["pair_force_F_vdW1_N"])
        cal["ratio_at_F_vdW1"] = float(ratio.mean()) if len(ratio) else None
        # the base configuration's tests of the sweep, where the root finding started from
        cal["sweep_point"] = {"pair_force_N": float(first["pair_force_N"].dropna().iloc[0]) if len(strengths) else None,
                              "strengths_Pa": [float(x) for x in strengths]}
        cal = _plain(cal)
        atomic_write_json(where["calibration"], cal)
        failed += cal.get("failed_runs", 0)
    from analysis.figures import bulk as bulk_figures
    figs = bulk_figures.draw(df, where["runs"], where["figures"], cal)
    from analysis.report import bulk_section
    md = bulk_section.section(p, df, grouped, cal, figs, results_dir)
    atomic_write_text(where["markdown"], md)
    atomic_write_json(where["findings"], _plain({"groups": json.loads(grouped.to_json(orient="records")),
                                                 "rate_check": bulk_findings.rate_check(df), "calibration": cal}))
    out.write("Bulk study: %d tests (%d skipped, already done), results in %s\n" % (len(specs), skipped, where["root"]))
    out.write(bulk_section.headline(df, grouped, cal) + "\n")
    shear_part(p, summaries, grouped, where, results_dir, out)
    where["failed_runs"] = failed
    return where
