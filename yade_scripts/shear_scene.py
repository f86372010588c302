"""One yield point of a periodic simple-shear test in YADE: ``run(p, out_dir, run_id) -> summary``.

Purpose: the test the user ran on the powder (a ring shear tester: pre-shear, then shear to
failure at a smaller normal stress), made on a DEM packing whose contacts pull off at F, so that
its yield locus (C, phi: analysis/findings/shear.py) can be set beside the measured one
(docs/physics.md#shear-test).  Every decision (rate, control, stage ends, peak, summary) is plain
Python in analysis/simulation/shear.py; this file steps YADE.  Called by driver.run when
``bulk.test`` is shear (not through bulk_scene.run, whose helpers it imports: no import cycle).

MATERIAL, GEOMETRY, ENGINES  those of yade_scripts/bulk_scene.py (its _build, _adhesion_on,
           _rolling_on, _packing_state, reused): Hertz-Mindlin with DMT adhesion, pull-off F.
RUN        1 compaction to bulk.consolidation_stress_Pa without adhesion (PeriTriaxController),
           adhesion on, the controller removed; then the cell's velocity gradient
           L = [[0, 0, g], [0, 0, 0], [0, 0, L_zz]]: x and y fixed, L_zz from the normal-stress
           control, g the shear rate; 2 pre-shear (g > 0) at the pre-shear stress to
           bulk.preshear_strain; 3 relief (g < 0) until tau <= 0; 4 g = 0, the normal stress
           lowered to ratio x the pre-shear stress; 5 shear (g > 0) until the peak of tau.
           The stress is sampled every bulk.sample_steps steps, a row the mean of
           bulk.smoothing_samples samples.
OUTPUT     <out>/<run_id>.csv (every stage's rows: analysis.records.bulk_record.SHEAR_LOG_COLUMNS)
           and <run_id>.json (the summary).
"""
import time

from analysis.physics import bulk as bulk_physics
from analysis.records import bulk_record
from analysis.simulation import shear as shear_sim
from yade_scripts import bulk_scene


class _Shearing:
    """Steps the sheared cell row by row, keeps the rows and the accumulated shear strain."""

    def __init__(self, O, utils, Matrix3, bp, control):
        self.O, self.utils, self.Matrix3, self.bp, self.control = O, utils, Matrix3, bp, control
        self.rows, self.strain, self.rate_zz = [], 0.0, 0.0
        self.solid_m3 = sum(bulk_physics.sphere_volume(b.shape.radius) for b in O.bodies)

    def row(self, stage, shear_rate, target_Pa, stage_start_strain):
        """One logged row at shear rate ``shear_rate`` (signed) with the normal stress driven to
        ``target_Pa``; returns (tau, sigma_n) of the row (means of its samples)."""
        O, bp = self.O, self.bp
        acc = [[0.0] * 3 for _ in range(3)]
        rates = 0.0
        for _ in range(bp.smoothing_samples):
            O.cell.velGrad = self.Matrix3(0, 0, shear_rate, 0, 0, 0, 0, 0, self.rate_zz)
            rates += self.rate_zz / bp.smoothing_samples
            # O.step, not O.run(n, True): the wait of O.run costs about 40 ms a call (measured:
            # 2.0 ms a step in chunks of 20 against 0.13 ms with O.step, 100 spheres)
            for _ in range(bp.sample_steps):
                O.step()
            s = self.utils.getStress()
            for i in range(3):
                for j in range(3):
                    acc[i][j] += float(s[i, j]) / bp.smoothing_samples
            # the control acts on every sample: once a row (200 steps) it lagged the dilatancy at
            # the peak by 15-50 % of the target (measured, 150 spheres)
            self.rate_zz = self.control.rate(-float(s[2, 2]), target_Pa)
        # the applied gradient's shear strain: d(gamma) = L_xz dt exactly, whatever L_zz does
        self.strain += shear_rate * bp.row_steps * O.dt
        tau, sigma = shear_sim.shear_stress(acc), shear_sim.normal_stress(acc)
        contacts = sum(1 for i in O.interactions if i.isReal)
        self.rows.append([O.time, O.iter, shear_sim.STAGES.index(stage), self.strain, self.strain - stage_start_strain,
                          sigma, tau, acc[0][0], acc[1][1], acc[2][2], acc[0][2], acc[2][0], rates,
                          bulk_physics.porosity(self.solid_m3, O.cell.volume), contacts,
                          float(self.utils.unbalancedForce())])
        return tau, sigma

    def stage(self, stage, shear_rate, target_Pa, done, max_steps):
        """Rows until ``done(tau, sigma, stage_strain)`` or ``max_steps``; returns (taus, sigmas, steps, ended)."""
        start_iter, start_strain, taus, sigmas = self.O.iter, self.strain, [], []
        while self.O.iter - start_iter < max_steps:
            tau, sigma = self.row(stage, shear_rate, target_Pa, start_strain)
            taus.append(tau)
            sigmas.append(sigma)
            if done(tau, sigma, abs(self.strain - start_strain)):
                return taus, sigmas, self.O.iter - start_iter, True
        return taus, sigmas, self.O.iter - start_iter, False


