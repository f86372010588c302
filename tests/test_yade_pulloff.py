"""Tests of the YADE pull-off scene (yade_scripts/): YADE runs as a subprocess.

Most cases run in ONE YADE process (yade_scripts/run_batch.py, a module fixture) to keep the
file short (~30 s on two cores); the command-line behaviour (result line, exit status, bad
input, --help, yade-batch tables) goes through the real ``yade -n yade_scripts/pulloff.py``.

Expected values are computed here from the closed forms, written out independently of
analysis/ (docs/physics.md):
  JKR   F_c = 3 pi gamma R*,  R* = R/2 for two equal spheres;
  linear cohesion  F(d) = (4/3) E* sqrt(R*) d^1.5 - 2 pi k R d,
        F_min = (2/3) pi^3 k^3 R^3 / (E*^2 R*) if the largest overlap reached d* =
        (pi k R / (E* sqrt R*))^2, else |F(d_max)|;
  DMT   4 pi gamma R*, R* = R/2 (YADE's sphere-sphere geometry); 2R/3 on a facet.
The JKR log check solves eq (5) for the contact radius by bisection (tests/numerics.py), then eq (4).
Tolerances are stated at each assertion; failure messages give the expected value.
"""
import json
import math
import os
import subprocess

import numpy as np
import pytest

from analysis.paths import ROOT
from numerics import bisect

PULLOFF = os.path.join(ROOT, "yade_scripts", "pulloff.py")

pytestmark = pytest.mark.yade

TOL = 1e-4  # the issue's acceptance: simulated peak vs analytic reference, relative

# Default material (params/default.yaml): E = 2.5e8 Pa, nu = 0.25 -> E* = E / (2 (1 - nu^2)).
R0, E0, NU = 50e-6, 2.5e8, 0.25

# Three points spread over gamma, R and E (plates get the particle's E).
JKR_POINTS = {
    "p0": {"jkr.surface_energy_J_m2": 0.05},
    "p1": {"jkr.surface_energy_J_m2": 0.005, "particle.radius_m": 20e-6,
           "particle.youngs_modulus_Pa": 1e9, "plate.youngs_modulus_Pa": 1e9},
    "p2": {"jkr.surface_energy_J_m2": 1.0, "particle.radius_m": 200e-6,
           "particle.youngs_modulus_Pa": 5e7, "plate.youngs_modulus_Pa": 5e7},
}
BREAKOFFS = ("edem", "force-minimum", "turning-point")


def _cases():
    cases = {}
    for name, point in JKR_POINTS.items():
        for b in BREAKOFFS:
            for proto in ("kinematic", "pulloff"):
                o = dict(point, **{"simulation.law": "jkr", "simulation.protocol": proto, "jkr.breakoff": b})
                cases["jkr_%s_%s_%s" % (name, b, proto)] = o
    for b in BREAKOFFS:
        cases["jkr_p0_%s_seed" % b] = {"simulation.law": "jkr", "simulation.protocol": "seed", "jkr.breakoff": b}
    for proto in ("kinematic", "pulloff"):
        cases["linear_full_%s" % proto] = {"simulation.law": "linear", "simulation.protocol": proto}
        cases["linear_k5e5_%s" % proto] = {"simulation.law": "linear", "simulation.protocol": proto,
                                           "linear.energy_density_J_m3": 5e5}
        cases["linear_limited_%s" % proto] = {"simulation.law": "linear", "simulation.protocol": proto,
                                              "simulation.preload_value": 0.5}
    cases["linear_full_seed"] = {"simulation.law": "linear", "simulation.protocol": "seed"}
    for proto in ("kinematic", "pulloff", "seed"):
        cases["dmt_%s" % proto] = {"simulation.law": "dmt", "simulation.protocol": proto}
    cases["dmt_g0.2_R1e-4_pulloff"] = {"simulation.law": "dmt", "dmt.surface_energy_J_m2": 0.2,
                                       "particle.radius_m": 100e-6}
    cases["hertz_kinematic"] = {"simulation.law": "hertz", "simulation.protocol": "kinematic"}
    cases["jkr_stride100"] = {"simulation.log_stride": 100}
    cases["jkr_weak_plate"] = {"jkr.plate_surface_energy_J_m2": 0.01}
    cases["jkr_max_steps"] = {"simulation.max_steps": 100}
    return cases


