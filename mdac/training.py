"""Training one method on one maze: env, modules, collector, buffers, losses, loop.

Reads top to bottom like TorchRL's ``sota-implementations/ddpg``. Everything comes in as
one typed config (``mdac.config.RunConfig``); ``train.py`` composes it with Hydra.

One training step, for every robot of the batched env:
1. the collector runs the hierarchical policy (manager -> workers -> speed gate, each with
   its exploration noise) and steps the env;
2. every module stores its own transitions (the speed worker of MDAC only where it acted);
3. every module whose memory holds a batch takes ``updates_per_step`` gradient steps;
4. finished episodes become CSV rows; at episode boundaries the noise anneals, greedy
   evaluations and checkpoints happen.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import logging
import math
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
from envs.layout import MazeLayout, resolve_layout
from envs.physics import N_RAYS
from mdac.agent import Agent, TrainingAgent, losses_of
from mdac.config import RunConfig, identity_keys, select, stored_config
from mdac.episodes import (
    EPISODE_FIELDS,
    EVAL_FIELDS,
    CsvLog,
    EpisodeTracker,
    truncate_csv,
    write_atomic,
)
from mdac.hierarchy import get_method
from mdac.learner import Losses
from mdac.loggers import rewind_logger
from mdac.population import Population
from mdac.provenance import code_version, world_changes, world_record
from mdac.runlock import run_lock

log = logging.getLogger(__name__)

CHECKPOINT = "checkpoint.pt"
EPISODES_CSV = "episodes.csv"
EVAL_CSV = "eval.csv"
GREEDY_CSV = "greedy_episode.csv"  # the final greedy episode, step by step


def make_layout(s: RunConfig) -> MazeLayout:
    """The world of a run: the maze's layout with the run's speed and setting overrides."""
    return resolve_layout(s.maze.layout, s.speed, overrides_key="maze.settings", **s.maze.settings)


def make_env(s: RunConfig, batch: int | None = None, layout: MazeLayout | None = None):
    """The training env: ``num_envs`` robots per seed, seed after seed (or ``batch`` robots),
    in ``layout`` (already resolved, e.g. the world a run stored) or the settings' world."""
    return MazeEnv(
        layout or make_layout(s),
        batch_size=[batch or s.train.num_envs * s.seeds],
        speed_control=get_method(s.method).speed_control,
        device=s.device,
        compile_physics=s.train.compile_physics,
        target_in_obs=s.obs.target,
        progress=any(s.reward.weights().values()),  # a module is rewarded for it
    )


def make_agent(s: RunConfig, obs_dim: int) -> TrainingAgent:
    """The fast stacked path (any number of seeds) or the reference path (one seed)."""
    method, robots = get_method(s.method), s.train.num_envs
    noise = {m: s.noise.schedule(m) for m in method.modules}
    extra = dict(worker=s.worker, progress_weights=s.reward.weights())
    if not s.train.fused_update:
        return Agent(method, s.seed, obs_dim, s.network, s.learner, noise, robots, s.device,
                     **extra)  # fmt: skip
    return Population(method, s.seed_list, obs_dim, s.network, s.learner, noise,
                      robots_per_seed=robots, device=s.device,
                      compile_update=s.train.compile_update, **extra)  # fmt: skip


