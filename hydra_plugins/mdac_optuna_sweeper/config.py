"""The sweeper's settings, stored as ``hydra/sweeper=optuna``. Imports nothing of Optuna:
Hydra scans this package on every start, with or without the ``tune`` extra."""

# No ``from __future__ import annotations`` here: Hydra's plugin scan runs this module before
# it is in sys.modules, where a dataclass cannot resolve string annotations.
import dataclasses
from typing import Any

from hydra.core.config_store import ConfigStore


@dataclasses.dataclass
class OptunaSweeperConf:
    _target_: str = "hydra_plugins.mdac_optuna_sweeper.optuna_sweeper.OptunaSweeper"
    # The search space: key -> interval(a, b), tag(log, interval(a, b)), choice(...),
    # range(a, b[, step]); any other value is fixed for every trial (docs/tuning.md).
    params: dict[str, Any] | None = None
    n_trials: int = 20  # the study's size: trials are asked until it holds this many
    n_jobs: int = 1  # trials asked at a time, handed to the launcher as one batch
    direction: str = "maximize"
    study_name: str | None = None  # null: the sweep directory's name
    storage: str | None = None  # a database URL; null: sqlite:///<sweep dir>/study.db
    # The sampler: a class of optuna.samplers by name, the other keys its arguments
    # (+hydra.sweeper.sampler.n_startup_trials=5); by default TPE with a fixed seed.
    sampler: dict[str, Any] = dataclasses.field(
        default_factory=lambda: {"name": "TPESampler", "seed": 0}
    )
    objective: str = "validation.objective"  # the dotted key of a job's return value
    trial_subdir: str = "trial{number}"  # each trial's job directory in the sweep directory
    resume: str = "resume=true"  # the override a trial run again after a kill gets


ConfigStore.instance().store(
    group="hydra/sweeper", name="optuna", node=OptunaSweeperConf, provider="mdac"
)
