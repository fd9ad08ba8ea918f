"""Training: the job ``train.py`` runs (``run_job``), starting a run (``start_run``), the
loop (``train``), the run's state between its steps, loggers."""

from mdac.training.job import run_job

__all__ = ["run_job"]
