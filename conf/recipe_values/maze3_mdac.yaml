# @package _global_
# The maze3 recipe's values for mdac (conf/recipe/maze3.yaml): trial 4 of study tune_maze3_mdac,
# objective 0.6667, the best of its search (docs/results/search/tune_maze3_mdac).
# Written by scripts/make_recipe.py maze3 ...: run it again, do not edit by hand.
learner:
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  gamma: 0.9918678347062992
  lr_actor: 0.0026453916272095607
  lr_anneal_frames: null
  lr_critic: 0.0008067765048083088
  lr_end_scale: 0.0
  tau: 0.012429810235032868
noise:
  anneal_episodes: 491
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
  sigma_end: 0.02160894955803764
  sigma_init: 0.5884101772180896
reward:
  arrival: 0.0
  progress:
    manager: 0.012460510409179726
    speed: 0.8695830648088916
    steer: 0.5059647247668879
worker:
  preactivation_l2: 0.0
