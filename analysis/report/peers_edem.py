"""The EDEM block of the export (``export --code edem``): the fields of EDEM's GUI, by name, with
value, unit and the target each reaches.  EDEM is commercial and not installed here: the block is
not run (the conversions behind it are tested by hand values, tests/test_export.py).

EDEM asks for the shear modulus, not Young's (G = E / (2 (1 + nu)), analysis.physics.contact), and
sets the time step as a percentage of its Rayleigh time step, eq (11) of the paper
(analysis.physics.contact.rayleigh_time_step) over the smallest particle.
"""
from analysis.physics import contact
from analysis.report.export import wall_text
from analysis.report.peers import TARGET_RULE

#: EDEM's name of each law's cohesion model, beside the base model Hertz-Mindlin (no slip).
MODEL = {"jkr": "JKR Cohesion", "linear": "Linear Cohesion"}


def time_step(row, p):
    """(percentage of EDEM's Rayleigh step, the step in s, the Rayleigh step in s): the calibration's
    constant-speed fraction, else the parameter file's simulation.dt_fraction."""
    R, rho, nu = p["particle.radius_m"], p["particle.density_kg_m3"], p["particle.poisson_ratio"]
    t_R = contact.rayleigh_time_step(R, rho, contact.shear_modulus(p["particle.youngs_modulus_Pa"], nu), nu)
    fraction = row.get("constant_speed_dt_fraction") or p["simulation.dt_fraction"]
    return 100.0 * fraction, fraction * t_R, t_R


def block(row, p):
    """The lines of the EDEM block for one export row (laws jkr and linear)."""
    E, nu, rho = p["particle.youngs_modulus_Pa"], p["particle.poisson_ratio"], p["particle.density_kg_m3"]
    Ew, nuw = row["wall_youngs_modulus_Pa"], row["wall_poisson_ratio"]
    percent, dt, t_R = time_step(row, p)
    e = p.get("simulation.restitution")
    cohesion, field = MODEL[row["law"]], row["parameter"]
    lines = ["EDEM is not available here: this block is not run; type the fields into EDEM Creator by hand.",
             "Target: %s = %.6g N, the most tensile force of two equal spheres of R = %g m (%s)" % (
                 row["target"], row["target_force_N"], p["particle.radius_m"], row["convention"]),
             "Bulk Material (the particle): Poisson's Ratio = %g; Solids Density = %g kg/m3; Shear Modulus = %.6g Pa "
             "(EDEM takes G = E / (2 (1 + nu)), E = %g Pa)" % (nu, rho, contact.shear_modulus(E, nu), E),
             "Equipment Material (the wall): Poisson's Ratio = %g; Shear Modulus = %.6g Pa (E = %g Pa)" % (
                 nuw, contact.shear_modulus(Ew, nuw), Ew),
             "Interactions, particle-particle and particle-geometry: Coefficient of Restitution = %s; Coefficient "
             "of Static Friction = 0; Coefficient of Rolling Friction = 0 (friction is not part of this "
             "calibration: set your own)" % ("%g" % e if e else "1 (the calibration is undamped)"),
             "Physics, Interaction Particle to Particle: base model Hertz-Mindlin (no slip), add %s: %s = %.6g %s "
             "(reaches %.6g N)" % (cohesion, field, row["value"], row["unit"], row["target_force_N"])]
    if row.get("wall_value") is not None:
        lines.append("Physics, Interaction Particle to Geometry: Hertz-Mindlin (no slip), add %s: %s = %.6g %s "
                     "(reaches %.6g N on a flat wall: %s)" % (cohesion, field, row["wall_value"], row["unit"],
                                                             row["wall_target_force_N"], row["wall_note"]))
    else:
        lines.append("Physics, Interaction Particle to Geometry: %s" % wall_text(row))
    lines += ["Simulator, Time Step: Rayleigh Time Step %.4g s (eq 11, R = %g m); Fixed Time Step = %.4g %% of it "
              "(%.4g s)%s" % (t_R, p["particle.radius_m"], percent, dt,
                              ", the calibration's step at the plane speed %g m/s" % row["constant_speed_plate_speed_m_s"]
                              if row.get("constant_speed_dt_fraction") else ", the calibration's simulation."
                              "dt_fraction (re-run calibrate for the constant-speed step)"),
              TARGET_RULE]
    return lines
