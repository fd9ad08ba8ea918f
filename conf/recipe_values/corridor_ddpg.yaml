# @package _global_
# The corridor recipe's values for ddpg (conf/recipe/corridor.yaml): trial 2 of study tune_corridor_ddpg,
# objective 1.0833, the best of its search (docs/results/search/tune_corridor_ddpg).
# Written by scripts/make_recipe.py corridor ...: run it again, do not edit by hand.
learner:
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  gamma: 0.901920747756831
  lr_actor: 0.0010800273578734814
  lr_anneal_frames: null
  lr_critic: 0.0016487148559234843
  lr_end_scale: 0.0
  tau: 0.04626362841475587
noise:
  anneal_episodes: 1600
  anneal_frames: 33074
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
  sigma_end: 0.07991585642167237
  sigma_init: 0.7850328395629348
reward:
  arrival: 0.0
  progress:
    manager: 0.0
    speed: 0.0
    steer: 1.561058352572911
worker:
  preactivation_l2: 0.0
