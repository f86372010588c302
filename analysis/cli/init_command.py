"""``python -m analysis init DIR``: start a parameter file for your own powder.

The file's text is data, ``params/templates/powder.yaml`` (self-contained: it extends nothing);
the command copies it to ``DIR/params.yaml`` and never overwrites an existing one.
"""
import json
import os

from analysis.cli.common import CLIError, as_typed_here
from analysis.paths import PARAMS_DIR, ROOT

TEMPLATE = os.path.join(PARAMS_DIR, "templates", "powder.yaml")


def write_template(directory):
    """Copy the powder template to ``directory/params.yaml`` (made if missing); returns its path.
    An existing file is refused (CLIError): the user's measurements are never overwritten."""
    target = os.path.join(directory, "params.yaml")
    if os.path.exists(target):
        raise CLIError("%s exists: not overwritten (remove it, or give another DIR)" % target)
    with open(TEMPLATE) as fh:
        text = fh.read()
    shown = os.path.normpath(directory)
    name = json.dumps(os.path.basename(os.path.abspath(directory)))   # quoted: any folder name is valid YAML
    text = text.replace("DIR/", shown + "/").replace("profile: mypowder", "profile: %s" % name)
    os.makedirs(directory, exist_ok=True)
    # 'x': a file created between the check and here is not overwritten either.
    with open(target, "x") as fh:
        fh.write(text)
    return target


def cmd_init(args, out):
    target = write_template(args.directory)
    out.write("wrote %s: replace the values marked REPLACE, then\n"
              "  %s validate %s\n"
              "  %s --params %s --results-dir %s\n"
              % (target, getattr(args, "prog", "python -m analysis"), target, as_typed_here(os.path.join(ROOT, "run_all.sh")), target,
                 os.path.join(os.path.normpath(args.directory), "results")))


def register(sub):
    """Add ``init``."""
    p = sub.add_parser("init", help="write DIR/params.yaml, a commented parameter file for your own powder")
    p.add_argument("directory", metavar="DIR", help="folder of the new parameter file (made if missing)")
    p.set_defaults(func=cmd_init)
