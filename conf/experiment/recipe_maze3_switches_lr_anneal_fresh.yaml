# @package _global_
# +experiment=recipe_maze3_switches_lr_anneal on seeds 10-19 (docs/recipe.md): the same
# recipe, schedule and budget on seeds that neither a search (100-102) nor any earlier run
# trained. Why: the schedule was added by hand after its effect was seen on seeds 0-9 (of
# +experiment=recipe_maze3_lr_anneal), so seeds 0-9 took part in choosing it; these seeds
# test it as a search's result is tested, on seeds its choice never saw.
#   python train.py -m +experiment=recipe_maze3_switches_lr_anneal_fresh hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze3_switches_lr_anneal_fresh
defaults:
  - recipe_maze3_switches_lr_anneal

experiment: recipe_maze3_switches_lr_anneal_fresh

hydra:
  sweeper:
    params:
      seed: range(10,20)
