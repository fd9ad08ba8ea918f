"""Which runs can share one process: the keys whose values may differ between the members
of one stacked group, and the group key that every other key makes up.

A stacked process trains S seeds of one method as ``(S, K, ...)`` tensors
(``mdac.agents.stacked``). A key whose value changes no tensor's shape can differ per seed
when the code that uses it takes a per-seed tensor of shape (S, 1, ...) in place of a
Python float: those keys are ``MEMBER_VALUES``, each listed because its user takes such a
tensor (the learner's update, the exploration noise, the stored reward, the world's speed
per robot). Every other key of the schema makes separate groups: shapes (replay size,
batch size, widths), the method, the world, and whatever is not known to be a value (the
safe default: a new key separates groups until its user learns to take a tensor).

``group_key(config)``: configs with equal keys can share a process; ``group_configs``
partitions a list of jobs into such groups (a job that cannot batch with the others gets a
group of its own, logged, never an error); ``is_member_value`` answers for one dotted key
and fails naming a key the schema does not have.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Hashable, Iterable, Sequence

from mdac.config.run_config import RunConfig
from mdac.config.sections import ConfigError

log = logging.getLogger(__name__)

# The keys that may differ between the members of one group (a key or a whole section).
MEMBER_VALUES = (
    "seed",  # each member's seeds are slots of the stack
    "seeds",
    "speed",  # v0: a speed per robot in the physics (envs.physics.MazePhysics)
    "maze.settings.v0",  # v0 too, as a setting of the maze
    "learner.gamma",  # the learner's values: per-module tensors in the stacked update
    "learner.tau",
    "learner.lr_actor",
    "learner.lr_critic",
    "learner.adam_betas",
    "learner.adam_eps",
    "learner.lr_anneal_frames",  # the rates' schedule: per seed, set as its episodes end
    "learner.lr_end_scale",
    "noise.sigma_init",  # the noise schedule: per seed and module (mdac.agents.exploration)
    "noise.sigma_end",
    "noise.anneal_episodes",
    "noise.anneal_frames",
    "noise.per_module",
    "maze.noise_anneal_episodes",  # only the default of noise.anneal_episodes
    "reward.name",  # names what the weights say (shared: all zero)
    "reward.progress",  # per-seed weights of the stored reward (mdac.agents.storage)
    "reward.arrival",  # per-seed, as the progress weights
    "worker.preactivation_l2",  # a per-module value of the stacked update, as gamma
)


def _leaves(cls, prefix: str = "") -> dict[str, bool]:
    """Every dotted key of the schema -> whether it is a free mapping (``maze.settings``:
    its entries are keys below it)."""
    keys = {}
    for f in dataclasses.fields(cls):
        key = prefix + f.name
        factory = f.default_factory
        section = factory() if factory is not dataclasses.MISSING else None
        if dataclasses.is_dataclass(section):
            keys.update(_leaves(type(section), key + "."))
        else:
            keys[key] = isinstance(section, dict)
    return keys


SCHEMA_KEYS = _leaves(RunConfig)


def _known(key: str) -> str | None:
    """The schema key (or section) ``key`` names or lies inside, None if it names none."""
    if key in SCHEMA_KEYS:
        return key
    if any(k.startswith(key + ".") for k in SCHEMA_KEYS):
        return key  # a section
    for k, mapping in SCHEMA_KEYS.items():
        if mapping and key.startswith(k + "."):
            return k
    return None


def _covered(key: str) -> bool:
    return any(key == v or key.startswith(v + ".") for v in MEMBER_VALUES)


for _key in MEMBER_VALUES:  # a misspelt entry fails at import, by name
    if _known(_key) is None:
        raise ConfigError(f"MEMBER_VALUES names {_key!r}, which is not a key of the run config")


def is_member_value(key: str) -> bool:
    """May ``key`` (dotted, as a user types it) differ between members of one group? A
    section is a value only if every key in it is; a key the schema lacks fails by name."""
    known = _known(key)
    if known is None:
        raise ConfigError(f"{key}: not a key of the run config")
    if known != key:  # an entry of a free mapping (maze.settings.v0)
        return _covered(key)
    return all(_covered(k) for k in SCHEMA_KEYS if k == key or k.startswith(key + "."))


def _hashable(value) -> Hashable:
    if isinstance(value, dict):
        return tuple(sorted((k, _hashable(v)) for k, v in value.items()))
    if isinstance(value, (list, tuple)):
        return tuple(_hashable(v) for v in value)
    return value


def _flat(config: RunConfig) -> dict[str, Hashable]:
    """Every key of the schema with its value; a free mapping's entries as keys below it."""
    raw, flat = dataclasses.asdict(config), {}
    for key, mapping in SCHEMA_KEYS.items():
        node = raw
        for part in key.split("."):
            node = node[part]
        if mapping:
            flat.update({f"{key}.{k}": _hashable(v) for k, v in sorted(node.items())})
        else:
            flat[key] = _hashable(node)
    return flat


