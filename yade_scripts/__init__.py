"""YADE side of the two-sphere pull-off test (needs YADE; ``analysis`` never imports this).

- ``pulloff.py``   entry script: ``yade -n yade_scripts/pulloff.py [options]`` (and yade-batch);
- ``run_batch.py`` many runs in one YADE process (the in-process runner of analysis.runner);
- ``options.py``   command-line / table / batch options -> resolved parameters;
- ``scene.py``     the scene: materials, spheres, facet plates and sockets, engines;
- ``laws.py``      the thin user contact laws (state per contact; physics from analysis/);
- ``driver.py``    one run: the O.step() loop, plate motion, peak tracking, stability guard,
                   early stop, log and summary.  ``driver.run(params, out_dir) -> summary``.
"""
