"""Regenerate the stored reference files under tests/data/ (never edit them by hand).

Usage (from the repository root, Debian's interpreter; YADE on PATH):

    /usr/bin/python3 tests/data/regenerate.py constant_speed [--root TREE]

``constant_speed`` runs the default (auto) plate-speed schedule's cases below in ONE YADE process
(``yade -n -x yade_scripts/run_batch.py``) from the source tree TREE (default: this clone) and
writes tests/data/constant_speed_reference.json: the run summaries without their timings and
paths, and the provenance (command, the tree's commit and whether it had local changes, the date,
the YADE version, the tolerance the test applies).  tests/test_yade_constant_speed.py compares
the tree's summaries with it key by key.  Regenerate only when a change of these records is
intended, and say so in the commit.
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BATCH = os.path.join("yade_scripts", "run_batch.py")
CONSTANT_SPEED_FILE = os.path.join(HERE, "constant_speed_reference.json")

#: default (auto) schedule runs: the JKR pull-off, the seed protocol, linear cohesion at 40 % of dt_R
CONSTANT_SPEED_CASES = {"auto_jkr": {}, "auto_seed": {"simulation.protocol": "seed"},
                        "auto_linear": {"simulation.law": "linear", "simulation.dt_fraction": 0.4}}
#: summary keys that depend on the machine or the output folder, not on the physics
VOLATILE_KEYS = ("wall_time_s", "loop_time_s", "us_per_step", "summary_path", "params_file")


def run_batch(root, cases, out_dir, yade="yade"):
    """Run ``cases`` ({run_id: overrides}) in one YADE process from the tree ``root``; the
    summaries by run id."""
    spec = os.path.join(out_dir, "batch.json")
    with open(spec, "w") as fh:
        json.dump({"params": None, "runs": [{"run_id": k, "overrides": v} for k, v in cases.items()]}, fh)
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONDONTWRITEBYTECODE="1")
    env.pop("VIRTUAL_ENV", None)
    proc = subprocess.run([yade, "-n", "-x", os.path.join(root, BATCH), spec, out_dir], cwd=root,
                          capture_output=True, text=True, timeout=900, env=env)
    if proc.returncode != 0:
        raise RuntimeError("run_batch.py: exit %d\n%s" % (proc.returncode, proc.stderr[-3000:]))
    summaries = {}
    for rid in cases:
        with open(os.path.join(out_dir, rid + ".json")) as fh:
            summaries[rid] = json.load(fh)
    return summaries


def _git(root, *args):
    try:
        return subprocess.run(["git", "-C", root] + list(args), capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def _yade_version():
    try:
        out = subprocess.run(["yade", "--version"], capture_output=True, text=True, timeout=60).stdout
    except OSError:
        return None
    return out.strip().splitlines()[-1] if out.strip() else None


def constant_speed(root):
    with tempfile.TemporaryDirectory() as out:
        summaries = run_batch(root, CONSTANT_SPEED_CASES, out)
    kept = {rid: {k: v for k, v in s.items() if k not in VOLATILE_KEYS} for rid, s in summaries.items()}
    commit = _git(root, "rev-parse", "HEAD")
    dirty = _git(root, "status", "--porcelain", "--untracked-files=no")
    ref = {
        "provenance": {
            "what": "summaries of the default (auto) plate-speed schedule, one YADE process "
                    "(yade_scripts/run_batch.py), params/default.yaml with the overrides in 'cases'",
            "command": "/usr/bin/python3 tests/data/regenerate.py constant_speed --root %s" % root,
            "commit": commit,
            "tree_had_local_changes": bool(dirty) if dirty is not None else None,
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "yade": _yade_version(),
            "tolerance": "exact: every stored key equal (floats bit for bit through the JSON round "
                         "trip); keys missing here are new and not compared",
            "not_stored": list(VOLATILE_KEYS),
        },
        "cases": CONSTANT_SPEED_CASES,
        "summaries": kept,
    }
    with open(CONSTANT_SPEED_FILE, "w") as fh:
        json.dump(ref, fh, indent=1)   # key order kept: "overrides" is a list in case order
        fh.write("\n")
    return CONSTANT_SPEED_FILE


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("which", choices=["constant_speed"])
    ap.add_argument("--root", default=ROOT, help="source tree to run (default: this clone)")
    args = ap.parse_args(argv)
    path = constant_speed(os.path.abspath(args.root))
    print("wrote %s" % os.path.relpath(path, os.getcwd()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
