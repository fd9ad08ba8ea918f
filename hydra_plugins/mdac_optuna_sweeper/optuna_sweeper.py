"""The Sweeper Hydra finds (its scan imports this module): it loads Optuna only when a sweep
is made, so that train.py starts without the ``tune`` extra."""

# No ``from __future__ import annotations``: see config.py.
from typing import Any

from hydra.plugins.sweeper import Sweeper
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig


class OptunaSweeper(Sweeper):
    def __init__(self, **settings: Any) -> None:
        try:
            from hydra_plugins.mdac_optuna_sweeper._impl import OptunaSweeperImpl
        except ImportError as err:
            raise ImportError(
                f"hydra/sweeper=optuna needs Optuna ({err}): pip install -e '.[tune]'"
            ) from err
        self.sweeper = OptunaSweeperImpl(**settings)

    def setup(
        self,
        *,
        hydra_context: HydraContext,
        task_function: TaskFunction,
        config: DictConfig,
    ) -> None:
        self.sweeper.setup(hydra_context=hydra_context, task_function=task_function, config=config)

    def sweep(self, arguments: list[str]) -> Any | None:
        return self.sweeper.sweep(arguments)
