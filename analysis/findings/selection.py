"""Which runs and values the figures and the report show: usable runs of a law from the reduced
table (analysis.records.reduce), the break-off convention and protocols present, the contact
set-up, the surface energy of Fig. 2b."""
import math

import numpy as np
import pandas as pd

from analysis.findings.paper import PAPER_FIG2B_GAMMA
from analysis.physics import jkr
from analysis.physics import references
from analysis.physics.catalogue import PROTOCOLS
from analysis.records.reduce import params_from_table, usable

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


def fig2b_choice(df, gamma=PAPER_FIG2B_GAMMA, paper_material=True):
    """(surface energy, why in words) that fig2b shows: of the JKR surface energies run (usable
    runs) at two or more dt fractions, the one run at the most dt fractions (the user's own dt
    sweep); among ties the nearest to ``gamma`` (in log) for the paper's material, else the
    median of the tied values.  (None, None) if none was run at two dt fractions."""
    good, _ = usable_runs_of_law(df, "jkr")
    if good.empty:
        return None, None
    n_dt = good.groupby("parameter")["dt_fraction"].nunique()
    multi = n_dt[n_dt >= 2]
    if not len(multi):
        return None, None
    top = sorted(float(v) for v in multi[multi == multi.max()].index)
    why = "the surface energy run at the most time steps (%d)" % int(multi.max())
    if len(top) == 1:
        return top[0], why
    if paper_material:
        return nearest(top, gamma), why + ", of the %d so run the nearest to %.4g J/m²" % (len(top), gamma)
    return top[(len(top) - 1) // 2], why + ", the median of the %d so run" % len(top)


def fig2b_surface_energy(df, gamma=PAPER_FIG2B_GAMMA, paper_material=True):
    """The surface energy of :func:`fig2b_choice` (None if there is none)."""
    return fig2b_choice(df, gamma, paper_material)[0]
