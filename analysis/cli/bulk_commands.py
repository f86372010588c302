"""The ``bulk`` subcommand: the bulk tensile tests of the parameter file's bulk sweeps, their
table, figures and report section, and the bulk-corrected calibration (analysis/bulk_study.py,
docs/physics.md#bulk-tensile-test).  Exit status as ``study``: 1 when some run failed, 2 bad input,
130 interrupted (what was kept is said; the same command resumes)."""
import os
import sys

from analysis.cli.common import add_params_options, load_params
from analysis.cli.run_commands import (EXIT_FAILED_RUNS, _interruptible, add_parameter_set_option,
                                       add_scheduler_option)


def cmd_bulk(args, out):
    from analysis import bulk_study
    p = load_params(args)
    results_dir = os.path.abspath(args.results_dir)
    where = bulk_study.paths(results_dir)
    status = {}
    with _interruptible([where["runs"], where["calibration_runs"]], status):
        where = bulk_study.run_bulk(p, results_dir, jobs=args.jobs, force=args.force, runner_mode=args.runner,
                                    stream=sys.stderr, out=out, scheduler=args.scheduler,
                                    new_parameter_set=args.force_new_parameter_set, names=args.name or None,
                                    do_calibrate=not args.no_calibration)
        out.write("Wrote %s (the report's section; `python -m analysis study` with the same --results-dir puts it "
                  "into report.md)\n" % where["markdown"])
        status["code"] = EXIT_FAILED_RUNS if where["failed_runs"] else 0
    return status["code"]


def register(sub):
    p = sub.add_parser("bulk", help="bulk tensile tests of a periodic packing with the calibrated contacts, and the "
                                    "bulk-corrected calibration (results in <results-dir>/bulk)")
    add_params_options(p)
    p.add_argument("--results-dir", default="results", metavar="DIR",
                   help="results root; the bulk study writes into DIR/bulk (default: %(default)s)")
    p.add_argument("--name", action="append", metavar="SWEEP", help="only this bulk sweep (repeatable)")
    p.add_argument("--no-calibration", action="store_true",
                   help="run the tests only, not the root finding of the bulk-corrected pair force")
    p.add_argument("--jobs", "-j", type=int, metavar="N", help="parallel YADE processes (default: cores)")
    p.add_argument("--force", action="store_true", help="rerun tests whose summary already exists")
    p.add_argument("--runner", choices=("inprocess", "dask"), default="inprocess",
                   help="how to run the tests: one YADE process per core, or a Dask cluster (--scheduler) "
                        "(default: %(default)s)")
    add_scheduler_option(p)
    add_parameter_set_option(p)
    p.set_defaults(func=cmd_bulk)
