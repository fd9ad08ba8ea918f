seed: 0
seeds: 5
speed: null
device: cpu
threads: 1
experiment: generalization_paper
resume: true
maze:
  name: maze1
  layout: maze1
  episodes: 1000
  noise_anneal_episodes: 800
  settings: {}
  family: null
  levels: null
  family_parameters: {}
method:
  name: mdac
  modules:
  - manager
  - steer
  - speed
  gate: manager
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
worker:
  name: ddpg
  twin_critics: false
  policy_noise: 0.0
  noise_clip: 0.5
  policy_delay: 1
reward:
  name: shared
  progress:
    manager: 0.0
    steer: 0.0
    speed: 0.0
obs:
  target: false
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.5
  sigma_end: 0.0
  anneal_episodes: 800
  per_module:
    manager:
      sigma_init: null
      sigma_end: null
      anneal_episodes: null
    steer:
      sigma_init: null
      sigma_end: null
      anneal_episodes: null
    speed:
      sigma_init: null
      sigma_end: null
      anneal_episodes: null
eval:
  interval: 10
  episodes: 1
checkpoint:
  interval: 50
logger:
  backend: csv
  project: mdac
  mode: offline
  group: null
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
    step_reward: 0.001
    collision_reward: -1.0
    success_divisor: 700.0
    max_steps: 1000
    v0: 40.0
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  turns:
    corners:
    - - 60.0
      - 160.0
    tightest:
    - - 60.0
      - 160.0
  source: /tmp/sweep2/envs/layouts/maze1.yaml
  digest: 7098c1a4ff431ae2
code:
  commit: e8f46e0b2897761ec7d88d2330ab339e34c854ed
  dirty: false
history:
- commit: e8f46e0b2897761ec7d88d2330ab339e34c854ed
  dirty: false
  started:
    episodes:
    - 0
    - 0
    - 0
    - 0
    - 0
    frames:
    - 0
    - 0
    - 0
    - 0
    - 0
  ended:
    episodes:
    - 1000
    - 1000
    - 1000
    - 1000
    - 1000
    frames:
    - 127765
    - 122892
    - 179140
    - 105929
    - 107337
