"""The export's wall section, YADE and EDEM blocks, and --json with --verify.

Reference: the hand-made calibration of tests/test_export.py (glass beads, R = 50 um, E = 2.5e8 Pa,
nu = 0.25; target F = 1e-6 N) and a wall of E_w = 2.1e11 Pa, nu_w = 0.3 with gamma_w = 0.01 J/m2 and
k_w = 3e5 J/m3.  Every expected value is written here by hand from the paper's equations with R* = R
on a flat wall: JKR 3 pi gamma R, DMT 4 pi gamma R, linear (2/3) pi^3 k^3 R^3 / (E*^2 R*) (eqs 6, 9-10)."""
import json
import math
import re

import pytest

from analysis.cli import main
from analysis.config import params
from analysis.records.calibration import write_calibration
from analysis.report import export, peers, peers_edem, peers_yade
from analysis.run import identity, planning
from analysis.simulation import runid
from test_export import F, FACTOR, GAMMA, K, R, calibration

E_W, NU_W = 2.1e11, 0.3
GAMMA_W, K_W = 0.01, 3.0e5
E_EFF_W = 1.0 / ((1.0 - 0.25 ** 2) / 2.5e8 + (1.0 - NU_W ** 2) / E_W)     # eq (6), particle on the wall


def linear_pulloff(k, E_eff, R_eff):
    return 2.0 / 3.0 * math.pi ** 3 * k ** 3 * R ** 3 / (E_eff ** 2 * R_eff)


def wall_file(tmp_path, body, name="wall.yaml"):
    path = tmp_path / name
    path.write_text("extends: %s\nwall:\n%s" % (params.DEFAULT_PARAMS, body))
    return str(path)


def own_wall(tmp_path):
    return params.load(wall_file(tmp_path, "  youngs_modulus_Pa: 2.1e+11\n  poisson_ratio: 0.3\n"
                                           "  surface_energy_J_m2: 0.01\n  energy_density_J_m3: 3.0e+5\n"))


def same_pair(tmp_path):
    return params.load(wall_file(tmp_path, "  youngs_modulus_Pa: 2.1e+11\n  poisson_ratio: 0.3\n"
                                           "  same_as_particle: true\n", "same.yaml"))


def rows(p, code, law):
    return [r for r in export.export_rows(calibration(), p, code) if r["law"] == law]


# ------------------------------------------------------------------ the section itself --------
def test_wall_section_changes_no_run_id_identity_or_summary_match(tmp_path):
    """An export-only section: the resolved run parameters, their hash (run ids), the results
    folder's identity and the summaries' parameter check are those of the file without it."""
    base, walled = params.load(), own_wall(tmp_path)
    assert walled.wall["wall.surface_energy_J_m2"] == GAMMA_W and not any(k.startswith("wall.") for k in walled)
    assert dict(base) == dict(walled), "the run parameters must not carry the wall keys"
    assert runid.params_hash(base) == runid.params_hash(walled), "run ids unchanged by a wall section"
    assert identity.digest(identity.identity(base)) == identity.digest(identity.identity(walled)), \
        "the results folder's parameter-set hash unchanged by a wall section"
    assert planning.same_params({"params": dict(base)}, walled), "a summary made without a wall section still matches"
    with_override = base.with_overrides([("wall.youngs_modulus_Pa", 1e9), ("wall.poisson_ratio", 0.2),
                                         ("wall.same_as_particle", True)])
    assert with_override.wall["wall.same_as_particle"] == "on" and dict(with_override) == dict(base)