CASES = _cases()


@pytest.fixture(scope="module")
def batch(tmp_path_factory, run_yade_batch):
    """All CASES in one YADE process; returns {run_id: summary dict} (read from the files)."""
    done = run_yade_batch(CASES, tmp_path_factory.mktemp("yade_runs"))
    assert list(done.results) == list(CASES), "expected one RUN-RESULT line per case, in order"
    return dict(done.summaries, _dir=done.dir)


def _log(batch, rid):
    """The CSV log of a run as a dict of numpy columns."""
    s = batch[rid]
    path = os.path.join(batch["_dir"], s["log"])
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def _eff_modulus(E, nu=NU):
    return E / (2.0 * (1.0 - nu * nu))


def _check_peak(s, expected, what, tol=TOL):
    peak = s["peak_tensile_force_N"]
    assert s["outcome"] == "pulled-off", "%s: expected outcome pulled-off, got %s (%s)" % (
        what, s["outcome"], s.get("outcome_reason"))
    assert peak is not None, "%s: expected a peak tensile force of %.10g N, got null" % (what, expected)
    rel = abs(peak - expected) / expected
    assert rel < tol, ("%s: expected peak tensile force %.10g N within %g relative, got %.10g N (rel. error %.3g)"
                       % (what, expected, tol, peak, rel))
    assert s["reference_force_N"] == pytest.approx(expected, rel=1e-12), (
        "%s: summary reference %.10g N, expected %.10g N" % (what, s["reference_force_N"], expected))
    assert s["relative_error"] == pytest.approx(rel, rel=1e-6, abs=1e-15)


# --------------------------------------------------------------------------------------------
# JKR: peak = 3 pi gamma R* at dt = 0.2 dt_R, every break-off convention, kinematic + pulloff
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("point", list(JKR_POINTS))
@pytest.mark.parametrize("breakoff", BREAKOFFS)
@pytest.mark.parametrize("protocol", ["kinematic", "pulloff"])
def test_jkr_peak_is_3_pi_gamma_Rstar(batch, point, breakoff, protocol):
    s = batch["jkr_%s_%s_%s" % (point, breakoff, protocol)]
    p = s["params"]
    gamma, R = p["jkr.surface_energy_J_m2"], p["particle.radius_m"]
    expected = 3.0 * math.pi * gamma * (R / 2.0)
    assert s["dt_fraction"] == pytest.approx(0.2, rel=1e-12)
    _check_peak(s, expected, "jkr %s %s %s" % (point, breakoff, protocol))
    # The peak sits at the force minimum delta_F = -0.5 (1.5)^(1/3) R*^(1/3) (pi gamma / E*)^(2/3).
    Es = _eff_modulus(p["particle.youngs_modulus_Pa"])
    dF = -0.5 * 1.5 ** (1 / 3) * (R / 2) ** (1 / 3) * (math.pi * gamma / Es) ** (2 / 3)
    assert s["peak_overlap_m"] == pytest.approx(dF, rel=2e-2), (
        "peak overlap: expected delta_F = %.6g m, got %.6g m" % (dF, s["peak_overlap_m"]))


@pytest.mark.parametrize("breakoff", BREAKOFFS)
def test_jkr_seed_protocol(batch, breakoff):
    s = batch["jkr_p0_%s_seed" % breakoff]
    expected = 3.0 * math.pi * 0.05 * (R0 / 2.0)
    _check_peak(s, expected, "jkr seed %s" % breakoff)
    assert s["gravity_on"] is True, "seed: expected gravity on"


def test_jkr_breaks_off_at_the_convention(batch):
    # Break-off overlaps (docs/physics.md): force-minimum at delta_F, turning-point at delta_min,
    # edem at delta_c just above delta_min; the kinematic run is displacement controlled.
    Es, Rs, g = _eff_modulus(E0), R0 / 2, 0.05
    d_F = -0.5 * 1.5 ** (1 / 3) * Rs ** (1 / 3) * (math.pi * g / Es) ** (2 / 3)
    d_min = -0.75 * (4 * math.pi ** 2 * g ** 2 * Rs / Es ** 2) ** (1 / 3)
    step = batch["jkr_p0_edem_kinematic"]["plate_speed_m_s"] * batch["jkr_p0_edem_kinematic"]["dt_s"]
    got = {b: batch["jkr_p0_%s_kinematic" % b]["break_overlap_m"] for b in BREAKOFFS}
    assert got["force-minimum"] == pytest.approx(d_F, abs=2 * step), "expected break at delta_F = %.6g m" % d_F
    assert got["turning-point"] == pytest.approx(d_min, abs=2 * step), "expected break at delta_min = %.6g m" % d_min
    assert d_min < got["edem"] < d_F, "edem break-off: expected between %.6g and %.6g m, got %r" % (d_min, d_F, got)


