"""Writing and reading run records and derived files.  Standard library only (YADE's
interpreter writes every run's files through it).

Every file the package writes goes through :func:`atomic_file`: a temporary file beside the
target, named with the writer's process id (two writers never share one), flushed and fsynced,
then renamed over the target.  A reader sees the old file or the new one, never half of one; a
killed writer leaves the target as it was.
"""
import contextlib
import json
import math
import os


@contextlib.contextmanager
def atomic_file(path, binary=False):
    """Open a temporary file beside ``path`` for writing; on a clean exit it replaces ``path``.

    On an exception the temporary file is removed and ``path`` is left untouched."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    tmp = os.path.join(folder, ".%s.tmp%d" % (os.path.basename(path), os.getpid()))
    try:
        with open(tmp, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8", "newline": ""})) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def atomic_write_text(path, text):
    """Write ``text`` to ``path`` atomically; returns ``path``."""
    with atomic_file(path) as fh:
        fh.write(text)
    return path


def json_clean(value):
    """``value`` with non-finite floats as None (JSON has no NaN), recursively."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_clean(x) for k, x in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_clean(x) for x in value]
    return value


def atomic_write_json(path, data, indent=1, default=None):
    """Write ``data`` as JSON (non-finite floats as null) to ``path`` atomically; returns ``path``."""
    return atomic_write_text(path, json.dumps(json_clean(data), indent=indent, default=default) + "\n")


def log_csv_text(columns, rows):
    """The text of a run log: a header line and one line per row of numbers.

    Plain string formatting, not pandas: this is called once per YADE run, where a DataFrame
    would cost more than the run (reading goes through pandas, analysis.records.logs)."""
    lines = [",".join(columns)]
    for r in rows:
        lines.append(",".join(("%.12g" % x) if isinstance(x, float) else str(x) for x in r))
    return "\n".join(lines) + "\n"


def read_json_object(path, error):
    """The JSON object in ``path`` (a dict), None when the file does not exist; ``error`` (an
    exception class) with a one-line message naming the path when it cannot be read, is not
    valid JSON or is not an object."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except FileNotFoundError:
        return None
    except (ValueError, UnicodeDecodeError) as exc:
        raise error("%s: not valid JSON: %s" % (path, str(exc).splitlines()[0])) from None
    except OSError as exc:
        raise error("%s: cannot read: %s" % (path, exc)) from None
    if not isinstance(data, dict):
        raise error("%s: not a JSON object" % path)
    return data
