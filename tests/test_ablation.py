"""The ablation's bookkeeping (analysis/findings/ablation.py) on hand-made reduced rows: each run
is assigned to the configuration its parameters make, the reported force is the one its own
read-out gives, and the table's measures equal hand-computed values."""
import math

import pandas as pd
import pytest

from analysis.findings import ablation

FULL_PARAMS = {"jkr.variant": "edem-v1", "simulation.restitution": 0.5, "simulation.speed_schedule": "constant",
               "simulation.output_interval_s": 1e-5, "simulation.protocol": "seed",
               "simulation.socket_adhesion": "on"}
CLEAN_PARAMS = {"jkr.variant": "hysteretic", "simulation.restitution": None, "simulation.speed_schedule": "auto",
                "simulation.output_interval_s": None, "simulation.protocol": "pulloff",
                "simulation.socket_adhesion": "on"}
OFF_VALUE = {"jkr.variant": "hysteretic", "simulation.restitution": None, "simulation.speed_schedule": "auto",
             "simulation.output_interval_s": None, "simulation.protocol": "pulloff",
             "simulation.socket_adhesion": "off"}
ON_VALUE = {k: FULL_PARAMS[k] for k in FULL_PARAMS}


def row(params, gamma=170.0, dt=0.02, **values):
    r = {"law": "jkr", "outcome": "pulled-off", "parameter": gamma, "dt_fraction": dt, "run_id": "r"}
    r.update({"param." + k: v for k, v in params.items()})
    r.update(values)
    return r


def test_reference_configurations():
    assert ablation.configuration_of(row(FULL_PARAMS)) == ablation.FULL
    assert ablation.configuration_of(row(CLEAN_PARAMS)) == ablation.CLEAN
    assert ablation.configuration_of(dict(row(CLEAN_PARAMS), law="linear")) is None


#: each factor's key, and the label the table gives the configuration with it changed (written
#: out here: the ablation table's row names)
FULL_MINUS = {
    "jkr.variant": "EDEM-faithful - V1 gap attraction",
    "simulation.restitution": "EDEM-faithful - damping",
    "simulation.speed_schedule": "EDEM-faithful - constant plate speed",
    "simulation.output_interval_s": "EDEM-faithful - output interval",
    "simulation.protocol": "EDEM-faithful - free lower sphere",
    "simulation.socket_adhesion": "EDEM-faithful - particle-plate adhesion",
}
CLEAN_PLUS = {
    "jkr.variant": "clean pull-off + V1 gap attraction",
    "simulation.restitution": "clean pull-off + damping",
    "simulation.speed_schedule": "clean pull-off + constant plate speed",
    "simulation.output_interval_s": "clean pull-off + output interval",
    "simulation.protocol": "clean pull-off + free lower sphere",   # seed with adhesive sockets
}


@pytest.mark.parametrize("key", sorted(FULL_MINUS))
def test_one_factor_off_from_full(key):
    params = dict(FULL_PARAMS, **{key: OFF_VALUE[key]})
    assert ablation.configuration_of(row(params)) == FULL_MINUS[key], "expected %r" % FULL_MINUS[key]


@pytest.mark.parametrize("key", sorted(CLEAN_PLUS))
def test_one_factor_on_from_clean(key):
    params = dict(CLEAN_PARAMS, **{key: ON_VALUE[key]})
    assert ablation.configuration_of(row(params)) == CLEAN_PLUS[key], "expected %r" % CLEAN_PLUS[key]


#: the paper profile's ablation sweeps (params/paper.yaml, by their descriptions) and the label
#: each run of theirs must get
PAPER_SWEEPS = {
    "ablation_full": "EDEM-faithful",
    "ablation_full_minus_v1": FULL_MINUS["jkr.variant"],
    "ablation_full_minus_damping": FULL_MINUS["simulation.restitution"],
    "ablation_full_minus_constant_speed": FULL_MINUS["simulation.speed_schedule"],
    "ablation_full_minus_output_interval": FULL_MINUS["simulation.output_interval_s"],
    "ablation_full_minus_free_lower_sphere": FULL_MINUS["simulation.protocol"],
    "ablation_full_minus_plate_adhesion": FULL_MINUS["simulation.socket_adhesion"],
    "ablation_clean": "clean pull-off",
    "ablation_clean_plus_v1": CLEAN_PLUS["jkr.variant"],
    "ablation_clean_plus_damping": CLEAN_PLUS["simulation.restitution"],
    "ablation_clean_plus_constant_speed": CLEAN_PLUS["simulation.speed_schedule"],
    "ablation_clean_plus_output_interval": CLEAN_PLUS["simulation.output_interval_s"],
    "ablation_clean_plus_free_lower_sphere": CLEAN_PLUS["simulation.protocol"],
}


