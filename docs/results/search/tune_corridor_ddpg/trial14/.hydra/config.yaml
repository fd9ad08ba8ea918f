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
  gamma: 0.9175011071423593
  tau: 0.0027786304623730685
  lr_actor: 0.001490289964805098
  lr_critic: 0.0023637555282727683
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
    steer: 1.4208987304184413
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
  sigma_init: 0.7560560837069492
  sigma_end: 0.09818849202786335
  anneal_episodes: null
  anneal_frames: 27124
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
