seed: 100
seeds: 3
speed: 30.0
device: cpu
threads: 1
experiment: tune_corridor_ddpg
resume: false
maze:
  name: corridor
  layout: null
  episodes: 2000
  noise_anneal_episodes: 1600
  settings: {}
  family: corridor
  levels: infinite
  family_parameters: {}
method:
  name: ddpg
  modules:
  - steer
  gate: none
train:
  episodes: 1500
  frames: 60000
  num_envs: 1
  updates_per_step: 1
  compile_physics: true
  stacked: true
  fused_update: null
  compile_update: true
  progress: false
learner:
  buffer_size: 100000
  batch_size: 128
  gamma: 0.9341532505545097
  tau: 0.007482796037620797
  lr_actor: 0.0007453901450694715
  lr_critic: 3.9588787255266586e-05
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
worker:
  name: td3
  twin_critics: true
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
reward:
  name: per_module
  progress:
    manager: 0.0
    steer: 0.2578525953097066
    speed: 0.0
  arrival: 0.0
obs:
  target: false
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.5667367008119675
  sigma_end: 0.06706378696181595
  anneal_episodes: 1600
  anneal_frames: 20519
  per_module:
    manager:
      sigma_init: null
      sigma_end: null
      anneal_episodes: null
      anneal_frames: null
    steer:
      sigma_init: null
      sigma_end: null
      anneal_episodes: null
      anneal_frames: null
    speed:
      sigma_init: null
      sigma_end: null
      anneal_episodes: null
      anneal_frames: null
eval:
  interval: 10
  episodes: 1
validation:
  levels: 100
  mazes: []
  speed_weight: 0.25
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
    count: infinite
  settings:
    step_reward: 0.001
    collision_reward: -1.0
    success_divisor: 700.0
    max_steps: 1000
    v0: 30.0
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  generator_version: 1
  digest: 29d46051f8b46998
  source: corridor family
code:
  commit: 94489b47830068cc90d47a2b79a9c564e3980656
  dirty: false
history:
- commit: 94489b47830068cc90d47a2b79a9c564e3980656
  dirty: false
  started:
    episodes:
    - 0
    - 0
    - 0
    frames:
    - 0
    - 0
    - 0
  ended:
    episodes:
    - 845
    - 774
    - 719
    frames:
    - 60000
    - 60000
    - 60000
