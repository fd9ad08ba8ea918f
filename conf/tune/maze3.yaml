# @package _global_
# A search on maze 3 (docs/tuning.md). Its objective is each trial's final greedy success on
# maze 3 (validation.mazes), mean over the search's own seeds 100-102: the results of the
# recipe it finds are reported on seeds 0-9, which no trial trains.
defaults:
  - override /maze: maze3

speed: 40           # the paper's v0 on maze 3, every method
seed: 100
seeds: 3
train:
  episodes: 500     # per seed and trial: a sixth of the paper's 3000 (docs/tuning.md)
  frames: 40000     # ... or 40,000 env steps, whichever ends first: a trial's cost bounded
validation:
  mazes: [maze3]

hydra:
  sweeper:
    params:
      noise.anneal_episodes: interval(100, 500)
