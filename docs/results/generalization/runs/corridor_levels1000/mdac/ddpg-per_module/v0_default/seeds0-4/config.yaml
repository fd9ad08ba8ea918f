seed: 0
seeds: 5
speed: null
device: cpu
threads: 1
experiment: generalization
resume: true
maze:
  name: corridor
  layout: null
  episodes: 2000
  noise_anneal_episodes: 1600
  settings: {}
  family: corridor
  levels: 1000
  family_parameters: {}
method:
  name: mdac
  modules:
  - manager
  - steer
  - speed
  gate: manager
train:
  episodes: 1500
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
  name: per_module
  progress:
    manager: 0.0
    steer: 0.0
    speed: 1.0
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
  anneal_episodes: 1200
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
  name: corridor
  family:
    turns:
    - 2
    - 4
    angle_deg:
    - 30.0
    - 120.0
    width:
    - 35.0
    - 60.0
    straight:
    - 70.0
    - 190.0
    obstacle_rate: 0.3
    room_widening: 30.0
    block: 20.0
    room_length: 100.0
    gap: 15.0
    margin: 10.0
    world_size: 500.0
    settings:
      step_reward: 0.001
      collision_reward: -1.0
      success_divisor: 700.0
      max_steps: 1000
      v0: 40.0
      pose_in_obs: false
      max_turn_deg: 5.0
  levels:
    start: 0
    count: 1000
  settings:
    step_reward: 0.001
    collision_reward: -1.0
    success_divisor: 700.0
    max_steps: 1000
    v0: 40.0
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  generator_version: 1
  digest: 00d03102c9560f96
  source: corridor family
code:
  commit: e8f46e0b2897761ec7d88d2330ab339e34c854ed
  dirty: false
history:
- commit: b8c8161f9d91d8fa8b02802e0267f078b39ffb0d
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
    - 575
    - 540
    - 556
    - 554
    - 525
    frames:
    - 40995
    - 40995
    - 40995
    - 40995
    - 40995
- commit: e8f46e0b2897761ec7d88d2330ab339e34c854ed
  dirty: false
  started:
    episodes:
    - 575
    - 540
    - 556
    - 554
    - 525
    frames:
    - 40995
    - 40995
    - 40995
    - 40995
    - 40995
  ended:
    episodes:
    - 1500
    - 1500
    - 1500
    - 1500
    - 1500
    frames:
    - 129780
    - 116960
    - 118280
    - 124039
    - 148253
