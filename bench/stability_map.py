# -*- coding: utf-8 -*-
"""The stability map alone, from the benchmark folder: yade_scripts/stability_map.py, then its findings.

Usage
    python3 bench/stability_map.py [--quick] [--out DIR] [--params FILE]   (re-runs itself in YADE)
    yade -n -x bench/stability_map.py [--quick] [--out DIR] [--params FILE]

Same options as ``yade -n -x yade_scripts/stability_map.py`` (default DIR bench/results); that
one writes DIR/stability_map.csv, this one also DIR/stability.md and DIR/stability_map.png
(analysis.report.stability_section.write_fragment) and prints the measured limits.
"""
import os
import sys
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
from yade_scripts import bootstrap  # noqa: E402


def main(argv):
    from analysis.report.stability_section import write_fragment
    from bench.common import limits_table
    from yade_scripts import stability_map
    args = stability_map.build_parser("bench/stability_map.py").parse_args(argv)
    if args.params is not None and not os.path.isfile(args.params):
        sys.stderr.write("Error: --params %r: no such file\n" % args.params)
        return 2
    out = os.path.abspath(args.out)
    rows, path = stability_map.run_map(out, args.quick, args.params)
    frag = write_fragment(path, out)
    sys.stdout.write(limits_table(frag["limits"]) + "\n")
    sys.stdout.write("stability map: %d runs; %s, %s, %s\n" % (len(rows), path, frag["markdown"], frag["figure"]))
    return 0


if bootstrap.is_entry(__name__, "bench/stability_map.py"):
    sys.exit(main(bootstrap.run_in_yade("bench/stability_map.py")))
