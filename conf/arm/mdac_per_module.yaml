# @package _global_
# mdac with the switch that helped most in docs/extensions.md: the speed worker's own reward
# (the shared one + its geodesic progress toward the target).
defaults:
  - override /method: mdac
  - override /reward: per_module
