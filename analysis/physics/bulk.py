"""Closed forms of the bulk tensile test: a packing of equal spheres whose contacts pull off at F.

SI units; stresses positive in tension (YADE's ``utils.getStress`` sign: negative is compression).
docs/physics.md#bulk-tensile-test holds the equations and their sources:

- eq (2) of the paper (Rumpf-Molerus) read as a strength: sigma_t = F (1 - eps) / (eps d^2), the
  inverse of :func:`analysis.physics.targets.rumpf_molerus_force` (one source of truth);
- Rumpf's original form with the coordination number z: sigma_t = (1 - eps) z F / (pi d^2); the
  two agree when z eps = pi (:func:`rumpf_molerus_coordination`);
- the Love-Weber stress of a simple cubic lattice (spacing a, one contact force f per bond): each
  axis carries sigma = f / a^2, the closed form the stress measurement is tested against;
- the inertial number I = strain_rate d sqrt(rho / sigma) of a quasi-static test (GDR MiDi 2004).
"""
import math

from analysis.physics.targets import rumpf_molerus_force


def rumpf_molerus_strength(force_N, diameter_m, porosity):
    """sigma_t = F (1 - eps) / (eps d^2), eq (2) solved for the strength  [Pa]."""
    return force_N / rumpf_molerus_force(1.0, diameter_m, porosity)


def rumpf_strength(force_N, diameter_m, porosity, coordination):
    """Rumpf (1970): sigma_t = (1 - eps) z F / (pi d^2)  [Pa], with the measured coordination z."""
    return (1.0 - porosity) * coordination * force_N / (math.pi * diameter_m ** 2)


def rumpf_molerus_coordination(porosity):
    """The coordination z = pi / eps for which Rumpf's form equals eq (2)  [-]."""
    return math.pi / porosity


def force_for_strength(strength_Pa, diameter_m, porosity):
    """The pair force that eq (2) needs for ``strength_Pa``: F = sigma d^2 eps / (1 - eps)  [N]."""
    return rumpf_molerus_force(strength_Pa, diameter_m, porosity)


def simple_cubic_stress(bond_force_N, spacing_m):
    """Love-Weber stress of a simple cubic lattice along each axis: f l / V per sphere, l = a,
    V = a^3: f / a^2  [Pa] (tensile bond force positive gives tensile stress)."""
    return bond_force_N / spacing_m ** 2


def inertial_number(strain_rate_1_s, diameter_m, density_kg_m3, stress_Pa):
    """I = strain_rate d sqrt(rho / |sigma|)  [-]; quasi-static when I is small (< 1e-3)."""
    return abs(strain_rate_1_s) * diameter_m * math.sqrt(density_kg_m3 / abs(stress_Pa))


def strain_rate_for_inertial_number(inertial, diameter_m, density_kg_m3, stress_Pa):
    """The strain rate giving inertial number ``inertial`` at stress ``stress_Pa``  [1/s]."""
    return inertial / (diameter_m * math.sqrt(density_kg_m3 / abs(stress_Pa)))


def sphere_volume(radius_m):
    """(4/3) pi R^3  [m^3]."""
    return 4.0 / 3.0 * math.pi * radius_m ** 3


def porosity(solid_volume_m3, cell_volume_m3):
    """eps = 1 - V_s / V  [-]."""
    return 1.0 - solid_volume_m3 / cell_volume_m3


def coordination(contact_count, particle_count):
    """Mean coordination z = 2 N_c / N  [-]."""
    return 2.0 * contact_count / particle_count if particle_count else float("nan")


def mechanical_coordination(pairs, particle_count, min_contacts=2):
    """(z without rattlers, number of rattlers): particles with fewer than ``min_contacts``
    contacts are removed, repeatedly (a removal can make a neighbour a rattler), and z is
    2 N_c / N over the rest.  ``pairs``: iterable of (i, j) contacts, ids 0..particle_count-1."""
    pairs = [tuple(p) for p in pairs]
    alive = set(range(particle_count))
    while True:
        degree = dict.fromkeys(alive, 0)
        kept = [(i, j) for i, j in pairs if i in alive and j in alive]
        for i, j in kept:
            degree[i] += 1
            degree[j] += 1
        loose = {i for i, n in degree.items() if n < min_contacts}
        if not loose:
            break
        alive -= loose
        pairs = kept
    return coordination(len(kept), len(alive)), particle_count - len(alive)
