# @package _global_
# The maze-3 recipe with the arrival bonus and a noise schedule in steps (docs/recipe.md):
# +experiment=recipe_maze3_arrival (the same methods, values, seeds 0-9, budget and
# reward.arrival=2), and each module's noise anneals over 80,000 of the seed's 100,000 env
# steps (noise.anneal_frames) instead of the search's episodes. Why: the 6 mdac seeds of
# recipe_maze3 whose greedy policies crawled to the time limit stopped at their step budget
# after 169-254 episodes, before mdac's 491-episode anneal had ended, so they were trained
# beside a noise that still drove them faster than they drive alone (docs/recipe.md, "Why
# the greedy policies time out"). 80% of the budget, as the paper's presets anneal over 80%
# of their episodes; not searched, the same for every method. For ddpg and double_ddpg,
# whose seeds played more episodes than their searched anneals (275 and 147), it makes
# the anneal longer, not complete.
#   python train.py -m +experiment=recipe_maze3_anneal
#   python -m mdac.report multirun/recipe_maze3_anneal
defaults:
  - recipe_maze3_arrival

experiment: recipe_maze3_anneal
noise:
  anneal_frames: 80000
