# @package _global_
# Recipe search: mdac (manager, steer and speed modules) on corridor, the budget every method gets
# (docs/tuning.md). Each module's own progress reward weight is searched as well.
#   python train.py -m +experiment=tune_corridor_mdac
defaults:
  - /tune/search
  - /tune/corridor
  - override /method: mdac
  - override /reward: per_module

experiment: tune_corridor_mdac

hydra:
  sweeper:
    params:
      reward.progress.manager: interval(0.0, 2.0)
      reward.progress.steer: interval(0.0, 2.0)
      reward.progress.speed: interval(0.0, 2.0)
