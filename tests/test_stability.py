"""Stability and sampling accuracy of the pull-off run (analysis/numerics/stability.py, the
driver's guard), and the stability map's findings and report section (analysis/findings/stability.py,
analysis/report/stability_section.py).

Independent checks: the leapfrog's critical omega dt from the eigenvalues of its amplification
matrix (numpy), equilibria by plain bisection (tests/numerics.py), the curvature coefficients from the closed forms
(JKR kappa = 27/192 from u^3 = 3 on delta/delta_s = u^4 - 4u, F/F_s = u^6/3 - 2u^3; linear
cohesion kappa = 3/4 from F = a d^1.5 - b d).  The YADE cases run in ONE process
(yade_scripts/run_batch.py); the benchmark's code path once in --smoke mode (a few seconds).
Nothing here is timed.
"""
import math
import os
import subprocess

import numpy as np
import pytest

from analysis.physics import jkr
from analysis.physics import linear_cohesion
from analysis.numerics import stability
from analysis.findings import stability as stability_findings
from analysis.report import stability_section
from analysis.paths import ROOT
from numerics import bisect

BENCH = os.path.join(ROOT, "bench", "run_bench.py")


# --------------------------------------------------------------------------------------------
# linearised estimates (no YADE)
# --------------------------------------------------------------------------------------------
def _spectral_radius(Om, zeta):
    """Leapfrog (x_n, v_{n-1/2}) with the dashpot on v_{n-1/2}: v' = (1-C) v - Om^2 x/dt,
    x' = x + dt v'  (dt = 1)."""
    C = 2.0 * zeta * Om
    A = np.array([[1.0 - Om * Om, 1.0 - C], [-Om * Om, 1.0 - C]])
    return max(abs(np.linalg.eigvals(A)))


@pytest.mark.parametrize("zeta", [0.0, 0.1, 0.28, 0.5, 1.0])
def test_critical_omega_dt_matches_the_amplification_matrix(zeta):
    w = stability.critical_omega_dt(zeta)
    assert _spectral_radius(0.999 * w, zeta) <= 1.0 + 1e-9, "just below the limit the map must be stable"
    assert _spectral_radius(1.001 * w, zeta) > 1.0, "just above the limit the map must grow"
    if zeta == 0.0:
        assert w == pytest.approx(2.0, rel=1e-15)


def test_omega_max_two_spheres_is_the_largest_eigenvalue():
    m, kss, kt, kb = 1.3e-9, 325.0, 497.0, 410.0
    K = np.array([[kss + kt, -kss], [-kss, kss + kb]]) / m
    expected = math.sqrt(max(np.linalg.eigvalsh(K)))
    assert stability.omega_max(m, kss, kt, kb) == pytest.approx(expected, rel=1e-12)
    assert stability.omega_max(m, kss, kt) == pytest.approx(math.sqrt((kss + kt) / m), rel=1e-12)


@pytest.mark.parametrize("target_ratio", [-0.99, -0.5, 0.0, 1.0, 30.0])
def test_equilibrium_overlap_on_the_jkr_branch(target_ratio):
    c = jkr.JKRCurve(0.05, 1.333e8, 25e-6)
    ch = -c.overlap_at_force_minimum
    target = target_ratio * c.pulloff_force
    got = stability.equilibrium_overlap(c.force_of_overlap, c.overlap_at_force_minimum, target, ch)
    expected = bisect(lambda d: c.force_of_overlap(d) - target, c.overlap_at_force_minimum, 100 * ch)
    assert got == pytest.approx(expected, abs=1e-10 * ch)
    assert stability.equilibrium_overlap(c.force_of_overlap, c.overlap_at_force_minimum, -1.01 * c.pulloff_force, ch) \
        is None, "below the force minimum the branch cannot supply the force"


def test_curvature_coefficients_from_the_closed_forms():
    c = jkr.JKRCurve(0.05, 1.333e8, 25e-6)
    ch = -c.overlap_at_force_minimum
    k = stability.curvature_coefficient(c.force_of_overlap, c.overlap_at_force_minimum, ch, c.pulloff_force)
    assert k == pytest.approx(27.0 / 192.0, rel=1e-5), "JKR: kappa = 27/192"
    l = linear_cohesion.LinearCohesionCurve(2e5, 1.333e8, 25e-6, 50e-6)
    d = l.overlap_at_force_minimum
    k = stability.curvature_coefficient(l.force, d, d, -l.force_minimum)
    assert k == pytest.approx(0.75, rel=1e-5), "linear cohesion: kappa = 3/4"


