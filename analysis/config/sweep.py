"""Sweeps: run tables generated from the ``sweeps:`` section of a parameter file.

A sweep is a mapping in YAML::

    sweeps:
      jkr_surface_energy:
        description: JKR force against surface energy at several time steps (Fig. 2a)
        set:                      # fixed overrides of dotted keys for every run of the sweep
          simulation.law: jkr
        grid:                     # the cartesian product of these values
          simulation.protocol: [pulloff, seed]
          jkr.surface_energy_J_m2: {linspace: [50, 500, 10]}
          simulation.dt_fraction: [0.01, 0.02, 0.2]

A grid entry is a list of values, or a mapping with any of ``values: [...]``,
``linspace: [start, stop, n]``, ``logspace: [start, stop, n]`` (start and stop are values, not
exponents), whose union is taken.  Every key must be a parameter key and every run's parameter
set is validated; a run shared by two sweeps (same overrides) is run once.  Tables are never
written by hand: ``python -m analysis sweep`` writes them (their file format:
analysis.records.sweep_table).
"""
import itertools

import numpy as np

from analysis.config import params as params_mod

SWEEP_FIELDS = ("description", "set", "grid", "figures")


class RunSpec:
    """One run of a sweep: its overrides (an ordered dict of dotted key -> value)."""

    __slots__ = ("sweeps", "overrides", "run_id")

    def __init__(self, sweep, overrides, run_id):
        self.sweeps = [sweep]
        self.overrides = overrides
        self.run_id = run_id

    def as_dict(self):
        return {"run_id": self.run_id, "sweeps": list(self.sweeps), "overrides": dict(self.overrides)}


def _grid_values(name, key, spec):
    if isinstance(spec, list):
        return list(spec)
    if not isinstance(spec, dict):
        raise params_mod.ParamsError(["sweeps.%s.grid.%s = %r: give a list or {values, linspace, logspace}"
                                      % (name, key, spec)])
    unknown = set(spec) - {"values", "linspace", "logspace"}
    if unknown:
        raise params_mod.ParamsError(["sweeps.%s.grid.%s: unknown field(s) %s (allowed: values, linspace, logspace)"
                                      % (name, key, ", ".join(sorted(unknown)))])
    out = list(spec.get("values", []))
    for kind in ("linspace", "logspace"):
        if kind in spec:
            triple = spec[kind]
            try:
                start, stop, n = float(triple[0]), float(triple[1]), int(triple[2])
            except (TypeError, ValueError, IndexError):
                raise params_mod.ParamsError(["sweeps.%s.grid.%s.%s = %r: expected [start, stop, n]"
                                              % (name, key, kind, triple)])
            if n < 1 or (kind == "logspace" and not (start > 0 and stop > 0)):
                raise params_mod.ParamsError(["sweeps.%s.grid.%s.%s = %r: n >= 1 (and start, stop > 0 for logspace)"
                                              % (name, key, kind, triple)])
            pts = np.linspace(start, stop, n) if kind == "linspace" else np.geomspace(start, stop, n)
            out.extend(float("%.12g" % v) for v in pts)
    # Drop repeats; numbers in increasing order, anything else in order of appearance.
    seen, uniq = set(), []
    for v in out:
        if v not in seen:
            seen.add(v)
            uniq.append(v)
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in uniq):
        uniq.sort()
    return uniq


def _token(key, value):
    short = key.split(".")[-1]
    for suffix in ("_J_m2", "_J_m3", "_m", "_Pa", "_s", "_N"):
        if short.endswith(suffix):
            short = short[: -len(suffix)]
    if isinstance(value, float):
        value = "%.6g" % value
    return "%s%s" % (short, value)


_ID_ORDER = ("simulation.law", "simulation.protocol", "jkr.surface_energy_J_m2", "dmt.surface_energy_J_m2",
             "linear.energy_density_J_m3", "simulation.dt_fraction", "simulation.dt_s", "jkr.breakoff")


