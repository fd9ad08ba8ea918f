"""The state of training between the steps of the loop: each job's counters, budget and
records, the logger scalars, the evaluation slots, the checkpoints.

What trains together is a group of jobs (one job alone: ``train.py`` without the batched
launcher): the seeds of every job are slots of one stack, job after job, each job's seeds
in order. Each seed has its own episodes, frames, budget and evaluations; a seed that has
spent its budget is frozen while the others go on, and a job whose seeds have all spent
theirs is finished then and there: its final checkpoint, greedy episode and summaries are
written, and its directory holds what a run of it alone would hold. Greedy evaluations wait
in slots (a snapshot of the seed's actors each) and run as one batched rollout when every
slot is taken, before a checkpoint, at a compaction and at a job's end.

A stack (``Stack``: the env, the agent, the evaluation worlds) holds the seeds that still
train. Once spent seeds hold enough of its slots (``compaction_due``), the others go on in
a smaller stack without them: each job carries its part of the old one (``carry``: what its
checkpoint would hold, less its spent seeds), exactly as a resume from that checkpoint
would, so a frozen slot is not stepped until the slowest seed ends. A spent seed of a job
that goes on waits outside the stack (``LeftSeed``) with its end taken as it left, and is
put back into each of the job's checkpoints.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import time
from collections import deque
from typing import NamedTuple

import numpy as np
import torch
from tqdm.auto import tqdm

from mdac.agents.agent import Losses, TrainingAgent, losses_of
from mdac.agents.seed_slices import concat_seeds, seeds_on, slice_seeds, take_seeds
from mdac.record.checkpoint import checkpoint_payload, counters_of
from mdac.record.counters import RunCounters, SeedCounters
from mdac.record.files import EPISODE_FIELDS, seed_summary
from mdac.record.writer import RunWriter
from mdac.training.greedy import greedy_episodes, summarize
from mdac.training.loggers import rewind_logger
from mdac.training.rng import rng_state
from mdac.training.start import RunStart, spent
from mdac.training.tracker import EpisodeTracker
from mdac.training.validation import job_validation, validate

log = logging.getLogger(__name__)


@dataclasses.dataclass
class Job:
    """One job of what trains together: where it starts (``start_run``), its logger and
    its resolved config as config.yaml holds it (None: no config.yaml)."""

    start: RunStart
    logger: object = None
    resolved: dict | None = None


class JobState:
    """One job's counters, records and logger, and where its seeds lie in the stack."""

    def __init__(self, job: Job, record: dict):
        start = job.start
        self.config, self.directory, self.logger = start.config, start.directory, job.logger
        self.layout = start.layout  # its world (a stack's env is its first job's world)
        # its seeds (n), of which those of ``in_stack`` (indices into them) are slots
        # offset .. of the stack it trains in (``TrainingRun.use``); a seed that has spent its
        # budget leaves the stack at a compaction (``TrainingRun.carry``), with what its
        # summary and the job's checkpoints need of it (``left``)
        self.offset, self.n = 0, start.config.seeds
        self.in_stack: list[int] = list(range(self.n))
        self.left: dict[int, LeftSeed] = {}
        self.record = record  # config, world, code, obs_dim: saved with every checkpoint
        self.restored = start.restored
        if self.restored is None:
            self.counters = RunCounters.fresh(self.n)
        else:
            self.counters = counters_of(self.restored)
            log.info("resuming %s at step %d", self.directory.checkpoint, self.counters.steps)
        # This process joins the run's history (config.yaml, summary.json and the checkpoint
        # all carry it): what trained the run, appended, never rewritten.
        self.counters.join(record["code"])
        self.writer = RunWriter(self.directory, self.counters, record.get("config"))
        config = self.config
        self.prefix = [""] if config.seeds == 1 else [f"seed{k}/" for k in config.seed_list]
        self.seconds_before = self.counters.seconds
        self.summary: dict | None = None  # set when the job has finished

    def spent(self, k: int) -> bool:
        return spent(self.config, self.counters.seeds[k])

    def finished(self) -> bool:
        return all(self.spent(k) for k in range(self.n))

    @property
    def seeds(self) -> range:
        """Its slots in the stack (its seeds ``in_stack``, in order)."""
        return range(self.offset, self.offset + len(self.in_stack))

    def stack_configs(self) -> list:
        """What its seeds in the stack train as, for ``make_stack``: its config, or where
        seeds have left, one config of each run of consecutive seeds that stayed (a seed's
        streams and values follow from its seed and config, not from its place)."""
        if len(self.in_stack) == self.n:
            return [self.config]
        runs: list[list[int]] = []
        for k in self.in_stack:
            if runs and runs[-1][-1] == k - 1:
                runs[-1].append(k)
            else:
                runs.append([k])
        return [
            dataclasses.replace(self.config, seed=self.config.seed + r[0], seeds=len(r))
            for r in runs
        ]


