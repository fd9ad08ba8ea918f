"""The maze world of MDAC: a batched TorchRL simulator and its Gymnasium face.

Imports are lazy so that Gymnasium's registration hook (``envs.registration``) can run at
interpreter start without pulling in torch.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "MazeEnv": "envs.maze_env",
    "MazeGymEnv": "envs.gym_env",
    "MazePhysics": "envs.physics",
    "MazeLayout": "envs.layout",
    "MazeSettings": "envs.layout",
    "LayoutError": "envs.layout",
    "load_layout": "envs.layout",
    "available_mazes": "envs.layout",
    "render_frame": "envs.rendering",
    "save_episode": "envs.rendering",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'envs' has no attribute {name!r}")
