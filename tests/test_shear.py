"""The shear test without YADE: the plan, the normal-stress control on a model packing, the peak,
the yield-locus fit on hand-made points, the loci's bookkeeping, the summary's documented fields,
the sweeps and the study's shear part (docs/physics.md#shear-test)."""
import json
import math
import os

import pytest

from analysis import bulk_study
from analysis.config import params, sweep
from analysis.config.bulk_schema import BULK_SCHEMA
from analysis.findings import bulk as bulk_findings
from analysis.findings import shear as shear_findings
from analysis.physics import bulk as bulk_physics
from analysis.physics import references, targets
from analysis.records import bulk_record
from analysis.simulation import shear as shear_sim
from analysis.simulation.runid import HASH_NEUTRAL, is_neutral

REL = 1e-12


@pytest.fixture(scope="module")
def p_shear():
    return params.load(overrides=["bulk.test=shear"])


# ------------------------------------------------------------------ the plan
def test_plan_stresses_and_rate(p_shear):
    bp = shear_sim.plan(p_shear)
    assert bp.preshear_stress_Pa == p_shear["bulk.consolidation_stress_Pa"], \
        "expected the pre-shear stress to default to bulk.consolidation_stress_Pa"
    assert bp.normal_stress_Pa == pytest.approx(0.5 * bp.preshear_stress_Pa, rel=REL), "expected ratio x sigma_pre"
    I = bulk_physics.inertial_number(bp.shear_rate_1_s, bp.diameter_m, bp.density_kg_m3, bp.preshear_stress_Pa)
    assert I == pytest.approx(p_shear["bulk.inertial_number"], rel=1e-9), \
        "expected the shear rate to give I = bulk.inertial_number at the pre-shear stress, got %r" % I
    # by hand: I = 1e-3, d = 1e-4 m, rho = 2500, sigma = 1000 Pa: 1e-3 / (1e-4 sqrt(2.5)) = 6.3246 /s
    assert bp.shear_rate_1_s == pytest.approx(1e-3 / (1e-4 * math.sqrt(2.5)), rel=1e-9), "expected 6.3246 /s"
    q = shear_sim.plan(p_shear.with_overrides([("bulk.preshear_stress_Pa", 4000.0), ("bulk.normal_stress_ratio", 0.2)]))
    assert (q.preshear_stress_Pa, q.normal_stress_Pa) == (4000.0, pytest.approx(800.0, rel=REL)), \
        "expected sigma_pre 4000 Pa and sigma_n 800 Pa, got %r %r" % (q.preshear_stress_Pa, q.normal_stress_Pa)
    with pytest.raises(ValueError, match="not shear"):
        shear_sim.plan(params.load(overrides=["bulk.test=uniaxial"]))


def test_shear_keys_are_neutral_for_the_tensile_tests():
    """The shear keys sit in HASH_NEUTRAL at their schema defaults: a tensile test's id and its
    stored summary keep matching (analysis.run.planning.same_params)."""
    keys = [k for k in BULK_SCHEMA if k in HASH_NEUTRAL and k != "bulk.rolling_in_preparation"]
    assert len(keys) == 10, "expected the 10 shear keys in HASH_NEUTRAL, got %r" % keys
    for k in keys:
        assert HASH_NEUTRAL[k] == BULK_SCHEMA[k].default, \
            "expected HASH_NEUTRAL[%s] = the schema default %r, got %r" % (k, BULK_SCHEMA[k].default, HASH_NEUTRAL[k])
    q = params.load(overrides=["bulk.test=uniaxial"])
    assert all(is_neutral(k, q) for k in keys), "expected the shear keys neutral in a tensile test"


# ------------------------------------------------------------------ the control
def _model_packing(control, a, dilatancy, target, ref, rows, start):
    """A packing whose normal stress changes by -a ref (rate / shear rate - dilatancy) per row:
    it holds its stress only while the cell opens at ``dilatancy`` shear rates."""
    sigma, rate, out = start, 0.0, []
    for _ in range(rows):
        sigma -= a * ref * (rate / control.shear_rate_1_s - dilatancy)
        out.append(sigma)
        rate = control.rate(sigma, target)
    return out


def test_control_law_sign_and_clamp():
    c = shear_sim.NormalStressControl(0.4, 0.0, 2.0, 1000.0)
    # too compressed by 100 Pa: opens at 0.4 * 2 /s * 100 / 1000 = 0.08 /s
    assert c.rate(1100.0, 1000.0) == pytest.approx(0.08, rel=REL), "expected +0.08 /s (the cell opens)"
    assert c.rate(900.0, 1000.0) == pytest.approx(-0.08, rel=REL), "expected -0.08 /s (the cell closes)"
    assert c.rate(1e9, 1000.0) == pytest.approx(20.0, rel=REL), "expected the clamp at 10 shear rates"
    i = shear_sim.NormalStressControl(0.0, 0.1, 2.0, 1000.0)
    i.rate(1100.0, 1000.0)
    assert i.rate(1100.0, 1000.0) == pytest.approx(0.1 * 2.0 * 200.0 / 1000.0, rel=REL), \
        "expected the integral part ki |rate| sum(error) / ref = 0.04 /s"


