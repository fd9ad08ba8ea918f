# @package _global_
# The maze-3 recipe with every switch of +experiment=recipe_maze3_preactivation (the same
# methods, values, seeds 0-9, arrival bonus, noise annealed over 80,000 steps, clock, stored
# time limit and pre-activation penalty) and a longer step budget: 250,000 env steps a seed
# instead of 100,000, still at most the paper's 3000 episodes. Why: every seed of that run
# stopped at its 100,000 steps after 261-1692 episodes (mdac), a tenth to a half of the
# episodes the goal allows, and the goal is about the policy within 3000 episodes
# (docs/recipe.md, "The recipe with a longer budget"). A budget may change on resume, so the
# run can go on from the preactivation run's checkpoints (what docs/recipe.md did):
#   cp -a multirun/recipe_maze3_preactivation multirun/recipe_maze3_long
#   python train.py -m +experiment=recipe_maze3_long resume=true
# or train from scratch: python train.py -m +experiment=recipe_maze3_long
#   python -m mdac.report multirun/recipe_maze3_long
defaults:
  - recipe_maze3_preactivation

experiment: recipe_maze3_long
train:
  frames: 250000
