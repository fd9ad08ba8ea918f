# Every module a DDPG learner (the paper): one critic, no target smoothing, no delay.
name: ddpg
twin_critics: false
policy_noise: 0.0
noise_clip: 0.5
policy_delay: 1
preactivation_l2: 0.0
