# @package _global_
# Maze 2, double_ddpg vs mdac at v0 = 50, 1000 episodes (paper: mdac reaches the target far
# more often and more stably from about episode 600). One job per method, 10 seeds in each:
#   python train.py -m +experiment=maze2_methods [hydra/launcher=joblib threads=1]
defaults:
  - override /maze: maze2

experiment: maze2_methods
seeds: 10

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      method: double_ddpg,mdac
      speed: 50
