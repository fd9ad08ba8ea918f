# @package _global_
# The maze-3 recipe with a penalty on the actors' pre-tanh outputs (docs/recipe.md):
# +experiment=recipe_maze3_clock (the same methods, values, seeds 0-9, budget, arrival bonus,
# noise in steps, clock and stored time limit), and every module's actor loss gains
# 0.001 x mean(z^2) of its pre-activation z (worker.preactivation_l2). Why: every crawling
# greedy speed actor of recipe_maze3_anneal and recipe_maze3_clock sits at z = -50 .. -10,
# where tanh is exactly -1 and its gradient exactly 0 in float32, so no critic can move it
# (scripts/actor_saturation.py). The penalty's pull at z = -10, 2 x 0.001 x 10 = 0.02, is about
# the critics' mean |dQ/da| measured on those steps (saturation.json), and a hundredth of it at
# |z| < 1. Not searched; the same for every method.
#   python train.py -m +experiment=recipe_maze3_preactivation hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze3_preactivation
defaults:
  - recipe_maze3_clock

experiment: recipe_maze3_preactivation
worker:
  preactivation_l2: 0.001
