seed: 0
seeds: 5
speed: null
device: cpu
threads: 1
experiment: extensions
resume: true
maze:
  name: maze2
  layout: maze2
  episodes: 1000
  noise_anneal_episodes: 800
  settings:
    step_reward: null
    collision_reward: null
    success_divisor: null
    max_steps: null
    pose_in_obs: null
    max_turn_deg: null
method:
  name: double_ddpg
  modules:
  - steer
  - speed
  gate: always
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
  name: td3
  twin_critics: true
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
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
  anneal_episodes: null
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
