# Parameter file for YOUR powder, written by `python -m analysis init DIR`.
# Self-contained: it does NOT extend params/default.yaml (the paper's glass beads); every key
# it leaves out takes the schema's default (`python -m analysis schema` lists keys, units,
# defaults and plausible ranges).
#
# What to do:
#   1. replace every value marked REPLACE with your own measurement (keep the unit: SI).
#      `source:` says where a value comes from: measured (your measurement), table1 / paper
#      (Lupo et al. 2019), derived (computed; say how in `note:`), assumed (your choice).
#      `sd:` (a standard deviation) or `interval: [low, high]` gives a value's uncertainty, which
#      `python -m analysis uncertainty` propagates to gamma and k (C, phi, eps, d_sv, A, z0, r, E);
#   2. check it:              python -m analysis validate DIR/params.yaml
#   3. see the targets and the analytic law parameters that reach them:
#                             python -m analysis targets --params DIR/params.yaml
#      (the sweeps below are placed around them by `around_targets`: nothing to re-centre);
#   4. run:                   ./run_all.sh --params DIR/params.yaml --results-dir DIR/results
#
# The example values are those of a limestone filler, NOT a recommendation: replace them.
# A value far outside what a powder can have (a radius of 20 m meant as 20 um) is refused;
# `allow_implausible: true` on a line of its own at the top level admits it on purpose.
profile: mypowder

# --- the bulk powder: eqs (1)-(3) of the paper turn these into the target forces -------------
material:
  name: My powder                      # REPLACE: shown in the report
  sauter_diameter_m:                   # d_sv [m], plausible 1e-8 - 1e-2; laser diffraction (d_3,2)
    {value: 20.0e-6, sd: 1.0e-6, unit: m, source: measured, note: "REPLACE: Sauter mean diameter d_3,2 of your size distribution, and its standard deviation (sd) over repeats"}
  cohesion_Pa:                         # C [Pa], plausible 0 - 1e5; ring shear test (yield locus intercept)
    {value: 450.0, sd: 45.0, unit: Pa, source: measured, note: "REPLACE: cohesion C from your ring shear test, at the consolidation of interest; sd over the repeated tests"}
  internal_friction_angle_deg:         # phi [deg], plausible 5 - 75; ring shear test (yield locus slope)
    {value: 35.0, sd: 1.5, unit: deg, source: measured, note: "REPLACE: angle of internal friction phi from the same ring shear test; sd over the repeats"}
  porosity:                            # eps [-], plausible 0.2 - 0.98; 1 - bulk density / particle density
    {value: 0.55, sd: 0.02, unit: "-", source: measured, note: "REPLACE: bulk porosity at the ring shear consolidation (1 - rho_b / rho_p); sd"}
  hamaker_constant_J:                  # A [J], plausible 1e-21 - 1e-18; literature (Israelachvili) or Lifshitz theory
    {value: 8.0e-20, interval: [6.0e-20, 1.0e-19], unit: J, source: assumed, note: "REPLACE: Hamaker constant of your material in air (literature value) and the range the literature gives"}
  separation_distance_m:               # z0 [m], plausible 1e-11 - 1e-8; 4e-10 m is the usual choice (Krupp)
    {value: 4.0e-10, interval: [3.5e-10, 4.5e-10], unit: m, source: assumed, note: "REPLACE if you have better: contact separation distance z0 and its plausible range"}
  curvature_radius_m:                  # r [m], plausible 1e-9 - 1e-2; eq (3): the particle radius, or an asperity radius
    # r is its own entry, NOT computed from d_sv: d_sv's sd does not reach F_vdW,2 (eq 3). When r is
    # d_sv / 2, give it sd = d_sv's sd / 2 here to carry that uncertainty into F_vdW,2.
    {value: 10.0e-6, unit: m, source: derived, note: "REPLACE: mean curvature radius r of eq (3); here d_sv / 2 (update it with d_sv)"}
  # Not used by any formula (documentation only): uncomment to record them.
  # volume_mean_diameter_m: {value: 25.0e-6, unit: m, source: measured}
  # bulk_density_kg_m3:     {value: 1200.0, unit: kg/m3, source: measured}

# --- the simulated particle (both spheres equal) ---------------------------------------------
particle:
  radius_m:                            # R [m], plausible 1e-7 - 1e-2; the DEM particle (often d_sv / 2, or coarse-grained)
    {value: 10.0e-6, unit: m, source: derived, note: "REPLACE: the DEM particle radius; here d_sv / 2"}
  density_kg_m3:                       # rho_p [kg/m3], plausible 100 - 2.5e4; helium pycnometry or literature
    {value: 2700.0, unit: kg/m3, source: measured, note: "REPLACE: particle (solid) density"}
  youngs_modulus_Pa:                   # E [Pa], plausible 1e5 - 1e12; k depends on it (k ~ E*^(2/3)), gamma does not
    {value: 5.0e+7, unit: Pa, source: assumed, note: "REPLACE: the modulus of your DEM model (a softened E is usual; the real one is ~1e10-1e11)"}
  poisson_ratio:                       # nu [-], (-1, 0.5); 0.25 - 0.3 for most minerals
    {value: 0.25, unit: "-", source: assumed, note: "REPLACE: Poisson's ratio"}

