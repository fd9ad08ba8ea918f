study: tune_maze3_double_ddpg
trial: 2
objective: 0.6666666666666666
overrides:
- learner.gamma=0.9739248913402359
- learner.tau=0.0549571618641162
- learner.lr_actor=0.002718679041378583
- learner.lr_critic=0.0011897025245313022
- noise.sigma_init=0.42303555357705236
- noise.sigma_end=0.07805291762864555
- noise.anneal_episodes=147
- reward.progress.steer=1.2798420426550476
- reward.progress.speed=0.2867065748180928
