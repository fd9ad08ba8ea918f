# @package _global_
# The maze-3 switches recipe with its learning rates annealed (docs/recipe.md):
# +experiment=recipe_maze3_switches (each method's values from its switches search, seeds
# 0-9, at most 100,000 env steps a seed), and both learning rates of every module fall
# linearly from the recipe's values to 0 over those 100,000 steps, as in
# +experiment=recipe_maze3_lr_anneal, where the schedule took double_ddpg from 6 to 10 of 10
# seeds at >= 0.8 on the hand-made switches. Not searched; the same for every method.
#   python train.py -m +experiment=recipe_maze3_switches_lr_anneal hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze3_switches_lr_anneal
defaults:
  - recipe_maze3_switches

experiment: recipe_maze3_switches_lr_anneal
learner:
  lr_anneal_frames: 100000
  lr_end_scale: 0.0
