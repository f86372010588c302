"""Sweep grids relative to the targets' analytic law parameters (analysis/config/sweep.py):
``{around_targets: [low, high, n]}`` is n points in geometric progression from ``low`` times the
smaller to ``high`` times the larger of the law parameters that reach F_vdW,1 and F_vdW,2.

The references are the template's own numbers (params/templates/powder.yaml: d_sv 20 um, C 450 Pa,
phi 35 deg, eps 0.55, A 8e-20 J, z0 4e-10 m, r = R = 10 um, E 5e7 Pa, nu 0.25), through the
closed forms of docs/physics.md#targets and #inverse written out here, and the values
``python -m analysis targets --params params/templates/powder.yaml`` prints (gamma 6.66737e-3
and 8.84194e-3 J/m2, k 378078 and 415380 J/m3).
"""
import math
import os

import numpy as np
import pytest

from analysis.config import params, sweep
from analysis.physics import targets

TEMPLATE = os.path.join(params.PARAMS_DIR, "templates", "powder.yaml")
R_M, E_PA, NU = 10e-6, 5e7, 0.25
R_EFF_M = R_M / 2.0                               # two equal spheres
E_EFF_PA = E_PA / (2.0 * (1.0 - NU ** 2))         # two equal materials
F1_N = targets.rumpf_molerus_force(450.0 / math.tan(math.radians(35.0)), 20e-6, 0.55)
F2_N = 8e-20 * 10e-6 / (12.0 * (4e-10) ** 2)       # eq (3): A r / (12 z0^2)


def _gamma(force_N, factor=3.0):
    return force_N / (factor * math.pi * R_EFF_M)


def _k(force_N):
    return (3.0 * force_N * E_EFF_PA ** 2 * R_EFF_M / (2.0 * math.pi ** 3 * R_M ** 3)) ** (1.0 / 3.0)


def _geometric(lo, hi, n):
    return [float("%.12g" % v) for v in np.geomspace(lo, hi, n)]


def _probe(tmp_path, grid, fixed="{simulation.law: jkr}"):
    """The template with one more sweep ``probe`` (set ``fixed``, grid ``grid``: YAML text)."""
    f = tmp_path / "probe.yaml"
    f.write_text("extends: %s\nsweeps:\n  probe:\n    set: %s\n    grid:\n%s\n"
                 % (TEMPLATE, fixed, "\n".join("      " + line for line in grid.splitlines())))
    return params.load(str(f))


def _grid(p, key):
    return sorted({r.overrides[key] for r in sweep.expand(p, names=["probe"])})


def test_the_hand_targets_are_the_template_targets():
    assert F2_N == pytest.approx(4.16667e-7, rel=1e-5), "eq (3) for A 8e-20 J, r 10 um, z0 4e-10 m: 4.16667e-7 N"
    p = params.load(TEMPLATE)
    got = sweep.target_parameters(p, "jkr.surface_energy_J_m2")
    want = [_gamma(F1_N), _gamma(F2_N)]
    assert got == pytest.approx(want, rel=1e-12) and got == pytest.approx([6.66737e-3, 8.84194e-3], rel=1e-5), \
        "expected gamma = F / (3 pi R*) = %s J/m2 (targets prints 6.66737e-3, 8.84194e-3), got %s" % (want, got)
    got = sweep.target_parameters(p, "linear.energy_density_J_m3")
    want = [_k(F1_N), _k(F2_N)]
    assert got == pytest.approx(want, rel=1e-12) and got == pytest.approx([378078, 415380], rel=1e-5), \
        "expected k = (3 F E*^2 R* / (2 pi^3 R^3))^(1/3) = %s J/m3 (targets prints 378078, 415380), got %s" % (want, got)


def test_the_template_grids_are_placed_around_its_targets():
    runs = sweep.expand(params.load(TEMPLATE))
    by_sweep = {}
    for r in runs:
        for name in r.sweeps:
            by_sweep.setdefault(name, set()).add(r.overrides.get("jkr.surface_energy_J_m2",
                                                                 r.overrides.get("linear.energy_density_J_m3")))
    want = {"jkr_surface_energy": _geometric(0.5 * _gamma(F1_N), 2.0 * _gamma(F2_N), 5),
            "jkr_time_step": _geometric(_gamma(F1_N), _gamma(F1_N), 1),
            "linear_energy_density": _geometric(0.5 * _k(F1_N), 2.0 * _k(F2_N), 5),
            "linear_time_step": _geometric(_k(F1_N), _k(F1_N), 1)}
    got = {name: sorted(values) for name, values in by_sweep.items()}
    assert got == want, "expected the template's law-parameter grids %s, got %s" % (want, got)
    assert want["jkr_surface_energy"][0] == pytest.approx(3.33369e-3, rel=1e-5) and \
        want["jkr_surface_energy"][-1] == pytest.approx(1.76839e-2, rel=1e-5), \
        "expected the JKR grid to span 0.5 x 6.66737e-3 = 3.33369e-3 to 2 x 8.84194e-3 = 1.76839e-2 J/m2"
    assert len(runs) == 28, "expected 5x2 + 4 + 5x2 + 4 = 28 runs in the template's sweeps, got %d" % len(runs)