# --------------------------------------------------------------------------------------------
# Linear cohesion: F_min, and the preload-limited value
# --------------------------------------------------------------------------------------------
def _linear_expected(s):
    p = s["params"]
    k, R = p["linear.energy_density_J_m3"], p["particle.radius_m"]
    Es, Rs = _eff_modulus(p["particle.youngs_modulus_Pa"]), R / 2
    d_star = (math.pi * k * R / (Es * math.sqrt(Rs))) ** 2
    d_max = s["max_overlap_m"]
    if d_max >= d_star:
        return (2.0 / 3.0) * math.pi ** 3 * k ** 3 * R ** 3 / (Es ** 2 * Rs), d_star, d_max
    return -((4.0 / 3.0) * Es * math.sqrt(Rs) * d_max ** 1.5 - 2 * math.pi * k * R * d_max), d_star, d_max


@pytest.mark.parametrize("case", ["linear_full_kinematic", "linear_full_pulloff", "linear_full_seed",
                                  "linear_k5e5_kinematic", "linear_k5e5_pulloff"])
def test_linear_force_minimum(batch, case):
    s = batch[case]
    expected, d_star, d_max = _linear_expected(s)
    assert d_max >= d_star, "%s: expected the preload to pass delta* = %.4g m, got %.4g m" % (case, d_star, d_max)
    assert s["preload_limited"] is False
    _check_peak(s, expected, case)


@pytest.mark.parametrize("case", ["linear_limited_kinematic", "linear_limited_pulloff"])
def test_linear_preload_limited(batch, case):
    s = batch[case]
    expected, d_star, d_max = _linear_expected(s)
    assert d_max < d_star, "%s: expected a largest overlap below delta* = %.4g m, got %.4g m" % (case, d_star, d_max)
    assert s["preload_limited"] is True
    if case.endswith("kinematic"):
        # Kinematic: the preload overlap 0.5 delta* is met to about one step.
        assert d_max == pytest.approx(0.5 * d_star, rel=2e-3), "expected d_max = %.6g m" % (0.5 * d_star)
    full = (2.0 / 3.0) * math.pi ** 3 * 2e5 ** 3 * R0 ** 3 / (_eff_modulus(E0) ** 2 * (R0 / 2))
    assert expected < full, "preload-limited force %.6g N should be below F_min %.6g N" % (expected, full)
    _check_peak(s, expected, case)


# --------------------------------------------------------------------------------------------
# DMT baseline (YADE's own law) and Hertz
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["dmt_kinematic", "dmt_pulloff", "dmt_seed", "dmt_g0.2_R1e-4_pulloff"])
def test_dmt_pulloff_4_pi_gamma_Rstar(batch, case):
    s = batch[case]
    p = s["params"]
    gamma, R = p["dmt.surface_energy_J_m2"], p["particle.radius_m"]
    expected = 4.0 * math.pi * gamma * (R / 2.0)
    _check_peak(s, expected, case)
    # The plate contacts: YADE's facet geometry has refR1 = 2R, so R* = 2R/3 there, and the
    # auto plate gamma makes them plate_strength_factor (2) times stronger.
    assert s["plate_effective_radius_m"] == pytest.approx(2 * R / 3, rel=1e-12)
    assert s["plate_reference_force_N"] == pytest.approx(2 * expected, rel=1e-12)
    assert s["plate_parameter"] == pytest.approx(2 * expected / (4 * math.pi * 2 * R / 3), rel=1e-12)
    assert "InteractionLoop" in s["scene"]["engines"], "dmt must run YADE's interaction loop"


