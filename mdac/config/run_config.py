"""The whole run config, ``RunConfig``: its sections, the checks of ranges and combinations
across them, what a resumed run must share (``identity_keys``), and building one from a
mapping or from overrides without Hydra (``make_config``).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from envs.layout import FLOAT32_MAX
from mdac.config.sections import (
    REWARDS,
    AlgorithmConfig,
    CheckpointConfig,
    ConfigError,
    EvalConfig,
    LearnerConfig,
    LoggerConfig,
    MazeConfig,
    NetworkConfig,
    NoiseConfig,
    ObsConfig,
    RewardConfig,
    TrainConfig,
    ValidationConfig,
    identity_field,
    section_field,
)
from mdac.methods import METHODS, Method

FLOAT32_TINY = float(np.finfo(np.float32).tiny)  # below it a value rounds to 0 in float32
# The run's keys whose null takes the maze's value: the run's key -> the maze's.
MAZE_DEFAULTS = {
    "train.episodes": "maze.episodes",
    "noise.anneal_episodes": "maze.noise_anneal_episodes",
}


@dataclasses.dataclass
class RunConfig:
    seed: int = identity_field(0)  # seeds torch, numpy and random (the first seed, with seeds > 1)
    seeds: int = identity_field(1)  # train seeds seed..seed+seeds-1 in one process, batched
    speed: float | None = identity_field(None)  # default speed v0; null: the maze's own
    device: str = "cpu"  # torch device of the env, networks and replay buffers (e.g. cuda)
    # torch.set_num_threads; null: torch's (one per core). 1: at these network sizes one
    # thread is the fastest quiet and 6x faster beside a busy process (docs/performance.md)
    threads: int | None = 1
    experiment: str | None = None  # the experiment preset's name (conf/experiment/)
    resume: bool = False  # continue from the checkpoint in the run directory
    maze: MazeConfig = section_field(MazeConfig)
    # what acts
    method: Method = identity_field(factory=lambda: dataclasses.replace(METHODS["mdac"]))
    train: TrainConfig = section_field(TrainConfig)
    learner: LearnerConfig = identity_field(factory=LearnerConfig)  # one set for every module
    # conf/worker/: the learning algorithm of every module (manager and workers), ddpg or td3
    worker: AlgorithmConfig = identity_field(factory=AlgorithmConfig)
    reward: RewardConfig = identity_field(factory=RewardConfig)  # conf/reward/: shared, per_module
    obs: ObsConfig = identity_field(factory=ObsConfig)  # what the robot senses beyond the rays
    network: NetworkConfig = identity_field(factory=NetworkConfig)  # every actor and critic
    noise: NoiseConfig = identity_field(factory=NoiseConfig)  # the exploration it trained with
    eval: EvalConfig = section_field(EvalConfig)
    validation: ValidationConfig = section_field(ValidationConfig)  # held-out figures at the end
    checkpoint: CheckpointConfig = section_field(CheckpointConfig)
    logger: LoggerConfig = section_field(LoggerConfig)

    def __post_init__(self):
        # The maze's budgets are the defaults of the run's (null: take the maze's).
        for key, maze_key in MAZE_DEFAULTS.items():
            section, name = key.split(".")
            if getattr(getattr(self, section), name) is None:
                setattr(getattr(self, section), name, getattr(self.maze, maze_key.split(".")[1]))

    @property
    def seed_list(self) -> list[int]:
        return [self.seed + i for i in range(self.seeds)]

    def check(self) -> RunConfig:
        """Ranges and combinations (the schema has checked the types). Returns ``self``."""
        t = self.train
        if self.maze.episodes < 1 or self.maze.noise_anneal_episodes < 0:
            raise ConfigError(
                f"maze.episodes must be >= 1 and maze.noise_anneal_episodes >= 0, got "
                f"{self.maze.episodes} and {self.maze.noise_anneal_episodes}"
            )
        for key, value in (
            ("train.episodes", t.episodes),
            ("train.num_envs", t.num_envs),
            ("eval.episodes", self.eval.episodes),
            ("seeds", self.seeds),
        ):
            if value < 1:
                raise ConfigError(f"{key} must be >= 1, got {value}")
        for key, value in (
            ("train.updates_per_step", t.updates_per_step),
            ("eval.interval", self.eval.interval),
            ("checkpoint.interval", self.checkpoint.interval),
        ):
            if value < 0:
                raise ConfigError(f"{key} must be >= 0, got {value}")
        if self.threads is not None and self.threads < 1:
            raise ConfigError(f"threads must be >= 1 or null, got {self.threads}")
        if not 0 <= self.seed < 2**32 - self.seeds:
            raise ConfigError(f"seed must be in [0, 2^32 - seeds), got {self.seed}")
        if t.frames is not None and t.frames < 1:
            raise ConfigError(f"train.frames must be >= 1 or null, got {t.frames}")
        if self.speed is not None and not (math.isfinite(self.speed) and self.speed > 0):
            raise ConfigError(f"speed must be > 0, got {self.speed}")
        self._check_world()
        self._check_noise()
        self._check_reward()
        if self.seeds > 1 and not t.stacked:
            raise ConfigError(
                f"seeds={self.seeds} needs train.stacked=true (the reference path "
                "trains one seed per process)"
            )
        try:
            self.learner.check()
            self.worker.check()
            self.network.check()
            self.logger.check()
            self.validation.check()
        except ValueError as err:
            raise ConfigError(str(err)) from None
        self._check_float32()  # last: the checks above name a nan or inf by their own rule
        return self

    def _check_float32(self) -> None:
        """Every number of the run lands in float32 tensors (networks, noise, rewards, the
        world): one finite in float64 but not in float32 (``noise.sigma_init=1e39``) would
        only fail after the run's files are written, so it is refused here, by key."""

        def walk(node, key: str):
            if isinstance(node, dict):
                for k, v in node.items():
                    walk(v, f"{key}.{k}" if key else str(k))
            elif isinstance(node, (list, tuple)):
                for i, v in enumerate(node):
                    walk(v, f"{key}[{i}]")
            elif isinstance(node, float) and not (math.isfinite(node) and abs(node) <= FLOAT32_MAX):
                raise ConfigError(
                    f"{key}={node!r}: not a finite float32 number (|x| <= "
                    f"{FLOAT32_MAX:.4g}), the precision it is used in"
                )

        walk(dataclasses.asdict(self), "")
        if self.learner.adam_eps < FLOAT32_TINY:  # would round to 0 in float32
            raise ConfigError(
                f"learner.adam_eps={self.learner.adam_eps!r}: below float32's "
                f"smallest normal number {FLOAT32_TINY:.4g}"
            )

    def _check_world(self) -> None:
        """One world: a layout, or a family's levels (their parameters are checked where the
        levels are made, ``mdac.training.builders.make_layout``, before anything is written)."""
        from envs.generation import FAMILIES
        from envs.levels import INFINITE, TEST_START

        m = self.maze
        if m.family is None:
            if m.layout is None:
                raise ConfigError("maze.layout=null needs maze.family (e.g. maze=corridor)")
            if m.levels is not None or m.family_parameters:
                raise ConfigError(
                    f"maze.levels / maze.family_parameters need maze.family; "
                    f"maze.layout={m.layout!r} is one drawn maze"
                )
            return
        if m.family not in FAMILIES:
            raise ConfigError(f"maze.family={m.family!r}: expected one of {sorted(FAMILIES)}")
        if m.layout is not None:
            raise ConfigError(
                f"maze.layout={m.layout!r} and maze.family={m.family!r}: a run "
                "has one world (maze.layout=null for generated levels)"
            )
        levels = m.levels
        if levels != INFINITE and (
            isinstance(levels, bool) or not isinstance(levels, int) or not 1 <= levels <= TEST_START
        ):
            raise ConfigError(
                f"maze.levels={levels!r}: expected a number of training levels "
                f"in [1, {TEST_START}] or {INFINITE!r}"
            )

    def _check_reward(self) -> None:
        r = self.reward
        if r.name not in REWARDS:
            raise ConfigError(f"reward.name={r.name!r}: expected one of {list(REWARDS)}")
        weighted = {m: w for m, w in r.weights().items() if w != 0}
        for m, w in r.weights().items():
            if not math.isfinite(w):
                raise ConfigError(f"reward.progress.{m} must be finite, got {w}")
        if not math.isfinite(r.arrival):
            raise ConfigError(f"reward.arrival must be finite, got {r.arrival}")
        if r.name == "shared" and weighted:
            keys = ", ".join(f"reward.progress.{m}={w}" for m, w in weighted.items())
            raise ConfigError(f"{keys} needs reward=per_module (reward=shared is the paper's)")
        if r.name == "per_module" and not weighted:
            raise ConfigError("reward=per_module needs a reward.progress.<module> weight != 0")
        for m in weighted:
            if m not in self.method.modules:
                raise ConfigError(
                    f"reward.progress.{m} is set, but method {self.method.name} has no {m} "
                    f"module (its modules: {list(self.method.modules)})"
                )

    def _check_noise(self) -> None:
        for module in dataclasses.asdict(self.noise.per_module):
            own = self.noise.own(module)
            if own and module not in self.method.modules:
                raise ConfigError(
                    f"noise.per_module.{module} is set, but method {self.method.name} has no "
                    f"{module} module (its modules: {list(self.method.modules)})"
                )
            # Name the module's own keys only where it set the values that are wrong.
            sigma_own = "sigma_init" in own or "sigma_end" in own
            where = f"noise.per_module.{module}" if sigma_own else "noise"
            n = self.noise.schedule(module)
            sigmas = (n["sigma_init"], n["sigma_end"])
            if not all(map(math.isfinite, sigmas)) or not 0 <= sigmas[1] <= sigmas[0]:
                raise ConfigError(
                    f"{where}: need 0 <= sigma_end <= sigma_init, got sigma_init="
                    f"{sigmas[0]}, sigma_end={sigmas[1]}"
                )
            if n["anneal_episodes"] < 0:
                key = f"noise.per_module.{module}" if "anneal_episodes" in own else "noise"
                raise ConfigError(f"{key}.anneal_episodes must be >= 0, got {n['anneal_episodes']}")
            if n["anneal_frames"] is not None and n["anneal_frames"] < 1:
                key = f"noise.per_module.{module}" if "anneal_frames" in own else "noise"
                raise ConfigError(
                    f"{key}.anneal_frames must be >= 1 or null (anneal in episodes), got "
                    f"{n['anneal_frames']}"
                )
            if n["anneal_frames"] is not None and "anneal_episodes" in own:
                raise ConfigError(
                    f"noise.per_module.{module}.anneal_episodes={own['anneal_episodes']} would "
                    f"be set aside: {module}'s noise anneals over anneal_frames="
                    f"{n['anneal_frames']} env steps (set noise.per_module.{module}.anneal_frames "
                    "instead)"
                )


