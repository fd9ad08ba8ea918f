study: tune_maze3_mdac
trial: 4
objective: 0.6666666666666666
overrides:
- learner.gamma=0.9918678347062992
- learner.tau=0.012429810235032868
- learner.lr_actor=0.0026453916272095607
- learner.lr_critic=0.0008067765048083088
- noise.sigma_init=0.5884101772180896
- noise.sigma_end=0.02160894955803764
- noise.anneal_episodes=491
- reward.progress.manager=0.012460510409179726
- reward.progress.steer=0.5059647247668879
- reward.progress.speed=0.8695830648088916
