"""The sections of the run config: each key with its type, default and one-line help.

``RunConfig`` (``mdac.config.run_config``) composes them; conf/ fills them (each group option one
section). A section checks its own ranges (``check``), naming its keys as a user types them
(``learner.batch_size``).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)

# Keys under the names earlier releases gave them, old -> today's: a config that sets one is
# read as today's key, with a warning naming it (the section's ``__post_init__``); what runs
# recorded under an old name is read by mdac/record/upgrade.py.
RENAMED_KEYS = {"train.fused_update": "train.stacked"}


class ConfigError(ValueError):
    """A bad config value, named by its key as a user types it (``train.frames``)."""


def identity_field(default=dataclasses.MISSING, factory=dataclasses.MISSING):
    """A field a resumed run must share with the run that wrote its checkpoint."""
    return dataclasses.field(default=default, default_factory=factory, metadata={"identity": True})


def section_field(cls):
    """A section of the config, each of its keys marked (or not) on its own."""
    return dataclasses.field(default_factory=cls)


# network.activation: the hidden layers' nonlinearity, by its torch.nn class (the actor's
# output is always tanh; mdac.agents.networks builds the layers).
ACTIVATIONS = {
    "relu": "ReLU",
    "tanh": "Tanh",
    "elu": "ELU",
    "leaky_relu": "LeakyReLU",
    "gelu": "GELU",
    "silu": "SiLU",
}


@dataclasses.dataclass
class NetworkConfig:
    hidden: tuple[int, ...] = (100, 20)  # hidden widths of every actor and critic
    activation: str = "relu"  # hidden nonlinearity, one of ACTIVATIONS

    def __post_init__(self):
        self.hidden = tuple(self.hidden)

    def check(self) -> None:
        if not self.hidden or any(h < 1 for h in self.hidden):
            raise ValueError(
                f"network.hidden={list(self.hidden)}: need a non-empty list of positive widths"
            )
        if self.activation not in ACTIVATIONS:
            raise ValueError(
                f"network.activation={self.activation!r}: expected one of {sorted(ACTIVATIONS)}"
            )


# How a module stores the step that reaches max_steps (mdac.agents.storage.stored_terminal).
TIME_LIMITS = ("bootstrap", "terminal")


@dataclasses.dataclass
class LearnerConfig:
    buffer_size: int = 1000  # replay memory per module (transitions)
    batch_size: int = 16  # transitions per gradient step
    gamma: float = 0.9  # discount
    tau: float = 0.1  # soft target update: target <- (1 - tau) target + tau online
    lr_actor: float = 1e-4  # Adam's learning rate of every actor
    lr_critic: float = 1e-4  # ... and of every critic
    adam_betas: tuple[float, float] = (0.9, 0.999)  # Adam's moment decay rates
    adam_eps: float = 1e-8  # Adam's denominator term
    # both learning rates fall linearly over this many of a seed's env steps, set anew as
    # each episode ends (as the noise anneals); null: constant (the paper)
    lr_anneal_frames: int | None = None
    lr_end_scale: float = 0.0  # ... to this share of lr_actor and lr_critic, then held
    # the step that reaches max_steps, as stored: bootstrap (a truncation, as the env reports
    # it) or terminal (the episode's end; with obs.clock the robot sees it coming)
    time_limit: str = "bootstrap"

    def __post_init__(self):
        self.adam_betas = tuple(self.adam_betas)

    def lr_scale(self, frames: int) -> float:
        """The share of its learning rates a seed learns with after ``frames`` env steps:
        1 without ``lr_anneal_frames``, else falling linearly to ``lr_end_scale`` over them
        (a float: both update paths multiply the rates by it in double, as one run would)."""
        if self.lr_anneal_frames is None:
            return 1.0
        left = max(0.0, 1.0 - frames / self.lr_anneal_frames)  # the schedule's share still to go
        return self.lr_end_scale + (1.0 - self.lr_end_scale) * left

    def check(self) -> None:
        """Refuse values that would train nothing or diverge, naming ``learner.<key>``."""
        if self.buffer_size < 1:
            raise ValueError(f"learner.buffer_size must be >= 1, got {self.buffer_size}")
        if not 1 <= self.batch_size <= self.buffer_size:
            raise ValueError(
                f"learner.batch_size must be in [1, learner.buffer_size = {self.buffer_size}] "
                f"(a batch is drawn from the memory), got {self.batch_size}"
            )
        if not 0 <= self.gamma <= 1:  # also refuses nan
            raise ValueError(f"learner.gamma must be in [0, 1], got {self.gamma}")
        if not 0 < self.tau <= 1:
            raise ValueError(f"learner.tau must be in (0, 1], got {self.tau}")
        for name in ("lr_actor", "lr_critic"):
            lr = getattr(self, name)
            if not (math.isfinite(lr) and lr > 0):
                raise ValueError(f"learner.{name} must be a finite number > 0, got {lr}")
        if len(self.adam_betas) != 2 or not all(0 <= b < 1 for b in self.adam_betas):
            raise ValueError(
                f"learner.adam_betas must be two numbers in [0, 1), got {list(self.adam_betas)}"
            )
        if not (math.isfinite(self.adam_eps) and self.adam_eps > 0):
            raise ValueError(f"learner.adam_eps must be a finite number > 0, got {self.adam_eps}")
        if self.lr_anneal_frames is not None and self.lr_anneal_frames < 1:
            raise ValueError(
                f"learner.lr_anneal_frames must be >= 1 or null, got {self.lr_anneal_frames}"
            )
        if not 0 <= self.lr_end_scale <= 1:  # also refuses nan
            raise ValueError(f"learner.lr_end_scale must be in [0, 1], got {self.lr_end_scale}")
        if self.time_limit not in TIME_LIMITS:
            raise ValueError(
                f"learner.time_limit={self.time_limit!r}: expected one of {list(TIME_LIMITS)}"
            )


# The learning algorithms: one file each in mdac/agents/algorithms/, found by its name.
ALGORITHM_DIR = Path(__file__).resolve().parents[1] / "agents" / "algorithms"


def algorithm_names() -> list[str]:
    return sorted(p.stem for p in ALGORITHM_DIR.glob("*.py") if not p.stem.startswith("_"))


@dataclasses.dataclass
class AlgorithmConfig:
    """The learning algorithm of every module, manager and workers alike (the config's
    ``worker`` section, conf/worker/): DDPG (the paper) or TD3, which is DDPG with three
    tricks switched on (Fujimoto et al. 2018); each trick is a switch of its own."""

    name: str = "ddpg"  # mdac/agents/algorithms/<name>.py, conf/worker/<name>.yaml
    twin_critics: bool = False  # two critics; the target takes the smaller of their values
    policy_noise: float = 0.0  # std of the noise on the target action (target smoothing)
    noise_clip: float = 0.5  # ... clipped to +-noise_clip, then the action to [-1, 1]
    policy_delay: int = 1  # the actor and the targets update every policy_delay critic steps
    # adds this x the mean square of the actor's pre-tanh output to the actor's loss: its
    # gradient pulls a saturated tanh back where it has a slope (0: the paper's loss)
    preactivation_l2: float = 0.0

    @property
    def is_ddpg(self) -> bool:
        """Are TD3's loss tricks (twin critics, smoothing) off? The delay is the update's."""
        return not self.twin_critics and self.policy_noise == 0

    def check(self) -> None:
        if self.name not in algorithm_names():
            raise ValueError(
                f"worker.name={self.name!r}: expected one of {algorithm_names()} "
                "(the files of mdac/agents/algorithms/)"
            )
        if self.policy_delay < 1:
            raise ValueError(f"worker.policy_delay must be >= 1, got {self.policy_delay}")
        for key in ("policy_noise", "noise_clip", "preactivation_l2"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"worker.{key} must be a finite number >= 0, got {value}")
        if self.policy_noise > 0 and self.noise_clip == 0:
            raise ValueError("worker.noise_clip=0 would switch worker.policy_noise off: set it > 0")
        tricks = [
            k
            for k, on in (
                ("twin_critics", self.twin_critics),
                ("policy_noise", self.policy_noise > 0),
                ("policy_delay", self.policy_delay > 1),
            )
            if on
        ]
        if self.name == "ddpg" and tricks:  # the label names the run (directories, reports)
            raise ValueError(
                f"worker.name=ddpg with TD3's {', '.join(f'worker.{k}' for k in tricks)}: "
                "use worker=td3 (and switch off the tricks you do not want)"
            )


@dataclasses.dataclass
class MazeConfig:
    name: str = "maze1"  # the maze's name, in run directories and titles (a layout file's stem)
    layout: str | None = identity_field("maze1")  # a shipped layout name or a layout .yaml's path
    episodes: int = 1000  # the paper's episode budget for this maze (train.episodes' default)
    noise_anneal_episodes: int = 800  # noise reaches sigma_end here (noise.anneal_episodes')
    # Overrides of the layout's settings (envs.layout.MazeSettings: step_reward,
    # collision_reward, success_divisor, max_steps, pose_in_obs, max_turn_deg); null keeps
    # the layout's value (and is dropped). Checked by the layout, which names the key.
    settings: dict[str, Any] = identity_field(factory=dict)
    # Generated levels instead of one layout (envs.generation, envs.levels): set layout=null.
    family: str | None = identity_field(None)  # the family's name (corridor); null: one layout
    levels: Any = identity_field(None)  # training levels: seeds [0, levels), or "infinite"
    # CorridorFamily fields to change
    family_parameters: dict[str, Any] = identity_field(factory=dict)

    def __post_init__(self):
        self.settings = {k: v for k, v in self.settings.items() if v is not None}
        # A relative layout path is made absolute, so the run records where its maze came from.
        if self.layout is not None and Path(self.layout).suffix in (".yaml", ".yml"):
            self.layout = str(Path(self.layout).resolve())


@dataclasses.dataclass
class TrainConfig:
    episodes: int | None = None  # episode budget per seed; null: the maze's (maze.episodes)
    frames: int | None = None  # optional cap on env steps x robots; whichever ends first
    num_envs: int = identity_field(1)  # robots collecting in parallel for each seed (paper: 1)
    updates_per_step: int = identity_field(1)  # gradient steps per module per env step (UTD ratio)
    compile_physics: bool = True  # torch.compile the maze step (~10 s once; eager if no compiler)
    # The stacked path, all modules (and seeds) in one update; false: the reference
    # path, one TorchRL DDPGLoss per module (one seed per process).
    stacked: bool = identity_field(True)
    # train.stacked's earlier name (RENAMED_KEYS): read into it, then null. An identity key,
    # so a command that sets it still names its run's directory by it.
    fused_update: bool | None = identity_field(None)
    compile_update: bool = True  # torch.compile the stacked update (~10 s once)
    progress: bool = True  # tqdm progress bar

    def __post_init__(self):
        if self.fused_update is None:
            return
        if self.fused_update and not self.stacked:
            raise ValueError(
                "train.fused_update=true and train.stacked=false: one switch, set it once "
                "(train.stacked; train.fused_update is its earlier name)"
            )
        log.warning(
            "train.fused_update=%s: the key is now train.stacked (read as "
            "train.stacked=%s; train.fused_update will go)",
            str(self.fused_update).lower(),
            str(self.fused_update).lower(),
        )
        self.stacked, self.fused_update = self.fused_update, None


@dataclasses.dataclass
class ModuleNoise:  # one module's schedule; null: the shared value (noise.sigma_init, ...)
    sigma_init: float | None = None  # this module's noise.sigma_init
    sigma_end: float | None = None  # this module's noise.sigma_end
    anneal_episodes: int | None = None  # this module's noise.anneal_episodes
    anneal_frames: int | None = None  # this module's noise.anneal_frames


@dataclasses.dataclass
class PerModuleNoise:
    manager: ModuleNoise = section_field(ModuleNoise)  # M0's gate decisions
    steer: ModuleNoise = section_field(ModuleNoise)  # M1, the steering worker
    speed: ModuleNoise = section_field(ModuleNoise)  # M2, the speed worker


@dataclasses.dataclass
class NoiseConfig:  # Gaussian exploration noise on every module's action
    sigma_init: float = 0.5  # standard deviation at the start
    sigma_end: float = 0.0  # ... decaying linearly to this
    anneal_episodes: int | None = None  # over this many episodes; null: the maze's
    anneal_frames: int | None = None  # over this many of a seed's env steps instead; null: episodes
    # Each module's own schedule, where set (e.g. noise.per_module.manager.sigma_init=0.2)
    per_module: PerModuleNoise = section_field(PerModuleNoise)

    def own(self, module: str) -> dict:
        """The values ``noise.per_module.<module>`` sets (the others are the shared ones)."""
        return {
            k: v
            for k, v in dataclasses.asdict(getattr(self.per_module, module)).items()
            if v is not None
        }

    def schedule(self, module: str) -> dict:
        """``module``'s sigma_init, sigma_end, anneal_episodes and anneal_frames."""
        keys = ("sigma_init", "sigma_end", "anneal_episodes", "anneal_frames")
        shared = {k: getattr(self, k) for k in keys}
        return shared | self.own(module)