def greedy_episodes(policy, env: MazeEnv) -> list[dict]:
    """One greedy episode (exploration off) of every robot of ``env``, each to its own end:
    success, steps, return, mean speed, poses and readings (T + 1 frames), speeds."""
    n, max_steps = env.batch_size.numel(), env.layout.settings.max_steps
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        td = env.reset()
        poses, obs, speeds, rewards, success = [td["pose"]], [td["observation"]], [], [], []
        ended_at = torch.full((n,), -1, dtype=torch.int64)
        for t in range(max_steps):
            td, root = env.step_and_maybe_reset(policy(td))  # a robot that ended restarts:
            nxt = td.get("next")  # ... its later steps are not read
            poses.append(nxt["pose"])
            obs.append(nxt["observation"])
            speeds.append(nxt["speed"])
            rewards.append(nxt["reward"])
            success.append(nxt["success"])
            done = nxt["done"].reshape(-1).cpu()
            ended_at[done & (ended_at < 0)] = t
            if bool((ended_at >= 0).all()):
                break
            td = root
    stack = lambda xs: torch.stack(xs).reshape(len(xs), n, -1).cpu()  # noqa: E731 (T, robot, .)
    poses, obs, speeds = stack(poses), stack(obs), stack(speeds)
    rewards, success = stack(rewards), stack(success)
    out = []
    for i in range(n):
        steps = int(ended_at[i]) + 1 if ended_at[i] >= 0 else len(speeds)
        out.append({
            "success": bool(success[steps - 1, i, 0]),
            "steps": steps,
            # fsum: exact, so a robot's figures do not depend on how many share the batch
            "return": math.fsum(rewards[:steps, i, 0].tolist()),
            "mean_speed": math.fsum(speeds[:steps, i, 0].tolist()) / steps,
            "poses": poses[: steps + 1, i].numpy(),
            "readings": obs[: steps + 1, i, :N_RAYS].numpy(),
            "speeds": speeds[:steps, i, 0].numpy(),
        })  # fmt: skip
    return out


def summarize(episodes: list[dict]) -> dict:
    """Greedy episodes -> the eval row's figures."""
    return {
        "success_rate": float(np.mean([r["success"] for r in episodes])),
        "mean_steps": float(np.mean([r["steps"] for r in episodes])),
        "mean_return": float(np.mean([r["return"] for r in episodes])),
        "mean_speed": float(np.mean([r["mean_speed"] for r in episodes])),
        "episodes": episodes,
    }


def evaluate(policy, env: MazeEnv, episodes: int = 1) -> dict:
    """``episodes`` greedy episodes of a one-robot policy (see ``greedy_episodes``)."""
    return summarize([greedy_episodes(policy, env)[0] for _ in range(episodes)])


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


def load_resume_point(run_dir: Path, s: RunConfig, world: dict, resume: bool) -> dict | None:
    """The checkpoint to continue from (None: start fresh), once it is known to be the same
    run in the same world. Refuses to start over a run that exists unless ``resume``."""
    path = Path(run_dir) / CHECKPOINT
    if not path.exists():
        if resume:
            log.info("resume=true but no checkpoint in %s: starting fresh", run_dir)
        return None
    if not resume:
        raise FileExistsError(
            f"{run_dir} already holds a run (checkpoint.pt). Pass resume=true to continue it, "
            "or choose another directory with hydra.run.dir=..."
        )
    # On the CPU: RNG states must be CPU tensors; load_state_dict copies to the device.
    restored = torch.load(path, weights_only=False, map_location="cpu")
    _check_same_run(restored["settings"], s)
    _check_same_world(restored.get("world"), world)
    return restored


def _spent(s: RunConfig, c: dict) -> bool:
    """Has a seed (its counters ``c``) used its episode or frame budget?"""
    frames = s.train.frames
    return c["episodes"] >= s.train.episodes or (frames is not None and c["frames"] >= frames)


def seed_dirs(s: RunConfig, run_dir: Path) -> list[Path]:
    """Where each seed's CSVs go: the run directory itself for one seed, else ``seed<k>/``."""
    return [run_dir] if s.seeds == 1 else [run_dir / f"seed{k}" for k in s.seed_list]


def train(s: RunConfig, run_dir: str | Path, logger=None, resume: bool = False,
          config: dict | None = None) -> dict:  # fmt: skip
    """Train one method for ``s.seeds`` seeds; each seed's directory gets episodes.csv,
    eval.csv, greedy_episode.csv and summary.json, the run directory checkpoint.pt.

    ``config`` (the resolved run config) is saved in the checkpoint, so evaluation can
    rebuild the architecture the run used. Returns a summary of the run.
    """
    s.check()
    run_dir = Path(run_dir)
    with run_lock(run_dir):
        return _train(s, run_dir, logger, resume, config)


