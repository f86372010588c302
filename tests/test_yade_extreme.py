"""Extreme materials (issue 11): every input runs correctly, is flagged, or is refused with a reason.

All cases run in ONE YADE process (yade_scripts/run_batch.py, a module fixture, ~10 s).  The
materials span the corners of the issue's range: E 1e6-1e11 Pa, R 1 um - 1 mm, gamma 1e-4 -
500 J/m2 (JKR with the three break-offs, DMT), k 1e4 - 1e8 J/m3 (linear cohesion), dt 0.01 -
5 Rayleigh steps, density 300-8000 kg/m3, nu 0.1-0.45; with the issue's two examples.

Each case names the outcomes it may end with, predicted here from closed forms written out
independently of analysis/ (docs/physics.md):
  E* = E / (2 (1 - nu^2)) and R* = R/2 for the two equal spheres;
  JKR   pull-off 3 pi gamma R*; characteristic overlap |delta_F| = 0.5 (1.5)^(1/3) R*^(1/3)
        (pi gamma / E*)^(2/3); the contact radius a at an overlap solves eq (5),
        delta = a^2/R* - sqrt(4 pi gamma a / E*), on its stable branch a > a_t = (pi gamma R*^2 /
        (4 E*))^(1/3) (bisection, tests/numerics.py); a weightless sphere sits on a JKR plate
        (R* = R, gamma_p = 2 gamma R/2 / R, E*_p of sphere and plate) at zero force, a^3 = 9 pi
        gamma_p R^2 / E*_p, delta = a^2 / (3 R);
  DMT   pull-off 4 pi gamma R*; characteristic overlap the Hertz overlap of that force,
        (3 F / (4 E* sqrt R*))^(2/3);
  linear cohesion  F_min = (2/3) pi^3 k^3 R^3 / (E*^2 R*) at delta* = (pi k R / (E* sqrt R*))^2
        (else |F(d_max)| below delta*), characteristic overlap delta*;
  the preload is 3 characteristic overlaps (params/default.yaml); the plates are 2x stronger
  (simulation.plate_strength_factor), so a plate carries at most twice the pull-off.
Predictions:
  - preload 3 |delta_char| above 0.75 R, the JKR contact radius there above 0.9 R, or (gravity
    off) the JKR seat on the top plate above 0.75 R: ``outside-validity``, naming that criterion
    (docs/physics.md#validity);
  - weight above twice the pull-off (the plate cannot carry its sphere: legitimately run):
    ``plate-broke-first`` (the plate contact breaks with the sphere-sphere contact holding), or
    ``unstable`` with no force where the falling sphere's kinetic energy trips the guard (weight
    1e10 times the pull-off: the run cannot resolve that force);
  - dt at 5 dt_R: ``unstable`` with no force (the linearised guard refuses it), or a pull-off
    within the tolerance if the leapfrog happens to be stable there;
  - otherwise ``pulled-off`` within 1e-4 of the closed form.
Never ``error``; the batch exits 0.  Failure messages state the case and what was expected.
"""
import json
import math
import os
import shutil
import subprocess
import textwrap

import pytest

from analysis.paths import ROOT
from numerics import bisect

pytestmark = pytest.mark.yade

TOL = 1e-4            # the acceptance: simulated peak vs analytic reference, relative
OVERLAP_LIMIT = 0.75  # docs/physics.md#validity: largest overlap over R
RADIUS_LIMIT = 0.9    # docs/physics.md#validity: largest JKR contact radius over R
PRELOAD_RATIO = 3.0   # params/default.yaml simulation.preload_value (characteristic overlaps)
PLATE_FACTOR = 2.0    # params/default.yaml simulation.plate_strength_factor
G = 9.81


