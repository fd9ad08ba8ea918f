# @package _global_
# The keys that change a tensor's shape, as every recipe search fixes them and every recipe
# it finds keeps them (docs/tuning.md, docs/recipe.md): so that a batch of trials differs only
# in values and trains as one stacked process (mdac.config.members). The field's off-policy
# defaults where they fit the world (batch 128, replay 1e5, TD3 modules) and the first
# setting that learned maze 3 here (../shared/notes: the paper's widths).
defaults:
  - override /worker: td3

train:
  updates_per_step: 1
learner:
  buffer_size: 100000
  batch_size: 128
network:
  hidden: [100, 20]
obs:
  target: false