@pytest.mark.parametrize("tol", [1e-3, 1e-6])
def test_peak_increment_gives_the_tolerance(tol):
    ch, kappa = 2e-8, 27.0 / 192.0
    h = stability.peak_increment(tol, stability.SMOOTH, ch, kappa)
    assert stability.sampling_error_bound(h, stability.SMOOTH, ch, kappa) == pytest.approx(tol, rel=1e-12)
    # and on the JKR curve itself: a sample h from delta_F misses F_c by about tol
    c = jkr.JKRCurve(0.05, 1.333e8, 25e-6)
    chj = -c.overlap_at_force_minimum
    hj = stability.peak_increment(tol, stability.SMOOTH, chj, kappa)
    miss = (c.force_of_overlap(c.overlap_at_force_minimum + hj) + c.pulloff_force) / c.pulloff_force
    assert miss == pytest.approx(tol, rel=0.05)
    h = stability.peak_increment(tol, stability.ENDPOINT, ch)
    assert stability.sampling_error_bound(h, stability.ENDPOINT, ch) == pytest.approx(tol, rel=1e-12)
    assert stability.peak_increment(tol, None, ch) is None


def _synthetic_rows():
    rows = []
    for g, lim in ((0.05, 2.5), (5.0, 1.2)):
        for dtf in (0.1, 1.0, 2.0, 3.0):
            out = "unstable" if dtf > lim else "pulled-off"
            rows.append({"map": "surface energy", "axis": "gamma", "axis_value": g, "law": "jkr", "protocol": "pulloff",
                         "dt_fraction": dtf, "outcome": out,
                         "status": stability_findings.classify(out, dtf, lim / 1.4), "outside_theory": False,
                         "relative_error": None if out == "unstable" else 1e-8, "sampling_error_bound": None,
                         "steps": 100, "wall_s": 1e-3, "preload_overlap_over_radius": 1e-3,
                         "lin_dtf_preload": lim / 1.4, "lin_dtf_peak": lim / 1.1, "lin_dtf_preload_undamped": lim / 1.1,
                         "zeta_preload": 0.3, "natural_time_over_dt_rayleigh": 1.5, "reason": ""})
    return rows


def test_limits_markdown_and_figure_from_a_map(tmp_path):
    rows = _synthetic_rows()
    limits = stability_findings.measured_limits(rows)
    by = {l["axis_value"]: l for l in limits}
    assert by[0.05]["stable_max_dtf"] == 2.0 and by[0.05]["unstable_min_dtf"] == 3.0
    assert by[0.05]["measured_dtf"] == pytest.approx(math.sqrt(6.0))
    assert by[5.0]["stable_max_dtf"] == 1.0 and by[5.0]["unstable_min_dtf"] == 2.0
    assert all(l["status"] == "bracketed" for l in limits)
    path = tmp_path / "map.csv"
    import csv
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(stability_findings.MAP_COLUMNS))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in stability_findings.MAP_COLUMNS})
    out = stability_section.write_fragment(str(path), str(tmp_path / "frag"))
    text = open(out["markdown"]).read()
    assert "Numerical stability" in text and "| surface energy |" in text
    assert "No unstable run reports a force (0 do)" in text
    assert os.path.getsize(out["figure"]) > 10000


# --------------------------------------------------------------------------------------------
# the guard in YADE: fires at known-unstable points, not at stable ones; no force when unstable
# --------------------------------------------------------------------------------------------
# (overrides, expected): 'linear' = rejected before running (dt above the linearised limit at the
# preload: 2.24 dt_R for the default JKR scene, 0.58 dt_R at gamma = 170), 'blowup' = the
# run-time guard (linearised guard off), 'stable' = pulled off to the tolerance.
GUARD_CASES = {
    "default_dtf5": ({"simulation.dt_fraction": 5.0}, "linear"),
    "default_dtf3": ({"simulation.dt_fraction": 3.0}, "linear"),
    "default_dtf10_guard_off": ({"simulation.dt_fraction": 10.0, "simulation.linear_stability_guard": "off"}, "blowup"),
    "g170_dtf1": ({"simulation.dt_fraction": 1.0, "jkr.surface_energy_J_m2": 170.0}, "linear"),
    "g170_dtf2_guard_off": ({"simulation.dt_fraction": 2.0, "jkr.surface_energy_J_m2": 170.0,
                             "simulation.linear_stability_guard": "off"}, "blowup"),
    "linear_dtf10_guard_off_seed": ({"simulation.dt_fraction": 10.0, "simulation.law": "linear",
                                     "simulation.protocol": "seed", "simulation.linear_stability_guard": "off"},
                                    "blowup"),
    "default_dtf0.2": ({"simulation.dt_fraction": 0.2}, "stable"),
    "default_dtf1": ({"simulation.dt_fraction": 1.0}, "stable"),
    "default_dtf2": ({"simulation.dt_fraction": 2.0}, "stable"),
    "g170_dtf0.3": ({"simulation.dt_fraction": 0.3, "jkr.surface_energy_J_m2": 170.0}, "stable"),
    "kinematic_dtf10": ({"simulation.dt_fraction": 10.0, "simulation.protocol": "kinematic"}, "stable"),
    "linear_dtf1": ({"simulation.dt_fraction": 1.0, "simulation.law": "linear"}, "stable"),
    "dmt_dtf1": ({"simulation.dt_fraction": 1.0, "simulation.law": "dmt"}, "stable"),
    "tol1e-4_dtf0.5": ({"simulation.dt_fraction": 0.5, "simulation.tolerance": 1e-4}, "stable"),
    "tol1e-7_dtf0.5": ({"simulation.dt_fraction": 0.5, "simulation.tolerance": 1e-7}, "stable"),
}


