# The CI-sized profile: the default parameters with small sweeps (see default.yaml for the
# physical values and their sources).  python -m analysis validate params/quick.yaml
extends: default.yaml
profile: quick

# Small sweeps: one of each kind, sized for CI.
sweeps:
  jkr_surface_energy:
    description: JKR pull-off force against surface energy (quick)
    figures: [fig2a, fig3]
    set: {simulation.law: jkr}
    grid:
      simulation.protocol: [pulloff, seed]
      jkr.surface_energy_J_m2: {logspace: [1.0e-3, 1.0, 4], values: [170]}
      simulation.dt_fraction: [0.02, 0.2]
  jkr_time_step:
    description: JKR pull-off force against time-step fraction (quick)
    figures: [fig2b]
    set: {simulation.law: jkr, jkr.surface_energy_J_m2: 170, simulation.protocol: pulloff}
    grid:
      simulation.dt_fraction: [0.02, 0.2, 1.0]
  jkr_breakoff: null      # disabled in the quick profile
  linear_energy_density:
    description: linear-cohesion pull-off force against energy density (quick)
    figures: [fig4]
    set: {simulation.law: linear}
    grid:
      simulation.protocol: [pulloff, seed]
      linear.energy_density_J_m3: {logspace: [2.0e+5, 2.0e+6, 3]}
      simulation.dt_fraction: [0.025, 0.2]
  linear_time_step: null
  seed_lift:
    description: non-adhesive sockets (quick)
    set: {simulation.law: jkr, simulation.protocol: seed, simulation.socket_adhesion: "off"}
    grid:
      jkr.surface_energy_J_m2: [0.05]
      simulation.dt_fraction: [0.2]
  dmt_baseline:
    description: YADE's built-in DMT (quick)
    set: {simulation.law: dmt, simulation.protocol: pulloff}
    grid:
      simulation.dt_fraction: [0.2]
  hertz_baseline:
    description: plain Hertz (quick)
    set: {simulation.law: hertz, simulation.protocol: kinematic}
    grid:
      simulation.dt_fraction: [0.2]
  paper_conditions:
    description: "the EDEM-faithful set-up of params/paper.yaml (quick): V1 JKR, damping, constant plate speed, EDEM-like output, both spheres free"
    figures: [fig2a]
    set:
      simulation.law: jkr
      jkr.variant: edem-v1
      simulation.restitution: 0.5
      simulation.speed_schedule: constant
      simulation.output_interval_s: 1.0e-5
      simulation.protocol: seed
      simulation.socket_adhesion: "on"
    grid:
      jkr.surface_energy_J_m2: [100, 170]
      simulation.dt_fraction: [0.02, 0.2]
  # bulk tensile tests, CI-sized: 150 spheres, two seeds (python -m analysis bulk --profile quick)
  bulk_uniaxial:
    description: uniaxial tension of 150 spheres (quick)
    set: {bulk.test: uniaxial, bulk.n_spheres: 150}
    grid:
      bulk.seed: [1, 2]
  bulk_rolling_test_only: null
  bulk_porosity: null
  bulk_isotropic: null
  bulk_size: null
  bulk_rate: null
  bulk_preparation: null
  # shear tests, CI-sized (docs/physics.md#shear-test): 150 spheres, three normal stresses, two
  # seeds, at the pair calibration's F_vdW,1 and at the bulk-corrected force the quick bulk
  # calibration gives for 150 spheres (9.62e-6 N, bulk_calibration.json of `python -m analysis
  # bulk --profile quick`).  The shear's rate: I = 2.5e-3 at the pre-shear stress; the compaction
  # at 40 /s (the pre-shear sets the packing's state; both documented in docs/physics.md#shear-test).
  bulk_shear:
    description: yield points of the simple-shear test, contacts pulling off at F_vdW,1 (quick)
    set: {bulk.test: shear, bulk.n_spheres: 150, bulk.inertial_number: 2.5e-3, bulk.compaction_strain_rate_1_s: 40.0}
    grid:
      bulk.normal_stress_ratio: [0.25, 0.5, 0.75]
      bulk.seed: [1, 2]
  bulk_shear_corrected:
    description: yield points of the simple-shear test at the bulk-corrected pair force (quick)
    set: {bulk.test: shear, bulk.n_spheres: 150, bulk.inertial_number: 2.5e-3, bulk.compaction_strain_rate_1_s: 40.0,
          bulk.pair_force_N: 9.62e-6}
    grid:
      bulk.normal_stress_ratio: [0.25, 0.5, 0.75]
      bulk.seed: [1, 2]
  bulk_shear_frictional:
    description: "the reference without adhesion (a pair force of 1e-10 N, 1e-4 of F_vdW,1): the locus that friction and dilatancy alone give (quick)"
    set: {bulk.test: shear, bulk.n_spheres: 150, bulk.inertial_number: 2.5e-3, bulk.compaction_strain_rate_1_s: 40.0,
          bulk.pair_force_N: 1.0e-10}
    grid:
      bulk.normal_stress_ratio: [0.25, 0.5, 0.75]
      bulk.seed: [1, 2]
