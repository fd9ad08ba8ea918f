# @package _global_
# The other direction of docs/generalization.md: the same four contenders (conf/arm/)
# trained on the paper's maze1 and maze2 (the same observation: 25 rays, no pose), 5 seeds,
# 1000 episodes (the paper's budget), then evaluated on the corridor family's held-out
# levels at their own speed by the report. One job per maze x arm, resumable:
#   python train.py -m +experiment=generalization_paper threads=1 resume=true
experiment: generalization_paper
seeds: 5

hydra:
  sweep:
    dir: multirun/${experiment}
  sweeper:
    params:
      maze: maze1,maze2
      +arm: ddpg_30,double_ddpg,mdac,mdac_per_module
