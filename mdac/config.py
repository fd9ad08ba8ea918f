"""The run config's schema: every key, its type, its default and its one-line help, once.

These dataclasses mirror ``conf/`` and are what Hydra checks it against (``train.py``
registers ``RunConfig`` in the ConfigStore as ``run_schema``): a value of the wrong type
fails at composition, naming its key (``full_key: train.frames``). ``RunConfig.check`` then
refuses bad ranges and combinations, again by key. The defaults are the default run (mdac on
maze1 with the paper's settings); the group options (``conf/maze``, ``conf/method``,
``conf/logger``) fill their sections. Without Hydra (tests, scripts, evaluation) a config is
``RunConfig(...)`` or ``make_config("method=ddpg", "train.episodes=3")``.

A field marked ``identity`` is part of what a run *is*: a resumed run must share it with the
run that wrote the checkpoint (``identity_keys``).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from mdac.hierarchy import METHODS, Method
from mdac.learner import LearnerConfig, WorkerConfig
from mdac.modules import NetworkConfig


class ConfigError(ValueError):
    """A bad config value, named by its key as a user types it (``train.frames``)."""


def _identity(default=dataclasses.MISSING, factory=dataclasses.MISSING):
    """A field a resumed run must share with the run that wrote its checkpoint."""
    return dataclasses.field(default=default, default_factory=factory,
                             metadata={"identity": True})  # fmt: skip


def _section(cls):
    return dataclasses.field(default_factory=cls)


@dataclasses.dataclass
class MazeConfig:
    name: str = "maze1"  # the maze's name, in run directories and titles
    layout: str = _identity("maze1")  # a shipped layout name or the path to a layout .yaml
    episodes: int = 1000  # the paper's episode budget for this maze (train.episodes' default)
    noise_anneal_episodes: int = 800  # noise reaches sigma_end here (noise.anneal_episodes')
    # Overrides of the layout's settings (envs.layout.MazeSettings: step_reward,
    # collision_reward, success_divisor, max_steps, pose_in_obs, max_turn_deg); null keeps
    # the layout's value (and is dropped). Checked by the layout, which names the key.
    settings: dict[str, Any] = _identity(factory=dict)

    def __post_init__(self):
        self.settings = {k: v for k, v in self.settings.items() if v is not None}
        # A relative layout path is made absolute, so the run records where its maze came from.
        if Path(self.layout).suffix in (".yaml", ".yml"):
            self.layout = str(Path(self.layout).resolve())


@dataclasses.dataclass
class TrainConfig:
    episodes: int | None = None  # episode budget per seed; null: the maze's (maze.episodes)
    frames: int | None = None  # optional cap on env steps x robots; whichever ends first
    num_envs: int = _identity(1)  # robots collecting in parallel for each seed (paper: 1)
    updates_per_step: int = 1  # gradient steps per module per env step (update-to-data ratio)
    compile_physics: bool = True  # torch.compile the maze step (~10 s once; eager if no compiler)
    # The stacked fast path, all modules (and seeds) in one update; false: the reference
    # path, one TorchRL DDPGLoss per module (one seed per process).
    fused_update: bool = _identity(True)
    compile_update: bool = True  # torch.compile the fused update (~10 s once)
    progress: bool = True  # tqdm progress bar


@dataclasses.dataclass
class ModuleNoise:  # one module's schedule; null: the shared value (noise.sigma_init, ...)
    sigma_init: float | None = None
    sigma_end: float | None = None
    anneal_episodes: int | None = None


@dataclasses.dataclass
class PerModuleNoise:
    manager: ModuleNoise = _section(ModuleNoise)  # M0's gate decisions
    steer: ModuleNoise = _section(ModuleNoise)  # M1, the steering worker
    speed: ModuleNoise = _section(ModuleNoise)  # M2, the speed worker


@dataclasses.dataclass
class NoiseConfig:  # Gaussian exploration noise on every module's action
    sigma_init: float = 0.5  # standard deviation at the start
    sigma_end: float = 0.0  # ... decaying linearly to this
    anneal_episodes: int | None = None  # over this many episodes; null: the maze's
    # Each module's own schedule, where set (e.g. noise.per_module.manager.sigma_init=0.2)
    per_module: PerModuleNoise = _section(PerModuleNoise)

    def own(self, module: str) -> dict:
        """The values ``noise.per_module.<module>`` sets (the others are the shared ones)."""
        return {k: v for k, v in dataclasses.asdict(getattr(self.per_module, module)).items()
                if v is not None}  # fmt: skip

    def schedule(self, module: str) -> dict:
        """``module``'s sigma_init, sigma_end and anneal_episodes."""
        shared = {k: getattr(self, k) for k in ("sigma_init", "sigma_end", "anneal_episodes")}
        return shared | self.own(module)


@dataclasses.dataclass
class ObsConfig:
    target: bool = _identity(False)  # append the target's bearing and distance (3 values)


@dataclasses.dataclass
class ModuleWeights:
    manager: float = 0.0
    steer: float = 0.0
    speed: float = 0.0


REWARDS = ("shared", "per_module")


@dataclasses.dataclass
class RewardConfig:
    # shared: every module learns from the maze's reward (the paper); per_module: each module
    # also gets its own term, ``progress.<module>`` x the step's geodesic progress toward the
    # target (envs.physics.MazePhysics: sums to ~1 over an episode that reaches the target)
    name: str = "shared"
    progress: ModuleWeights = _section(ModuleWeights)

    def weights(self) -> dict[str, float]:
        return dataclasses.asdict(self.progress)