def _train(s: RunConfig, run_dir: Path, logger, resume: bool, config: dict | None) -> dict:
    layout = make_layout(s)
    world, code = world_record(layout), code_version()
    restored = load_resume_point(run_dir, s, world, resume)  # refuses before any write
    summary_path = run_dir / "summary.json"
    if restored is not None and summary_path.exists():
        if all(_spent(s, c) for c in restored["counters"]["seeds"]):
            log.info("%s has finished its budget: left as it is", run_dir)
            return json.loads(summary_path.read_text())
    seed_everything(s.seed)
    env = make_env(s, layout=layout)
    eval_env = make_env(s, batch=s.seeds, layout=layout)  # one evaluation slot per seed
    obs_dim = env.observation_spec["observation"].shape[-1]
    agent = make_agent(s, obs_dim)
    run = Run(s, run_dir, agent, eval_env, logger, restored,
              {"config": config, "world": world, "code": code, "obs_dim": obs_dim})  # fmt: skip
    collector = Collector(
        env,
        agent.policy,
        frames_per_batch=s.seeds * s.train.num_envs,  # one env step of every robot per iteration
        total_frames=-1,
        trust_policy=True,
        auto_register_policy_transforms=False,
        track_traj_ids=False,
    )
    if restored is not None:  # after the collector: its construction runs the policy once
        agent.load_state_dict(restored["agent"])  # (which draws exploration noise)
        _set_rng_state(restored["rng"])
    run.freeze_spent()
    try:
        for data in collector if not run.finished() else ():  # a finished run stays so
            steps = data.reshape(-1)  # seed after seed, robot after robot
            losses = run.learn(steps)
            run.record_episodes(steps, losses)
            if run.finished():
                break
            run.checkpoint_if_due()
    finally:
        run.bar.close()
        collector.shutdown()
    run.checkpoint()  # counts the loop's time; the final greedy episode and summaries are not in it
    run.close()
    provenance = {"world": {k: world[k] for k in ("name", "digest", "settings")}, "code": code}
    summary = _write_summaries(s, agent, eval_env, run_dir, run.counters, provenance)
    log.info("finished: %s", summary)
    return summary


