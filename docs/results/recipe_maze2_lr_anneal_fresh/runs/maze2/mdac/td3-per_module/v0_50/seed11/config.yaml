seed: 11
seeds: 1
speed: 50.0
device: cpu
threads: 1
experiment: recipe_maze2_lr_anneal_fresh
resume: false
maze:
  name: maze2
  layout: maze2
  episodes: 1000
  noise_anneal_episodes: 800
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
  episodes: 1000
  frames: 100000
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
  gamma: 0.9918678347062992
  tau: 0.012429810235032868
  lr_actor: 0.0026453916272095607
  lr_critic: 0.0008067765048083088
  adam_betas:
  - 0.9
  - 0.999
  adam_eps: 1.0e-08
  lr_anneal_frames: 100000
  lr_end_scale: 0.0
  time_limit: terminal
worker:
  name: td3
  twin_critics: true
  policy_noise: 0.2
  noise_clip: 0.5
  policy_delay: 2
  preactivation_l2: 0.001
reward:
  name: per_module
  progress:
    manager: 0.012460510409179726
    steer: 0.5059647247668879
    speed: 0.8695830648088916
  arrival: 2.0
obs:
  target: false
  clock: true
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.5884101772180896
  sigma_end: 0.02160894955803764
  anneal_episodes: 491
  anneal_frames: 80000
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
  name: maze2
  walls:
  - - - 20.0
      - 20.0
    - - 260.0
      - 20.0
    - - 310.0
      - 70.0
    - - 310.0
      - 260.0
    - - 270.0
      - 320.0
    - - 20.0
      - 320.0
    - - 20.0
      - 140.0
    - - 55.0
      - 140.0
    - - 55.0
      - 285.0
    - - 250.0
      - 285.0
    - - 260.0
      - 255.0
    - - 260.0
      - 90.0
    - - 240.0
      - 70.0
    - - 20.0
      - 70.0
    - - 20.0
      - 20.0
  start:
  - 45.0
  - 45.0
  - 0.0
  target:
  - 20.0
  - 140.0
  - 55.0
  - 180.0
  settings:
    step_reward: 0.0001
    collision_reward: -1.0
    success_divisor: 600.0
    max_steps: 1000
    v0: 50.0
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  turns:
    corners:
    - - 250.0
      - 80.0
    - - 260.0
      - 255.0
    - - 250.0
      - 285.0
    - - 55.0
      - 285.0
    tightest:
    - - 55.0
      - 285.0
  source: /work/m2fresh/envs/layouts/maze2.yaml
  digest: 5cd269ec5ea7eda1
code:
  commit: c0d6373b97ea1b73b5a7de09783eec47e20563c8
  dirty: false
history:
- commit: c0d6373b97ea1b73b5a7de09783eec47e20563c8
  dirty: false
  started:
    episodes:
    - 0
    frames:
    - 0
  ended:
    episodes:
    - 595
    frames:
    - 100000
