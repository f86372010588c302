"""Per-step cost of the run loop in one YADE process, to compare two source trees.

    yade -n -x bench/per_step.py TREE N

runs N JKR pull-offs (protocol pulloff, dt 0.05 of the Rayleigh step, default parameters) with
the driver of source tree TREE and prints one line: the median and the smallest loop time per
step [us], the steps and the peak forces (equal in both trees when behaviour is kept).  Alternate
the trees several times (e.g. a checkout of the base commit, then this one): the machine is noisy.
A restructuring's note quotes these numbers (README, "A restructuring keeps behaviour").
"""
import os
import statistics
import sys
import tempfile

DT_FRACTION = 0.05   # of the Rayleigh step: the bench's per-step section uses the same


def main(argv):
    if len(argv) != 2 or not argv[1].isdigit():
        sys.stderr.write("Error: usage: yade -n -x bench/per_step.py TREE N\n")
        return 2
    tree, n = os.path.abspath(argv[0]), int(argv[1])
    sys.path.insert(0, tree)
    os.chdir(tree)
    from analysis.config import params
    from yade_scripts import driver
    p = params.load(None, overrides=[("simulation.law", "jkr"), ("simulation.protocol", "pulloff"),
                                     ("simulation.dt_fraction", DT_FRACTION)])
    out = tempfile.mkdtemp()
    per_step_us, peaks, steps = [], set(), None
    for i in range(n):
        s = driver.run(p, out, run_id="r%d" % i, write=False)
        steps = s["steps"]
        per_step_us.append(1e6 * s["loop_time_s"] / steps)
        peaks.add(s["peak_tensile_force_N"])
    print("PERSTEP %s median %.3f us min %.3f us steps %d peaks %s"
          % (tree, statistics.median(per_step_us), min(per_step_us), steps, sorted(peaks)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