class Run:
    """What the steps of the training loop share: counters per seed, the CSVs and the
    logger, the evaluation slots, the checkpoint. One method per step of the loop."""

    def __init__(self, s: RunConfig, run_dir: Path, agent: TrainingAgent, eval_env, logger,
                 restored: dict | None, record: dict):  # fmt: skip
        self.s, self.agent, self.eval_env, self.logger = s, agent, eval_env, logger
        self.record = record  # config, world, code, obs_dim: saved with every checkpoint
        self.checkpoint_path = run_dir / CHECKPOINT
        fresh = {"episodes": 0, "frames": 0, "first_greedy_success": None}
        self.counters = {"steps": 0, "seeds": [dict(fresh) for _ in range(s.seeds)]}
        if restored is not None:
            self.counters = restored["counters"]
            log.info("resuming from %s at step %d", self.checkpoint_path, self.counters["steps"])
        self.per_seed = self.counters["seeds"]
        self.prefix = [""] if s.seeds == 1 else [f"seed{k}/" for k in s.seed_list]
        # With per-module schedules the logger gets each module's noise scale.
        apart = any(s.noise.own(m) for m in agent.method.modules)
        self.noise_modules = list(agent.method.modules) if apart else []
        if restored is not None:  # the logger's record is cut back to the checkpoint, as the CSVs
            names = [p.rstrip("/") for p in self.prefix]
            counts = [c["episodes"] for c in self.per_seed]
            rewind_logger(logger, dict(zip(names, counts, strict=True)))
        self.episode_logs, self.eval_logs = [], []
        for d, c in zip(seed_dirs(s, run_dir), self.per_seed, strict=True):
            d.mkdir(parents=True, exist_ok=True)
            if c["episodes"] == 0:  # a fresh run owns its CSVs
                for name in (EPISODES_CSV, EVAL_CSV):
                    (d / name).unlink(missing_ok=True)
            truncate_csv(d / EPISODES_CSV, c["episodes"])  # rows written after the checkpoint
            truncate_csv(d / EVAL_CSV, c["episodes"])
            self.episode_logs.append(CsvLog(d / EPISODES_CSV, EPISODE_FIELDS))
            self.eval_logs.append(CsvLog(d / EVAL_CSV, EVAL_FIELDS))
        self.tracker = EpisodeTracker(s.seeds * s.train.num_envs, s.device)
        self.recent = deque(maxlen=50)  # training successes, for the progress bar
        # Greedy evaluations wait in slots (a snapshot of the seed's actors each) and run as
        # one batched rollout when every slot is taken, before a checkpoint and at the end.
        self.pending: list[tuple[int, int, int]] = []  # (seed index, episode, frames) per slot
        self.bar = tqdm(total=s.seeds * s.train.episodes, initial=self.episodes(),
                        disable=not s.train.progress, unit="ep",
                        desc=f"{agent.method.name} {s.maze.name}")  # fmt: skip
        # Training time over all the processes of a run (a resumed run adds its own).
        self.started, self.seconds_before = time.perf_counter(), self.counters.get("seconds", 0.0)
        self.episodes_at_checkpoint = self.episodes()

    def episodes(self) -> int:
        return sum(c["episodes"] for c in self.per_seed)

    def spent(self, i: int) -> bool:
        return _spent(self.s, self.per_seed[i])

    def finished(self) -> bool:
        return all(self.spent(i) for i in range(self.s.seeds))

    def freeze_spent(self) -> None:
        for i in range(self.s.seeds):
            if self.spent(i):
                self.agent.freeze(i)

    # -- the steps of one loop iteration -----------------------------------------------------

    def learn(self, steps) -> Losses:
        """Count the env step, let every module store its transitions, and update."""
        self.counters["steps"] += 1
        for i, c in enumerate(self.per_seed):
            if not self.spent(i):
                c["frames"] += self.s.train.num_envs
        self.agent.store(steps)
        losses = {}
        for _ in range(self.s.train.updates_per_step):
            losses = self.agent.update()
        return losses

    def record_episodes(self, steps, losses: Losses) -> None:
        """Each episode that ended: its CSV row and logger scalars, the noise annealing, its
        evaluation slot; then seeds that spent their budget are frozen."""
        for row in self.tracker.add(steps):
            i = row.pop("robot") // self.s.train.num_envs
            c = self.per_seed[i]
            if self.spent(i):  # a finished seed's robots drive on; nothing is recorded
                continue
            c["episodes"] += 1
            episode = c["episodes"]
            row.update(episode=episode, frames=c["frames"], noise_scale=self.agent.noise_scale(i))
            self.episode_logs[i].write(row)
            self.agent.anneal(i)
            self.recent.append(row["success"])
            self._log_episode(i, row, losses)
            if self.s.eval.interval and episode % self.s.eval.interval == 0:
                self.agent.snapshot(i, len(self.pending))
                self.pending.append((i, episode, c["frames"]))
                if len(self.pending) == self.s.seeds:
                    self.run_evaluations()
            self.bar.update(1)
            self.bar.set_postfix(success=f"{np.mean(self.recent):.2f}", ret=f"{row['return']:.3f}")
        self.freeze_spent()

    def _log_episode(self, i: int, row: dict, losses: Losses) -> None:
        if self.logger is None:
            return
        prefix, episode = self.prefix[i], row["episode"]
        for key in ("return", "steps", "success", "collision", "mean_speed",
                    "speed_worker_fraction", "noise_scale"):  # fmt: skip
            self.logger.log_scalar(f"{prefix}train/{key}", row[key], step=episode)
        for m in self.noise_modules:
            self.logger.log_scalar(f"{prefix}noise/{m}", self.agent.noise_scale(i, m), step=episode)
        for name, values in losses_of(losses, i).items():
            for key, value in values.items():
                self.logger.log_scalar(f"{prefix}{name}/{key}", value, step=episode)

    def run_evaluations(self) -> None:
        """The greedy episodes of every taken slot, as one batched rollout; their rows."""
        if not self.pending:
            return
        s = self.s
        runs = [greedy_episodes(self.agent.eval_policy, self.eval_env)
                for _ in range(s.eval.episodes)]  # fmt: skip
        for slot, (i, episode, frames) in enumerate(self.pending):
            result = summarize([run[slot] for run in runs])
            self.eval_logs[i].write({**result, "episode": episode, "frames": frames})
            if result["success_rate"] > 0 and self.per_seed[i]["first_greedy_success"] is None:
                self.per_seed[i]["first_greedy_success"] = episode
            if self.logger is not None:
                for key in ("success_rate", "mean_steps", "mean_return", "mean_speed"):
                    self.logger.log_scalar(f"{self.prefix[i]}eval/{key}", result[key],
                                           step=episode)  # fmt: skip
        self.pending.clear()

    # -- checkpoints ---------------------------------------------------------------------

    def checkpoint_if_due(self) -> None:
        """A checkpoint each ``checkpoint.interval`` episodes (per seed, on average)."""
        interval = self.s.checkpoint.interval * self.s.seeds
        finished = self.episodes()
        if interval and finished // interval > self.episodes_at_checkpoint // interval:
            self.checkpoint()
        self.episodes_at_checkpoint = finished

    def checkpoint(self) -> None:
        self.run_evaluations()  # their rows belong to episodes the checkpoint has counted
        self.counters["seconds"] = self.seconds_before + time.perf_counter() - self.started
        save_checkpoint(self.checkpoint_path, {
            "kind": type(self.agent).__name__,
            "agent": self.agent.state_dict(),
            "counters": self.counters,
            "rng": _rng_state(),
            "settings": dataclasses.asdict(self.s),
            **self.record,
        })  # fmt: skip

    def close(self) -> None:
        for log_file in self.episode_logs + self.eval_logs:
            log_file.close()


