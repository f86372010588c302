# -*- coding: utf-8 -*-
"""Benchmark of the pull-off run: run time against error, cost per step and per run, lean scenes.

Usage
    python3 bench/run_bench.py [--quick | --smoke] [--out DIR] [--no-readme] [--no-study]
    (re-runs itself as ``yade -n -x bench/run_bench.py ...``, one thread; or call that directly)

    full (default)  a few minutes: the grid below, the default study of run_all.sh timed, the
                    stability map with bisection; rewrites the README's bench-table block
    --quick         < 60 s: a coarse grid, no study, the coarse stability map
    --smoke         seconds: a handful of runs through every code path (the test suite uses it)

Sections (each prints a table; everything lands in DIR, default bench/results/, git-ignored):
 1. grid: for each law (jkr, linear, dmt) and protocol (pulloff, kinematic, seed), wall time per
    run (batched in this process, best of several for short runs) and relative error of the peak
    against the analytic reference, over the time-step fraction, the plate speed
    (simulation.fast_speed_ratio) and the requested tolerance (simulation.tolerance); the former
    fixed slow schedule for reference.  grid.csv, pareto.png (error against wall time per run).
 2. cheapest: per law and protocol, the cheapest setting whose error (and the run's own sampling
    bound) is at most 1e-3, 1e-4, 1e-5.  cheapest.csv.
 3. cost per step: YADE's engine timing (O.timingEnabled, execTime per engine), the Python call
    of O.step(), the user law (replayed on the run's own overlaps) and the driver loop's share.
 4. cost per run: one YADE process per run (pulloff.py) against many runs per process
    (driver.run in this process; run_batch.py), and the fixed costs of a run.
 5. lean scene: each skipped piece measured on and off (collider + interaction loop with a
    tangential law, rotations, 4-facet plates, gravity, logging stride and file output, early
    stop, initial gap, speed schedule).
 6. targets: JKR pull-off to <= 1e-5 in <= 2 ms batched; the default study in <= 60 s.
 7. stability map (yade_scripts/stability_map.py): stability.md, stability_map.png, stability_map.csv.
 8. the paper's conditions (params/paper.yaml's EDEM-faithful set-up at 170 J/m2): steps, time per
    run and per step over the time step, with the output interval and with every step saved.
    paper_conditions.csv.
Timings are of this machine, one core per run (OMP_NUM_THREADS=1); wall times are seconds in the
CSVs, ms in the tables.  SI units otherwise.
"""
import json
import math
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
from yade_scripts import bootstrap  # noqa: E402
from bench import common  # noqa: E402
from analysis.records.io import atomic_file, atomic_write_json, atomic_write_text  # noqa: E402

ROOT = bootstrap.ROOT
README = os.path.join(ROOT, "README.md")
BLOCK_BEGIN, BLOCK_END = "<!-- bench-table:begin -->", "<!-- bench-table:end -->"

LAWS = ("jkr", "linear", "dmt")
PROTOCOLS = ("pulloff", "kinematic", "seed")
TARGETS = (1e-3, 1e-4, 1e-5)
TARGET_RUN_S = 2e-3        # a JKR pull-off to <= 1e-5 in <= 2 ms, batched
TARGET_STUDY_S = 60.0      # the default study of run_all.sh

GRIDS = {
    "full": {"dtf": [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0, 3.0],
             "alpha": [0.1, 0.2, 0.5, 1.0], "tol": [1e-3, 1e-4, 1e-5, 1e-6, 1e-7],
             "fixed": [("jkr", "pulloff", 0.02), ("jkr", "pulloff", 0.2), ("jkr", "pulloff", 1.0),
                       ("linear", "pulloff", 0.2), ("dmt", "pulloff", 0.2)]},
    "quick": {"dtf": [0.02, 0.2, 0.5, 1.0, 1.5, 2.0], "alpha": [0.2, 0.5, 1.0], "tol": [1e-4, 1e-6],
              "fixed": [("jkr", "pulloff", 0.2)]},
    "smoke": {"dtf": [0.2, 1.0], "alpha": [0.5], "tol": [1e-5], "fixed": []},
}
SMOKE_PAIRS = (("jkr", "pulloff"), ("dmt", "pulloff"))


def _say(text=""):
    sys.stdout.write(text + "\n")
    sys.stdout.flush()


def _row(s, **extra):
    e, b, m = common.error_of(s)
    r = {"law": s["law"], "protocol": s["protocol"], "dt_fraction": s["dt_fraction"],
         "fast_speed_ratio": s["params"]["simulation.fast_speed_ratio"], "tolerance": s["params"]["simulation.tolerance"],
         "schedule": s["params"]["simulation.speed_schedule"], "outcome": s["outcome"], "steps": s["steps"],
         "wall_s": s["bench_wall_s"], "repeats": s["bench_repeats"],
         "us_per_step": 1e6 * s["bench_loop_s"] / max(1, s["steps"]), "relative_error": e, "sampling_error_bound": b,
         "error_max": m, "peak_tensile_force_N": s["peak_tensile_force_N"], "reference_force_N": s["reference_force_N"],
         "natural_time_over_dt": (s["natural_time_s"] / s["dt_s"]) if s.get("natural_time_s") else None}
    r.update(extra)
    return r


