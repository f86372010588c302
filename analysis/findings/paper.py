"""The paper being reproduced: whether a study is of its material (the glass beads of its
Table 1, :func:`is_paper_material`) and the conditions of its figures (the surface energy of
Fig. 2b, the time step of Fig. 3).  The figures draw the paper's comparison lines and the report
words its comparison from these."""
import functools
import math

from analysis.config import params as params_mod

PAPER_FIG2B_GAMMA = 170.0       # J/m2, the surface energy of the paper's Fig. 2b
PAPER_FIG3_DT_FRACTION = 0.02   # the time step of the paper's Fig. 3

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
