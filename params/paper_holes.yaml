# The paper's set-up, whole (issue 16): the configuration closest to the paper's text, measured
# over dense grids, and its sensitivity to the values the paper does not give.
#
#   "one particle on a plane and the other one on another plane. Both the planes have a central
#   hole to block the particle in a defined position": two flat plates, each with a circular hole
#   (simulation.socket_shape: hole, docs/physics.md#hole-plates), the spheres resting on the rims,
#   every sphere in contact with both plates (docs/physics.md#other-plate-contacts).  The holes
#   only hold their particles: no particle-plate surface energy (simulation.socket_adhesion: off;
#   the plate contacts are Hertz with the same normal damping).  Otherwise EDEM's set-up as in
#   params/paper.yaml: V1 JKR, Hertz-Mindlin damping from e, the plane at a constant speed, data
#   saved at an output interval, both particles free, gravity on; the read-out is the force of
#   the last saved sample of the final hold, checked for rest (docs/physics.md#settle-check).
#
# Assumed values (the paper's Figure 1 and Table 2 are not in the text), each swept below:
#   hole radius a = 0.5 R, plate thickness t = 0.05 R (clearance between the lower sphere and the
#   upper plate at touching 0.194 R, close to the pyramid socket's 0.189 R), plane speed 0.05 m/s,
#   travel one radius, save interval 1e-5 s, e = 0.5, E = 250 MPa, final hold 2e-3 s.
#
#   python3 -m analysis study --profile paper_holes --results-dir results/paper_holes
# 857 runs, about 50 minutes on 2 cores (41.7 + 9.4 min measured, the cores partly shared); not part of CI.
extends: default.yaml
profile: paper_holes

simulation:
  plate_speed_m_s: 0.05         # [m/s] assumed: the paper gives no plane speed
  plate_travel_m: 5.0e-5        # [m] assumed: one particle radius (beyond V1's cut-off gap, 18 um at 500 J/m2)
  final_hold_s: 2.0e-3          # [s] long enough for a hanging or jammed pair to come to rest at
                                # 150-300 J/m2 (a probe: 5e-5 s leaves every read-out unsettled)
  hole_radius_m: 2.5e-5         # [m] assumed: a = 0.5 R
  plate_thickness_m: 2.5e-6     # [m] assumed: t = 0.05 R