def test_dmt_yade_force_matches_curve(batch):
    # YADE's normal force against DMT's F = (4/3) E* sqrt(R*) d^1.5 - 4 pi gamma R* (d > 0),
    # at every step (tracked by the driver) and at every logged row (here).
    s = batch["dmt_pulloff"]
    assert s["curve_max_relative_deviation"] < 1e-9, "expected YADE = analytic DMT curve to 1e-9"
    log = _log(batch, "dmt_pulloff")
    on = log["contact"] == 1
    d = log["overlap_m"][on]
    Es, Rs = _eff_modulus(E0), R0 / 2
    expected = (4 / 3) * Es * math.sqrt(Rs) * d ** 1.5 - 4 * math.pi * 0.05 * Rs
    err = np.max(np.abs(log["normal_force_N"][on] - expected)) / (4 * math.pi * 0.05 * Rs)
    assert err < 1e-9, "DMT log vs analytic curve: expected deviation < 1e-9 F, got %.3g" % err


def test_hertz_has_no_tensile_force(batch):
    s = batch["hertz_kinematic"]
    assert s["outcome"] == "pulled-off"
    assert s["peak_tensile_force_N"] == 0.0, "hertz: expected a peak tensile force of 0 N"
    assert s["reference_force_N"] == 0.0 and s["relative_error"] is None


# --------------------------------------------------------------------------------------------
# The log: force-overlap curve point by point; peak tracked at every step
# --------------------------------------------------------------------------------------------
def _jkr_force_of_overlap(d, gamma, Es, Rs):
    """Stable JKR branch: solve eq (5) d = a^2/R* - sqrt(4 pi gamma a / E*) for a >= a_t (the
    turning point, where d is smallest) by bisection (tests/numerics.py), then eq (4)."""
    a_t = (math.pi * gamma * Rs ** 2 / (4 * Es)) ** (1 / 3)

    def contact_radius(delta):
        def residual(a):
            return a * a / Rs - math.sqrt(4 * math.pi * gamma * a / Es) - delta
        return bisect(residual, a_t, 10 * a_t + 2 * math.sqrt(Rs * abs(delta)))
    a = np.array([contact_radius(float(x)) for x in d])
    return 4 * Es * a ** 3 / (3 * Rs) - 4 * np.sqrt(math.pi * gamma * Es) * a ** 1.5


@pytest.mark.parametrize("case", ["jkr_p0_edem_pulloff", "jkr_p2_turning-point_kinematic", "jkr_p0_force-minimum_seed"])
def test_jkr_log_matches_curve_point_by_point(batch, case):
    s = batch[case]
    p = s["params"]
    gamma, R = p["jkr.surface_energy_J_m2"], p["particle.radius_m"]
    Es, Rs = _eff_modulus(p["particle.youngs_modulus_Pa"]), R / 2
    Fc = 3 * math.pi * gamma * Rs
    log = _log(batch, case)
    on = log["contact"] == 1
    assert on.sum() > 100, "expected many logged in-contact rows, got %d" % on.sum()
    expected = _jkr_force_of_overlap(log["overlap_m"][on], gamma, Es, Rs)
    err = np.max(np.abs(log["normal_force_N"][on] - expected)) / Fc
    assert err < 1e-9, "%s: JKR log vs eqs (4)-(5): expected deviation < 1e-9 F_c, got %.3g" % (case, err)
    assert np.all(log["normal_force_N"][~on] == 0.0), "out of contact the force must be 0"
    # Hysteresis: no force on approach at negative overlap; tensile in contact at negative overlap.
    approach = (log["phase"] == 0) & (log["overlap_m"] < 0)
    assert approach.any() and np.all(log["contact"][approach] == 0), "approach at d < 0: expected no contact"
    assert np.any(on & (log["overlap_m"] < 0)), "expected unloading in contact into negative overlap"
    assert np.all(np.diff(log["phase"]) >= 0), "plate phases must go approach -> brake -> hold -> retract"


@pytest.mark.parametrize("case", ["linear_full_pulloff", "linear_limited_kinematic"])
def test_linear_log_matches_curve_point_by_point(batch, case):
    s = batch[case]
    p = s["params"]
    k = p["linear.energy_density_J_m3"]
    Es, Rs = _eff_modulus(E0), R0 / 2
    log = _log(batch, case)
    d = log["overlap_m"]
    expected = np.where(d > 0, (4 / 3) * Es * math.sqrt(Rs) * np.maximum(d, 0) ** 1.5 - 2 * math.pi * k * R0 * d, 0.0)
    err = np.max(np.abs(log["normal_force_N"] - expected)) / s["reference_force_N"]
    assert err < 1e-9, "%s: linear log vs eqs (9)-(10): expected deviation < 1e-9, got %.3g" % (case, err)
    assert np.all((log["contact"] == 1) == (d > 0))


