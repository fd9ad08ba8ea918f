# @package _global_
# Recipe search: ddpg (steering only, at a fixed speed) on corridor, the budget every method gets
# (docs/tuning.md).
#   python train.py -m +experiment=tune_corridor_ddpg
defaults:
  - /tune/search
  - /tune/corridor
  - /tune/modules/ddpg

experiment: tune_corridor_ddpg
speed: 30          # below the sensing limit, as conf/arm/ddpg_30.yaml
