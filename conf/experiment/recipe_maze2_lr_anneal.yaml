# @package _global_
# The maze-3 recipe with all its switches and its learning rates annealed, on maze 2
# (docs/recipe.md): +experiment=recipe_maze2_preactivation (the same methods, values, seeds
# 0-9, switches, maze 2 at v0 = 50, at most 1000 episodes or 100,000 env steps a seed: every
# seed of it stopped at its steps), and both learning rates of every module falling linearly
# to 0 over those 100,000 steps, as in +experiment=recipe_maze3_lr_anneal. Why: mdac missed
# maze 2's goal of 0.9 by 0.01 with the switches, and on maze 3 the schedule kept the route
# of the seeds that found it. Not searched; the same for every method.
#   python train.py -m +experiment=recipe_maze2_lr_anneal hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze2_lr_anneal
defaults:
  - recipe_maze2_preactivation

experiment: recipe_maze2_lr_anneal
learner:
  lr_anneal_frames: 100000
  lr_end_scale: 0.0
