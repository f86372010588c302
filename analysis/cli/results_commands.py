"""Subcommands on run output: reduce, convergence, plot, report (no YADE)."""
import argparse
import json
import os
import warnings

from analysis.findings import convergence
from analysis import figures
from analysis.figures import style
from analysis.records import reduce
from analysis.cli.common import add_params_options, load_params
from analysis.errors import InputValueError
from analysis.report import from_results


def cmd_reduce(args, out):
    df = reduce.reduce_runs(args.runs_dir)
    counts = reduce.status_counts(df)
    if args.output:
        reduce.write_reduced(df, args.output)
    if getattr(args, "json", False):
        counts["output"] = args.output
        json.dump(counts, out, indent=2)
        out.write("\n")
        return
    out.write("%d runs under %s (%d usable: status ok, stable, pulled-off)\n"
              % (counts["runs"], args.runs_dir, counts["usable"]))
    for title, key in (("status", "by_status"), ("outcome", "by_outcome"), ("law", "by_law")):
        out.write("by %s:\n" % title)
        for k, v in counts[key].items():
            out.write("  %-40s %d\n" % (k, v))
    if args.output:
        out.write("wrote %s\n" % args.output)
    else:
        out.write("(table not written: give -o OUT.csv)\n")


def cmd_convergence(args, out):
    if not args.tolerance > 0:
        raise InputValueError("--tolerance %r: must be > 0 (a relative tolerance, e.g. 0.01)" % args.tolerance)
    df = reduce.load_table(args.reduced)
    table = convergence.convergence_table(df, args.tolerance)
    summary = convergence.summarise_convergence(table)
    if args.output:
        convergence.write_convergence(table, args.output)
    if getattr(args, "json", False):
        t = table.copy()
        json.dump(convergence.jsonable({"tolerance": args.tolerance, "summary": summary,
                             "groups": t.to_dict(orient="records")}), out, indent=2)
        out.write("\n")
        return
    if table.empty:
        out.write("No usable runs (status ok, stable, pulled-off) in %s: nothing to converge.\n" % args.reduced)
        return
    out.write("Time-step convergence, tolerance %g %% (force vs its value at the smallest dt)\n"
              % (100 * args.tolerance))
    out.write("%-6s %-9s %-12s %-14s %4s %12s %12s %9s %10s %10s\n"
              % ("law", "protocol", "parameter", "breakoff", "n_dt", "F_conv [N]", "reference", "err", "dt_conv", "dt_acc"))
    for _, r in table.iterrows():
        out.write("%-6s %-9s %-12.4g %-14s %4d %12.5g %12.5g %+9.2e %10.4g %10.4g%s\n"
                  % (r["law"], r["protocol"], r["parameter"], r["breakoff"] or "-", r["n_dt"],
                     r["converged_force_N"], r["reference_force_N"], r["converged_error_vs_reference"],
                     r["largest_converged_dt_fraction"], r["largest_accurate_dt_fraction"],
                     ("  [%s]" % r["group"]) if r["group"] else ""))
    out.write("\nFindings (paper: 2 % of dt_R needed for JKR, 2.5 % for linear cohesion):\n")
    for law, f in summary.items():
        for s in f["sentences"]:
            out.write("  %s\n" % s)
    if args.output:
        out.write("wrote %s\n" % args.output)


def cmd_plot(args, out):
    """Draw the figures of ``args`` into ``args.out``; list them (and any skipped) on ``out``."""
    df = reduce.load_table(args.reduced)
    with warnings.catch_warnings(record=True) as caught, style.only_formats(args.formats):
        warnings.simplefilter("always", figures.FigureSkipped)
        figs = figures.make_all_figures(df, args.out, calibration=args.calibration, runs_dir=args.runs,
                                        only=args.only or None)
    for w in caught:
        if issubclass(w.category, figures.FigureSkipped):
            out.write("warning: %s\n" % w.message)
    for n, paths in figs.items():
        if paths:
            out.write("%-14s %s\n" % (n, "  ".join(paths)))



