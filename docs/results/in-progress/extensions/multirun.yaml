hydra:
  run:
    dir: outputs/${maze.name}/${method.name}${variant_tag:${worker.name},${reward.name},${obs.target}}/v0_${speed_tag:${speed}}/${seed_tag:${seed},${seeds}}
  sweep:
    dir: /root/mdac-ext/multirun/extensions
    subdir: ${maze.name}/${method.name}/${worker.name}-${reward.name}-target_${obs.target}/v0_${speed_tag:${speed}}/${seed_tag:${seed},${seeds}}
  launcher:
    _target_: hydra._internal.core_plugins.basic_launcher.BasicLauncher
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params:
      maze: maze2,maze3
      method: double_ddpg,mdac
      +variant: paper,td3,per_module,target
  help:
    app_name: ${hydra.job.name}
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: '${hydra.help.header}

      == Configuration groups ==

      Compose your configuration from those groups (group=option)


      $APP_CONFIG_GROUPS


      == Config ==

      Override anything in the config (foo.bar=value)


      $CONFIG


      ${hydra.help.footer}

      '
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
      file:
        class: logging.FileHandler
        formatter: simple
        filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    root:
      level: INFO
      handlers:
      - console
      - file
    disable_existing_loggers: false
  env: {}
  mode: MULTIRUN
  searchpath: []
  callbacks: {}
  output_subdir: null
  overrides:
    hydra:
    - hydra.sweep.dir=/root/mdac-ext/multirun/extensions
    - hydra.mode=MULTIRUN
    task:
    - +experiment=extensions
    - maze=maze3
    - threads=1
    - resume=true
    - train.progress=false
  job:
    name: train
    chdir: false
    override_dirname: +experiment=extensions,maze=maze3,resume=true,threads=1,train.progress=false
    id: ???
    num: ???
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys: []
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /root/mdac-ext3
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /root/mdac-ext3/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: ???
    choices:
      experiment: extensions
      logger: csv
      reward: shared
      worker: ddpg
      method: mdac
      maze: maze3
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: basic
      hydra/output: default
  verbose: false
seed: 0
seeds: 5
speed: null
device: cpu
threads: 1
experiment: extensions
resume: true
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
  name: mdac
  modules:
  - manager
  - steer
  - speed
  gate: manager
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
  - 100
  - 20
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
  interval: 10
  episodes: 1
checkpoint:
  interval: 50
logger:
  backend: csv
  project: mdac
  mode: offline
  group: null
