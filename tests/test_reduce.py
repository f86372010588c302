"""analysis.reduce: one tidy row per run, with every incomplete or inconsistent run flagged.

The fixture generator below (also used by test_convergence and test_figures_report) writes run
records the way the YADE runs do, by the data contract: a JSON summary and its CSV log beside
it.  The forces come from the analytic physics (analysis.references / jkr / linear_cohesion),
the logs sample the analytic force-overlap curve of the law along a pull-off.
"""
import argparse
import io
import json
import math
import os

import numpy as np
import pytest

from analysis.physics import dmt
from analysis.config import params
from analysis.records import reduce
from analysis.records import schema
from analysis.records import summaries
from analysis.physics import references
from analysis.physics import targets
from analysis.cli import results_commands  # noqa: E402

BASE_PARAMS = dict(params.load())
#: Log columns written as integers (the rest as %.10g numbers).
LOG_INTEGER_COLUMNS = ("step", "phase", "contact", "top_contact", "bottom_contact")


# --------------------------------------------------------------------------------------------
# Fixture generator
# --------------------------------------------------------------------------------------------
def run_params(law, protocol="pulloff", parameter=None, dt_fraction=0.02, breakoff="edem", **extra):
    """Resolved parameters (a plain dict of dotted keys) of one run."""
    p = dict(BASE_PARAMS)
    p.update({"simulation.law": law, "simulation.protocol": protocol,
              "simulation.dt_fraction": dt_fraction, "jkr.breakoff": breakoff})
    name = references.law_parameter_name(law)
    if parameter is not None and name is not None:
        p["%s.%s" % (law, name)] = parameter
    p.update(extra)
    return p


def _trajectory(p, law, protocol, n_rows, force_factor):
    """Overlap and force samples of a pull-off (rows of the log) and the peak tensile force."""
    ref = references.LawReference(p, law)
    s = references.contact_setup(p)
    n_curve = n_rows - 5
    if law == "jkr":
        c = ref.sphere_curve
        d = np.linspace(3.0 * abs(c.overlap_at_force_minimum), c.breakoff_overlap(p["jkr.breakoff"]) * 0.999, n_curve)
        F = c.force_of_overlap_array(d)
        gap = np.linspace(1.01, 2.0, 5) * c.turning_point_overlap
    elif law == "linear":
        c = ref.sphere_curve
        d = np.linspace(3.0 * c.overlap_at_force_minimum, 0.0, n_curve)
        F = c.force_array(d)
        gap = -np.linspace(0.1, 1.0, 5) * c.overlap_at_force_minimum
    else:
        Es, Rs = s["sphere_effective_modulus_Pa"], s["sphere_effective_radius_m"]
        d0 = ref.characteristic_overlap_m or 1e-9
        d = np.linspace(2.0 * d0, 1e-15, n_curve)
        F = np.array([dmt.dmt_force(x, p["dmt.surface_energy_J_m2"], Es, Rs) if law == "dmt"
                      else references.contact.hertz_force(x, Es, Rs) for x in d])
        gap = -np.linspace(0.1, 1.0, 5) * d0
    if protocol == "seed":
        # The lower sphere hangs from the upper one: the tensile force is about its weight.
        tensile = F < 0
        F = np.where(tensile, -s["weight_N"] * np.linspace(0.5, 1.0, len(F)), F)
    F = F * np.where(F < 0, force_factor, 1.0)
    d = np.concatenate([d, gap])
    F = np.concatenate([F, np.zeros(5)])
    peak = float(max(0.0, -F.min()))
    return d, F, peak, ref, s


