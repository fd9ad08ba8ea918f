"""``MazeEnv``: the maze world as a native, batched TorchRL environment.

B robots live in one env and are stepped by one call of ``MazePhysics``. The env keeps the
robots' state in a single tensor (``EnvBase`` is an ``nn.Module``: assigning tensors as
attributes on every step would go through ``Module.__setattr__``), and writes it out as
readable keys so a caller never has to reach inside.

Action keys (each of shape ``(*B, 1)``):

- ``steer`` in [-1, 1]: always.
- ``speed_cmd`` in [-1, 1] and ``speed_on`` (bool): only with ``speed_control=True``.
  Where ``speed_on`` is False the speed command is ignored and the speed is held: this is
  how MDAC's hierarchical actor writes "the speed worker did not act this step".

Observation keys: ``observation`` (the normalized readings, plus the pose where the maze
observes it, plus the target's bearing and distance with ``target_in_obs=True``, plus the
episode's elapsed steps / max_steps with ``clock_in_obs=True``, all in [0, 1]);
``pose`` (x, y, theta); ``speed``; ``success`` and ``collision`` flags; with
``progress=True`` also ``progress``, the step's progress along the geodesic to the target
(``MazePhysics``; a measurement a learner may reward, not part of the maze's reward). The
episode step count is in ``env.state`` (TorchRL's ``StepCounter`` transform adds it as a key
where a pipeline wants one).
"""

from __future__ import annotations

import logging
from pathlib import Path

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Binary, Bounded, Composite, Unbounded
from torchrl.envs import EnvBase

from envs.compilation import CompiledOrEager
from envs.layout import MazeLayout, resolve_layout
from envs.levels import LevelSet
from envs.physics import STATE_DIM, THETA, MazePhysics, V, X
from envs.robot import N_RAYS

log = logging.getLogger(__name__)