# ---------------------------------------------------------------- 1. grid ---------------------
def section_grid(runner, mode, out):
    g = GRIDS[mode]
    pairs = SMOKE_PAIRS if mode == "smoke" else [(l, p) for l in LAWS for p in PROTOCOLS]
    rows = []
    t0 = time.monotonic()
    for law, proto in pairs:
        for dtf in g["dtf"]:
            for a in g["alpha"]:
                for tol in g["tol"]:
                    s = runner.run({"simulation.law": law, "simulation.protocol": proto, "simulation.dt_fraction": dtf,
                                    "simulation.fast_speed_ratio": a, "simulation.tolerance": tol,
                                    "simulation.log_stride": 10 ** 9})
                    rows.append(_row(s))
        _say("  grid %-7s %-9s done (%d runs, %.0f s)" % (law, proto, len(rows), time.monotonic() - t0))
    for law, proto, dtf in g["fixed"]:
        s = runner.run({"simulation.law": law, "simulation.protocol": proto, "simulation.dt_fraction": dtf,
                        "simulation.speed_schedule": "fixed", "simulation.log_stride": 10 ** 9}, repeats=1)
        rows.append(_row(s))
    common.write_csv(os.path.join(out, "grid.csv"), rows, list(rows[0]))
    # the table: per law/protocol, rows dt fraction, columns plate speed, at the default tolerance
    tol0 = 1e-6 if 1e-6 in g["tol"] else g["tol"][len(g["tol"]) // 2]
    for law, proto in pairs:
        sub = [r for r in rows if r["law"] == law and r["protocol"] == proto and r["schedule"] == "auto"
               and r["tolerance"] == tol0]
        if not sub:
            continue
        _say("\n%s / %s, tolerance %g: steps, wall ms, relative error (by dt fraction and fast_speed_ratio)"
             % (law, proto, tol0))
        hdr = ["dt fraction"] + ["speed %g" % a for a in g["alpha"]]
        trs = []
        for dtf in g["dtf"]:
            cells = [common.fmt(dtf)]
            for a in g["alpha"]:
                r = [x for x in sub if x["dt_fraction"] == dtf and x["fast_speed_ratio"] == a]
                if not r:
                    cells.append("-")
                    continue
                r = r[0]
                if r["outcome"] == "unstable":
                    cells.append("unstable")
                else:
                    cells.append("%d, %.2f, %s%s" % (r["steps"], 1e3 * r["wall_s"], common.fixed(r["relative_error"], "%.1e"),
                                                      "" if r["outcome"] == "pulled-off" else " (%s)" % r["outcome"]))
            trs.append(cells)
        _say(common.table(hdr, trs))
    fx = [r for r in rows if r["schedule"] == "fixed"]
    if fx:
        _say("\nformer fixed schedule (speed_ratio 1e-3 per Rayleigh step, 200-step ramps):")
        _say(common.table(["law", "protocol", "dt fraction", "steps", "wall ms", "rel. error"],
                          [[r["law"], r["protocol"], common.fmt(r["dt_fraction"]), r["steps"], "%.1f" % (1e3 * r["wall_s"]),
                            common.fixed(r["relative_error"], "%.1e")] for r in fx]))
    pareto_figure(rows, os.path.join(out, "pareto.png"))
    return rows


def pareto_front(points):
    """(wall, err) points -> the Pareto front (no other point is both faster and more accurate)."""
    front, best = [], math.inf
    for w, e in sorted(points):
        if e < best:
            front.append((w, e))
            best = e
    return front


def pareto_figure(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    laws = [l for l in LAWS if any(r["law"] == l for r in rows)]
    fig, axes = plt.subplots(1, len(laws), figsize=(5.0 * len(laws), 4.2), squeeze=False, constrained_layout=True)
    colors = {"pulloff": "tab:blue", "kinematic": "tab:green", "seed": "tab:orange"}
    for ax, law in zip(axes[0], laws):
        for proto in PROTOCOLS:
            sub = [r for r in rows if r["law"] == law and r["protocol"] == proto and r["error_max"] is not None
                   and r["outcome"] == "pulled-off"]
            if not sub:
                continue
            auto = [r for r in sub if r["schedule"] == "auto"]
            pts = [(1e3 * r["wall_s"], max(r["error_max"], 1e-16)) for r in auto]
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=9, alpha=0.45, color=colors[proto], label=proto)
            fr = pareto_front(pts)
            if fr:
                ax.step([p[0] for p in fr], [p[1] for p in fr], where="post", color=colors[proto], lw=1.4)
            fx = [r for r in sub if r["schedule"] == "fixed"]
            if fx:
                ax.scatter([1e3 * r["wall_s"] for r in fx], [max(r["error_max"], 1e-16) for r in fx], marker="*",
                           s=120, color=colors[proto], edgecolor="k", label="%s, former fixed schedule" % proto)
        for t in TARGETS:
            ax.axhline(t, color="0.5", lw=0.7, ls=":")
        if law == "jkr":
            ax.axvline(1e3 * TARGET_RUN_S, color="tab:red", lw=0.8, ls="--", label="2 ms target")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time per run, batched [ms]")
        ax.set_ylabel("max(relative error, sampling bound)")
        ax.set_title("%s: error against run time (line: Pareto front)" % law, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    with atomic_file(path, binary=True) as fh:
        fig.savefig(fh, format="png", dpi=120)
    plt.close(fig)
    return path


# ---------------------------------------------------------------- 2. cheapest -----------------
def section_cheapest(rows, out):
    out_rows = []
    for law in LAWS:
        for proto in PROTOCOLS:
            sub = [r for r in rows if r["law"] == law and r["protocol"] == proto and r["outcome"] == "pulled-off"
                   and r["error_max"] is not None and r["schedule"] == "auto"]
            if not sub:
                continue
            for t in TARGETS:
                ok = [r for r in sub if r["error_max"] <= t]
                if not ok:
                    out_rows.append({"law": law, "protocol": proto, "target": t})
                    continue
                b = min(ok, key=lambda r: r["wall_s"])
                out_rows.append({"law": law, "protocol": proto, "target": t, "dt_fraction": b["dt_fraction"],
                                 "fast_speed_ratio": b["fast_speed_ratio"], "tolerance": b["tolerance"],
                                 "steps": b["steps"], "wall_s": b["wall_s"], "relative_error": b["relative_error"],
                                 "sampling_error_bound": b["sampling_error_bound"]})
    common.write_csv(os.path.join(out, "cheapest.csv"), out_rows,
                     ["law", "protocol", "target", "dt_fraction", "fast_speed_ratio", "tolerance", "steps", "wall_s",
                      "relative_error", "sampling_error_bound"])
    _say("\ncheapest setting reaching each error (error and the run's sampling bound both below it):")
    _say(common.table(["law", "protocol", "target", "dt fraction", "speed", "tolerance", "steps", "wall ms", "rel. error",
                       "bound"],
                      [[r["law"], r["protocol"], "%g" % r["target"], common.fmt(r.get("dt_fraction")),
                        common.fmt(r.get("fast_speed_ratio")), common.fixed(r.get("tolerance"), "%g"),
                        r.get("steps", "-"), common.fixed(None if r.get("wall_s") is None else 1e3 * r["wall_s"], "%.2f"),
                        common.fixed(r.get("relative_error"), "%.1e"), common.fixed(r.get("sampling_error_bound"), "%.1e")]
                       for r in out_rows]))
    return out_rows


# ---------------------------------------------------------------- 3. cost per step ------------
def _timing_hook(sc):
    from yade import O
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
        e.execCount = 0


def section_step(runner, setting, out, steps_bare=20000):
    from yade import O
    from analysis.simulation import context
    import numpy as np
    base = dict(setting, **{"simulation.log_stride": 10 ** 9})
    s = runner.run(base, repeats=5)
    loop_us = 1e6 * s["bench_loop_s"] / s["steps"]
    # engine timing (adds its own overhead; shares only)
    s_t = runner.run(base, repeats=1, scene_hook=_timing_hook)
    engines = [(type(e).__name__, e.execTime * 1e-3 / max(1, s_t["steps"])) for e in O.engines]
    O.timingEnabled = False
    engine_us = sum(v for _, v in engines)
    # bare O.step() calls from Python on the lean scene (no law, no loop bookkeeping)
    O.engines[1].velocity = 0.0
    for _ in range(200):
        O.step()
    t0 = time.perf_counter()
    for _ in range(steps_bare):
        O.step()
    ostep_us = 1e6 * (time.perf_counter() - t0) / steps_bare
    # the Python call itself: O.step() with no engine
    engines_saved = list(O.engines)
    O.engines = []
    t0 = time.perf_counter()
    for _ in range(steps_bare):
        O.step()
    empty_us = 1e6 * (time.perf_counter() - t0) / steps_bare
    O.engines = engines_saved
    bare_engine_us = ostep_us - empty_us
    # split the engines' time by the timed shares (timing itself inflates the absolute numbers)
    tot = sum(v for _, v in engines) or 1.0
    engines = [(n, bare_engine_us * v / tot) for n, v in engines]
    # the user law, replayed on the run's own overlaps (sphere-sphere and plate contact)
    logdir = os.path.join(out, "runs")
    s_log = runner.run(dict(setting, **{"simulation.log_stride": 1}), repeats=1, run_id="bench_step_log", write=True)
    data = np.genfromtxt(os.path.join(logdir, s_log["log"]), delimiter=",", names=True)
    p = runner.load(base)
    law_us = None
    if s["law"] != "dmt":
        reps = []
        for _ in range(5):
            c = context.resolve(p)
            f_ss, f_top = c.contacts.sphere.force, c.contacts.top.force
            if s["protocol"] != "kinematic":
                c.contacts.top.seat(c.motion.top_seat_m)
            ds, dts = [float(x) for x in data["overlap_m"]], [float(x) for x in data["top_overlap_m"]]
            t0 = time.perf_counter()
            if s["protocol"] == "kinematic":
                for d in ds:
                    f_ss(d)
            else:
                for d, dt_ in zip(ds, dts):
                    f_ss(d)
                    f_top(dt_)
            reps.append((time.perf_counter() - t0) / len(ds))
        law_us = 1e6 * min(reps)
    rest = loop_us - ostep_us - (law_us or 0.0)
    res = {"setting": setting, "steps": s["steps"], "loop_us_per_step": loop_us, "engines_us_per_step": engines,
           "engines_total_us": engine_us, "bare_ostep_us": ostep_us, "bare_ostep_engines_us": bare_engine_us,
           "ostep_python_call_us": empty_us, "user_law_us_per_step": law_us,
           "driver_loop_rest_us": rest}
    rows = [["driver loop, total", "%.2f" % loop_us, "100 %"]]
    rows += [["  YADE engines (C++): O.step() minus an empty O.step()", "%.2f" % bare_engine_us,
              "%.0f %%" % (100 * bare_engine_us / loop_us)]]
    rows += [["    %s (share from YADE's engine timing)" % n, "%.2f" % v, "-"] for n, v in engines]
    rows += [["  the Python call of O.step() (no engine)", "%.2f" % empty_us, "%.0f %%" % (100 * empty_us / loop_us)]]
    if law_us is not None:
        rows.append(["  user law (%s, %s contact%s)" % (s["law"], "sphere-sphere" if s["protocol"] == "kinematic" else
                                                      "sphere-sphere + plate", ""), "%.2f" % law_us,
                     "%.0f %%" % (100 * law_us / loop_us)])
    rows.append(["  driver bookkeeping (forces, guard, peak, schedule)", "%.2f" % rest, "%.0f %%" % (100 * rest / loop_us)])
    _say("\ncost per step, %s / %s at dt fraction %g (%d steps), us per step:"
         % (s["law"], s["protocol"], s["dt_fraction"], s["steps"]))
    _say(common.table(["part", "us/step", "share"], rows))
    return res


# ---------------------------------------------------------------- 4. cost per run -------------
def section_run(runner, setting, out, mode):
    from analysis.config import params
    from analysis.simulation import context
    from yade_scripts import driver, scene
    base = dict(setting, **{"simulation.log_stride": 10 ** 9})
    n = 30 if mode != "smoke" else 5
    s = runner.run(base, repeats=n, write=False)
    w_nowrite = s["bench_wall_s"]
    sw = runner.run(dict(setting), repeats=n, write=True)      # default log stride (1) and files
    w_write = sw["bench_wall_s"]
    t0 = time.perf_counter()
    for _ in range(n):
        params.load(None, overrides=list(base.items()))
    t_load = (time.perf_counter() - t0) / n
    p = runner.load(base)
    t0 = time.perf_counter()
    for _ in range(n):
        c = context.resolve(p)
    t_resolve = (time.perf_counter() - t0) / n
    spec = driver.scene_spec(c)
    t0 = time.perf_counter()
    for _ in range(n):
        scene.build(spec)
    t_build = (time.perf_counter() - t0) / n
    t_loop = s["bench_loop_s"]
    res = {"batched_run_s": w_nowrite, "batched_run_with_files_s": w_write, "params_load_s": t_load,
           "resolve_s": t_resolve, "scene_build_s": t_build, "loop_s": t_loop,
           "rest_s": w_nowrite - t_resolve - t_build - t_loop, "steps": s["steps"]}
    # one YADE process per run
    cmd_args = ["--law", setting["simulation.law"], "--protocol", setting["simulation.protocol"],
                "--dt-fraction", str(setting["simulation.dt_fraction"])]
    for k, v in setting.items():
        if k not in ("simulation.law", "simulation.protocol", "simulation.dt_fraction"):
            cmd_args += ["--set", "%s=%s" % (k, v)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    walls = []
    for i in range(3 if mode != "smoke" else 1):
        t0 = time.perf_counter()
        proc = subprocess.run(["yade", "-n", "-x", os.path.join(ROOT, "yade_scripts", "pulloff.py")] + cmd_args +
                              ["--out", os.path.join(out, "runs_process"), "--run-id", "p%d" % i],
                              cwd=ROOT, capture_output=True, text=True, env=env, stdin=subprocess.DEVNULL)
        walls.append(time.perf_counter() - t0)
        if proc.returncode not in (0, 3, 4):
            _say("  pulloff.py failed (%d): %s" % (proc.returncode, proc.stderr[-500:]))
    res["one_process_per_run_s"] = min(walls)
    # many runs per process through run_batch.py (YADE start-up paid once)
    nb = 100 if mode != "smoke" else 5
    batch = {"params": None, "runs": [{"run_id": "b%d" % i, "overrides": dict(setting)} for i in range(nb)]}
    bpath = os.path.join(out, "batch.json")
    atomic_write_text(bpath, json.dumps(batch))
    t0 = time.perf_counter()
    subprocess.run(["yade", "-n", "-x", os.path.join(ROOT, "yade_scripts", "run_batch.py"), bpath,
                    os.path.join(out, "runs_batch")], cwd=ROOT, capture_output=True, text=True, env=env,
                   stdin=subprocess.DEVNULL)
    res["run_batch_total_s"] = time.perf_counter() - t0
    res["run_batch_runs"] = nb
    res["run_batch_per_run_s"] = res["run_batch_total_s"] / nb
    rows = [["one YADE process per run (yade -n -x pulloff.py, start-up included)", "%.1f" % (1e3 * res["one_process_per_run_s"])],
            ["run_batch.py, %d runs in one process, per run (start-up shared, files written)" % nb,
             "%.2f" % (1e3 * res["run_batch_per_run_s"])],
            ["driver.run in this process, with log (stride 1) and summary files", "%.2f" % (1e3 * w_write)],
            ["driver.run in this process, no files", "%.2f" % (1e3 * w_nowrite)],
            ["  of which: resolve parameters -> contacts, references, schedule", "%.2f" % (1e3 * t_resolve)],
            ["  of which: O.reset() + scene build", "%.2f" % (1e3 * t_build)],
            ["  of which: the step loop (%d steps)" % s["steps"], "%.2f" % (1e3 * t_loop)],
            ["  of which: the rest (steppers, summary)", "%.2f" % (1e3 * res["rest_s"])],
            ["(parameter file load + validation, once per run in run_batch.py)", "%.2f" % (1e3 * t_load)]]
    _say("\ncost per run, %s / %s at dt fraction %g:" % (setting["simulation.law"], setting["simulation.protocol"],
                                                          setting["simulation.dt_fraction"]))
    _say(common.table(["how", "ms per run"], rows))
    return res


# ---------------------------------------------------------------- 5. lean scene ---------------
def _chain(*hooks):
    def hook(sc):
        for h in hooks:
            if h is not None:
                h(sc)
    return hook


def _hook_collider(sc):
    from yade import O
    from yade.wrapper import (Bo1_Facet_Aabb, Bo1_Sphere_Aabb, Ig2_Facet_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom,
                              InsertionSortCollider, InteractionLoop, Ip2_FrictMat_FrictMat_FrictPhys,
                              Law2_ScGeom_FrictPhys_CundallStrack)
    for m in O.materials:
        m.young = 1e-30            # the added law's forces are negligible: only its cost is measured
        m.frictionAngle = 0.5
    eng = list(O.engines)
    eng[1:1] = [InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb()]),
                InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom()],
                                [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()])]
    O.engines = eng


