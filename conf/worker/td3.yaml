# Every module a TD3 learner (Fujimoto et al. 2018, the authors' values): twin critics,
# target policy smoothing (std 0.2 clipped to 0.5, in the [-1, 1] action units) and the
# actor and targets updated every second critic step. Networks, learning rates, memories
# and exploration stay the paper's.
name: td3
twin_critics: true
policy_noise: 0.2
noise_clip: 0.5
policy_delay: 2
preactivation_l2: 0.0
