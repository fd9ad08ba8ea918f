# @package _global_
# The maze-3 recipe's results (docs/recipe.md): ddpg, double_ddpg and mdac, each with its own
# values of the recipe (conf/recipe/maze3.yaml), on maze 3 at the paper's v0 = 40, 10 seeds
# that no search trained (0-9; the searches used 100-102). The budget: at most the paper's
# 3000 episodes, and at most 100,000 env steps a seed (a seed that drives plays episodes of up
# to 800 steps; 3000 of them are days of this machine). Each seed is a job of its own, so
# that a seed that has spent its budget leaves its method's stack (hydra.launcher.compact_at);
# one stacked group a method (the methods differ in their modules), one group after the
# other, or two at a time (the sweeps extra: joblib):
#   python train.py -m +experiment=recipe_maze3
#   python train.py -m +experiment=recipe_maze3 hydra.launcher.inner=joblib +hydra.launcher.inner_params.n_jobs=2
#   python -m mdac.report multirun/recipe_maze3
defaults:
  - override /maze: maze3
  - override /recipe: maze3
  - override /hydra/launcher: batched

experiment: recipe_maze3
speed: 40
threads: 1
train:
  episodes: 3000
  frames: 100000

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      method: ddpg,double_ddpg,mdac
      seed: range(0,10)
