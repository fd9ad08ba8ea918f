"""The run config's schema: every key, its type, its default and its one-line help, once.

These dataclasses mirror ``conf/`` and are what Hydra checks it against
(``mdac.composition`` stores ``RunConfig`` in the ConfigStore as ``run_schema``): a value of
the wrong type fails at composition, naming its key (``full_key: train.frames``).
``RunConfig.check`` then refuses bad ranges and combinations, again by key. The defaults are
the default run (mdac on maze1 with the paper's settings); the group options (``conf/maze``,
``conf/method``, ``conf/logger``) fill their sections. Without Hydra (tests, scripts,
evaluation) a config is ``RunConfig(...)`` or ``make_config("method=ddpg",
"train.episodes=3")``; ``mdac.composition.compose`` is what ``train.py`` composes, without a
command line.

A field marked ``identity`` is part of what a run *is*: a resumed run must share it with the
run that wrote the checkpoint (``identity_keys``). Everything that shapes the trajectory so
far is (the world, method, network, learner, worker, reward, observation, exploration noise,
update ratio, update path, robots, seeds); only budgets (episodes, frames) and intervals
(evaluation, checkpoints), and how the run is executed (device, threads, compilation,
progress bar, logger), may change (``free_keys``): they do not name a run's directory
either (``mdac.composition``).
"""

from mdac.config.run_config import (
    RunConfig,
    config_from_dict,
    free_keys,
    identity_keys,
    make_config,
    mapping_keys,
    omegaconf_message,
    put,
    select,
)
from mdac.config.sections import (
    ACTIVATIONS,
    ALGORITHM_DIR,
    LOGGER_BACKENDS,
    RENAMED_KEYS,
    REWARDS,
    WANDB_MODES,
    AlgorithmConfig,
    CheckpointConfig,
    ConfigError,
    EvalConfig,
    LearnerConfig,
    LoggerConfig,
    MazeConfig,
    ModuleNoise,
    ModuleWeights,
    NetworkConfig,
    NoiseConfig,
    ObsConfig,
    PerModuleNoise,
    RewardConfig,
    TrainConfig,
    ValidationConfig,
    algorithm_names,
    missing_backend,
)

__all__ = [
    "ACTIVATIONS",
    "LOGGER_BACKENDS",
    "RENAMED_KEYS",
    "REWARDS",
    "WANDB_MODES",
    "ALGORITHM_DIR",
    "CheckpointConfig",
    "ConfigError",
    "EvalConfig",
    "LearnerConfig",
    "LoggerConfig",
    "MazeConfig",
    "ModuleNoise",
    "ModuleWeights",
    "NetworkConfig",
    "NoiseConfig",
    "ObsConfig",
    "PerModuleNoise",
    "RewardConfig",
    "RunConfig",
    "TrainConfig",
    "ValidationConfig",
    "AlgorithmConfig",
    "config_from_dict",
    "free_keys",
    "identity_keys",
    "make_config",
    "mapping_keys",
    "omegaconf_message",
    "put",
    "select",
    "algorithm_names",
    "missing_backend",
]
