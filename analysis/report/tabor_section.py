"""The report's Tabor-parameter subsection: which side of the JKR-DMT transition the calibrated
surface energies lie (docs/physics.md#tabor), with the modulus of the parameter file and, for the
paper's glass beads, with real soda-lime glass."""
import pandas as pd

from analysis.physics import contact
from analysis.records.reduce import usable
from analysis.physics.catalogue import LAW_DISPLAY_NAME
from analysis.report.format import markdown_table, number


def law_name(law):
    name = LAW_DISPLAY_NAME.get(law, law)
    return name[:1].upper() + name[1:]


#: Soda-lime glass, for the Tabor parameter with a real modulus (docs/physics.md#tabor).
GLASS_YOUNGS_MODULUS_PA = 63e9
GLASS_POISSON_RATIO = 0.23
#: The laws whose parameter is a surface energy (the Tabor parameter applies to them).
SURFACE_ENERGY_LAWS = ("jkr", "dmt")


def _regime(mu):
    if mu >= contact.TABOR_JKR_LIMIT:
        return "JKR"
    return "DMT" if mu <= contact.TABOR_DMT_LIMIT else "transition"


def _swept_gammas(df):
    """The surface energies of the usable JKR runs (those of Fig. 2a), sorted."""
    if df is None or not len(df):
        return []
    jkr_runs = df[usable(df) & (df["law"] == "jkr")]
    return sorted(set(pd.to_numeric(jkr_runs["parameter"], errors="coerce").dropna()))


def tabor(cal, df, p, E, Rs, paper=True):
    """Tabor's parameter of every calibrated surface energy, with the assumed E* and (for the
    paper's beads) with real glass, and its range over the swept surface energies of Fig. 2a."""
    if not paper:
        return _tabor_other(cal, df, p, E, Rs)
    z0 = p["material.separation_distance_m"]
    Eg = contact.effective_modulus(GLASS_YOUNGS_MODULUS_PA, GLASS_POISSON_RATIO,
                                   GLASS_YOUNGS_MODULUS_PA, GLASS_POISSON_RATIO)
    out = ["### Tabor parameter", "",
           "μ = (R\\* w² / (E\\*² z₀³))^(1/3) with w = 2γ (Tabor 1977, J. Colloid Interface Sci. 58, 2; "
           "docs/physics.md#tabor), z₀ = %s m (`material.separation_distance_m`), R\\* = %s m: JKR holds for "
           "μ above about %g, DMT below about %g. With the assumed E\\* = %s Pa and with real soda-lime glass "
           "(E = %s Pa, ν = %s: E\\* = %s Pa):"
           % (number(z0), number(Rs), contact.TABOR_JKR_LIMIT, contact.TABOR_DMT_LIMIT, number(E),
              number(GLASS_YOUNGS_MODULUS_PA), number(GLASS_POISSON_RATIO), number(Eg, 3)), ""]
    rows = []
    for r in (cal or {}).get("results") or []:
        gamma = r.get("simulated_parameter")
        if r["law"] not in SURFACE_ENERGY_LAWS or not isinstance(gamma, (int, float)) or not gamma > 0:
            continue
        mu, mu_g = contact.tabor_parameter(gamma, Rs, E, z0), contact.tabor_parameter(gamma, Rs, Eg, z0)
        rows.append([law_name(r["law"]), r["target"], number(gamma), "%s (%s)" % (number(mu, 3), _regime(mu)),
                     "%s (%s)" % (number(mu_g, 3), _regime(mu_g))])
    if rows:
        out += [markdown_table(["law", "target", "calibrated γ [J/m²]", "μ, assumed E*", "μ, real glass"], rows), ""]
    else:
        out += ["No calibrated surface energy to evaluate.", ""]
    gammas = _swept_gammas(df)
    if gammas:
        lo, hi = gammas[0], gammas[-1]
        out += ["Over the surface energies of the JKR runs (Fig. 2a, γ = %s–%s J/m²) μ runs from %s to %s with "
                "the assumed E\\* and from %s to %s with real glass (μ ∝ γ^(2/3))."
                % (number(lo), number(hi), number(contact.tabor_parameter(lo, Rs, E, z0), 3),
                   number(contact.tabor_parameter(hi, Rs, E, z0), 3), number(contact.tabor_parameter(lo, Rs, Eg, z0), 3),
                   number(contact.tabor_parameter(hi, Rs, Eg, z0), 3)), ""]
    return out


def _tabor_other(cal, df, p, E, Rs):
    """:func:`tabor` for another material: with the modulus of its parameter file only."""
    z0 = p["material.separation_distance_m"]
    out = ["### Tabor parameter", "",
           "μ = (R\\* w² / (E\\*² z₀³))^(1/3) with w = 2γ (Tabor 1977, J. Colloid Interface Sci. 58, 2; "
           "docs/physics.md#tabor), z₀ = %s m (`material.separation_distance_m`), R\\* = %s m, E\\* = %s Pa "
           "(from the parameter file): JKR holds for μ above about %g, DMT below about %g. A softened modulus "
           "raises μ as E\\*^(-2/3): with the material's real modulus μ is lower."
           % (number(z0), number(Rs), number(E), contact.TABOR_JKR_LIMIT, contact.TABOR_DMT_LIMIT), ""]
    rows = []
    for r in (cal or {}).get("results") or []:
        gamma = r.get("simulated_parameter")
        if r["law"] in SURFACE_ENERGY_LAWS and isinstance(gamma, (int, float)) and gamma > 0:
            mu = contact.tabor_parameter(gamma, Rs, E, z0)
            rows.append([law_name(r["law"]), r["target"], number(gamma), "%s (%s)" % (number(mu, 3), _regime(mu))])
    if rows:
        out += [markdown_table(["law", "target", "calibrated γ [J/m²]", "μ"], rows), ""]
    else:
        out += ["No calibrated surface energy to evaluate.", ""]
    gammas = _swept_gammas(df)
    if gammas:
        out += ["Over the surface energies of the JKR runs (γ = %s–%s J/m²) μ runs from %s to %s (μ ∝ γ^(2/3))."
                % (number(gammas[0]), number(gammas[-1]), number(contact.tabor_parameter(gammas[0], Rs, E, z0), 3),
                   number(contact.tabor_parameter(gammas[-1], Rs, E, z0), 3)), ""]
    return out
