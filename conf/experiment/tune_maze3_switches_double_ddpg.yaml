# @package _global_
# Recipe search: double_ddpg (steer and speed every step) on maze3 with the recipe's
# switches (conf/tune/maze3_switches.yaml), the budget every method gets (docs/tuning.md).
#   python train.py -m +experiment=tune_maze3_switches_double_ddpg
defaults:
  - /tune/search
  - /tune/maze3_switches
  - /tune/modules/double_ddpg

experiment: tune_maze3_switches_double_ddpg
