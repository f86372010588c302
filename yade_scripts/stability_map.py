# -*- coding: utf-8 -*-
"""Stability stress test of the pull-off run: a map over the time step and one parameter at a time.

Usage
    yade -n -x yade_scripts/stability_map.py [--quick] [--out DIR] [--params FILE]

Each map crosses the time-step fraction (0.01 to 10 Rayleigh steps) with one of: surface energy
(1e-3 to 500 J/m2), cohesion energy density (linear law), plate speed (fast_speed_ratio), Young's
modulus (1e6 to 1e11 Pa, plates alike), radius (1 um to 1 mm); the rest from the parameter file
(default params/default.yaml).  Every run is either stable (with its relative error) or flagged
``unstable`` by the driver's guard (no force reported).  Between the last stable and the first
unstable fraction the limit is refined by bisection (full mode; ``--quick``: a coarse map, no
bisection).  The runs are made with ``simulation.linear_stability_guard: off``, so that what is
measured is the run-time guard (the default guard rejects a run above the linearised limit before
it starts).  Beside each point: the linearised limits of analysis.numerics.stability (at the
preload and at the pull-off) and the Rayleigh step (1).  Writes DIR/stability_map.csv (columns
analysis.findings.stability.MAP_COLUMNS, then peak_tensile_force_N) and nothing else (the runs
write no files): the findings and the figure are the report's (DIR/stability.md and
DIR/stability_map.png by analysis.report.stability_section.write_fragment, which the study and
bench/stability_map.py call on this CSV).  SI units.  Exit status 0, 2 for bad arguments.
"""
import math
import os
import sys
import time
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
from yade_scripts import bootstrap  # noqa: E402

DTF_FULL = [0.01, 0.03, 0.1, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0]
DTF_QUICK = [0.03, 0.3, 1.0, 2.0, 5.0, 10.0]
#: Bisection steps between the last stable and the first unstable fraction (full mode).
BISECTIONS = 4
MAP_CSV = "stability_map.csv"

#: name -> (law, protocol, axis label, parameter key(s), full values, quick values)
MAPS = {
    "surface energy": ("jkr", "pulloff", "gamma [J/m2]", ("jkr.surface_energy_J_m2",),
                       [1e-3, 1e-2, 0.05, 0.5, 5.0, 50.0, 170.0, 500.0], [1e-3, 0.05, 5.0, 170.0, 500.0]),
    "energy density": ("linear", "pulloff", "k [J/m3]", ("linear.energy_density_J_m3",),
                       [3e4, 1e5, 2e5, 1e6, 3e6, 1e7], [2e5, 1e6, 1e7]),
    "plate speed": ("jkr", "pulloff", "fast_speed_ratio [char. overlaps / natural time]",
                    ("simulation.fast_speed_ratio",), [0.05, 0.1, 0.2, 0.5, 1.0, 2.0], [0.1, 0.5, 2.0]),
    "Young's modulus": ("jkr", "pulloff", "E [Pa]", ("particle.youngs_modulus_Pa", "plate.youngs_modulus_Pa"),
                        [1e6, 1e7, 1e8, 2.5e8, 1e9, 1e10, 1e11], [1e6, 2.5e8, 1e11]),
    "radius": ("jkr", "pulloff", "R [m]", ("particle.radius_m",), [1e-6, 1e-5, 5e-5, 1e-4, 1e-3],
               [1e-6, 5e-5, 1e-3]),
    "seed: surface energy": ("jkr", "seed", "gamma [J/m2]", ("jkr.surface_energy_J_m2",),
                             [1e-3, 0.05, 5.0, 170.0], [0.05, 170.0]),
    "kinematic: surface energy": ("jkr", "kinematic", "gamma [J/m2]", ("jkr.surface_energy_J_m2",),
                                  [0.05, 170.0], [0.05]),
}


