# @package _global_
# Recipe search: double_ddpg (steer and speed every step) on corridor, the budget every method gets
# (docs/tuning.md).
#   python train.py -m +experiment=tune_corridor_double_ddpg
defaults:
  - /tune/search
  - /tune/corridor
  - /tune/modules/double_ddpg

experiment: tune_corridor_double_ddpg
