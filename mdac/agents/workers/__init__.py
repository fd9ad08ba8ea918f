"""The worker algorithms every module learns with, one file each: its TorchRL loss (the
reference path, and the stacked path's oracle) beside its functional loss (the stacked
path), so the two cannot drift apart unseen (a test pins them equal). A new algorithm is a
new file here, with ``VALUE_LOSS``, ``reference_loss`` and ``functional_loss`` as
``ddpg.py`` has them, and a ``conf/worker/<name>.yaml`` that selects it by name.

DDPG is TD3 with its tricks off (as in Stable-Baselines3): ``worker=td3`` switches them on,
each a ``WorkerConfig`` key of its own; the update delay belongs to the update step.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from mdac.config import WorkerConfig


def algorithm(worker: WorkerConfig) -> ModuleType:
    """The module ``mdac.agents.workers.<worker.name>``: its losses."""
    return importlib.import_module(f"{__name__}.{worker.name}")
