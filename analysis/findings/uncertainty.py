"""Uncertainty of the calibrated parameters, propagated from the measured inputs.

Each measured input may carry an ``sd`` (normal) or an ``interval`` (uniform) in the parameter
file (analysis/config/uncertainty_fields.py).  A seeded Monte Carlo sends independent samples of
them through eqs (1)-(3) (analysis.physics.targets) and the inverse laws (analysis.physics.inverse:
JKR gamma = F / (3 pi R*), the linear-cohesion k) to F_vdW,1, F_vdW,2, gamma and k, and gives
their percentiles; a one-at-a-time table moves each input alone to -1 sd / +1 sd (or to its
interval's ends) and gives the relative change of gamma and k.  docs/physics.md#uncertainty.

The band (p2.5, p50, p97.5) of each law's parameter per target is stored in the record
(``uncertainty.json`` of a results folder, under ``band``, with what it was made from under
``made_from``: :func:`made_from`); :func:`read_band` is the one reader of it for the report and the
export: given the parameters, it ignores (with a one-line warning) a record made from other inputs
(analysis.records.uncertainty_record.read_current).  An interval is sampled as uniform (a normal around the value
for an sd): :func:`distribution_lines` says so per input, :func:`median_warnings` warns where the
p50 moved away from the calibrated value by more than its numerical bracketing.
"""
import math

import numpy as np

from analysis.config.uncertainty_fields import UNCERTAIN_KEYS
from analysis.errors import InputValueError
from analysis.physics import contact, inverse, jkr, linear_cohesion, targets
from analysis.records import uncertainty_record as record_mod
from analysis.records.uncertainty_record import record_path, read_uncertainty_record  # noqa: F401 - record_path for callers
from analysis.run import identity

PERCENTILES = (2.5, 16.0, 50.0, 84.0, 97.5)
DEFAULT_SAMPLES = 10000
DEFAULT_SEED = 20190
#: Porosity of the random close packing of equal spheres (packing fraction 0.64): a bulk powder
#: is at or above it; 0.36-0.40 spans close to loose random packing.
RANDOM_CLOSE_PACKING_POROSITY = 0.36
PAPER_POROSITY_RANGE = (0.36, 0.40)
TARGETS = ("F_vdW1", "F_vdW2")
QUANTITIES = ("F_vdW1_N", "F_vdW2_N", "gamma_F_vdW1_J_m2", "gamma_F_vdW2_J_m2",
              "k_F_vdW1_J_m3", "k_F_vdW2_J_m3")
SHORT = {"material.cohesion_Pa": "C", "material.internal_friction_angle_deg": "phi",
         "material.porosity": "eps", "material.sauter_diameter_m": "d_sv",
         "material.hamaker_constant_J": "A", "material.separation_distance_m": "z0",
         "material.curvature_radius_m": "r", "particle.youngs_modulus_Pa": "E"}


def distributions(p, porosity_range=None):
    """{key: ("normal", sd) | ("uniform", lo, hi)} of the inputs that carry an uncertainty;
    ``porosity_range`` (lo, hi) replaces the porosity's by a uniform one."""
    getter = getattr(p, "uncertainty", lambda key: None)
    out = {k: tuple(getter(k)) for k in UNCERTAIN_KEYS if getter(k)}
    if porosity_range is not None:
        lo, hi = float(porosity_range[0]), float(porosity_range[1])
        if not 0.0 < lo < hi < 1.0:
            raise InputValueError("--porosity-range %r %r: must satisfy 0 < low < high < 1" % (lo, hi))
        out["material.porosity"] = ("uniform", lo, hi)
    return out


def _valid(key, v):
    """Whether a sampled input value lies in the domain of eqs (1)-(3) (a normal sample may not)."""
    if key == "material.porosity":
        return 0.0 < v < 1.0
    if key == "material.internal_friction_angle_deg":
        return 0.0 < v < 90.0
    return v > 0.0


