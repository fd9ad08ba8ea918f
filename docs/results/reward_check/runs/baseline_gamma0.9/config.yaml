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
logger:
  backend: csv
seed: 0
seeds: 10
speed: 40
device: cpu
threads: 1
experiment: maze1_methods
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
  name: maze1
  walls:
  - - - 20.0
      - 20.0
    - - 60.0
      - 20.0
    - - 60.0
      - 160.0
    - - 300.0
      - 160.0
    - - 300.0
      - 200.0
    - - 20.0
      - 200.0
    - - 20.0
      - 20.0
  start:
  - 40.0
  - 40.0
  - 90.0
  target:
  - 260.0
  - 160.0
  - 300.0
  - 200.0
  settings:
    step_reward: 0.001
    collision_reward: -1.0
    success_divisor: 700.0
    max_steps: 1000
    v0: 40
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  source: /work/main/envs/layouts/maze1.yaml
  digest: 7098c1a4ff431ae2
code:
  commit: 523d011a5e5dbaa05fd97969e2117667f38c876d
  dirty: false
