"""One bulk tensile test of a periodic packing in YADE: ``run(p, out_dir, run_id) -> summary``.

Purpose: is a packing of spheres whose contacts pull off at exactly the calibrated force F as
strong as eq (2) says the powder is?  (docs/physics.md#bulk-tensile-test; the decisions, the
plan, the peak and the summary are plain Python in analysis/simulation/bulk.py.)  SI units;
stresses positive in tension, as YADE's ``utils.getStress`` gives them.  Called by driver.run
when ``bulk.test`` is not off, in a batch (yade_scripts/run_batch.py) like every run.

MATERIAL   FrictMat (particle E, nu, rho; friction bulk.compaction_friction, then
           bulk.friction_coefficient); Hertz-Mindlin with DMT adhesion through YADE's own C++
           law (Ip2_FrictMat_FrictMat_MindlinPhys gamma, Law2_ScGeom_MindlinPhys_Mindlin
           includeAdhesion): every contact pulls off at 4 pi gamma R* = F (R* = R/2), checked on
           every contact after the unloading.  Rolling: none, YADE's moment law (krot, eta), or
           rotations blocked.
GEOMETRY   bulk.n_spheres equal spheres (particle.radius_m) in a cubic periodic cell, a random
           cloud (seed bulk.seed) at bulk.initial_porosity.
ENGINES    ForceResetter, InsertionSortCollider, InteractionLoop (ScGeom6D, MindlinPhys,
           Mindlin), PeriTriaxController (preparation only), NewtonIntegrator (Cundall damping
           bulk.local_damping).
RUN        1 compaction to bulk.consolidation_stress_Pa without adhesion; 2 adhesion on, test
           friction, unloading to zero stress (porosity and coordination measured); 3 tension:
           the cell's velocity gradient, uniaxial (z at the strain rate, x and y controlled to
           zero stress) or isotropic; the stress sampled every bulk.sample_steps steps, a row the
           mean of bulk.smoothing_samples samples, until the stress fell below bulk.drop_ratio x
           its peak or the strain reached bulk.max_strain.
OUTPUT     <out>/<run_id>.csv (the tension stage's rows) and <run_id>.json (the summary).
"""
import math
import time

from analysis.physics import bulk as bulk_physics
from analysis.physics import dmt
from analysis.records import bulk_record
from analysis.simulation import bulk as bulk_sim


class _Stage:
    """Runs YADE until ``done()`` or a step cap, in chunks; counts steps."""

    def __init__(self, O, max_steps):
        self.O, self.max_steps = O, max_steps

    def until(self, done, chunk=500):
        start = self.O.iter
        while not done():
            if self.O.iter - start >= self.max_steps:
                return self.O.iter - start, False
            for _ in range(chunk):   # O.step, not O.run(n, True), whose wait costs tens of ms a call
                self.O.step()
        return self.O.iter - start, True


def _packing_state(O, utils, bp):
    """Porosity, coordination (with and without rattlers) and stress of the packing now."""
    solid = sum(bulk_physics.sphere_volume(b.shape.radius) for b in O.bodies)
    pairs = [(i.id1, i.id2) for i in O.interactions if i.isReal]
    z_mech, rattlers = bulk_physics.mechanical_coordination(pairs, len(O.bodies))
    s = utils.getStress()
    return {"porosity": bulk_physics.porosity(solid, O.cell.volume), "contacts": len(pairs),
            "coordination": bulk_physics.coordination(len(pairs), len(O.bodies)),
            "mechanical_coordination": z_mech, "rattlers": rattlers,
            "stress_Pa": [float(s[0, 0]), float(s[1, 1]), float(s[2, 2])],
            "cell_size_m": [float(O.cell.hSize[k, k]) for k in range(3)], "cell_volume_m3": float(O.cell.volume)}


