"""Physics: closed forms only (no files, no plots, no YAML).  SI units.

- ``contact``          E*, R*, G, Hertz force and stiffness, the Rayleigh step (eq 11)
- ``targets``          bulk target forces: Rumpf-Molerus (eqs 1-2), Hamaker (eq 3)
- ``jkr``              JKR (eqs 4-5): the curve, its characteristic points, the hysteretic contact
- ``linear_cohesion``  Hertz + linear cohesion (eqs 9-10)
- ``dmt``              DMT (YADE's built-in adhesion), 4 pi gamma R*
- ``inverse``          law parameter for a target pull-off force
- ``references``       resolved parameters -> E*, R* and the pull-off reference of each law
- ``catalogue``        the model vocabulary: laws, protocols, each law's parameter and display name

Equations, conventions and sources: docs/physics.md.
"""
