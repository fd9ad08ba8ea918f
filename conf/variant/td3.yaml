# @package _global_
# Stronger modules: every module a TD3 learner (conf/worker/td3.yaml).
defaults:
  - override /worker: td3
