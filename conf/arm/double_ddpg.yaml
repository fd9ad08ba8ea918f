# @package _global_
# double_ddpg at the family's v0 (40): steering and speed every step.
defaults:
  - override /method: double_ddpg