def run_id_for(overrides):
    """A readable, deterministic id from a run's overrides (same overrides, same id)."""
    ordered = sorted(overrides.items())
    law = overrides.get("simulation.law", "default")
    protocol = overrides.get("simulation.protocol", "default")
    first = [k for k in _ID_ORDER if k in overrides]
    rest = [_token(k, overrides[k]) for k in first if k not in ("simulation.law", "simulation.protocol")]
    rest += [_token(k, v) for k, v in ordered if k not in _ID_ORDER]
    text = "-".join([str(law), str(protocol)] + rest)
    return "".join(c if (c.isalnum() or c in "-_.+") else "_" for c in text)


def _canonical_keys(resolved):
    law = resolved["simulation.law"]
    keys = ["simulation.law", "simulation.protocol"]
    keys.append({"jkr": "jkr.surface_energy_J_m2", "dmt": "dmt.surface_energy_J_m2",
                 "linear": "linear.energy_density_J_m3"}.get(law, "simulation.law"))
    keys.append("simulation.dt_s" if resolved["simulation.dt_s"] is not None else "simulation.dt_fraction")
    if law == "jkr":
        keys.append("jkr.breakoff")
    return list(dict.fromkeys(keys))


def expand(p, names=None):
    """All runs of the sweeps of resolved params ``p`` (or of the sweeps in ``names``).

    Returns a list of RunSpec, shared runs merged.  Raises ParamsError listing every problem.
    """
    sweeps = p.sweeps or {}
    if names:
        missing = [n for n in names if n not in sweeps]
        if missing:
            raise params_mod.ParamsError(["%s: no sweep named %s (have: %s)"
                                          % (p.path, ", ".join(missing), ", ".join(sorted(sweeps)) or "none")])
    errors, runs, by_key = [], [], {}
    for name, sweep in sweeps.items():
        if names and name not in names:
            continue
        if not sweep:
            continue  # a profile disables a sweep by setting it to null or {}
        if not isinstance(sweep, dict):
            errors.append("%s: sweeps.%s = %r: must be a mapping" % (p.path, name, sweep))
            continue
        unknown = set(sweep) - set(SWEEP_FIELDS)
        if unknown:
            errors.append("%s: sweeps.%s: unknown field(s) %s (allowed: %s)"
                          % (p.path, name, ", ".join(sorted(unknown)), ", ".join(SWEEP_FIELDS)))
            continue
        fixed = dict(sweep.get("set") or {})
        grid = sweep.get("grid") or {}
        keys = list(grid)
        for key in list(fixed) + keys:
            if key not in params_mod.SCHEMA:
                errors.append("%s: sweeps.%s: %s: unknown key" % (p.path, name, key))
        if errors:
            continue
        try:
            axes = [_grid_values(name, k, grid[k]) for k in keys]
        except params_mod.ParamsError as exc:
            errors.extend("%s: %s" % (p.path, line) for line in exc.lines)
            continue
        for combo in itertools.product(*axes):
            overrides = dict(fixed)
            overrides.update(zip(keys, combo))
            try:
                resolved = p.with_overrides(list(overrides.items()))
            except params_mod.ParamsError as exc:
                errors.extend("%s: sweeps.%s: %s" % (p.path, name, line) for line in exc.lines)
                continue
            # Identify a run by its law, protocol, law parameter and time step, and any other
            # value that differs from the base parameters: equal runs of two sweeps merge.
            effective = {k: resolved[k] for k in _canonical_keys(resolved)}
            effective.update((k, resolved[k]) for k in overrides if resolved[k] != p.get(k))
            rid = run_id_for(effective)
            if rid in by_key:
                if name not in by_key[rid].sweeps:
                    by_key[rid].sweeps.append(name)
                continue
            spec = RunSpec(name, effective, rid)
            by_key[rid] = spec
            runs.append(spec)
    if errors:
        raise params_mod.ParamsError(errors)
    return runs


def count_by_sweep(runs):
    out = {}
    for r in runs:
        for s in r.sweeps:
            out[s] = out.get(s, 0) + 1
    return out


__all__ = ["RunSpec", "expand", "run_id_for", "count_by_sweep"]