def _hook_rotations(sc):
    from yade import O
    for bid in (sc.upper, sc.lower):
        b = O.bodies[bid]
        if b.state.blockedDOFs:
            b.state.blockedDOFs = "xy"


def section_lean(runner, setting, out, mode, csv_name="lean.csv"):
    from yade_scripts import scene
    base = dict(setting, **{"simulation.log_stride": 10 ** 9})
    cases = [
        ("lean scene (default)", "-", base, None, None),
        ("collider + interaction loop + tangential law", "on", base, _hook_collider, None),
        ("rotations integrated (blockedDOFs xy)", "on", base, _hook_rotations, None),
        ("plates of 4 facets (3 never touched)", "on", base, None, 4),
        ("gravity", "on", dict(base, **{"simulation.gravity": "on"}), None, None),
        ("gravity", "off", dict(base, **{"simulation.gravity": "off"}), None, None),
        ("log every step (stride 1), no files", "on", dict(setting, **{"simulation.log_stride": 1}), None, None),
        ("log every 10th step, no files", "on", dict(setting, **{"simulation.log_stride": 10}), None, None),
        ("log every step + CSV/JSON files", "on", dict(setting, **{"simulation.log_stride": 1}), None, "write"),
        ("early stop", "off (gap margin)", dict(base, **{"simulation.stop": "margin"}), None, None),
        ("force-minimum break-off, early stop", "on", dict(base, **{"jkr.breakoff": "force-minimum"}), None, None),
        ("force-minimum break-off, early stop", "off (gap margin)",
         dict(base, **{"jkr.breakoff": "force-minimum", "simulation.stop": "margin"}), None, None),
        ("initial gap just short of contact", "off (0.5 char.)", dict(base, **{"simulation.initial_gap_ratio": 0.5}),
         None, None),
        ("speed schedule from natural time + tolerance", "off (fixed speed)",
         dict(base, **{"simulation.speed_schedule": "fixed"}), None, None),
    ]
    if mode == "smoke":
        cases = cases[:3]
    rows, res = [], []
    for name, state, o, hook, extra in cases:
        old = scene.FLAT_PLATE_FACETS
        if extra == 4:
            scene.FLAT_PLATE_FACETS = 4
        try:
            reps = 1 if o.get("simulation.speed_schedule") == "fixed" else 5
            s = runner.run(o, repeats=reps, scene_hook=hook, write=(extra == "write"))
        finally:
            scene.FLAT_PLATE_FACETS = old
        # the same run once more with YADE's engine timing: the C++ share of the piece
        if extra == 4:
            scene.FLAT_PLATE_FACETS = 4
        try:
            timed = runner.run(o, repeats=1, scene_hook=_chain(hook, _timing_hook))
        finally:
            scene.FLAT_PLATE_FACETS = old
        from yade import O
        eng_us = sum(e.execTime for e in O.engines) * 1e-3 / max(1, timed["steps"])
        O.timingEnabled = False
        e = s["relative_error"]
        r = {"option": name, "state": state, "steps": s["steps"], "wall_s": s["bench_wall_s"],
             "engines_us_per_step": eng_us,
             "us_per_step": 1e6 * s["bench_loop_s"] / max(1, s["steps"]), "relative_error": e,
             "outcome": s["outcome"], "gravity_on": s["gravity_on"], "gravity_reason": s["gravity_reason"],
             "weight_over_reference": s["weight_N"] / s["reference_force_N"] if s["reference_force_N"] else None}
        res.append(r)
        rows.append([name, state, r["steps"], "%.2f" % (1e3 * r["wall_s"]), "%.2f" % r["us_per_step"],
                     "%.2f" % eng_us, common.fixed(e, "%.1e"), r["outcome"]])
    common.write_csv(os.path.join(out, csv_name), res, list(res[0]))
    _say("\nlean scene, each piece on/off (%s; first row: everything lean):"
         % ", ".join("%s=%s" % (k.split(".")[-1], v) for k, v in setting.items()))
    _say(common.table(["piece", "state", "steps", "wall ms", "us/step", "YADE engines us/step", "rel. error",
                       "outcome"], rows))
    _say("gravity: default (auto) here: %s; the weight is %.2g of the reference force"
         % (res[0]["gravity_reason"], res[0]["weight_over_reference"] or float("nan")))
    return res