def _log_text(law, protocol, d, F, ref, R, step, dt):
    """The CSV log of a pull-off sampled at overlaps ``d`` with forces ``F``: every column of
    analysis.records.schema.LOG_COLUMNS, in the driver's order, consistent with one another.

    The plate retracts at a constant speed with the upper sphere touching it; the lower sphere
    sits 2R - overlap below (in the seed protocol it hangs from the upper one and moves with it,
    no acceleration, so its contact force is its weight).  The contacts are quasi-static: each
    plate contact carries the sphere-sphere force.  Velocities are the positions' time
    derivatives; the JKR contact radius is the curve's, NaN for the other laws."""
    time = step * dt
    upper = 3 * R + np.linspace(0.0, 4.0 * abs(d).max(), len(d))
    lower = upper - 2 * R + (d if protocol != "seed" else np.full(len(d), d.mean()))
    touching = F != 0
    if law == "jkr":
        radius = np.array([ref.sphere_curve.radius_of_overlap(float(x)) if on else 0.0 for x, on in zip(d, touching)])
    else:
        radius = np.full(len(d), np.nan)
    columns = {
        "time_s": time, "step": step, "phase": np.full(len(d), schema.RETRACT),
        "plate_z_m": upper + R, "plate_velocity_m_s": np.gradient(upper + R, time),
        "upper_z_m": upper, "lower_z_m": lower,
        "upper_velocity_m_s": np.gradient(upper, time), "lower_velocity_m_s": np.gradient(lower, time),
        "overlap_m": d, "top_overlap_m": np.zeros(len(d)), "bottom_overlap_m": np.zeros(len(d)),
        "normal_force_N": F, "elastic_force_N": F, "curve_force_N": F, "top_plate_force_N": F, "bottom_plate_force_N": F,
        "contact": touching.astype(int), "contact_radius_m": radius,
        "top_contact": np.ones(len(d), int), "bottom_contact": np.ones(len(d), int),
    }
    assert tuple(columns) == schema.LOG_COLUMNS, "the fixture must write exactly the driver's log columns"
    formats = ["%d" if c in LOG_INTEGER_COLUMNS else "%.10g" for c in schema.LOG_COLUMNS]
    rows = np.column_stack([columns[c] for c in schema.LOG_COLUMNS])
    return ",".join(schema.LOG_COLUMNS) + "\n" + "".join(
        ",".join(f % v for f, v in zip(formats, r)) + "\n" for r in rows)


