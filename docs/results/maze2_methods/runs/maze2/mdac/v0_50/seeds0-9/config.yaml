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
network:
  hidden:
  - 100
  - 20
noise:
  sigma_init: 0.5
  sigma_end: 0.0
  anneal_episodes: 800
eval:
  interval: 10
  episodes: 1
checkpoint:
  interval: 50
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
    v0: 50
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  source: /work/main/envs/layouts/maze2.yaml
  digest: 5cd269ec5ea7eda1
code:
  commit: 523d011a5e5dbaa05fd97969e2117667f38c876d
  dirty: false
