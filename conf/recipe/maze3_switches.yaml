# @package _global_
# The maze-3 recipe with the switches (docs/recipe.md, "A search with the switches"): the
# shapes of the first searches (conf/tune/shapes.yaml: TD3 modules, replay 1e5, batch 128,
# the paper's widths), each module rewarded for its own progress, the switches its searches
# fixed on (conf/tune/switches.yaml: the clock, the stored time limit), and each method's
# values, the arrival bonus, the pre-activation penalty and the noise's anneal in steps among
# them, from the best trial of its own switches search
# (conf/recipe_values/maze3_switches_<method>.yaml, written by scripts/make_recipe.py from
# docs/results/search/tune_maze3_switches_<method>). Any method:
#   python train.py maze=maze3 recipe=maze3_switches method=mdac speed=40
defaults:
  - /tune/shapes
  - /tune/switches
  - override /reward: per_module
