"""Findings drawn from the reduced runs (data, no drawing): time-step convergence
(``convergence``), the seed protocol (``seed``), numerical stability (``stability``), the
ablation (``ablation``), the uncertainty (``uncertainty``), which runs and values the figures and
the report show (``selection``), the small-strain range and the representative runs
(``strain``), the paper's material and the conditions of its figures (``paper``).  The figures
draw these and the report words them; neither computes them."""