def _shared(config: RunConfig) -> dict[str, Hashable]:
    if not isinstance(config, RunConfig):
        raise TypeError(f"a group's member is a RunConfig, got {type(config).__name__}")
    return {k: v for k, v in _flat(config).items() if not _covered(k)}


def group_key(config: RunConfig) -> tuple:
    """What a group shares: every key that is not a member value, with its value."""
    return tuple(_shared(config).items())


def separating_keys(a: RunConfig, b: RunConfig) -> list[str]:
    """The keys that put ``a`` and ``b`` in separate groups (empty: they can share one)."""
    x, y = _shared(a), _shared(b)
    return [k for k in sorted(x.keys() | y.keys()) if x.get(k, _ABSENT) != y.get(k, _ABSENT)]


_ABSENT = object()


def check_group(configs: Sequence[RunConfig]) -> list[RunConfig]:
    """``configs`` as one group, or a ConfigError naming the keys that separate them."""
    configs = list(configs)
    if not configs:
        raise ConfigError("a group needs at least one member config")
    for i, other in enumerate(configs[1:], 1):
        keys = separating_keys(configs[0], other)
        if keys:
            raise ConfigError(
                f"member {i} cannot share a process with member 0: they differ in "
                f"{', '.join(keys)} (group the jobs with group_configs)"
            )
    if len(configs) > 1 and not configs[0].train.stacked:
        raise ConfigError(
            "train.stacked=false trains one seed per process: members need train.stacked=true"
        )
    return configs


def group_indices(configs: Sequence[RunConfig]) -> list[list[int]]:
    """The jobs ``configs`` as groups (the jobs' indices) that can each share a process, in
    the order of their first member. Each config is checked first (a bad value fails by
    name, before anything is written); a job that cannot batch with the others gets a group
    of its own (logged). A job on the reference path (``train.stacked=false``) is
    always alone."""
    configs = [c.check() for c in configs]
    groups: dict[Hashable, list[int]] = {}
    for i, config in enumerate(configs):
        key = group_key(config) if config.train.stacked else ("alone", i)
        groups.setdefault(key, []).append(i)
    for members in list(groups.values())[1:]:
        first = members[0]
        if not configs[first].train.stacked:
            log.info("job %d: a group of its own (train.stacked=false)", first)
            continue
        why = separating_keys(configs[0], configs[first])
        log.info("job %d: a group of its own (differs from job 0 in %s)", first, ", ".join(why))
    return list(groups.values())


def group_configs(configs: Iterable[RunConfig]) -> list[list[RunConfig]]:
    """``group_indices`` as the groups' configs."""
    configs = list(configs)
    return [[configs[i] for i in members] for members in group_indices(configs)]


def group_seeds(configs: Sequence[RunConfig]) -> list[int]:
    """The stack's seeds: each member's, member after member (they may repeat)."""
    return [seed for config in configs for seed in config.seed_list]


def per_seed(configs: Sequence[RunConfig]) -> list[RunConfig]:
    """The member config of each slot of the stack (``group_seeds``' order)."""
    return [config for config in configs for _ in config.seed_list]
