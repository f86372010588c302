"""Your own powder: ``python -m analysis init``, ``source: measured``, the plausibility checks.

- ``init DIR`` writes DIR/params.yaml from params/templates/powder.yaml; it validates as it is,
  extends nothing, its sweeps are small and calibration-sized, and a second ``init`` refuses to
  overwrite it (one line, exit 2, the file unchanged);
- ``source: measured`` is a provenance; d_4,3 and the bulk density are optional (no formula
  reads them);
- a value outside its plausible range is refused with one line naming the key, the value, the
  unit and the range; ``allow_implausible: true`` (YAML or --set) admits it; the profiles
  default, quick and paper validate.
"""
import pytest

from analysis import cli
from analysis.config import params, sweep

IMPLAUSIBLE = [("particle.radius_m", 20.0, "m"), ("particle.youngs_modulus_Pa", 1e3, "Pa"),
               ("jkr.surface_energy_J_m2", 1e4, "J/m2"), ("material.hamaker_constant_J", 6.5e-12, "J")]


def test_init_writes_a_valid_self_contained_calibration_file(tmp_path, capsys):
    d = tmp_path / "mypowder"
    assert cli.main(["init", str(d)]) == 0
    text = (d / "params.yaml").read_text()
    assert "\nextends:" not in text and "source: measured" in text
    p = params.load(str(d / "params.yaml"))
    assert p.profile == "mypowder" and p.provenance["material.cohesion_Pa"]["source"] == "measured"
    runs = sweep.expand(p)
    assert 0 < len(runs) <= 40, "the template's sweeps are calibration-sized, got %d runs" % len(runs)
    gammas = {r.overrides.get("jkr.surface_energy_J_m2") for r in runs} - {None}
    assert max(gammas) < 1.0 and "seed" not in {r.overrides.get("simulation.protocol") for r in runs}
    capsys.readouterr()
    assert cli.main(["init", str(d)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "exists: not overwritten" in err[0], err
    assert (d / "params.yaml").read_text() == text


def test_measured_source_and_optional_unused_material_data(tmp_path):
    f = tmp_path / "m.yaml"
    src = open(params.DEFAULT_PARAMS).read()
    src = "\n".join(line for line in src.splitlines()
                    if not line.lstrip().startswith(("volume_mean_diameter_m", "bulk_density_kg_m3")))
    f.write_text(src.replace("{value: 75.0,     unit: Pa,    source: table1}",
                             "{value: 75.0,     unit: Pa,    source: measured}"))
    p = params.load(str(f))
    assert p.provenance["material.cohesion_Pa"]["source"] == "measured"
    assert p["material.volume_mean_diameter_m"] is None and p["material.bulk_density_kg_m3"] is None
    assert params.load(None)["material.volume_mean_diameter_m"] == 129e-6, "default.yaml keeps it as data"


@pytest.mark.parametrize("key,value,unit", IMPLAUSIBLE)
def test_implausible_value_is_refused_with_key_value_unit_range(key, value, unit):
    with pytest.raises(params.ParamsError) as exc:
        params.load(None, overrides=[(key, value)])
    lines = exc.value.lines
    lo, hi = params.SCHEMA[key].plausible
    assert len(lines) == 1, lines
    for word in (key, "%.6g %s" % (value, unit), "[%.3g, %.3g] %s" % (lo, hi, unit), "allow_implausible"):
        assert word in lines[0], "expected %r in: %s" % (word, lines[0])
    p = params.load(None, overrides=[(key, value), ("allow_implausible", True)])
    assert p[key] == value


def test_porosity_of_55_names_unit_and_range():
    with pytest.raises(params.ParamsError) as exc:
        params.load(None, overrides=["material.porosity=55"])
    assert len(exc.value.lines) == 1 and "material.porosity = 55.0" in exc.value.lines[0]
    assert "plausible for a powder: [0.2, 0.98]" in exc.value.lines[0], exc.value.lines


def test_allow_implausible_in_the_yaml(tmp_path):
    f = tmp_path / "odd.yaml"
    f.write_text("extends: %s\nallow_implausible: true\nparticle:\n  radius_m: {value: 0.05, unit: m, "
                 "source: assumed}\n" % params.DEFAULT_PARAMS)
    assert params.load(str(f))["particle.radius_m"] == 0.05
    f.write_text(f.read_text().replace("allow_implausible: true", "allow_implausible: maybe"))
    with pytest.raises(params.ParamsError, match="allow_implausible = 'maybe': must be true or false"):
        params.load(str(f))


#: runs of the shipped profiles, counted by hand from the YAML.  quick: jkr_surface_energy 2
#: protocols x 5 gammas x 2 dt = 20, jkr_time_step 3, linear_energy_density 2 x 3 x 2 = 12, seed_lift,
#: dmt and hertz 1 each, paper_conditions 2 x 2 = 4: 42, less the 2 runs (170 J/m2, pulloff, dt 0.02
#: and 0.2) jkr_time_step shares with jkr_surface_energy.  paper: surface energy 14 x 7 = 98, time
#: step 9 of which 7 shared, linear 6 x 7 = 42, six "full minus" ablations and "clean" 7 x 24, the
#: "full" ablation 24 all shared with the surface-energy grid, five "clean plus" 5 x 24, read-out
#: travel 6 x 2 = 12: 98 + 2 + 42 + 168 + 120 + 12.
PROFILE_RUNS = {"quick": 42 - 2, "paper": 98 + 2 + 42 + 168 + 120 + 12}


@pytest.mark.parametrize("profile", ["quick", "paper"])
def test_profiles_and_their_sweeps_are_plausible(profile):
    p = params.load(None, profile=profile)
    runs = sweep.expand(p)
    assert len(runs) == PROFILE_RUNS[profile], "%s: expected %d runs (counted from the YAML), got %d" % (
        profile, PROFILE_RUNS[profile], len(runs))
    assert len({r.run_id for r in runs}) == len(runs), "%s: expected %d distinct run ids" % (profile, len(runs))
    for r in runs[:: max(1, len(runs) // 20)]:
        q = p.with_overrides(list(r.overrides.items()))
        for key, value in r.overrides.items():
            assert q[key] == value, "%s %s: expected %s = %r resolved, got %r" % (profile, r.run_id, key, value, q[key])


def test_a_sweep_with_an_implausible_grid_value_is_refused(tmp_path):
    """A profile extending quick whose sweep has gamma = 1e4 J/m2 (plausible up to 1e3): refused at
    expansion, one line naming the file, the sweep, the key, the value and the range."""
    f = tmp_path / "odd.yaml"
    f.write_text("extends: %s\nprofile: odd\nsweeps:\n  odd:\n    set: {simulation.law: jkr}\n    grid:\n"
                 "      jkr.surface_energy_J_m2: [0.05, 1.0e+4]\n" % params.load(None, profile="quick").path)
    p = params.load(str(f))
    with pytest.raises(params.ParamsError) as exc:
        sweep.expand(p)
    lines = exc.value.lines
    want = ("%s: sweeps.odd:" % f, "jkr.surface_energy_J_m2 = 10000 J/m2", "[1e-06, 1e+03] J/m2")
    assert len(lines) == 1 and all(w in lines[0] for w in want), "expected one line with %s, got %s" % (want, lines)
