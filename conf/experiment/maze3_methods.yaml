# @package _global_
# Maze 3, ddpg vs double_ddpg vs mdac at v0 = 40, 3000 episodes of up to 800 steps (paper:
# ddpg never reaches the target, double_ddpg only a few times early, mdac stably from about
# episode 500, slowing to about 20-25 at turns). One job per method, 5 seeds in each:
#   python train.py -m +experiment=maze3_methods [hydra/launcher=joblib threads=1]
defaults:
  - override /maze: maze3

experiment: maze3_methods
seeds: 5

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      method: ddpg,double_ddpg,mdac
      speed: 40
