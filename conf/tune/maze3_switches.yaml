# @package _global_
# A search on maze 3 with the recipe's switches (docs/tuning.md): the world, seeds and
# objective of conf/tune/maze3.yaml, the switches +experiment=recipe_maze3_preactivation
# turned on by hand fixed on (conf/tune/switches.yaml: the clock, the stored time limit),
# and their values (the arrival bonus, the pre-activation penalty, the noise's anneal in
# steps) searched beside the learner's. Its trials train as the recipe's results do, at most 3000 episodes or
# 100,000 env steps a seed: the first search's 40,000-step trials ended before the noise
# their best value annealed had (docs/recipe.md, "Why the greedy policies time out").
defaults:
  - /tune/switches
  - override /maze: maze3

speed: 40           # the paper's v0 on maze 3, every method
seed: 100
seeds: 3
train:
  episodes: 3000
  frames: 100000
validation:
  mazes: [maze3]

hydra:
  sweeper:
    params:
      noise.anneal_frames: interval(20000, 100000)
      reward.arrival: interval(0.0, 4.0)
      worker.preactivation_l2: tag(log, interval(0.0001, 0.01))
