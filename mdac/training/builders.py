"""The builders of a run's parts from its typed config: its world and its env, and the
worlds a trained policy is evaluated in beside its own (level splits, other mazes), and the
collector that steps it. The
env's builders also take a group's member configs (``mdac.config.members``): one env of
every member's robots, each at its member's speed. (Where each seed's records go is the run
record's, ``mdac.record.directory``; the agent's builder, the one place that picks the update
path, is ``mdac.agents.make_agent``.)"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torchrl.collectors import Collector

from envs import MazeEnv
from envs.generation import FAMILIES, CorridorFamily
from envs.layout import LayoutError, MazeLayout, resolve_layout
from envs.levels import INFINITE, LevelSet
from mdac.config import ConfigError, RunConfig
from mdac.config.members import check_group, group_seeds, per_seed
from mdac.methods import get_method

Members = RunConfig | Sequence[RunConfig]  # one run's config, or a group's member configs


def _members(config: Members) -> list[RunConfig]:
    return check_group([config] if isinstance(config, RunConfig) else config)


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


def greedy_levels(world: MazeLayout | LevelSet, config: Members):
    """The world and streams of the training's greedy evaluations, one robot per seed: with a
    level set seed s always drives training level s (cyclically), so that one evaluation
    compares with the next."""
    if not isinstance(world, LevelSet):
        return world, None
    return world.replace(draw_mode="fixed"), group_seeds(_members(config))


def greedy_level(world: LevelSet, seed: int) -> int:
    """The training level seed ``seed``'s greedy evaluations drive (``greedy_levels``)."""
    fixed = world.replace(draw_mode="fixed")
    return int(fixed.draw(torch.tensor([seed]), torch.tensor([0]))[0])


def level_streams(config: Members, batch: int) -> list[int]:
    """Each robot's stream of level draws: robot j of seed s draws as stream s x num_envs
    + j, so a seed plays the same levels trained alone or beside other seeds (or members)."""
    members = _members(config)
    n, seeds = members[0].train.num_envs, group_seeds(members)
    if len(members) == 1:  # a run's seeds also count on past seed_list (batch > seeds)
        return [(members[0].seed + i // n) * n + i % n for i in range(batch)]
    return [seeds[i // n] * n + i % n for i in range(batch)]


def robot_speeds(config: Members, batch: int) -> list[float] | None:
    """Each robot's v0 (its member's world's), the robots split evenly over the stack's
    seeds, seed after seed; None for one run (its world's own speed)."""
    members = _members(config)
    if len(members) == 1:
        return None
    slots = per_seed(members)
    if batch % len(slots):
        raise ValueError(f"{batch} robots do not split evenly over {len(slots)} seeds")
    v0 = {id(c): float(make_layout(c).settings.v0) for c in members}  # each checked by key
    return [v0[id(slots[i // (batch // len(slots))])] for i in range(batch)]


def make_env(
    config: Members,
    batch: int | None = None,
    layout: MazeLayout | LevelSet | None = None,
    streams: list[int] | None = None,
):
    """The training env: ``num_envs`` robots per seed, seed after seed (or ``batch`` robots),
    in ``layout`` (already resolved, e.g. the world a run stored) or the config's world.
    With a level set each robot draws its own levels, from ``streams`` (one per robot;
    default ``level_streams``). A group's members: every member's seeds, member after
    member, each robot at its member's speed (``robot_speeds``)."""
    members = _members(config)
    first = members[0]
    world = layout or make_layout(first)
    batch = batch or first.train.num_envs * len(group_seeds(members))
    if isinstance(world, LevelSet) and streams is None:
        streams = level_streams(members, batch)
    return MazeEnv(
        world,
        batch_size=[batch],
        speed=robot_speeds(members, batch),
        level_streams=streams,
        speed_control=get_method(first.method).speed_control,
        device=first.device,
        compile_physics=first.train.compile_physics,
        target_in_obs=first.obs.target,
        clock_in_obs=first.obs.clock,
        # a module is rewarded for it
        progress=any(w for c in members for w in c.reward.weights().values()),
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
        raise ConfigError(
            f"{what}: its observation has width {have} "
            f"(pose_in_obs={env.layout.settings.pose_in_obs}), the policy expects {width}"
        )


def make_collector(env, policy, frames_per_batch: int) -> Collector:
    """TorchRL's single-process collector over ``env`` as training steps it: an endless
    stream of batches of ``frames_per_batch`` frames (one env step of every robot), the
    policy trusted and its transforms not registered, no trajectory ids (the loop tracks
    episodes itself: ``mdac.training.tracker``). Each batch is the collector's own buffer,
    not a copy (``return_same_td``): the loop reads a step before it asks for the next and
    keeps no tensor of it (the memories copy what they store), which spares a clone of
    every key a step. The policy, the env and the batches share the env's device, named,
    so that no step casts its data to a device it is already on."""
    return Collector(
        env,
        policy,
        device=env.device,
        frames_per_batch=frames_per_batch,
        total_frames=-1,
        trust_policy=True,
        auto_register_policy_transforms=False,
        track_traj_ids=False,
        return_same_td=True,
    )
