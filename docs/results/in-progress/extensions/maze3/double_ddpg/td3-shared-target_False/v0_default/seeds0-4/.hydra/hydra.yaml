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
    - maze=maze3
    - method=double_ddpg
    - +variant=td3
    - +experiment=extensions
    - threads=1
    - resume=True
    - train.progress=False
  job:
    name: train
    chdir: false
    override_dirname: +experiment=extensions,+variant=td3,maze=maze3,method=double_ddpg,resume=True,threads=1,train.progress=False
    id: '1'
    num: 1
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
    output_dir: /root/mdac-ext/multirun/extensions/maze3/double_ddpg/td3-shared-target_False/v0_default/seeds0-4
    choices:
      experiment: extensions
      variant: td3
      logger: csv
      reward: shared
      worker: td3
      method: double_ddpg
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