def test_peak_is_tracked_at_every_step(batch):
    s = batch["jkr_stride100"]
    log = _log(batch, "jkr_stride100")
    expected = 3.0 * math.pi * 0.05 * (R0 / 2.0)
    _check_peak(s, expected, "log_stride 100")
    assert s["peak_tensile_force_N"] >= np.max(-log["normal_force_N"]), "peak below a logged force"
    assert len(log["step"]) <= s["steps"] // 100 + 1
    # The logged rows miss the force minimum; the every-step tracking does not.
    logged = np.max(-log["normal_force_N"])
    assert logged < s["peak_tensile_force_N"]


def test_plate_contact_breaking_first_is_reported(batch):
    # Plate gamma 0.01 J/m2 on R* = R: 3 pi 0.01 R = 4.7e-6 N < sphere-sphere 1.18e-5 N.
    s = batch["jkr_weak_plate"]
    assert s["outcome"] == "plate-broke-first", "weak plate: expected plate-broke-first, got %s" % s["outcome"]
    assert s["plate_reference_force_N"] == pytest.approx(3 * math.pi * 0.01 * R0, rel=1e-12)
    assert s["exit_status"] == 0


def test_max_steps_cap(batch):
    s = batch["jkr_max_steps"]
    assert s["outcome"] == "max-steps" and s["steps"] == 100, "expected outcome max-steps after 100 steps"
    assert s["exit_status"] == 4


def test_summary_fields(batch):
    s = batch["jkr_p0_edem_pulloff"]
    for key in ("law", "protocol", "outcome", "stable", "peak_tensile_force_N", "peak_overlap_m",
                "reference_force_N", "relative_error", "effective_radius_m", "effective_modulus_Pa",
                "surface_energy_J_m2", "dt_s", "dt_rayleigh_s", "dt_fraction", "steps", "wall_time_s",
                "yade_version", "params", "log"):
        assert key in s, "summary: expected key %r" % key
    assert s["effective_radius_m"] == pytest.approx(R0 / 2) and s["effective_modulus_Pa"] == pytest.approx(_eff_modulus(E0))
    # Rayleigh step, eq (11): pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
    G = E0 / (2 * (1 + NU))
    dtR = math.pi * R0 * math.sqrt(2500.0 / G) / (0.1631 * NU + 0.8766)
    assert s["dt_rayleigh_s"] == pytest.approx(dtR, rel=1e-12), "expected dt_R = %.8g s" % dtR
    assert s["dt_s"] == pytest.approx(0.2 * dtR, rel=1e-12)
    assert s["params"]["simulation.max_steps"] == 2_000_000, "params must hold the resolved defaults"
    assert s["yade_version"] == "2023.02a"
    leftovers = [f for f in os.listdir(batch["_dir"]) if ".tmp" in f]
    assert not leftovers, "temporary files left behind: %s" % leftovers


# --------------------------------------------------------------------------------------------
# The real command line
# --------------------------------------------------------------------------------------------
def _result_line(proc):
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    assert len(lines) == 1, "expected exactly one RESULT line, got:\n%s\n%s" % (proc.stdout, proc.stderr)
    return dict(item.split("=", 1) for item in lines[0].split()[1:])


