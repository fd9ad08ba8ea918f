# @package _global_
# Recipe search: ddpg (steering only, at a fixed speed) on maze3, the budget every method gets
# (docs/tuning.md). Each module's own progress reward weight is searched as well.
#   python train.py -m +experiment=tune_maze3_ddpg
defaults:
  - /tune/search
  - /tune/maze3
  - override /method: ddpg
  - override /reward: per_module

experiment: tune_maze3_ddpg

reward:  # ddpg has no speed module (conf/reward/per_module.yaml rewards it); steer is searched
  progress: {manager: 0.0, steer: 1.0, speed: 0.0}

hydra:
  sweeper:
    params:
      reward.progress.steer: interval(0.0, 2.0)
