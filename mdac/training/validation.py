"""The end-of-run validation: every seed's greedy policy on worlds held out for choosing a
recipe, and the objective a search maximizes (docs/tuning.md).

The worlds are the validation levels (``envs.levels.LevelSet.validation``: seeds from
2,000,000, never trained on, never the test levels a result is reported on) and the mazes
``validation.mazes`` names, at the run's speed and turn rate. Each seed plays one greedy
episode on each of them, all seeds in one batched rollout (``greedy_episodes``, the
evaluations' own code). The objective, defined here once, is per seed the mean over its
validation worlds of ``success rate + speed_weight x arrival speed`` (the arrival speed: the
mean over episodes of success x mean speed / v0, so a robot that crashes fast earns nothing),
and for the run the mean over its seeds.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from envs import MazeEnv
from envs.layout import MazeLayout
from envs.levels import LevelSet
from mdac.config import RunConfig
from mdac.config.members import group_seeds
from mdac.training.builders import (
    check_observation_width,
    evaluation_levels,
    make_env,
    zero_shot_layout,
)
from mdac.training.greedy import greedy_episodes, summarize

LEVELS = "levels"  # the validation levels' entry in a seed's block (the others: maze names)
FIGURES = ("success_rate", "mean_speed", "mean_steps", "arrival_speed")


def validation_envs(
    config: RunConfig | Sequence[RunConfig], world: MazeLayout | LevelSet, obs_dim: int
) -> dict[str, MazeEnv]:
    """Every validation world's env, each robot of every slot of the stack in it (slot after
    slot, each at its member's speed: ``config`` is one run's config or a group's), made
    before training so that a world the policy cannot read is refused before the run."""
    members = [config] if isinstance(config, RunConfig) else list(config)
    v, slots = members[0].validation, len(group_seeds(members))  # a group shares validation.*
    eager = [  # one rollout each: a compile would cost more than it saves
        dataclasses.replace(c, train=dataclasses.replace(c.train, compile_physics=False))
        for c in members
    ]
    envs = {}
    if v.levels:
        levels = evaluation_levels(world, "validation", v.levels)
        assert levels.split == "validation", levels  # never the test levels
        streams = list(range(levels.count)) * slots  # robot j of each slot: level j
        envs[LEVELS] = make_env(eager, len(streams), levels, streams)
    for maze in v.mazes:
        envs[maze] = make_env(eager, slots, zero_shot_layout(world, maze))
    for name, env in envs.items():
        check_observation_width(env, obs_dim, f"validation on {name} (validation.levels / .mazes)")
    return envs


def validate(
    policy, envs: dict[str, MazeEnv], config: RunConfig, slots: Sequence[int], stack: int
) -> list[dict | None]:
    """The validation blocks of the stack's ``slots`` (seeds of one group, whose
    ``validation.*`` they share: their figures per world and their objective), from one
    greedy episode of every robot of ``envs`` under ``policy`` (the ``stack`` evaluation
    slots, robots slot after slot); None for each where the run has no validation worlds."""
    if not envs:
        return [None] * len(slots)
    per_seed: list[dict] = [{} for _ in slots]
    for name, env in envs.items():
        episodes = greedy_episodes(policy, env)
        n = len(episodes) // stack  # robots of each slot
        for block, i in zip(per_seed, slots, strict=True):
            mine = episodes[i * n : (i + 1) * n]
            # the slot's own v0: in a group each member's robots drive at its speed
            v0 = env.layout.settings.v0 if env.speeds is None else env.speeds[i * n]
            figures = {k: v for k, v in summarize(mine).items() if k != "episodes"}
            arrival = [e["success"] * e["mean_speed"] / v0 for e in mine]
            block[name] = {**figures, "arrival_speed": math.fsum(arrival) / n, "episodes": n}
            if env.levels is not None:
                block[name]["seeds"] = [env.levels.start, env.levels.start + n]
    weight = config.validation.speed_weight
    for block in per_seed:
        block["objective"] = _mean(
            [block[w]["success_rate"] + weight * block[w]["arrival_speed"] for w in envs]
        )
    return per_seed


def job_validation(per_seed: list[dict | None]) -> dict | None:
    """A job's validation block from its seeds' (``validate``): the objective and each
    world's figures, means over its seeds; None where the run has no validation worlds."""
    if per_seed[0] is None:
        return None
    run = {"objective": _mean([b["objective"] for b in per_seed])}
    for name in (k for k in per_seed[0] if k != "objective"):
        run[name] = {k: _mean([b[name][k] for b in per_seed]) for k in FIGURES}
    return run


def _mean(values: list[float]) -> float:
    return math.fsum(values) / len(values)