def _formats(text):
    """The --formats list: known formats only (argparse reports a bad one as a usage error)."""
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    bad = [f for f in formats if f not in style.FORMATS]
    if bad or not formats:
        raise argparse.ArgumentTypeError("figure format(s) %r: choose from %s" % (text, ", ".join(style.FORMATS)))
    return formats


def cmd_report(args, out):
    params = load_params(args)
    paths = from_results.report_from_results(args.reduced, params, results=args.results, runs=args.runs,
                                             calibration=args.calibration, figures_dir=args.figures,
                                             tolerance=args.tolerance, redraw=not args.no_plot, stream=out)
    out.write("wrote %s\nwrote %s\n" % (paths["markdown"], paths["html"]))


def register(sub):
    """Add the subcommands that analyse existing runs."""
    p = sub.add_parser("reduce", help="reduce a runs directory to one tidy CSV table (one row per run)")
    p.add_argument("runs_dir", metavar="RUNS_DIR", help="directory holding the run summaries (*.json) and logs")
    p.add_argument("-o", "--output", metavar="OUT.csv", help="write the reduced table here (atomically)")
    p.add_argument("--json", action="store_true", help="print the counts as JSON")
    p.set_defaults(func=cmd_reduce)

    p = sub.add_parser("convergence",
                        help="time-step convergence of the pull-off force, against the paper's 2 %% / 2.5 %%")
    p.add_argument("reduced", metavar="REDUCED.csv", help="reduced table (python -m analysis reduce), or a runs directory")
    p.add_argument("--tolerance", type=float, default=convergence.DEFAULT_TOLERANCE,
                   help="relative tolerance of 'converged' (default %g)" % convergence.DEFAULT_TOLERANCE)
    p.add_argument("-o", "--output", metavar="OUT.csv", help="write the per-group table here")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=cmd_convergence)

    p = sub.add_parser("plot", help="draw the figures (PNG and PDF, --formats) from a reduced table")
    p.add_argument("reduced", metavar="REDUCED.csv", help="reduced table (python -m analysis reduce), or a runs directory")
    p.add_argument("--out", default=os.path.join("results", "figures"), metavar="DIR",
                   help="output folder (default results/figures)")
    p.add_argument("--calibration", metavar="JSON", help="calibration results (python -m analysis calibrate)")
    p.add_argument("--runs", metavar="DIR",
                   help="runs directory, to find the logs (default: the runs_dir column of the table)")
    p.add_argument("--only", action="append", choices=figures.FIGURE_NAMES, metavar="NAME",
                   help="draw only this figure (repeatable): %s" % ", ".join(figures.FIGURE_NAMES))
    p.add_argument("--formats", type=_formats, default=list(style.FORMATS), metavar="LIST",
                   help="comma-separated file formats of each figure, from %s (default %s; PDF takes about "
                        "as long as PNG again)" % (", ".join(style.FORMATS), ",".join(style.FORMATS)))
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser("report", help="write results/report.md and a self-contained report.html "
                                      "(runs the convergence analysis and draws the figures)")
    p.add_argument("reduced", metavar="REDUCED.csv", help="reduced table (python -m analysis reduce), or a runs directory")
    p.add_argument("--results", metavar="DIR", help="folder of the report (default: the reduced table's folder)")
    p.add_argument("--runs", metavar="DIR", help="runs directory, for the logs (default: the table's runs_dir column)")
    p.add_argument("--calibration", metavar="JSON", help="calibration results (python -m analysis calibrate)")
    p.add_argument("--figures", metavar="DIR", help="figure folder (default RESULTS/figures)")
    p.add_argument("--tolerance", type=float, default=convergence.DEFAULT_TOLERANCE,
                   help="relative tolerance of the convergence analysis (default %g)" % convergence.DEFAULT_TOLERANCE)
    p.add_argument("--no-plot", action="store_true",
                   help="do not redraw the figures: embed those already in the figure folder")
    add_params_options(p)   # for the report's provenance table
    p.set_defaults(func=cmd_report)
