seed: 0
seeds: 1
speed: null
device: cpu
threads: 1
experiment: null
resume: false
maze:
  name: maze1
  layout: maze1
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
  name: mdac
  modules:
  - manager
  - steer
  - speed
  gate: manager
train:
  episodes: 3
  frames: null
  num_envs: 1
  updates_per_step: 1
  compile_physics: false
  fused_update: false
  compile_update: false
  progress: false
learner:
  buffer_size: 64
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
  - 8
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
  interval: 1
  episodes: 1
checkpoint:
  interval: 0
logger:
  backend: none
  project: mdac
  mode: offline
  group: null