def test_control_holds_the_target_under_dilatancy():
    """On the model packing (a = 0.25, the order measured per sample at I = 2.5e-3; dilatancy 0.2
    shear rates), with the default gains: the PI control removes the error to 1e-9; a proportional
    control alone leaves the closed-form offset dilatancy ref / kp; the loop stays stable at
    a = 0.8 (inside 4 / (2 kp + ki) = 0.95)."""
    ref, target = 1000.0, 500.0
    p = params.load(overrides=["bulk.test=shear"])
    kp, ki = p["bulk.normal_stress_gain"], p["bulk.normal_stress_integral_gain"]
    pi = shear_sim.NormalStressControl(kp, ki, 5.0, ref)
    s = _model_packing(pi, 0.25, 0.2, target, ref, 3000, 1000.0)
    assert abs(s[-1] - target) <= 1e-9 * ref, "expected the PI control at its target, got %r" % s[-1]
    p_only = shear_sim.NormalStressControl(kp, 0.0, 5.0, ref)
    s = _model_packing(p_only, 0.25, 0.2, target, ref, 3000, 1000.0)
    assert s[-1] - target == pytest.approx(0.2 * ref / kp, rel=1e-9), \
        "expected the proportional offset dilatancy ref / kp = 100 Pa, got %r" % (s[-1] - target)
    stiff = shear_sim.NormalStressControl(kp, ki, 5.0, ref)
    s = _model_packing(stiff, 0.8, 0.2, target, ref, 3000, 1000.0)
    assert abs(s[-1] - target) <= 1e-6 * ref, "expected the loop stable at a = 0.8, got %r" % s[-1]
    unstable = shear_sim.NormalStressControl(kp, ki, 5.0, ref, limit=1e9)
    s = _model_packing(unstable, 1.0, 0.2, target, ref, 300, 1000.0)
    assert abs(s[-1] - target) > ref, "expected the loop unstable at a = 1.0 (beyond 0.95), got %r" % s[-1]


# ------------------------------------------------------------------ stages and the peak
def test_peak_window_confirmation_max_strain_and_nan():
    c = shear_sim.ShearCurve(2, 0.03, 0.3)
    rows = [(0.01, 10.0, 100.0), (0.02, 30.0, 110.0), (0.03, 50.0, 90.0), (0.04, 40.0, 100.0), (0.05, 20.0, 100.0)]
    for e, t, s in rows:
        c.add(e, t, s)
        assert c.done is None, "expected the shear to go on before the peak is confirmed"
    # the largest mean of two rows is (50 + 40) / 2 = 45 Pa at strain 0.04, sigma (90 + 100) / 2
    assert (c.peak_shear_stress_Pa, c.peak_strain, c.peak_normal_stress_Pa) == (45.0, 0.04, 95.0), \
        "expected the peak 45 Pa at 0.04 with sigma 95 Pa, got %r" % ((c.peak_shear_stress_Pa, c.peak_strain,
                                                                        c.peak_normal_stress_Pa),)
    c.add(0.06, 20.0, 100.0)
    assert c.done is None, "expected the shear to go on 0.02 past the peak"
    c.add(0.07, 20.0, 100.0)
    assert c.done == "peaked" and c.peak_stress_ratio == pytest.approx(45.0 / 95.0, rel=REL), \
        "expected peaked once the peak held over 0.03 more strain"
    m = shear_sim.ShearCurve(1, 0.05, 0.1)
    for k in range(1, 11):
        m.add(0.01 * k, float(k), 100.0)
    assert m.done == "max-strain" and m.peak_shear_stress_Pa == 10.0, "expected max-strain, tau still rising"
    n = shear_sim.ShearCurve(1, 0.05, 0.1)
    n.add(0.01, float("nan"), 100.0)
    assert n.done == "unstable", "expected a NaN stress to be unstable, never a yield point"


