seed: 2
seeds: 1
speed: null
device: cpu
threads: 1
experiment: recipe_corridor_long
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
  name: mdac
  modules:
  - manager
  - steer
  - speed
  gate: manager
train:
  episodes: 1500
  frames: 300000
  num_envs: 1
  updates_per_step: 1
  compile_physics: true
  stacked: true
  fused_update: null
  compile_update: true
  progress: true
learner:
  buffer_size: 100000
  batch_size: 128
  gamma: 0.9329468871451659
  tau: 0.003821348352727194
  lr_actor: 0.000492723772327414
  lr_critic: 0.0005481289140893777
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  lr_anneal_frames: null
  lr_end_scale: 0.0
  time_limit: bootstrap
worker:
  name: td3
  twin_critics: true
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  preactivation_l2: 0.0
reward:
  name: per_module
  progress:
    manager: 0.8537728029086097
    steer: 0.599448661159215
    speed: 1.7092800074031642
  arrival: 0.0
obs:
  target: false
  clock: false
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.24003581258665518
  sigma_end: 0.03704800882078689
  anneal_episodes: 1600
  anneal_frames: 35893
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
  levels: 0
  mazes: []
  speed_weight: 0.0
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
    v0: 40.0
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  generator_version: 1
  digest: a5fc2541f12b2347
  source: corridor family
code:
  commit: 725995fd549610692cc156ca1febb7226c3c4b12
  dirty: false
history:
- commit: 725995fd549610692cc156ca1febb7226c3c4b12
  dirty: false
  started:
    episodes:
    - 0
    frames:
    - 0
  ended:
    episodes:
    - 1500
    frames:
    - 157843
