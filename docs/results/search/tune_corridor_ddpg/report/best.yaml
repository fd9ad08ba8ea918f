study: tune_corridor_ddpg
trial: 2
objective: 1.0833333333333333
overrides:
- learner.gamma=0.901920747756831
- learner.tau=0.04626362841475587
- learner.lr_actor=0.0010800273578734814
- learner.lr_critic=0.0016487148559234843
- noise.sigma_init=0.7850328395629348
- noise.sigma_end=0.07991585642167237
- noise.anneal_frames=33074
- reward.progress.steer=1.561058352572911
