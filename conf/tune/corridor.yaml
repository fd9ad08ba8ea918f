# @package _global_
# A search on the corridor family (docs/tuning.md): trained on infinite levels (seeds below
# 1,000,000), measured on 100 validation levels (seeds 2,000,000-2,000,099): neither a
# training nor a test level (1,000,000 on), on which the recipe's results are reported.
# The objective rewards arriving fast a little: success + 0.25 x success x speed / v0.
defaults:
  - override /maze: corridor

seed: 100
seeds: 3
maze:
  levels: infinite
train:
  episodes: 1500    # per seed and trial, as conf/experiment/generalization.yaml
  frames: 60000     # ... or 60,000 env steps, whichever ends first: a batch about 20 minutes
validation:
  levels: 100
  speed_weight: 0.25

hydra:
  sweeper:
    params:
      # in steps, so that every trial's noise can finish annealing within its step cap
      noise.anneal_frames: interval(10000, 60000)
