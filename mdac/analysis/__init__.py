"""Reading finished runs: the report of a sweep (``results``: its runs, metrics,
statistics and figures, one module each) and the trained policies the report, the
evaluation command and the export run (``rollouts``)."""
