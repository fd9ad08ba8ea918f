# @package _global_
# Recipe search: double_ddpg (steer and speed every step) on maze3, the budget every method gets
# (docs/tuning.md). Each module's own progress reward weight is searched as well.
#   python train.py -m +experiment=tune_maze3_double_ddpg
defaults:
  - /tune/search
  - /tune/maze3
  - override /method: double_ddpg
  - override /reward: per_module

experiment: tune_maze3_double_ddpg

hydra:
  sweeper:
    params:
      reward.progress.steer: interval(0.0, 2.0)
      reward.progress.speed: interval(0.0, 2.0)
