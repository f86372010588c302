"""Numerics of the pull-off run (no files, no plots, no run context): leapfrog stability limits,
sampling bounds and equilibrium solves (``stability``), the validity limits (``validity``),
bracketing root finding (``roots``).  The plate speed schedule, which reads the run context, is
analysis.simulation.schedule."""
