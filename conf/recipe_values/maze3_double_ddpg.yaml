# @package _global_
# The maze3 recipe's values for double_ddpg (conf/recipe/maze3.yaml): trial 2 of study tune_maze3_double_ddpg,
# objective 0.6667, the best of its search (docs/results/search/tune_maze3_double_ddpg).
# Written by scripts/make_recipe.py maze3 ...: run it again, do not edit by hand.
learner:
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  gamma: 0.9739248913402359
  lr_actor: 0.002718679041378583
  lr_anneal_frames: null
  lr_critic: 0.0011897025245313022
  lr_end_scale: 0.0
  tau: 0.0549571618641162
noise:
  anneal_episodes: 147
  anneal_frames: null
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
  sigma_end: 0.07805291762864555
  sigma_init: 0.42303555357705236
reward:
  arrival: 0.0
  progress:
    manager: 0.0
    speed: 0.2867065748180928
    steer: 1.2798420426550476
worker:
  preactivation_l2: 0.0
