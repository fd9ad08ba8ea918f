"""mdac's Hydra sweeper over Optuna's ask-and-tell: ``hydra/sweeper=optuna`` (docs/tuning.md).

A study in a database (a SQLite file in the sweep directory unless a URL says otherwise),
trials asked ``n_jobs`` at a time and handed to the launcher as one batch, each trial's
objective read from its job's return value (train.py returns the run's summary), and a
search that continues after a kill: the same command resumes the study, and trials that were
running when it stopped are run again, with the same parameters, in their own directories.
"""
