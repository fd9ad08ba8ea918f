study: tune_corridor_double_ddpg
trial: 0
objective: 1.1906514359524996
overrides:
- learner.gamma=0.9521372828730958
- learner.tau=0.02693883019285411
- learner.lr_actor=0.0004815573400076282
- learner.lr_critic=0.000368882133219771
- noise.sigma_init=0.3965583595372333
- noise.sigma_end=0.06458941130666561
- noise.anneal_frames=31879
- reward.progress.steer=1.7835460015641595
- reward.progress.speed=1.9273255210020586
