"""The builders of a run's parts from its typed config: its world and its env, and the
worlds a trained policy is evaluated in beside its own (level splits, other mazes). (Where
each seed's records go is the run record's, ``mdac.record.layout``; the agent's builder, the
one place that picks the update path, is ``mdac.agents.make_agent``.)"""

from __future__ import annotations

import torch

from envs import MazeEnv
from envs.generation import FAMILIES, CorridorFamily
from envs.layout import LayoutError, MazeLayout, resolve_layout
from envs.levels import INFINITE, LevelSet
from mdac.config import RunConfig
from mdac.methods import get_method


def make_layout(config: RunConfig) -> MazeLayout | LevelSet:
    """The world of a run: the maze's layout with the run's speed and setting overrides, or
    (``maze.family``) the family's training levels with them."""
    m = config.maze
    if m.family is None:
        return resolve_layout(m.layout, config.speed, overrides_key="maze.settings", **m.settings)
    try:
        family = FAMILIES[m.family].from_dict(m.family_parameters)
        levels = LevelSet.train(family, m.levels)
    except LayoutError as err:
        raise LayoutError(f"maze.family_parameters: {err}") from None
    return levels.with_overrides(config.speed, overrides_key="maze.settings", **m.settings)


def greedy_levels(world: MazeLayout | LevelSet, config: RunConfig):
    """The world and streams of the training's greedy evaluations, one robot per seed: with a
    level set seed s always drives training level s (cyclically), so that one evaluation
    compares with the next."""
    if not isinstance(world, LevelSet):
        return world, None
    return world.replace(draw_mode="fixed"), config.seed_list


def greedy_level(world: LevelSet, seed: int) -> int:
    """The training level seed ``seed``'s greedy evaluations drive (``greedy_levels``)."""
    fixed = world.replace(draw_mode="fixed")
    return int(fixed.draw(torch.tensor([seed]), torch.tensor([0]))[0])


def level_streams(config: RunConfig, batch: int) -> list[int]:
    """Each robot's stream of level draws: robot j of seed s draws as stream s x num_envs
    + j, so a seed plays the same levels trained alone or beside other seeds."""
    n = config.train.num_envs
    return [(config.seed + i // n) * n + i % n for i in range(batch)]


def make_env(
    config: RunConfig,
    batch: int | None = None,
    layout: MazeLayout | LevelSet | None = None,
    streams: list[int] | None = None,
):
    """The training env: ``num_envs`` robots per seed, seed after seed (or ``batch`` robots),
    in ``layout`` (already resolved, e.g. the world a run stored) or the config's world.
    With a level set each robot draws its own levels, from ``streams`` (one per robot;
    default ``level_streams``)."""
    world = layout or make_layout(config)
    batch = batch or config.train.num_envs * config.seeds
    if isinstance(world, LevelSet) and streams is None:
        streams = level_streams(config, batch)
    return MazeEnv(
        world,
        batch_size=[batch],
        level_streams=streams,
        speed_control=get_method(config.method).speed_control,
        device=config.device,
        compile_physics=config.train.compile_physics,
        target_in_obs=config.obs.target,
        progress=any(config.reward.weights().values()),  # a module is rewarded for it
    )


def evaluation_levels(world: MazeLayout | LevelSet, split: str, count: int) -> LevelSet:
    """``count`` levels of ``split`` (train, test or validation), each played once by its own
    robot (``draw_mode="fixed"``): the run's own family and settings, or (a run in one maze)
    the corridor family's levels with the run's speed and turn rate."""
    if isinstance(world, MazeLayout):
        if split == "train":
            raise ValueError(
                f"--levels train: the run trained in {world.name}, on no level "
                "set (--levels test evaluates it on held-out levels)"
            )
        s = world.settings
        world = LevelSet.train(CorridorFamily(), INFINITE).with_overrides(
            v0=s.v0, max_turn_deg=s.max_turn_deg, pose_in_obs=s.pose_in_obs
        )
    if split == "train":
        count = count if world.count is None else min(count, world.count)
        return world.replace(count=count, start=0, draw_mode="fixed")
    held_out = {"test": LevelSet.test, "validation": LevelSet.validation}[split]
    return held_out(world.family, count, draw_mode="fixed", settings=world.settings)


def zero_shot_layout(world: MazeLayout | LevelSet, maze: str) -> MazeLayout:
    """``maze`` (a name or a layout file) with the speed and turn rate of the run's world (the
    maze's own rewards and limits)."""
    s = world.settings
    return resolve_layout(maze, s.v0, max_turn_deg=s.max_turn_deg)


def check_observation_width(env: MazeEnv, width: int, what: str) -> None:
    """Refuse an evaluation env whose observation is not the ``width`` the policy reads."""
    have = env.observation_spec["observation"].shape[-1]
    if have != width:
        raise ValueError(
            f"{what}: its observation has width {have} "
            f"(pose_in_obs={env.layout.settings.pose_in_obs}), the policy expects {width}"
        )
