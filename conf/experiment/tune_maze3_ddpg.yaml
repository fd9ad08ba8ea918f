# @package _global_
# Recipe search: ddpg (steering only, at a fixed speed) on maze3, the budget every method gets
# (docs/tuning.md).
#   python train.py -m +experiment=tune_maze3_ddpg
defaults:
  - /tune/search
  - /tune/maze3
  - /tune/modules/ddpg

experiment: tune_maze3_ddpg