@dataclasses.dataclass
class EvalConfig:
    interval: int = 10  # greedy evaluation every this many episodes (0: never)
    episodes: int = 1  # greedy episodes per evaluation (world and policy are deterministic)


@dataclasses.dataclass
class CheckpointConfig:
    interval: int = 50  # episodes between checkpoints; one is always written at the end


@dataclasses.dataclass
class LoggerConfig:
    backend: str = "csv"  # csv, tensorboard or wandb (TorchRL loggers under <run dir>/logs)
    project: str = "mdac"  # wandb project
    mode: str = "offline"  # wandb: offline (sync later), online or disabled
    group: str | None = None  # wandb group (conf/logger/wandb.yaml: the experiment's name)


@dataclasses.dataclass
class RunConfig:
    seed: int = _identity(0)  # seeds torch, numpy and random (the first seed, with seeds > 1)
    seeds: int = _identity(1)  # train seeds seed..seed+seeds-1 in one process, batched
    speed: float | None = _identity(None)  # default speed v0; null: the maze's own
    device: str = "cpu"  # torch device of the env, networks and replay buffers (e.g. cuda)
    threads: int | None = None  # torch.set_num_threads; null: torch's (1 suits parallel jobs)
    experiment: str | None = None  # the experiment preset's name (conf/experiment/)
    resume: bool = False  # continue from the checkpoint in the run directory
    maze: MazeConfig = _section(MazeConfig)
    method: Method = _identity(factory=lambda: dataclasses.replace(METHODS["mdac"]))  # what acts
    train: TrainConfig = _section(TrainConfig)
    learner: LearnerConfig = _identity(factory=LearnerConfig)  # one set for every module
    worker: WorkerConfig = _identity(factory=WorkerConfig)  # conf/worker/: ddpg or td3
    reward: RewardConfig = _identity(factory=RewardConfig)  # conf/reward/: shared, per_module
    obs: ObsConfig = _section(ObsConfig)  # what the robot senses beyond the paper's rays
    network: NetworkConfig = _identity(factory=NetworkConfig)  # every actor and critic
    noise: NoiseConfig = _section(NoiseConfig)
    eval: EvalConfig = _section(EvalConfig)
    checkpoint: CheckpointConfig = _section(CheckpointConfig)
    logger: LoggerConfig = _section(LoggerConfig)

    def __post_init__(self):
        # The maze's budgets are the defaults of the run's (null: take the maze's).
        if self.train.episodes is None:
            self.train.episodes = self.maze.episodes
        if self.noise.anneal_episodes is None:
            self.noise.anneal_episodes = self.maze.noise_anneal_episodes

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
        for key, value in (("train.updates_per_step", t.updates_per_step),
                           ("eval.interval", self.eval.interval),
                           ("checkpoint.interval", self.checkpoint.interval)):  # fmt: skip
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
        self._check_noise()
        self._check_reward()
        if self.seeds > 1 and not t.fused_update:
            raise ConfigError(
                f"seeds={self.seeds} needs train.fused_update=true (the reference path "
                "trains one seed per process)"
            )
        try:
            self.learner.check()
            self.worker.check()
            self.network.check()
        except ValueError as err:
            raise ConfigError(str(err)) from None
        return self

    def _check_reward(self) -> None:
        r = self.reward
        if r.name not in REWARDS:
            raise ConfigError(f"reward.name={r.name!r}: expected one of {list(REWARDS)}")
        weighted = {m: w for m, w in r.weights().items() if w != 0}
        for m, w in r.weights().items():
            if not math.isfinite(w):
                raise ConfigError(f"reward.progress.{m} must be finite, got {w}")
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


def select(node: dict, key: str):
    """The value at a dotted key of a config's ``dataclasses.asdict``."""
    for part in key.split("."):
        node = node[part]
    return node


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
        raise ConfigError(_omegaconf_message(err)) from None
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


def _omegaconf_message(err: OmegaConfBaseException) -> str:
    key = getattr(err, "full_key", None)
    text = str(err).split("\n")[0]
    return f"{key}: {text}" if key else text


# Where the settings of checkpoints written before this schema (one flat record) live now.
_FLAT_KEYS = {
    "maze": "maze.layout", "method": "method", "speed": "speed", "seed": "seed",
    "seeds": "seeds", "device": "device", "episodes": "train.episodes",
    "frames": "train.frames", "num_envs": "train.num_envs", "env_overrides": "maze.settings",
    "compile_physics": "train.compile_physics", "network": "network", "learner": "learner",
    "updates_per_step": "train.updates_per_step", "fused_update": "train.fused_update",
    "compile_update": "train.compile_update", "noise_sigma_init": "noise.sigma_init",
    "noise_sigma_end": "noise.sigma_end", "noise_anneal_episodes": "noise.anneal_episodes",
    "eval_interval": "eval.interval", "eval_episodes": "eval.episodes",
    "checkpoint_interval": "checkpoint.interval", "progress": "train.progress",
    "hidden": "network.hidden",  # before network.activation existed (ReLU)
}  # fmt: skip


def stored_config(raw: dict) -> RunConfig:
    """The config a checkpoint recorded (``dataclasses.asdict`` of it), including the flat
    settings records of earlier releases, read into today's schema."""
    if "train" not in raw:  # the flat record
        nested: dict = {}
        for name, value in raw.items():
            if name not in _FLAT_KEYS:
                raise ConfigError(f"unknown training setting {name!r} in a checkpoint")
            *parents, leaf = _FLAT_KEYS[name].split(".")
            node = nested
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = value
        maze = nested.setdefault("maze", {})
        maze["name"] = Path(str(maze.get("layout", "maze1"))).stem
        raw = nested
    return config_from_dict(raw)
