# python train.py [maze=maze1|maze2|maze3] [method=mdac|ddpg|double_ddpg] [speed=40] [seed=0]
#
# Every key, its type, its default and a one-line help are declared once, in the schema
# mdac/config/ (RunConfig), which this file is composed onto: override any of them on the
# command line (train.episodes=50, learner.gamma=0.99, network.activation=tanh, ...); a value
# of the wrong type fails naming its key. `python train.py --cfg job` prints the whole
# composed config. The groups below fill the maze, the method, every module's learning algorithm
# (worker=ddpg|td3), the reward (reward=shared|per_module), the logger and the training
# recipe (recipe=paper: the paper's settings; recipe=<name>: one a search found, with each
# method's own values from recipe_values/<name>_<method>.yaml).
defaults:
  - run_schema
  - maze: maze1
  - method: mdac
  - worker: ddpg
  - reward: shared
  - logger: csv
  - recipe: paper
  - recipe_values@_global_: ${recipe}_${method}
  - _self_

# A run's directory names its maze, method, variant, speed and seed; a run that sets any other
# key that changes what it is (learner.gamma=0.99, maze.settings.step_reward=0, ...) gets one
# more folder before the seed's, named by those overrides (Hydra's override_dirname, without
# the keys mdac.composition.dirname_excluded lists: docs/sweeps.md).
hydra:
  run:
    dir: outputs/${maze.name}${levels_tag:${maze.levels}}/${method.name}${variant_tag:${worker.name},${reward.name},${obs.target}}/v0_${speed_tag:${speed}}${overrides_tag:${hydra.job.override_dirname}}/${seed_tag:${seed},${seeds}}
  sweep:
    dir: multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${maze.name}${levels_tag:${maze.levels}}/${method.name}${variant_tag:${worker.name},${reward.name},${obs.target}}/v0_${speed_tag:${speed}}${overrides_tag:${hydra.job.override_dirname}}/${seed_tag:${seed},${seeds}}
  job:
    chdir: false     # never change the working directory: outputs go to the run dir
    config:
      override_dirname:
        exclude_keys: ${dirname_excluded:}
  output_subdir: null  # train.py writes .hydra/ itself, once the run's settings are accepted