def quantities(p, values):
    """Every propagated quantity for one set of inputs: ``values`` maps input keys to floats
    (the others are taken from ``p``).  The linear k is the unlimited-preload inverse (the
    calibration's analytic parameter); :func:`preload_check` says whether a preload limits it."""
    x = dict((k, p[k]) for k in UNCERTAIN_KEYS)
    x.update(values)
    sigma_t = targets.tensile_strength(x["material.cohesion_Pa"], x["material.internal_friction_angle_deg"])
    forces = {"F_vdW1": targets.rumpf_molerus_force(sigma_t, x["material.sauter_diameter_m"], x["material.porosity"]),
              "F_vdW2": targets.hamaker_force(x["material.hamaker_constant_J"], x["material.curvature_radius_m"],
                                              x["material.separation_distance_m"])}
    R, nu = p["particle.radius_m"], p["particle.poisson_ratio"]
    E_eff = contact.effective_modulus(x["particle.youngs_modulus_Pa"], nu, x["particle.youngs_modulus_Pa"], nu)
    R_eff = contact.effective_radius(R, R)
    out = {}
    for t in TARGETS:
        out[t + "_N"] = forces[t]
        out["gamma_%s_J_m2" % t] = inverse.jkr_surface_energy_for_force(forces[t], R_eff)
        out["k_%s_J_m3" % t] = inverse.linear_energy_density_for_force(forces[t], E_eff, R_eff, R)
    return out


def draw(dists, p, n, seed):
    """Seeded samples {key: array of n}; samples outside an input's domain are dropped from every
    input.  Returns (samples, number dropped)."""
    rng = np.random.default_rng(seed)
    samples = {}
    for key in UNCERTAIN_KEYS:          # a fixed order: the same seed gives the same samples
        d = dists.get(key)
        if d is None:
            continue
        samples[key] = rng.normal(p[key], d[1], n) if d[0] == "normal" else rng.uniform(d[1], d[2], n)
    keep = np.ones(n, dtype=bool)
    for key, arr in samples.items():
        keep &= np.array([_valid(key, v) for v in arr])
    return {k: a[keep] for k, a in samples.items()}, int(n - keep.sum())


def monte_carlo(p, dists, n=DEFAULT_SAMPLES, seed=DEFAULT_SEED):
    """{quantity: array} over the kept samples, and the number dropped."""
    samples, dropped = draw(dists, p, n, seed)
    kept = n - dropped
    out = {q: np.empty(kept) for q in QUANTITIES}
    for i in range(kept):
        row = quantities(p, {k: float(a[i]) for k, a in samples.items()})
        for q in QUANTITIES:
            out[q][i] = row[q]
    return out, dropped


def percentiles(values):
    """{quantity: [p2.5, p16, p50, p84, p97.5]}."""
    return {q: [float(v) for v in np.percentile(a, PERCENTILES)] for q, a in values.items()}


def _ends(p, key, d):
    if d[0] == "normal":
        return p[key] - d[1], p[key] + d[1]
    return d[1], d[2]


def one_at_a_time(p, dists):
    """Rows {input, key, low, high, changes: {quantity: (rel. change at low, at high)}, largest},
    sorted by the largest relative change of gamma or k, largest first."""
    base = quantities(p, {})
    rows = []
    for key, d in dists.items():
        lo, hi = _ends(p, key, d)
        at = [quantities(p, {key: v}) if _valid(key, v) else None for v in (lo, hi)]
        changes = {}
        for q in QUANTITIES[2:]:
            changes[q] = tuple(None if a is None else a[q] / base[q] - 1.0 for a in at)
        largest = max(abs(c) for pair in changes.values() for c in pair if c is not None)
        rows.append({"input": SHORT[key], "key": key, "low": lo, "high": hi, "changes": changes,
                     "largest": largest})
    rows.sort(key=lambda r: -r["largest"])
    return rows


def study_preload_overlap(p, k, E_eff, R_eff, R):
    """The largest sphere-sphere overlap of the study's loading for energy density k  [m]
    (simulation.preload_kind / preload_value as the pull-off protocol reads them)."""
    curve = linear_cohesion.LinearCohesionCurve(k, E_eff, R_eff, R)
    kind, value = p["simulation.preload_kind"], p["simulation.preload_value"]
    if kind == "overlap_ratio":
        return value * curve.overlap_at_force_minimum
    if kind == "overlap_m":
        return value
    lo = curve.zero_force_overlap          # the repulsive branch: the force rises from 0 here
    hi = 2.0 * lo
    while curve.force(hi) < value:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if curve.force(mid) < value else (lo, mid)
    return hi


