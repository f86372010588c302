"""The CLI works from where the user stands (issue 17, section 3).

- ``python -m analysis`` run from another folder (PYTHONPATH on the clone) and the console
  script ``cohesive-dem`` (pyproject's ``[project.scripts]``, analysis.__main__.main) take every
  relative path the user types against the folder it is typed in, and the commands they print
  for the user to type next work from there;
- ``run_all.sh``, which cd's into the clone, makes the caller's relative path arguments absolute
  first (checked with a stand-in interpreter that records what it is given: no study runs);
- an interpreter without the packages names the one that has them (analysis/dependencies.py).

Only commands that start no YADE: init, validate, targets, sweep --table/--list.
"""
import json
import os
import subprocess
import sys
import tomllib

import pytest

from analysis import dependencies

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUN_ALL = os.path.join(ROOT, "run_all.sh")
PULLOFF = os.path.join(ROOT, "yade_scripts", "pulloff.py")


def _env(**extra):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=ROOT)
    env.pop("VIRTUAL_ENV", None)
    env.update(extra)
    return env


def _run(cmd, cwd, env=None):
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120, env=env or _env())
    assert proc.returncode == 0, "expected exit 0 from %s in %s, got %d:\n%s%s" % (
        " ".join(cmd), cwd, proc.returncode, proc.stdout, proc.stderr)
    return proc


def _clone_files():
    return {f for f in os.listdir(ROOT)}


def test_python_m_analysis_from_another_folder_writes_and_reads_there(tmp_path):
    before = _clone_files()
    py = [sys.executable, "-m", "analysis"]
    init = _run(py + ["init", "mypowder"], tmp_path)
    assert (tmp_path / "mypowder" / "params.yaml").is_file(), "expected init to write mypowder/params.yaml in %s" % tmp_path
    assert "%s --params mypowder/params.yaml" % RUN_ALL in init.stdout, \
        "expected the next step to name run_all.sh by its absolute path %s (not ./run_all.sh) from outside " \
        "the clone, got:\n%s" % (RUN_ALL, init.stdout)
    _run(py + ["validate", "mypowder/params.yaml"], tmp_path)
    targets = json.loads(_run(py + ["targets", "--params", "mypowder/params.yaml", "--json"], tmp_path).stdout)
    assert targets, "expected the targets of mypowder/params.yaml as JSON"
    sweep = _run(py + ["sweep", "--params", "mypowder/params.yaml", "--table", "t.table", "--list", "runs.json",
                       "--runs-dir", "res/runs"], tmp_path)
    table = (tmp_path / "t.table").read_text()
    for want in (str(tmp_path / "mypowder" / "params.yaml"), str(tmp_path / "res" / "runs")):
        assert want in table, "expected the table to carry %s (resolved against the caller's folder)" % want
    assert (tmp_path / "runs.json").is_file(), "expected the run list at %s" % (tmp_path / "runs.json")
    assert "yade-batch t.table %s" % PULLOFF in sweep.stdout, \
        "expected the printed yade-batch command to name %s absolutely, got:\n%s" % (PULLOFF, sweep.stdout)
    assert _clone_files() == before, "expected nothing new in the clone, got %s" % (_clone_files() - before)


def test_console_script_entry_point_from_another_folder(tmp_path):
    with open(os.path.join(ROOT, "pyproject.toml"), "rb") as fh:
        scripts = tomllib.load(fh)["project"]["scripts"]
    assert scripts == {"cohesive-dem": "analysis.__main__:main"}, \
        "expected cohesive-dem = analysis.__main__:main, got %s" % scripts
    # what pip's generated wrapper does: import the entry point and exit with its status
    wrapper = "import sys; sys.argv[0] = 'cohesive-dem'; from analysis.__main__ import main; sys.exit(main())"
    proc = _run([sys.executable, "-c", wrapper, "init", "sub/powder"], tmp_path)
    assert (tmp_path / "sub" / "powder" / "params.yaml").is_file(), "expected sub/powder/params.yaml in %s" % tmp_path
    assert "cohesive-dem validate sub/powder/params.yaml" in proc.stdout, \
        "expected the next step typed as the console script, got:\n%s" % proc.stdout
    usage = _run([sys.executable, "-c", wrapper, "--help"], tmp_path).stdout
    assert usage.startswith("usage: cohesive-dem "), "expected the usage line of cohesive-dem, got: %s" % usage[:80]


