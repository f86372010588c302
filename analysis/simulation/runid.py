"""Run ids: the file stem of a run's log and summary, built from its parameters.

The strings must not change: a resumed study finds the runs it already made by these names
(analysis.run.runner.is_done).  Standard library only.
"""
import hashlib
import json


def _fmt(v):
    return ("%.6g" % v) if isinstance(v, float) else str(v)


#: Parameters added after run ids were first stored, with the value that means "as before": a
#: parameter at that value is left out of the hash, so the runs of earlier studies keep their ids.
HASH_NEUTRAL = {"simulation.socket_shape": "pyramid", "simulation.hole_radius_m": None, "simulation.plate_thickness_m": None,
                # the settle check changes no step of a run, only its read-out's flag
                "simulation.settle_samples": 5, "simulation.settle_force_change": 1e-2,
                "simulation.settle_kinetic_energy_ratio": 1e-4, "simulation.settle_acceleration_ratio": 1e-2}


def params_hash(p):
    """First 8 hex digits of the SHA-1 of the parameters as sorted JSON (HASH_NEUTRAL values left out)."""
    text = json.dumps({k: p[k] for k in sorted(p) if k not in HASH_NEUTRAL or p[k] != HASH_NEUTRAL[k]},
                      sort_keys=True, default=str)
    return hashlib.sha1(text.encode()).hexdigest()[:8]


def default_run_id(p):
    """File stem from the run's parameters, e.g. jkr_pulloff_g0.05_edem_R5e-05_E2.5e+08_dtf0.2_3f2a9c1b."""
    law, protocol = p["simulation.law"], p["simulation.protocol"]
    parts = [law, protocol]
    if law == "jkr":
        parts += ["g" + _fmt(p["jkr.surface_energy_J_m2"]), p["jkr.breakoff"]]
    elif law == "dmt":
        parts.append("g" + _fmt(p["dmt.surface_energy_J_m2"]))
    elif law == "linear":
        parts.append("k" + _fmt(p["linear.energy_density_J_m3"]))
    parts.append("R" + _fmt(p["particle.radius_m"]))
    parts.append("E" + _fmt(p["particle.youngs_modulus_Pa"]))
    if p["simulation.dt_s"] is not None:
        parts.append("dt" + _fmt(p["simulation.dt_s"]))
    else:
        parts.append("dtf" + _fmt(p["simulation.dt_fraction"]))
    parts.append(params_hash(p))
    text = "_".join(parts)
    return "".join(c if (c.isalnum() or c in "-_.+") else "_" for c in text)