class MazeEnv(EnvBase):
    """The maze world of MAZES.md for a batch of robots.

    Args:
        maze: a maze name (``"maze1"``, ``"maze2"``, ``"maze3"``), a layout file path, a
            loaded ``MazeLayout``, or a ``LevelSet`` (``envs.levels``): then every robot has
            a world of its own, and on each of its resets draws its next level from the set.
        batch_size: ``[B]`` for B robots, ``[]`` for a single unbatched robot.
        speed: the default speed v0 (None: the maze's own), or one per robot (a sequence
            or tensor of B speeds): then each robot drives, starts and observes its speed
            at its own v0, bitwise as a robot of an env of that speed alone (eager, on the
            CPU); ``layout`` is robot 0's, ``robot_layout(i)`` robot i's.
        speed_control: add the ``speed_cmd``/``speed_on`` actions; off, the speed stays v0.
        device: where the state and the physics live.
        compile_physics: ``torch.compile`` the physics step (much faster at every B once
            warm; the first step pays the compile). Falls back to eager if compiling fails.
            TorchRL's own ``compile=`` (``EnvBase.compile``: the whole
            ``step_and_maybe_reset``) can be combined with it.
        validate_actions: check action shapes and finiteness on each step (a host sync
            per step on GPU; switch off for maximum throughput once a pipeline is trusted).
        target_in_obs: append the target's bearing (cos, sin) and distance to the
            observation (3 more values in [0, 1]; the spec follows).
        clock_in_obs: append the episode's elapsed steps / max_steps to the observation
            (one more value in [0, 1], last; ``MazePhysics``).
        progress: also report ``progress`` on every step (geodesic, see ``MazePhysics``).
            Over a level set each robot holds its level's geodesic grid (about 1 MB in a
            500 world): mind it at thousands of robots.
        level_streams: with a level set, each robot's stream of level draws (int, one per
            robot; default 0 .. B - 1): robots with equal streams play equal sequences.
        **overrides: any ``MazeSettings`` field (step_reward, collision_reward,
            success_divisor, max_steps, v0, pose_in_obs).
    """

    batch_locked = True

    def __init__(
        self,
        maze: str | Path | MazeLayout = "maze1",
        batch_size: torch.Size | list[int] | tuple[int, ...] = (),
        speed: float | list[float] | torch.Tensor | None = None,
        speed_control: bool = False,
        device: torch.device | str | None = None,
        compile_physics: bool = False,
        validate_actions: bool = True,
        target_in_obs: bool = False,
        progress: bool = False,
        level_streams: list[int] | torch.Tensor | None = None,
        clock_in_obs: bool = False,
        **overrides,
    ):
        super().__init__(device=device or "cpu", batch_size=torch.Size(batch_size))
        self.n_robots = self.batch_size.numel()
        speed, self.speeds = self._robot_speeds(speed)
        for v in sorted(set(self.speeds or ())):
            if isinstance(maze, LevelSet):  # each speed checked against the world ("speed=")
                maze.with_overrides(v, **overrides)
            else:
                resolve_layout(maze, v, **overrides)
        self.levels = (
            maze.with_overrides(speed, **overrides) if isinstance(maze, LevelSet) else None
        )
        per_robot = {}
        if self.levels is not None:
            streams = torch.arange(self.n_robots) if level_streams is None else level_streams
            self._streams = torch.as_tensor(streams, dtype=torch.int64).reshape(-1)
            if len(self._streams) != self.n_robots:
                raise ValueError(
                    f"level_streams has {len(self._streams)} entries for {self.n_robots} robots"
                )
            # Each robot's level now and the episodes it has begun (its next draw's input).
            self._level = self.levels.draw(self._streams, torch.zeros_like(self._streams))
            self._episodes = torch.zeros_like(self._streams)
            self._worlds = _WorldCache(256 if progress else 4096)
            per_robot = {"robots": self.n_robots, "max_segments": self.levels.max_segments()}
            self.layout = self.levels.layout(int(self._level[0]))  # robot 0's (see robot_layout)
        else:
            self.layout = resolve_layout(maze, speed, **overrides)
        self.speed_control = bool(speed_control)
        self.validate_actions = bool(validate_actions)
        self._flat_batch = len(self.batch_size) == 1
        if self.speeds is not None:
            per_robot["speeds"] = self.speeds
        self.physics = MazePhysics(
            self.layout,
            target_in_obs=target_in_obs,
            progress=progress,
            clock_in_obs=clock_in_obs,
            **per_robot,
        ).to(self.device)
        # A plain callable, not a submodule attribute (nn.Module would register it). The bound
        # forward is what gets compiled: compiling the module ran ~15x slower at B=4096 here.
        forward = self.physics.forward
        self._step_fn = CompiledOrEager(forward) if compile_physics else forward
        start = self.physics.start_state.expand(self.n_robots, STATE_DIM)
        self.register_buffer("_state", start.clone())
        self.register_buffer("_obs", self.physics.start_obs.expand(self.n_robots, -1).clone())
        if self.levels is not None:
            self._place(list(range(self.n_robots)), self._level.tolist())
        self._resume: dict[str, torch.Tensor] | None = None  # resume_at's, for the next reset
        self._make_specs()

    def _robot_speeds(self, speed) -> tuple[float | None, list[float] | None]:
        """(robot 0's speed, one speed per robot); the second None where every robot drives
        at one speed (the physics then holds it as a float, as it always has)."""
        if speed is None or isinstance(speed, (int, float)):
            return speed, None
        speeds = torch.as_tensor(speed, dtype=torch.float64).reshape(-1).tolist()
        if len(speeds) != self.n_robots:
            raise ValueError(f"speed has {len(speeds)} entries for {self.n_robots} robots")
        return speeds[0], (None if len(set(speeds)) == 1 else speeds)

    # -- specs --------------------------------------------------------------------------
    def _make_specs(self) -> None:
        b, d = self.batch_size, self.device
        flag = dict(n=1, shape=(*b, 1), dtype=torch.bool, device=d)
        self.observation_spec = Composite(
            observation=Bounded(0.0, 1.0, shape=(*b, self.physics.obs_dim), device=d),
            pose=Unbounded(shape=(*b, 3), device=d),
            speed=Unbounded(shape=(*b, 1), device=d),
            success=Binary(**flag),
            collision=Binary(**flag),
            shape=b,
            device=d,
        )
        if self.physics.progress:
            self.observation_spec["progress"] = Unbounded(shape=(*b, 1), device=d)
        actions = {"steer": Bounded(-1.0, 1.0, shape=(*b, 1), device=d)}
        if self.speed_control:
            actions["speed_cmd"] = Bounded(-1.0, 1.0, shape=(*b, 1), device=d)
            actions["speed_on"] = Binary(**flag)
        self.action_spec = Composite(actions, shape=b, device=d)
        self.reward_spec = Unbounded(shape=(*b, 1), device=d)
        self.done_spec = Composite(
            done=Binary(**flag),
            terminated=Binary(**flag),
            truncated=Binary(**flag),
            shape=b,
            device=d,
        )

    # -- levels -------------------------------------------------------------------------
    def _place(self, robots: list[int], seeds: list[int]) -> None:
        worlds = [
            self._worlds.get(seed, lambda s=seed: self.physics.world_tensors(self.levels.layout(s)))
            for seed in seeds
        ]
        self.physics.place(robots, worlds)

    def _draw_levels(self, robots: list[int]) -> None:
        """Each of ``robots`` begins its next episode: it draws its level and it is put in."""
        index = torch.as_tensor(robots, dtype=torch.int64)
        seeds = self.levels.draw(self._streams[index], self._episodes[index])
        self._episodes[index] += 1
        self._level[index] = seeds
        self._place(robots, seeds.tolist())
        if 0 in robots:
            self.layout = self.levels.layout(int(self._level[0]))

    @property
    def level(self) -> torch.Tensor:
        """The level seed each robot plays now, ``(*B,)`` (a level set only)."""
        if self.levels is None:
            raise AttributeError("level: this env has one maze, not a level set")
        return self._level.reshape(self.batch_size).clone()

    @property
    def level_episodes(self) -> torch.Tensor:
        """The episodes each robot has begun, ``(N,)``: with its stream, what decides its
        next level. A resumed run sets it (``set_level_episodes``) to continue the sequence."""
        return self._episodes.clone()

    def set_level_episodes(self, episodes: torch.Tensor | list[int]) -> None:
        episodes = torch.as_tensor(episodes, dtype=torch.int64).reshape(-1)
        if episodes.shape != self._episodes.shape or bool((episodes < 0).any()):
            raise ValueError(f"level episodes must be {self.n_robots} counts >= 0")
        self._episodes.copy_(episodes)

    def robot_layout(self, index: int) -> MazeLayout:
        """The layout robot ``index`` drives in now (at its own speed)."""
        layout = self.layout if self.levels is None else self.levels.layout(int(self._level[index]))
        if self.speeds is None:
            return layout
        return resolve_layout(layout, self.speeds[index])

    # -- where the robots are, saved and restored ---------------------------------------
    def state_dict(self) -> dict[str, torch.Tensor]:
        """Every robot's state, observation and (a level set) level and episode count, as a
        training checkpoint saves it: mid-episode robots go on from there (``resume_at``)."""
        out = {"state": self._state.clone(), "observation": self._obs.clone()}
        if self.levels is not None:
            out |= {"level": self._level.clone(), "level_episodes": self._episodes.clone()}
        return out

    def resume_at(self, saved: dict[str, torch.Tensor]) -> None:
        """The next full reset puts every robot back where ``saved`` (``state_dict``) had it,
        mid-episode, instead of at the start: what a resumed run's collector resets to."""
        expected = set(self.state_dict())
        if set(saved) != expected:
            raise ValueError(
                f"a saved env state has keys {sorted(saved)}, expected {sorted(expected)}"
            )
        for key, value in saved.items():
            if value.shape[0] != self.n_robots:
                raise ValueError(
                    f"a saved env state's {key!r} is for {value.shape[0]} robots, "
                    f"not {self.n_robots}"
                )
        self._resume = saved

    # -- readable state -----------------------------------------------------------------
    @property
    def state(self) -> torch.Tensor:
        """The robots' state as ``(*B, 5)``: x, y, theta, v, steps (a copy)."""
        return self._state.reshape(*self.batch_size, STATE_DIM).clone()

    def _shaped(self, values: dict[str, torch.Tensor]) -> TensorDict:
        """Per-robot (N, k) tensors -> a TensorDict of batch ``batch_size``."""
        if self._flat_batch:  # batch_size == [N]: already the right shapes
            # _new_unsafe skips TensorDict's per-key checks; shapes are right by construction.
            return TensorDict._new_unsafe(values, batch_size=self.batch_size, device=self.device)
        values = {k: v.reshape(*self.batch_size, v.shape[-1]) for k, v in values.items()}
        return TensorDict(values, batch_size=self.batch_size, device=self.device)

    # -- EnvBase hooks ------------------------------------------------------------------
    def _action(self, td: TensorDictBase, key: str) -> torch.Tensor:
        value = td.get(key, None)
        if value is None:
            raise KeyError(
                f"MazeEnv(speed_control={self.speed_control}) needs action {key!r}; "
                f"got keys {sorted(td.keys())}"
            )
        if self.validate_actions:
            expected = (*self.batch_size, 1)
            if value.shape != expected:
                raise ValueError(
                    f"action {key!r} has shape {tuple(value.shape)}, expected {expected}"
                )
        # The spec's dtype (float32): float64 actions must not make float64 observations.
        if key != "speed_on" and value.dtype != self._state.dtype:
            value = value.to(self._state.dtype)
        return value.reshape(self.n_robots)  # a view: free

    def _raise_not_finite(self, actions: dict[str, torch.Tensor]) -> None:
        for key, value in actions.items():
            bad = (~torch.isfinite(value)).nonzero().flatten().tolist()
            if bad:
                raise ValueError(f"action {key!r} is not finite for robot(s) {bad[:10]}")

    def _step(self, td: TensorDictBase) -> TensorDictBase:
        steer = self._action(td, "steer")
        speed_cmd = speed_on = None
        if self.speed_control:
            speed_cmd = self._action(td, "speed_cmd")
            speed_on = self._action(td, "speed_on").to(torch.bool)
        # The world is not differentiable: whatever the caller's grad mode (a plain
        # ``env.rollout(policy=...)`` does not turn grad off), no autograd history may enter
        # the state, or the graph grows every step, across resets, into the policy.
        with torch.no_grad():
            out = self._step_fn(self._state, steer, speed_cmd, speed_on)
        # One flag for both checks (one host sync per step), before any state changes.
        if self.validate_actions and not bool(out.actions_finite & out.state_finite):
            self._raise_not_finite(
                {"steer": steer, "speed_cmd": speed_cmd} if self.speed_control else {"steer": steer}
            )
            bad = (~torch.isfinite(out.state).all(-1)).nonzero().flatten().tolist()
            raise ValueError(
                f"the pose of robot(s) {bad[:10]} would not be finite after this "
                "step: the world refuses it rather than drive on"
            )
        self._state.copy_(out.state)
        self._obs.copy_(out.observation)
        values = out._asdict()
        del values["state"], values["actions_finite"], values["state_finite"]
        if values["progress"] is None:
            del values["progress"]
        return self._shaped(values)

    def _reset(self, td: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        mask = None if td is None else td.get("_reset", None)
        if mask is not None and (mask.dtype != torch.bool or mask.numel() != self.n_robots):
            raise ValueError(
                f"_reset must be a bool mask of shape {(*self.batch_size, 1)}, got "
                f"{mask.dtype} of shape {tuple(mask.shape)}"
            )
        if mask is None and self._resume is not None:  # a resumed run: where it stopped
            return self._reset_to_saved()
        if self.levels is not None:  # every robot that restarts draws its next level
            robots = (
                range(self.n_robots)
                if mask is None
                else mask.reshape(-1).nonzero().flatten().tolist()
            )
            self._draw_levels(list(robots))
        if mask is None:
            self._state.copy_(self.physics.start_state.expand_as(self._state))
            self._obs.copy_(self.physics.start_obs.expand_as(self._obs))
        else:
            # torch.where, not index_put with nonzero: shapes stay static for compilers.
            rows = mask.reshape(self.n_robots, 1)
            self._state.copy_(torch.where(rows, self.physics.start_state, self._state))
            self._obs.copy_(torch.where(rows, self.physics.start_obs, self._obs))
        return self._reset_values()

    def _reset_values(self) -> TensorDictBase:
        """What a reset returns: every robot's observation, pose and speed, nothing done."""
        no = torch.zeros(self.n_robots, 1, dtype=torch.bool, device=self.device)
        values = {
            "observation": self._obs.clone(),
            "pose": self._state[:, X : THETA + 1].clone(),
            "speed": self._state[:, V : V + 1].clone(),
            "success": no,
            "collision": no,
            "terminated": no,
            "truncated": no,
            "done": no,
        }
        if self.physics.progress:
            values["progress"] = torch.zeros(self.n_robots, 1, device=self.device)
        return self._shaped(values)

    def _reset_to_saved(self) -> TensorDictBase:
        saved, self._resume = self._resume, None
        if self.levels is not None:
            self._level.copy_(saved["level"])
            self._episodes.copy_(saved["level_episodes"])
            self._place(list(range(self.n_robots)), self._level.tolist())
            self.layout = self.levels.layout(int(self._level[0]))
        self._state.copy_(saved["state"])
        self._obs.copy_(saved["observation"])
        return self._reset_values()

    def _set_seed(self, seed: int | None) -> None:
        # The world is deterministic: a seed changes nothing here (randomness lives in policies).
        return None

    # -- rendering ----------------------------------------------------------------------
    def render(self, index: int = 0, size: int = 500):
        """RGB frame (H, W, 3) of robot ``index``: walls, target, robot, heading, rays."""
        from envs.rendering import render_frame

        state = self._state[index].detach().cpu().numpy()
        readings = self._obs[index, :N_RAYS].detach().cpu().numpy()
        return render_frame(self.robot_layout(index), state, readings, size=size)


class _WorldCache:
    """The world tensors of the levels seen last (least recently used out): a level's walls
    are small, but with ``progress`` each holds a geodesic field of the world's grid."""

    def __init__(self, size: int):
        self.size, self.worlds = size, {}

    def get(self, seed: int, make):
        world = self.worlds.pop(seed, None)
        world = make() if world is None else world
        self.worlds[seed] = world
        if len(self.worlds) > self.size:
            del self.worlds[next(iter(self.worlds))]
        return world
