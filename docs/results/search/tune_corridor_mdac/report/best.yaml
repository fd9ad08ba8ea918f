study: tune_corridor_mdac
trial: 13
objective: 1.1425154591647442
overrides:
- learner.gamma=0.9329468871451659
- learner.tau=0.003821348352727194
- learner.lr_actor=0.000492723772327414
- learner.lr_critic=0.0005481289140893777
- noise.sigma_init=0.24003581258665518
- noise.sigma_end=0.03704800882078689
- noise.anneal_frames=35893
- reward.progress.manager=0.8537728029086097
- reward.progress.steer=0.599448661159215
- reward.progress.speed=1.7092800074031642
