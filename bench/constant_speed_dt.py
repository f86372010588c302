# -*- coding: utf-8 -*-
"""The constant-speed schedule's time step, measured against its sampling bound.

Usage
    /usr/bin/python3 bench/constant_speed_dt.py [--quick] [--out DIR]   (re-runs itself in YADE)
    yade -n -x bench/constant_speed_dt.py [--quick] [--out DIR]

JKR pull-offs (protocol pulloff, ``simulation.speed_schedule: constant``, the default travel of
one radius and the default final hold) at plane speeds V = 0.05 and 0.5 m/s, at the calibrated
gamma of the default study (4.541e-3 J/m2, F_vdW,1), at 0.05 and at 1 J/m2, over time steps chosen
by x = V dt / |delta_c| (|delta_c| EDEM's cut-off overlap); plus linear cohesion at its
calibrated k (x = V dt / delta*); one step of each case is the bound's own 1 % step.  One YADE
process, no files per run (about a minute).  Prints one row per run:
dt fraction, V dt, the characteristic overlap, the outcome, the measured relative error of the
pull-off, the overlap increment at the peak over V dt (the overlap rate over V) and the bound's
worst case W(V dt) (analysis.numerics.sampling), and per case the bound's 1 % step; writes
DIR/constant_speed_dt.csv and DIR/constant_speed_dt.png (error against x with the bound).
DIR defaults to bench/results/.  docs/physics.md#time-step-per-schedule quotes its numbers.
"""
import math
import os
import sys
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
from yade_scripts import bootstrap  # noqa: E402

#: (label, law, parameter, V [m/s]); the JKR gamma 4.541e-3 J/m2 is the default study's
#: calibration against F_vdW,1; the linear k is the analytic one for F_vdW,1 (set in main).
CASES = (("jkr-cal-V0.05", "jkr", 4.541e-3, 0.05), ("jkr-cal-V0.5", "jkr", 4.541e-3, 0.5),
         ("jkr-0.05-V0.05", "jkr", 0.05, 0.05), ("jkr-0.05-V0.5", "jkr", 0.05, 0.5),
         ("jkr-1-V0.5", "jkr", 1.0, 0.5), ("linear-cal-V0.05", "linear", None, 0.05))
#: x = V dt / overlap scale (|delta_c| for JKR, delta* for linear cohesion); None: the bound's 1 % step
X_GRID = (0.05, 0.1, 0.15, 0.2, None, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0)
X_QUICK = (0.1, None, 1.0)
#: the issue's dt fractions at the calibrated gamma and 0.05 m/s (5.6e-6, 1.3 %, 5.9 % there)
ISSUE_FRACTIONS = (0.02, 0.1, 0.4)
LARGEST_FRACTION = 1.0


def scale_of(peak):
    """The overlap scale of the x axis: |delta_c| (JKR, its break) or delta* (linear cohesion)."""
    return -peak.break_overlap_m if peak.law == "jkr" else peak.characteristic_overlap_m


def measure(quick=False):
    from analysis.config import params
    from analysis.numerics import sampling
    from analysis.physics import inverse, references
    from yade_scripts import driver
    base = params.load(None)
    s = references.contact_setup(base)
    E, Rs, R, dt_R = (s["sphere_effective_modulus_Pa"], s["sphere_effective_radius_m"], s["radius_m"],
                      s["dt_rayleigh_s"])
    F1 = references.target_forces(base)["F_vdW1_N"]
    k_cal = float("%.4g" % inverse.parameter_for_force("linear", F1, E, Rs, R)[1])
    rows, cases = [], []
    for label, law, par, V in CASES:
        par = k_cal if par is None else par
        peak = sampling.peak_sampling(law, par, E, Rs, R)
        scale = scale_of(peak)
        rec = sampling.constant_speed_step(peak, V, dt_R)
        cases.append({"case": label, "law": law, "parameter": par, "V": V, "scale_m": scale,
                      "dt_1pct_s": rec["dt_s"], "dt_1pct_fraction": rec["dt_fraction"],
                      "x_1pct": rec["increment_m"] / scale})
        fractions = [rec["dt_fraction"] if x is None else x * scale / (V * dt_R) for x in (X_QUICK if quick else X_GRID)]
        if label == "jkr-cal-V0.05":
            fractions += list(ISSUE_FRACTIONS)
        key = references.law_parameter_name(law)
        for f in sorted(f for f in fractions if f <= LARGEST_FRACTION):
            p = params.load(None, overrides=[("simulation.law", law), ("%s.%s" % (law, key), par),
                                             ("simulation.speed_schedule", "constant"),
                                             ("simulation.plate_speed_m_s", V), ("simulation.dt_fraction", f)])
            r = driver.run(p, "/tmp", run_id="bench-cs", write=False)
            h = V * r["dt_s"]
            inc = r.get("peak_overlap_increment_m")
            rows.append({"case": label, "law": law, "parameter": par, "V_m_s": V, "dt_fraction": f,
                         "dt_s": r["dt_s"], "V_dt_m": h, "scale_m": scale, "x": h / scale, "outcome": r["outcome"],
                         "error": r.get("relative_error"), "rate_ratio": inc / h if inc else None,
                         "bound": sampling.worst_case_error(peak, h),
                         "bound_at_increment": sampling.worst_case_error(peak, inc) if inc else None,
                         "steps": r["steps"]})
    return rows, cases


