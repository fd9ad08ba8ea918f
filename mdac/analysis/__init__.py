"""Reading finished runs: the report of a sweep (``report``: its runs, metrics, statistics
and figures, one module each) and the evaluation of a run's checkpoint (``evaluate``)."""
