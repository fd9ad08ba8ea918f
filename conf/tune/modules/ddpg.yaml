# @package _global_
# What a recipe search searches of ddpg's own (docs/tuning.md): its steering module's
# progress reward weight (reward=per_module), in every world's search of it.
defaults:
  - override /method: ddpg
  - override /reward: per_module

reward:  # ddpg has no speed module (conf/reward/per_module.yaml rewards it); steer is searched
  progress: {manager: 0.0, steer: 1.0, speed: 0.0}

hydra:
  sweeper:
    params:
      reward.progress.steer: interval(0.0, 2.0)