def preload_check(p, base):
    """{target: {k, delta_star_m, preload_overlap_m, limited}} for the file's values."""
    R, nu, E = p["particle.radius_m"], p["particle.poisson_ratio"], p["particle.youngs_modulus_Pa"]
    E_eff, R_eff = contact.effective_modulus(E, nu, E, nu), contact.effective_radius(R, R)
    out = {}
    for t in TARGETS:
        k = base["k_%s_J_m3" % t]
        d_star = linear_cohesion.LinearCohesionCurve(k, E_eff, R_eff, R).overlap_at_force_minimum
        d_pre = study_preload_overlap(p, k, E_eff, R_eff, R)
        out[t] = {"k_J_m3": k, "delta_star_m": d_star, "preload_overlap_m": d_pre, "limited": d_pre < d_star}
    return out


def porosity_effect(p, porosity_range=PAPER_POROSITY_RANGE):
    """F_vdW,1 and its gamma, k at the file's porosity and at the ends of ``porosity_range``."""
    rows = []
    for eps in (p["material.porosity"],) + tuple(porosity_range):
        q = quantities(p, {"material.porosity": eps})
        rows.append({"porosity": eps, "F_vdW1_N": q["F_vdW1_N"], "gamma_J_m2": q["gamma_F_vdW1_J_m2"],
                     "k_J_m3": q["k_F_vdW1_J_m3"]})
    return rows


def statements(p, dists, oat, preload, porosity_rows):
    """The sentences the command prints under its tables."""
    out = ["k depends on E: k is proportional to E*^(2/3) (docs/physics.md#inverse), so a softened "
           "modulus changes it and the k found here holds only with E = %.3g Pa; gamma = F/(3 pi R*) "
           "does not depend on E." % p["particle.youngs_modulus_Pa"]]
    e_row = [r for r in oat if r["key"] == "particle.youngs_modulus_Pa"]
    if e_row:
        c = e_row[0]["changes"]["k_F_vdW1_J_m3"]
        out.append("E moved by its uncertainty changes k by %+.1f %% / %+.1f %% and gamma by 0 %%."
                   % (100 * c[0], 100 * c[1]))
    for t, x in preload.items():
        out.append("%s: the study's preload overlap %.3g m is %s delta* = %.3g m of k = %.4g J/m3: %s."
                   % (t, x["preload_overlap_m"], "below" if x["limited"] else "at or beyond",
                      x["delta_star_m"], x["k_J_m3"],
                      "the preload LIMITS k (the pull-off is |F(delta_max)|, not F_min)" if x["limited"]
                      else "the preload does not limit k"))
    eps = p["material.porosity"]
    if eps < RANDOM_CLOSE_PACKING_POROSITY:
        a, lo, hi = porosity_rows
        out.append("eps = %.4g is below random close packing (%.2f): eps of %.2f-%.2f gives F_vdW,1 = "
                   "%.3g-%.3g N (here %.3g N), gamma = %.3g-%.3g J/m2, k = %.3g-%.3g J/m3."
                   % (eps, RANDOM_CLOSE_PACKING_POROSITY, lo["porosity"], hi["porosity"], lo["F_vdW1_N"],
                      hi["F_vdW1_N"], a["F_vdW1_N"], lo["gamma_J_m2"], hi["gamma_J_m2"], lo["k_J_m3"],
                      hi["k_J_m3"]))
    if not dists:
        out.append("No input carries an uncertainty (add sd: or interval: [low, high] to its mapping, "
                   "or give --porosity-range LOW HIGH): the percentiles are the file's values.")
    return out


def analyse(p, n=DEFAULT_SAMPLES, seed=DEFAULT_SEED, porosity_range=None):
    """The whole propagation as a JSON-ready dict (the samples themselves under '_samples')."""
    if not n >= 2:
        raise InputValueError("--samples %r: at least 2 samples are needed" % n)
    dists = distributions(p, porosity_range)
    values, dropped = monte_carlo(p, dists, n, seed)
    base = quantities(p, {})
    oat = one_at_a_time(p, dists)
    preload = preload_check(p, base)
    por = porosity_effect(p)
    pct = percentiles(values)
    return {"samples": n, "seed": seed, "dropped": dropped, "percentile_levels": list(PERCENTILES),
            "inputs": {k: list(d) for k, d in dists.items()}, "nominal": base,
            "percentiles": pct, "band": band_of(pct, contact.effective_radius(p["particle.radius_m"],
                                                                               p["particle.radius_m"])),
            "one_at_a_time": oat, "preload": preload,
            "porosity_effect": por, "statements": statements(p, dists, oat, preload, por),
            "_samples": values}


