"""EDEM's Hertz-Mindlin normal damping (Tsuji, Tanaka & Ishida 1992; docs/physics.md#damping).

SI units; forces positive repulsive (the sign of eq 4).  The damping force of a contact of
overlap delta closing at the overlap rate v_n = d delta / dt (> 0 while the bodies approach) is

    F_d = -2 sqrt(5/6) beta sqrt(S_n m*) v_n,     beta = ln e / sqrt(ln^2 e + pi^2),
    S_n = 2 E* sqrt(R* delta)  (the Hertz tangent stiffness; 0 for delta <= 0),

with e the coefficient of restitution (0 < e <= 1, so beta <= 0 and F_d opposes v_n) and m* the
equivalent mass, 1/m* = 1/m_i + 1/m_j (a wall counts as infinite mass: m* = m).  EDEM applies
the same normal damping to its JKR model; it acts only at a positive overlap.

The time-stepping form (:class:`NormalDamping`) folds everything but the overlap into one
constant, F_d = c0 delta^(1/4) v_n with c0 = -2 sqrt(5/6) beta sqrt(2 E* sqrt(R*) m*): one
sqrt(sqrt(delta)) and two multiplications per step.

With this form the coefficient of restitution of a head-on Hertz impact is the input e at every
impact speed, as long as the contact ends where the total force returns to zero (as the steppers
do): the substitution s = delta^(5/4) makes the impact a linear damped oscillator of damping ratio
-beta (docs/physics.md#damping).  tests/test_damping.py measures it by an independent RK4
integration: e_out = e_in within 1e-4 for 1e-3-1e-1 m/s.  If instead the tensile damping force
were cut off, e_out would be larger than e (docs/physics.md#damping gives the closed form).
"""
import math

from analysis.physics import contact

#: 2 sqrt(5/6): the prefactor of the Tsuji form.
TSUJI_FACTOR = 2.0 * math.sqrt(5.0 / 6.0)


def check_restitution(e):
    """Raise ValueError unless 0 < e <= 1."""
    if not 0.0 < e <= 1.0:
        raise ValueError("coefficient of restitution must lie in (0, 1], got %r" % (e,))


def beta(e):
    """beta = ln e / sqrt(ln^2 e + pi^2)  (-); in [-1, 0) for 0 < e < 1, 0 at e = 1."""
    check_restitution(e)
    ln_e = math.log(e)
    return ln_e / math.sqrt(ln_e * ln_e + math.pi * math.pi)


#: S_n(delta, E*, R*) = 2 E* sqrt(R* delta)  [N/m], 0 for delta <= 0: the Hertz tangent stiffness.
normal_stiffness = contact.hertz_stiffness


def equivalent_mass(m1_kg, m2_kg=math.inf):
    """m* = 1 / (1/m1 + 1/m2)  [kg]; m2 = inf (a wall, the default) gives m1."""
    if not (m1_kg > 0.0 and m2_kg > 0.0):
        raise ValueError("masses must be positive, got %r, %r kg" % (m1_kg, m2_kg))
    if math.isinf(m2_kg):
        return float(m1_kg)
    return m1_kg * m2_kg / (m1_kg + m2_kg)


def damping_force(delta_m, rate_m_s, e, E_eff, R_eff, m_eff_kg):
    """F_d = -2 sqrt(5/6) beta sqrt(S_n m*) v_n  [N]; ``rate_m_s`` = v_n = d delta / dt."""
    S_n = normal_stiffness(delta_m, E_eff, R_eff)
    return -TSUJI_FACTOR * beta(e) * math.sqrt(S_n * m_eff_kg) * rate_m_s


class NormalDamping:
    """The damping of one contact for a time-stepping law: ``force(delta, rate)`` per step.

    Parameters: ``e`` (restitution), ``E_eff`` (E*, Pa), ``R_eff`` (R*, m), ``m_eff_kg`` (m*).
    ``c0`` = -2 sqrt(5/6) beta sqrt(2 E* sqrt(R*) m*)  [N s m^-5/4], so that
    F_d = c0 delta^(1/4) v_n; ``coefficient(delta)`` = c0 delta^(1/4) [N s/m].
    """

    __slots__ = ("e", "beta", "E", "R", "m_eff", "c0")

    def __init__(self, e, E_eff, R_eff, m_eff_kg):
        self.e = float(e)
        self.beta = beta(e)
        if not (E_eff > 0.0 and R_eff > 0.0 and m_eff_kg > 0.0):
            raise ValueError("damping needs positive E*, R*, m*: got %r Pa, %r m, %r kg" % (E_eff, R_eff, m_eff_kg))
        self.E, self.R, self.m_eff = float(E_eff), float(R_eff), float(m_eff_kg)
        self.c0 = -TSUJI_FACTOR * self.beta * math.sqrt(2.0 * self.E * math.sqrt(self.R) * self.m_eff)

    def force(self, delta_m, rate_m_s):
        """F_d [N] at overlap ``delta_m`` and overlap rate ``rate_m_s`` (0 for delta <= 0)."""
        if delta_m > 0.0:
            return self.c0 * math.sqrt(math.sqrt(delta_m)) * rate_m_s
        return 0.0

    def coefficient(self, delta_m):
        """The dashpot coefficient c(delta) = F_d / v_n  [N s/m]."""
        return self.c0 * math.sqrt(math.sqrt(delta_m)) if delta_m > 0.0 else 0.0

    def describe(self):
        """Plain-float description (summary)."""
        return {"restitution": self.e, "beta": self.beta, "effective_mass_kg": self.m_eff,
                "coefficient_c0_N_s_m_-1.25": self.c0}
