"""The validity limits of a pull-off run: what the scene and the contact laws can represent.

Pure functions of numbers (no YADE, no run context): the caller (analysis/simulation/context.py)
lists the overlaps and contact radii the run is set to reach, each as a :class:`Quantity`, and
:func:`violations` returns the limits they cross.  A run that crosses one is not made: its
summary has the outcome ``outside-validity`` (analysis.records.schema), the reason of
:func:`reason` and no force.  docs/physics.md#validity gives the limits and why.

The limits are HARD ones, near where the two-sphere scene stops describing two spheres at all;
far below them lies the report's small-strain flag (a_0/R and delta_max/R < 0.1:
analysis.findings.strain, drawn by analysis.figures.curves), which flags runs but never refuses one.

- An overlap (a free sphere's seat on its plate, the sphere-sphere preload, the plate contact
  under the preload, the law's characteristic overlap) at most ``OVERLAP_LIMIT_RATIO`` = 0.75 R:
  at 1 R a sphere's centre reaches the other body (its plate's plane, the other sphere's
  surface), which the scene cannot represent; the quarter radius short of it is room for the
  dynamics around the planned overlaps (measured: +0.03 R in the default study).
- The JKR contact radius of the measured, sphere-sphere contact at the preload at most
  ``CONTACT_RADIUS_LIMIT_RATIO`` = 0.9 R: a contact circle cannot be wider than the sphere.
  The plate contacts only carry their sphere: their law is not checked beyond the overlap.

A plate that cannot carry its sphere (the weight above the largest tension of the plate contact:
no seat) is NOT outside validity: the scene represents it (the sphere starts touching its plate
and falls), and the run reports what happens (``plate-broke-first`` in the default study's five
linear-cohesion runs at k = 1e5 J/m3).
"""
import math
from dataclasses import dataclass

#: Largest overlap (any contact) over the sphere radius a run may be set to reach.
OVERLAP_LIMIT_RATIO = 0.75
#: Largest JKR contact radius over the sphere radius a run may be set to reach.
CONTACT_RADIUS_LIMIT_RATIO = 0.9

#: The criteria, by name (the ``validity_criteria`` of an outside-validity summary).
SEAT_OVERLAP = "seat-overlap"
PRELOAD_OVERLAP = "preload-overlap"
PLATE_PRELOAD_OVERLAP = "plate-preload-overlap"
CHARACTERISTIC_OVERLAP = "characteristic-overlap"
CONTACT_RADIUS = "contact-radius"
CRITERIA = (SEAT_OVERLAP, PRELOAD_OVERLAP, PLATE_PRELOAD_OVERLAP, CHARACTERISTIC_OVERLAP, CONTACT_RADIUS)

#: What crossing each criterion means (the end of the reason).
CONSEQUENCE = {
    SEAT_OVERLAP: "the sphere would sink into its plate (at 1 R its centre reaches the plate's plane)",
    PRELOAD_OVERLAP: "the spheres would interpenetrate (at 1 R a sphere's centre reaches the other's surface)",
    PLATE_PRELOAD_OVERLAP: "the preload would push the sphere into its plate (at 1 R its centre reaches the "
                           "plate's plane)",
    CHARACTERISTIC_OVERLAP: "the law's overlap scale (gaps, speeds, break-off) is a large fraction of the sphere",
    CONTACT_RADIUS: "the contact circle would be nearly as wide as the sphere, far outside the paraboloid "
                    "(small-strain) contact theory of the law",
}
LIMIT_RATIO = {SEAT_OVERLAP: OVERLAP_LIMIT_RATIO, PRELOAD_OVERLAP: OVERLAP_LIMIT_RATIO,
               PLATE_PRELOAD_OVERLAP: OVERLAP_LIMIT_RATIO, CHARACTERISTIC_OVERLAP: OVERLAP_LIMIT_RATIO,
               CONTACT_RADIUS: CONTACT_RADIUS_LIMIT_RATIO}


@dataclass(frozen=True)
class Quantity:
    """One length the run is set to reach: its criterion, what it is (words), its value [m]."""
    criterion: str
    what: str
    value_m: float


@dataclass(frozen=True)
class Violation:
    """A quantity beyond its limit: ``ratio`` and ``limit_ratio`` are over the sphere radius."""
    criterion: str
    what: str
    ratio: float
    limit_ratio: float

    @property
    def reason(self):
        """One line naming the criterion and its numbers."""
        return "%s %.4g R above the limit %g R: %s" % (self.what, self.ratio, self.limit_ratio,
                                                      CONSEQUENCE[self.criterion])


def violations(radius_m, quantities):
    """The :class:`Violation` of every quantity beyond its limit, in the order given.  A
    non-finite value (a quantity the set-up could not compute) is a violation too: a run is
    only made when every quantity is known to lie within its limit."""
    out = []
    for q in quantities:
        ratio = abs(q.value_m) / radius_m
        limit = LIMIT_RATIO[q.criterion]
        if not (ratio <= limit):
            out.append(Violation(q.criterion, q.what, ratio if math.isfinite(ratio) else math.inf, limit))
    return out


def reason(found):
    """One line: the first violation's reason, and how many more criteria were crossed."""
    if not found:
        return None
    more = len(found) - 1
    return found[0].reason + ("" if not more else " (and %d more: %s)"
                              % (more, ", ".join(v.what for v in found[1:])))


def summary_fields(found):
    """The summary fields of an outside-validity run (JSON-ready)."""
    return {"validity_criteria": [v.criterion for v in found],
            "validity_ratios": [{"criterion": v.criterion, "what": v.what, "ratio": v.ratio,
                                 "limit_ratio": v.limit_ratio} for v in found]}
