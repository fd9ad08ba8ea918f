# @package _global_
# The corridor recipe with its learning rates annealed (docs/recipe.md): +experiment=recipe_corridor
# (each method's corridor values, infinite levels, seeds 0-9 that no search trained, 1500
# episodes or 100,000 env steps a seed, tested on the 100 held-out levels), and both learning
# rates of every module falling linearly from the recipe's values to 0 over those 100,000
# steps, the schedule of +experiment=recipe_maze3_switches_lr_anneal. Why: mdac missed the
# corridor goal of 0.95 by 0.08 at constant rates, and on maze 3 the schedule kept the route
# of the seeds that found it. The schedule was chosen on maze 3, never on the corridor family;
# the same for every method. mdac's group goes first:
#   python train.py -m +experiment=recipe_corridor_lr_anneal
#   python -m mdac.report multirun/recipe_corridor_lr_anneal
defaults:
  - recipe_corridor

experiment: recipe_corridor_lr_anneal
learner:
  lr_anneal_frames: 100000
  lr_end_scale: 0.0

hydra:
  sweeper:
    params:
      +arm: mdac,double_ddpg,ddpg_30
