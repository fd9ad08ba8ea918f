seed: 100
seeds: 3
speed: 40.0
device: cpu
threads: 1
experiment: tune_maze3_mdac
resume: true
maze:
  name: ${layout_name:${maze.layout},${maze.family}}
  layout: maze3
  episodes: 3000
  noise_anneal_episodes: 2400
  settings:
    step_reward: null
    collision_reward: null
    success_divisor: null
    max_steps: null
    pose_in_obs: null
    max_turn_deg: null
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
  episodes: 500
  frames: 40000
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
  gamma: 0.973180713102243
  tau: 0.012697578031803785
  lr_actor: 0.00010163490471740067
  lr_critic: 0.0007209398586388433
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
    manager: 0.3579488874148249
    steer: 1.354576958211855
    speed: 0.262881186127206
obs:
  target: false
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.6187844860026702
  sigma_end: 0.05536170880997526
  anneal_episodes: 486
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
validation:
  levels: 0
  mazes:
  - maze3
  speed_weight: 0.0
checkpoint:
  interval: 50
logger:
  backend: csv
  project: mdac
  mode: offline
  group: null