@pytest.mark.parametrize("body, expected", [
    ("  youngs_modulus_Pa: 2.1e+11\n  surface_energy_J_m2: 0.01\n", "wall.poisson_ratio: missing"),
    ("  youngs_modulus_Pa: 2.1e+11\n  poisson_ratio: 0.3\n", "give wall.surface_energy_J_m2"),
    ("  youngs_modulus_Pa: 2.1e+11\n  poisson_ratio: 0.3\n  same_as_particle: true\n  surface_energy_J_m2: 0.01\n",
     "not both"),
    ("  youngs_modulus_Pa: -1\n  poisson_ratio: 0.3\n  same_as_particle: true\n", "wall.youngs_modulus_Pa = -1.0: must be > 0"),
])
def test_a_bad_wall_section_is_refused_with_one_line(tmp_path, body, expected, capsys):
    path = wall_file(tmp_path, body)
    assert main(["validate", path]) == 2
    err = capsys.readouterr().err
    assert expected in err and err.startswith("Error: "), "expected one 'Error: ...' line with %r, got %r" % (
        expected, err)


# ------------------------------------------------------------------ the values ----------------
def test_without_a_wall_section_the_export_says_the_wall_is_the_rigs_plate():
    (row,) = rows(params.load(), "lammps", "jkr")
    assert row["wall_source"] == "rig" and row["wall_target_force_N"] == pytest.approx(FACTOR * F, rel=1e-12)
    text = "\n".join(export.format_rows([row]) + peers.block(row, params.load()))
    assert "the test rig's plate value" in text and "plate_strength_factor = 2" in text, text


def test_own_wall_values_and_their_pulloffs(tmp_path):
    p = own_wall(tmp_path)
    (lj,) = rows(p, "lammps", "jkr")
    assert lj["wall_value"] == pytest.approx(GAMMA_W, rel=1e-12), "LAMMPS jkr wall gamma = gamma_w = 0.01"
    assert lj["wall_target_force_N"] == pytest.approx(3 * math.pi * GAMMA_W * R, rel=1e-12), \
        "JKR on a flat wall: 3 pi gamma_w R = %.6g N" % (3 * math.pi * GAMMA_W * R)
    E_line = 2.0 * (1.0 - NU_W) * E_EFF_W    # LAMMPS's wall: E_eff = E / (2 (1 - nu)), see the stiffness test
    assert "jkr %s 0 0.3" % peers._g(E_line) in peers.block(lj, p)[-1], \
        "the wall line carries E = 2 (1 - nu_w) E*_w = %.10g Pa" % E_line
    (ld,) = rows(p, "lammps", "dmt")
    assert ld["wall_value"] == pytest.approx(GAMMA_W, rel=1e-12)
    assert ld["wall_target_force_N"] == pytest.approx(4 * math.pi * GAMMA_W * R, rel=1e-12), "DMT: 4 pi gamma_w R"
    mindlin = [r for r in rows(p, "yade", "dmt")][0]
    assert mindlin["wall_value"] == pytest.approx(1.5 * GAMMA_W, rel=1e-12), \
        "YADE's facet R* = 2R/3: the same wall pull-off needs 1.5 gamma_w"
    (s2,) = [r for r in rows(p, "liggghts", "linear") if r["model"].endswith("sjkr2")]
    assert s2["wall_value"] == pytest.approx(K_W, rel=1e-12)
    assert s2["wall_target_force_N"] == pytest.approx(linear_pulloff(K_W, E_EFF_W, R), rel=1e-12), \
        "linear on a flat wall: (2/3) pi^3 k_w^3 R^3 / (E*_w^2 R) = %.6g N" % linear_pulloff(K_W, E_EFF_W, R)
    (tn,) = rows(p, "liggghts", "jkr")
    assert tn["value"] == pytest.approx(2 * GAMMA, rel=1e-12) and tn["wall_value"] == pytest.approx(2 * GAMMA_W), \
        "thornton_ning's surfaceEnergy is the work of adhesion: 2 gamma, 2 gamma_w"


