maze:
  name: maze3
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
method:
  name: double_ddpg
  modules:
  - steer
  - speed
  gate: always
logger:
  backend: csv
seed: 0
seeds: 5
speed: 40
device: cpu
threads: 1
experiment: maze3_methods
resume: true
train:
  episodes: 3000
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
  anneal_episodes: 2400
eval:
  interval: 10
  episodes: 1
checkpoint:
  interval: 50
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
    v0: 40
    pose_in_obs: true
    max_turn_deg: 5.0
  world_size: 500.0
  source: /work/main/envs/layouts/maze3.yaml
  digest: dd7a17968caf240f
code:
  commit: 523d011a5e5dbaa05fd97969e2117667f38c876d
  dirty: false
