# @package _global_
# mdac at the family's v0 (40), the paper's setup.
defaults:
  - override /method: mdac
