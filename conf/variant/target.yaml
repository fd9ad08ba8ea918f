# @package _global_
# Navigation information: the target's bearing and distance in the observation.
obs:
  target: true
