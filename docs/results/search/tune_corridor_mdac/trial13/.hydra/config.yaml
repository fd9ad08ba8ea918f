seed: 100
seeds: 3
speed: null
device: cpu
threads: 1
experiment: tune_corridor_mdac
resume: false
maze:
  name: corridor
  layout: null
  episodes: 2000
  noise_anneal_episodes: 1600
  settings:
    step_reward: null
    collision_reward: null
    success_divisor: null
    max_steps: null
    pose_in_obs: null
    max_turn_deg: null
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
  gamma: 0.9329468871451659
  tau: 0.003821348352727194
  lr_actor: 0.000492723772327414
  lr_critic: 0.0005481289140893777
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
    manager: 0.8537728029086097
    steer: 0.599448661159215
    speed: 1.7092800074031642
  arrival: 0.0
obs:
  target: false
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.24003581258665518
  sigma_end: 0.03704800882078689
  anneal_episodes: null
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