def _m(law, E, R, par, dtf=0.2, rho=2500.0, nu=0.25, breakoff=None, plate_E=None, protocol="pulloff"):
    o = {"simulation.law": law, "simulation.protocol": protocol, "particle.youngs_modulus_Pa": E,
         "plate.youngs_modulus_Pa": E if plate_E is None else plate_E, "particle.radius_m": R,
         "particle.density_kg_m3": rho, "particle.poisson_ratio": nu, "simulation.dt_fraction": dtf,
         "simulation.log_stride": 10 ** 9}
    o["linear.energy_density_J_m3" if law == "linear" else "%s.surface_energy_J_m2" % law] = par
    if breakoff:
        o["jkr.breakoff"] = breakoff
    return o


#: name -> overrides.  The issue's two examples first.
CASES = {
    # the JKR run printed in the issue (plates at the default E, as there)
    "issue_jkr_example": dict(_m("jkr", 5.745e6, 1.111e-5, 40.3, dtf=0.0172, rho=386.3, nu=0.195,
                                 breakoff="force-minimum"), **{"plate.youngs_modulus_Pa": 2.5e8}),
    # linear cohesion, E 1e6-6e7 Pa, R < 10 um, k 8e5-7e6 J/m3: its soft corner and its stiff one
    "issue_linear_soft": _m("linear", 1e6, 2e-6, 7e6, rho=1200.0, nu=0.3),
    "issue_linear_mid": _m("linear", 3e6, 5e-6, 3e6, dtf=0.05),
    "issue_linear_stiff": _m("linear", 6e7, 9e-6, 8e5, nu=0.2),
    # JKR corners
    "jkr_soft_small_strong_edem": _m("jkr", 1e6, 1e-6, 500.0, breakoff="edem"),
    "jkr_soft_large_strong_fm": _m("jkr", 1e6, 1e-3, 500.0, breakoff="force-minimum", rho=300.0),
    "jkr_soft_large_weak_tp": _m("jkr", 1e6, 1e-3, 1e-4, breakoff="turning-point", rho=8000.0, nu=0.45),
    "jkr_stiff_large_weak_edem": _m("jkr", 1e11, 1e-3, 1e-4, breakoff="edem", rho=300.0, nu=0.1),
    "jkr_stiff_small_weak_fm": _m("jkr", 1e11, 1e-6, 1e-4, breakoff="force-minimum", rho=8000.0),
    "jkr_stiff_small_strong_tp": _m("jkr", 1e11, 1e-6, 500.0, breakoff="turning-point", nu=0.45),
    "jkr_soft_small_weak_edem_dt0.01": _m("jkr", 1e6, 1e-6, 1e-4, dtf=0.01, breakoff="edem", rho=300.0),
    "jkr_mid_tp_dt0.01": _m("jkr", 1e8, 1e-4, 5.0, dtf=0.01, breakoff="turning-point", nu=0.1),
    "jkr_stiff_mid_fm_dt5": _m("jkr", 1e11, 1e-4, 1.0, dtf=5.0, breakoff="force-minimum"),
    "jkr_soft_plates_stiff_edem": _m("jkr", 1e10, 3e-5, 50.0, breakoff="edem", plate_E=1e6, rho=8000.0),
    "jkr_seed_soft_small": _m("jkr", 1e7, 1e-5, 1.0, breakoff="force-minimum", protocol="seed"),
    "jkr_kinematic_soft_tiny": _m("jkr", 1e6, 1e-6, 1e-3, breakoff="turning-point", protocol="kinematic"),
    # DMT corners
    "dmt_stiff_small_weak": _m("dmt", 1e11, 1e-6, 1e-4, nu=0.1),
    "dmt_soft_large_strong": _m("dmt", 1e6, 1e-3, 500.0),
    "dmt_stiff_large_weak_heavy": _m("dmt", 1e9, 1e-3, 1e-4, rho=8000.0),
    "dmt_mid_dt0.01": _m("dmt", 1e7, 1e-5, 1.0, dtf=0.01, nu=0.45),
    "dmt_soft_small_dt5": _m("dmt", 1e6, 3e-6, 0.01, dtf=5.0, rho=300.0),
    # linear cohesion corners
    "linear_stiff_large_weak": _m("linear", 1e11, 1e-3, 1e4, rho=8000.0),
    "linear_stiff_small_strong": _m("linear", 1e11, 1e-6, 1e8, nu=0.45),
    "linear_soft_large_strong": _m("linear", 1e6, 1e-3, 1e8),
    "linear_mid_dt0.01": _m("linear", 1e9, 1e-4, 1e6, dtf=0.01, rho=300.0),
    "linear_stiff_dt5": _m("linear", 1e10, 2e-5, 1e7, dtf=5.0, nu=0.1),
}


