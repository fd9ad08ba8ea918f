# @package _global_
# The corridor recipe's results (docs/recipe.md): ddpg at 30 (below the sensing limit, as
# its search), double_ddpg and mdac at the family's v0 = 40, each with its own values of the
# recipe (conf/recipe/corridor.yaml), trained on the corridor family's infinite levels
# (seeds below 1,000,000; the searches measured on 2,000,000 on), 10 seeds that no search
# trained (0-9; the searches used 100-102). The budget: the generalization experiment's 1500
# episodes, and at most 100,000 env steps a seed (the searches stopped at 60,000; a seed that
# drives plays 100-130 steps an episode). The report tests each seed on the 100 held-out
# levels (1,000,000 on) and zero-shot on the paper's mazes. One stacked group a method:
#   python train.py -m +experiment=recipe_corridor
#   python -m mdac.report multirun/recipe_corridor
defaults:
  - override /maze: corridor
  - override /recipe: corridor
  - override /hydra/launcher: batched

experiment: recipe_corridor
threads: 1
maze:
  levels: infinite
train:
  episodes: 1500
  frames: 100000

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      +arm: ddpg_30,double_ddpg,mdac
      seed: range(0,10)
