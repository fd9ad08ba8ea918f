"""Registers ``mdac/Maze{1,2,3}-v0`` with Gymnasium, with no import of this package first.

Gymnasium 1.x dropped the plugin entry points of gym 0.2x, so installation ships a one-line
``mdac_gymnasium.pth`` that calls ``install_hook()`` at interpreter start. The hook costs
nothing until ``gymnasium`` itself is imported, then registers the ids right after it
(the same trick as setuptools' ``distutils-precedence.pth``). No torch import happens
until an env is made.

The .pth loads this file by its path (beside the installed ``mdac`` package) under the
name ``mdac_gymnasium_registration``, never as ``envs``: importing the generic name at
interpreter start would make ``envs`` this project's in every interpreter, so a user's own
``envs`` package elsewhere would silently run this code instead. This file therefore
imports nothing of ``envs`` itself.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import sys

GYM_IDS = {"mdac/Maze1-v0": "maze1", "mdac/Maze2-v0": "maze2", "mdac/Maze3-v0": "maze3"}
CORRIDOR_ID = "mdac/Corridor-v0"


def register_envs() -> None:
    """Register the three mazes and the corridor family (idempotent)."""
    import gymnasium

    for env_id, maze in GYM_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id, entry_point="envs.gym_env:MazeGymEnv", kwargs={"maze": maze}
            )
    if CORRIDOR_ID not in gymnasium.registry:  # generated levels (envs.levels)
        gymnasium.register(id=CORRIDOR_ID, entry_point="envs.gym_env:corridor_env")


class _AfterGymnasiumImport(importlib.abc.MetaPathFinder):
    """Finds nothing itself; wraps gymnasium's own loader to register once it has run.

    It stays in ``sys.meta_path`` until gymnasium is actually executed: availability probes
    such as ``importlib.util.find_spec("gymnasium")`` (torchrl makes one) also come here.
    """

    def find_spec(self, fullname, path=None, target=None):
        if fullname != "gymnasium":
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.loader is None:
            return spec
        exec_module = spec.loader.exec_module
        finder = self

        def exec_then_register(module):
            if finder in sys.meta_path:
                sys.meta_path.remove(finder)
            exec_module(module)
            register_envs()

        spec.loader.exec_module = exec_then_register
        return spec


def install_hook() -> None:
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(isinstance(f, _AfterGymnasiumImport) for f in sys.meta_path):
        sys.meta_path.insert(0, _AfterGymnasiumImport())
