study: tune_corridor_double_ddpg
trial: 15
objective: 1.2117180820261853
overrides:
- learner.gamma=0.9392422304854828
- learner.tau=0.08145196406375589
- learner.lr_actor=0.00033099267466873354
- learner.lr_critic=0.0005780964489736047
- noise.sigma_init=0.6247694744642253
- noise.sigma_end=0.023565058806383873
- noise.anneal_frames=23946
- reward.progress.steer=0.5204531751760941
- reward.progress.speed=1.52216979846276
