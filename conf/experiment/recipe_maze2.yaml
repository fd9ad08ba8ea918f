# @package _global_
# The maze-3 recipe on maze 2 (docs/recipe.md): +experiment=recipe_maze3 (the same methods,
# each with its own values, seeds 0-9 and at most 100,000 env steps a seed) on maze 2 at the
# paper's v0 = 50 and its 1000 episodes. The recipe was searched on maze 3 only: on maze 2 it
# is applied as it is, not tuned again.
#   python train.py -m +experiment=recipe_maze2
#   python -m mdac.report multirun/recipe_maze2
defaults:
  - recipe_maze3
  - override /maze: maze2

experiment: recipe_maze2
speed: 50
train:
  episodes: 1000
