# @package _global_
# What every recipe search shares (docs/tuning.md): the Optuna sweeper, its study in the
# sweep directory, the budget in trials, and the search space over the knobs every method
# has. A search preset (conf/experiment/tune_<world>_<method>.yaml) adds its world
# (conf/tune/<world>.yaml: budget per trial, validation, seeds) and its method's own knobs.
#
# The keys that change a tensor's shape are fixed (conf/tune/shapes.yaml), so that every
# batch of n_jobs trials differs only in values and trains as one stacked process through
# the batched launcher: on 2 cores that is what makes a search affordable. A study over them
# is a second search (hydra.sweeper.params on the command line).
defaults:
  - /tune/shapes
  - override /hydra/sweeper: optuna
  - override /hydra/launcher: batched

threads: 1          # one torch thread per process: the search leaves the other core free
train:
  progress: false

hydra:
  sweep:
    dir: multirun/${experiment}   # the study lives here: study.db, trial<k>/ per trial
  sweeper:
    study_name: ${experiment}
    direction: maximize
    objective: validation.objective   # from each trial's summary (mdac.training.validation)
    n_trials: 16    # the study's size, the same for every method
    n_jobs: 4       # trials per batch, handed to the launcher together: one stacked process
    sampler:
      name: TPESampler
      seed: 0
    params:
      learner.gamma: interval(0.9, 0.995)
      learner.tau: tag(log, interval(0.001, 0.1))
      learner.lr_actor: tag(log, interval(0.00003, 0.003))
      learner.lr_critic: tag(log, interval(0.00003, 0.003))
      noise.sigma_init: interval(0.1, 0.8)
      noise.sigma_end: interval(0.0, 0.1)
