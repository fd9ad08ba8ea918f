"""Training jobs for tests, in this process: what ``python train.py <overrides>`` runs.

``train.py`` is ``run_job(typed(cfg), run_dir, hydra_files(cfg, hydra_cfg))`` around Hydra's
``main``; ``mdac.composition.compose`` composes the same config from conf/ without a command
line, so a test calls the command's own code path without starting an interpreter.
"""

from __future__ import annotations

import contextlib
import csv
import logging
import runpy
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig

from mdac.composition import CONF_DIR, compose, hydra_files, register, typed
from mdac.training.job import run_job

ROOT = Path(__file__).resolve().parents[1]

# These runs are short: a compile (~10 s) would dominate. ``train_job(..., compiled=True)``
# runs the default, compiled path.
EAGER = ("train.compile_update=false", "train.compile_physics=false", "train.progress=false")


def train_job(run_dir: str | Path, *overrides: str, compiled: bool = False) -> dict:
    """``python train.py hydra.run.dir=<run_dir> <overrides>`` (compilation and the progress
    bar off unless ``compiled``; later overrides win); returns the run's summary. A refused
    config or resume raises, as train.py would report it."""
    cfg = compose(*(("train.progress=false",) if compiled else EAGER), *overrides)
    return run_job(typed(cfg), run_dir, hydra_files(cfg, cfg.hydra))


def recorded_overrides(run_dir: str | Path, *but: str) -> list[str]:
    """The command-line overrides a run was started with (its ``.hydra/overrides.yaml``),
    without those of the keys in ``but`` (e.g. ``train.episodes``, to give a new budget)."""
    lines = (Path(run_dir) / ".hydra" / "overrides.yaml").read_text().splitlines()
    overrides = [line.removeprefix("- ") for line in lines if line.startswith("- ")]
    return [o for o in overrides if o.split("=", 1)[0] not in but]


def rows(path: str | Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@contextlib.contextmanager
def command_line(*args: str):
    """``sys.argv`` as ``python train.py ARGS`` sets it, and the root logger as it was after:
    Hydra configures logging for each job it runs (its train.log), here in the tests'
    process."""
    root = logging.getLogger()
    argv, handlers, level = sys.argv, root.handlers[:], root.level
    sys.argv = ["train.py", *args]
    try:
        yield
    finally:
        for handler in set(root.handlers) - set(handlers):
            handler.close()
        sys.argv, root.handlers[:], root.level = argv, handlers, level


def train_py(*args: str) -> None:
    """``python train.py ARGS``, its ``__main__`` run in this process (no interpreter to
    start): Hydra's own command line, sweeper and launcher around train.py's job. A refused
    job exits (SystemExit), as the command does."""
    with command_line(*args):
        runpy.run_path(str(ROOT / "train.py"), run_name="__main__")


def sweep_dirs(sweep_dir: str | Path, *overrides: str) -> list[str]:
    """The directories ``python train.py -m OVERRIDES hydra.sweep.dir=SWEEP_DIR`` gives its
    jobs (relative to SWEEP_DIR, in the sweep's order): Hydra's sweeper and launcher on
    conf/, each job composed and its directory made as train.py's would be, nothing
    trained."""
    register()
    dirs = []

    @hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
    def record(cfg) -> None:
        output = Path(HydraConfig.get().runtime.output_dir)
        dirs.append(output.relative_to(Path(sweep_dir).resolve()).as_posix())

    with command_line("-m", *overrides, f"hydra.sweep.dir={sweep_dir}"):
        record()
    return dirs
