"""The two ways in: ``python -m analysis`` and the console script ``cohesive-dem`` (pyproject's
``[project.scripts]``, made by ``pip install -e .``), both :func:`main`.

Standard library only until the CLI is imported, so that an interpreter lacking a required
package gets the one-line message of analysis.dependencies (exit 2) instead of a traceback.
Relative paths on the command line are taken against the folder the command is typed in.
"""
import os
import sys

from analysis.dependencies import missing_package, missing_package_message


def main(argv=None):
    """Run the CLI; returns its exit status."""
    try:
        from analysis.cli import main as cli_main
    except ImportError as exc:
        if missing_package(exc) is None:
            raise
        sys.stderr.write(missing_package_message(missing_package(exc)) + "\n")
        return 2
    # the name the user typed: 'cohesive-dem' from the console script, else 'python -m analysis'
    script = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else ""
    prog = script if script.startswith("cohesive-dem") else None
    return cli_main(argv, prog=prog)


if __name__ == "__main__":
    sys.exit(main())