def verification_points(result):
    """(law, target, level, parameter value) for the 2.5/50/97.5 percentiles of gamma and k."""
    out = []
    for law, prefix in (("jkr", "gamma"), ("linear", "k")):
        for t in TARGETS:
            q = "%s_%s_%s" % (prefix, t, "J_m2" if law == "jkr" else "J_m3")
            for level in (2.5, 50.0, 97.5):
                out.append((law, t, level, result["percentiles"][q][PERCENTILES.index(level)]))
    return out


def expected_force(p, law, parameter):
    """The analytic largest tensile force of ``law`` at ``parameter`` with the file's E, R  [N]."""
    R, nu, E = p["particle.radius_m"], p["particle.poisson_ratio"], p["particle.youngs_modulus_Pa"]
    E_eff, R_eff = contact.effective_modulus(E, nu, E, nu), contact.effective_radius(R, R)
    if law == "jkr":
        return jkr.JKRCurve(parameter, E_eff, R_eff).pulloff_force
    return -linear_cohesion.LinearCohesionCurve(parameter, E_eff, R_eff, R).force_minimum


#: The band's levels: p2.5, p50, p97.5 (a 95 % band and its median).
BAND_LEVELS = (2.5, 50.0, 97.5)


def band_of(pct, R_eff):
    """{law: {target: [p2.5, p50, p97.5]}} of the law parameter (jkr, dmt: gamma; linear: k) from
    the percentiles ``pct``; DMT's gamma = F / (4 pi R*) is monotone in F, so its percentiles are
    those of F mapped through it (``R_eff`` the pair's effective radius)."""
    idx = [PERCENTILES.index(level) for level in BAND_LEVELS]
    out = {"jkr": {}, "linear": {}, "dmt": {}}
    for t in TARGETS:
        out["jkr"][t] = [pct["gamma_%s_J_m2" % t][i] for i in idx]
        out["linear"][t] = [pct["k_%s_J_m3" % t][i] for i in idx]
        out["dmt"][t] = [inverse.dmt_surface_energy_for_force(pct[t + "_N"][i], R_eff) for i in idx]
    return out


#: The parameters the propagation reads besides the uncertain inputs (quantities: R, nu;
#: preload_check: the study's preload): with UNCERTAIN_KEYS, the values a record is checked on.
READ_KEYS = ("particle.radius_m", "particle.poisson_ratio", "simulation.preload_kind", "simulation.preload_value")


def made_from(p):
    """What a record made from resolved params ``p`` was made from (its ``made_from`` entry,
    analysis.records.uncertainty_record.made_from): the parameter set's hash (analysis.run.identity),
    the values the propagation reads and the file's sd / interval (without a --porosity-range
    override: a record made with one still belongs to the same file)."""
    return record_mod.made_from(identity.digest(identity.identity(p)),
                                {k: p[k] for k in UNCERTAIN_KEYS + READ_KEYS}, distributions(p))


def current_record(results_dir, p, stream=None):
    """The uncertainty record of ``results_dir`` if it was made from ``p``'s values and sd /
    interval; None without one, and None with a one-line warning on ``stream`` (stderr) naming the
    file when it was made from other inputs.  ``p`` None: the record unchecked."""
    if p is None:
        return read_uncertainty_record(results_dir)
    return record_mod.read_current(results_dir, made_from(p), stream)


def band_of_record(record):
    """The band of an uncertainty record: {law: {target: (p2.5, p50, p97.5)}} (laws jkr, linear,
    dmt; targets F_vdW1, F_vdW2), None for no record.  A record written before the band was
    stored gives its jkr and linear bands from the percentiles."""
    if record is None:
        return None
    band = record.get("band")
    if band is None:
        idx = [PERCENTILES.index(level) for level in BAND_LEVELS]
        pct = record.get("percentiles") or {}
        band = {"jkr": {t: [pct["gamma_%s_J_m2" % t][i] for i in idx] for t in TARGETS},
                "linear": {t: [pct["k_%s_J_m3" % t][i] for i in idx] for t in TARGETS}}
    return {law: {t: tuple(float(v) for v in vals) for t, vals in by_target.items()}
            for law, by_target in band.items()}


def read_band(results_dir, p=None, stream=None):
    """The band of ``results_dir``'s uncertainty record (:func:`band_of_record`), None when the
    folder has none or, given the resolved params ``p``, when the record was made from other
    inputs (:func:`current_record`: one warning line on ``stream``)."""
    return band_of_record(current_record(results_dir, p, stream))


