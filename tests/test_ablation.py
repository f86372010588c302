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
    t = ablation.ablation_table(pd.DataFrame(rows)).set_index("configuration")
    clean, full = t.loc[ablation.CLEAN], t.loc[ablation.FULL]
    assert clean["dt_change_max_readout"] == pytest.approx(0.0, abs=1e-12), "clean: no dt dependence expected"
    assert clean["steepest_slope_readout"] == pytest.approx(1.0, rel=1e-12), "clean: slope 1 expected"
    assert not clean["steep_near_200_readout"] and not clean["micronewton_readout"]
    assert full["dt_change_max_readout"] == pytest.approx(0.5 / 1.5, rel=1e-12), \
        "full: |F(40 %) - F(1 %)| / F(40 %) = 1/3 expected"
    assert full["lower_at_small_dt_readout"] == 4, "the read-out is lower at 1 % for all four gammas"
    assert full["steepest_slope_readout"] == pytest.approx(math.log(10) / math.log(200 / 150), rel=1e-12)
    assert full["steep_near_200_readout"] and full["micronewton_readout"]
    assert (full["force_min_N_readout"], full["force_max_N_readout"]) == pytest.approx((1e-6, 1e-5), rel=1e-12)
    assert full["steepest_slope_largest"] == pytest.approx(1.0, rel=1e-12)
    assert not full["steep_near_200_largest"] and not full["micronewton_largest"]
    assert (full["dt_small_readout"], full["dt_large_readout"], full["dt_main"]) == (0.01, 0.4, 0.02)
    assert full["runs"] == 13 and "unstable 1" in full["outcomes"], full["outcomes"]
