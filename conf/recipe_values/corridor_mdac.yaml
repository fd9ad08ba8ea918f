# @package _global_
# The corridor recipe's values for mdac (conf/recipe/corridor.yaml): trial 13 of study tune_corridor_mdac,
# objective 1.1425, the best of its search (docs/results/search/tune_corridor_mdac).
# Written by scripts/make_recipe.py corridor ...: run it again, do not edit by hand.
learner:
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  gamma: 0.9329468871451659
  lr_actor: 0.000492723772327414
  lr_anneal_frames: null
  lr_critic: 0.0005481289140893777
  lr_end_scale: 0.0
  tau: 0.003821348352727194
noise:
  anneal_episodes: 1600
  anneal_frames: 35893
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
  sigma_end: 0.03704800882078689
  sigma_init: 0.24003581258665518
reward:
  arrival: 0.0
  progress:
    manager: 0.8537728029086097
    speed: 1.7092800074031642
    steer: 0.599448661159215
worker:
  preactivation_l2: 0.0
