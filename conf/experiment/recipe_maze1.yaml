# @package _global_
# The maze-3 recipe on maze 1 (docs/recipe.md): the paper's maze-1 methods experiment,
# double_ddpg and mdac at v0 = 40 and 60 and 1000 episodes, each method with its own values
# of the recipe, seeds 0-9 and at most 100,000 env steps a seed (+experiment=recipe_maze3).
# The recipe was searched on maze 3 only: on maze 1 it is applied as it is, not tuned again.
# The two speeds of a method train in one stack (speed is a member value).
#   python train.py -m +experiment=recipe_maze1
#   python -m mdac.report multirun/recipe_maze1
defaults:
  - recipe_maze3
  - override /maze: maze1

experiment: recipe_maze1
train:
  episodes: 1000

hydra:
  sweeper:
    params:
      method: double_ddpg,mdac
      speed: 40,60
