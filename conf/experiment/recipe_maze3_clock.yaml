# @package _global_
# The maze-3 recipe with the time limit shown to the learners (docs/recipe.md):
# +experiment=recipe_maze3_anneal (the same methods, values, seeds 0-9, budget, arrival bonus
# and noise schedule in steps), and the observation gains the episode's elapsed steps /
# max_steps (obs.clock) while every module stores the step that reaches the limit as its
# episode's end (learner.time_limit=terminal), the pair of Pardo et al. (2018). Why: with the
# noise annealed, mdac's greedy policies still crawl at the lowest speed, at which maze 3's
# route takes about 841 steps of the 800 allowed; the learners could not see that limit (no
# clock) and bootstrapped through it (docs/recipe.md, "Why the greedy policies time out").
# Not searched; the same for every method.
#   python train.py -m +experiment=recipe_maze3_clock
#   python -m mdac.report multirun/recipe_maze3_clock
defaults:
  - recipe_maze3_anneal

experiment: recipe_maze3_clock
obs:
  clock: true
learner:
  time_limit: terminal