def test_cli_default_jkr_run_without_x(tmp_path, run_pulloff):
    out = tmp_path / "runs"
    proc = run_pulloff(["--law", "jkr", "--out", str(out)], exit_after=False)
    assert proc.returncode == 0, "expected exit 0, got %d:\n%s" % (proc.returncode, proc.stderr[-2000:])
    res = _result_line(proc)
    for key in ("outcome", "peak_tensile_force_N", "reference_force_N", "relative_error", "steps", "wall_time_s"):
        assert key in res, "result line: expected %s" % key
    assert res["outcome"] == "pulled-off"
    expected = 3 * math.pi * 0.05 * R0 / 2
    assert float(res["peak_tensile_force_N"]) == pytest.approx(expected, rel=TOL), "expected %.8g N" % expected
    names = sorted(os.listdir(out))
    assert len(names) == 2 and names[0].endswith(".csv") and names[1].endswith(".json"), names
    assert names[0].startswith("jkr_pulloff_g0.05_edem_") and "dtf0.2" in names[0], (
        "file names built from the parameters, got %s" % names)
    s = json.loads((out / names[1]).read_text())
    assert s["log"] == names[0] and s["outcome"] == "pulled-off"
    header = (out / names[0]).read_text().splitlines()[0].split(",")
    for col in ("time_s", "step", "plate_z_m", "plate_velocity_m_s", "upper_z_m", "lower_z_m", "overlap_m",
                "normal_force_N", "top_plate_force_N", "contact", "contact_radius_m"):
        assert col in header, "log: expected column %s" % col


def test_cli_unstable_time_step(tmp_path, run_pulloff):
    out = tmp_path / "runs"
    proc = run_pulloff(["--law", "jkr", "--protocol", "pulloff", "--dt-fraction", "5", "--out", str(out),
                        "--run-id", "unstable"])
    assert proc.returncode == 3, "dt_fraction 5: expected exit status 3 (unstable), got %d" % proc.returncode
    res = _result_line(proc)
    assert res["outcome"] == "unstable"
    assert res["peak_tensile_force_N"] == "null" and res["relative_error"] == "null"
    s = json.loads((out / "unstable.json").read_text())
    assert s["outcome"] == "unstable" and s["stable"] is False
    assert s["peak_tensile_force_N"] is None and s["relative_error"] is None, "no force from an unstable run"


# every bad option is tested on options.parse alone (tests/test_options_validity_schedule.py, no
# YADE); here one of each kind (an argparse error, a parameter value) end to end: exit 2 and the line
@pytest.mark.parametrize("args, needle", [
    (["--law", "foo"], "foo"),
    (["--set", "jkr.surface_energy_J_m2=-1"], "jkr.surface_energy_J_m2"),
])
def test_cli_bad_input(tmp_path, args, needle, run_pulloff):
    out = tmp_path / "runs"
    proc = run_pulloff(args + ["--out", str(out)])
    assert proc.returncode == 2, "%s: expected exit 2, got %d" % (args, proc.returncode)
    errors = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.startswith("Error:")]
    assert len(errors) == 1, "expected one 'Error:' line, got %r" % errors
    assert needle in errors[0], "the error line should name %r: %s" % (needle, errors[0])
    assert not out.exists(), "nothing may be written on bad input"
    assert "RESULT" not in proc.stdout


def test_cli_help(run_pulloff):
    proc = run_pulloff(["--help"], exit_after=False)
    assert proc.returncode == 0, "--help: expected exit 0, got %d" % proc.returncode
    for opt in ("--params", "--law", "--protocol", "--dt-fraction", "--dt", "--set", "--out"):
        assert opt in proc.stdout, "--help should list %s" % opt


def test_yade_batch_table(tmp_path, yade_batch_exe):
    out = tmp_path / "runs"
    table = tmp_path / "runs.table"
    # Columns are the option names; 'set' holds KEY=VALUE pairs joined by ';'.
    table.write_text("description law protocol dt_fraction out set\n"
                     "tbl_linear_kin 'linear' kinematic 0.25 %s simulation.log_stride=100;linear.energy_density_J_m3=3e5\n"
                     % out)
    proc = subprocess.run([yade_batch_exe, "-j", "1", "--log", str(tmp_path / "@.log"), str(table), PULLOFF],
                          cwd=ROOT, capture_output=True, text=True, timeout=180,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, "yade-batch: expected exit 0, got %d\n%s" % (proc.returncode, proc.stdout[-2000:])
    s = json.loads((out / "tbl_linear_kin.json").read_text())
    assert (s["law"], s["protocol"], s["dt_fraction"]) == ("linear", "kinematic", pytest.approx(0.25))
    assert s["params"]["simulation.log_stride"] == 100 and s["energy_density_J_m3"] == 3e5
    k, Es, Rs = 3e5, _eff_modulus(E0), R0 / 2
    expected = (2 / 3) * math.pi ** 3 * k ** 3 * R0 ** 3 / (Es ** 2 * Rs)
    _check_peak(s, expected, "yade-batch linear")
