# @package _global_
# Recipe search: double_ddpg (steer and speed every step) on maze3, the budget every method gets
# (docs/tuning.md).
#   python train.py -m +experiment=tune_maze3_double_ddpg
defaults:
  - /tune/search
  - /tune/maze3
  - /tune/modules/double_ddpg

experiment: tune_maze3_double_ddpg
