"""The learning algorithms every module (manager and workers alike) learns with, one file
each: its TorchRL loss (the reference path, and the stacked path's oracle) beside its
functional loss (the stacked path), so the two cannot drift apart unseen (a test pins them
equal). A new algorithm is a new file here, with ``VALUE_LOSS``, ``reference_loss`` and
``functional_loss`` as ``ddpg.py`` has them, and a ``conf/worker/<name>.yaml`` that selects
it by name (``worker=<name>``: the config's key for the algorithm, ``AlgorithmConfig``).

DDPG is TD3 with its tricks off (as in Stable-Baselines3): ``worker=td3`` switches them on,
each an ``AlgorithmConfig`` key of its own; the update delay belongs to the update step.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from mdac.config import AlgorithmConfig


def algorithm_module(algorithm: AlgorithmConfig) -> ModuleType:
    """The module ``mdac.agents.algorithms.<algorithm.name>``: its losses."""
    return importlib.import_module(f"{__name__}.{algorithm.name}")
