"""One job of ``train.py``: check everything, then write the run's config and train.

``train.py`` composes the config with Hydra and calls ``run_job``; tests and notebooks call
it with ``mdac.composition.compose``'s config, so they run exactly what the command runs.
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path

import torch

from mdac.config import RunConfig
from mdac.training.loggers import close_logger, make_logger
from mdac.training.loop import run_start, train
from mdac.training.runlock import run_lock

log = logging.getLogger(__name__)


def run_job(
    config: RunConfig, run_dir: str | Path, hydra_files: dict[str, str] | None = None
) -> dict:
    """Train ``config`` in ``run_dir``; returns the run's summary.

    Everything is checked before anything of the run is written: the ranges, the world (a
    bad layout file fails here), and that a resume continues the same run in the same world.
    Only then Hydra's own ``.hydra/`` files (``hydra_files``: ``mdac.composition.hydra_files``),
    the logger (a wandb run) and ``config.yaml`` (the resolved config, the world, the code
    version and the run's history) are created. A finished run resumed is left as it is.
    """
    run_dir = Path(run_dir)
    config.check()
    if config.threads is not None:
        torch.set_num_threads(config.threads)
    with run_lock(run_dir):
        start = run_start(config, run_dir, config.resume)
        if start.finished is not None:  # resuming a finished run changes nothing
            return start.finished
        # config.yaml (with the run's history) is written by the run itself, as it starts
        # and at each checkpoint (mdac.training.run.TrainingRun).
        resolved = {**dataclasses.asdict(config), "world": start.world, "code": start.code}
        if hydra_files:
            (run_dir / ".hydra").mkdir(exist_ok=True)
            for name, text in hydra_files.items():
                (run_dir / ".hydra" / name).write_text(text)
        lg = config.logger
        logger = make_logger(
            lg.backend,
            run_dir,
            f"{config.maze.name}-{config.method.name}-{run_dir.name}",
            project=lg.project,
            group=lg.group,
            mode=lg.mode,
            config=resolved,
        )
        try:
            summary = train(
                config, run_dir, logger=logger, resume=config.resume, resolved=resolved, start=start
            )
        finally:
            close_logger(logger)
    log.info("run directory: %s", run_dir)
    return summary
