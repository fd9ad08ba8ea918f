"""``MazeGymEnv``: one robot of the maze world behind the Gymnasium API.

It steps the same ``MazePhysics`` as ``MazeEnv`` on a batch of one, so for equal actions it
gives exactly what the TorchRL env gives for one robot (a test pins this down).

Spaces: observation ``Box(0, 1, (25,) or (29,), float32)`` (3 more with
``target_in_obs=True``: the target's bearing and distance); action ``Box(-1, 1, (1,))``
(steer) or, with ``speed_control=True``, ``Box(-1, 1, (2,))`` (steer, speed command u of
MAZES.md, applied every step). ``info`` carries success, collision, x, y, theta, speed and
steps.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from envs.compilation import CompiledOrEager
from envs.layout import MazeLayout, resolve_layout
from envs.physics import N_RAYS, STEPS, THETA, MazePhysics, V, X, Y


class MazeGymEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        maze: str | Path | MazeLayout = "maze1",
        speed: float | None = None,
        speed_control: bool = False,
        render_mode: str | None = None,
        render_size: int = 500,
        compile_physics: bool = False,
        target_in_obs: bool = False,
        **overrides,
    ):
        # gymnasium.make passes keyword arguments through untouched: a string where a flag
        # belongs ("no") would otherwise be taken as true.
        for name, value, kinds in (("speed_control", speed_control, bool),
                                   ("compile_physics", compile_physics, bool),
                                   ("target_in_obs", target_in_obs, bool),
                                   ("render_size", render_size, int)):  # fmt: skip
            if isinstance(value, bool) != (kinds is bool) or not isinstance(value, kinds):
                raise TypeError(f"{name}={value!r}: expected {kinds.__name__}")
        if speed is not None and (isinstance(speed, bool) or not isinstance(speed, (int, float))):
            raise TypeError(f"speed={speed!r}: expected a number or None")
        self.layout = resolve_layout(maze, speed, **overrides)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(
                f"render_mode={render_mode!r}: expected one of "
                f"{self.metadata['render_modes']} or None"
            )
        self.render_mode = render_mode
        self.render_size = render_size
        self.speed_control = bool(speed_control)
        self.physics = MazePhysics(self.layout, target_in_obs=target_in_obs)
        self._step_fn = (
            CompiledOrEager(self.physics.forward) if compile_physics else self.physics.forward
        )
        self.observation_space = gym.spaces.Box(0.0, 1.0, (self.physics.obs_dim,), np.float32)
        n_actions = 2 if self.speed_control else 1
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n_actions,), np.float32)
        self._state = self.physics.start_state[None].clone()
        self._obs = self.physics.observe(self._state)

    def _info(self, success: bool = False, collision: bool = False) -> dict:
        s = self._state[0].tolist()
        return {
            "success": success,
            "collision": collision,
            "x": s[X],
            "y": s[Y],
            "theta": s[THETA],
            "speed": s[V],
            "steps": int(s[STEPS]),
        }

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)  # the world is deterministic; seeds only the spaces' RNG
        self._state = self.physics.start_state[None].clone()
        self._obs = self.physics.observe(self._state)
        return self._obs[0].numpy().copy(), self._info()

    def step(self, action):
        action = np.asarray(action, dtype=np.float32)
        if action.shape != self.action_space.shape:
            raise ValueError(
                f"action has shape {action.shape}, expected {self.action_space.shape} "
                f"({'steer, speed command' if self.speed_control else 'steer'})"
            )
        if not np.isfinite(action).all():
            raise ValueError(f"action is not finite: {action.tolist()}")
        a = torch.from_numpy(action)
        with torch.no_grad():
            if self.speed_control:
                out = self._step_fn(self._state, a[0:1], a[1:2], None)
            else:
                out = self._step_fn(self._state, a[0:1], None, None)
        if not bool(out.state_finite):
            raise ValueError("the robot's pose would not be finite after this step")
        self._state, self._obs = out.state, out.observation
        success, collision = bool(out.success), bool(out.collision)
        return (
            self._obs[0].numpy().copy(),
            float(out.reward),
            bool(out.terminated),
            bool(out.truncated),
            self._info(success, collision),
        )

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        from envs.rendering import render_frame

        readings = self._obs[0, :N_RAYS].numpy()
        return render_frame(self.layout, self._state[0].numpy(), readings, size=self.render_size)