# ---------------------------------------------------------------- 6. study -------------------
PAPER_DTF = {"full": [0.01, 0.02, 0.05, 0.2, 0.4], "quick": [0.01, 0.02, 0.2, 0.4], "smoke": [0.2]}
PAPER_SET_KEYS = ("simulation.plate_speed_m_s", "simulation.plate_travel_m", "simulation.final_hold_s")


def paper_setting(gamma_J_m2=170.0):
    """The EDEM-faithful set-up of params/paper.yaml (its paper_jkr_surface_energy sweep) at
    ``gamma_J_m2``, as overrides of the default parameters."""
    from analysis.config import params
    p = params.load(profile="paper")
    setting = dict(p.sweeps["paper_jkr_surface_energy"]["set"])
    setting.update((k, p[k]) for k in PAPER_SET_KEYS)
    setting["jkr.surface_energy_J_m2"] = gamma_J_m2
    return setting


def section_paper(runner, out, mode):
    """8. The runs of the paper's conditions (constant plate speed, EDEM-like output): steps, time
    per run and per step over the time step, with the output interval and with every step saved."""
    base = paper_setting()
    rows = []
    for dtf in PAPER_DTF[mode]:
        for label, interval in (("output interval", base["simulation.output_interval_s"]), ("every step", None)):
            o = dict(base, **{"simulation.dt_fraction": dtf, "simulation.output_interval_s": interval})
            s = runner.run(o, repeats=1, write=False)
            rows.append({"dt_fraction": dtf, "output": label, "steps": s["steps"], "wall_s": s["bench_wall_s"],
                         "us_per_step": 1e6 * s["bench_loop_s"] / max(s["steps"], 1), "outcome": s["outcome"],
                         "readout_force_N": s.get("readout_force_N"),
                         "sampled_peak_tensile_force_N": s.get("sampled_peak_tensile_force_N")})
    common.write_csv(os.path.join(out, "paper_conditions.csv"), rows)
    _say("EDEM-faithful JKR (params/paper.yaml) at 170 J/m2, seed, %g m/s:" % base["simulation.plate_speed_m_s"])
    _say(common.table(["dt / dt_R", "output", "steps", "ms per run", "us/step", "outcome", "read-out [N]",
                       "largest saved [N]"],
                      [[common.fmt(r["dt_fraction"]), r["output"], r["steps"], common.fmt(1e3 * r["wall_s"]),
                        common.fmt(r["us_per_step"]), r["outcome"], common.fmt(r["readout_force_N"]),
                        common.fmt(r["sampled_peak_tensile_force_N"])] for r in rows]))
    return rows


