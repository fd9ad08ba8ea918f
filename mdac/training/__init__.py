"""Training: the loop, the run's counters and records, checkpoints and resume, loggers, and
the job ``train.py`` runs (``run_job``)."""

from mdac.training.loop import train

__all__ = ["train"]
