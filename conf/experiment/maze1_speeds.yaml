# @package _global_
# Maze 1, ddpg at fixed speeds, 1000 episodes (paper: learns at the lower speeds, fails at
# 37 and above). One job per speed, its 10 seeds batched in it:
#   python train.py -m +experiment=maze1_speeds [hydra/launcher=joblib threads=1]
#   python -m mdac.report multirun/maze1_speeds
defaults:
  - override /maze: maze1
  - override /method: ddpg

experiment: maze1_speeds
seeds: 10

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      speed: 20,25,30,37,40