def identity_keys(cls=RunConfig, prefix: str = "") -> list[str]:
    """The dotted keys a resumed run must share with its checkpoint (the fields marked
    ``identity``; a marked section counts as a whole)."""
    keys = []
    for f in dataclasses.fields(cls):
        key = prefix + f.name
        if f.metadata.get("identity"):
            keys.append(key)
        elif isinstance(f.default_factory, type) and dataclasses.is_dataclass(f.default_factory):
            keys += identity_keys(f.default_factory, key + ".")
    return keys


def free_keys() -> list[str]:
    """The dotted keys a resumed run may change, what ``identity_keys`` leaves: budgets,
    intervals and how the run is executed (a section all of whose keys are free counts as a
    whole too, ``eval``). A maze key that is the default of an identity key
    (``maze.noise_anneal_episodes``, ``noise.anneal_episodes``'s) is not free."""
    identity = identity_keys()
    fed = [m for k, m in MAZE_DEFAULTS.items() if any(_within(k, i) for i in identity)]
    bound = identity + fed
    return [
        k for k in _all_keys(RunConfig) if not any(_within(b, k) or _within(k, b) for b in bound)
    ]


def mapping_keys() -> list[str]:
    """The dotted keys of the config's free-form mappings (``maze.settings``): a key a run
    does not set in one is not recorded, its value the default (null: the layout's own)."""
    return [prefix + f.name for prefix, f in _all_fields(RunConfig) if f.default_factory is dict]


