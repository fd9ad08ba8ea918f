# @package _global_
# Generalization to unseen levels (docs/generalization.md): ddpg at 30, double_ddpg, mdac
# and mdac with the speed worker's own reward (conf/arm/), each trained on N levels of the
# corridor family, N in {10, 100, 1000, infinite}, then evaluated on 100 held-out levels
# (python -m mdac.evaluate RUN --levels train test). One job per N x arm, 5 seeds batched,
# resumable; levels 100 and infinite first:
#   python train.py -m +experiment=generalization threads=1 resume=true
defaults:
  - override /maze: corridor

experiment: generalization
seeds: 5

train:
  episodes: 1500
noise:
  anneal_episodes: 1200  # 80% of the budget, as the paper's presets

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      maze.levels: 100,infinite,10,1000
      +arm: ddpg_30,double_ddpg,mdac,mdac_per_module