def print_tables(rows, cases):
    from bench.common import fixed, fmt, table
    print(table(["case", "dt/dt_R", "V dt [m]", "scale [m]", "x = V dt/scale", "outcome", "measured error",
                 "overlap rate/V", "bound W(V dt)", "W(increment)", "within W(V dt)"],
                [[r["case"], fixed(100 * r["dt_fraction"], "%.3g %%"), fmt(r["V_dt_m"]), fmt(r["scale_m"]),
                  fixed(r["x"], "%.3f"), r["outcome"], fixed(r["error"], "%.2e"), fixed(r["rate_ratio"], "%.3f"),
                  fixed(r["bound"], "%.2e"), fixed(r["bound_at_increment"], "%.2e"),
                  ("yes" if r["error"] <= r["bound"] else "NO") if r["outcome"] == "pulled-off" else "-"]
                 for r in rows]))
    print()
    print(table(["case", "law", "parameter", "V [m/s]", "scale [m]", "1 % step [s]", "of dt_R", "x at 1 %",
                 "largest measured error at dt <= 1 % step"],
                [[c["case"], c["law"], fmt(c["parameter"]), fmt(c["V"]), fmt(c["scale_m"]), fmt(c["dt_1pct_s"]),
                  fixed(100 * c["dt_1pct_fraction"], "%.3g %%"), fixed(c["x_1pct"], "%.4f"),
                  fixed(max([r["error"] for r in rows if r["case"] == c["case"] and r["outcome"] == "pulled-off"
                             and r["x"] <= c["x_1pct"] * (1 + 1e-6)] or [math.nan]), "%.2e")]
                 for c in cases]))


def draw(rows, cases, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from analysis.config import params
    from analysis.numerics import sampling
    from analysis.physics import references
    s = references.contact_setup(params.load(None))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, law, xlabel in ((axes[0], "jkr", "V dt / |δ_c|"), (axes[1], "linear", "V dt / δ*")):
        sub = [c for c in cases if c["law"] == law]
        if not sub:
            continue
        peak = sampling.peak_sampling(law, sub[0]["parameter"], s["sphere_effective_modulus_Pa"],
                                      s["sphere_effective_radius_m"], s["radius_m"])
        scale = scale_of(peak)
        xs = np.logspace(-1.5, math.log10(2.5), 200)
        ax.plot(xs, [sampling.worst_case_error(peak, x * scale) for x in xs], "k-",
                label="bound W (worst phase), overlap rate = V")
        ax.plot(xs, [sampling.small_increment_error(peak, x * scale) for x in xs], "k:", lw=1,
                label="small-step form κ (h / 2δ_char)²")
        for c in sub:
            pts = [r for r in rows if r["case"] == c["case"] and r["outcome"] == "pulled-off" and r["error"]]
            ax.plot([r["x"] for r in pts], [r["error"] for r in pts], "o", ms=5,
                    label="%s = %.4g, V = %g m/s" % ("γ" if law == "jkr" else "k", c["parameter"], c["V"]))
        ax.axhline(1e-2, color="0.6", ls="--", lw=1)
        ax.axvline(sub[0]["x_1pct"], color="0.6", ls="--", lw=1, label="1 %% at x = %.3f" % sub[0]["x_1pct"])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(1e-8, 2.0)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("relative pull-off error")
        ax.set_title("%s, constant plate speed (protocol pulloff)" % ("JKR (break-off edem)" if law == "jkr"
                                                                      else "linear cohesion"))
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv):
    import argparse
    from bench.common import RESULTS, write_csv
    ap = argparse.ArgumentParser(prog="bench/constant_speed_dt.py", description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="three steps per case")
    ap.add_argument("--out", default=RESULTS, help="output folder (default bench/results)")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    rows, cases = measure(args.quick)
    print_tables(rows, cases)
    csv = write_csv(os.path.join(args.out, "constant_speed_dt.csv"), rows)
    png = draw(rows, cases, os.path.join(args.out, "constant_speed_dt.png"))
    bad = [r for r in rows if r["outcome"] == "pulled-off" and r["error"] > r["bound"]]
    print("\n%d runs (%d pulled off), %d above the bound; %s, %s"
          % (len(rows), sum(r["outcome"] == "pulled-off" for r in rows), len(bad), csv, png))
    return 0


if bootstrap.is_entry(__name__, "bench/constant_speed_dt.py"):
    sys.exit(main(bootstrap.run_in_yade("bench/constant_speed_dt.py")))
