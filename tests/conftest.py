"""Put the repository root on sys.path so the tests can ``import analysis``."""
import os
import sys

_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if _ROOT not in sys.path:
    sys.path.insert(0, _ROOT)

# YADE adds an active virtual environment's site-packages to its Debian interpreter, whose numpy
# they may not match: the YADE subprocesses these tests start must not see VIRTUAL_ENV.
os.environ.pop("VIRTUAL_ENV", None)
