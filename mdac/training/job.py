"""One job of ``train.py``: check everything, then write the run's config and train.

``train.py`` composes the config with Hydra and calls ``run_job``; tests and notebooks call
it with ``mdac.composition.compose``'s config, so they run exactly what the command runs.
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path

from mdac.config import RunConfig
from mdac.training.loggers import close_logger, make_logger
from mdac.training.loop import train
from mdac.training.start import start_run

log = logging.getLogger(__name__)


def run_job(
    config: RunConfig, run_dir: str | Path, hydra_files: dict[str, str] | None = None
) -> dict:
    """Train ``config`` in ``run_dir``; returns the run's summary.

    Everything is checked before anything of the run is written (``start_run``: the ranges,
    the world, and that a resume continues the same run in the same world). Only then
    Hydra's own ``.hydra/`` files (``hydra_files``: ``mdac.composition.hydra_files``), the
    logger (a wandb run) and ``config.yaml`` (the resolved config, the world, the code
    version and the run's history) are created. A finished run resumed is left as it is.
    """
    with start_run(config, run_dir) as start:
        if start.finished is not None:  # resuming a finished run changes nothing
            return start.finished
        resolved = {**dataclasses.asdict(config), "world": start.world, "code": start.code}
        directory = start.directory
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
        try:
            summary = train(start, logger=logger, resolved=resolved)
        finally:
            close_logger(logger)
    log.info("run directory: %s", directory.path)
    return summary
