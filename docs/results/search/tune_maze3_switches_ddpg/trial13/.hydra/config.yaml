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
  gamma: 0.9564883421481483
  tau: 0.010033251549914579
  lr_actor: 0.0003699984850963712
  lr_critic: 0.0003419731577931134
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
  preactivation_l2: 0.006198880349529972
reward:
  name: per_module
  progress:
    manager: 0.0
    steer: 1.3138375017682058
    speed: 0.0
  arrival: 3.210621787871606
obs:
  target: false
  clock: true
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.46307245299312094
  sigma_end: 0.018054088003891414
  anneal_episodes: null
  anneal_frames: 22274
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
