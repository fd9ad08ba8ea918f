maze:
  name: maze1
  layout: maze1
  episodes: 1000
  noise_anneal_episodes: 800
  settings:
    step_reward: 0
    collision_reward: null
    success_divisor: null
    max_steps: null
    pose_in_obs: null
    max_turn_deg: null
method:
  name: mdac
  modules:
  - manager
  - steer
  - speed
  gate: manager
logger:
  backend: csv
seed: 0
seeds: 5
speed: 40
device: cpu
threads: 1
experiment: null
resume: false
train:
  episodes: 1000
  frames: null
  num_envs: 1
  updates_per_step: 1
  compile_physics: true
  fused_update: true
  compile_update: true
  progress: false
learner:
  buffer_size: 1000
  batch_size: 16
  gamma: 0.9
  tau: 0.1
  lr_actor: 0.0001
  lr_critic: 0.0001
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.5
  sigma_end: 0.0
  anneal_episodes: 800
eval:
  interval: 10
  episodes: 1
checkpoint:
  interval: 50
world:
  name: maze1
  walls:
  - - - 20.0
      - 20.0
    - - 60.0
      - 20.0
    - - 60.0
      - 160.0
    - - 300.0
      - 160.0
    - - 300.0
      - 200.0
    - - 20.0
      - 200.0
    - - 20.0
      - 20.0
  start:
  - 40.0
  - 40.0
  - 90.0
  target:
  - 260.0
  - 160.0
  - 300.0
  - 200.0
  settings:
    step_reward: 0
    collision_reward: -1.0
    success_divisor: 700.0
    max_steps: 1000
    v0: 40
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  source: /work/main/envs/layouts/maze1.yaml
  digest: d5fee8fbe2ec0a55
code:
  commit: d54fd8a8acdccc245e6498ab038daf8093a36287
  dirty: false