@pytest.fixture(scope="module")
def guard(tmp_path_factory, run_yade_batch):
    cases = {k: dict(v[0], **{"simulation.log_stride": 1000}) for k, v in GUARD_CASES.items()}
    return run_yade_batch(cases, tmp_path_factory.mktemp("guard_runs"), timeout=300).summaries


@pytest.mark.parametrize("case", [k for k, v in GUARD_CASES.items() if v[1] != "stable"])
def test_guard_fires_at_known_unstable_points(guard, case):
    s = guard[case]
    kind = GUARD_CASES[case][1]
    assert s["outcome"] == "unstable" and s["stable"] is False and s["exit_status"] == 3, (
        "%s: expected unstable, got %s (%s)" % (case, s["outcome"], s["outcome_reason"]))
    if kind == "linear":
        assert "linearised stability limit" in s["outcome_reason"] and s["steps"] == 0
        assert s["dt_s"] > s["linearised_dt_crit_s"]["preload"]
    else:
        assert "linearised" not in s["outcome_reason"] and s["steps"] > 0, s["outcome_reason"]


@pytest.mark.parametrize("case", [k for k, v in GUARD_CASES.items() if v[1] != "stable"])
def test_no_unstable_run_yields_a_force(guard, case):
    s = guard[case]
    for key in ("peak_tensile_force_N", "relative_error", "signed_relative_error", "peak_overlap_m",
                "peak_sampling_error_bound"):
        assert s[key] is None, "%s: an unstable run must not report %s, got %r" % (case, key, s[key])


@pytest.mark.parametrize("case", [k for k, v in GUARD_CASES.items() if v[1] == "stable"])
def test_guard_does_not_fire_at_stable_points(guard, case):
    s = guard[case]
    assert s["outcome"] == "pulled-off", "%s: expected pulled-off, got %s (%s)" % (case, s["outcome"],
                                                                                  s["outcome_reason"])
    tol = s["params"]["simulation.tolerance"]
    assert s["relative_error"] <= tol, "%s: error %.3g above the requested tolerance %g" % (
        case, s["relative_error"], tol)
    assert s["peak_sampling_error_bound"] <= 10 * tol, "%s: sampling bound %.3g" % (case, s["peak_sampling_error_bound"])
    if s["protocol"] == "kinematic":
        assert s["linearised_dt_crit_fraction"] is None, "kinematic integrates nothing: no stability limit"
    else:
        assert s["dt_s"] <= s["linearised_dt_crit_s"]["preload"]


def test_tolerance_sets_the_peak_increment(guard):
    lo, hi = guard["tol1e-4_dtf0.5"], guard["tol1e-7_dtf0.5"]
    # kappa (h/char)^2 = tol: ten times the increment for 1000 times the tolerance
    assert lo["peak_increment_target_m"] / hi["peak_increment_target_m"] == pytest.approx(math.sqrt(1e3), rel=1e-9)
    assert lo["plate_speed_at_peak_m_s"] > hi["plate_speed_at_peak_m_s"]
    assert hi["steps"] > lo["steps"], "a tighter tolerance costs steps (only near the peak)"


# --------------------------------------------------------------------------------------------
# the benchmark's code path (not its timings)
# --------------------------------------------------------------------------------------------
def test_bench_smoke(tmp_path, yade_exe):
    readme = open(os.path.join(ROOT, "README.md")).read()
    proc = subprocess.run(["/usr/bin/python3", BENCH, "--smoke", "--out", str(tmp_path)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    for name in ("grid.csv", "cheapest.csv", "pareto.png", "lean.csv", "stability_map.csv", "stability.md",
                 "stability_map.png", "bench_summary.json", "readme_block.md"):
        assert (tmp_path / name).exists(), "bench --smoke: expected %s" % name
    assert "cost per step" in proc.stdout and "cheapest setting" in proc.stdout
    block = (tmp_path / "readme_block.md").read_text()
    assert block.startswith("<!-- bench-table:begin -->") and block.rstrip().endswith("<!-- bench-table:end -->")
    assert open(os.path.join(ROOT, "README.md")).read() == readme, "--smoke must not touch the README"