class SeedEnd(NamedTuple):
    """What a seed's summary holds of its end: its final greedy episode, its modules'
    updates and its validation block (None: no validation worlds)."""

    final: dict
    updates: dict
    validation: dict | None


class LeftSeed(NamedTuple):
    """A seed that left its job's stack, frozen (its budget spent): its part of the stack as
    it left (``agent``, ``robots``: one seed's, on the CPU), which the job's checkpoints put
    back in its place, and its ``end``, taken as it left (a frozen seed's actors no longer
    change: they are what the job's end would take). Its robots and noise streams stay as
    they were when it left, while a seed of a job trained alone drives on, frozen and
    unrecorded: the same records, but a resume with a larger budget goes on from there."""

    agent: dict
    robots: dict
    end: SeedEnd


class Stack(NamedTuple):
    """What the jobs that train together step: one env of every robot of every seed, one
    agent of every seed, and an evaluation slot a seed in each evaluation world."""

    env: object  # envs.MazeEnv
    agent: TrainingAgent
    eval_env: object  # greedy evaluations: one robot a seed
    validation_envs: dict  # validation worlds, every slot in each


class Carried(NamedTuple):
    """The jobs' parts of a stack, of the seeds that go on in it (``agent``: each job's
    seeds' state; ``robots``: each job's robots mid-episode, None where a checkpoint predates
    them), and the random state they go on from: what a new stack of them starts from."""

    agent: list[dict]
    robots: list[dict | None]
    rng: dict