@dataclasses.dataclass
class ObsConfig:
    target: bool = False  # append the target's bearing and distance (3 values)
    # append the episode's elapsed steps / max_steps (1 value, last): the time limit seen
    clock: bool = False


@dataclasses.dataclass
class ModuleWeights:
    manager: float = 0.0  # the manager's weight of the progress reward
    steer: float = 0.0  # the steering worker's
    speed: float = 0.0  # the speed worker's


REWARDS = ("shared", "per_module")
LOGGER_BACKENDS = ("csv", "wandb", "tensorboard", "none")
WANDB_MODES = ("offline", "online", "disabled")
# A logger backend whose package comes with an extra of pyproject.toml: (module, extra).
BACKEND_EXTRAS = {"tensorboard": ("tensorboard", "tensorboard")}


def missing_backend(backend: str) -> str | None:
    """Why ``logger=<backend>`` cannot log here (its package is not installed), else None."""
    if backend not in BACKEND_EXTRAS:
        return None
    import importlib.util

    module, extra = BACKEND_EXTRAS[backend]
    if importlib.util.find_spec(module) is not None:
        return None
    return (
        f"logger={backend} needs the {module} package: pip install -e '.[{extra}]' "
        f"(or pip install {module})"
    )


@dataclasses.dataclass
class RewardConfig:
    # shared: every module learns from the maze's reward (the paper); per_module: each module
    # also gets its own term, ``progress.<module>`` x the step's geodesic progress toward the
    # target (envs.physics.MazePhysics: sums to ~1 over an episode that reaches the target)
    name: str = "shared"
    progress: ModuleWeights = section_field(ModuleWeights)
    # added to every module's stored reward on the step that reaches the target (0: the
    # paper's reward; why one may want it: docs/world-notes.md)
    arrival: float = 0.0

    def weights(self) -> dict[str, float]:
        return dataclasses.asdict(self.progress)