def test_relief_reduction_steadiness_and_signs():
    assert shear_sim.relieved(0.0) and not shear_sim.relieved(1e-3), "expected the relief to end at tau <= 0"
    done = shear_sim.reduction_check(0.05, 200.0)
    got = [done(s) for s in (300.0, 205.0, 195.0, 211.0, 209.0, 199.0, 201.0)]
    assert got == [False, False, False, False, False, False, True], \
        "expected the reduction done after three rows within 10 Pa of 200 Pa, got %r" % got
    ratio, change = shear_sim.steadiness([1.0] * 4 + [2.0] * 4 + [3.0] * 4 + [3.3] * 4, [10.0] * 16)
    assert ratio == pytest.approx(0.33, rel=REL) and change == pytest.approx(0.1, rel=1e-9), \
        "expected 0.33 and +10 %%, got %r %r" % (ratio, change)
    stress = [[-5.0, 0.0, 3.0], [0.0, -6.0, 0.0], [1.0, 0.0, -7.0]]
    assert shear_sim.shear_stress(stress) == 2.0 and shear_sim.normal_stress(stress) == 7.0, \
        "expected tau = (3 + 1) / 2 and sigma_n = -sigma_zz = 7 Pa (compression positive)"


# ------------------------------------------------------------------ the locus
def test_locus_fit_gives_c_and_phi_back():
    C, phi = 75.0, 25.0
    tan = math.tan(math.radians(phi))
    sig = [200.0, 400.0, 600.0, 800.0]
    fit = shear_findings.fit_locus(sig, [C + s * tan for s in sig])
    assert fit["cohesion_Pa"] == pytest.approx(C, rel=1e-12), "expected C = 75 Pa back, got %r" % fit["cohesion_Pa"]
    assert fit["friction_angle_deg"] == pytest.approx(phi, rel=1e-12), "expected phi = 25 deg back"
    assert fit["residual_sd_Pa"] <= 1e-12 * C, "expected no residual on a line"
    # symmetric noise +-d at each of three stresses, twice: least squares through the midpoints
    sig2 = [100.0, 100.0, 300.0, 300.0, 500.0, 500.0]
    tau2 = [C + s * tan + d for s, d in zip(sig2, (5.0, -5.0, -3.0, 3.0, 1.0, -1.0))]
    fit2 = shear_findings.fit_locus(sig2, tau2)
    assert fit2["cohesion_Pa"] == pytest.approx(C, rel=1e-12) and fit2["tan_phi"] == pytest.approx(tan, rel=1e-12), \
        "expected symmetric scatter to leave C and tan phi unchanged, got %r" % fit2
    assert shear_findings.fit_locus([100.0, 100.0, 200.0], [1.0, 2.0, 3.0]) is None, \
        "expected no locus from two normal stresses"
    st = shear_findings.implied_tensile_strength(C, tan)
    assert st == pytest.approx(targets.tensile_strength(C, phi), rel=1e-12), "expected eq (1): C / tan phi"


def _shear_summary(run_id, F, seed, ratio, C=20.0, tan=0.4, outcome="peaked"):
    sigma = 1000.0 * ratio
    tau = C + tan * sigma + (seed - 1.5) * 2.0
    return {"run_id": run_id, "kind": "bulk", "test": "shear", "outcome": outcome, "quasi_static": True,
            "preshear_stress_Pa": 1000.0, "normal_stress_ratio": ratio, "normal_stress_target_Pa": sigma,
            "peak_normal_stress_Pa": sigma, "peak_shear_stress_Pa": tau, "peak_shear_strain": 0.02,
            "preshear_normal_stress_Pa": 1000.0, "preshear_shear_stress_Pa": 420.0, "preshear_steady": True,
            "normal_stress_mean_deviation": 0.01, "normal_stress_max_deviation": 0.1, "porosity": 0.43,
            "plan": {"n_spheres": 150, "seed": seed, "rolling": "none", "friction": 0.5, "pair_force_N": F}}


def test_loci_per_seed_pooled_and_tensile_comparison():
    F1 = 1.07e-6
    summaries = [_shear_summary("s%d-%g" % (s, r), F, s, r) for F in (F1, 9.6e-6) for s in (1, 2)
                 for r in (0.25, 0.5, 0.75)]
    summaries.append(dict(_shear_summary("slow", F1, 1, 0.5), quasi_static=False))
    summaries.append({"run_id": "t", "kind": "bulk", "test": "uniaxial"})
    df = shear_findings.table(summaries)
    assert len(df) == 13, "expected the 13 shear summaries in the table, the tensile one left out"
    assert len(bulk_findings.table(summaries)) == 1, "expected the tensile table to leave the shear tests out"
    import pandas as pd
    tg = pd.DataFrame([{"test": "uniaxial", "n_spheres": 150, "rolling": "none", "pair_force_N": F1,
                        "peak_stress_Pa_mean": 15.0}])
    loci = shear_findings.loci(df, 75.0, 25.0, F1, tg)
    assert [l["force_label"] for l in loci] == ["F_vdW,1", "F = 9.6e-06 N"], "expected one locus per pair force"
    lo = loci[0]
    # seed s is offset by (s - 1.5) 2 Pa: C = 19 and 21 Pa per seed, 20 Pa pooled, tan phi 0.4 throughout
    assert lo["pooled"]["cohesion_Pa"] == pytest.approx(20.0, rel=1e-12), "expected the pooled C = 20 Pa"
    assert lo["cohesion_seed"]["min"] == pytest.approx(19.0, rel=1e-12) and \
        lo["cohesion_seed"]["max"] == pytest.approx(21.0, rel=1e-12), "expected per-seed C 19 and 21 Pa"
    assert lo["friction_angle_seed"]["mean"] == pytest.approx(math.degrees(math.atan(0.4)), rel=1e-12), \
        "expected phi = atan 0.4 for every seed"
    assert len(lo["points"]) == 6, "expected the slow (not quasi-static) point left out"
    assert lo["implied_tensile_strength_Pa"] == pytest.approx(20.0 / 0.4, rel=1e-12), "expected C / tan phi = 50 Pa"
    assert lo["cohesion_ratio"] == pytest.approx(20.0 / 75.0, rel=1e-12), "expected C / C_meas"
    assert lo["tensile_test_strength_Pa"] == 15.0 and loci[1]["tensile_test_strength_Pa"] is None, \
        "expected the tensile strength matched by pair force and N"