def _all_fields(cls, prefix: str = ""):
    """(prefix, field) of every field of a config class, its sections' included."""
    for f in dataclasses.fields(cls):
        yield prefix, f
        if isinstance(f.default_factory, type) and dataclasses.is_dataclass(f.default_factory):
            yield from _all_fields(f.default_factory, prefix + f.name + ".")


def _all_keys(cls) -> list[str]:
    """Every dotted key of a config class, its sections and theirs included."""
    return [prefix + f.name for prefix, f in _all_fields(cls)]


def _within(key: str, section: str) -> bool:
    return key == section or key.startswith(section + ".")


def select(node: dict, key: str):
    """The value at a dotted key of a config's ``dataclasses.asdict``."""
    for part in key.split("."):
        node = node[part]
    return node


def put(node: dict, key: str, value) -> None:
    """``value`` at a dotted key of a nested mapping, the sections on the way made as needed
    (``select``'s inverse)."""
    *parents, leaf = key.split(".")
    for part in parents:
        node = node.setdefault(part, {})
    node[leaf] = value


def config_from_dict(raw: dict) -> RunConfig:
    """A nested mapping (a resolved ``conf/`` composition, or a checkpoint's record) -> the
    typed config. ``method`` may be a built-in method's name. A type error names its key."""
    raw = dict(raw)
    if isinstance(raw.get("method"), str):
        if raw["method"] not in METHODS:
            raise ConfigError(f"method={raw['method']!r}: expected one of {sorted(METHODS)}")
        raw["method"] = dataclasses.asdict(METHODS[raw["method"]])
    try:
        merged = OmegaConf.merge(OmegaConf.structured(RunConfig), raw)
        return OmegaConf.to_object(merged)
    except OmegaConfBaseException as err:
        raise ConfigError(omegaconf_message(err)) from None
    except ValueError as err:  # a section's own validation (e.g. the method's modules)
        raise ConfigError(str(err)) from None


def make_config(*overrides: str) -> RunConfig:
    """The default run with Hydra-style overrides (``"train.episodes=3"``,
    ``"network.hidden=[8]"``, ``"method=ddpg"``), for code and tests that run without Hydra.
    Of the config groups only ``method`` is known here (the built-in methods); the others
    are files of conf/, which Hydra reads (``train.py``)."""
    for item in overrides:
        group = item.split("=", 1)[0]
        if group in ("maze", "worker", "reward", "logger", "variant", "+variant"):
            raise ConfigError(
                f"{item}: make_config does not read the conf/{group.lstrip('+')}/ options; set "
                f"the section's keys (e.g. maze.layout=maze3 maze.name=maze3 "
                f"maze.episodes=3000) or compose with Hydra (train.py)"
            )
    dotlist = OmegaConf.to_container(OmegaConf.from_dotlist(list(overrides)))
    return config_from_dict(dotlist)


def omegaconf_message(err: OmegaConfBaseException) -> str:
    key = getattr(err, "full_key", None)
    text = str(err).split("\n")[0]
    return f"{key}: {text}" if key else text
