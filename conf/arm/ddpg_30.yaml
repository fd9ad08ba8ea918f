# @package _global_
# ddpg, steering only, at a fixed speed below the sensing limit (34.9 at 5deg a step:
# docs/world-notes.md), the speed at which it learns maze 1 (docs/results/maze1_speeds).
defaults:
  - override /method: ddpg
speed: 30