def test_dmt_and_a_union_with_values(tmp_path):
    p = _probe(tmp_path, "dmt.surface_energy_J_m2: {around_targets: [1.0, 1.0, 1], values: [0.5]}",
               fixed="{simulation.law: dmt}")
    want = sorted([float("%.12g" % _gamma(F1_N, factor=4.0)), 0.5])
    got = _grid(p, "dmt.surface_energy_J_m2")
    assert got == want, "expected DMT's 4 pi gamma R* = F_vdW,1 (%g J/m2) and the value 0.5, got %s" % (want[0], got)


def test_the_centre_follows_the_sweeps_set(tmp_path):
    """A sweep that sets the particle radius to 20 um: gamma = F / (3 pi R*) with R* = 10 um (the
    targets depend on d_sv and r, not on the DEM radius), i.e. half the template's."""
    p = _probe(tmp_path, "jkr.surface_energy_J_m2: {around_targets: [1.0, 1.0, 1]}",
               fixed="{simulation.law: jkr, particle.radius_m: 20.0e-6}")
    want = [float("%.12g" % (F1_N / (3.0 * math.pi * 10e-6)))]
    got = _grid(p, "jkr.surface_energy_J_m2")
    assert got == want, "expected gamma %s at R* = 10 um (the sweep's set), got %s" % (want, got)


@pytest.mark.parametrize("key,spec,words", [
    ("simulation.dt_fraction", "[0.5, 2.0, 5]", ["simulation.dt_fraction", "only for a law parameter"]),
    ("jkr.surface_energy_J_m2", "[0.5, 2.0]", ["[0.5, 2.0]", "expected [low, high, n]"]),
    ("jkr.surface_energy_J_m2", "0.5", ["= 0.5:", "expected [low, high, n]"]),
    ("jkr.surface_energy_J_m2", "[half, 2.0, 5]", ["'half'", "expected [low, high, n]"]),
    ("jkr.surface_energy_J_m2", "[0.0, 2.0, 5]", ["low 0.0", "0 < low <= high"]),
    ("jkr.surface_energy_J_m2", "[2.0, 0.5, 5]", ["low 2.0, high 0.5", "0 < low <= high"]),
    ("jkr.surface_energy_J_m2", "[0.5, 2.0, 0]", ["got 0", "n must be a whole number >= 1"]),
    ("jkr.surface_energy_J_m2", "[0.5, 2.0, 2.5]", ["got 2.5", "n must be a whole number >= 1"]),
    ("jkr.surface_energy_J_m2", "[0.5, 2.0, true]", ["True", "expected [low, high, n]"]),
    ("jkr.surface_energy_J_m2", "[null, 2.0, 5]", ["[None, 2.0, 5]", "expected [low, high, n]"]),
    ("jkr.surface_energy_J_m2", "{low: 0.5}", ["{'low': 0.5}", "expected [low, high, n]"]),
])
def test_bad_around_targets_is_one_line_naming_the_value(tmp_path, key, spec, words):
    p = _probe(tmp_path, "%s: {around_targets: %s}" % (key, spec))
    with pytest.raises(params.ParamsError) as exc:
        sweep.expand(p, names=["probe"])
    lines = exc.value.lines
    assert len(lines) == 1, "expected one line, got %s" % lines
    for word in ["sweeps.probe.grid.%s.around_targets" % key] + words:
        assert word in lines[0], "expected %r in: %s" % (word, lines[0])


def test_a_target_of_zero_newtons_has_no_grid(tmp_path):
    p = _probe(tmp_path, "jkr.surface_energy_J_m2: {around_targets: [0.5, 2.0, 5]}",
               fixed="{simulation.law: jkr, material.cohesion_Pa: 0.0}")
    with pytest.raises(params.ParamsError) as exc:
        sweep.expand(p, names=["probe"])
    assert len(exc.value.lines) == 1 and "the targets' analytic values cannot be computed" in exc.value.lines[0] \
        and "target force must be a positive" in exc.value.lines[0], \
        "expected one line saying a 0 N target has no law parameter, got %s" % exc.value.lines


def test_validate_refuses_a_bad_grid(tmp_path, capsys):
    from analysis import cli
    p = _probe(tmp_path, "jkr.surface_energy_J_m2: {around_targets: [0.5, 2.0, -1]}")
    assert cli.main(["validate", p.path]) == 2, "expected exit 2 from validate on n = -1"
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "got -1" in err[0], "expected one 'Error: ...' line naming -1, got %s" % err
