hydra:
  run:
    dir: outputs/${maze.name}${levels_tag:${maze.levels}}/${method.name}${variant_tag:${worker.name},${reward.name},${obs.target}}/v0_${speed_tag:${speed}}${overrides_tag:${hydra.job.override_dirname}}/${seed_tag:${seed},${seeds}}
  sweep:
    dir: multirun/${experiment}
    subdir: ${maze.name}${levels_tag:${maze.levels}}/${method.name}${variant_tag:${worker.name},${reward.name},${obs.target}}/v0_${speed_tag:${speed}}${overrides_tag:${hydra.job.override_dirname}}/${seed_tag:${seed},${seeds}}
  launcher:
    _target_: hydra_plugins.mdac_batched_launcher.batched_launcher.BatchedLauncher
    max_group: null
    inner: basic
    inner_params: {}
    compact_at: 0.5
  sweeper:
    _target_: hydra_plugins.mdac_optuna_sweeper.optuna_sweeper.OptunaSweeper
    params:
      learner.gamma: interval(0.9, 0.995)
      learner.tau: tag(log, interval(0.001, 0.1))
      learner.lr_actor: tag(log, interval(0.00003, 0.003))
      learner.lr_critic: tag(log, interval(0.00003, 0.003))
      noise.sigma_init: interval(0.1, 0.8)
      noise.sigma_end: interval(0.0, 0.1)
      noise.anneal_frames: interval(20000, 100000)
      reward.arrival: interval(0.0, 4.0)
      worker.preactivation_l2: tag(log, interval(0.0001, 0.01))
      reward.progress.steer: interval(0.0, 2.0)
    n_trials: 16
    n_jobs: 4
    direction: maximize
    study_name: ${experiment}
    storage: null
    sampler:
      name: TPESampler
      seed: 0
    objective: validation.objective
    trial_subdir: trial{number}
    resume: resume=true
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
    - hydra.mode=MULTIRUN
    task:
    - +experiment=tune_maze3_switches_ddpg
  job:
    name: train
    chdir: false
    override_dirname: ''
    id: ???
    num: ???
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys: ${dirname_excluded:}
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/sw3
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /work/sw3/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: ???
    choices:
      experiment: tune_maze3_switches_ddpg
      recipe: paper
      logger: csv
      reward: per_module
      worker: td3
      method: ddpg
      maze: maze3
      recipe_values@_global_: paper_ddpg
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: optuna
      hydra/launcher: batched
      hydra/output: default
  verbose: false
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
  gamma: 0.9
  tau: 0.1
  lr_actor: 0.0001
  lr_critic: 0.0001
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
  preactivation_l2: 0.0
reward:
  name: per_module
  progress:
    manager: 0.0
    steer: 1.0
    speed: 0.0
  arrival: 0.0
obs:
  target: false
  clock: true
network:
  hidden:
  - 100
  - 20
  activation: relu
noise:
  sigma_init: 0.5
  sigma_end: 0.0
  anneal_episodes: null
  anneal_frames: null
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
