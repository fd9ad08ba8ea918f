hydra:
  run:
    dir: outputs/${maze.name}${levels_tag:${maze.levels}}/${method.name}${variant_tag:${worker.name},${reward.name},${obs.target}}/v0_${speed_tag:${speed}}${overrides_tag:${hydra.job.override_dirname}}/${seed_tag:${seed},${seeds}}
  sweep:
    dir: multirun/${experiment}
    subdir: trial11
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
    - hydra.sweep.subdir=trial11
    task:
    - +experiment=tune_maze3_switches_ddpg
    - learner.gamma=0.9424769109686746
    - learner.tau=0.0492966429113595
    - learner.lr_actor=0.0007517610238948644
    - learner.lr_critic=0.00011803074719251266
    - noise.sigma_init=0.669658473791734
    - noise.sigma_end=0.039650574084698464
    - noise.anneal_frames=90489
    - reward.arrival=2.325091490543435
    - worker.preactivation_l2=0.005800570688908555
    - reward.progress.steer=1.3850631801555318
    - resume=true
  job:
    name: train
    chdir: false
    override_dirname: learner.gamma=0.9424769109686746,learner.lr_actor=0.0007517610238948644,learner.lr_critic=0.00011803074719251266,learner.tau=0.0492966429113595,noise.anneal_frames=90489,noise.sigma_end=0.039650574084698464,noise.sigma_init=0.669658473791734,reward.arrival=2.325091490543435,reward.progress.steer=1.3850631801555318,worker.preactivation_l2=0.005800570688908555
    id: train_3
    num: 3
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
