# @package _global_
# The corridor recipe (+experiment=recipe_corridor: each method's corridor values, constant
# rates, infinite levels, seeds 0-9, tested on the 100 held-out levels) with the whole episode
# budget of the generalization experiment: every seed plays its 1500 episodes, where the
# recipe's run stopped each seed at 100,000 env steps after 775-1364 episodes (mdac). The step
# cap of 300,000 is only a guard; a seed that drives plays 100-200 steps an episode. Why: mdac
# missed the corridor goal by 0.08, and 7 of its 10 seeds were still rising at the stop
# (greedy success over the last fifth of their episodes minus the fifth before > 0). With
# constant rates and the noise at its floor from 35,893 steps, the first 100,000 steps are the
# recipe's run again. The budget was chosen after seeds 0-9 were seen; mdac only:
#   python train.py -m +experiment=recipe_corridor_long
#   python -m mdac.report multirun/recipe_corridor_long
defaults:
  - recipe_corridor

experiment: recipe_corridor_long
train:
  frames: 300000

hydra:
  sweeper:
    params:
      +arm: mdac