def section_study(out):
    env = dict(os.environ, OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable if "python" in os.path.basename(sys.executable) else "/usr/bin/python3",
                           "-m", "analysis", "study", "--results-dir", os.path.join(out, "study"), "--force"],
                          cwd=ROOT, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    m = re.search(r"Study done in ([0-9.]+) s: (\d+) runs", proc.stdout)
    runs_phase = None
    m2 = re.search(r"== reduce .*\((\d+) s\)", proc.stderr)
    if m2:
        runs_phase = float(m2.group(1))
    res = {"wall_s": wall, "exit": proc.returncode, "runs": int(m.group(2)) if m else None,
           "reported_s": float(m.group(1)) if m else None, "runs_phase_s": runs_phase}
    _say("\ndefault study (python -m analysis study --force, as ./run_all.sh): %.1f s wall, %s runs, sweeps' runs "
         "done after %s s, exit %d" % (wall, res["runs"], runs_phase, proc.returncode))
    if proc.returncode != 0:
        _say(proc.stderr[-2000:])
    return res


# ---------------------------------------------------------------- README block ---------------
def readme_block(mode, cheapest, step, run, study, limits, target):
    L = [BLOCK_BEGIN, "", "### Speed and accuracy (`python3 bench/run_bench.py`, %s mode)" % mode, ""]
    L.append("Measured on this 2-core machine, one core per run; full tables, CSVs and figures in "
             "`bench/results/` (see `bench/README.md`).")
    L.append("")
    L.append("| measure | result | target |")
    L.append("| --- | --- | --- |")
    if target:
        L.append("| JKR pull-off to <= 1e-5, batched in one process | %.2f ms (dt %g dt_R, speed %g, tolerance %g: "
                 "%d steps, error %.1e) | <= 2 ms |" % (1e3 * target["wall_s"], target["dt_fraction"],
                                                        target["fast_speed_ratio"], target["tolerance"], target["steps"],
                                                        target["relative_error"]))
    if study:
        L.append("| default study (`./run_all.sh`, %s runs + calibration, figures, report) | %.1f s | <= 60 s |"
                 % (study["runs"], study["wall_s"]))
    if step:
        L.append("| one step, JKR pull-off: YADE engines / O.step call / user law / driver | %.2f / %.2f / %s / %.2f us "
                 "(total %.1f us) | - |" % (step["bare_ostep_engines_us"], step["ostep_python_call_us"],
                                            common.fixed(step["user_law_us_per_step"], "%.2f"), step["driver_loop_rest_us"],
                                            step["loop_us_per_step"]))
    if run:
        L.append("| one run: own YADE process / run_batch.py / in-process | %.0f / %.2f / %.2f ms | - |"
                 % (1e3 * run["one_process_per_run_s"], 1e3 * run["run_batch_per_run_s"], 1e3 * run["batched_run_s"]))
    if limits:
        br = sorted(l["ratio_measured_to_linearised"] for l in limits
                    if l["status"] == "bracketed" and l["ratio_measured_to_linearised"] and not l["outside_theory"])
        d = [l for l in limits if l["map"] == "surface energy" and abs(l["axis_value"] - 0.05) < 1e-12]
        if br:
            L.append("| stability limit (default material), measured / linearised at preload / Rayleigh | %s / %s / 1 "
                     "dt_R; measured/linearised %.2f-%.2f over %d cases | - |"
                     % (common.fmt(d[0]["measured_dtf"]) if d else "-", common.fmt(d[0]["lin_dtf_preload"]) if d else "-",
                        br[0], br[-1], len(br)))
    L.append("")
    if cheapest:
        L.append("Cheapest setting per law (pull-off protocol) for a relative error (and sampling bound) below:")
        L.append("")
        L.append("| law | 1e-3 | 1e-4 | 1e-5 |")
        L.append("| --- | --- | --- | --- |")
        for law in LAWS:
            cells = []
            for t in TARGETS:
                r = [x for x in cheapest if x["law"] == law and x["protocol"] == "pulloff" and x["target"] == t]
                if not r or r[0].get("wall_s") is None:
                    cells.append("-")
                else:
                    r = r[0]
                    cells.append("%.2f ms (dt %g, speed %g, tol %g)" % (1e3 * r["wall_s"], r["dt_fraction"],
                                                                      r["fast_speed_ratio"], r["tolerance"]))
            L.append("| %s | %s |" % (law, " | ".join(cells)))
        L.append("")
    L.append(BLOCK_END)
    return "\n".join(L)


