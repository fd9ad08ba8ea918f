# @package _global_
# Recipe search: mdac (manager, steer and speed modules) on maze3, the budget every method gets
# (docs/tuning.md). Each module's own progress reward weight is searched as well.
#   python train.py -m +experiment=tune_maze3_mdac
defaults:
  - /tune/search
  - /tune/maze3
  - override /method: mdac
  - override /reward: per_module

experiment: tune_maze3_mdac

hydra:
  sweeper:
    params:
      reward.progress.manager: interval(0.0, 2.0)
      reward.progress.steer: interval(0.0, 2.0)
      reward.progress.speed: interval(0.0, 2.0)
