"""The ``bulk.*`` keys: the bulk tensile test of a periodic packing (docs/physics.md#bulk-tensile-test).

A run is a bulk test when ``bulk.test`` is not ``off``; a pull-off run ignores every ``bulk.*``
key, and they are left out of its hash and of a results folder's identity
(analysis.simulation.runid.is_neutral), so the runs of earlier studies keep their ids.
Merged into analysis.config.schema.SCHEMA.
"""
from analysis.config.spec import Spec, _at_least_one, _choice, _non_negative, _open_unit, _positive

#: The bulk tests: off (a pull-off run), uniaxial (tension along z at zero lateral stress),
#: isotropic (equal tension on the three axes), shear (one yield point of a periodic simple-shear
#: test after a pre-shear: analysis/simulation/shear.py).
BULK_TESTS = ("off", "uniaxial", "isotropic", "shear")
#: Rolling resistance at the contacts: none (free rolling), moment (YADE's Mindlin moment law: a
#: rolling stiffness and a plastic limit eta R |F_n|), locked (no particle rotates: the upper bound).
ROLLING_RESISTANCES = ("none", "moment", "locked")


def _at_least_ten(v):
    return None if v >= 10 else "must be >= 10 (a packing, not a cluster)"


BULK_SCHEMA = {
    "bulk.test": Spec(str, "-", _choice(BULK_TESTS), "off",
                      "bulk tensile test of a periodic packing: off (the run is a pull-off), uniaxial (strain "
                      "rate along z, zero lateral stress), isotropic (the same strain rate on x, y, z) or shear (one "
                      "yield point of a simple-shear test after a pre-shear, docs/physics.md#shear-test)"),
    "bulk.n_spheres": Spec(int, "-", _at_least_ten, 500, "number of equal spheres (radius particle.radius_m)"),
    "bulk.seed": Spec(int, "-", _non_negative, 1, "random seed of the initial cloud (a fixed seed repeats the run)"),
    "bulk.pair_force_N": Spec(float, "N", _positive, None,
                              "pull-off force of every contact (DMT through Mindlin's adhesion: 4 pi gamma R*, "
                              "R* = R/2); null: the target F_vdW,1 of eq (2)", True, plausible=(1e-12, 1.0)),
    "bulk.friction_coefficient": Spec(float, "-", _non_negative, 0.5,
                                      "sliding friction coefficient of the test (tan of YADE's frictionAngle)"),
    "bulk.compaction_friction": Spec(float, "-", _non_negative, None,
                                     "friction during the compaction, the porosity's knob (0 gives the densest "
                                     "random packing, about 0.36; null: bulk.friction_coefficient)", True),
    "bulk.consolidation_stress_Pa": Spec(float, "Pa", _positive, 1000.0,
                                         "isotropic stress of the compaction, without adhesion (the ring shear "
                                         "test's pre-shear stress where known)", plausible=(1e-2, 1e7)),
    "bulk.compaction_strain_rate_1_s": Spec(float, "1/s", _positive, 10.0,
                                            "largest strain rate of the cell during the compaction (YADE's "
                                            "PeriTriaxController.maxStrainRate): the preparation's speed"),
    "bulk.unloading_strain_rate_1_s": Spec(float, "1/s", _positive, 0.2,
                                           "largest strain rate of the cell during the unloading to zero stress "
                                           "(slow: a fast unloading throws contacts open before the adhesion can "
                                           "hold them)"),
    "bulk.initial_porosity": Spec(float, "-", _open_unit, 0.75,
                                  "porosity of the random cloud the compaction starts from (a random cloud of equal spheres cannot be much denser: 0.7 fails to place 500)"),
    "bulk.rolling_resistance": Spec(str, "-", _choice(ROLLING_RESISTANCES), "none",
                                    "rolling resistance: none, moment (bulk.rolling_friction_coefficient, "
                                    "bulk.rolling_stiffness_ratio) or locked (rotations blocked)"),
    "bulk.rolling_in_preparation": Spec(bool, "-", lambda v: None, True,
                                        "true: the rolling resistance acts from the cloud on, as in a DEM simulation "
                                        "of the powder (the packing itself changes); false: only in the tension, on "
                                        "the packing prepared with free rolling (the same packing for every rolling "
                                        "resistance)"),
    "bulk.rolling_friction_coefficient": Spec(float, "-", _non_negative, 0.1,
                                              "moment only: plastic limit of the rolling moment eta R |F_n| "
                                              "(YADE's Ip2_FrictMat_FrictMat_MindlinPhys.eta; EDEM's rolling "
                                              "friction is the same kind of limit)"),
    "bulk.rolling_stiffness_ratio": Spec(float, "-", _positive, 0.25,
                                         "moment only: rolling stiffness k_r = ratio x k_n R^2, k_n the Hertz "
                                         "stiffness at the overlap where Hertz equals the pair force"),
    "bulk.dt_fraction": Spec(float, "-", _positive, 0.3, "time step as a fraction of the Rayleigh step (eq 11)"),
    "bulk.inertial_number": Spec(float, "-", _positive, 1e-3,
                                 "sets the strain rate: I = rate d sqrt(rho / sigma_ref), sigma_ref = "
                                 "bulk.reference_strength_ratio x eq (2)'s strength"),
    "bulk.reference_strength_ratio": Spec(float, "-", _positive, 0.1,
                                          "the stress scale of the strain rate, as a fraction of eq (2)'s strength "
                                          "(the probes measured about a tenth)"),
    "bulk.strain_rate_factor": Spec(float, "-", _positive, 1.0,
                                    "multiplies the strain rate (0.5: the rate halving of the quasi-static check)"),
    "bulk.max_inertial_number": Spec(float, "-", _positive, 1e-2,
                                     "quasi-static check: the run is flagged when the inertial number at its "
                                     "measured peak stress exceeds this"),
    "bulk.local_damping": Spec(float, "-", lambda v: None if 0.0 <= v < 1.0 else "must lie in [0, 1)", 0.2,
                               "YADE's NewtonIntegrator (Cundall) damping: removes the kinetic energy a "
                               "quasi-static test does not need"),
    "bulk.sample_steps": Spec(int, "-", _at_least_one, 20, "steps between two stress samples"),
    "bulk.smoothing_samples": Spec(int, "-", _at_least_one, 10,
                                   "samples averaged into one logged row (the peak is taken on these rows: the "
                                   "instantaneous stress of a few hundred spheres fluctuates)"),
    "bulk.max_strain": Spec(float, "-", _positive, 0.02, "end of the test: this strain along the loading axis"),
    "bulk.drop_ratio": Spec(float, "-", _open_unit, 0.5,
                            "end of the test: the stress fell below this x its peak after the peak"),
    "bulk.lateral_gain": Spec(float, "-", _positive, 0.5,
                              "uniaxial only: lateral strain-rate change per row, in axial rates per unit "
                              "lateral stress / reference stress (the zero-lateral-stress control)"),
    # --- the shear test (bulk.test: shear; docs/physics.md#shear-test); neutral for the other tests
    "bulk.preshear_stress_Pa": Spec(float, "Pa", _positive, None,
                                    "shear only: normal stress (compression) of the consolidation and the pre-shear; "
                                    "null: bulk.consolidation_stress_Pa (the paper gives no pre-shear stress)", True,
                                    plausible=(1e-2, 1e7)),
    "bulk.normal_stress_ratio": Spec(float, "-", _open_unit, 0.5,
                                     "shear only: the yield point's normal stress / the pre-shear stress (a yield "
                                     "locus takes 3-4 of them, e.g. 0.2-0.8)"),
    "bulk.preshear_strain": Spec(float, "-", _positive, 0.3,
                                 "shear only: shear strain of the pre-shear (to the steady state; the summary's "
                                 "preshear_relative_change checks it)"),
    "bulk.max_shear_strain": Spec(float, "-", _positive, 0.3,
                                  "shear only: end of the shear to failure (outcome max-strain: the largest shear "
                                  "stress is taken) and the cap of the shear relief"),
    "bulk.peak_confirm_strain": Spec(float, "-", _positive, 0.04,
                                     "shear only: the shear stress peaked once its largest (window-averaged) value "
                                     "held over this much further shear strain"),
    "bulk.peak_window_strain": Spec(float, "-", _non_negative, 0.01,
                                    "shear only: shear strain over which the logged rows are averaged for the peak "
                                    "(the shear stress of a few hundred spheres fluctuates; 0: one row)"),
    "bulk.normal_stress_gain": Spec(float, "-", _non_negative, 2.0,
                                    "shear only: proportional gain of the normal-stress control, updated every stress "
                                    "sample: velGrad_zz in shear rates per unit (normal stress error / pre-shear stress)"),
    "bulk.normal_stress_integral_gain": Spec(float, "-", _non_negative, 0.2,
                                             "shear only: integral gain of the normal-stress control, per stress sample "
                                             "(removes the offset a pure proportional control leaves under dilatancy)"),
    "bulk.normal_stress_tolerance": Spec(float, "-", _open_unit, 0.05,
                                         "shear only: the normal-stress reduction ends when the normal stress is "
                                         "within this x its target on three rows in a row"),
    "bulk.steady_tolerance": Spec(float, "-", _open_unit, 0.1,
                                  "shear only: the pre-shear is steady when tau / sigma of its last quarter differs "
                                  "from the quarter before by less than this (relative)"),
    "bulk.max_steps": Spec(int, "-", _at_least_one, 3_000_000, "hard cap on the time steps of all stages"),
}
