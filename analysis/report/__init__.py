"""The report (results/report.md and the self-contained report.html).

build (build_markdown, write_report) assembles the sections of sections, timestep_section,
figures_section and differences (and the stability section) from the findings; format is the one number, table and path formatter;
html renders the Markdown through Python-Markdown with the figures embedded; command is the
``report`` subcommand."""