def update_readme(block):
    with open(README) as fh:
        text = fh.read()
    if BLOCK_BEGIN in text and BLOCK_END in text:
        i, j = text.index(BLOCK_BEGIN), text.index(BLOCK_END) + len(BLOCK_END)
        text = text[:i] + block + text[j:]
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    atomic_write_text(README, text)


# ---------------------------------------------------------------- main -----------------------
def main(argv):
    import argparse
    ap = argparse.ArgumentParser(prog="bench/run_bench.py", description=__doc__.split("\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--quick", action="store_true", help="coarse grid, no study (< 60 s)")
    g.add_argument("--smoke", action="store_true", help="a handful of runs through every code path (seconds)")
    ap.add_argument("--out", default=common.RESULTS, help="output directory (default bench/results)")
    ap.add_argument("--no-readme", action="store_true", help="do not rewrite the README's bench-table block")
    ap.add_argument("--no-study", action="store_true", help="full mode without timing the default study")
    args = ap.parse_args(argv)
    mode = "smoke" if args.smoke else ("quick" if args.quick else "full")
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    t0 = time.monotonic()
    runner = common.Runner(os.path.join(out, "runs"))
    _say("bench (%s mode) -> %s" % (mode, out))
    _say("\n== 1. grid: wall time and relative error over dt fraction, plate speed, tolerance")
    rows = section_grid(runner, mode, out)
    _say("\n== 2. cheapest settings")
    cheapest = section_cheapest(rows, out)
    tgt = [r for r in cheapest if r["law"] == "jkr" and r["protocol"] == "pulloff" and r["target"] == 1e-5]
    tgt = tgt[0] if tgt and tgt[0].get("wall_s") is not None else None
    setting = {"simulation.law": "jkr", "simulation.protocol": "pulloff",
               "simulation.dt_fraction": tgt["dt_fraction"] if tgt else 1.0,
               "simulation.fast_speed_ratio": tgt["fast_speed_ratio"] if tgt else 0.5,
               "simulation.tolerance": tgt["tolerance"] if tgt else 1e-5}
    _say("\n== 3. cost per step")
    # per-step costs hardly depend on dt: measured on a long run (dt 0.05 dt_R) for stable numbers
    step = section_step(runner, dict(setting, **{"simulation.dt_fraction": 0.05 if mode != "smoke" else 0.5}), out,
                        2000 if mode == "smoke" else 20000)
    _say("\n== 4. cost per run")
    run = section_run(runner, setting, out, mode)
    _say("\n== 5. lean scene")
    lean = section_lean(runner, setting, out, mode)
    if mode != "smoke":
        default = {"simulation.law": "jkr", "simulation.protocol": "pulloff", "simulation.dt_fraction": 0.2}
        lean_default = section_lean(runner, default, out, mode, csv_name="lean_default.csv")
        lean = {"target_setting": lean, "default_setting": lean_default}
    study = None
    if mode == "full" and not args.no_study:
        _say("\n== 6. the default study")
        study = section_study(out)
    _say("\n== 7. stability map")
    from analysis.report.stability_section import write_fragment
    from yade_scripts import stability_map
    maps = ["surface energy"] if mode == "smoke" else None
    map_rows, map_csv = stability_map.run_map(out, quick=mode != "full", maps=maps,
                                              bisections=0 if mode == "smoke" else None)
    frag = write_fragment(map_csv, out)
    limits = frag["limits"]
    _say(common.limits_table(limits))
    _say("stability findings: %s, figure %s" % (frag["markdown"], frag["figure"]))
    _say("\n== 8. the paper's conditions")
    paper = section_paper(runner, out, mode)
    _say("\n== targets")
    if tgt:
        _say("JKR pull-off to <= 1e-5 batched: %.2f ms per run (%s the 2 ms target) at dt fraction %g, speed %g, "
             "tolerance %g, %d steps, error %.1e" % (1e3 * tgt["wall_s"], "meets" if tgt["wall_s"] <= TARGET_RUN_S
                                                    else "MISSES", tgt["dt_fraction"], tgt["fast_speed_ratio"],
                                                    tgt["tolerance"], tgt["steps"], tgt["relative_error"]))
    else:
        _say("JKR pull-off to <= 1e-5: no setting of this grid reaches it")
    if study:
        _say("default study: %.1f s (%s the 60 s target)" % (study["wall_s"], "meets" if study["wall_s"] <= TARGET_STUDY_S
                                                             else "MISSES"))
    summary = {"mode": mode, "paper_conditions": paper, "target_run": tgt, "step": step, "run": run, "lean": lean,
               "study": study,
               "stability_limits": limits, "cheapest": cheapest, "elapsed_s": time.monotonic() - t0}
    atomic_write_json(os.path.join(out, "bench_summary.json"), summary, default=str)
    block = readme_block(mode, cheapest, step, run, study, limits, tgt)
    atomic_write_text(os.path.join(out, "readme_block.md"), block + "\n")
    if not args.no_readme and mode != "smoke":
        update_readme(block)
        _say("README.md: bench-table block rewritten")
    _say("bench done in %.0f s" % (time.monotonic() - t0))
    return 0


if bootstrap.is_entry(__name__, "bench/run_bench.py"):
    sys.exit(main(bootstrap.run_in_yade("bench/run_bench.py")))
