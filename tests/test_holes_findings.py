"""analysis.findings.holes on hand-made reduced tables (no YADE): the selection of the
non-adhesive-hole runs, the baseline and sensitivity split, the hanging-to-jammed threshold and
the four observations, each against the value the table was built to give."""
import math

import numpy as np
import pandas as pd
import pytest

from analysis.findings import holes

WEIGHT = 1.284e-8
TARGETS = (1.07e-6, 6.77e-6)


def _row(gamma, dt, outcome, force, settled=True, law="jkr", **params):
    p = {"simulation.protocol": "seed", "simulation.socket_adhesion": "off", "simulation.speed_schedule": "constant",
         "simulation.output_interval_s": 1e-5, "simulation.restitution": 0.5, "simulation.plate_travel_m": 5e-5,
         "simulation.plate_speed_m_s": 0.05, "particle.youngs_modulus_Pa": 2.5e8, "simulation.final_hold_s": 2e-3,
         "simulation.hole_radius_m": 2.5e-5, "simulation.socket_shape": "hole",
         "jkr.surface_energy_J_m2": gamma if law == "jkr" else None,
         "linear.energy_density_J_m3": gamma if law == "linear" else None}
    p.update(params)
    r = {"law": law, "dt_fraction": dt, "outcome": outcome, "readout_settled": settled,
         "readout_force_N": force if settled else None, "unsettled_readout_force_N": None if settled else force,
         "run_id": "%s-%g-%g-%s" % (law, gamma, dt, sorted(params.items())), "other_plate_contact_steps": 0}
    r.update({"param." + k: v for k, v in p.items()})
    return r


def _jammed_force(gamma):
    return 1e-3 * (gamma / 200.0) ** 1.5   # slope 1.5: not steep beyond the jump


def _table(extra=()):
    rows = []
    for dt in (0.01, 0.02, 0.4):
        for g in (100, 150, 170, 190, 200, 250, 300):
            if g < 200:
                rows.append(_row(g, dt, "lifted-off", WEIGHT))
            else:
                # the jammed force is 2 % higher at the largest step: smaller step, lower force
                rows.append(_row(g, dt, "jammed", _jammed_force(g) * (1.02 if dt == 0.4 else 1.0)))
    for dt in (0.01, 0.015, 0.02, 0.05, 0.1):
        rows.append(_row(170, dt, "lifted-off", WEIGHT * (1.0 if dt <= 0.02 else 1.5))) if dt not in (0.01, 0.02) \
            else None
    rows.append(_row(120, 0.02, "lifted-off", 0.0, settled=False))
    travel, e, adhesive = ({"simulation.plate_travel_m": 2e-6}, {"simulation.restitution": 0.9},
                           {"simulation.socket_adhesion": "on"})
    rows.append(_row(300, 0.02, "jammed", 5e-3, **travel))                  # a sensitivity run: travel
    rows.append(_row(300, 0.02, "jammed", 5e-3, **travel, **e))             # differs in two: neither
    rows.append(_row(300, 0.02, "pulled-off", 0.0, **adhesive))             # not the configuration
    rows += list(extra)
    return pd.DataFrame(rows)


def test_only_the_non_adhesive_hole_runs_are_selected_and_unsettled_read_outs_are_not_forces():
    runs = holes.holes_runs(_table())
    assert len(runs) == len(_table()) - 1, "expected every run but the adhesive-socket one, %d" % (len(_table()) - 1)
    moving = runs[runs["x"] == 120]
    assert len(moving) == 1 and math.isnan(moving["readout_N"].iloc[0]) and moving["unsettled_N"].iloc[0] == 0.0, \
        "the unsettled run: no read-out, its last force 0 kept as unsettled_N expected; got %s" % moving.to_dict("records")


def test_baseline_and_one_at_a_time_variants():
    base_runs, variants, base = holes.split_variants(holes.holes_runs(_table()))
    assert base["simulation.plate_travel_m"] == 5e-5, "the most common travel 5e-5 m is the assumed value"
    assert list(variants) == [("simulation.plate_travel_m", 2e-6)], \
        "one variant expected (travel 2e-6 m; the run differing in two unknowns is neither): %s" % list(variants)
    assert len(base_runs) == len(_table()) - 3, "every run at the assumed values is a baseline run"


