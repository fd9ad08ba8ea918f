hydra:
  run:
    dir: outputs/${maze.name}/${method.name}/v0_${speed_tag:${speed}}/${seed_tag:${seed},${seeds}}
  sweep:
    dir: multirun/${experiment}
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
    - hydra.mode=MULTIRUN
    task:
    - maze=maze2
    - method=double_ddpg
    - +variant=target
    - +experiment=extensions
    - threads=1
    - resume=True
    - train.progress=False
  job:
    name: train
    chdir: false
    override_dirname: +experiment=extensions,+variant=target,maze=maze2,method=double_ddpg,resume=True,threads=1,train.progress=False
    id: '3'
    num: 3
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
    cwd: /root/mdac-ext
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /root/mdac-ext/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: /root/mdac-ext/multirun/extensions/maze2/double_ddpg/ddpg-shared-target_True/v0_default/seeds0-4
    choices:
      experiment: extensions
      variant: target
      logger: csv
      reward: shared
      worker: ddpg
      method: double_ddpg
      maze: maze2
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