def read_warnings(results_dir, p=None, stream=None):
    """The p50 warnings of ``results_dir``'s uncertainty record (:func:`median_warnings`), [] without
    one (or, given ``p``, without a current one: :func:`current_record`)."""
    return list((current_record(results_dir, p, stream) or {}).get("warnings") or [])


def distribution_lines(p, dists):
    """One line per uncertain input: the distribution it was sampled from.  An interval is
    sampled as uniform: where its midpoint is not the file's value, the line says so (the
    samples are then not centred on the value, and the p50 moves)."""
    out = []
    for key, d in dists.items():
        if d[0] == "normal":
            out.append("%s (%s): normal, mean %g (the file's value), sd %g" % (SHORT[key], key, p[key], d[1]))
            continue
        mid = 0.5 * (d[1] + d[2])
        off = mid / p[key] - 1.0
        out.append("%s (%s): uniform on [%g, %g] (an interval is sampled as uniform); %s" % (
            SHORT[key], key, d[1], d[2], "centred on the file's value %g" % p[key] if abs(off) < 1e-9 else
            "ASYMMETRIC: its midpoint %g is %+.1f %% from the file's value %g" % (mid, 100.0 * off, p[key])))
    if "material.sauter_diameter_m" in dists and "material.curvature_radius_m" not in dists:
        out.append("r (material.curvature_radius_m) = %g m is fixed: it is its own entry, not d_sv / 2, so d_sv's "
                   "uncertainty does not reach F_vdW,2 (give r an sd, e.g. d_sv's sd / 2, to carry it)"
                   % p["material.curvature_radius_m"])
    return out


def median_standard_error(p16, p84, n):
    """The sampling standard error of a Monte Carlo median of n samples, from its p16-p84 spread
    (sqrt(pi / 2) sd / sqrt(n) for a normal)."""
    return math.sqrt(math.pi / 2.0) * 0.5 * (p84 - p16) / math.sqrt(n)


def median_warnings(result, calibrated):
    """One warning line per (law, target) whose p50 differs from the calibrated value by more
    than its numerical bracketing and than 3 standard errors of the Monte Carlo median (noise of
    the sampling itself).  ``calibrated``: rows {law, target, value, bracketing[, what]} (the
    calibration record's simulated_parameter and uncertainty; :func:`calibrated_rows`)."""
    out = []
    n = max(result["samples"] - result.get("dropped", 0), 1)
    for row in calibrated:
        law, t = row["law"], row["target"]
        band = (result.get("band") or {}).get(law, {}).get(t)
        if band is None or row.get("value") is None:
            continue
        # DMT's gamma is 3/4 of JKR's for every sample: the same relative noise
        pct = result["percentiles"][("k_%s_J_m3" if law == "linear" else "gamma_%s_J_m2") % t]
        noise = 3.0 * median_standard_error(pct[1], pct[3], n) * band[1] / pct[2]
        diff = band[1] - row["value"]
        limit = max(float(row.get("bracketing") or 0.0), noise)
        if abs(diff) > limit:
            out.append("Warning: %s %s: p50 = %.4g differs from the %s %.4g by %+.2g %% (more than the "
                       "bracketing %.2g and the sampling noise %.2g): an interval not centred on the file's value "
                       "(see the distributions) or a formula nonlinear in the inputs moves the median"
                       % (law, t, band[1], row.get("what", "calibrated"), row["value"], 100.0 * diff / row["value"],
                          float(row.get("bracketing") or 0.0), noise))
    return out


def calibrated_rows(cal, result=None):
    """The rows :func:`median_warnings` compares with: the calibration's results ({law, target,
    value: simulated_parameter, bracketing: uncertainty}); without a calibration, the analytic
    values at the file's inputs (``result["nominal"]``, no bracketing)."""
    if cal and cal.get("results"):
        return [{"law": r["law"], "target": r["target"], "value": r.get("simulated_parameter"),
                 "bracketing": r.get("uncertainty")} for r in cal["results"]]
    nominal = (result or {}).get("nominal") or {}
    return [{"law": law, "target": t, "value": nominal.get(q % t), "bracketing": 0.0, "what": "analytic"}
            for law, q in (("jkr", "gamma_%s_J_m2"), ("linear", "k_%s_J_m3")) for t in TARGETS]
