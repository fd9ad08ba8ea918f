# @package _global_
# +experiment=recipe_maze2_lr_anneal on seeds 10-19 (docs/recipe.md): the same recipe,
# switches, schedule and budget on seeds that neither a search (100-102) nor any earlier run
# trained. Why: the schedule was tried on maze 2 because mdac had missed the goal on seeds
# 0-9, so those seeds took part in choosing it; these seeds test it on seeds its choice never
# saw, as +experiment=recipe_maze3_switches_lr_anneal_fresh does on maze 3.
#   python train.py -m +experiment=recipe_maze2_lr_anneal_fresh hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze2_lr_anneal_fresh
defaults:
  - recipe_maze2_lr_anneal

experiment: recipe_maze2_lr_anneal_fresh

hydra:
  sweeper:
    params:
      seed: range(10,20)
