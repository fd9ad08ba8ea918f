# @package _global_
# The maze-3 recipe with the switches, as its searches found it (docs/recipe.md): each
# method with its own values of conf/recipe/maze3_switches.yaml, on maze 3 at the paper's
# v0 = 40, the seeds, budget and launcher of +experiment=recipe_maze3 (seeds 0-9, which no
# search trained: the searches used 100-102; at most 3000 episodes and 100,000 env steps a
# seed). A method whose search has not written its values file fails by name:
#   python train.py -m +experiment=recipe_maze3_switches hydra.sweeper.params.method=mdac
#   python -m mdac.report multirun/recipe_maze3_switches
defaults:
  - recipe_maze3
  - override /recipe: maze3_switches

experiment: recipe_maze3_switches
