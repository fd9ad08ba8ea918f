# @package _global_
# The maze-3 recipe with an arrival bonus (docs/recipe.md, "Why the greedy policies time
# out"): +experiment=recipe_maze3 (the same methods, values, seeds 0-9 and budget), and
# every module's stored reward gains reward.arrival on the step that reaches the target.
# Without it a robot that crawls to maze 3's 800-step limit earns more than one that arrives
# (the paper's success reward, -steps/800, takes back 1/800 a step, more than the 0.0002 a
# step earns). 2 makes the arriving step worth at least +1 (2 - 800/800), the collision (-4)
# still the worst. Not searched: a switch chosen from that measurement, the same for every
# method.
#   python train.py -m +experiment=recipe_maze3_arrival
#   python -m mdac.report multirun/recipe_maze3_arrival
defaults:
  - recipe_maze3

experiment: recipe_maze3_arrival
reward:
  arrival: 2.0
