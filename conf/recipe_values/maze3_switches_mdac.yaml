# @package _global_
# The maze3_switches recipe's values for mdac (conf/recipe/maze3_switches.yaml): trial 4 of study tune_maze3_switches_mdac,
# objective 1.0000, the best of its search (docs/results/search/tune_maze3_switches_mdac).
# Written by scripts/make_recipe.py maze3_switches ...: run it again, do not edit by hand.
learner:
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  gamma: 0.9299656933377974
  lr_actor: 0.0004144907046772433
  lr_anneal_frames: null
  lr_critic: 0.00022611234894793125
  lr_end_scale: 0.0
  tau: 0.0053385282088766394
noise:
  anneal_episodes: 2400
  anneal_frames: 36710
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
  sigma_end: 0.010204481074802808
  sigma_init: 0.7918616866414584
reward:
  arrival: 0.645238071539985
  progress:
    manager: 0.5065832050795642
    speed: 0.4888511840032055
    steer: 0.9326215457126126
worker:
  preactivation_l2: 0.0020240286281332813
