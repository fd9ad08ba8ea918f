# @package _global_
# The maze-3 recipe with its learning rates annealed (docs/recipe.md):
# +experiment=recipe_maze3_preactivation (the same methods, values, seeds 0-9, budget of
# 100,000 env steps, and every switch it has), and both learning rates of every module fall
# linearly from the recipe's values to 0 over those 100,000 steps, set anew as each episode
# ends (learner.lr_anneal_frames; RL Baselines3 Zoo's linear schedules). Why: with the
# noise at its last scale, that run's greedy policies learn and unlearn the route to the end
# of a budget of 100,000 or 250,000 steps ("A longer budget"); a rate that falls to 0 makes
# the last policies change less and less. Not searched; the same for every method.
#   python train.py -m +experiment=recipe_maze3_lr_anneal hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze3_lr_anneal
defaults:
  - recipe_maze3_preactivation

experiment: recipe_maze3_lr_anneal
learner:
  lr_anneal_frames: 100000
  lr_end_scale: 0.0
