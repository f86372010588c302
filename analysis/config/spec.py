"""One parameter's specification (:class:`Spec`) and the value checks the schemas share: a leaf of
analysis/config that analysis.config.schema and analysis.config.bulk_schema both import."""


def _positive(v):
    return None if v > 0 else "must be > 0"


def _non_negative(v):
    return None if v >= 0 else "must be >= 0"


def _poisson(v):
    return None if -1.0 < v < 0.5 else "must lie in (-1, 0.5)"


def _open_unit(v):
    return None if 0.0 < v < 1.0 else "must lie in (0, 1)"


def _angle(v):
    return None if 0.0 < v < 90.0 else "must lie in (0, 90) degrees"


def _at_least_one(v):
    return None if v >= 1 else "must be >= 1"


def _at_least_two(v):
    return None if v >= 2 else "must be >= 2"


def _restitution(v):
    return None if 0.0 < v <= 1.0 else "must lie in (0, 1]"


def _choice(options):
    def check(v):
        return None if v in options else "must be one of %s" % ", ".join(options)
    return check


class Spec:
    """One parameter: type, unit, check, default and a line of documentation."""

    __slots__ = ("kind", "unit", "check", "default", "doc", "nullable", "plausible")

    def __init__(self, kind, unit, check, default, doc, nullable=False, plausible=None):
        self.kind, self.unit, self.check = kind, unit, check
        self.default, self.doc, self.nullable = default, doc, nullable
        # (low, high), inclusive: what a powder can have; outside it the value is refused unless
        # allow_implausible (a unit slip such as 20 m for 20 um is the usual cause).
        self.plausible = plausible
