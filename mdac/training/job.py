"""The jobs of ``train.py``: check everything, then write each run's config and train.

``train.py`` composes the config with Hydra and calls ``run_job``; the batched launcher
(``hydra/launcher=batched``) calls ``run_jobs`` with a group of a multirun's jobs that can
share one process; tests and notebooks call either with ``mdac.composition.compose``'s
config, so they run exactly what the commands run.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
from pathlib import Path
from typing import NamedTuple

from mdac.config import RunConfig
from mdac.record.checkpoint import counters_of
from mdac.record.files import config_record
from mdac.training.loggers import close_logger, make_logger
from mdac.training.loop import train
from mdac.training.run import Job
from mdac.training.start import RunStart, start_run

log = logging.getLogger(__name__)


class JobSpec(NamedTuple):
    """A job as a launcher hands it over: its typed config, its run directory and Hydra's
    own record of it (``mdac.composition.hydra_files``; None: no ``.hydra/``)."""

    config: RunConfig
    run_dir: Path
    hydra_files: dict[str, str] | None = None


def run_job(
    config: RunConfig, run_dir: str | Path, hydra_files: dict[str, str] | None = None
) -> dict:
    """Train ``config`` in ``run_dir``; returns the run's summary (``run_jobs`` of one)."""
    (summary,) = run_jobs([JobSpec(config, Path(run_dir), hydra_files)])
    return summary


def run_jobs(specs: list[JobSpec], compact_at: float | None = None) -> list[dict]:
    """Train the jobs ``specs`` in this process, in one stack where they can share one (the
    caller grouped them: ``mdac.config.members``); returns each job's summary. Once spent
    seeds hold ``compact_at`` of a stack's seeds, the others go on in a smaller stack
    (``mdac.training.loop.train``; None: never; the batched launcher's
    ``hydra.launcher.compact_at``).

    Everything of every job is checked before anything is written (``start_run``: the
    ranges, the world, and that a resume continues the same run in the same world). Only
    then each job's ``.hydra/`` files, logger (a wandb run) and ``config.yaml`` (the
    resolved config, the world, the code version and the run's history) are created. A
    finished run resumed is left as it is; jobs resuming from different steps train in
    stacks of their own, one after the other.
    """
    summaries: list[dict | None] = [None] * len(specs)
    with contextlib.ExitStack() as held:  # every job's lock, for the whole group
        starts = [held.enter_context(start_run(s.config, s.run_dir)) for s in specs]
        for start in starts:
            log.info("%s", _announce(start))
        stacks: dict[int, list[int]] = {}  # the step a job resumes from -> its jobs
        for i, start in enumerate(starts):
            if start.finished is not None:  # resuming a finished run changes nothing
                summaries[i] = start.finished
            else:
                stacks.setdefault(_resume_step(start), []).append(i)
        if len(stacks) > 1:
            log.info("jobs resume from different steps: %d stacks in turn", len(stacks))
        for members in stacks.values():
            jobs = [_job(starts[i], specs[i].hydra_files) for i in members]
            try:
                for i, summary in zip(members, train(jobs, compact_at), strict=True):
                    summaries[i] = summary
            finally:
                for job in jobs:
                    close_logger(job.logger)
    for spec in specs:
        log.info("run directory: %s", spec.run_dir)
    return summaries


def _announce(start: RunStart) -> str:
    """What a job is about to train and where, said before it starts (a layout file takes
    its maze group's budget: the line shows which)."""
    c, settings = start.config, start.layout.settings
    how = "resuming" if start.restored is not None else "training"
    anneal = (
        f"noise.anneal_episodes={c.noise.anneal_episodes}"
        if c.noise.anneal_frames is None
        else f"noise.anneal_frames={c.noise.anneal_frames}"
    )
    return (
        f"{how} {c.method.name} on {c.maze.name} ({start.world.get('source', c.maze.family)}) "
        f"at v0 {settings.v0:g}, train.episodes={c.train.episodes} (a seed), "
        f"{anneal}; run directory: {start.directory.path}"
    )


def _resume_step(start: RunStart) -> int:
    """The step a job's stack continues from: every seed of a stack draws its random
    numbers at the stack's step (``mdac.agents.exploration.SeedStream``)."""
    return 0 if start.restored is None else counters_of(start.restored).steps


def _job(start: RunStart, hydra_files: dict[str, str] | None) -> Job:
    """A started job's Hydra files, logger and resolved config: written now, as it trains."""
    config, directory = start.config, start.directory
    resolved = config_record(dataclasses.asdict(config), start.world, start.code)
    if hydra_files:
        directory.hydra.mkdir(exist_ok=True)
        for name, text in hydra_files.items():
            (directory.hydra / name).write_text(text)
    lg = config.logger
    logger = make_logger(
        lg.backend,
        directory,
        f"{config.maze.name}-{config.method.name}-{directory.path.name}",
        project=lg.project,
        group=lg.group,
        mode=lg.mode,
        config=resolved,
    )
    return Job(start, logger, resolved)
