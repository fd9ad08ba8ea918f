# @package _global_
# What a recipe search searches of mdac's own (docs/tuning.md): each of its modules'
# progress reward weight (reward=per_module), in every world's search of it.
defaults:
  - override /method: mdac
  - override /reward: per_module

hydra:
  sweeper:
    params:
      reward.progress.manager: interval(0.0, 2.0)
      reward.progress.steer: interval(0.0, 2.0)
      reward.progress.speed: interval(0.0, 2.0)
