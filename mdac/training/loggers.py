"""Experiment loggers: TorchRL's CSV, Weights & Biases and TensorBoard loggers, built from
plain arguments. wandb never prompts: offline unless asked otherwise."""

from __future__ import annotations

import os
from pathlib import Path

from torchrl.record.loggers import CSVLogger, Logger

from mdac.config import LOGGER_BACKENDS, WANDB_MODES, missing_backend
from mdac.record.directory import RunDirectory
from mdac.record.files import write_atomic


def make_logger(
    backend: str,
    run_dir: RunDirectory | str | Path,
    exp_name: str,
    project: str = "mdac",
    group: str | None = None,
    mode: str = "offline",
    config: dict | None = None,
) -> Logger | None:
    """``run_dir``: the run's directory (its ``logs/`` get the CSV and TensorBoard files,
    wandb its own ``wandb/``)."""
    directory = run_dir if isinstance(run_dir, RunDirectory) else RunDirectory(Path(run_dir))
    if backend == "none":
        return None
    if backend == "csv":
        logger = CSVLogger(exp_name, log_dir=str(directory.logs))
    elif backend == "wandb":
        if mode not in WANDB_MODES:
            raise ValueError(f"logger.mode={mode!r}: expected one of {WANDB_MODES}")
        from torchrl.record.loggers.wandb import WandbLogger

        os.environ.setdefault("WANDB_SILENT", "true")
        logger = WandbLogger(
            exp_name,
            offline=mode == "offline",
            save_dir=str(directory.path),
            project=project,
            group=group,
            mode=mode,
            log_env_packages=False,
        )
    elif backend == "tensorboard":
        missing = missing_backend(backend)
        if missing:
            raise ImportError(missing)
        from torchrl.record.loggers.tensorboard import TensorboardLogger

        logger = TensorboardLogger(exp_name, log_dir=str(directory.logs))
    else:
        raise ValueError(f"logger.backend={backend!r}: expected one of {LOGGER_BACKENDS}")
    if config is not None:
        logger.log_hparams(config)
    return logger


def rewind_logger(logger: Logger | None, last_episode: dict[str, int]) -> None:
    """On resume, cut TorchRL's CSVLogger back to the checkpoint, as the run's own CSVs are
    (every scalar is logged at its seed's episode number): ``last_episode[prefix]`` is the
    last episode kept for the metrics under ``prefix`` (``""`` with one seed, ``"seed3"``).
    A torn last line goes too. wandb and TensorBoard keep append-only event files: after a
    resume they hold the replayed episodes twice (the later value is the run's)."""
    if not isinstance(logger, CSVLogger):
        return
    root = Path(logger.experiment.log_dir) / "scalars"
    for prefix, last in last_episode.items():
        for path in sorted((root / prefix).rglob("*.csv")):
            kept = []
            for line in path.read_text().splitlines():
                step, _, value = line.partition(",")
                if step.isdigit() and value and int(step) <= last:
                    kept.append(line + "\n")
            write_atomic(path, "".join(kept))


def close_logger(logger: Logger | None) -> None:
    """wandb runs must finish per job, or a multirun's jobs merge into one run."""
    if logger is None:
        return
    experiment = getattr(logger, "experiment", None)
    if hasattr(experiment, "finish"):
        experiment.finish()