def test_same_material_pair_takes_the_particle_value_with_the_walls_modulus(tmp_path):
    p = same_pair(tmp_path)
    (lj,) = rows(p, "lammps", "jkr")
    assert lj["wall_value"] == pytest.approx(GAMMA, rel=1e-12) and lj["wall_source"] == "same"
    assert lj["wall_target_force_N"] == pytest.approx(2.0 * F, rel=1e-12), "3 pi gamma R = 2 x 3 pi gamma (R/2)"
    (edem,) = rows(p, "edem", "linear")
    assert edem["wall_value"] == pytest.approx(K, rel=1e-12)
    assert edem["wall_target_force_N"] == pytest.approx(linear_pulloff(K, E_EFF_W, R), rel=1e-12), \
        "the particle's k with E*_w: %.6g N expected" % linear_pulloff(K, E_EFF_W, R)
    assert "same material pair" in edem["wall_note"]


# ------------------------------------------------------------------ EDEM ----------------------
def test_edem_block_names_the_fields_and_the_rayleigh_percentage():
    p = params.load()
    cal = calibration()
    for r in cal["results"]:
        r.update({"constant_speed_plate_speed_m_s": 0.05, "constant_speed_tolerance": 0.01,
                  "constant_speed_dt_s": 1.0e-8, "constant_speed_dt_fraction": 0.025})
    by_law = {r["law"]: r for r in export.export_rows(cal, p, "edem") if r["model"]}
    G = 2.5e8 / (2 * 1.25)
    t_R = math.pi * R * math.sqrt(2500.0 / G) / (0.1631 * 0.25 + 0.8766)     # eq (11): 8.5613e-7 s
    jkr_text = "\n".join(peers_edem.block(by_law["jkr"], p))
    assert "Surface Energy = %.6g J/m2" % GAMMA in jkr_text and "JKR Cohesion" in jkr_text
    assert "Hertz-Mindlin (no slip)" in jkr_text and "Shear Modulus = 1e+08 Pa" in jkr_text
    assert "Rayleigh Time Step %.4g s" % t_R in jkr_text and "Fixed Time Step = 2.5 % of it" in jkr_text, \
        "eq (11) gives %.4g s; 0.025 of it is 2.5 %%:\n%s" % (t_R, jkr_text)
    assert "not run" in jkr_text
    lin_text = "\n".join(peers_edem.block(by_law["linear"], p))
    assert "Linear Cohesion: Energy Density = %.6g J/m3" % K in lin_text, lin_text


# ------------------------------------------------------------------ --json and --verify -------
def test_json_rows_carry_the_verification_and_a_failed_check_exits_1(tmp_path, capsys, monkeypatch):
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    monkeypatch.setattr(peers, "executable", lambda code: "/bin/true")
    monkeypatch.setattr(peers, "verify", lambda row, p: [peers.verification("sphere-sphere", 1.00001e-6, 1e-6)])
    args = ["export", "--code", "lammps", "--calibration", str(tmp_path / "calibration.json"), "--verify", "--json"]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    checked = [r for r in data if r.get("verification")]
    assert len(checked) == 2, "jkr and dmt rows verified, got %r" % [r["law"] for r in checked]
    v = checked[0]["verification"][0]
    assert v["relative"] == pytest.approx(1e-5, rel=1e-6) and v["passed"] and v["target_N"] == 1e-6, v
    assert checked[0]["block"][0].startswith("# pair_style granular")
    monkeypatch.setattr(peers, "verify", lambda row, p: [peers.verification("sphere-sphere", 1.001e-6, 1e-6)])
    assert main(args) == 1, "a relative difference of 1e-3 > 1e-4 fails: exit 1"
    assert not json.loads(capsys.readouterr().out)[0]["verification"][0]["passed"]


def test_edem_verify_is_refused_and_yade_without_yade_says_how_to_install(tmp_path, capsys, monkeypatch):
    write_calibration(calibration(), str(tmp_path / "calibration.json"))
    cal = str(tmp_path / "calibration.json")
    assert main(["export", "--code", "edem", "--calibration", cal, "--verify"]) == 2
    assert "EDEM is commercial" in capsys.readouterr().err
    monkeypatch.setattr("shutil.which", lambda name: None)
    assert main(["export", "--code", "yade", "--calibration", cal, "--verify"]) == 2
    assert "apt-get install -y yade" in capsys.readouterr().err


