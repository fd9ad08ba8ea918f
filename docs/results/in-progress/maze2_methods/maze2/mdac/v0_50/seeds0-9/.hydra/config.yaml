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
  name: mdac
  modules:
  - manager
  - steer
  - speed
  gate: manager
logger:
  backend: csv
seed: 0
seeds: 10
speed: 50
device: cpu
threads: 1
experiment: maze2_methods
resume: true
train:
  episodes: ${maze.episodes}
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
network:
  hidden:
  - 100
  - 20
noise:
  sigma_init: 0.5
  sigma_end: 0.0
  anneal_episodes: ${maze.noise_anneal_episodes}
eval:
  interval: 10
  episodes: 1
checkpoint:
  interval: 50
