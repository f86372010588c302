"""One pull-off run in plain Python (no YADE): what yade_scripts/ drives with YADE's steps.

- ``context.py``   resolved parameters -> the run context (``resolve``: contacts, references,
                   schedule, guard limits);
- ``laws.py``      the thin user contact laws (state per contact; physics from analysis.physics);
- ``schedule.py``  the plate speed schedule (auto, fixed, constant) of a run context;
- ``loop.py``      the run loop (``run_loop(ctx, stepper) -> RunResult``): one state object, the
                   phases, the early stop; its stepper contract is in its module doc;
- ``tracker.py``   what the loop watches every step: the peak/break tracker and the stability guard;
- ``outcomes.py``  the reasons of an outcome and the results of runs that make no step;
- ``summary.py``   the run's result, its summary and files (log CSV, summary JSON), result line;
- ``runid.py``     run ids (file stems) from the parameters.

The layer sits between analysis.config (parameters) and analysis.records (file formats); it
imports analysis.physics and analysis.numerics, never yade_scripts.
"""
