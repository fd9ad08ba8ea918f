"""``MazeGymEnv``: one robot of the maze world behind the Gymnasium API.

It steps the same ``MazePhysics`` as ``MazeEnv`` on a batch of one, so for equal actions it
gives exactly what the TorchRL env gives for one robot (a test pins this down).

Spaces: observation ``Box(0, 1, (25,) or (29,), float32)`` (3 more with
``target_in_obs=True``: the target's bearing and distance; 1 more with ``clock_in_obs=True``:
the episode's elapsed steps / max_steps, last); action ``Box(-1, 1, (1,))``
(steer) or, with ``speed_control=True``, ``Box(-1, 1, (2,))`` (steer, speed command u of
MAZES.md, applied every step). ``info`` carries success, collision, x, y, theta, speed and
steps.

``mdac/Corridor-v0`` is the same env over a level set of the generated ``corridor`` family
(``envs.levels``): ``gymnasium.make("mdac/Corridor-v0", levels=200)`` plays the training
levels [0, 200) (``levels="infinite"``: any training seed; ``split="test"``: the held-out
levels from 1,000,000), each reset a level drawn with the env's ``np_random`` or the one
named by ``reset(options={"level": seed})``; ``info["level"]`` says which.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from envs.compilation import CompiledOrEager
from envs.generation import CorridorFamily
from envs.layout import LayoutError, MazeLayout, resolve_layout
from envs.levels import INFINITE, LevelSet, seeds_text
from envs.physics import STEPS, THETA, MazePhysics, V, X, Y
from envs.robot import N_RAYS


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
        clock_in_obs: bool = False,
        **overrides,
    ):
        # gymnasium.make passes keyword arguments through untouched: a string where a flag
        # belongs ("no") would otherwise be taken as true.
        for name, value, kinds in (
            ("speed_control", speed_control, bool),
            ("compile_physics", compile_physics, bool),
            ("target_in_obs", target_in_obs, bool),
            ("clock_in_obs", clock_in_obs, bool),
            ("render_size", render_size, int),
        ):
            if isinstance(value, bool) != (kinds is bool) or not isinstance(value, kinds):
                raise TypeError(f"{name}={value!r}: expected {kinds.__name__}")
        if speed is not None and (isinstance(speed, bool) or not isinstance(speed, (int, float))):
            raise TypeError(f"speed={speed!r}: expected a number or None")
        self.levels = (
            maze.with_overrides(speed, **overrides) if isinstance(maze, LevelSet) else None
        )
        self.level = None if self.levels is None else self.levels.start
        if self.levels is not None:
            self.layout = self.levels.layout(self.level)
        else:
            self.layout = resolve_layout(maze, speed, **overrides)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(
                f"render_mode={render_mode!r}: expected one of "
                f"{self.metadata['render_modes']} or None"
            )
        self.render_mode = render_mode
        self.render_size = render_size
        self.speed_control = bool(speed_control)
        per_robot = {}
        if self.levels is not None:  # a world of its own, changed at each reset
            per_robot = {"robots": 1, "max_segments": self.levels.max_segments()}
        self.physics = MazePhysics(
            self.layout, target_in_obs=target_in_obs, clock_in_obs=clock_in_obs, **per_robot
        )
        self._step_fn = (
            CompiledOrEager(self.physics.forward) if compile_physics else self.physics.forward
        )
        self.observation_space = gym.spaces.Box(0.0, 1.0, (self.physics.obs_dim,), np.float32)
        n_actions = 2 if self.speed_control else 1
        self.action_space = gym.spaces.Box(-1.0, 1.0, (n_actions,), np.float32)
        self._state = self.physics.start_state.reshape(1, -1).clone()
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
            **({} if self.level is None else {"level": self.level}),
        }

    def _next_level(self, options: dict | None) -> int:
        """The level seed of the episode that begins: ``options["level"]``, else a draw."""
        levels = self.levels
        if options and "level" in options:
            level = options["level"]
            if (
                isinstance(level, bool)
                or not isinstance(level, (int, np.integer))
                or not levels.contains(int(level))
            ):
                raise ValueError(
                    f"options['level']={level!r}: not a level of this set {seeds_text(levels)}"
                )
            return int(level)
        return levels.start + int(self.np_random.integers(levels.size()))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)  # the world is deterministic; seeds the spaces' and levels' RNG
        if self.levels is not None:
            self.level = self._next_level(options)
            self.layout = self.levels.layout(self.level)
            self.physics.place([0], [self.physics.world_tensors(self.layout)])
        self._state = self.physics.start_state.reshape(1, -1).clone()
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


def corridor_env(
    levels: int | str = 200, split: str = "train", family: dict | None = None, **kwargs
) -> MazeGymEnv:
    """``mdac/Corridor-v0``: the ``corridor`` family's training levels [0, ``levels``)
    (``"infinite"``: every training seed) or, ``split="test"``, ``levels`` held-out ones;
    ``family``: parameters of ``envs.generation.CorridorFamily`` to change."""
    if split not in ("train", "test"):
        raise ValueError(f"split={split!r}: expected 'train' or 'test'")
    if levels != INFINITE and (isinstance(levels, bool) or not isinstance(levels, int)):
        raise TypeError(f"levels={levels!r}: expected a number of levels or {INFINITE!r}")
    if split == "test" and levels == INFINITE:
        raise LayoutError("split='test' needs a number of levels")
    parameters = CorridorFamily.from_dict(family or {})
    build = LevelSet.train if split == "train" else LevelSet.test
    return MazeGymEnv(build(parameters, levels), **kwargs)
