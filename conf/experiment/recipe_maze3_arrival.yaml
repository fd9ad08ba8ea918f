# @package _global_
# The maze-3 recipe with an arrival bonus (docs/recipe.md): +experiment=recipe_maze3 (the same
# methods, values, seeds 0-9 and budget), and every module's stored reward gains
# reward.arrival on the step that reaches the target (why: docs/world-notes.md, "The rewards
# pay a timeout more than an arrival"). 2 makes the arriving step worth at least +1
# (2 - 800/800), the collision (-4) still the worst. Not searched: a value chosen from that
# measurement, the same for every method.
#   python train.py -m +experiment=recipe_maze3_arrival
#   python -m mdac.report multirun/recipe_maze3_arrival
defaults:
  - recipe_maze3

experiment: recipe_maze3_arrival
reward:
  arrival: 2.0