def write_run(folder, run_id, law="jkr", protocol="pulloff", parameter=None, dt_fraction=0.02,
              breakoff="edem", force_factor=1.0, stride=10, n_rows=60, outcome="pulled-off",
              stable=True, log="ok", summary_changes=None, extra_params=None):
    """Write ``<folder>/<run_id>.json`` and ``<run_id>.csv``; returns the summary dict.

    ``log``: "ok", "none" (no CSV written), "truncated" (rows missing and a partial last line),
    "no-newline" (complete but the last line has no newline).  ``force_factor`` scales the
    tensile forces (a synthetic time-step error).  ``summary_changes`` overrides summary keys
    after everything is computed (to make a summary inconsistent).
    """
    os.makedirs(folder, exist_ok=True)
    p = run_params(law, protocol, parameter, dt_fraction, breakoff, **(extra_params or {}))
    p["simulation.log_stride"] = stride
    d, F, peak, ref, s = _trajectory(p, law, protocol, n_rows, force_factor)
    dt_R = s["dt_rayleigh_s"]
    dt = dt_fraction * dt_R
    steps = len(d) * stride
    step = np.arange(len(d)) * stride
    text = _log_text(law, protocol, d, F, ref, s["radius_m"], step, dt)
    if log == "truncated":
        keep = text.splitlines(keepends=True)[: len(d) // 2]
        text = "".join(keep) + "1.2e-3,40,0.0002"      # a partial last line, no newline
    elif log == "no-newline":
        text = text.rstrip("\n")
    if log != "none":
        with open(os.path.join(folder, run_id + ".csv"), "w") as fh:
            fh.write(text)
    refF = ref.reference_force_N
    has_force = outcome != "unstable" and stable
    summary = {
        "run_id": run_id, "law": law, "protocol": protocol, "outcome": outcome, "stable": stable,
        "peak_tensile_force_N": peak if has_force else None,
        "peak_overlap_m": float(d[np.argmin(F)]) if has_force else None,
        "reference_force_N": refF,
        "relative_error": abs(peak - refF) / refF if has_force and refF > 0 else None,
        "effective_radius_m": s["sphere_effective_radius_m"],
        "effective_modulus_Pa": s["sphere_effective_modulus_Pa"],
        "dt_s": dt, "dt_rayleigh_s": dt_R, "dt_fraction": dt_fraction, "steps": steps,
        "wall_time_s": 0.01 * steps / 100.0, "yade_version": "2023.02a", "params": p,
        "log": run_id + ".csv",
    }
    name = references.law_parameter_name(law)
    if name:
        summary[name] = p["%s.%s" % (law, name)]
    summary.update(summary_changes or {})
    summaries.write_summary(folder, run_id, summary)   # the writer every run uses
    return summary


def make_flawed_study(root):
    """A runs directory with one of each kind of problem; returns {run_id: expected flags}."""
    write_run(os.path.join(root, "jkr"), "good", parameter=0.05)
    write_run(os.path.join(root, "jkr"), "truncated", parameter=0.05, dt_fraction=0.2, log="truncated")
    write_run(os.path.join(root, "jkr"), "nonewline", parameter=0.05, dt_fraction=0.1, log="no-newline")
    write_run(os.path.join(root, "jkr"), "nolog", parameter=0.1, log="none")
    write_run(os.path.join(root, "jkr", "deep", "er"), "nested", parameter=0.2)
    write_run(os.path.join(root, "jkr"), "unstable", parameter=0.05, dt_fraction=1.0,
              outcome="unstable", stable=False)
    write_run(os.path.join(root, "jkr"), "unstable_with_force", parameter=0.05, dt_fraction=0.8,
              outcome="unstable", stable=False, summary_changes={"peak_tensile_force_N": 1e-5})
    write_run(os.path.join(root, "jkr"), "bad_relerr", parameter=0.05, dt_fraction=0.05,
              summary_changes={"relative_error": 0.5})
    write_run(os.path.join(root, "jkr"), "nopeak", parameter=0.05, dt_fraction=0.4,
              summary_changes={"peak_tensile_force_N": None, "relative_error": None})
    write_run(os.path.join(root, "lin"), "linear_ok", law="linear", parameter=2e5)
    write_run(os.path.join(root, "seed"), "lifted", protocol="seed", parameter=0.05, outcome="lifted-off",
              summary_changes={"outcome_reason": "the lower sphere left its socket", "hanging_peak_tensile_force_N": 1.3e-8})
    write_run(os.path.join(root, "seed"), "lifted_nopeak", protocol="seed", parameter=0.05, outcome="lifted-off",
              dt_fraction=0.2, summary_changes={"peak_tensile_force_N": None, "relative_error": None})
    with open(os.path.join(root, "jkr", "broken.json"), "w") as fh:
        fh.write('{"law": "jkr", "outcome": "pulled-o')                    # a summary cut short
    with open(os.path.join(root, "sweep_table.json"), "w") as fh:
        json.dump({"runs": [1, 2, 3], "description": "not a summary"}, fh)   # unrelated JSON
    with open(os.path.join(root, "list.json"), "w") as fh:
        json.dump([{"law": "jkr"}], fh)                                      # unrelated JSON
    os.makedirs(os.path.join(root, ".batches"))
    with open(os.path.join(root, ".batches", "batch-0.json"), "w") as fh:  # the runner's machinery
        json.dump({"law": "jkr", "outcome": "pulled-off", "runs": []}, fh)
    return {
        "good": {"ok"}, "truncated": {"log-truncated"}, "nonewline": {"log-truncated"},
        "nolog": {"log-missing"}, "nested": {"ok"}, "unstable": {"ok"},
        "unstable_with_force": {"inconsistent"}, "bad_relerr": {"inconsistent"},
        "nopeak": {"inconsistent"}, "linear_ok": {"ok"}, "broken": {"summary-unreadable"},
        "lifted": {"ok"}, "lifted_nopeak": {"inconsistent"},
    }


# --------------------------------------------------------------------------------------------
# Tests
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def flawed(tmp_path_factory):
    root = str(tmp_path_factory.mktemp("runs"))
    expected = make_flawed_study(root)
    return root, expected, reduce.reduce_runs(root)


def test_every_summary_has_a_row_and_unrelated_json_is_ignored(flawed):
    root, expected, df = flawed
    assert sorted(df["run_id"]) == sorted(expected), \
        "expected rows %s, got %s" % (sorted(expected), sorted(df["run_id"]))
    assert not df["summary_path"].str.contains("sweep_table|list|batches").any(), \
        "unrelated JSON and hidden folders must be ignored: %s" % list(df["summary_path"])


@pytest.mark.parametrize("run_id", ["good", "truncated", "nonewline", "nolog", "nested", "unstable",
                                    "unstable_with_force", "bad_relerr", "nopeak", "linear_ok", "broken",
                                    "lifted", "lifted_nopeak"])
def test_status_flags(flawed, run_id):
    _, expected, df = flawed
    row = df[df["run_id"] == run_id].iloc[0]
    got = set(row["status"].split(";"))
    assert got == expected[run_id], "run %s: expected status %s, got %s (%s)" % (
        run_id, expected[run_id], got, row["status_detail"])


def test_unreadable_summary_keeps_what_the_file_name_tells(flawed):
    _, _, df = flawed
    row = df[df["run_id"] == "broken"].iloc[0]
    assert row["summary_path"] == os.path.join("jkr", "broken.json"), row["summary_path"]
    assert "not valid JSON" in row["status_detail"], row["status_detail"]
    assert row["law"] is None or (isinstance(row["law"], float) and math.isnan(row["law"])), row["law"]


def test_good_row_contents(flawed):
    root, _, df = flawed
    row = df[df["run_id"] == "good"].iloc[0]
    p = run_params("jkr", parameter=0.05)
    Fc = 3 * math.pi * 0.05 * references.contact_setup(p)["sphere_effective_radius_m"]
    assert row["law"] == "jkr" and row["protocol"] == "pulloff" and row["outcome"] == "pulled-off"
    assert row["stable"] is True, "stable should be the bool True, got %r" % row["stable"]
    assert row["parameter"] == 0.05 and row["parameter_name"] == "surface_energy_J_m2", (row["parameter"], row["parameter_name"])
    assert row["reference_force_N"] == pytest.approx(Fc, rel=1e-12), "reference should be 3 pi gamma R* = %.6g N" % Fc
    # the sampled curve reaches F_c to within the sampling resolution
    assert row["peak_tensile_force_N"] == pytest.approx(Fc, rel=1e-2), "peak should be ~%.6g N" % Fc
    assert row["breakoff"] == "edem" and row["dt_fraction"] == 0.02
    assert row["param.simulation.speed_ratio"] == BASE_PARAMS["simulation.speed_ratio"]
    assert row["param.particle.radius_m"] == 50e-6
    assert row["log_path"] == os.path.join("jkr", "good.csv") and row["runs_dir"] == root
    assert row["log_rows"] == 60, "the fixture log has 60 data rows, got %r" % row["log_rows"]


def test_linear_row_parameter(flawed):
    _, _, df = flawed
    row = df[df["run_id"] == "linear_ok"].iloc[0]
    assert row["parameter"] == 2e5 and row["parameter_name"] == "energy_density_J_m3"
    assert row["breakoff"] is None, "breakoff is a JKR setting; expected None for linear, got %r" % row["breakoff"]


def test_usable_selects_only_clean_pulled_off_runs(flawed):
    _, _, df = flawed
    got = sorted(df.loc[reduce.usable(df), "run_id"])
    assert got == ["good", "linear_ok", "nested"], "expected usable (pulled-off) good, linear_ok, nested; got %s" % got
    got = sorted(df.loc[reduce.usable(df, outcomes=reduce.COMPLETED_OUTCOMES), "run_id"])
    assert got == ["good", "lifted", "linear_ok", "nested"], \
        "with lifted-off: expected good, lifted, linear_ok, nested; got %s" % got


def test_other_summary_scalars_become_columns(flawed):
    _, _, df = flawed
    row = df[df["run_id"] == "lifted"].iloc[0]
    assert row["outcome_reason"] == "the lower sphere left its socket", row["outcome_reason"]
    assert row["hanging_peak_tensile_force_N"] == 1.3e-8
    assert row["summary_run_id"] == "lifted" and "params" not in df.columns and "log" not in df.columns


def test_details_explain_the_flags(flawed):
    _, _, df = flawed
    detail = dict(zip(df["run_id"], df["status_detail"]))
    assert "relative_error 0.5" in detail["bad_relerr"], detail["bad_relerr"]
    assert "pulled-off but the peak force is null" in detail["nopeak"], detail["nopeak"]
    assert "lifted-off but the peak force is null" in detail["lifted_nopeak"], detail["lifted_nopeak"]
    assert "outcome unstable with a peak force" in detail["unstable_with_force"], detail["unstable_with_force"]
    assert "partial last line" in detail["truncated"] and "expected about" in detail["truncated"], detail["truncated"]
    assert "does not exist" in detail["nolog"], detail["nolog"]


def test_short_log_without_partial_line_is_truncated(tmp_path):
    write_run(str(tmp_path), "short", parameter=0.05)
    path = tmp_path / "short.csv"
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:20]))                    # complete lines, but 19 of 60 rows
    row = reduce.reduce_runs(str(tmp_path)).iloc[0]
    assert row["status"] == "log-truncated", "19 of 60 rows: expected log-truncated, got %s" % row["status"]
    assert row["log_rows"] == 19