def _build(bp):
    import yade
    from yade import pack
    O = yade.O
    O.reset()
    O.periodic = True
    size = bp.cell_size_m()
    O.cell.hSize = yade.Matrix3(size, 0, 0, 0, size, 0, 0, 0, size)
    mat = O.materials.append(yade.FrictMat(young=bp.youngs_modulus_Pa, poisson=bp.poisson_ratio,
                                           density=bp.density_kg_m3, frictionAngle=math.atan(bp.compaction_friction)))
    cloud = pack.SpherePack()
    made = cloud.makeCloud((0, 0, 0), (size, size, size), rMean=bp.radius_m, rRelFuzz=0.0, num=bp.n_spheres,
                           periodic=True, seed=bp.seed)
    if made != bp.n_spheres:
        raise RuntimeError("the random cloud holds %d spheres, not bulk.n_spheres = %d (raise bulk.initial_porosity)"
                           % (made, bp.n_spheres))
    cloud.toSimulation(material=mat)
    if bp.rolling == "locked" and bp.rolling_in_preparation:
        _lock_rotations(O)
    moment = bp.rolling == "moment"
    ip2 = yade.Ip2_FrictMat_FrictMat_MindlinPhys(gamma=0.0, krot=bp.rolling_stiffness_N_m if moment else 0.0,
                                                 eta=bp.rolling_friction if moment else 0.0)
    # every contact gets its rolling stiffness and limit at creation (Ip2); the law computes the
    # moment from the stage bulk.rolling_in_preparation says (_rolling_on)
    law = yade.Law2_ScGeom_MindlinPhys_Mindlin(includeAdhesion=True, includeMoment=moment and bp.rolling_in_preparation)
    tri = yade.PeriTriaxController(dynCell=True, stressMask=7, goal=(-bp.consolidation_stress_Pa,) * 3,
                                   maxStrainRate=(bp.compaction_strain_rate_1_s,) * 3, maxUnbalanced=1e-3, relStressTol=1e-2,
                                   absStressTol=1e-2 * bp.consolidation_stress_Pa, globUpdate=5,
                                   doneHook="import yade_scripts.bulk_scene as _b; _b.DONE[0] = True")
    newton = yade.NewtonIntegrator(damping=bp.local_damping)
    O.engines = [yade.ForceResetter(), yade.InsertionSortCollider([yade.Bo1_Sphere_Aabb()]),
                 yade.InteractionLoop([yade.Ig2_Sphere_Sphere_ScGeom6D()], [ip2], [law]), tri, newton]
    O.dt = bp.dt_s
    return O, ip2, tri


def _lock_rotations(O):
    for b in O.bodies:
        b.state.blockedDOFs = "XYZ"
        b.state.angVel = (0.0, 0.0, 0.0)


def _rolling_on(O, bp):
    """Rolling resistance for the tension when the preparation had none (bulk.rolling_in_preparation false)."""
    import yade
    if bp.rolling_in_preparation or bp.rolling == "none":
        return
    if bp.rolling == "locked":
        _lock_rotations(O)
    else:
        for e in O.engines:
            if isinstance(e, yade.InteractionLoop):
                e.lawDispatcher.functors[0].includeMoment = True


#: Set by PeriTriaxController's doneHook (a string of Python run in YADE's namespace).
DONE = [False]


def _adhesion_on(O, ip2, bp):
    """Test friction and the adhesion on every contact and for every contact to come; returns
    the contact adhesion force YADE will use [N]."""
    force = dmt.dmt_pulloff_force(bp.dmt_surface_energy_J_m2, bp.pair_R_eff_m)
    O.materials[0].frictionAngle = math.atan(bp.friction)
    ip2.gamma = bp.dmt_surface_energy_J_m2
    for i in O.interactions:
        if i.isReal:
            i.phys.tangensOfFrictionAngle = bp.friction
            i.phys.adhesionForce = force
            i.phys.isAdhesive = True
    return force


def _adhesion_check(O, bp):
    """Largest relative difference between a contact's adhesion force and the pair force."""
    worst = 0.0
    for i in O.interactions:
        if i.isReal:
            worst = max(worst, abs(i.phys.adhesionForce - bp.pair_force_N) / bp.pair_force_N)
    return worst


