# @package _global_
# Maze 1, double_ddpg vs mdac at v0 = 40 and 60 (rate 0.4..1.4 of v0), 1000 episodes (paper:
# mdac converges in about 600-700 episodes and stays stable; double_ddpg converges later at
# 40, about 800, and not at 60). One job per method x speed, its 10 seeds batched in it:
#   python train.py -m +experiment=maze1_methods [hydra/launcher=joblib threads=1]
defaults:
  - override /maze: maze1

experiment: maze1_methods
seeds: 10

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      method: double_ddpg,mdac
      speed: 40,60
