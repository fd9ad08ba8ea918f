# @package _global_
# Recipe search: mdac (manager, steer and speed modules) on maze3 with the recipe's
# switches (conf/tune/maze3_switches.yaml), the budget every method gets (docs/tuning.md).
#   python train.py -m +experiment=tune_maze3_switches_mdac
defaults:
  - /tune/search
  - /tune/maze3_switches
  - /tune/modules/mdac

experiment: tune_maze3_switches_mdac