def test_threshold_between_hanging_and_jammed():
    runs = holes.holes_runs(_table())
    base = holes.split_variants(runs)[0]
    th = holes.threshold(base[(base["law"] == "jkr") & np.isclose(base["dt_fraction"], 0.02)])
    assert th == {"hanging_max": 190.0, "jammed_min": 200.0}, "hanging up to 190, jammed from 200 expected: %s" % th


def test_observations_on_the_built_table():
    obs = holes.observations(holes.holes_runs(_table()), TARGETS)
    a = obs["fig2a"]
    assert (a["compared"], a["lower"], a["higher"], a["equal"]) == (7, 3, 0, 4) and a["shown"] is False, \
        "Fig 2a: 7 gammas compared, lower at the small step at the 3 jammed ones (2 %% > 1 %%), equal at 4, " \
        "not a majority: not shown expected; got %s" % a
    b = obs["fig2b"]
    assert b["converged_dt"] == 0.02 and b["next_dt"] == 0.05 and b["shown"] is True, \
        "Fig 2b: within 1 %% up to 2 %%, +50 %% at 5 %%: converged at 2 %%, shown expected; got %s" % b
    c = obs["fig3"]
    assert c["steep_gamma"] == (190.0, 200.0) and c["targets_inside"] and c["near_200"] and c["shown"] is True, \
        "Fig 3: the jump from m g (190) to 1e-3 N (200) holds both targets: shown expected; got %s" % c
    assert obs["fig4"]["shown"] is None, "no linear runs: Fig 4 not judged expected"


def test_fig4_converged_at_two_percent():
    extra = [_row(k, dt, "lifted-off", 1e-6 * (1.0 if dt <= 0.02 else 1.3), law="linear")
             for k in (1e5, 1e6) for dt in (0.01, 0.02, 0.05, 0.4)]
    d = holes.observations(holes.holes_runs(_table(extra)), TARGETS)["fig4"]
    assert d["shown"] is True and d["converged_dt_min"] == 0.02 and len(d["depends_at"]) == 2, \
        "linear: +30 %% from 5 %% at both densities, converged at 2 %%: shown expected; got %s" % d


def test_convergence_step_reports_the_first_step_outside_the_tolerance():
    c = holes.convergence_step({0.01: 1.0, 0.02: 1.005, 0.05: 1.2, 0.1: 1.0})
    assert c["converged_dt"] == 0.02 and c["next_dt"] == 0.05 and c["next_change"] == pytest.approx(0.2 / 1.2), \
        "within 1 %% to 2 %%, then 0.2/1.2 at 5 %% expected; got %s" % c


def test_an_unsettled_read_out_is_replaced_by_its_longer_hold_twin():
    """120 J/m2 at 2 %: unsettled at the assumed 2e-3 s hold, settled at m g with 2e-2 s: the
    observations use the twin (hold_s 2e-2), every other row keeps the assumed hold."""
    long = [_row(120, 0.02, "lifted-off", WEIGHT, **{"simulation.final_hold_s": 2e-2})]
    merged = holes.with_long_holds(holes.holes_runs(_table(long)))
    r = merged[(merged["x"] == 120) & np.isclose(merged["dt_fraction"], 0.02)]
    assert len(r) == 1 and bool(r["settled"].iloc[0]) and r["readout_N"].iloc[0] == WEIGHT \
        and r["hold_s"].iloc[0] == 2e-2, "the 2e-2 s twin's settled m g = %g N expected; got %s" % (
            WEIGHT, r.to_dict("records"))
    assert set(merged[merged["x"] != 120]["hold_s"]) == {2e-3}, "the other rows keep the 2e-3 s hold"


def test_the_report_section_words_the_verdicts_of_the_built_table():
    from analysis.config import params as params_mod
    from analysis.report import holes_section
    p = params_mod.load(profile="paper_holes")
    text = "\n".join(holes_section.section(_table(), p))
    assert "## The paper's set-up, whole" in text, "the section's heading expected"
    fig3 = [l for l in text.splitlines() if l.startswith("- **Fig 3")]
    assert fig3 and "**shown**" in fig3[0] and "lie inside" in fig3[0], \
        "Fig 3 shown, the targets inside the jump from m g to 1e-3 N expected; got %s" % fig3
    fig2a = [l for l in text.splitlines() if l.startswith("- **Fig 2a")]
    assert fig2a and "**not shown**" in fig2a[0], "Fig 2a not shown (3 of 7 lower) expected; got %s" % fig2a
    assert holes_section.section(_table().assign(**{"param.simulation.protocol": "pulloff"}), p) == [], \
        "no run of the configuration: no section expected"
