study: tune_corridor_mdac
trial: 10
objective: 1.1195381832484017
overrides:
- learner.gamma=0.9643925709956419
- learner.tau=0.0034674958213764535
- learner.lr_actor=0.000886154197486846
- learner.lr_critic=0.002520567574032668
- noise.sigma_init=0.27412720046397065
- noise.sigma_end=0.057615733441783695
- noise.anneal_frames=39602
- reward.progress.manager=1.1445038115817467
- reward.progress.steer=0.4461632652812366
- reward.progress.speed=1.90549802303397
