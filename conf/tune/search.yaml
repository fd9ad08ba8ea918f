# @package _global_
# What every recipe search shares (docs/tuning.md): the Optuna sweeper, its study in the
# sweep directory, the budget in trials, and the search space over the knobs every method
# has. A search preset (conf/experiment/tune_<world>_<method>.yaml) adds its world
# (conf/tune/<world>.yaml: budget per trial, validation, seeds) and its method's own knobs.
defaults:
  - override /hydra/sweeper: optuna

threads: 1          # one torch thread per job: several jobs share the machine's cores
train:
  progress: false

hydra:
  sweep:
    dir: multirun/${experiment}   # the study lives here: study.db, trial<k>/ per trial
  sweeper:
    study_name: ${experiment}
    direction: maximize
    objective: validation.objective   # from each trial's summary (mdac.training.validation)
    n_trials: 30    # the study's size, the same for every method
    n_jobs: 3       # trials per batch, handed to the launcher together
    sampler:
      name: TPESampler
      seed: 0
    params:
      learner.buffer_size: tag(log, interval(1000, 300000))
      learner.batch_size: choice(16, 64, 128, 256)
      learner.gamma: interval(0.9, 0.995)
      learner.tau: tag(log, interval(0.001, 0.1))
      learner.lr_actor: tag(log, interval(0.00001, 0.003))
      learner.lr_critic: tag(log, interval(0.00001, 0.003))
      network.hidden: "choice([100,20], [64,64], [256,256], [400,300])"
      noise.sigma_init: interval(0.1, 0.8)
      noise.sigma_end: interval(0.0, 0.1)
      train.updates_per_step: choice(1, 2)
      worker: choice(ddpg, td3)
      obs.target: choice(false, true)
