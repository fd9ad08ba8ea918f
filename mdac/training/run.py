"""One training run's state between the steps of the loop: the counters and budget of each
seed, its CSV records and logger scalars, the evaluation slots, the checkpoint.

Each seed of a seed-batched run has its own episodes, frames, budget and evaluations; a
seed that has spent its budget is frozen while the others go on. Greedy evaluations wait
in slots (a snapshot of the seed's actors each) and run as one batched rollout when every
slot is taken, before a checkpoint and at the end.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections import deque

import numpy as np
from tqdm.auto import tqdm

from mdac.agents.agent import Losses, TrainingAgent, losses_of
from mdac.record.checkpoint import checkpoint_payload, counters_of
from mdac.record.counters import RunCounters
from mdac.record.writer import RunWriter
from mdac.training.greedy import greedy_episodes, summarize
from mdac.training.loggers import rewind_logger
from mdac.training.rng import rng_state
from mdac.training.start import RunStart, spent
from mdac.training.tracker import EpisodeTracker

log = logging.getLogger(__name__)


class TrainingRun:
    """What the steps of the training loop share: counters per seed, the run's records and
    the logger, the evaluation slots, the checkpoint. One method per step of the loop.

    Made without writing anything; ``open`` writes config.yaml and cuts the CSVs back to
    the checkpoint (``mdac.record.writer.RunWriter``).
    """

    def __init__(
        self,
        start: RunStart,
        agent: TrainingAgent,
        eval_env,
        logger,
        record: dict,
        env=None,
    ):
        config = start.config
        self.config, self.agent, self.eval_env, self.logger = config, agent, eval_env, logger
        # A level set's training env: each checkpoint records the episodes each robot has
        # finished, which (with its stream) decides the levels it plays next.
        self.level_env = env if env is not None and env.levels is not None else None
        self.record = record  # config, world, code, obs_dim: saved with every checkpoint
        restored = start.restored
        if restored is None:
            self.counters = RunCounters.fresh(config.seeds)
        else:
            self.counters = counters_of(restored)
            log.info("resuming from %s at step %d", start.directory.checkpoint, self.counters.steps)
        # This process joins the run's history (config.yaml, summary.json and the checkpoint
        # all carry it): what trained the run, appended, never rewritten.
        self.counters.join(record["code"])
        self.writer = RunWriter(start.directory, self.counters, record.get("config"))
        self.per_seed = self.counters.seeds
        self.prefix = [""] if config.seeds == 1 else [f"seed{k}/" for k in config.seed_list]
        # With per-module schedules the logger gets each module's noise scale.
        apart = any(config.noise.own(m) for m in agent.method.modules)
        self.noise_modules = list(agent.method.modules) if apart else []
        self.resumed = restored is not None
        self.tracker = EpisodeTracker(config.seeds * config.train.num_envs, config.device)
        self.recent = deque(maxlen=50)  # training successes, for the progress bar
        # Greedy evaluations wait in slots (a snapshot of the seed's actors each) and run as
        # one batched rollout when every slot is taken, before a checkpoint and at the end.
        self.pending: list[tuple[int, int, int]] = []  # (seed index, episode, frames) per slot
        self.bar = None
        # Training time over all the processes of a run (a resumed run adds its own).
        self.started, self.seconds_before = time.perf_counter(), self.counters.seconds
        self.episodes_at_checkpoint = self.episodes()

    def open(self) -> None:
        """Write config.yaml, cut the records (and the logger's) back to the checkpoint,
        and show the progress bar."""
        self.writer.open()
        if self.resumed:  # the logger's record is cut back to the checkpoint, as the CSVs
            names = [p.rstrip("/") for p in self.prefix]
            counts = [c.episodes for c in self.per_seed]
            rewind_logger(self.logger, dict(zip(names, counts, strict=True)))
        config = self.config
        self.bar = tqdm(
            total=config.seeds * config.train.episodes,
            initial=self.episodes(),
            disable=not config.train.progress,
            unit="ep",
            desc=f"{self.agent.method.name} {config.maze.name}",
        )

    def level_episodes(self) -> list[int]:
        """The episodes each robot of a level set had finished at the checkpoint."""
        return self.counters.level_episodes

    def episodes(self) -> int:
        return self.counters.episodes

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
        self.counters.steps += 1
        for i, c in enumerate(self.per_seed):
            if not self.spent(i):
                c.frames += self.config.train.num_envs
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
            c.episodes += 1
            episode = c.episodes
            row.update(episode=episode, frames=c.frames, noise_scale=self.agent.noise_scale(i))
            self.writer.episode(i, row)
            self.agent.anneal(i)
            self.recent.append(row["success"])
            self._log_episode(i, row, losses)
            if self.config.eval.interval and episode % self.config.eval.interval == 0:
                self.agent.snapshot(i, len(self.pending))
                self.pending.append((i, episode, c.frames))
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
            self.writer.evaluation(i, {**result, "episode": episode, "frames": frames})
            if result["success_rate"] > 0 and self.per_seed[i].first_greedy_success is None:
                self.per_seed[i].first_greedy_success = episode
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

    def checkpoint(self) -> None:
        self.run_evaluations()  # their rows belong to episodes the checkpoint has counted
        self.counters.seconds = self.seconds_before + time.perf_counter() - self.started
        self.counters.advance()
        if self.level_env is not None:  # every robot is inside an episode it began: not done
            self.counters.level_episodes = (self.level_env.level_episodes - 1).tolist()
        payload = checkpoint_payload(
            agent=self.agent.state_dict(),
            counters=self.counters,
            rng=rng_state(),
            settings=dataclasses.asdict(self.config),
            record=self.record,
        )
        self.writer.checkpoint(payload)

    def close(self) -> None:
        self.writer.close()