needs_lammps = pytest.mark.skipif(peers.executable("lammps") is None, reason=peers.install_hint("lammps"))
needs_liggghts = pytest.mark.skipif(peers.executable("liggghts") is None, reason=peers.install_hint("liggghts"))


def _check(results, expected):
    assert [v["scene"] for v in results] == list(expected)
    for v in results:
        want = expected[v["scene"]]
        assert v["target_N"] == pytest.approx(want, rel=1e-12), "%s target %.8g N expected" % (v["scene"], want)
        assert abs(v["force_N"] / want - 1.0) < 1e-4 and v["passed"], "%s: %.8g N, expected %.8g N within 1e-4" % (
            v["scene"], v["force_N"], want)


@needs_lammps
def test_lammps_verifies_against_the_users_wall(tmp_path):
    p = own_wall(tmp_path)
    (lj,) = rows(p, "lammps", "jkr")
    _check(peers.verify(lj, p), {"sphere-sphere": F, "sphere-wall": 3 * math.pi * GAMMA_W * R})
    (ld,) = rows(p, "lammps", "dmt")
    _check(peers.verify(ld, p), {"sphere-sphere": F, "sphere-wall": 4 * math.pi * GAMMA_W * R})


@needs_liggghts
def test_liggghts_sjkr2_and_thornton_ning_verify_against_the_users_wall(tmp_path):
    p = own_wall(tmp_path)
    (s2,) = [r for r in rows(p, "liggghts", "linear") if r["model"].endswith("sjkr2")]
    _check(peers.verify(s2, p), {"sphere-sphere": F, "sphere-wall": linear_pulloff(K_W, E_EFF_W, R)})
    (tn,) = rows(p, "liggghts", "jkr")
    _check(peers.verify(tn, p), {"sphere-sphere": F, "sphere-wall": 3 * math.pi * GAMMA_W * R})


@needs_liggghts
def test_liggghts_lists_no_jkr_cohesion_model_but_the_thornton_ning_normal_model(tmp_path):
    """The evidence of docs/physics.md#export: `liggghts -h` lists the cohesion models easo/capillary/viscous,
    sjkr, sjkr2, washino/capillary/viscous (none JKR: two liquid bridges, two F = k A) and the normal
    model thornton_ning, whose elastic branch is JKR."""
    import subprocess
    # in tmp_path: LIGGGHTS writes log.liggghts into its working folder
    text = subprocess.run([peers.executable("liggghts"), "-h"], capture_output=True, text=True, timeout=60,
                          cwd=str(tmp_path)).stdout

    def section(title):
        m = re.search(r"\* %s:\s*\n\n(.*?)\n\n" % re.escape(title), text, re.S)
        return set(m.group(1).split()) if m else set()
    assert section("Cohesion models for pair gran") == {"easo/capillary/viscous", "sjkr", "sjkr2",
                                                        "washino/capillary/viscous"}, text[-3000:]
    assert "thornton_ning" in section("Normal models for pair gran")


def test_yade_fragment_reaches_the_target_in_yade(tmp_path, yade_exe):
    """Each YADE row's fragment, run unchanged in yade -n -x: the two-sphere pull-off is F = 1e-6 N and
    the pull-off on the user's wall its analytic value, each within 1e-4 (the JKR and linear rows with
    this project's law on a Wall body; the Mindlin rows, YADE's own DMT, on a facet)."""
    p = own_wall(tmp_path)
    walls = {"jkr": 3 * math.pi * GAMMA_W * R, "dmt": 4 * math.pi * GAMMA_W * R,
             "linear": linear_pulloff(K_W, E_EFF_W, R)}
    checked = 0
    for row in export.export_rows(calibration(), p, "yade"):
        # YADE's Mindlin row of the jkr law: the JKR wall pull-off reproduced by DMT on the facet
        _check(peers_yade.verify(row, p, yade_exe), {"sphere-sphere": F, "sphere-wall": walls[row["law"]]})
        checked += 1
    assert checked == 4, "jkr (own law and Mindlin), linear, dmt: 4 YADE rows expected, got %d" % checked


