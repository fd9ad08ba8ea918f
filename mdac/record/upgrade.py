"""Readers of the formats earlier releases wrote, in one place, so live code reads only today's.

Every committed run, checkpoint and sweep stays readable and resumable: a checkpoint whose
settings are one flat record (before the typed config), a config recorded under keys that
have been renamed since (``RENAMED_KEYS``: ``train.fused_update``, now ``train.stacked``), a
stacked-path checkpoint with its parameters as lists (before 2026-12-14), a run that
recorded no world (6deg, before the turn rate became a setting), an exploration state
without its seeds' step counts (before noise.anneal_frames).
"""

from __future__ import annotations

import copy
from pathlib import Path

import torch

from mdac.config import RENAMED_KEYS, ConfigError, RunConfig, config_from_dict, put

# Where the settings of checkpoints written before this schema (one flat record) live now.
_FLAT_KEYS = {
    "maze": "maze.layout",
    "method": "method",
    "speed": "speed",
    "seed": "seed",
    "seeds": "seeds",
    "device": "device",
    "episodes": "train.episodes",
    "frames": "train.frames",
    "num_envs": "train.num_envs",
    "env_overrides": "maze.settings",
    "compile_physics": "train.compile_physics",
    "network": "network",
    "learner": "learner",
    "updates_per_step": "train.updates_per_step",
    "fused_update": "train.stacked",
    "compile_update": "train.compile_update",
    "noise_sigma_init": "noise.sigma_init",
    "noise_sigma_end": "noise.sigma_end",
    "noise_anneal_episodes": "noise.anneal_episodes",
    "eval_interval": "eval.interval",
    "eval_episodes": "eval.episodes",
    "checkpoint_interval": "checkpoint.interval",
    "progress": "train.progress",
    "hidden": "network.hidden",  # before network.activation existed (ReLU)
}


def stored_config(raw: dict) -> RunConfig:
    """The config a checkpoint recorded (``dataclasses.asdict`` of it), including the flat
    settings records of earlier releases, read into today's schema."""
    if "train" not in raw:  # the flat record
        nested: dict = {}
        for name, value in raw.items():
            if name not in _FLAT_KEYS:
                raise ConfigError(f"unknown training setting {name!r} in a checkpoint")
            put(nested, _FLAT_KEYS[name], value)
        maze = nested.setdefault("maze", {})
        maze["name"] = Path(str(maze.get("layout", "maze1"))).stem
        raw = nested
    return config_from_dict(renamed_keys(raw))


def renamed_keys(recorded: dict) -> dict:
    """A recorded config (a checkpoint's settings, a run's config.yaml; nested) with each of
    ``RENAMED_KEYS`` under today's name. The old key is dropped where it is null (today's
    schema keeps it, null, so that a command setting it still runs); a value under both
    names keeps today's."""
    out = copy.deepcopy(recorded)
    for old, new in RENAMED_KEYS.items():
        *parents, leaf = old.split(".")
        node = out
        for part in parents:
            node = node.get(part) if isinstance(node, dict) else None
        if not isinstance(node, dict) or leaf not in node:
            continue
        value = node.pop(leaf)
        if value is None:
            continue
        *parents, leaf = new.split(".")
        target = out
        for part in parents:
            target = target.setdefault(part, {})
        target.setdefault(leaf, value)
    return out


def stacked_state(state: dict, names: dict[str, dict]) -> dict:
    """A stacked-path checkpoint of the earlier layout (parameters as lists in module order,
    one noise stream dict) in today's (by name): runs trained before 2026-12-14 stay
    loadable. ``names``: today's parameter names per group (``actor``, ``critic``)."""
    if "params" not in state:
        state = _named_layout(state, names)
    return {
        **state,
        "exploration": exploration_state(state["exploration"]),
        "lr_scale": learning_rate_scales(state),
    }


def _named_layout(state: dict, names: dict[str, dict]) -> dict:
    """A state of the earlier layout with its parameters by name and its noise streams in
    an exploration state, as today's keeps them."""

    def named(actor: list, critic: list) -> dict:
        return {
            "actor": dict(zip(names["actor"], actor, strict=True)),
            "critic": dict(zip(names["critic"], critic, strict=True)),
        }

    n = len(names["actor"])
    streams = state["streams"]
    return {
        **state,
        "params": named(state["actor"], state["critic"]),
        "target": named(state["target_actor"], state["target_critic"]),
        "adam": {k: named(v[:n], v[n:]) for k, v in state["adam"].items()},
        "exploration": {
            "episodes": state["episodes"],
            "streams": {
                k.removeprefix("noise/"): v for k, v in streams.items() if k.startswith("noise/")
            },
        },
        "streams": {"sample": streams["sample"]},
    }


def learning_rate_scales(state: dict) -> torch.Tensor:
    """A stacked state's per-seed share of its learning rates, (S,) in double: ones for one
    saved before learner.lr_anneal_frames existed (its rates were constant, and the
    schedule is the learner's identity, which a resume cannot change)."""
    if "lr_scale" in state:
        return state["lr_scale"]
    updates = state["updates"]
    return torch.ones(updates.shape[0], dtype=torch.float64, device=updates.device)


def exploration_state(state: dict) -> dict:
    """An exploration state (``mdac.agents.exploration.Exploration``) in today's format: one
    written before noise.anneal_frames holds no step counts. Its run annealed in episodes,
    and a resume cannot change the schedule (noise.* is its identity), so zeros are exact."""
    if "frames" in state:
        return state
    return {**state, "frames": [0] * len(state["episodes"])}


def world_of_unrecorded_run(cfg, job: Path):
    """The world of a run that recorded none (before the turn rate became a setting), as the
    report reads it: its config's layout file (beside the job where the path is relative to
    it) with its maze settings, at the 6deg turn rate all those runs drove at."""
    from envs.layout import resolve_layout

    layout = str(cfg.maze.layout)
    if not Path(layout).exists() and (job / layout).exists():
        layout = str(job / layout)
    overrides = {k: v for k, v in (cfg.maze.get("settings") or {}).items() if v is not None}
    overrides.setdefault("max_turn_deg", 6.0)  # runs that recorded no world ran at 6deg
    return resolve_layout(layout, cfg.speed, **overrides)


def shipped_turns(layout) -> dict | None:
    """The turns of a world recorded before layouts listed them (``MazeLayout.turns``): those
    of the shipped layout of the same name whose walls are equal; None where there is none
    (a user's maze, or walls that differ from the shipped ones)."""
    import numpy as np

    from envs.layout import available_mazes, load_layout

    if layout.name not in available_mazes():
        return None
    shipped = load_layout(layout.name)
    same = len(shipped.walls) == len(layout.walls) and all(
        np.array_equal(a, b) for a, b in zip(shipped.walls, layout.walls, strict=True)
    )
    return shipped.turns if same else None