def run(p, out_dir, run_id, write=True):
    """The shear test (one yield point) of resolved params ``p``; writes its record under
    ``out_dir``; returns the summary."""
    import yade
    import yade.config
    from yade import utils
    wall0 = time.monotonic()
    bp = shear_sim.plan(p)
    O, ip2, tri = bulk_scene._build(bp)
    stage = bulk_scene._Stage(O, bp.max_steps)
    stages = {}
    bulk_scene.DONE[0] = False
    steps, ok = stage.until(lambda: bulk_scene.DONE[0])
    stages["compaction"] = dict(bulk_scene._packing_state(O, utils, bp), steps=steps, converged=ok)
    bulk_scene._adhesion_on(O, ip2, bp)
    O.engines = [e for e in O.engines if not isinstance(e, yade.PeriTriaxController)]
    bulk_scene._rolling_on(O, bp)
    sh = _Shearing(O, utils, yade.Matrix3, bp, bp.control())
    g, cap = bp.shear_rate_1_s, bp.max_steps

    def state(name, taus, sigmas, steps, ended, **extra):
        stages[name] = dict(bulk_scene._packing_state(O, utils, bp), steps=steps, ended=ended, rows=len(taus), **extra)

    taus, sigmas, steps, ended = sh.stage("preshear", g, bp.preshear_stress_Pa,
                                          lambda t, s, e: e >= bp.preshear_strain, cap)
    ratio, change = shear_sim.steadiness(taus, sigmas)
    q = max(1, len(taus) // 4)
    state("preshear", taus, sigmas, steps, ended, steady_stress_ratio=ratio, relative_change=change,
          steady_shear_stress_Pa=sum(taus[-q:]) / q, steady_normal_stress_Pa=sum(sigmas[-q:]) / q,
          normal_stress_deviation=shear_sim.deviation(sigmas[len(sigmas) // 2:], bp.preshear_stress_Pa))
    bp.set_porosity(stages["preshear"]["porosity"])
    taus, sigmas, steps, ended = sh.stage("relief", -g, bp.preshear_stress_Pa,
                                          lambda t, s, e: shear_sim.relieved(t) or e >= bp.max_shear_strain, cap)
    state("relief", taus, sigmas, steps, ended and shear_sim.relieved(taus[-1]), strain=sh.strain)
    reduced = shear_sim.reduction_check(bp.normal_stress_tolerance, bp.normal_stress_Pa)
    taus, sigmas, steps, ended = sh.stage("reduction", 0.0, bp.normal_stress_Pa, lambda t, s, e: reduced(s), cap)
    state("reduction", taus, sigmas, steps, ended)
    curve = shear_sim.ShearCurve(bp.peak_window_rows, bp.peak_confirm_strain, bp.max_shear_strain)
    shear_sigmas = []

    def failed(t, s, e):
        curve.add(e, t, s)
        shear_sigmas.append(s)
        return curve.done is not None
    taus, sigmas, steps, ended = sh.stage("shear", g, bp.normal_stress_Pa, failed, cap)
    state("shear", taus, sigmas, steps, ended)
    reason = None
    if not stages["compaction"]["converged"]:
        reason = "the compaction did not converge within bulk.max_steps"
    elif not all(stages[k]["ended"] for k in ("preshear", "relief", "reduction")):
        reason = "stage(s) %s did not end within bulk.max_steps" % ", ".join(
            k for k in ("preshear", "relief", "reduction") if not stages[k]["ended"])
    summary = shear_sim.summary(p, bp, run_id, stages, curve, shear_sigmas, time.monotonic() - wall0,
                                yade.config.version, reason)
    if write:
        bulk_record.write_bulk_record(out_dir, run_id, summary, sh.rows, columns=bulk_record.SHEAR_LOG_COLUMNS)
    summary["summary_path"] = bulk_record.summary_path(out_dir, run_id)
    return summary