def test_repeated_stems_get_path_ids(tmp_path):
    for name in ("a", "b"):
        s = write_run(str(tmp_path / name), "tmp", parameter=0.05)
        os.rename(tmp_path / name / "tmp.json", tmp_path / name / "summary.json")
    df = reduce.reduce_runs(str(tmp_path))
    assert sorted(df["run_id"]) == ["a/summary", "b/summary"], sorted(df["run_id"])
    assert (df["status"] == "ok").all(), list(df["status_detail"])


def test_write_and_read_round_trip(flawed, tmp_path):
    _, _, df = flawed
    out = tmp_path / "sub" / "reduced.csv"
    reduce.write_reduced(df, str(out))
    assert sorted(os.listdir(out.parent)) == ["reduced.csv"], "no temporary file may be left: %s" % os.listdir(out.parent)
    back = reduce.read_reduced(str(out))
    assert len(back) == len(df) and list(back["run_id"]) == list(df["run_id"])
    assert list(back["status"]) == list(df["status"])
    assert list(reduce.usable(back)) == list(reduce.usable(df)), "usable() must survive the CSV round trip"
    row = back[back["run_id"] == "good"].iloc[0]
    assert row["peak_tensile_force_N"] == df[df["run_id"] == "good"].iloc[0]["peak_tensile_force_N"], \
        "forces must round-trip exactly (%.17g)"


