# @package _global_
# The maze-3 recipe (docs/recipe.md): the shapes its searches fixed (conf/tune/shapes.yaml:
# TD3 modules, replay 1e5, batch 128, the paper's widths), each module rewarded for its own
# progress, and each method's values from the best trial of its own search
# (conf/recipe_values/maze3_<method>.yaml, written by scripts/make_recipe.py from
# docs/results/search/tune_maze3_<method>). Any method:
#   python train.py maze=maze3 recipe=maze3 method=double_ddpg
defaults:
  - /tune/shapes
  - override /reward: per_module
