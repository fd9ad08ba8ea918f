# @package _global_
# Recipe search: mdac (manager, steer and speed modules) on maze3, the budget every method gets
# (docs/tuning.md).
#   python train.py -m +experiment=tune_maze3_mdac
defaults:
  - /tune/search
  - /tune/maze3
  - /tune/modules/mdac

experiment: tune_maze3_mdac
