"""Training one method on one maze: env, modules, collector, buffers, losses, loop.

Reads top to bottom like TorchRL's ``sota-implementations/ddpg``. Everything comes in as
plain arguments (``TrainSettings``); ``train.py`` fills them from Hydra.

One training step, for every robot of the batched env:
1. the collector runs the hierarchical policy (manager -> workers -> speed gate, each with
   its exploration noise) and steps the env;
2. every module stores its own transitions (the speed worker of MDAC only where it acted);
3. every module whose memory holds a batch takes ``updates_per_step`` gradient steps;
4. finished episodes become CSV rows; at episode boundaries the noise anneals, greedy
   evaluations and checkpoints happen.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
import random
import time
from collections import deque
from pathlib import Path

import numpy as np
import torch
from torchrl.collectors import Collector
from torchrl.envs.utils import ExplorationType, set_exploration_type
from tqdm.auto import tqdm

from envs import MazeEnv
from envs.physics import N_RAYS
from mdac.episodes import EPISODE_FIELDS, EVAL_FIELDS, CsvLog, EpisodeTracker, truncate_csv
from mdac.fused import FusedLearners
from mdac.hierarchy import get_method, make_actors, make_critics, make_noise, make_policy
from mdac.learner import LearnerConfig, ModuleLearner

log = logging.getLogger(__name__)

CHECKPOINT = "checkpoint.pt"
EPISODES_CSV = "episodes.csv"
EVAL_CSV = "eval.csv"


@dataclasses.dataclass(frozen=True)
class TrainSettings:
    maze: str = "maze1"  # maze name or layout file
    method: str | dict = "mdac"  # ddpg | double_ddpg | mdac, or {name, modules, gate}
    speed: float | None = None  # v0; None: the maze's default
    seed: int = 0
    device: str = "cpu"
    episodes: int = 1000  # stop after this many finished episodes (all robots together)
    frames: int | None = None  # or after this many env steps x robots, whichever is first
    num_envs: int = 1  # robots collecting in parallel for the one agent
    env_overrides: dict = dataclasses.field(default_factory=dict)  # MazeSettings fields
    compile_physics: bool = False
    hidden: tuple[int, ...] = (100, 20)
    learner: LearnerConfig = LearnerConfig()
    updates_per_step: int = 1  # gradient steps per module per env step
    fused_update: bool = True  # all modules in one batched update (mdac/fused.py); False: DDPGLoss
    compile_update: bool = False  # torch.compile the fused update
    noise_sigma_init: float = 0.5
    noise_sigma_end: float = 0.0
    noise_anneal_episodes: int = 800  # episodes over which the noise decays to sigma_end
    eval_interval: int = 10  # greedy evaluation every this many episodes (0: never)
    eval_episodes: int = 1  # the world and greedy policy are deterministic: 1 is exact
    checkpoint_interval: int = 50  # episodes between checkpoints (and one at the end)
    progress: bool = True  # tqdm bar

    def check(self) -> None:
        get_method(self.method)
        for name in ("episodes", "num_envs", "eval_episodes"):
            if getattr(self, name) < 1:
                raise ValueError(f"train.{name} must be >= 1, got {getattr(self, name)}")
        if self.updates_per_step < 0:
            raise ValueError(f"train.updates_per_step must be >= 0, got {self.updates_per_step}")
        if self.frames is not None and self.frames < 1:
            raise ValueError(f"train.frames must be >= 1 or null, got {self.frames}")
        if self.speed is not None and not self.speed > 0:
            raise ValueError(f"speed must be > 0, got {self.speed}")
        if not 0 <= self.noise_sigma_end <= self.noise_sigma_init:
            raise ValueError(
                f"noise: need 0 <= sigma_end <= sigma_init, got sigma_init="
                f"{self.noise_sigma_init}, sigma_end={self.noise_sigma_end}"
            )
        for name in ("eval_interval", "checkpoint_interval", "noise_anneal_episodes"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")


def make_env(s: TrainSettings, batch: int | None = None) -> MazeEnv:
    return MazeEnv(
        s.maze,
        batch_size=[batch or s.num_envs],
        speed=s.speed,
        speed_control=get_method(s.method).speed_control,
        device=s.device,
        compile_physics=s.compile_physics,
        **s.env_overrides,
    )


class Agent:
    """The modules of one method and their learners; the policy acts through them."""

    def __init__(self, s: TrainSettings, obs_dim: int):
        self.method = get_method(s.method)
        actors = make_actors(self.method, obs_dim, s.hidden, s.device)
        critics = make_critics(self.method, obs_dim, s.hidden, s.device)
        self.noise = make_noise(
            self.method, s.noise_sigma_init, s.noise_sigma_end, s.noise_anneal_episodes, s.device
        )
        self.policy = make_policy(self.method, actors, self.noise)
        self.learners = {
            m: ModuleLearner(
                m,
                actors[m],
                critics[m],
                s.learner,
                s.device,
                gated=(m == "speed" and self.method.gate == "manager"),
            )
            for m in self.method.modules
        }
        # The fast path re-points the modules' parameters into stacked tensors; the
        # DDPGLoss objects stay the reference path and the checkpoint format.
        self.fused = (
            FusedLearners(self.learners, s.learner, compile=s.compile_update)
            if s.fused_update
            else None
        )

    def update(self) -> dict[str, dict[str, float]]:
        """One gradient step of every module whose memory holds a batch."""
        if self.fused is not None:
            return self.fused.update()
        return {m: lrn.update() for m, lrn in self.learners.items() if lrn.ready()}

    @property
    def noise_scale(self) -> float:
        return float(self.noise["steer"].sigma)

    def anneal(self, episodes: int) -> None:
        for module in self.noise.values():
            module.step(episodes)

    def state_dict(self) -> dict:
        return {
            "learners": {m: lrn.state_dict() for m, lrn in self.learners.items()},
            "noise": {m: n.state_dict() for m, n in self.noise.items()},
            "fused": None if self.fused is None else self.fused.state_dict(),
        }

    def load_state_dict(self, state: dict) -> None:
        for m, lrn in self.learners.items():
            lrn.load_state_dict(state["learners"][m])
        for m, n in self.noise.items():
            n.load_state_dict(state["noise"][m])
        if self.fused is not None and state.get("fused") is not None:
            self.fused.load_state_dict(state["fused"])


def evaluate(policy, env: MazeEnv, episodes: int = 1) -> dict:
    """Greedy episodes (exploration off): success rate, steps, return, mean speed, route."""
    results = []
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        for _ in range(episodes):
            td = env.rollout(
                env.layout.settings.max_steps, policy, break_when_any_done=True,
                auto_reset=True,
            )  # fmt: skip
            nxt = td.get("next")
            # Poses and readings before every step, then after the last one: T + 1 frames.
            poses = torch.cat([td["pose"], nxt["pose"][..., -1:, :]], dim=-2).reshape(-1, 3)
            obs = torch.cat([td["observation"], nxt["observation"][..., -1:, :]], dim=-2)
            results.append({
                "success": bool(nxt["success"].reshape(-1, 1)[-1].item()),
                "steps": td.shape[-1],
                "return": nxt["reward"].sum().item(),
                "mean_speed": nxt["speed"].mean().item(),
                "poses": poses.cpu().numpy(),
                "readings": obs.reshape(poses.shape[0], -1)[:, :N_RAYS].cpu().numpy(),
                "speeds": nxt["speed"].reshape(-1).cpu().numpy(),
            })  # fmt: skip
    return {
        "success_rate": float(np.mean([r["success"] for r in results])),
        "mean_steps": float(np.mean([r["steps"] for r in results])),
        "mean_return": float(np.mean([r["return"] for r in results])),
        "mean_speed": float(np.mean([r["mean_speed"] for r in results])),
        "episodes": results,
    }


def _rng_state() -> dict:
    return {
        "torch": torch.get_rng_state(),
        "cuda": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None,
        "numpy": np.random.get_state(),
        "python": random.getstate(),
    }


def _set_rng_state(state: dict) -> None:
    torch.set_rng_state(state["torch"])
    if state["cuda"] is not None and torch.cuda.is_available():
        torch.cuda.set_rng_state_all(state["cuda"])
    np.random.set_state(state["numpy"])
    random.setstate(state["python"])


def seed_everything(seed: int) -> None:
    torch.manual_seed(seed)
    np.random.seed(seed)
    random.seed(seed)


def save_checkpoint(path: Path, payload: dict) -> None:
    """Atomic: a kill mid-write leaves the previous checkpoint intact."""
    tmp = path.with_suffix(".tmp")
    torch.save(payload, tmp)
    os.replace(tmp, path)


def train(s: TrainSettings, run_dir: str | Path, logger=None, resume: bool = False,
          config: dict | None = None) -> dict:  # fmt: skip
    """Train one agent; writes episodes.csv, eval.csv and checkpoint.pt into ``run_dir``.

    ``config`` (the resolved run config) is saved in the checkpoint, so evaluation can
    rebuild the architecture the run used. Returns a summary of the run.
    """
    s.check()
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    seed_everything(s.seed)

    env = make_env(s)
    eval_env = make_env(s, batch=1)
    obs_dim = env.observation_spec["observation"].shape[-1]
    agent = Agent(s, obs_dim)

    counters = {"episodes": 0, "frames": 0, "first_greedy_success": None}
    checkpoint_path = run_dir / CHECKPOINT
    restored = None
    if resume and checkpoint_path.exists():
        # On the CPU: RNG states must be CPU tensors; load_state_dict copies to the device.
        restored = torch.load(checkpoint_path, weights_only=False, map_location="cpu")
        _check_same_run(restored["settings"], s)
        agent.load_state_dict(restored["agent"])
        counters = restored["counters"]
        log.info("resuming from %s at episode %d", checkpoint_path, counters["episodes"])
    elif resume:
        log.info("resume=true but no checkpoint in %s: starting fresh", run_dir)
    if counters["episodes"] == 0:  # a fresh run owns its CSVs
        for name in (EPISODES_CSV, EVAL_CSV):
            (run_dir / name).unlink(missing_ok=True)
    truncate_csv(run_dir / EPISODES_CSV, counters["episodes"])
    truncate_csv(run_dir / EVAL_CSV, counters["episodes"])
    episodes_csv = CsvLog(run_dir / EPISODES_CSV, EPISODE_FIELDS)
    eval_csv = CsvLog(run_dir / EVAL_CSV, EVAL_FIELDS)

    collector = Collector(
        env,
        agent.policy,
        frames_per_batch=s.num_envs,  # one env step of every robot per iteration
        total_frames=-1,
        trust_policy=True,
        auto_register_policy_transforms=False,
        track_traj_ids=False,
    )
    if restored is not None:  # after the collector: its construction may draw random numbers
        _set_rng_state(restored["rng"])
    tracker = EpisodeTracker(s.num_envs, s.device)
    recent = deque(maxlen=50)
    bar = tqdm(total=s.episodes, initial=counters["episodes"], disable=not s.progress,
               desc=f"{agent.method.name} {Path(str(s.maze)).stem}", unit="ep")  # fmt: skip

    def checkpoint() -> None:
        save_checkpoint(checkpoint_path, {
            "agent": agent.state_dict(),
            "counters": dict(counters),
            "rng": _rng_state(),
            "config": config,
            "settings": dataclasses.asdict(s),
            "obs_dim": obs_dim,
        })  # fmt: skip

    def budget_spent() -> bool:
        return counters["episodes"] >= s.episodes or (
            s.frames is not None and counters["frames"] >= s.frames
        )

    started, frames_at_start = time.perf_counter(), counters["frames"]
    try:
        for data in collector if not budget_spent() else ():  # a finished run stays finished
            steps = data.reshape(-1)
            counters["frames"] += steps.numel()
            for learner in agent.learners.values():
                learner.store(steps)
            losses = {}
            for _ in range(s.updates_per_step):
                losses = agent.update()
            for row in tracker.add(steps):
                counters["episodes"] += 1
                episode = counters["episodes"]
                row.update(
                    episode=episode, frames=counters["frames"], noise_scale=agent.noise_scale
                )
                episodes_csv.write(row)
                agent.anneal(1)
                recent.append(row["success"])
                if logger is not None:
                    for key in ("return", "steps", "success", "collision", "mean_speed",
                                "speed_worker_fraction", "noise_scale"):  # fmt: skip
                        logger.log_scalar(f"train/{key}", row[key], step=episode)
                    for name, values in losses.items():
                        for key, value in values.items():
                            logger.log_scalar(f"{name}/{key}", value, step=episode)
                if s.eval_interval and episode % s.eval_interval == 0:
                    result = evaluate(agent.policy, eval_env, s.eval_episodes)
                    eval_row = {k: result[k] for k in EVAL_FIELDS if k in result}
                    eval_row.update(episode=episode, frames=counters["frames"])
                    eval_csv.write(eval_row)
                    if result["success_rate"] > 0 and counters["first_greedy_success"] is None:
                        counters["first_greedy_success"] = episode
                    if logger is not None:
                        for key in ("success_rate", "mean_steps", "mean_return", "mean_speed"):
                            logger.log_scalar(f"eval/{key}", result[key], step=episode)
                bar.update(1)
                bar.set_postfix(success=f"{np.mean(recent):.2f}", ret=f"{row['return']:.3f}")
                if budget_spent():
                    break
                if s.checkpoint_interval and episode % s.checkpoint_interval == 0:
                    checkpoint()
            if budget_spent():
                break
    finally:
        bar.close()
        collector.shutdown()
        episodes_csv.close()
        eval_csv.close()
    seconds = time.perf_counter() - started  # the loop's time; the final write is not in it
    checkpoint()
    summary = {
        "episodes": counters["episodes"],
        "frames": counters["frames"],
        "seconds": round(seconds, 2),  # this process's share, when resumed
        "frames_per_second": round((counters["frames"] - frames_at_start) / max(seconds, 1e-9), 1),
        "first_greedy_success": counters["first_greedy_success"],
        "updates": {m: lrn.updates for m, lrn in agent.learners.items()},
    }
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    log.info("finished: %s", summary)
    return summary


# What a resumed run must share with the run that wrote the checkpoint.
RUN_IDENTITY = ("maze", "method", "speed", "seed", "num_envs", "env_overrides", "hidden",
                "learner", "fused_update")  # fmt: skip


def _check_same_run(saved: dict, s: TrainSettings) -> None:
    now = dataclasses.asdict(s)
    now["hidden"] = list(now["hidden"])
    saved = {**saved, "hidden": list(saved["hidden"])}
    changed = [k for k in RUN_IDENTITY if saved.get(k) != now[k]]
    if changed:
        detail = ", ".join(f"{k}: {saved.get(k)!r} -> {now[k]!r}" for k in changed)
        raise ValueError(f"resume=true with settings that differ from the checkpoint's: {detail}")


def settings_from_dict(raw: dict) -> TrainSettings:
    """Plain dict (e.g. a resolved Hydra config section) -> TrainSettings; unknown keys are
    refused here, values by ``TrainSettings.check``."""
    raw = dict(raw)
    if "learner" in raw and not isinstance(raw["learner"], LearnerConfig):
        raw["learner"] = LearnerConfig(**raw["learner"])
    if "hidden" in raw:
        raw["hidden"] = tuple(int(h) for h in raw["hidden"])
    unknown = set(raw) - {f.name for f in dataclasses.fields(TrainSettings)}
    if unknown:
        raise ValueError(f"unknown training setting(s) {sorted(unknown)}")
    return TrainSettings(**raw)