# ------------------------------------------------------------------ closed forms -------------
def _jkr_radius(delta, g, Es, Rs):
    """JKR contact radius at overlap ``delta`` on the stable branch of eq (5) [m] (bisection)."""
    a_t = (math.pi * g * Rs ** 2 / (4.0 * Es)) ** (1 / 3)
    hi = 2.0 * a_t
    while hi ** 2 / Rs - math.sqrt(4.0 * math.pi * g * hi / Es) < delta:
        hi *= 2.0
    return bisect(lambda a: a ** 2 / Rs - math.sqrt(4.0 * math.pi * g * a / Es) - delta, a_t, hi)


def _closed(o):
    """(pull-off reference [N] (linear: F_min), characteristic overlap [m], JKR contact radius
    at the preload [m] or None, weight [N]) of the overrides ``o``."""
    law, R, E, nu = o["simulation.law"], o["particle.radius_m"], o["particle.youngs_modulus_Pa"], \
        o["particle.poisson_ratio"]
    Es, Rs = E / (2.0 * (1.0 - nu * nu)), R / 2.0
    W = 4.0 / 3.0 * math.pi * R ** 3 * o["particle.density_kg_m3"] * G
    if law == "jkr":
        g = o["jkr.surface_energy_J_m2"]
        char = 0.5 * 1.5 ** (1 / 3) * Rs ** (1 / 3) * (math.pi * g / Es) ** (2 / 3)
        return 3.0 * math.pi * g * Rs, char, _jkr_radius(PRELOAD_RATIO * char, g, Es, Rs), W
    if law == "dmt":
        F = 4.0 * math.pi * o["dmt.surface_energy_J_m2"] * Rs
        return F, (3.0 * F / (4.0 * Es * math.sqrt(Rs))) ** (2 / 3), None, W
    k = o["linear.energy_density_J_m3"]
    d_star = (math.pi * k * R / (Es * math.sqrt(Rs))) ** 2
    return (2.0 / 3.0) * math.pi ** 3 * k ** 3 * R ** 3 / (Es ** 2 * Rs), d_star, None, W


def _linear_reference(o, d_max):
    """Linear cohesion's largest tension of an unloading from d_max [N]."""
    R, E, nu, k = o["particle.radius_m"], o["particle.youngs_modulus_Pa"], o["particle.poisson_ratio"], \
        o["linear.energy_density_J_m3"]
    Es, Rs = E / (2.0 * (1.0 - nu * nu)), R / 2.0
    F_min, d_star, _, _ = _closed(o)
    if d_max >= d_star:
        return F_min
    return -((4.0 / 3.0) * Es * math.sqrt(Rs) * d_max ** 1.5 - 2.0 * math.pi * k * R * d_max)


def _weightless_jkr_seat(o):
    """Overlap of a weightless sphere on its JKR top plate [m] (zero force)."""
    R, g = o["particle.radius_m"], o["jkr.surface_energy_J_m2"]
    nu, E, Ep = o["particle.poisson_ratio"], o["particle.youngs_modulus_Pa"], o["plate.youngs_modulus_Pa"]
    Ep_eff = 1.0 / ((1.0 - nu * nu) / E + (1.0 - 0.25 ** 2) / Ep)   # plate nu: params/default.yaml
    a = (9.0 * math.pi * (PLATE_FACTOR * g * 0.5) * R ** 2 / Ep_eff) ** (1 / 3)
    return a * a / (3.0 * R)


