"""YADE side of the two-sphere pull-off test (needs YADE; ``analysis`` never imports this).

What plain Python can run (the run context, the contact laws, the schedule, the run loop, the
summary, run ids) is analysis/simulation/; this package keeps what needs YADE.

Entry scripts (each starts with the bootstrap preamble, see ``bootstrap``):

- ``pulloff.py``        one run: ``yade -n yade_scripts/pulloff.py [options]`` (and yade-batch);
- ``run_batch.py``      many runs in one YADE process (the in-process runner of analysis.run.runner);
- ``stability_map.py``  the stability map: runs over the time step and one parameter at a time,
                        written as a CSV (the report renders its findings).

Modules:

- ``bootstrap.py``  repository root, entry detection, script arguments, re-run inside YADE;
- ``options.py``    command-line / table / batch options -> resolved parameters;
- ``scene.py``      the scene: materials, spheres, facet plates and sockets, engines;
- ``steppers.py``   one step per protocol and law: forces, ``O.step()``, log rows;
- ``driver.py``     one run: reset, scene, stepper, analysis.simulation.loop.run_loop, record.
                    ``driver.run(params, out_dir) -> summary``.
"""
