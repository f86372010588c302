"""Fast tests without YADE of what a run decides before its first step: the command line of
yade_scripts/pulloff.py (yade_scripts.options.parse, which imports no YADE), the validity limits
(analysis.numerics.validity, against limits computed by hand) and the plate speed schedule
(analysis.simulation.schedule, against its documented formulas)."""
import math
import sys

import pytest

from analysis.config import params
from analysis.numerics import validity as V
from analysis.simulation import context
from yade_scripts import options


# ------------------------------------------------------------------ options.parse -------------
@pytest.mark.parametrize("args, needle", [
    (["--law", "foo"], "foo"),
    (["--no-such-option", "1"], "--no-such-option"),
    (["--dt-fraction", "abc"], "abc"),
    (["--set", "jkr.no_such_key=1"], "jkr.no_such_key"),
    (["--set", "jkr.surface_energy_J_m2=-1"], "jkr.surface_energy_J_m2"),
    (["--set", "novalue"], "KEY=VALUE"),
    (["--params", "/no/such/file.yaml"], "/no/such/file.yaml"),
    (["--run-id", "a/b"], "--run-id"),
])
def test_parse_bad_input_is_one_usage_error(tmp_path, args, needle):
    with pytest.raises(options.UsageError) as exc:
        options.parse(args + ["--out", str(tmp_path / "runs")])
    text = str(exc.value)
    assert "\n" not in text and needle in text, "expected one line naming %r, got %r" % (needle, text)
    assert not (tmp_path / "runs").exists(), "expected nothing written on bad input"


def test_parse_names_the_option_not_the_set_it_became(tmp_path):
    with pytest.raises(options.UsageError) as exc:
        options.parse(["--dt-fraction", "-1", "--out", str(tmp_path)])
    assert str(exc.value).startswith("--dt-fraction: simulation.dt_fraction"), \
        "expected the error to start with the option typed, got %r" % str(exc.value)


def test_parse_maps_options_to_parameters(tmp_path):
    p, out, run_id = options.parse(["--law", "linear", "--protocol", "seed", "--dt-fraction", "0.3",
                                    "--set", "jkr.surface_energy_J_m2=0.1", "--out", str(tmp_path), "--run-id", "x"])
    got = (p["simulation.law"], p["simulation.protocol"], p["simulation.dt_fraction"], p["simulation.dt_s"],
           p["jkr.surface_energy_J_m2"], out, run_id)
    assert got == ("linear", "seed", 0.3, None, 0.1, str(tmp_path), "x"), "got %r" % (got,)


def test_parse_help_raises_help_shown(capsys):
    with pytest.raises(options.HelpShown):
        options.parse(["--help"])
    assert "--dt-fraction" in capsys.readouterr().out, "expected the help to list --dt-fraction"


def test_options_import_no_yade():
    assert "yade" not in sys.modules, "expected options.parse to need no yade module"


# ------------------------------------------------------------------ validity ------------------
def test_validity_limits_by_hand():
    R = 2.0
    qs = [V.Quantity(V.SEAT_OVERLAP, "seat", 1.5),           # 0.75 R: at the limit, allowed
          V.Quantity(V.PRELOAD_OVERLAP, "preload", 1.6),     # 0.8 R > 0.75 R
          V.Quantity(V.CONTACT_RADIUS, "radius", 1.8),       # 0.9 R: at the limit, allowed
          V.Quantity(V.CONTACT_RADIUS, "radius2", -1.82),    # |.| = 0.91 R > 0.9 R
          V.Quantity(V.CHARACTERISTIC_OVERLAP, "char", math.nan)]   # unknown: a violation
    found = V.violations(R, qs)
    got = [(v.what, v.ratio, v.limit_ratio) for v in found]
    assert got == [("preload", 0.8, 0.75), ("radius2", 0.91, 0.9), ("char", math.inf, 0.75)], \
        "expected preload 0.8 > 0.75, radius2 0.91 > 0.9 and char (NaN) as inf, got %r" % got
    reason = V.reason(found)
    assert reason.startswith("preload 0.8 R above the limit 0.75 R") and reason.endswith("(and 2 more: radius2, char)"), \
        "expected the first violation and the count of the others, got %r" % reason
    assert V.reason([]) is None, "expected no reason without a violation"
    fields = V.summary_fields(found)
    assert fields["validity_criteria"] == [V.PRELOAD_OVERLAP, V.CONTACT_RADIUS, V.CHARACTERISTIC_OVERLAP], \
        "got %r" % fields["validity_criteria"]


# ------------------------------------------------------------------ schedule ------------------
def _ctx(**o):
    return context.resolve(params.load(None, overrides=list(o.items())))


def test_constant_schedule_plan_lands_on_the_final_height():
    ctx = _ctx(**{"simulation.speed_schedule": "constant", "simulation.plate_speed_m_s": 1e-3,
                  "simulation.plate_travel_m": 1e-6, "simulation.final_hold_s": 1e-6})
    s = ctx.schedule
    n = s.plan_retract()
    speeds = [s.retract(0.0, 0.0) for _ in range(n + 1)]
    travel = sum(v * s.dt for v in speeds)
    assert speeds[-1] == 0.0 and all(v == s.v_fast for v in speeds[:n - 1]), \
        "expected n-1 full steps at V, a last shorter one, then 0"
    assert abs(travel - 1e-6) <= 1e-12 * 1e-6 * n, "expected a travel of 1e-6 m, got %.17g" % travel
    assert s.hold_steps == math.ceil(1e-6 / s.dt - 1e-9), "expected ceil(final_hold / dt) hold steps"


def test_auto_schedule_speeds():
    ctx = _ctx()
    s, p = ctx.schedule, ctx.params
    v_fast = p["simulation.fast_speed_ratio"] * ctx.characteristic_overlap_m / s.natural_time
    assert s.v_fast == pytest.approx(v_fast, rel=1e-15), "expected v_f = fast_speed_ratio char / tau"
    # far from the peak overlap the retraction runs at v_f, at it at the slow speed v_s
    far = s.retract(10.0 * s.t_ramp, s.d_peak + 1e3 * s.window)
    at = s.retract(10.0 * s.t_ramp, s.d_peak)
    assert far == pytest.approx(s.v_fast, rel=1e-6) and at == pytest.approx(s.v_slow, rel=1e-12), \
        "expected v_f far from the peak (%g) and v_s at it (%g), got %g, %g" % (s.v_fast, s.v_slow, far, at)
    # the kinematic brake lands the overlap on the preload: the midpoint smoothstep sums to n/2
    n_v = s.start_brake(-s.v_fast, 1e-9)
    travel = 0.0
    for _ in range(s._brake_n):
        travel += -s.brake(0.0) * s.dt
    assert travel == pytest.approx(1e-9 / s.overlap_per_travel, rel=1e-12) and n_v == s._brake_n * s.dt, \
        "expected the brake's travel to equal the remaining overlap / overlap_per_travel"