def test_editable_install_gives_a_cohesive_dem_that_works_anywhere(tmp_path):
    """pip install -e into a throw-away virtual environment (system site-packages, no network:
    --no-deps --no-build-isolation), then cohesive-dem from a folder outside the clone."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)], check=True,
                   timeout=120)
    pip = subprocess.run([sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "-q",
                          "--no-deps", "--no-build-isolation", "-e", ROOT], capture_output=True, text=True,
                         timeout=300, env=_env(PYTHONPATH=""))
    if pip.returncode != 0 and ("no such option" in pip.stderr or "No module named pip" in pip.stderr):
        pytest.skip("this pip cannot install into another interpreter: %s" % pip.stderr.strip()[-200:])
    assert pip.returncode == 0, "expected pip install -e to succeed:\n%s" % pip.stderr
    here = tmp_path / "elsewhere"
    here.mkdir()
    exe = str(venv / "bin" / "cohesive-dem")
    _run([exe, "init", "p"], here, env=_env(PYTHONPATH=""))
    assert (here / "p" / "params.yaml").is_file(), "expected the installed cohesive-dem to write p/params.yaml in %s" % here
    out = _run([exe, "validate", "p/params.yaml"], here, env=_env(PYTHONPATH="")).stdout
    assert "valid" in out, "expected p/params.yaml valid, got: %s" % out


# ------------------------------------------------------------------ run_all.sh ---------------
_RECORDER = """#!/bin/sh
# stand-in interpreter: every import check succeeds; any other call records its folder and arguments
case "$1" in -c) exit 0 ;; esac
pwd > "%(out)s"
for a in "$@"; do printf '%%s\\n' "$a" >> "%(out)s"; done
"""


def _run_all(tmp_path, *args):
    out = tmp_path / "recorded.txt"
    fake = tmp_path / "python"
    fake.write_text(_RECORDER % {"out": out})
    fake.chmod(0o755)
    here = tmp_path / "caller"
    here.mkdir(exist_ok=True)
    _run(["bash", RUN_ALL] + list(args), here, env=_env(PYTHON=str(fake)))
    lines = out.read_text().splitlines()
    return here, lines[0], lines[1:]


def test_run_all_resolves_the_callers_relative_paths(tmp_path):
    here, cwd, argv = _run_all(tmp_path, "--params", "mypowder/params.yaml", "--results-dir=mypowder/results",
                               "--jobs", "2", "--set", "simulation.law=jkr", "--runs-dir", "/abs/runs")
    assert cwd == ROOT, "expected run_all.sh to run the study from the clone %s, got %s" % (ROOT, cwd)
    want = ["-m", "analysis", "study", "--params", str(here / "mypowder" / "params.yaml"),
            "--results-dir=%s" % (here / "mypowder" / "results"), "--jobs", "2", "--set", "simulation.law=jkr",
            "--runs-dir", "/abs/runs"]
    assert argv == want, "expected the caller's relative paths made absolute:\n%s\ngot\n%s" % (want, argv)


def test_run_all_test_resolves_a_test_file_of_the_callers_folder(tmp_path):
    here = tmp_path / "caller"
    (here / "mine").mkdir(parents=True)
    (here / "mine" / "test_x.py").write_text("")
    _, cwd, argv = _run_all(tmp_path, "test", "mine/test_x.py::test_y", "-m", "not yade", "-k", "mine",
                            "--junitxml", "out.xml", "--basetemp=tmp", "tests/test_params.py")
    # -k's value is an expression, not the folder mine/; tests/test_params.py is not in the
    # caller's folder: the clone's
    want = ["-m", "pytest", "-ra", "%s::test_y" % (here / "mine" / "test_x.py"), "-m", "not yade", "-k", "mine",
            "--junitxml", str(here / "out.xml"), "--basetemp=%s" % (here / "tmp"), "tests/test_params.py", "tests"]
    assert cwd == ROOT and argv == want, "expected pytest in %s with %s, got %s with %s" % (ROOT, want, cwd, argv)


def test_run_all_without_arguments_keeps_the_clones_defaults(tmp_path):
    _, cwd, argv = _run_all(tmp_path)
    assert (cwd, argv) == (ROOT, ["-m", "analysis", "study"]), \
        "expected 'python -m analysis study' in %s (defaults: the clone's), got %s in %s" % (ROOT, argv, cwd)


# ------------------------------------------------------------------ the missing package -------
def test_missing_package_names_the_interpreter_that_has_them(monkeypatch):
    monkeypatch.setattr(dependencies.sys, "executable", "/opt/other/bin/python3")
    monkeypatch.delenv("PYTHON", raising=False)
    monkeypatch.setattr(dependencies, "has_required_packages", lambda python: python == "/usr/bin/python3")
    monkeypatch.setattr(dependencies.os, "access", lambda path, mode: True)
    line = dependencies.missing_package_message("pandas")
    for want in ("'pandas'", "/opt/other/bin/python3 cannot import", "/usr/bin/python3 has every package",
                 "'/usr/bin/python3 -m analysis ...'", "pip install -e ."):
        assert want in line, "expected %r in: %s" % (want, line)
    assert "run_all.sh setup" not in line, "expected no './run_all.sh setup' when /usr/bin/python3 has the packages: %s" % line


def test_missing_package_without_any_interpreter_suggests_setup(monkeypatch):
    monkeypatch.setattr(dependencies.sys, "executable", "/opt/other/bin/python3")
    monkeypatch.setattr(dependencies, "has_required_packages", lambda python: False)
    line = dependencies.missing_package_message("scipy")
    assert "run ./run_all.sh setup (installs python3-scipy for /usr/bin/python3)" in line and "has every" not in line, \
        "expected the set-up way out when no interpreter has the packages: %s" % line


def test_python_m_analysis_names_the_interpreter_given_as_PYTHON(tmp_path):
    """End to end through analysis/__main__.py: pandas made unimportable by a stand-in on
    PYTHONPATH, and $PYTHON a stand-in interpreter whose import check succeeds."""
    fake_pandas = tmp_path / "pandas"
    fake_pandas.mkdir()
    (fake_pandas / "__init__.py").write_text("raise ModuleNotFoundError(\"No module named 'pandas'\", name='pandas')\n")
    good = tmp_path / "good-python"
    good.write_text("#!/bin/sh\nexit 0\n")
    good.chmod(0o755)
    proc = subprocess.run([sys.executable, "-m", "analysis", "targets"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=120, env=_env(PYTHONPATH=os.pathsep.join([str(tmp_path), ROOT]), PYTHON=str(good)))
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, "expected one line and exit 2, got %d:\n%s" % (
        proc.returncode, proc.stderr)
    assert "%s has every package" % good in lines[0] and "(./run_all.sh uses it)" in lines[0], \
        "expected the line to name %s (given as $PYTHON, which run_all.sh uses): %s" % (good, lines[0])
