"""Target interparticle forces from bulk measurements (Lupo et al. 2019, eqs 1-3, Table 1).

SI units.  These are the forces a calibrated contact law must reproduce as its pull-off force
(docs/physics.md#targets, which also derives the porosity and curvature radius the paper omits).
"""
import math


def tensile_strength(cohesion_Pa, internal_friction_angle_deg):
    """sigma_t = C / tan(phi), eq (1)  [Pa]."""
    return cohesion_Pa / math.tan(math.radians(internal_friction_angle_deg))


def rumpf_molerus_force(tensile_strength_Pa, sauter_diameter_m, porosity):
    """F_vdW,1 = sigma_t d_sv^2 eps / (1 - eps), eq (2)  [N].

    The paper does not print the porosity: 0.2986 reproduces its 1.07e-6 N.
    """
    return tensile_strength_Pa * sauter_diameter_m ** 2 * porosity / (1.0 - porosity)


def porosity_for_rumpf_molerus_force(force_N, tensile_strength_Pa, sauter_diameter_m):
    """The porosity that makes eq (2) give ``force_N``: eps = x / (1 + x), x = F/(sigma_t d^2)."""
    x = force_N / (tensile_strength_Pa * sauter_diameter_m ** 2)
    return x / (1.0 + x)


def hamaker_force(hamaker_constant_J, curvature_radius_m, separation_distance_m):
    """F_vdW,2 = A r / (12 z0^2), eq (3)  [N] (sphere-sphere van der Waals, Israelachvili)."""
    return hamaker_constant_J * curvature_radius_m / (12.0 * separation_distance_m ** 2)


def particle_weight(radius_m, density_kg_m3, gravity_m_s2=9.81):
    """Weight of one sphere, (4/3) pi R^3 rho g  [N]."""
    return (4.0 / 3.0) * math.pi * radius_m ** 3 * density_kg_m3 * gravity_m_s2


#: A DEM particle whose Bond number differs from the real particle's by more than this factor
#: does not carry the powder's ratio of cohesion to weight (the export warns).
BOND_MISMATCH_FACTOR = 10.0


def bond_number(force_N, radius_m, density_kg_m3, gravity_m_s2=9.81):
    """Granular Bond number Bo = F / (m g): the largest adhesive force over one particle's weight."""
    return force_N / particle_weight(radius_m, density_kg_m3, gravity_m_s2)


def bond_check(force_N, dem_radius_m, real_radius_m, density_kg_m3, gravity_m_s2=9.81):
    """{"dem": Bo of the DEM particle, "real": Bo of the real particle (radius d_sv / 2), "ratio":
    dem / real, "mismatch": ratio outside [1/BOND_MISMATCH_FACTOR, BOND_MISMATCH_FACTOR]} for the
    same pull-off force ``force_N``; the ratio is (real / dem radius)^3."""
    dem = bond_number(force_N, dem_radius_m, density_kg_m3, gravity_m_s2)
    real = bond_number(force_N, real_radius_m, density_kg_m3, gravity_m_s2)
    ratio = dem / real
    return {"dem": dem, "real": real, "ratio": ratio,
            "mismatch": not (1.0 / BOND_MISMATCH_FACTOR <= ratio <= BOND_MISMATCH_FACTOR)}