def _tension(O, utils, bp, Matrix3):
    """The tension stage: returns (Curve, rows, steps)."""
    curve = bulk_sim.Curve(bp.drop_ratio, bp.max_strain)
    rows, lateral = [], [0.0, 0.0]
    size0 = [float(O.cell.hSize[k, k]) for k in range(3)]
    rate = bp.strain_rate_1_s
    start = O.iter
    while curve.done is None and O.iter - start < bp.max_steps:
        if bp.test == "uniaxial":
            O.cell.velGrad = Matrix3(lateral[0], 0, 0, 0, lateral[1], 0, 0, 0, rate)
        else:
            O.cell.velGrad = Matrix3(rate, 0, 0, 0, rate, 0, 0, 0, rate)
        acc = [0.0, 0.0, 0.0]
        for _ in range(bp.smoothing_samples):
            for _ in range(bp.sample_steps):
                O.step()
            s = utils.getStress()
            for k in range(3):
                acc[k] += float(s[k, k]) / bp.smoothing_samples
        strain = float(O.cell.hSize[2, 2]) / size0[2] - 1.0
        loading = acc[2] if bp.test == "uniaxial" else sum(acc) / 3.0
        contacts = sum(1 for i in O.interactions if i.isReal)
        rows.append([O.time, O.iter, strain, loading, acc[0], acc[1], acc[2], contacts, float(utils.unbalancedForce())])
        curve.add(strain, loading)
        if bp.test == "uniaxial":
            lateral = bulk_sim.lateral_rates(lateral, acc[:2], rate, bp.reference_stress_Pa, bp.lateral_gain)
    return curve, rows, O.iter - start


def run(p, out_dir, run_id, write=True):
    """The bulk test of resolved params ``p``; writes its record under ``out_dir``; returns the summary."""
    import yade
    import yade.config
    from yade import utils
    wall0 = time.monotonic()
    bp = bulk_sim.plan(p)
    O, ip2, tri = _build(bp)
    stage = _Stage(O, bp.max_steps)
    stages = {}
    DONE[0] = False
    steps, ok = stage.until(lambda: DONE[0])
    stages["compaction"] = dict(_packing_state(O, utils, bp), steps=steps, converged=ok)
    _adhesion_on(O, ip2, bp)
    tri.goal = (0.0, 0.0, 0.0)
    tri.maxStrainRate = (bp.unloading_strain_rate_1_s,) * 3
    tri.absStressTol = bp.unloading_tolerance_Pa
    tri.relStressTol = 0.0
    unloaded = bulk_sim.Unloaded(bp.unloading_tolerance_Pa)
    steps, ok = stage.until(lambda: unloaded.check([float(utils.getStress()[k, k]) for k in range(3)]))
    state = _packing_state(O, utils, bp)
    stages["unloading"] = dict(state, steps=steps, converged=ok, adhesion_relative_difference=_adhesion_check(O, bp))
    bp.set_porosity(state["porosity"])
    O.engines = [e for e in O.engines if not isinstance(e, yade.PeriTriaxController)]
    _rolling_on(O, bp)
    curve, rows, steps = _tension(O, utils, bp, yade.Matrix3)
    stages["tension"] = {"steps": steps, "strain_rate_1_s": bp.strain_rate_1_s}
    reason = None
    if not (stages["compaction"]["converged"] and stages["unloading"]["converged"]):
        reason = "preparation did not converge within bulk.max_steps (compaction %s, unloading %s)" % (
            stages["compaction"]["converged"], stages["unloading"]["converged"])
    summary = bulk_sim.summary(p, bp, run_id, stages, curve, rows, time.monotonic() - wall0, yade.config.version,
                               reason)
    if write:
        bulk_record.write_bulk_record(out_dir, run_id, summary, rows)
    summary["summary_path"] = bulk_record.summary_path(out_dir, run_id)
    return summary