# --- the plates (the walls of the pull-off test) ---------------------------------------------
plate:
  youngs_modulus_Pa:                   # [Pa], plausible 1e5 - 1e12; usually the particle's
    {value: 5.0e+7, unit: Pa, source: assumed, note: "the particle's modulus"}
  poisson_ratio:
    {value: 0.25, unit: "-", source: assumed, note: "the particle's"}

# --- your wall, for `export` only (it changes no run, no run id, no results folder) -----------
# Without this section the export's particle-wall values are the test rig's plate (a contact
# plate_strength_factor times as strong as the particle one) and it says so. Uncomment to give
# the wall of YOUR DEM model: its E and nu, and its own particle-wall value(s), or the same pair.
# wall:
#   youngs_modulus_Pa: 2.1e+11         # [Pa] the wall's Young's modulus (steel here)
#   poisson_ratio: 0.3                 # [-], (-1, 0.5)
#   surface_energy_J_m2: 0.01          # [J/m2] particle-wall gamma per surface (jkr, dmt laws)
#   energy_density_J_m3: 3.0e+5        # [J/m3] particle-wall k of eq (9) (linear law)
#   # instead of the two values above: the same material pair, the calibrated particle-particle
#   # gamma / k with the wall's E, nu in E*
#   # same_as_particle: true

# --- starting values of the laws (the calibration finds the ones that reach the targets) ------
jkr:
  surface_energy_J_m2: 8.0e-3            # gamma per surface [J/m2], plausible 1e-6 - 1e3
  plate_surface_energy_J_m2: null      # null: the plate contact plate_strength_factor times stronger
  breakoff: edem                       # edem | force-minimum | turning-point
linear:
  energy_density_J_m3: 4.0e+5          # k of eq (9) [J/m3], plausible 0 - 1e10
  plate_energy_density_J_m3: null
dmt:
  surface_energy_J_m2: 0.05
  plate_surface_energy_J_m2: null

# --- the simulation of one pull-off test -------------------------------------------------------
simulation:
  law: jkr                             # jkr | linear | dmt | hertz
  protocol: pulloff                    # pulloff | seed | kinematic
  dt_fraction: 0.1                     # of the Rayleigh time step, eq (11): the calibration's step
  preload_kind: overlap_ratio          # overlap_ratio | overlap_m | force_N
  preload_value: 3.0                   # a preload limits k's pull-off: see the report's calibration
  gravity: auto                        # auto | on | off

# --- the bulk tensile test: does a packing with these contacts reach your measured strength? -----
# python -m analysis bulk --params DIR/params.yaml --results-dir DIR/results (the study does not
# run it; docs/physics.md#bulk-tensile-test; every other bulk key: python -m analysis schema)
bulk:
  friction_coefficient:                # mu [-]: the sliding friction of your DEM model
    {value: 0.5, unit: "-", source: assumed, note: "REPLACE: the sliding friction you use in your DEM code"}
  consolidation_stress_Pa:             # [Pa], plausible 1e-2 - 1e7; the ring shear test's pre-shear normal stress
    {value: 2000.0, unit: Pa, source: assumed, note: "REPLACE: the pre-shear normal stress of your ring shear test"}
  n_spheres: 500                       # equal spheres of particle.radius_m in the periodic cell

# --- sweeps aimed at the calibration, not at the paper's figures ------------------------------
# The law-parameter grids are relative to the analytic values that reach the two targets (the
# ones `python -m analysis targets` prints), so they follow your values: `{around_targets:
# [low, high, n]}` is n points in geometric progression from low times the smaller to high times
# the larger of the two; [1.0, 1.0, 1] is the smaller one (F_vdW,1's when it is the weaker target).
sweeps:
  jkr_surface_energy:
    description: JKR pull-off force around the targets' analytic surface energies
    figures: [fig2a, fig3]
    set: {simulation.law: jkr, simulation.protocol: pulloff}
    grid:
      jkr.surface_energy_J_m2: {around_targets: [0.5, 2.0, 5]}
      simulation.dt_fraction: [0.05, 0.1]
  jkr_time_step:
    description: time-step check of the JKR pull-off force at the smaller target's analytic surface energy
    figures: [fig2b]
    set: {simulation.law: jkr, simulation.protocol: pulloff}
    grid:
      jkr.surface_energy_J_m2: {around_targets: [1.0, 1.0, 1]}
      simulation.dt_fraction: [0.025, 0.05, 0.1, 0.2]
  linear_energy_density:
    description: linear-cohesion pull-off force around the targets' analytic energy densities
    figures: [fig4]
    set: {simulation.law: linear, simulation.protocol: pulloff}
    grid:
      linear.energy_density_J_m3: {around_targets: [0.5, 2.0, 5]}
      simulation.dt_fraction: [0.05, 0.1]
  linear_time_step:
    description: time-step check of the linear-cohesion pull-off force at the smaller target's analytic energy density
    set: {simulation.law: linear, simulation.protocol: pulloff}
    grid:
      linear.energy_density_J_m3: {around_targets: [1.0, 1.0, 1]}
      simulation.dt_fraction: [0.025, 0.05, 0.1, 0.2]
  # bulk tensile tests (python -m analysis bulk): three seeds, free and locked rolling; the first
  # configuration (rolling none) is the bulk-corrected calibration's
  bulk_uniaxial:
    description: uniaxial tensile strength of a packing whose contacts pull off at F_vdW,1
    set: {bulk.test: uniaxial}
    grid:
      bulk.seed: [1, 2, 3]
      bulk.rolling_resistance: [none, locked]