def test_paper_profile_ablation_runs_get_their_sweeps_label():
    """Every run of the paper profile's ablation sweeps, its parameters resolved as a YADE run
    resolves them, is labelled as its sweep's description says (24 runs each: 6 gammas x 4 dt)."""
    from analysis.config import params as params_mod, sweep
    p = params_mod.load(None, profile="paper")
    labelled = {}
    for r in sweep.expand(p):
        q = p.with_overrides(list(r.overrides.items()))
        got = ablation.configuration_of(dict({"param." + k: v for k, v in q.items()}, law=q["simulation.law"]))
        for name in r.sweeps:
            if name in PAPER_SWEEPS:
                assert got == PAPER_SWEEPS[name], "%s (sweep %s): expected %r, got %r" % (
                    r.run_id, name, PAPER_SWEEPS[name], got)
                labelled[name] = labelled.get(name, 0) + 1
    assert labelled == {name: 24 for name in PAPER_SWEEPS}, "expected 24 runs in each ablation sweep, got %s" % labelled


def test_two_factors_changed_belong_to_no_configuration():
    params = dict(FULL_PARAMS, **{"jkr.variant": "hysteretic", "simulation.restitution": None})
    assert ablation.configuration_of(row(params)) is None
    # non-adhesive sockets are not the clean pull-off's plate adhesion
    params = dict(CLEAN_PARAMS, **{"simulation.protocol": "seed", "simulation.socket_adhesion": "off"})
    assert ablation.configuration_of(row(params)) is None


def test_reported_force_follows_the_read_out():
    assert ablation.reported_force(row(FULL_PARAMS, readout_force_N=2e-6, sampled_peak_tensile_force_N=1.0)) == 2e-6
    p = dict(CLEAN_PARAMS, **{"simulation.output_interval_s": 1e-5})
    assert ablation.reported_force(row(p, sampled_peak_tensile_force_N=3e-6, peak_tensile_force_N=1.0)) == 3e-6
    assert ablation.largest_saved_force(row(FULL_PARAMS, readout_force_N=2e-6, sampled_peak_tensile_force_N=1.0)) == 1.0
    # a record without the sampled peak falls back to the per-step peak
    assert ablation.reported_force(row(CLEAN_PARAMS, peak_tensile_force_N=4e-6)) == 4e-6


def test_relative_change_is_zero_safe():
    assert ablation.relative_change(0.0, 0.0) == 0.0, "two zero forces: no change expected"
    assert ablation.relative_change(0.0, 2.0) == 1.0
    assert ablation.relative_change(1.0, 1.5) == pytest.approx(1.0 / 3.0, rel=1e-15)
    assert math.isnan(ablation.relative_change(math.nan, 1.0))


#: hand-made target forces (F_vdW,1, F_vdW,2) [N]: the floor of the steepness test is 1e-3 x 2e-6 = 2e-9 N
TARGETS_N = (2e-6, 5e-6)