@dataclasses.dataclass
class EvalConfig:
    interval: int = 10  # greedy evaluation every this many episodes (0: never)
    episodes: int = 1  # greedy episodes per evaluation (world and policy are deterministic)


@dataclasses.dataclass
class ValidationConfig:
    """After training, each seed's greedy policy on worlds held out for choosing a recipe (a
    search's objective, docs/tuning.md): never the test levels, which stay for the result."""

    levels: int = 0  # one greedy episode on each of this many validation levels (0: none)
    mazes: list[str] = dataclasses.field(default_factory=list)  # and on each of these mazes
    # objective: success rate + speed_weight x (success x mean speed / v0), mean over worlds
    speed_weight: float = 0.0

    def check(self) -> None:
        from envs.layout import available_mazes

        if isinstance(self.levels, bool) or self.levels < 0:
            raise ValueError(f"validation.levels must be >= 0 (0: none), got {self.levels}")
        for maze in self.mazes:
            if maze not in available_mazes() and not (
                Path(maze).suffix in (".yaml", ".yml") and Path(maze).is_file()
            ):
                raise ValueError(
                    f"validation.mazes: {maze!r} is neither a maze ({available_mazes()}) nor a "
                    "layout .yaml file"
                )
        if len(set(self.mazes)) != len(self.mazes):
            raise ValueError(f"validation.mazes={list(self.mazes)}: a maze named twice")
        if not (math.isfinite(self.speed_weight) and self.speed_weight >= 0):
            raise ValueError(
                f"validation.speed_weight must be a finite number >= 0, got {self.speed_weight}"
            )

    @property
    def enabled(self) -> bool:
        return self.levels > 0 or bool(self.mazes)


@dataclasses.dataclass
class CheckpointConfig:
    interval: int = 50  # episodes between checkpoints; one is always written at the end


@dataclasses.dataclass
class LoggerConfig:
    backend: str = "csv"  # csv, tensorboard, wandb or none (TorchRL loggers, <run dir>/logs)
    project: str = "mdac"  # wandb project
    mode: str = "offline"  # wandb: offline (sync later), online or disabled
    group: str | None = None  # wandb group (conf/logger/wandb.yaml: the experiment's name)

    def check(self) -> None:
        if self.backend not in LOGGER_BACKENDS:
            raise ValueError(f"logger.backend={self.backend!r}: expected one of {LOGGER_BACKENDS}")
        if self.mode not in WANDB_MODES:
            raise ValueError(f"logger.mode={self.mode!r}: expected one of {WANDB_MODES}")
        missing = missing_backend(self.backend)  # refused before the run writes anything
        if missing:
            raise ValueError(missing)
