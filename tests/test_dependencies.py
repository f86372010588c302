"""``python -m analysis`` under an interpreter that lacks a required package: one line naming the
package and the two ways out, exit status 2, no traceback (analysis/dependencies.py).  The
missing package is simulated by a stand-in on PYTHONPATH whose import fails as a missing one does."""
import pytest


def _run(run_cli, tmp_path, package, args):
    fake = tmp_path / package
    fake.mkdir()
    (fake / "__init__.py").write_text("raise ModuleNotFoundError(\"No module named '%s'\", name='%s')\n"
                                      % (package, package))
    return run_cli(*args, python_path=[tmp_path], timeout=120)


@pytest.mark.parametrize("package,args", [
    ("pandas", ["targets"]),
    ("matplotlib", ["plot", "no-such-table.csv"]),
])
def test_missing_package_is_one_line_with_the_ways_out(tmp_path, package, args, run_cli):
    proc = _run(run_cli, tmp_path, package, args)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2, "expected exit status 2, got %d: %s" % (proc.returncode, proc.stderr)
    assert len(lines) == 1 and "Traceback" not in proc.stderr, "expected one line, got:\n%s" % proc.stderr
    assert repr(package) in lines[0] and "./run_all.sh setup" in lines[0] and "pip install -e ." in lines[0], \
        "expected the package %r and both ways out in: %s" % (package, lines[0])
