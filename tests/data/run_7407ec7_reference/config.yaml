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
  settings: {}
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
  anneal_episodes: 800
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
    v0: 40.0
    pose_in_obs: false
    max_turn_deg: 5.0
  world_size: 500.0
  source: /tmp/base/envs/layouts/maze1.yaml
  digest: 7098c1a4ff431ae2
code:
  commit: 7407ec7f7d6c2121368bec527da85f4f77990db5
  dirty: false
