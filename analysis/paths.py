"""One root for every path the package uses: the repository it runs from.

The package is used from its source tree (``pip install -e .`` or ``PYTHONPATH``): the YADE
scripts and the parameter files are found beside it, under the repository root.
"""
import os

from analysis.errors import InputError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PARAMS_DIR = os.path.join(ROOT, "params")
YADE_SCRIPTS_DIR = os.path.join(ROOT, "yade_scripts")
DOCS_DIR = os.path.join(ROOT, "docs")


class SourceTreeMissing(InputError, RuntimeError):
    """The package was installed without the repository around it (``pip install .``)."""


def require_source_tree():
    """Raise :class:`SourceTreeMissing` with the way out when params/ or yade_scripts/ are not
    beside the package (a non-editable install copies only ``analysis/``)."""
    missing = [d for d in (PARAMS_DIR, YADE_SCRIPTS_DIR) if not os.path.isdir(d)]
    if missing:
        raise SourceTreeMissing(
            "%s not found beside the analysis package (%s): it runs from its source tree; in a clone "
            "of the repository use 'pip install -e .' (editable), not 'pip install .'"
            % (" and ".join(os.path.basename(d) + "/" for d in missing), os.path.dirname(__file__)))
