study: tune_maze3_switches_mdac
trial: 4
objective: 1.0
overrides:
- learner.gamma=0.9299656933377974
- learner.tau=0.0053385282088766394
- learner.lr_actor=0.0004144907046772433
- learner.lr_critic=0.00022611234894793125
- noise.sigma_init=0.7918616866414584
- noise.sigma_end=0.010204481074802808
- noise.anneal_frames=36710
- reward.arrival=0.645238071539985
- worker.preactivation_l2=0.0020240286281332813
- reward.progress.manager=0.5065832050795642
- reward.progress.steer=0.9326215457126126
- reward.progress.speed=0.4888511840032055