def expected(o):
    """(allowed outcomes, the validity criteria that must be named, why) for overrides ``o``."""
    F, char, a_pre, W = _closed(o)
    R = o["particle.radius_m"]
    crossed = []
    if PRELOAD_RATIO * char / R > OVERLAP_LIMIT:
        crossed.append("preload-overlap")
    if a_pre is not None and a_pre / R > RADIUS_LIMIT:
        crossed.append("contact-radius")
    gravity_off = W < 1e-3 * F   # references.GRAVITY_NEGLIGIBLE_RATIO
    if (o["simulation.law"] == "jkr" and o["simulation.protocol"] == "pulloff" and gravity_off
            and _weightless_jkr_seat(o) / R > OVERLAP_LIMIT):
        crossed.append("seat-overlap")
    if crossed:
        return ("outside-validity",), crossed, "preload %.3g R, JKR radius there %s" % (
            PRELOAD_RATIO * char / R, "-" if a_pre is None else "%.3g R" % (a_pre / R))
    if o["simulation.protocol"] == "pulloff" and W > PLATE_FACTOR * F:
        return ("plate-broke-first", "unstable"), [], "weight %.3g N above the plate's %.3g N" % (
            W, PLATE_FACTOR * F)
    if o["simulation.dt_fraction"] >= 5.0:
        return ("unstable", "pulled-off"), [], "dt 5 dt_R"
    return ("pulled-off",), [], "reference %.6g N" % F


# ------------------------------------------------------------------ the batch ----------------
@pytest.fixture(scope="module")
def batch(tmp_path_factory, run_yade_batch):
    """All CASES in one YADE process; returns (exit status, {run_id: RUN-RESULT line}, {run_id:
    summary dict or None}, stderr, the runs' folder)."""
    done = run_yade_batch(CASES, tmp_path_factory.mktemp("yade_extreme"), check=False)
    return done.proc.returncode, done.results, done.summaries, done.proc.stderr, done.dir


def test_batch_exits_0_with_one_line_per_case(batch):
    rc, lines, _, err, _ = batch
    assert rc == 0, "run_batch.py: expected exit status 0, got %d\n%s" % (rc, err[-3000:])
    assert sorted(lines) == sorted(CASES), "expected one RUN-RESULT line per case, missing %s" % (
        sorted(set(CASES) - set(lines)))


@pytest.mark.parametrize("case", list(CASES))
def test_extreme_material(batch, case):
    _, lines, summaries, err, _ = batch
    o = CASES[case]
    allowed, criteria, why = expected(o)
    line, s = lines.get(case), summaries[case]
    assert line is not None and s is not None, "%s: expected a RUN-RESULT line and a summary, got %r\n%s" % (
        case, line, err[-2000:])
    outcome = s["outcome"]
    assert outcome != "error" and "Traceback" not in str(s.get("outcome_reason")), (
        "%s: expected no exception, got %s: %s" % (case, outcome, s.get("outcome_reason")))
    assert outcome in allowed, "%s (%s): expected outcome %s, got %s (%s)" % (
        case, why, " or ".join(allowed), outcome, s.get("outcome_reason"))
    assert line["outcome"] == outcome and line["exit_status"] == s["exit_status"], (
        "%s: expected the RUN-RESULT line to carry the summary's outcome and exit status" % case)
    if outcome == "pulled-off":
        ref = _linear_reference(o, s["max_overlap_m"]) if o["simulation.law"] == "linear" else _closed(o)[0]
        rel = abs(s["peak_tensile_force_N"] - ref) / ref
        assert rel <= TOL, "%s: expected peak %.10g N within %g, got %.10g N (rel. error %.3g)" % (
            case, ref, TOL, s["peak_tensile_force_N"], rel)
    elif outcome in ("unstable", "outside-validity"):
        assert s["peak_tensile_force_N"] is None and s["relative_error"] is None, (
            "%s: expected no force for outcome %s, got %r" % (case, outcome, s["peak_tensile_force_N"]))
    if outcome == "outside-validity":
        assert s["exit_status"] == 8 and s["steps"] == 0, "%s: expected exit status 8 and no step, got %r, %r" % (
            case, s["exit_status"], s["steps"])
        assert set(criteria) <= set(s["validity_criteria"]), "%s (%s): expected the criteria %s crossed, got %s" % (
            case, why, criteria, s["validity_criteria"])
        reason = s["outcome_reason"]
        assert "\n" not in reason and "above the limit" in reason and " R " in reason, (
            "%s: expected a one-line reason naming the criterion and its numbers, got %r" % (case, reason))
    if outcome == "plate-broke-first":
        assert "plate contact" in s["outcome_reason"], "%s: expected the reason to name the plate contact, got %r" % (
            case, s["outcome_reason"])