def map_point(name, value, dtf, params_path=None):
    """One run of map ``name`` at axis ``value`` and time-step fraction ``dtf``: its map row."""
    from analysis.config import params
    from analysis.findings import stability
    from analysis.simulation import context
    from analysis.simulation.summary import error_of
    from yade_scripts import driver
    law, protocol, axis, keys, _, _ = MAPS[name]
    o = {"simulation.law": law, "simulation.protocol": protocol, "simulation.dt_fraction": dtf,
         "simulation.log_stride": 10 ** 9, "simulation.linear_stability_guard": "off"}
    for k in keys:
        o[k] = value
    p = params.load(params_path, overrides=list(o.items()))
    ctx = context.resolve(p)
    lin, dt_R = ctx.guard.linear_limits, ctx.time.dt_rayleigh_s
    t0 = time.perf_counter()
    s = driver.run(p, "", run_id="map", write=False)
    wall = time.perf_counter() - t0
    pre = ctx.schedule.d_preload / ctx.bodies.radius_m

    def frac(state, key):
        v = lin.get(state, {}).get(key)
        return None if v is None else v / dt_R

    e, b, _ = error_of(s)
    return {
        "map": name, "axis": axis, "axis_value": value, "law": law, "protocol": protocol, "dt_fraction": dtf,
        "outcome": s["outcome"], "status": stability.classify(s["outcome"], dtf, frac("preload", "dt_crit_s")),
        "outside_theory": stability.outside_theory(pre), "relative_error": e,
        "sampling_error_bound": b, "steps": s["steps"], "wall_s": wall, "preload_overlap_over_radius": pre,
        "lin_dtf_preload": frac("preload", "dt_crit_s"), "lin_dtf_peak": frac("peak", "dt_crit_s"),
        "lin_dtf_preload_undamped": frac("preload", "dt_crit_undamped_s"),
        "zeta_preload": lin["preload"]["zeta"],
        "natural_time_over_dt_rayleigh": (lin["preload"]["natural_time_s"] or math.nan) / dt_R,
        "reason": s["outcome_reason"][:160],
        "peak_tensile_force_N": s["peak_tensile_force_N"],
    }


def map_line(name, value, dtfs, bisections, params_path=None):
    """The runs of map ``name`` at one axis value: every fraction of ``dtfs``, then ``bisections``
    log-bisection steps between the last stable and the first unstable fraction."""
    rows = [map_point(name, value, dtf, params_path) for dtf in dtfs]
    lo = hi = None
    for r in sorted(rows, key=lambda r: r["dt_fraction"]):
        if r["outcome"] == "unstable":
            hi = r["dt_fraction"]
            break
        lo = r["dt_fraction"]
    if lo is not None and hi is not None:
        for _ in range(bisections):
            mid = math.sqrt(lo * hi)
            r = map_point(name, value, mid, params_path)
            rows.append(r)
            if r["outcome"] == "unstable":
                hi = mid
            else:
                lo = mid
    return rows


def run_map(out_dir, quick=False, params_path=None, bisections=None, maps=None, stream=sys.stdout):
    """Run the maps (all, or those named in ``maps``) and write ``out_dir``/stability_map.csv;
    returns (rows, the CSV's path)."""
    from analysis.findings import stability
    from analysis.records.stability_map import write_map
    os.makedirs(out_dir, exist_ok=True)
    dtfs = DTF_QUICK if quick else DTF_FULL
    bisections = (0 if quick else BISECTIONS) if bisections is None else bisections
    rows = []
    t0 = time.monotonic()
    for name, spec in MAPS.items():
        if maps is not None and name not in maps:
            continue
        for value in (spec[5] if quick else spec[4]):
            rows += map_line(name, value, dtfs, bisections, params_path)
        stream.write("  map %-26s %4d runs so far (%.0f s)\n" % (name, len(rows), time.monotonic() - t0))
        stream.flush()
    path = write_map(os.path.join(out_dir, MAP_CSV), rows, list(stability.MAP_COLUMNS) + ["peak_tensile_force_N"])
    return rows, path


def build_parser(prog="yade -n -x yade_scripts/stability_map.py"):
    import argparse
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="coarse map, no bisection (< 30 s)")
    ap.add_argument("--out", default=os.path.join(bootstrap.ROOT, "bench", "results"),
                    help="output directory (default bench/results)")
    ap.add_argument("--params", default=None, metavar="FILE", help="parameter YAML (default params/default.yaml)")
    return ap


def main(argv):
    args = build_parser().parse_args(argv)
    if args.params is not None and not os.path.isfile(args.params):
        sys.stderr.write("Error: --params %r: no such file\n" % args.params)
        return 2
    rows, path = run_map(os.path.abspath(args.out), args.quick, args.params)
    sys.stdout.write("stability map: %d runs; %s\n" % (len(rows), path))
    return 0


if bootstrap.is_entry(__name__, "yade_scripts/stability_map.py"):
    sys.exit(main(bootstrap.script_argv("yade_scripts/stability_map.py")))