def test_table_measures_against_hand_values():
    # clean: F = c gamma at every dt (no dt dependence, slope 1); full: the read-out F(40 %) =
    # 1.5 F(1 %) and a jump by 10 between 150 and 200 J/m2 (slope ln 10 / ln(200/150) = 8.004);
    # the full runs' largest saved sample is 3 pi gamma R*-like (linear in gamma, no dt change).
    rows = []
    for g in (100.0, 150.0, 200.0, 300.0):
        for dt in (0.01, 0.02, 0.4):
            rows.append(row(CLEAN_PARAMS, g, dt, peak_tensile_force_N=1e-4 * g))
            f = 1e-6 * (10.0 if g >= 200 else 1.0) * (1.5 if dt == 0.4 else 1.0)
            rows.append(row(FULL_PARAMS, g, dt, readout_force_N=f, sampled_peak_tensile_force_N=2e-4 * g))
    rows.append(row(FULL_PARAMS, 300.0, 0.4, outcome="unstable", readout_force_N=None))
    t = ablation.ablation_table(pd.DataFrame(rows), TARGETS_N).set_index("configuration")
    clean, full = t.loc[ablation.CLEAN], t.loc[ablation.FULL]
    assert clean["dt_change_max_readout"] == pytest.approx(0.0, abs=1e-12), "clean: no dt dependence expected"
    assert clean["steepest_slope_readout"] == pytest.approx(1.0, rel=1e-12), "clean: slope 1 expected"
    assert not clean["steep_near_200_readout"] and not clean["targets_in_steep_change_readout"], \
        "clean: no steep change, so no target inside one, expected"
    assert full["dt_change_max_readout"] == pytest.approx(0.5 / 1.5, rel=1e-12), \
        "full: |F(40 %) - F(1 %)| / F(40 %) = 1/3 expected"
    assert full["lower_at_small_dt_readout"] == 4, "the read-out is lower at 1 % for all four gammas"
    assert full["steepest_slope_readout"] == pytest.approx(math.log(10) / math.log(200 / 150), rel=1e-12)
    assert full["steep_near_200_readout"] and full["targets_in_steep_change_readout"], \
        "full: a steep step 150 -> 200 J/m2 from 1e-6 to 1e-5 N holding the targets 2e-6 and 5e-6 N expected"
    assert full["steep_gamma_readout"] == (150.0, 200.0) and full["steep_force_N_readout"] == pytest.approx(
        (1e-6, 1e-5), rel=1e-12), "steep change 150 -> 200 J/m2, 1e-6 -> 1e-5 N expected"
    assert (full["force_min_N_readout"], full["force_max_N_readout"]) == pytest.approx((1e-6, 1e-5), rel=1e-12)
    assert full["steepest_slope_largest"] == pytest.approx(1.0, rel=1e-12)
    assert not full["steep_near_200_largest"] and not full["targets_in_steep_change_largest"]
    assert (full["dt_small_readout"], full["dt_large_readout"], full["dt_main"]) == (0.01, 0.4, 0.02)
    assert full["runs"] == 13 and "unstable 1" in full["outcomes"], full["outcomes"]


def test_a_jump_from_zero_is_steep_on_the_log_scale_with_its_floor():
    # 0 at 100 and 150 J/m2, then 1e-6 N: with the zeros at the floor 1e-3 x 5e-7 = 5e-10 N the step
    # 150 -> 200 has slope ln(1e-6 / 5e-10) / ln(200 / 150) = 26.42 (dropping the zeros would leave
    # 200 -> 300 alone, slope ln 1.5 / ln 1.5 = 1: not steep)
    series = {100.0: 0.0, 150.0: 0.0, 200.0: 1e-6, 300.0: 1.5e-6}
    targets = (5e-7, 1e-6)
    floor = ablation.force_floor(targets)
    assert floor == pytest.approx(5e-10, rel=1e-15), "floor 1e-3 x min(targets) = 5e-10 N expected, got %g" % floor
    s = ablation.steep_change(series, floor, targets)
    expected = math.log(1e-6 / 5e-10) / math.log(200.0 / 150.0)
    assert s["steepest_slope"] == pytest.approx(expected, rel=1e-12), \
        "slope %.4g expected with the zeros at the floor %g N, got %s" % (expected, floor, s["steepest_slope"])
    assert s["steep"] and s["steep_gamma"] == (150.0, 200.0) and s["steep_force_N"] == (0.0, 1e-6), \
        "a steep change 150 -> 200 J/m2 from 0 to 1e-6 N expected (floor %g N), got %s" % (floor, s)
    assert s["targets_inside"] is True, "targets 5e-7 and 1e-6 N inside [0, 1e-6] N expected"
    out = ablation.steep_change(series, floor, (5e-7, 2e-6))
    assert out["targets_inside"] is False, "target 2e-6 N outside [0, 1e-6] N: 'no' expected"


def test_a_drop_to_zero_is_steep_too_and_all_zeros_are_flat():
    s = ablation.steep_change({190.0: 3e-6, 200.0: 0.0}, 1e-9, (1e-6, 2e-6))
    expected = math.log(1e-9 / 3e-6) / math.log(200.0 / 190.0)
    assert s["steepest_slope"] == pytest.approx(expected, rel=1e-12) and s["steep"], \
        "a drop 3e-6 N -> 0 (floor 1e-9 N) is steep with slope %.4g, got %s" % (expected, s)
    assert s["targets_inside"] is True, "targets 1e-6 and 2e-6 N inside [0, 3e-6] N expected"
    flat = ablation.steep_change({100.0: 0.0, 200.0: 0.0, 300.0: 0.0}, 1e-9, (1e-6, 2e-6))
    assert flat["steepest_slope"] == 0.0 and not flat["steep"] and flat["targets_inside"] is False, \
        "zero forces everywhere (all at the floor 1e-9 N): slope 0, not steep, expected; got %s" % flat