class TrainingRun:
    """What the steps of the training loop share. One method per step of the loop.

    Made without writing anything; ``open`` writes each job's config.yaml and cuts its CSVs
    back to its checkpoint (``mdac.record.writer.RunWriter``). ``use`` gives it the stack of
    the jobs that train.
    """

    def __init__(self, jobs: list[Job], records: list[dict]):
        self.jobs = [JobState(job, record) for job, record in zip(jobs, records, strict=True)]
        self.stacked: list[JobState] = []  # the jobs of the stack, in its order
        self.slots: list[tuple[JobState, int]] = []  # stack slot -> (its job, seed index)
        first = self.jobs[0].config
        self.robots = first.train.num_envs  # per seed, the same in a group
        self.recent = deque(maxlen=50)  # training successes, for the progress bar
        # Greedy evaluations wait in slots, seed i's in slot i of the evaluation env (its
        # level and speed), a snapshot of its actors each, and run as one batched rollout
        # when every live seed's slot is taken, before a checkpoint and at a job's end.
        self.pending: dict[int, tuple[int, int]] = {}  # stack slot -> (episode, frames)
        self.bar = None
        self.started = time.perf_counter()  # training time; a resumed run adds its own
        self.episodes_at_checkpoint = self.episodes()

    def use(self, stack: Stack) -> None:
        """Train the unfinished jobs in ``stack`` (made for them, job after job) from now on."""
        assert not self.pending, "evaluations wait on the stack being replaced"
        self.env, self.agent = stack.env, stack.agent
        self.eval_env, self.validation_envs = stack.eval_env, stack.validation_envs
        self.stacked = self.unfinished()
        offset = 0
        for j in self.stacked:
            j.offset, offset = offset, offset + len(j.in_stack)
        self.slots = [(j, k) for j in self.stacked for k in j.in_stack]
        # A level set's training env: each checkpoint records the episodes each robot has
        # finished, which (with its stream) decides the levels it plays next.
        self.level_env = self.env if self.env.levels is not None else None
        # With per-module schedules the logger gets each module's noise scale.
        modules = self.agent.method.modules
        self.noise_modules = {
            id(j): list(modules) if any(j.config.noise.own(m) for m in modules) else []
            for j in self.stacked
        }
        self.tracker = EpisodeTracker(len(self.slots) * self.robots, self.jobs[0].config.device)

    def open(self) -> None:
        """Write each job's config.yaml, cut its records (and its logger's) back to its
        checkpoint, and show the progress bar (naming the jobs of a group)."""
        for j in self.jobs:
            j.writer.open()
            if j.restored is not None:  # the logger's record is cut back, as the CSVs
                names = [p.rstrip("/") for p in j.prefix]
                counts = [c.episodes for c in j.counters.seeds]
                rewind_logger(j.logger, dict(zip(names, counts, strict=True)))
        first = self.jobs[0].config
        desc = f"{self.agent.method.name} {first.maze.name}"
        if len(self.jobs) > 1:
            desc += f" [{len(self.jobs)} jobs: {', '.join(self.names(self.jobs))}]"
        self.bar = tqdm(
            total=sum(j.n * j.config.train.episodes for j in self.jobs),
            initial=self.episodes(),
            disable=not first.train.progress,
            unit="ep",
            desc=desc,
        )

    def release(self) -> None:
        """Let go of the stack (``use`` gives the next one)."""
        assert not self.pending, "evaluations wait on the stack being released"
        self.env = self.agent = self.eval_env = self.level_env = self.tracker = None
        self.validation_envs = {}

    def names(self, jobs: list[JobState]) -> list[str]:
        """``jobs``' run directories as the group's differ (below their common folder)."""
        common = os.path.commonpath([j.directory.path for j in self.jobs])
        return [str(j.directory.path.relative_to(common)) or "." for j in jobs]

    def restored_parts(self) -> Carried | None:
        """What the jobs' checkpoints carry (None: the jobs start fresh). They resume
        together from one step (``mdac.training.job.run_jobs``), so one random state."""
        restored = [j.restored for j in self.jobs]
        if restored[0] is None:
            return None
        return Carried(
            [r["agent"] for r in restored], [r.get("robots") for r in restored], restored[0]["rng"]
        )

    def carry(self) -> Carried:
        """The unfinished jobs' parts of this stack, as their checkpoints would hold them,
        less their seeds that have spent their budgets: those leave the stack here, each
        with what its job still needs of it (``LeftSeed``)."""
        self.run_evaluations()  # their rows belong to episodes counted so far
        live = self.unfinished()
        state = self.agent.state_dict(), self._robot_states()  # once: it copies the memories
        leaving = [i for i, (j, _) in enumerate(self.slots) if j.summary is None and self.spent(i)]
        if leaving:
            self._leave(leaving, *state)
        parts = self._parts(live, staying=True, state=state)
        for j in live:
            j.in_stack = [k for k in j.in_stack if k not in j.left]
        return Carried([a for _, a, _ in parts], [r for _, _, r in parts], rng_state())

    def _leave(self, slots: list[int], agent: dict, robots: dict) -> None:
        """The spent seeds at ``slots`` (of unfinished jobs) as ``LeftSeed``s of their jobs;
        ``agent``, ``robots``: the stack's state now."""
        ends = self._finals(slots, self.slots[slots[0]][0].config)  # validation.*: the group's
        for i, end in zip(slots, ends, strict=True):
            job, k = self.slots[i]
            job.left[k] = LeftSeed(
                agent=seeds_on(slice_seeds(agent, i, 1, len(self.slots)), "cpu"),
                robots={key: v[self._robot_rows([i])].cpu() for key, v in robots.items()},
                end=end,
            )

    def _finals(self, slots: list[int], config) -> list[SeedEnd]:
        """Each of ``slots``' end, its actors as they are now (one batched rollout of every
        evaluation world; ``config``: the validation's settings, a group's)."""
        for i in slots:
            self.agent.snapshot(i, i)
        episodes = greedy_episodes(self.agent.eval_policy, self.eval_env)
        validation = validate(
            self.agent.eval_policy, self.validation_envs, config, slots, len(self.slots)
        )
        return [
            SeedEnd(episodes[i], self.agent.module_updates(i), v)
            for i, v in zip(slots, validation, strict=True)
        ]

    def compaction_due(self, share: float | None) -> bool:
        """Do the seeds that have spent their budgets (of finished jobs or not) hold at least
        ``share`` of this stack's slots, while others still train (None: never)?"""
        done = sum(1 for i in range(len(self.slots)) if self.spent(i))
        return share is not None and 0 < done < len(self.slots) and done >= share * len(self.slots)

    def resume_robots(self, saved: list[dict | None]) -> None:
        """Every robot as the jobs' parts (``Carried.robots``) left it, mid-episode (the env,
        at the next reset, and the episodes' sums so far); a checkpoint written before they
        held the robots: each robot begins a new episode (of a level set: its next level)."""
        if all(s is not None for s in saved):
            robots = {k: torch.cat([s[k] for s in saved]) for k in saved[0]}
            self.env.resume_at({k: v for k, v in robots.items() if not k.startswith("tracker/")})
            self.tracker.load_state_dict(
                {
                    k.removeprefix("tracker/"): v
                    for k, v in robots.items()
                    if k.startswith("tracker/")
                }
            )
        elif self.level_env is not None:  # each robot's next level, as if it had not stopped
            r = self.robots
            levels = [
                e
                for j in self.stacked
                for k in j.in_stack
                for e in j.counters.level_episodes[k * r : (k + 1) * r]
            ]
            self.env.set_level_episodes(levels)

    def episodes(self) -> int:
        return sum(j.counters.episodes for j in self.jobs)

    def seed(self, i: int) -> tuple[JobState, SeedCounters, int]:
        """Stack slot i: its job, its counters, its index within the job."""
        job, k = self.slots[i]
        return job, job.counters.seeds[k], k

    def spent(self, i: int) -> bool:
        job, _, k = self.seed(i)
        return job.spent(k)

    def finished(self) -> bool:
        return all(j.summary is not None for j in self.jobs)

    def unfinished(self) -> list[JobState]:
        return [j for j in self.jobs if j.summary is None]

    def freeze_spent(self) -> None:
        for i in range(len(self.slots)):
            if self.spent(i):
                self.agent.freeze(i)

    # -- the steps of one loop iteration -----------------------------------------------------

    def store_and_update(self, steps) -> Losses:
        """Count the env step, let every module store its transitions, and update."""
        for j in self.jobs:
            if j.summary is None:
                j.counters.steps += 1
        for i in range(len(self.slots)):
            _, c, _ = self.seed(i)
            if not self.spent(i):
                c.frames += self.robots
        return self.agent.store_and_update(steps, self.jobs[0].config.train.updates_per_step)

    def record_episodes(self, steps, losses: Losses) -> None:
        """Each episode that ended: its CSV row and logger scalars, the noise annealing, its
        evaluation slot; then seeds that spent their budget are frozen, and jobs whose seeds
        all have are finished."""
        for row in self.tracker.add(steps):
            i = row.pop("robot") // self.robots
            job, c, k = self.seed(i)
            if self.spent(i):  # a finished seed's robots drive on; nothing is recorded
                continue
            c.episodes += 1
            episode = c.episodes
            row.update(episode=episode, frames=c.frames, noise_scale=self.agent.noise_scale(i))
            job.writer.episode(k, row)
            self.agent.anneal(i, c.frames)
            self.recent.append(row["success"])
            self._log_episode(job, k, i, row, losses)
            interval = job.config.eval.interval
            if interval and episode % interval == 0:
                if i in self.pending:  # its slot still waits: the waiting ones run first
                    self.run_evaluations()
                self.agent.snapshot(i, i)
                self.pending[i] = (episode, c.frames)
                if all(n in self.pending or self.spent(n) for n in range(len(self.slots))):
                    self.run_evaluations()
            self.bar.update(1)
            self.bar.set_postfix(success=f"{np.mean(self.recent):.2f}", ret=f"{row['return']:.3f}")
        self.freeze_spent()
        self.finish_spent()

    def finish_spent(self) -> None:
        for j in self.jobs:
            if j.summary is None and j.finished():
                self.finish(j)

    def _log_episode(self, job: JobState, k: int, i: int, row: dict, losses: Losses) -> None:
        if job.logger is None:
            return
        prefix, episode, logger = job.prefix[k], row["episode"], job.logger
        for key in EPISODE_FIELDS:  # the CSV row's figures, as the logger's scalars
            if key not in ("episode", "frames"):
                logger.log_scalar(f"{prefix}train/{key}", row[key], step=episode)
        for m in self.noise_modules[id(job)]:
            logger.log_scalar(f"{prefix}noise/{m}", self.agent.noise_scale(i, m), step=episode)
        for name, values in losses_of(losses, i).items():
            for key, value in values.items():
                logger.log_scalar(f"{prefix}{name}/{key}", value, step=episode)

    def run_evaluations(self) -> None:
        """The greedy episodes of every taken slot, as one batched rollout; their rows."""
        if not self.pending:
            return
        episodes = self.jobs[0].config.eval.episodes
        runs = [greedy_episodes(self.agent.eval_policy, self.eval_env) for _ in range(episodes)]
        for i, (episode, frames) in sorted(self.pending.items()):
            job, c, k = self.seed(i)
            result = summarize([run[i] for run in runs])
            job.writer.evaluation(k, {**result, "episode": episode, "frames": frames})
            if result["success_rate"] > 0 and c.first_greedy_success is None:
                c.first_greedy_success = episode
            if job.logger is not None:
                for key in ("success_rate", "mean_steps", "mean_return", "mean_speed"):
                    job.logger.log_scalar(f"{job.prefix[k]}eval/{key}", result[key], step=episode)
        self.pending.clear()

    # -- checkpoints and a job's end -------------------------------------------------------

    def checkpoint_if_due(self) -> None:
        """A checkpoint of every unfinished job each ``checkpoint.interval`` episodes (per
        seed, on average), all at the same step (a group resumes together)."""
        live = self.unfinished()
        interval = self.jobs[0].config.checkpoint.interval * sum(j.n for j in live)
        finished = self.episodes()
        if interval and finished // interval > self.episodes_at_checkpoint // interval:
            self.checkpoint(live)
        self.episodes_at_checkpoint = finished

    def _robot_states(self) -> dict[str, torch.Tensor]:
        """Every robot of the stack mid-episode: the env's state and the episodes' sums."""
        return {
            **self.env.state_dict(),
            **{f"tracker/{k}": v for k, v in self.tracker.state_dict().items()},
        }

    def _robot_rows(self, slots: list[int]) -> torch.Tensor:
        """The env's rows of the robots of ``slots``, slot after slot."""
        return torch.tensor([i * self.robots + r for i in slots for r in range(self.robots)])

    def _parts(
        self, jobs: list[JobState], staying: bool = False, state: tuple | None = None
    ) -> list[tuple[JobState, dict, dict]]:
        """Each of ``jobs``' part of the stack: (the job, its seeds' agent state, its robots),
        copies that own their memory. A checkpoint's part holds every seed of the job, those
        that left the stack put back in their places; with ``staying``, a part holds only
        the seeds that go on (``carry``). ``state``: the stack's (agent, robots), if taken."""
        agent, robots = state or (self.agent.state_dict(), self._robot_states())
        parts = []
        for j in jobs:
            if j.left and not staying:
                parts.append((j, *self._with_left(j, agent, robots)))
                continue
            slots = [i for i in j.seeds if not (staying and self.spent(i))]
            own = take_seeds(agent, slots, len(self.slots))
            rows = self._robot_rows(slots)
            parts.append((j, own, {k: v[rows].clone() for k, v in robots.items()}))
        return parts

    def _with_left(self, job: JobState, agent: dict, robots: dict) -> tuple[dict, dict]:
        """``job``'s state of all its seeds, from the stack's ``agent`` and ``robots`` (its
        seeds ``in_stack``) and its ``left`` seeds put back in their places. What every seed
        shares (a stream's step) is the stack's; a left seed's own stream states are as it
        left (``LeftSeed``)."""
        size, device = len(self.slots), job.config.device
        slot = dict(zip(job.in_stack, job.seeds, strict=True))  # seed index -> stack slot
        pieces = [
            slice_seeds(agent, slot[k], 1, size)
            if k in slot
            else seeds_on(job.left[k].agent, device)
            for k in range(job.n)
        ]
        merged = concat_seeds(pieces, [1] * job.n, shared_from=job.in_stack[0])
        merged_robots = {
            key: torch.cat(
                [
                    value[self._robot_rows([slot[k]])]
                    if k in slot
                    else job.left[k].robots[key].to(value.device)
                    for k in range(job.n)
                ]
            )
            for key, value in robots.items()
        }
        return merged, merged_robots

    def checkpoint(self, jobs: list[JobState]) -> None:
        self.run_evaluations()  # their rows belong to episodes the checkpoints have counted
        rng = rng_state()
        for j, agent, robots in self._parts(jobs):
            j.counters.seconds = j.seconds_before + time.perf_counter() - self.started
            j.counters.advance()
            if self.level_env is not None:  # every robot is inside an episode it began
                j.counters.level_episodes = (robots["level_episodes"] - 1).tolist()
            payload = checkpoint_payload(
                agent=agent,
                counters=j.counters,
                rng=rng,
                settings=dataclasses.asdict(j.config),
                record=j.record,
                robots=robots,
            )
            j.writer.checkpoint(payload)

    def finish(self, job: JobState) -> None:
        """A job's end: its final checkpoint (its time counts training only), then each of
        its seeds' final greedy episode and summary."""
        self.checkpoint([job])
        job.writer.close()
        stayed = dict(zip(job.in_stack, self._finals(list(job.seeds), job.config), strict=True))
        ends = [stayed[k] if k in stayed else job.left[k].end for k in range(job.n)]
        job.left = {}  # their state is in the final checkpoint; their ends are in ``ends``
        world = job.record["world"]
        provenance = {
            "world": {key: world[key] for key in ("name", "digest", "settings")},
            "code": job.record["code"],
            "history": job.counters.history_dicts(),
        }
        seconds = job.counters.seconds
        per_seed = [
            seed_summary(seed, c, seconds, e.final, e.updates, provenance, e.validation)
            for seed, c, e in zip(job.config.seed_list, job.counters.seeds, ends, strict=True)
        ]
        job.summary = job.writer.summaries(
            per_seed,
            [e.final for e in ends],
            provenance,
            job_validation([e.validation for e in ends]),
        )
        log.info("finished %s: %d seed(s)", job.directory.path, job.n)

    def close(self) -> None:
        self.bar.close()
        for j in self.jobs:
            j.writer.close()