def test_cli_counts_and_errors(flawed, tmp_path):
    root, expected, _ = flawed
    ap = argparse.ArgumentParser()
    results_commands.register(ap.add_subparsers(dest="cmd"))
    out_csv = str(tmp_path / "r.csv")
    args = ap.parse_args(["reduce", root, "-o", out_csv])
    buf = io.StringIO()
    args.func(args, buf)
    text = buf.getvalue()
    assert "%d runs" % len(expected) in text, text
    assert "log-truncated" in text and "summary-unreadable" in text and "pulled-off" in text, text
    assert os.path.isfile(out_csv)
    args = ap.parse_args(["reduce", str(tmp_path / "nowhere")])
    with pytest.raises(OSError, match="does not exist"):
        args.func(args, io.StringIO())
    (tmp_path / "empty").mkdir()
    args = ap.parse_args(["reduce", str(tmp_path / "empty")])
    with pytest.raises(ValueError, match="no run summaries"):
        args.func(args, io.StringIO())


def test_params_from_table_uses_the_runs_values(flawed):
    _, _, df = flawed
    p = reduce.params_from_table(df)
    assert p["particle.radius_m"] == 50e-6 and p["material.porosity"] == BASE_PARAMS["material.porosity"]
    w = targets.particle_weight(p["particle.radius_m"], p["particle.density_kg_m3"], p["simulation.gravity_m_s2"])
    assert w == pytest.approx(1.28e-8, rel=1e-2), "weight of a 100 um glass bead ~1.28e-8 N, got %g" % w


def test_an_unsettled_read_out_is_flagged_and_no_force():
    """A summary whose settle check failed (readout_settled false) keeps its read-out only as
    unsettled_readout_force_N: readout_force_N is null in the reduced row, the detail says why,
    and the status stays ok (the run's per-step peak holds)."""
    base = {"law": "jkr", "outcome": "held", "stable": True, "readout_force_N": 2e-6,
            "readout_settle_samples": 5, "readout_force_change": 0.3, "readout_kinetic_energy_ratio": 1e-6}
    moving = reduce.reduce_summary("/r/moving.json", dict(base, readout_settled=False), "/r")
    assert moving["readout_force_N"] is None and moving["unsettled_readout_force_N"] == 2e-6, \
        "unsettled: readout_force_N null, 2e-6 N kept as unsettled_readout_force_N expected; got %r, %r" % (
            moving["readout_force_N"], moving.get("unsettled_readout_force_N"))
    assert "read-out unsettled (force change 0.3" in moving["status_detail"], moving["status_detail"]
    at_rest = reduce.reduce_summary("/r/at_rest.json", dict(base, readout_settled=True), "/r")
    assert moving["status"] == at_rest["status"], \
        "the unsettled read-out adds no status flag: %r expected, got %r" % (at_rest["status"], moving["status"])
    assert at_rest["readout_force_N"] == 2e-6 and "unsettled_readout_force_N" not in at_rest, \
        "settled: the read-out 2e-6 N kept expected; got %r" % at_rest["readout_force_N"]
    assert "read-out unsettled" not in at_rest["status_detail"]
