"""Run records: every format of a run's files and the files about runs has its one reader and
writer here.  The schema shared with yade_scripts (``schema``: outcomes, log columns, the line
prefixes; ``summary_fields``: the summary's keys with unit and meaning), atomic writing (``io``),
a run's record (``summaries``: summary + log), failed runs' records (``failures``), the batch
file and the RUN-START/RUN-RESULT lines (``batches``), a folder's ``parameter_set.json``
(``parameter_set``), the calibration record (``calibration``), the stability map CSV
(``stability_map``), logs and summaries -> one tidy table (``logs``, ``reduce``).

``schema``, ``summary_fields`` and ``io`` are leaves (standard library only, no package
imports); ``summaries``, ``failures``, ``batches``, ``parameter_set``, ``calibration`` and
``stability_map`` import only those: every layer and YADE's interpreter in every run may import
them."""
