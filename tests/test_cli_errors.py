"""Exit statuses of ``python -m analysis``: the user's input errors exit 2 with one 'Error:' line
per problem; a bug (any other exception, a plain ValueError from deep code included) exits 70
with one line pointing to COHESIVE_DEM_DEBUG=1, and its traceback only with that variable (or
--debug).  No YADE: the bugs are injected into the physics the ``reference`` subcommand calls."""
import io
import os
import subprocess
import sys

import pytest

from analysis import cli
from analysis.config import params
from analysis.errors import DEBUG_ENV, EXIT_INPUT, EXIT_INTERNAL, InputError
from analysis.physics import contact
from analysis.records import reduce

ROOT = params.ROOT


def run(argv, capsys):
    """(exit status, stdout of the subcommand, stderr lines) of the CLI run in this process."""
    out = io.StringIO()
    code = cli.main(list(argv), out=out)
    return code, out.getvalue(), capsys.readouterr().err.splitlines()


@pytest.fixture(autouse=True)
def _no_debug_env(monkeypatch):
    monkeypatch.delenv(DEBUG_ENV, raising=False)


def test_exit_statuses_are_the_documented_ones():
    assert (EXIT_INPUT, EXIT_INTERNAL) == (2, 70), "documented: 2 bad input, 70 internal error (EX_SOFTWARE)"


def test_bad_parameter_value_is_one_line_naming_it_and_exit_2(capsys):
    code, _, err = run(["reference", "--set", "particle.radius_m=-3e-5"], capsys)
    assert code == 2, "a negative radius is bad input: expected exit 2, got %r" % code
    assert len(err) == 1 and err[0].startswith("Error: "), "expected one 'Error:' line, got %r" % err
    assert "particle.radius_m" in err[0] and "-3e-05" in err[0], "the line names the key and the value: %r" % err


def test_missing_file_named_on_the_command_line_is_input(capsys, tmp_path):
    missing = str(tmp_path / "nowhere" / "reduced.csv")
    code, _, err = run(["convergence", missing], capsys)
    assert code == 2 and len(err) == 1 and missing in err[0], "expected exit 2 naming %s, got %r %r" % (
        missing, code, err)


def test_file_the_system_cannot_write_is_input(capsys, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n")
    table = str(blocker / "t.table")    # below a regular file: the system refuses it
    code, _, err = run(["sweep", "--profile", "quick", "--table", table], capsys)
    assert code == 2 and len(err) == 1 and str(blocker) in err[0], \
        "expected exit 2 and one line naming %s, got %r %r" % (blocker, code, err)


def _inject(monkeypatch, exc):
    def broken(*args, **kwargs):
        raise exc
    monkeypatch.setattr(contact, "effective_modulus", broken)


@pytest.mark.parametrize("exc, name", [
    (ZeroDivisionError("float division by zero"), "ZeroDivisionError"),
    # a plain ValueError from deep code was reported as bad input (exit 2) before
    (ValueError("math domain error\nsecond line"), "ValueError"),
    (RuntimeError("unexpected state"), "RuntimeError"),
    (OSError("no filename: not a file the user named"), "OSError"),
])
def test_injected_bug_is_an_internal_error_in_one_line(monkeypatch, capsys, exc, name):
    _inject(monkeypatch, exc)
    code, _, err = run(["reference", "--law", "jkr"], capsys)
    assert code == 70, "a bug must exit 70 (not 2: bad input), got %r" % code
    assert len(err) == 1, "expected one line, got %r" % err
    assert err[0].startswith("Internal error") and name in err[0] and "COHESIVE_DEM_DEBUG=1" in err[0], \
        "expected 'Internal error ... %s ... COHESIVE_DEM_DEBUG=1', got %r" % (name, err[0])
    assert str(exc).splitlines()[0] in err[0], "the message's first line is shown: %r" % err[0]


def test_debug_variable_and_option_show_the_traceback(monkeypatch, capsys):
    _inject(monkeypatch, ZeroDivisionError("float division by zero"))
    monkeypatch.setenv(DEBUG_ENV, "1")
    code, _, err = run(["reference", "--law", "jkr"], capsys)
    text = "\n".join(err)
    assert code == 70 and "Traceback (most recent call last)" in text and "broken" in text, \
        "COHESIVE_DEM_DEBUG=1: expected exit 70 with the traceback through the injected function, got %r:\n%s" % (
            code, text)
    monkeypatch.delenv(DEBUG_ENV)
    code, _, err = run(["--debug", "reference", "--law", "jkr"], capsys)
    assert code == 70 and "Traceback (most recent call last)" in "\n".join(err), "--debug does the same"


def test_input_errors_keep_the_builtin_types_callers_catch(tmp_path):
    with pytest.raises(OSError) as missing:
        reduce.load_table(str(tmp_path / "none.csv"))
    assert isinstance(missing.value, InputError), "a missing reduced table is an input error"
    with pytest.raises(ValueError) as bad:
        params.load(overrides=["particle.radius_m=-1"])
    assert isinstance(bad.value, InputError), "a bad parameter value is an input error"


def test_help_states_the_exit_statuses(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "2 bad input" in text and "70 internal error" in text and "COHESIVE_DEM_DEBUG=1" in text, text


def test_module_entry_point_internal_error_without_traceback(tmp_path):
    """The real entry point, with a bug injected by a sitecustomize module: exit 70 and one line;
    with COHESIVE_DEM_DEBUG=1 the traceback."""
    (tmp_path / "sitecustomize.py").write_text(
        "from analysis.physics import contact\n"
        "def broken(*a, **k):\n    return 1 / 0\n"
        "contact.effective_modulus = broken\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), ROOT]))
    env.pop(DEBUG_ENV, None)
    cmd = [sys.executable, "-m", "analysis", "reference", "--law", "jkr", "--json"]
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    lines = proc.stderr.splitlines()
    assert proc.returncode == 70 and len(lines) == 1 and "ZeroDivisionError" in lines[0], \
        "expected exit 70 and one line, got %d: %r" % (proc.returncode, proc.stderr)
    assert "Traceback" not in proc.stderr
    env[DEBUG_ENV] = "1"
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    assert proc.returncode == 70 and "Traceback (most recent call last)" in proc.stderr, proc.stderr
