seed: 100
seeds: 3
speed: 40.0
device: cpu
threads: 1
experiment: tune_maze3_switches_ddpg
resume: false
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
  name: ddpg
  modules:
  - steer
  gate: none
train:
  episodes: 3000
  frames: 100000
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
  gamma: 0.9151021104463244
  tau: 0.001662456469364364
  lr_actor: 0.0006162833485885782
  lr_critic: 5.668748081407799e-05
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  time_limit: terminal
worker:
  name: td3
  twin_critics: true
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  preactivation_l2: 0.004741216804249708
reward:
  name: per_module
  progress:
    manager: 0.0
    steer: 0.19219681578792613
    speed: 0.0
  arrival: 0.3884051031722451
obs:
  target: false
  clock: true
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.23760765317603746
  sigma_end: 0.036872517066096414
  anneal_episodes: null
  anneal_frames: 85680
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
