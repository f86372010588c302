"""Which runs and values the figures show: usable runs of a law from the reduced table
(analysis.records.reduce), the break-off convention and protocols present, the contact set-up."""
import functools
import math

import numpy as np
import pandas as pd

from analysis.config import params as params_mod
from analysis.physics import jkr
from analysis.physics import references
from analysis.records.reduce import params_from_table, usable
from analysis.records.schema import PROTOCOLS

#: The physical keys that say which powder is studied: the bulk measurements (Table 1 for the
#: paper's beads) and the particle's size and density.  The moduli are left out: the paper does
#: not give them (its Table 2 is missing), so a study of the beads with another assumed E is
#: still a study of the paper's material.
MATERIAL_KEYS = ("material.sauter_diameter_m", "material.cohesion_Pa", "material.internal_friction_angle_deg",
                 "material.porosity", "material.hamaker_constant_J", "material.separation_distance_m",
                 "material.curvature_radius_m", "particle.radius_m", "particle.density_kg_m3")
_SAME_RTOL = 1e-6


@functools.lru_cache(maxsize=1)
def _paper_material():
    p = params_mod.load(params_mod.DEFAULT_PARAMS)
    return {k: float(p[k]) for k in MATERIAL_KEYS}


def is_paper_material(params):
    """Whether ``params`` (a Params or a dict of dotted keys) describe the paper's glass beads:
    every key of :data:`MATERIAL_KEYS` equal (to 1e-6 relative) to params/default.yaml's.  None
    (no parameters) counts as the paper's material, the default."""
    if params is None:
        return True
    ref = _paper_material()
    for key, value in ref.items():
        try:
            v = float(params[key])
        except (KeyError, TypeError, ValueError):
            return False
        if not math.isclose(v, value, rel_tol=_SAME_RTOL):
            return False
    return True


#: Reduced-table columns the figures use as numbers.
NUMERIC_COLUMNS = ("peak_tensile_force_N", "reference_force_N", "parameter", "dt_fraction",
                   "effective_radius_m", "effective_modulus_Pa")


def with_numeric_columns(df):
    """A copy of ``df`` with :data:`NUMERIC_COLUMNS` as numbers (unparsable cells NaN)."""
    df = df.copy()
    for c in NUMERIC_COLUMNS:
        if c in df:
            df[c] = pd.to_numeric(df[c], errors="coerce")
    return df


def usable_runs_of_law(df, law):
    """(usable runs of ``law``, number of runs of ``law`` left out)."""
    if df is None or len(df) == 0 or "law" not in df:
        return pd.DataFrame(columns=getattr(df, "columns", [])), 0
    all_law = df[df["law"] == law]
    good = with_numeric_columns(all_law[usable(all_law)]) if len(all_law) else all_law
    return good, len(all_law) - len(good)


def main_breakoff(good):
    """(JKR runs of the default break-off convention (edem), else of the most common one, that
    convention); (``good``, None) if the runs have none."""
    if good.empty or "breakoff" not in good or good["breakoff"].isna().all():
        return good, None
    b = jkr.DEFAULT_BREAKOFF if (good["breakoff"] == jkr.DEFAULT_BREAKOFF).any() else good["breakoff"].mode().iloc[0]
    return good[good["breakoff"] == b], b


def protocols_present(good):
    """The protocols of the runs: the known ones in their order, then any other, sorted."""
    present = [p for p in good["protocol"].dropna().unique()]
    return [p for p in PROTOCOLS if p in present] + sorted(p for p in present if p not in PROTOCOLS)


def sphere_contact(good, p):
    """(E* [Pa], R* [m]) of the sphere-sphere contact (median of the runs' summaries, else from
    ``p``) and the particle radius R [m]."""
    s = references.contact_setup(p)
    E = R = math.nan
    if len(good):
        E = float(np.nanmedian(good["effective_modulus_Pa"])) if good["effective_modulus_Pa"].notna().any() else math.nan
        R = float(np.nanmedian(good["effective_radius_m"])) if good["effective_radius_m"].notna().any() else math.nan
    if not E > 0:
        E = s["sphere_effective_modulus_Pa"]
    if not R > 0:
        R = s["sphere_effective_radius_m"]
    return E, R, s["radius_m"]


def params_or_table(df, params):
    """``params`` if given, else the parameters the table's runs were made with."""
    return params if params is not None else params_from_table(df)


def nearest(values, target, log=True):
    """The value of ``values`` nearest to ``target`` (in log by default)."""
    v = np.asarray(sorted(set(values)), float)
    d = np.abs(np.log(v / target)) if log else np.abs(v - target)
    return float(v[int(np.argmin(d))])
