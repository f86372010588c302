"""Helpers of the benchmark scripts: time pull-off runs in this YADE process, format tables.

SI units; wall times in seconds (ms in the printed tables).  Nothing here is timed itself.
Start-up (repository root, re-run inside YADE) is yade_scripts/bootstrap.py; CSV files are
written atomically (analysis.records.stability_map.write_map over analysis.records.io).
"""
import math
import os
import time

from analysis.report.format import markdown_table, number
from yade_scripts.bootstrap import ROOT
from analysis.records.stability_map import write_map
from analysis.simulation.summary import error_of  # noqa: F401  (used by the bench scripts)

RESULTS = os.path.join(ROOT, "bench", "results")


class Runner:
    """Times ``driver.run`` calls in this (YADE) process: parameters are resolved before the
    clock starts; ``repeats`` runs of a short case give the best (min) wall time."""

    def __init__(self, out_dir, write=False):
        from analysis.config import params
        from yade_scripts import driver
        self.params, self.driver = params, driver
        self.out_dir = out_dir
        self.write = write

    def load(self, overrides):
        return self.params.load(None, overrides=list(overrides.items()) if isinstance(overrides, dict) else overrides)

    def run(self, overrides, repeats=None, run_id="bench", scene_hook=None, write=None):
        p = self.load(overrides)
        write = self.write if write is None else write
        best, best_loop, s = math.inf, math.inf, None
        n = 1
        i = 0
        while i < n:
            t0 = time.perf_counter()
            s = self.driver.run(p, self.out_dir, run_id=run_id, write=write, scene_hook=scene_hook)
            w = time.perf_counter() - t0
            best = min(best, w)
            best_loop = min(best_loop, s["loop_time_s"])
            if i == 0:
                n = repeats if repeats is not None else (5 if s["steps"] < 500 else (3 if s["steps"] < 3000 else 1))
            i += 1
        s["bench_wall_s"] = best
        s["bench_loop_s"] = best_loop
        s["bench_repeats"] = n
        return s


def write_csv(path, rows, columns=None):
    """``rows`` (dicts) as CSV with ``columns`` (default: every key, sorted); returns ``path``."""
    return write_map(path, rows, columns or sorted({k for r in rows for k in r}))


def fmt(x):
    """A number with 3 significant digits, "-" when missing (the tables' default)."""
    return number(x, 3, missing="-")


def fixed(x, f):
    """``f % x`` for a printf format other than %.3g (e.g. "%.1e"), "-" when missing or not finite."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f % x


def table(headers, rows):
    """A plain-text table, columns padded (also valid Markdown)."""
    return markdown_table(headers, rows, align=True)


def limits_table(limits):
    """The stability map's measured limits (analysis.findings.stability.measured_limits) as a
    plain-text (Markdown) table."""
    header = ["map", "value", "stable up to", "unstable from", "measured", "lin. preload", "lin. pull-off", "status"]
    rows = [[m["map"], fmt(m["axis_value"]), fmt(m["stable_max_dtf"]), fmt(m["unstable_min_dtf"]),
             fmt(m["measured_dtf"]), fmt(m["lin_dtf_preload"]), fmt(m["lin_dtf_peak"]),
             m["status"] + (", outside theory" if m["outside_theory"] else "")] for m in limits]
    return table(header, rows)