# ------------------------------------------------------------------ records, sweeps, the study's part
def test_summary_fields_are_documented(p_shear):
    bp = shear_sim.plan(p_shear)
    curve = shear_sim.ShearCurve(1, 0.01, 0.1)
    for k in range(1, 4):
        curve.add(0.01 * k, 100.0 - k, 500.0)
    stages = {"preshear": {"porosity": 0.43, "coordination": 4.1, "steady_shear_stress_Pa": 300.0,
                           "steady_normal_stress_Pa": 1000.0, "steady_stress_ratio": 0.3, "relative_change": 0.05,
                           "steps": 10}, "shear": {"steps": 5}}
    s = shear_sim.summary(p_shear, bp, "x", stages, curve, [500.0, 520.0, 480.0], 1.0, "2023.02a")
    missing = set(s) - set(bulk_record.BULK_SUMMARY_FIELD_DOC)
    assert not missing, "expected every shear summary key documented in BULK_SUMMARY_FIELD_DOC, missing %r" % missing
    assert s["normal_stress_max_deviation"] == pytest.approx(0.04, rel=1e-12), "expected 20 / 500"
    assert s["peak_shear_stress_Pa"] == 99.0 and s["steps"] == 15 and s["preshear_steady"], "expected the bookkeeping"
    assert len(bulk_record.SHEAR_LOG_COLUMNS) == 16, "expected the 16 documented log columns"


def test_quick_profile_shear_sweeps_and_calibration_base():
    p = params.load("params/quick.yaml")
    specs = sweep.expand(p, kind="bulk")
    shear = [s for s in specs if s.overrides.get("bulk.test") == "shear"]
    assert len(shear) == 18, "expected 3 normal stresses x 2 seeds x 3 pair forces, got %d" % len(shear)
    assert {s.overrides.get("bulk.pair_force_N") for s in shear} == {None, 9.62e-6, 1e-10}, \
        "expected F_vdW,1, the bulk-corrected 9.62e-6 N and the adhesion-free reference 1e-10 N"
    tensile = [s for s in specs if s.overrides.get("bulk.test") != "shear"]
    base, seeds = bulk_study.calibration_base(p, tensile)
    assert base["bulk.test"] == "uniaxial", "expected the calibration on the tensile tests, got %r" % base


def test_shear_part_writes_its_files(tmp_path):
    p = params.load(overrides=["bulk.test=shear"])
    where = bulk_study.paths(str(tmp_path))
    os.makedirs(where["root"])
    with open(where["markdown"], "w") as fh:
        fh.write("bulk\n")
    F1 = references.target_forces(p)["F_vdW1_N"]
    summaries = [_shear_summary("s%d-%g" % (s, r), F1, s, r) for s in (1, 2) for r in (0.25, 0.5, 0.75)]
    out = open(os.devnull, "w")
    bulk_study.shear_part(p, summaries, None, where, str(tmp_path), out)
    with open(os.path.join(where["root"], "shear_locus.json")) as fh:
        loc = json.load(fh)["loci"][0]
    assert loc["pooled"]["cohesion_Pa"] == pytest.approx(20.0, rel=1e-9), "expected C = 20 Pa in shear_locus.json"
    md = open(where["markdown"]).read()
    assert md.startswith("bulk\n") and "### The shear test" in md, "expected the fragment appended to bulk.md"
    assert os.path.exists(os.path.join(where["figures"], "shear_yield_locus.png")), "expected the figure"
    assert os.path.exists(os.path.join(where["root"], "shear.csv")), "expected shear.csv"
