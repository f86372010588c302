"""Speed of one bulk tensile test (docs/physics.md#bulk-tensile-test), and what the averaging
window does to its strength.

    yade -n -x bench/bulk_speed.py [N_SPHERES] [SMOOTHING_SAMPLES ...]

runs the default material's uniaxial test (seed 1, rolling none) with N_SPHERES spheres (default
500) once per averaging window (bulk.smoothing_samples, default: the schema's), in one YADE
process, and prints per run: the wall time of the preparation and of the tension, the steps, the
cost per body-step [us], the strength and its ratio to eq (2), and, against the first window, the
relative change of the strength.  The issue's budget: one 500-sphere test <= 2 minutes on one core.
"""
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))   # yade -x runs the file: argv[0] is it


def main(argv):
    sys.path.insert(0, ROOT)
    from analysis.config import params
    from yade_scripts import bulk_scene
    n = int(argv[0]) if argv else 500
    windows = [int(a) for a in argv[1:]] or [None]
    out = tempfile.mkdtemp()
    first = None
    print("N %d; columns: window, wall s, steps, us per body-step, strength Pa, /eq2, change" % n)
    for w in windows:
        over = ["bulk.test=uniaxial", "bulk.n_spheres=%d" % n] + (["bulk.smoothing_samples=%d" % w] if w else [])
        p = params.load(None, overrides=over)
        t0 = time.monotonic()
        s = bulk_scene.run(p, out, "bench_w%s" % w)
        total = time.monotonic() - t0
        tension_steps = s["stages"]["tension"]["steps"]
        steps = s["steps"]
        per = total / (steps * n) * 1e6
        first = first or s["peak_stress_Pa"]
        print("%-6s %8.1f %9d %7.2f %10.4g %7.3g %+8.2f%%" % (
            w or p["bulk.smoothing_samples"], total, steps, per, s["peak_stress_Pa"], s["strength_ratio"],
            100 * (s["peak_stress_Pa"] / first - 1)), flush=True)
        print("       stages: compaction %d steps, unloading %d steps, tension %d steps; wall %.1f s"
              % (s["stages"]["compaction"]["steps"], s["stages"]["unloading"]["steps"], tension_steps,
                 s["wall_time_s"]), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
