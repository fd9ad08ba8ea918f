study: tune_maze3_switches_ddpg
trial: 0
objective: 0.0
overrides:
- learner.gamma=0.9521372828730958
- learner.tau=0.02693883019285411
- learner.lr_actor=0.0004815573400076282
- learner.lr_critic=0.000368882133219771
- noise.sigma_init=0.3965583595372333
- noise.sigma_end=0.06458941130666561
- noise.anneal_frames=55007
- reward.arrival=3.567092003128319
- worker.preactivation_l2=0.008459126528049376
- reward.progress.steer=0.7668830376515554
