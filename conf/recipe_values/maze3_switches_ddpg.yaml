# @package _global_
# The maze3_switches recipe's values for ddpg (conf/recipe/maze3_switches.yaml): trial 0 of study tune_maze3_switches_ddpg,
# objective 0.0000, the best of its search (docs/results/search/tune_maze3_switches_ddpg).
# Written by scripts/make_recipe.py maze3_switches ...: run it again, do not edit by hand.
learner:
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  gamma: 0.9521372828730958
  lr_actor: 0.0004815573400076282
  lr_anneal_frames: null
  lr_critic: 0.000368882133219771
  lr_end_scale: 0.0
  tau: 0.02693883019285411
noise:
  anneal_episodes: 2400
  anneal_frames: 55007
  per_module:
    manager:
      anneal_episodes: null
      anneal_frames: null
      sigma_end: null
      sigma_init: null
    speed:
      anneal_episodes: null
      anneal_frames: null
      sigma_end: null
      sigma_init: null
    steer:
      anneal_episodes: null
      anneal_frames: null
      sigma_end: null
      sigma_init: null
  sigma_end: 0.06458941130666561
  sigma_init: 0.3965583595372333
reward:
  arrival: 3.567092003128319
  progress:
    manager: 0.0
    speed: 0.0
    steer: 0.7668830376515554
worker:
  preactivation_l2: 0.008459126528049376
