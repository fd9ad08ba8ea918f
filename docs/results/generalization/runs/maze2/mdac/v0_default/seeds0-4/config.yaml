seed: 0
seeds: 5
speed: null
device: cpu
threads: 1
experiment: generalization_paper
resume: true
maze:
  name: maze2
  layout: maze2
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
  name: maze2
  walls:
  - - - 20.0
      - 20.0
    - - 260.0
      - 20.0
    - - 310.0
      - 70.0
    - - 310.0
      - 260.0
    - - 270.0
      - 320.0
    - - 20.0
      - 320.0
    - - 20.0
      - 140.0
    - - 55.0
      - 140.0
    - - 55.0
      - 285.0
    - - 250.0
      - 285.0
    - - 260.0
      - 255.0
    - - 260.0
      - 90.0
    - - 240.0
      - 70.0
    - - 20.0
      - 70.0
    - - 20.0
      - 20.0
  start:
  - 45.0
  - 45.0
  - 0.0
  target:
  - 20.0
  - 140.0
  - 55.0
  - 180.0
  settings:
    step_reward: 0.0001
    collision_reward: -1.0
    success_divisor: 600.0
    max_steps: 1000
    v0: 50.0
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  turns:
    corners:
    - - 250.0
      - 80.0
    - - 260.0
      - 255.0
    - - 250.0
      - 285.0
    - - 55.0
      - 285.0
    tightest:
    - - 55.0
      - 285.0
  source: /tmp/sweep2/envs/layouts/maze2.yaml
  digest: 5cd269ec5ea7eda1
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
    - 227292
    - 194401
    - 213458
    - 247711
    - 196165
