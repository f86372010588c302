"""Shared pieces of the subcommands: parameter options, the user-facing error, text tables, and a
file of the clone as the user can type it from where they stand."""
import os

from analysis.config import params as params_mod
from analysis.errors import InputError


class CLIError(InputError):
    """A bad option or argument of a subcommand: printed as 'Error: ...', exit 2 (analysis.errors)."""


def add_params_options(p):
    g = p.add_argument_group("parameters")
    g.add_argument("--params", metavar="FILE", help="parameter YAML file (default: params/default.yaml)")
    g.add_argument("--profile", metavar="NAME", help="profile: reads params/NAME.yaml (default, quick)")
    g.add_argument("--set", metavar="KEY=VALUE", action="append", default=[], dest="overrides",
                   help="override a dotted key of the params YAML, e.g. --set jkr.surface_energy_J_m2=0.1 "
                        "(repeatable; 'python -m analysis schema' lists the keys)")


def add_output_options(p):
    p.add_argument("--json", action="store_true", help="print JSON instead of text")


def load_params(args):
    if args.params and args.profile:
        raise CLIError("give --params or --profile, not both")
    return params_mod.load(args.params, overrides=args.overrides, profile=args.profile)


def fmt_value(v):
    if isinstance(v, float):
        return "%.6g" % v
    return str(v)


def print_table(rows, out):
    width = max(len(k) for k, _, _ in rows)
    for key, value, unit in rows:
        out.write("  %-*s  %-14s %s\n" % (width, key, fmt_value(value), unit))


def as_typed_here(path):
    """``path`` as the user can type it in the current folder: relative (``./run_all.sh``,
    ``yade_scripts/pulloff.py``) when it lies inside that folder, else absolute: the commands a
    subcommand prints work from any folder (the clone's files are not beside a user's folder)."""
    rel = os.path.relpath(os.path.abspath(path), os.getcwd())
    if rel.startswith(os.pardir):
        return os.path.abspath(path)
    return rel if os.sep in rel else os.path.join(os.curdir, rel)
