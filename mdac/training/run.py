"""One training run's state between the steps of the loop: the counters and budget of each
seed, its CSV records and logger scalars, the evaluation slots, the checkpoint.

Each seed of a seed-batched run has its own episodes, frames, budget and evaluations; a
seed that has spent its budget is frozen while the others go on. Greedy evaluations wait
in slots (a snapshot of the seed's actors each) and run as one batched rollout when every
slot is taken, before a checkpoint and at the end.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import time
from collections import deque
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf
from tqdm.auto import tqdm

from mdac.agents.agent import Losses, TrainingAgent, losses_of
from mdac.config import RunConfig
from mdac.training.builders import seed_dirs
from mdac.training.checkpoint import CHECKPOINT, rng_state, save_checkpoint
from mdac.training.greedy import greedy_episodes, summarize
from mdac.training.loggers import rewind_logger
from mdac.training.provenance import advance_history, history_entry, history_of
from mdac.training.records import (
    EPISODE_FIELDS,
    EPISODES_CSV,
    EVAL_CSV,
    EVAL_FIELDS,
    CsvLog,
    EpisodeTracker,
    truncate_csv,
    write_atomic,
)

log = logging.getLogger(__name__)


def finished_summary(config: RunConfig, run_dir: Path, restored: dict | None) -> dict | None:
    """The summary of a run that has finished its budget (resuming it changes nothing, and
    writes nothing), else None."""
    summary = Path(run_dir) / "summary.json"
    if restored is None or not summary.exists():
        return None
    if not all(spent(config, c) for c in restored["counters"]["seeds"]):
        return None
    log.info("%s has finished its budget: left as it is", run_dir)
    return json.loads(summary.read_text())


def spent(config: RunConfig, counters: dict) -> bool:
    """Has a seed (its ``counters``) used its episode or frame budget?"""
    frames = config.train.frames
    return counters["episodes"] >= config.train.episodes or (
        frames is not None and counters["frames"] >= frames
    )


class TrainingRun:
    """What the steps of the training loop share: counters per seed, the CSVs and the
    logger, the evaluation slots, the checkpoint. One method per step of the loop."""

    def __init__(
        self,
        config: RunConfig,
        run_dir: Path,
        agent: TrainingAgent,
        eval_env,
        logger,
        restored: dict | None,
        record: dict,
        env=None,
    ):
        self.config, self.agent, self.eval_env, self.logger = config, agent, eval_env, logger
        # A level set's training env: each checkpoint records the episodes each robot has
        # finished, which (with its stream) decides the levels it plays next.
        self.level_env = env if env is not None and env.levels is not None else None
        self.record = record  # config, world, code, obs_dim: saved with every checkpoint
        self.checkpoint_path = run_dir / CHECKPOINT
        fresh = {"episodes": 0, "frames": 0, "first_greedy_success": None}
        self.counters = {"steps": 0, "seeds": [dict(fresh) for _ in range(config.seeds)]}
        history = history_of(restored)
        if restored is not None:
            self.counters = restored["counters"]
            log.info("resuming from %s at step %d", self.checkpoint_path, self.counters["steps"])
        # This process joins the run's history (config.yaml, summary.json and the checkpoint
        # all carry it): what trained the run, appended, never rewritten.
        self.counters["history"] = [*history, history_entry(record["code"], self.counters)]
        self.config_path = run_dir / "config.yaml"
        self._write_config()
        self.per_seed = self.counters["seeds"]
        self.prefix = [""] if config.seeds == 1 else [f"seed{k}/" for k in config.seed_list]
        # With per-module schedules the logger gets each module's noise scale.
        apart = any(config.noise.own(m) for m in agent.method.modules)
        self.noise_modules = list(agent.method.modules) if apart else []
        if restored is not None:  # the logger's record is cut back to the checkpoint, as the CSVs
            names = [p.rstrip("/") for p in self.prefix]
            counts = [c["episodes"] for c in self.per_seed]
            rewind_logger(logger, dict(zip(names, counts, strict=True)))
        self.episode_logs, self.eval_logs = [], []
        for d, c in zip(seed_dirs(config, run_dir), self.per_seed, strict=True):
            d.mkdir(parents=True, exist_ok=True)
            if c["episodes"] == 0:  # a fresh run owns its CSVs
                for name in (EPISODES_CSV, EVAL_CSV):
                    (d / name).unlink(missing_ok=True)
            truncate_csv(d / EPISODES_CSV, c["episodes"])  # rows written after the checkpoint
            truncate_csv(d / EVAL_CSV, c["episodes"])
            self.episode_logs.append(CsvLog(d / EPISODES_CSV, EPISODE_FIELDS))
            self.eval_logs.append(CsvLog(d / EVAL_CSV, EVAL_FIELDS))
        self.tracker = EpisodeTracker(config.seeds * config.train.num_envs, config.device)
        self.recent = deque(maxlen=50)  # training successes, for the progress bar
        # Greedy evaluations wait in slots (a snapshot of the seed's actors each) and run as
        # one batched rollout when every slot is taken, before a checkpoint and at the end.
        self.pending: list[tuple[int, int, int]] = []  # (seed index, episode, frames) per slot
        self.bar = tqdm(
            total=config.seeds * config.train.episodes,
            initial=self.episodes(),
            disable=not config.train.progress,
            unit="ep",
            desc=f"{agent.method.name} {config.maze.name}",
        )
        # Training time over all the processes of a run (a resumed run adds its own).
        self.started, self.seconds_before = time.perf_counter(), self.counters.get("seconds", 0.0)
        self.episodes_at_checkpoint = self.episodes()

    def level_episodes(self) -> list[int]:
        """The episodes each robot of a level set had finished at the checkpoint."""
        return self.counters["level_episodes"]

    def episodes(self) -> int:
        return sum(c["episodes"] for c in self.per_seed)

    def spent(self, i: int) -> bool:
        return spent(self.config, self.per_seed[i])

    def finished(self) -> bool:
        return all(self.spent(i) for i in range(self.config.seeds))

    def freeze_spent(self) -> None:
        for i in range(self.config.seeds):
            if self.spent(i):
                self.agent.freeze(i)

    # -- the steps of one loop iteration -----------------------------------------------------

    def learn(self, steps) -> Losses:
        """Count the env step, let every module store its transitions, and update."""
        self.counters["steps"] += 1
        for i, c in enumerate(self.per_seed):
            if not self.spent(i):
                c["frames"] += self.config.train.num_envs
        self.agent.store(steps)
        losses = {}
        for _ in range(self.config.train.updates_per_step):
            losses = self.agent.update()
        return losses

    def record_episodes(self, steps, losses: Losses) -> None:
        """Each episode that ended: its CSV row and logger scalars, the noise annealing, its
        evaluation slot; then seeds that spent their budget are frozen."""
        for row in self.tracker.add(steps):
            i = row.pop("robot") // self.config.train.num_envs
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
            if self.config.eval.interval and episode % self.config.eval.interval == 0:
                self.agent.snapshot(i, len(self.pending))
                self.pending.append((i, episode, c["frames"]))
                if len(self.pending) == self.config.seeds:
                    self.run_evaluations()
            self.bar.update(1)
            self.bar.set_postfix(success=f"{np.mean(self.recent):.2f}", ret=f"{row['return']:.3f}")
        self.freeze_spent()

    def _log_episode(self, i: int, row: dict, losses: Losses) -> None:
        if self.logger is None:
            return
        prefix, episode = self.prefix[i], row["episode"]
        for key in (
            "return",
            "steps",
            "success",
            "collision",
            "mean_speed",
            "speed_worker_fraction",
            "noise_scale",
        ):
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
        config = self.config
        runs = [
            greedy_episodes(self.agent.eval_policy, self.eval_env)
            for _ in range(config.eval.episodes)
        ]
        for slot, (i, episode, frames) in enumerate(self.pending):
            result = summarize([run[slot] for run in runs])
            self.eval_logs[i].write({**result, "episode": episode, "frames": frames})
            if result["success_rate"] > 0 and self.per_seed[i]["first_greedy_success"] is None:
                self.per_seed[i]["first_greedy_success"] = episode
            if self.logger is not None:
                for key in ("success_rate", "mean_steps", "mean_return", "mean_speed"):
                    self.logger.log_scalar(f"{self.prefix[i]}eval/{key}", result[key], step=episode)
        self.pending.clear()

    # -- checkpoints ---------------------------------------------------------------------

    def checkpoint_if_due(self) -> None:
        """A checkpoint each ``checkpoint.interval`` episodes (per seed, on average)."""
        interval = self.config.checkpoint.interval * self.config.seeds
        finished = self.episodes()
        if interval and finished // interval > self.episodes_at_checkpoint // interval:
            self.checkpoint()
        self.episodes_at_checkpoint = finished

    def _write_config(self) -> None:
        """config.yaml: the resolved config (what ``train.py`` ran, if it did) and the
        run's history so far, replaced atomically; rewritten with each checkpoint."""
        if self.record.get("config") is not None:
            resolved = {**self.record["config"], "history": self.counters["history"]}
            write_atomic(self.config_path, OmegaConf.to_yaml(OmegaConf.create(resolved)))

    def checkpoint(self) -> None:
        self.run_evaluations()  # their rows belong to episodes the checkpoint has counted
        self.counters["seconds"] = self.seconds_before + time.perf_counter() - self.started
        advance_history(self.counters["history"], self.counters)
        if self.level_env is not None:  # every robot is inside an episode it began: not done
            self.counters["level_episodes"] = (self.level_env.level_episodes - 1).tolist()
        self._write_config()
        save_checkpoint(
            self.checkpoint_path,
            {
                "kind": type(self.agent).__name__,
                "agent": self.agent.state_dict(),
                "counters": self.counters,
                "rng": rng_state(),
                "settings": dataclasses.asdict(self.config),
                **self.record,
            },
        )

    def close(self) -> None:
        for log_file in self.episode_logs + self.eval_logs:
            log_file.close()
