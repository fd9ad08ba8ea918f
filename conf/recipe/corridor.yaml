# @package _global_
# The corridor recipe (docs/recipe.md): the shapes its searches fixed (conf/tune/shapes.yaml:
# TD3 modules, replay 1e5, batch 128, the paper's widths), each module rewarded for its own
# progress, and each method's values from the best trial of its own search on the corridor
# family (conf/recipe_values/corridor_<method>.yaml, written by scripts/make_recipe.py from
# docs/results/search/tune_corridor_<method>). Its noise anneals in env steps, within the
# searches' cap of 60,000 a seed. Any method:
#   python train.py maze=corridor maze.levels=infinite recipe=corridor method=double_ddpg
defaults:
  - /tune/shapes
  - override /reward: per_module