def test_yade_fragment_names_its_step_and_its_honest_limits():
    p = params.load()
    by_model = {r["model"]: r for r in export.export_rows(calibration(), p, "yade") if r["law"] == "jkr"}
    own = [r for m, r in by_model.items() if m.startswith("this project")][0]
    text = "\n".join(peers_yade.block(own, p))
    assert "O.dt = 0.2 * utils.RayleighWaveTimeStep()" in text, "the file's dt_fraction 0.2 of YADE's Rayleigh step"
    assert "YADE has no built-in JKR" in text and "make_user_contact" in text and peers_yade.AFTER_BODIES in text
    mindlin = [r for m, r in by_model.items() if m.startswith("Ip2")][0]
    text = "\n".join(peers_yade.block(mindlin, p))
    assert "stand-in" in text and "gamma=%s" % peers_yade._g(F / (4 * math.pi * R / 2)) in text, \
        "YADE's Mindlin gamma F / (4 pi R*) expected in the Ip2 line"


@needs_lammps
def test_lammps_wall_line_has_our_effective_modulus(tmp_path):
    """LAMMPS 2021's fix wall/gran granular takes E_eff = E / (2 (1 - nu)) of the E, nu it is given, not
    mixed with the particle's: the block gives E = 2 (1 - nu_w) E*_w, so that the wall contact held at
    3 Hertz overlaps has the force of our curve with E*_w (eq 6: 2.6706e8 Pa for steel under the beads;
    the pull-off, which does not depend on E, cannot show it), within 1e-5."""
    from analysis.physics import contact, dmt, jkr
    for p in (params.load(), own_wall(tmp_path)):
        for law in ("jkr", "dmt"):
            (row,) = rows(p, "lammps", law)
            E_w = row["wall_effective_modulus_Pa"]
            if p.wall["wall.youngs_modulus_Pa"]:
                assert E_w == pytest.approx(E_EFF_W, rel=1e-12), "E*_w of eq (6): %.6g Pa" % E_EFF_W
            delta = 3.0 * contact.hertz_overlap_for_force(row["wall_target_force_N"], E_w, R)
            gamma = row["wall_ours"]
            want = (jkr.JKRCurve(gamma, E_w, R).force_of_overlap(delta) if law == "jkr" else
                    dmt.dmt_force(delta, gamma, E_w, R))
            got = peers.contact_force_at(row, p, delta)
            assert abs(got / want - 1.0) < 1e-5, "%s wall force at %.4g m: %.8g N, expected %.8g N (E* = %.6g Pa)" % (
                law, delta, got, want, E_w)


def test_a_wall_section_without_the_laws_value_gives_no_wall_value_and_says_which_key(tmp_path):
    p = params.load(wall_file(tmp_path, "  youngs_modulus_Pa: 2.1e+11\n  poisson_ratio: 0.3\n"
                                        "  energy_density_J_m3: 3.0e+5\n"))
    (lj,) = rows(p, "lammps", "jkr")
    assert lj["wall_value"] is None and lj["wall_target_force_N"] is None, "no wall gamma given: no wall value"
    assert "gives no wall.surface_energy_J_m2 for the jkr law" in export.wall_text(lj)
    assert not any(x.startswith("fix peer_wall") for x in peers.block(lj, p)), "no wall line without a wall value"
    (sjkr,) = [r for r in rows(p, "liggghts", "linear") if r["model"].endswith(" sjkr")]
    assert sjkr["wall_value"] is None and "no documented wall area" in export.wall_text(sjkr)
