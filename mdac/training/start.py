"""Starting a run, in one place: the config checked, the run directory locked, the world
built, and the decision fresh / resume / finished, all before anything of the run is written.

A resume continues only the same run (the keys that make a run what it is, ``identity_keys``:
budgets and intervals may change) in the same world (its recorded digest), from its
checkpoint; a run that has finished its budget is left as it is.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

import torch

from envs.layout import MazeLayout
from envs.levels import LevelSet
from mdac.config import ConfigError, RunConfig, identity_keys, select
from mdac.record.checkpoint import counters_of, read_checkpoint
from mdac.record.directory import CHECKPOINT, RunDirectory
from mdac.record.files import read_summary
from mdac.record.lock import run_lock
from mdac.record.provenance import code_version, world_changes, world_record
from mdac.record.upgrade import stored_config
from mdac.training.builders import make_layout

log = logging.getLogger(__name__)


class RunExists(FileExistsError):
    """A fresh run asked for in a directory that holds one (``resume=true`` continues it)."""


class RunStart(NamedTuple):
    """Where a run starts from, all checked before anything of it is written."""

    config: RunConfig
    directory: RunDirectory
    layout: MazeLayout | LevelSet  # its world: one layout, or a family's training levels
    world: dict  # ... as the run records it
    code: dict  # the code this process runs
    restored: dict | None  # the checkpoint it continues (None: a fresh run)
    finished: dict | None  # the summary of a run that has finished its budget, else None


@contextlib.contextmanager
def start_run(config: RunConfig, run_dir: str | Path) -> Iterator[RunStart]:
    """Check ``config``, hold ``run_dir``'s lock for the block, and say where the run
    starts: fresh, from its checkpoint (``config.resume``), or finished (``finished``
    holds its summary, and nothing is to be written)."""
    config.check()
    if config.threads is not None:
        torch.set_num_threads(config.threads)
    directory = RunDirectory.of(run_dir, config.seed_list)
    with run_lock(directory.path):
        layout = make_layout(config)
        world = world_record(layout)
        restored = load_resume_point(directory, config, world)
        yield RunStart(
            config,
            directory,
            layout,
            world,
            code_version(),
            restored,
            _finished_summary(config, directory, restored),
        )


def _finished_summary(config: RunConfig, directory: RunDirectory, restored) -> dict | None:
    """The summary of a run that has finished its budget (resuming it changes nothing, and
    writes nothing), else None."""
    if restored is None or not directory.summary.exists():
        return None
    if not all(spent(config, c) for c in counters_of(restored).seeds):
        return None
    log.info("%s has finished its budget: left as it is", directory.path)
    return read_summary(directory.summary)


def spent(config: RunConfig, counters) -> bool:
    """Has a seed (its ``SeedCounters``) used its episode or frame budget?"""
    frames = config.train.frames
    return counters.episodes >= config.train.episodes or (
        frames is not None and counters.frames >= frames
    )


def load_resume_point(directory: RunDirectory, config: RunConfig, world: dict) -> dict | None:
    """The checkpoint to continue from (None: start fresh), once it is known to be the same
    run in the same world. Refuses to start over a run that exists unless ``config.resume``."""
    path, run_dir = directory.checkpoint, directory.path
    if not path.exists():
        if config.resume:
            log.info("resume=true but no checkpoint in %s: starting fresh", run_dir)
        return None
    if not config.resume:
        raise RunExists(
            f"{run_dir} already holds a run ({CHECKPOINT}). Pass resume=true to continue it, "
            "or choose another directory with hydra.run.dir=..."
        )
    restored = read_checkpoint(path)  # load_state_dict copies to the device
    _check_same_run(restored["settings"], config)
    _check_same_world(restored.get("world"), world)
    return restored


def _check_same_run(saved: dict, config: RunConfig) -> None:
    """Both read as today's config (so keys added since fill in alike), then compared on
    the keys that make a run what it is (``identity_keys``)."""
    before, now = dataclasses.asdict(stored_config(saved)), dataclasses.asdict(config)
    changed = {}  # the leaf keys (noise.per_module.manager.sigma_init), not whole sections
    for key in identity_keys():
        old, new = _leaves(select(before, key), key), _leaves(select(now, key), key)
        changed |= {
            k: (old.get(k), new.get(k)) for k in old.keys() | new.keys() if old.get(k) != new.get(k)
        }
    if changed:
        detail = ", ".join(f"{k}: {a!r} -> {b!r}" for k, (a, b) in sorted(changed.items()))
        raise ConfigError(
            f"resume=true with settings that differ from the checkpoint's: {detail} (what "
            "shaped the run so far stays; only budgets and intervals may change)"
        )


def _leaves(node, key: str) -> dict:
    """A config value as ``{dotted key: leaf}``."""
    if not (isinstance(node, dict) and node):
        return {key: node}
    out = {}
    for name, sub in node.items():
        out |= _leaves(sub, f"{key}.{name}")
    return out


def _check_same_world(saved: dict | None, now: dict) -> None:
    if saved is None:
        raise ConfigError(
            "the checkpoint records no world (written before runs stored theirs): "
            "it cannot be resumed safely; start a new run"
        )
    changes = world_changes(saved, now)
    if changes:
        raise ConfigError(
            f"resume=true in a different world than the checkpoint's ({saved['source']}): "
            + "; ".join(changes)
        )
