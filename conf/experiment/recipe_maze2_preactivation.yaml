# @package _global_
# The maze-3 recipe with all its switches on maze 2 (docs/recipe.md): the methods, values,
# seeds 0-9, budget and switches of +experiment=recipe_maze3_preactivation (arrival bonus 2,
# noise annealed over 80,000 of the 100,000 env steps, clock, stored time limit, pre-activation
# penalty 0.001) on maze 2 at the paper's v0 = 50 and its 1000 episodes. None of them was
# searched on maze 2; +experiment=recipe_maze2 is the same without the switches.
#   python train.py -m +experiment=recipe_maze2_preactivation
#   python -m mdac.report multirun/recipe_maze2_preactivation
defaults:
  - recipe_maze3_preactivation
  - override /maze: maze2

experiment: recipe_maze2_preactivation
speed: 50
train:
  episodes: 1000