def test_outside_validity_reduces_without_flags(batch, tmp_path):
    """An outside-validity summary (no force, a header-only log) reduces with status ok."""
    from analysis.records import reduce
    src = batch[4]
    rid = "issue_jkr_example"
    for ext in (".json", ".csv"):
        shutil.copy(os.path.join(src, rid + ext), tmp_path / (rid + ext))
    row = reduce.reduce_runs(str(tmp_path)).iloc[0]
    assert row["outcome"] == "outside-validity" and row["status"] == "ok", (
        "expected outcome outside-validity with status ok, got %s / %s (%s)" % (
            row["outcome"], row["status"], row["status_detail"]))


# ------------------------------------------------------------------ the scene's normals ------
SCENE_CHECK = textwrap.dedent("""
    import json, sys
    sys.path.insert(0, %r)
    from yade_scripts import scene
    out = {}
    for proto in ("pulloff", "seed"):
        for seat in (0.0, 0.3, 1.5, 2.5):   # in radii: past 1 the centre lies beyond the plate's plane
            R = 1e-5
            sc = scene.build(scene.SceneSpec(law="jkr", protocol=proto, radius=R, density=2500.0, E=1e8, nu=0.25,
                                             plate_E=1e8, plate_nu=0.25, gravity=0.0, dt=1e-9, gap0=1e-8,
                                             top_seat=seat * R, bottom_seat=seat * R, socket_faces=4,
                                             socket_angle_deg=45.0))
            t, b = sc.top_contact, sc.bottom_contact
            out["%%s %%g" %% (proto, seat)] = [t.nz, b.nz, (R - t.b - t.nz * (sc.z_upper0 - sc.z_top0)) / R,
                                             (R - b.b - b.nz * (sc.z_lower0 - sc.z_bottom0)) / R]
    print("SCENE " + json.dumps(out))
""")


def test_plate_normals_come_from_the_plates_geometry(tmp_path, yade_exe):
    """A plate's face normal is its own (flat top plate down, bottom plate up, socket faces up
    into the hole at cos 45 deg), whatever the sphere centre's side, and the contact description
    gives back the seat overlap it was built with."""
    script = tmp_path / "scene_check.py"
    script.write_text(SCENE_CHECK % ROOT)
    proc = subprocess.run([yade_exe, "-n", "-x", str(script)], cwd=ROOT, capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    got = [json.loads(ln[6:]) for ln in proc.stdout.splitlines() if ln.startswith("SCENE ")]
    assert got, "expected the scene check's output, got rc %d\n%s" % (proc.returncode, proc.stderr[-2000:])
    c45 = math.cos(math.radians(45.0))
    for key, (top_nz, bottom_nz, top_seat, bottom_seat) in got[0].items():
        proto, seat = key.split()
        want = (c45, c45) if proto == "seed" else (-1.0, 1.0)
        assert (top_nz, bottom_nz) == pytest.approx(want, abs=1e-12), (
            "%s: expected plate normals n_z %s, got %s" % (key, want, (top_nz, bottom_nz)))
        assert top_seat == pytest.approx(float(seat), abs=1e-9), "%s: expected top seat %s R, got %r" % (
            key, seat, top_seat)
        assert bottom_seat == pytest.approx(float(seat), abs=1e-9), "%s: expected bottom seat %s R, got %r" % (
            key, seat, bottom_seat)
