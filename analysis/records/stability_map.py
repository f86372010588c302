"""The stability map CSV (``stability_map.csv``, its columns analysis.findings.stability.MAP_COLUMNS):
:func:`write_map` (yade_scripts/stability_map.py writes the map, bench/ its tables, through it)
and :func:`read_map`.  Standard library only (YADE's interpreter writes the map)."""
import csv

from analysis.records.io import atomic_file

#: Map columns that hold text; every other non-empty cell is a number.
MAP_TEXT_COLUMNS = ("map", "axis", "law", "protocol", "outcome", "status", "reason", "outside_theory")


def _cell(column, text):
    if text in ("", "None", None):
        return None
    if column in MAP_TEXT_COLUMNS:
        return text
    try:
        return float(text)
    except ValueError:
        return text


def read_map(csv_path):
    """The stability map CSV as a list of dicts: numbers as floats, empty cells None, the text
    columns (MAP_TEXT_COLUMNS, ``outside_theory`` included: 'True'/'False') as written."""
    with open(csv_path, newline="") as fh:
        return [{k: _cell(k, v) for k, v in r.items()} for r in csv.DictReader(fh)]


def write_map(path, rows, columns):
    """Write dict ``rows`` as CSV with ``columns`` (None as an empty cell, other keys ignored),
    atomically (analysis.records.io.atomic_file); returns ``path``."""
    with atomic_file(path) as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})
    return path
