"""The layout of a run directory: every file's name, written here and nowhere else.

A run directory is the contract between training (which writes it), resume, evaluation,
export, the report and the docs (which read it)::

    <run>/                      one job of train.py (Hydra's run or sweep directory)
        config.yaml             the resolved config, the world, the code, the run's history
        checkpoint.pt           agent, counters, RNG states, settings, world (data only)
        summary.json            of a seed-batched run: every seed's summary together
        .run.lock               held by the one process that trains the run
        .hydra/                 Hydra's own record of the job (config, hydra, overrides)
        logs/                   the logger's files (CSV, TensorBoard) or wandb/
        eval/                   what ``python -m mdac.evaluate`` writes: in the run's own
                                world here, elsewhere in eval/<world>/ (``evaluation_dir``)
        episodes.csv, eval.csv, greedy_episode.csv, summary.json, levels_eval.json
                                a seed's records: here for one seed, else in seed<k>/

A seed-batched run (``seeds > 1``) keeps each seed's records in ``<run>/seed<k>/``; its
checkpoint and config stay in ``<run>``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from pathlib import Path

CONFIG = "config.yaml"
CHECKPOINT = "checkpoint.pt"
SUMMARY = "summary.json"
LOCK = ".run.lock"
HYDRA = ".hydra"
# Hydra's own record of a job, in .hydra/ (its names, as Hydra itself would write them).
HYDRA_CONFIG, HYDRA_HYDRA, HYDRA_OVERRIDES = "config.yaml", "hydra.yaml", "overrides.yaml"
LOGS = "logs"
EVALUATIONS = "eval"
EPISODES = "episodes.csv"
EVALS = "eval.csv"
GREEDY = "greedy_episode.csv"  # the final greedy episode, step by step
LEVELS_EVAL = "levels_eval.json"  # a seed's evaluation on held-out levels (the report's cache)

# A seed's small files: what ``--keep-runs`` copies beside a report (no checkpoint).
SEED_FILES = (EPISODES, EVALS, GREEDY, SUMMARY, LEVELS_EVAL)
# What Hydra and a refused job leave in a run directory before the run wrote anything.
EMPTY_RUN_FILES = frozenset({"train.log", LOCK})


@dataclasses.dataclass(frozen=True)
class SeedDirectory:
    """Where one seed's records are: the run directory itself, or ``<run>/seed<k>/``."""

    path: Path
    seed: int | None = None  # None: not known from the path alone (the report reads it)

    @property
    def episodes(self) -> Path:
        return self.path / EPISODES

    @property
    def evals(self) -> Path:
        return self.path / EVALS

    @property
    def greedy(self) -> Path:
        return self.path / GREEDY

    @property
    def summary(self) -> Path:
        return self.path / SUMMARY

    @property
    def levels_eval(self) -> Path:
        return self.path / LEVELS_EVAL


@dataclasses.dataclass(frozen=True)
class RunDirectory:
    """One run's directory and its seeds' (``seeds``: the run's seed list, in order)."""

    path: Path
    seeds: tuple[int, ...] = (0,)

    def __post_init__(self):
        object.__setattr__(self, "path", Path(self.path))
        object.__setattr__(self, "seeds", tuple(int(s) for s in self.seeds))

    @classmethod
    def of(cls, path: str | Path, seed_list: Iterable[int]) -> RunDirectory:
        return cls(Path(path), tuple(seed_list))

    @property
    def config(self) -> Path:
        return self.path / CONFIG

    @property
    def checkpoint(self) -> Path:
        return self.path / CHECKPOINT

    @property
    def summary(self) -> Path:
        """The run's summary: one seed's own, or of a seed-batched run all of them."""
        return self.path / SUMMARY

    @property
    def lock(self) -> Path:
        return self.path / LOCK

    @property
    def hydra(self) -> Path:
        return self.path / HYDRA

    @property
    def logs(self) -> Path:
        return self.path / LOGS

    @property
    def batched(self) -> bool:
        return len(self.seeds) > 1

    def seed_dirs(self) -> list[SeedDirectory]:
        if not self.batched:
            return [SeedDirectory(self.path, self.seeds[0])]
        return [SeedDirectory(self.path / f"seed{k}", k) for k in self.seeds]

    def seed_index(self, path: str | Path) -> int:
        """The index of the seed whose records are in ``path``; a ValueError naming the
        seeds' directories where ``path`` is none of them."""
        dirs = [d.path for d in self.seed_dirs()]
        if Path(path) not in dirs:
            seeds = ", ".join(str(d) for d in dirs)
            raise ValueError(f"{path} holds {len(dirs)} seeds: evaluate one of {seeds}")
        return dirs.index(Path(path))

    def is_empty(self) -> bool:
        """Nothing of a run in it: what Hydra or a refused job left (``EMPTY_RUN_FILES``)."""
        return self.path.is_dir() and {p.name for p in self.path.iterdir()} <= EMPTY_RUN_FILES


def evaluation_dir(path: str | Path, world: str | None = None) -> Path:
    """Where ``python -m mdac.evaluate`` writes for the run (or seed) in ``path``: ``eval/``
    in the run's own world, ``eval/<world>/`` in another (``maze1``, ``levels-train-test``),
    so that evaluations in different worlds keep their own report.json and pictures."""
    out = Path(path) / EVALUATIONS
    if world is None:
        return out
    safe = "".join(c if c.isalnum() or c in "._-" else "_" for c in Path(world).stem)
    return out / safe


def checkpoint_of(path: str | Path) -> Path:
    """The checkpoint of the run ``path`` belongs to: a run directory holds its own, a seed's
    directory ``<run>/seed<k>`` of a seed-batched run finds it in ``<run>``. A
    FileNotFoundError naming ``path`` where neither holds one."""
    path = Path(path)
    for candidate in (path / CHECKPOINT, path.parent / CHECKPOINT):
        if candidate.exists():
            return candidate
    raise FileNotFoundError(f"no {CHECKPOINT} in {path}: is it a training run directory?")


def job_of(path: str | Path, root: str | Path) -> Path:
    """The job directory (the one holding ``config.yaml``) of the seed records in ``path``,
    looked for from ``path`` up to ``root``."""
    path, root = Path(path), Path(root)
    for parent in [path, *path.parents]:
        if (parent / CONFIG).exists():
            return parent
        if parent == root:
            break
    raise FileNotFoundError(f"no {CONFIG} for the run in {path} (looked up to {root})")


def seed_record_dirs(root: str | Path) -> list[Path]:
    """Every directory below ``root`` that holds a seed's records (an ``episodes.csv``),
    shallowest first: a run comes before its copies below it (``--keep-runs``)."""
    found = Path(root).rglob(EPISODES)
    return [p.parent for p in sorted(found, key=lambda p: (len(p.parts), p))]