def test_slope_one_is_not_steep_whatever_the_targets():
    series = {g: 1e-8 * g for g in (100.0, 150.0, 200.0, 250.0, 300.0)}   # F = c gamma: slope 1
    s = ablation.steep_change(series, 1e-9, (1e-6, 2e-6))
    assert s["steepest_slope"] == pytest.approx(1.0, rel=1e-12), "F proportional to gamma: slope 1 expected"
    assert not s["steep"] and s["targets_inside"] is False, \
        "slope 1 is not steep (> %g needed), so the targets 1e-6, 2e-6 N (inside its forces) are 'no'" % ablation.STEEP_SLOPE


def test_steep_change_spans_its_neighbouring_steep_steps():
    # two steep steps in a row (x10 each over 180 -> 200 -> 220) then a slope-1 step: the steep change
    # is 180 -> 220 J/m2, forces 1e-7 to 1e-5 N
    series = {160.0: 0.9e-7, 180.0: 1e-7, 200.0: 1e-6, 220.0: 1e-5, 300.0: 1e-5 * 300.0 / 220.0}
    s = ablation.steep_change(series, 1e-9, (1e-6, 6.77e-6))
    assert s["steep_gamma"] == (180.0, 220.0) and s["steep_force_N"] == (1e-7, 1e-5), \
        "steep change 180 -> 220 J/m2, F 1e-7 -> 1e-5 N expected, got %s" % s
    assert s["targets_inside"] is True


def test_the_report_states_the_floor_and_the_target_criterion():
    from analysis.config import params as params_mod
    from analysis.physics import references
    from analysis.report import ablation_section
    p = params_mod.load(None, profile="paper")
    t = references.target_forces(p)
    rows = [row(FULL_PARAMS, g, dt, readout_force_N=(0.0 if g < 200 else 2e-5), sampled_peak_tensile_force_N=1e-4 * g)
            for g in (100.0, 150.0, 200.0, 300.0) for dt in (0.01, 0.02, 0.4)]
    text = "\n".join(ablation_section.section(pd.DataFrame(rows), p))
    floor = 1e-3 * min(t["F_vdW1_N"], t["F_vdW2_N"])
    assert ablation.force_floor((t["F_vdW1_N"], t["F_vdW2_N"])) == pytest.approx(floor, rel=1e-15)
    assert "1.07e-09 N" in text, "the floor 1e-3 x F_vdW,1 = %.3g N expected in the section" % floor
    assert "F_vdW,1 and F_vdW,2 inside the steep change?" in text and "µN?" not in text
    # the read-out jumps 0 -> 2e-5 N at 150 -> 200 J/m2: steep, both targets (1.07e-6, 6.77e-6 N) inside
    assert "With the configuration's own read-out, the target forces F_vdW,1 and F_vdW,2 lie inside that steep " \
           "change in: EDEM-faithful" in text, "the EDEM-faithful read-out shows the targets inside its steep change"
    assert "With the largest saved sample, the target forces F_vdW,1 and F_vdW,2 lie inside that steep change " \
           "in: none" in text, "the largest saved sample (slope 1) shows no steep change"


def test_an_unsettled_read_out_is_not_counted_as_a_force():
    # four gammas, the read-out jumps 0 -> 1e-5 N at 150 -> 200 J/m2; the 200 J/m2 run at 2 % is
    # unsettled: without it the series is 0, 0, 1e-5 (at 300): still steep, 150 -> 300 J/m2
    rows = [row(FULL_PARAMS, g, 0.02, readout_force_N=(0.0 if g < 200 else 1e-5), readout_settled=True,
                sampled_peak_tensile_force_N=1e-4 * g) for g in (100.0, 150.0, 200.0, 300.0)]
    rows[2]["readout_settled"] = False
    assert ablation.readout_unsettled(rows[2]) and not ablation.readout_unsettled(rows[1])
    assert math.isnan(ablation.reported_force(rows[2])), "an unsettled read-out reports no force (NaN expected)"
    assert not ablation.readout_unsettled(row(FULL_PARAMS)), "a record without the flag is not unsettled"
    t = ablation.ablation_table(pd.DataFrame(rows), TARGETS_N).set_index("configuration").loc[ablation.FULL]
    assert t["unsettled_readouts"] == 1 and "read-out unsettled 1" in t["outcomes"], t["outcomes"]
    assert t["steep_gamma_readout"] == (150.0, 300.0), \
        "the steep change without the unsettled 200 J/m2 run: 150 -> 300 J/m2 expected, got %s" % (t["steep_gamma_readout"],)
    assert t["steepest_slope_largest"] == pytest.approx(1.0, rel=1e-12), "the largest saved sample keeps all four"