sweeps:
  jkr_surface_energy: null
  jkr_time_step: null
  jkr_breakoff: null
  linear_energy_density: null
  linear_time_step: null
  seed_lift: null
  dmt_baseline: null
  hertz_baseline: null

  # ---- the paper's grids in the non-adhesive-hole configuration (Figs 2a, 2b, 3, 4)
  holes_jkr_surface_energy:
    description: "non-adhesive holes, JKR read-out against surface energy (Figs 2a, 3): 1-500 J/m2, every 10 J/m2 at 100-300"
    set: &holes
      simulation.law: jkr
      jkr.variant: edem-v1
      simulation.restitution: 0.5          # [-] assumed: the paper gives none
      simulation.speed_schedule: constant
      simulation.output_interval_s: 1.0e-5 # [s] assumed: EDEM's data save interval
      simulation.protocol: seed
      simulation.socket_adhesion: "off"
      simulation.socket_shape: hole
    grid:
      jkr.surface_energy_J_m2: [1, 25, 50, 75, 100, 110, 120, 130, 140, 150, 160, 170, 180, 190, 200, 210, 220,
                                230, 240, 250, 260, 270, 280, 290, 300, 350, 400, 450, 500]
      simulation.dt_fraction: &paper_dts [0.01, 0.015, 0.02, 0.05, 0.1, 0.2, 0.4]
  holes_hertz_zero_energy:
    description: "non-adhesive holes, gamma = 0: the Hertz law (JKR refuses gamma = 0)"
    set: {<<: *holes, simulation.law: hertz}
    grid:
      simulation.dt_fraction: *paper_dts
  holes_jkr_time_step:
    description: "non-adhesive holes, JKR read-out against time step at 170 J/m2 (Fig 2b)"
    set: {<<: *holes, jkr.surface_energy_J_m2: 170}
    grid:
      simulation.dt_fraction: [0.01, 0.015, 0.02, 0.025, 0.03, 0.05, 0.1, 0.2, 0.4]
  holes_long_hold:
    description: "non-adhesive holes, a 2e-2 s hold: where the pairs unsettled at 2e-3 s come to rest"
    set: {<<: *holes, simulation.final_hold_s: 2.0e-2}
    grid:
      jkr.surface_energy_J_m2: [1, 25, 50, 75, 100, 125, 150, 160, 170, 180, 190, 200, 250, 300, 400, 500]
      simulation.dt_fraction: [0.1, 0.2, 0.4]
  holes_long_hold_fig3:
    description: "non-adhesive holes, a 2e-2 s hold at the paper's 2 % where the 2e-3 s hold leaves the pair rattling (Fig 3)"
    set: {<<: *holes, simulation.final_hold_s: 2.0e-2}
    grid:
      jkr.surface_energy_J_m2: [100, 110, 120, 130, 140, 150, 160, 170]
      simulation.dt_fraction: [0.02]
  holes_long_hold_fig2b:
    description: "non-adhesive holes, a 2e-2 s hold at 170 J/m2 at every time step of Fig 2b"
    set: {<<: *holes, simulation.final_hold_s: 2.0e-2, jkr.surface_energy_J_m2: 170}
    grid:
      simulation.dt_fraction: [0.01, 0.015, 0.02, 0.025, 0.03, 0.05, 0.1, 0.2, 0.4]
  holes_linear_energy_density:
    description: "non-adhesive holes, linear-cohesion read-out against energy density (Fig 4)"
    set: &holes_linear {<<: *holes, simulation.law: linear}
    grid:
      linear.energy_density_J_m3: &k_grid {logspace: [1.0e+5, 3.0e+6, 8]}
      simulation.dt_fraction: *paper_dts

  # ---- sensitivity to the unknowns, one at a time around the assumed values (JKR)
  holes_sens_travel:
    description: "sensitivity: the final height (plate travel), inside and beyond the V1 range"
    set: *holes
    grid:
      simulation.plate_travel_m: [2.0e-6, 8.0e-6, 2.0e-5, 1.0e-4]
      jkr.surface_energy_J_m2: &sens_gammas [100, 125, 150, 160, 170, 180, 190, 200, 225, 250, 300, 500]
      simulation.dt_fraction: &sens_dts [0.05, 0.2]   # the settled states do not depend on dt (probe); 2 % costs 2.5x
  holes_sens_speed:
    description: "sensitivity: the plane speed"
    set: *holes
    grid:
      simulation.plate_speed_m_s: [0.02, 0.2]
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts
  holes_sens_output_interval:
    description: "sensitivity: EDEM's data save interval"
    set: *holes
    grid:
      simulation.output_interval_s: [1.0e-6, 1.0e-4]
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts
  holes_sens_restitution:
    description: "sensitivity: the coefficient of restitution"
    set: *holes
    grid:
      simulation.restitution: [0.2, 0.9]
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts
  holes_sens_modulus_100MPa:
    description: "sensitivity: Young's modulus 100 MPa, particle and plate (Table 2 is missing)"
    set: {<<: *holes, particle.youngs_modulus_Pa: 1.0e+8, plate.youngs_modulus_Pa: 1.0e+8}
    grid:
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts
  holes_sens_modulus_1GPa:
    description: "sensitivity: Young's modulus 1 GPa, particle and plate (Table 2 is missing)"
    set: {<<: *holes, particle.youngs_modulus_Pa: 1.0e+9, plate.youngs_modulus_Pa: 1.0e+9}
    grid:
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts
  holes_sens_hold:
    description: "sensitivity: the length of the final hold"
    set: *holes
    grid:
      simulation.final_hold_s: [5.0e-5, 5.0e-4]
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts
  holes_sens_hole_radius:
    description: "sensitivity: the hole radius (the clearance between the lower sphere and the upper plate)"
    set: *holes
    grid:
      simulation.hole_radius_m: [2.0e-5, 3.0e-5, 3.5e-5]
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts
  holes_sens_pyramid:
    description: "sensitivity: the pyramid socket of params/paper.yaml instead of the hole (clearance 0.189 R)"
    set: {<<: *holes, simulation.socket_shape: pyramid}
    grid:
      jkr.surface_energy_J_m2: *sens_gammas
      simulation.dt_fraction: *sens_dts

  # ---- sensitivity, linear cohesion (Fig 4)
  holes_linear_sens_travel:
    description: "sensitivity, linear cohesion: the final height (plate travel)"
    set: *holes_linear
    grid:
      simulation.plate_travel_m: [2.0e-6, 2.0e-5]
      linear.energy_density_J_m3: *k_grid
      simulation.dt_fraction: *sens_dts
  holes_linear_sens_output_interval:
    description: "sensitivity, linear cohesion: EDEM's data save interval"
    set: *holes_linear
    grid:
      simulation.output_interval_s: [1.0e-6, 1.0e-4]
      linear.energy_density_J_m3: *k_grid
      simulation.dt_fraction: *sens_dts
  holes_linear_sens_hole_radius:
    description: "sensitivity, linear cohesion: the hole radius"
    set: *holes_linear
    grid:
      simulation.hole_radius_m: [2.0e-5, 3.5e-5]
      linear.energy_density_J_m3: *k_grid
      simulation.dt_fraction: *sens_dts
