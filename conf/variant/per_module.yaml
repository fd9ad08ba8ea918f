# @package _global_
# Modules with their own rewards: the speed worker also earns geodesic progress
# (conf/reward/per_module.yaml).
defaults:
  - override /reward: per_module
