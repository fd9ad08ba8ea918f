# @package _global_
# Recipe search: ddpg (steering only, at a fixed speed) on maze3 with the recipe's
# switches (conf/tune/maze3_switches.yaml), the budget every method gets (docs/tuning.md).
#   python train.py -m +experiment=tune_maze3_switches_ddpg
defaults:
  - /tune/search
  - /tune/maze3_switches
  - /tune/modules/ddpg

experiment: tune_maze3_switches_ddpg
