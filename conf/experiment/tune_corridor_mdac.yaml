# @package _global_
# Recipe search: mdac (manager, steer and speed modules) on corridor, the budget every method gets
# (docs/tuning.md).
#   python train.py -m +experiment=tune_corridor_mdac
defaults:
  - /tune/search
  - /tune/corridor
  - /tune/modules/mdac

experiment: tune_corridor_mdac
