"""The package's own input errors, and the CLI's exit statuses for them and for everything else.

An :class:`InputError` is a problem with what the user gave: a parameter value, a file or a
folder named on the command line (missing, unreadable, of the wrong kind), an option out of
range, a results folder made from other parameters or in use.  ``python -m analysis`` prints it
as one ``Error: ...`` line and exits :data:`EXIT_INPUT`.  Any other exception is a bug (or an
unforeseen failure of the machine) and exits :data:`EXIT_INTERNAL` with one line that points to
:data:`DEBUG_ENV`; its traceback shows with ``COHESIVE_DEM_DEBUG=1`` (or ``--debug``).

The two concrete classes keep the built-in type that callers already catch: an
:class:`InputValueError` is a ValueError, an :class:`InputFileError` an OSError.

A leaf: standard library only, no package imports; every layer may import it.
"""
import os

#: Exit status of bad input (as argparse's usage errors): nothing was done.
EXIT_INPUT = 2
#: Exit status of an internal error (sysexits.h EX_SOFTWARE): a bug, not the user's input.
EXIT_INTERNAL = 70
#: Set to 1 to see the traceback of an error (the CLI's --debug does the same).
DEBUG_ENV = "COHESIVE_DEM_DEBUG"


class InputError(Exception):
    """Bad input from the user: printed as 'Error: ...', exit :data:`EXIT_INPUT`."""


class InputValueError(InputError, ValueError):
    """A value the user gave is malformed or out of range."""


class InputFileError(InputError, OSError):
    """A file or folder the user named is missing, unreadable or not what it should be."""


def debug_requested(environ=None):
    """Whether :data:`DEBUG_ENV` asks for tracebacks (``COHESIVE_DEM_DEBUG=1``)."""
    return (os.environ if environ is None else environ).get(DEBUG_ENV) == "1"
