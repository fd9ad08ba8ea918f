# @package _global_
# The corridor recipe's values for double_ddpg (conf/recipe/corridor.yaml): trial 15 of study tune_corridor_double_ddpg,
# objective 1.2117, the best of its search (docs/results/search/tune_corridor_double_ddpg).
# Written by scripts/make_recipe.py corridor ...: run it again, do not edit by hand.
learner:
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  gamma: 0.9392422304854828
  lr_actor: 0.00033099267466873354
  lr_anneal_frames: null
  lr_critic: 0.0005780964489736047
  lr_end_scale: 0.0
  tau: 0.08145196406375589
noise:
  anneal_episodes: 1600
  anneal_frames: 23946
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
  sigma_end: 0.023565058806383873
  sigma_init: 0.6247694744642253
reward:
  arrival: 0.0
  progress:
    manager: 0.0
    speed: 1.52216979846276
    steer: 0.5204531751760941
worker:
  preactivation_l2: 0.0
