# @package _global_
# The paper's setup: DDPG modules, the shared reward, the 25 rays only.
