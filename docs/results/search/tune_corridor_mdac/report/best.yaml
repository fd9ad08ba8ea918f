study: tune_corridor_mdac
trial: 2
objective: 1.0312590939142343
overrides:
- learner.gamma=0.9929687425121125
- learner.tau=0.03965675081771011
- learner.lr_actor=0.0002512349060531042
- learner.lr_critic=0.0010918918070359166
- noise.sigma_init=0.18279209810825325
- noise.sigma_end=0.06399210213275239
- noise.anneal_frames=17167
- reward.progress.manager=1.8893378340991678
- reward.progress.steer=1.0436966435001434
- reward.progress.speed=0.8293238799810472
