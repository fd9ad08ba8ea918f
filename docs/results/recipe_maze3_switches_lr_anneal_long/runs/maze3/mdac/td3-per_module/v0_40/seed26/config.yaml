seed: 26
seeds: 1
speed: 40.0
device: cpu
threads: 1
experiment: recipe_maze3_switches_lr_anneal_long
resume: false
maze:
  name: maze3
  layout: maze3
  episodes: 3000
  noise_anneal_episodes: 2400
  settings: {}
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
  episodes: 3000
  frames: 250000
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
  gamma: 0.9299656933377974
  tau: 0.0053385282088766394
  lr_actor: 0.0004144907046772433
  lr_critic: 0.00022611234894793125
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  lr_anneal_frames: 250000
  lr_end_scale: 0.0
  time_limit: terminal
worker:
  name: td3
  twin_critics: true
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  preactivation_l2: 0.0020240286281332813
reward:
  name: per_module
  progress:
    manager: 0.5065832050795642
    steer: 0.9326215457126126
    speed: 0.4888511840032055
  arrival: 0.645238071539985
obs:
  target: false
  clock: true
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.7918616866414584
  sigma_end: 0.010204481074802808
  anneal_episodes: 2400
  anneal_frames: 36710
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
  name: maze3
  walls:
  - - - 20.0
      - 20.0
    - - 150.0
      - 20.0
    - - 150.0
      - 30.0
    - - 170.0
      - 30.0
    - - 170.0
      - 20.0
    - - 460.0
      - 20.0
    - - 460.0
      - 180.0
    - - 150.0
      - 180.0
    - - 150.0
      - 170.0
    - - 130.0
      - 170.0
    - - 130.0
      - 180.0
    - - 60.0
      - 180.0
    - - 60.0
      - 260.0
    - - 200.0
      - 260.0
    - - 200.0
      - 270.0
    - - 220.0
      - 270.0
    - - 220.0
      - 260.0
    - - 460.0
      - 260.0
    - - 460.0
      - 300.0
    - - 340.0
      - 300.0
    - - 340.0
      - 290.0
    - - 320.0
      - 290.0
    - - 320.0
      - 300.0
    - - 20.0
      - 300.0
    - - 20.0
      - 140.0
    - - 250.0
      - 140.0
    - - 250.0
      - 150.0
    - - 270.0
      - 150.0
    - - 270.0
      - 140.0
    - - 420.0
      - 140.0
    - - 420.0
      - 60.0
    - - 320.0
      - 60.0
    - - 320.0
      - 50.0
    - - 300.0
      - 50.0
    - - 300.0
      - 60.0
    - - 20.0
      - 60.0
    - - 20.0
      - 20.0
  start:
  - 40.0
  - 40.0
  - 0.0
  target:
  - 420.0
  - 260.0
  - 460.0
  - 300.0
  settings:
    step_reward: 0.0002
    collision_reward: -4.0
    success_divisor: 800.0
    max_steps: 800
    v0: 40.0
    pose_in_obs: true
    max_turn_deg: 5.0
  world_size: 500.0
  turns:
    corners:
    - - 420.0
      - 60.0
    - - 420.0
      - 140.0
    - - 60.0
      - 180.0
    - - 60.0
      - 260.0
    tightest:
    - - 420.0
      - 60.0
    - - 420.0
      - 140.0
    - - 60.0
      - 180.0
    - - 60.0
      - 260.0
  source: /work/m3long/envs/layouts/maze3.yaml
  digest: dd7a17968caf240f
code:
  commit: 6881f74a56512f49c87ebd7fc6c0721bfbe72365
  dirty: false
history:
- commit: 6881f74a56512f49c87ebd7fc6c0721bfbe72365
  dirty: false
  started:
    episodes:
    - 0
    frames:
    - 0
  ended:
    episodes:
    - 623
    frames:
    - 250000