def _write_summaries(s, agent, eval_env, run_dir, counters, provenance) -> dict:
    """Per seed: summary.json and the final greedy episode (route and speeds, for the
    report's pictures); for several seeds also the run's summary.json. Written atomically."""
    seconds = counters["seconds"]
    dirs = seed_dirs(s, run_dir)
    for i in range(s.seeds):
        agent.snapshot(i, i)
    final = greedy_episodes(agent.eval_policy, eval_env)
    per_seed = []
    for i, (d, c) in enumerate(zip(dirs, counters["seeds"], strict=True)):
        episode = final[i]
        text = io.StringIO(newline="")
        writer = csv.writer(text)
        writer.writerow(["step", "x", "y", "theta", "speed"])
        speeds = np.concatenate([[np.nan], episode["speeds"]])  # no speed before step 1
        for t, (pose, v) in enumerate(zip(episode["poses"], speeds, strict=True)):
            writer.writerow([t, *(f"{x:.4f}" for x in pose), f"{v:.4f}"])
        write_atomic(d / GREEDY_CSV, text.getvalue())
        summary = {
            "seed": s.seed_list[i],
            "episodes": c["episodes"],
            "frames": c["frames"],
            "seconds": round(seconds, 2),  # all the run's processes together
            "frames_per_second": round(c["frames"] / max(seconds, 1e-9), 1),
            "first_greedy_success": c["first_greedy_success"],
            "final_greedy": {k: episode[k] for k in ("success", "steps", "return", "mean_speed")},
            "updates": agent.module_updates(i),
            **provenance,
        }
        write_atomic(d / "summary.json", json.dumps(summary, indent=2))
        per_seed.append(summary)
    if s.seeds == 1:
        return per_seed[0]
    summary = {
        "seeds": s.seed_list,
        "steps": counters["steps"],
        "seconds": round(seconds, 2),
        "frames_per_second": round(
            sum(c["frames"] for c in counters["seeds"]) / max(seconds, 1e-9), 1
        ),  # all seeds together
        "per_seed": per_seed,
        **provenance,
    }
    write_atomic(run_dir / "summary.json", json.dumps(summary, indent=2))
    return summary


def _check_same_run(saved: dict, s: RunConfig) -> None:
    """Both read as today's config (so keys added since fill in alike), then compared on
    the keys that make a run what it is (``identity_keys``)."""
    before, now = dataclasses.asdict(stored_config(saved)), dataclasses.asdict(s)
    changed = [k for k in identity_keys() if select(before, k) != select(now, k)]
    if changed:
        detail = ", ".join(f"{k}: {select(before, k)!r} -> {select(now, k)!r}" for k in changed)
        raise ValueError(f"resume=true with settings that differ from the checkpoint's: {detail}")


def _check_same_world(saved: dict | None, now: dict) -> None:
    if saved is None:
        raise ValueError(
            "the checkpoint records no world (written before runs stored theirs): "
            "it cannot be resumed safely; start a new run"
        )
    changes = world_changes(saved, now)
    if changes:
        raise ValueError(
            f"resume=true in a different world than the checkpoint's ({saved['source']}): "
            + "; ".join(changes)
        )
