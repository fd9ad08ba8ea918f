"""The runs under a sweep's directory, as the report reads them: each run's records, the world
it trained in, and the condition (maze, method, v0 and any setting the jobs differ in) that
decides which runs are pooled as seeds of one another."""

from __future__ import annotations

import dataclasses
import json
import logging
import shutil
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from envs.layout import LayoutError
from envs.levels import is_level_set
from mdac.config import RunConfig, mapping_keys
from mdac.record import upgrade
from mdac.record.directory import CONFIG, SEED_FILES, SeedDirectory, job_of, seed_record_dirs
from mdac.record.files import UnreadableRun, commits_of, read_columns, read_config, read_summary
from mdac.record.provenance import world_from_record
from mdac.training.builders import greedy_level

log = logging.getLogger(__name__)


@dataclasses.dataclass
class RunRecord:
    """One finished (or stopped) run as its files recorded it; not the training side's
    ``Run``, which trains one."""

    maze: str
    method: str
    v0: float
    seed: int
    path: Path  # the folder with episodes.csv
    job: Path  # the folder with the job's config.yaml
    episodes: dict[str, np.ndarray]
    evals: dict[str, np.ndarray]
    greedy: dict[str, np.ndarray] | None
    layout: object  # envs.layout.MazeLayout: the world the run trained in, with its turns
    variant: str = ""  # the config values that set this run apart from the others (find_runs)
    commits: tuple[str, ...] = ()  # every commit that trained it, in order (its history)
    # its job's config.yaml as read, a renamed key under today's name (mdac.record.upgrade)
    config: dict = dataclasses.field(default_factory=dict)

    @property
    def condition(self) -> tuple[str, str, float, str]:
        return (self.maze, self.method, self.v0, self.variant)

    @property
    def final_greedy_success(self) -> bool:
        """Whether the run's final greedy episode reached the target (its summary says)."""
        summary = read_summary(self.files.summary) or {}
        return bool(summary.get("final_greedy", {}).get("success"))

    @property
    def files(self) -> SeedDirectory:
        """The seed's files (``mdac.record.directory``)."""
        return SeedDirectory(self.path, self.seed)


# Config keys that do not make a different condition: the seed, where and how a job ran
# (and the record of it: its code and its history of processes), and what the condition
# already names (maze, method and its definition, v0). Everything
# else that differs between the jobs of a report (learner.gamma, maze.settings.step_reward,
# ...) does, so runs of different settings are never pooled.
NOT_A_CONDITION = (
    "seed",
    "seeds",
    "resume",
    "threads",
    "device",
    "experiment",
    "code",
    "history",
    "world",
    "logger",
    "hydra",
    "speed",
    "maze.name",
    "maze.layout",
    "method",
    "train.progress",
    "train.compile_physics",
    "train.compile_update",
)


def _flat(node, prefix: str = "") -> dict[str, str]:
    if isinstance(node, dict):
        out = {}
        for k, v in node.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: json.dumps(node)}


def _variants(configs: dict[Path, dict]) -> dict[Path, str]:
    """Per job: ``key=value`` of every setting that differs between jobs of the same maze,
    method and speed (what the condition names already; e.g. maze3's own episode budget is
    no variant of maze3), the same keys for every job, so a setting is named wherever it
    was varied. Where a section's ``name`` differs (``worker=td3``, ``reward=per_module``)
    the name stands for the section's keys that go with it."""
    flat = {job: _flat(cfg) for job, cfg in configs.items()}
    groups: dict[tuple, list[Path]] = {}
    for job, cfg in configs.items():  # the speed the maze ran at, default or typed
        v0 = (cfg.get("world") or {}).get("settings", {}).get("v0", cfg.get("speed"))
        named = (cfg.get("maze", {}).get("name"), json.dumps(cfg.get("method")), v0)
        groups.setdefault(named, []).append(job)
    keys = sorted({k for f in flat.values() for k in f})
    keys = [k for k in keys if not any(k == n or k.startswith(n + ".") for n in NOT_A_CONDITION)]
    # A job that records a mapping (maze.settings) without a key another job set in it left
    # that key at its default (null), which differs: not a key its code did not know.
    for job, f in flat.items():
        for k in keys:
            if k not in f and any(_within_recorded(configs[job], m, k) for m in mapping_keys()):
                f[k] = "null"
    # A key some jobs lack (written by code older than the setting) takes the schema's
    # default, which by rule is what the code did before the key existed (a switch's default
    # is the behaviour it switches from: reward.arrival=0 is the reward without a bonus);
    # outside maze.*, whose defaults are each maze's own. A key the schema no longer has
    # counts only where the jobs that have it disagree.
    defaults = _flat(dataclasses.asdict(RunConfig()))
    for f in flat.values():
        for k in keys:
            if k not in f and k in defaults and not k.startswith("maze."):
                f[k] = defaults[k]
    differing = [
        k
        for k in keys
        if any(len({flat[j][k] for j in jobs if k in flat[j]}) > 1 for jobs in groups.values())
    ]
    for section in {k[: -len(".name")] for k in differing if k.endswith(".name")}:
        inside = lambda k, sec=section: k.startswith(sec + ".") and k != sec + ".name"  # noqa: E731
        named_by = {}  # section name -> its other keys' values, if the name decides them
        for f in flat.values():
            own = tuple(f.get(k) for k in differing if inside(k))
            named_by.setdefault(f.get(section + ".name"), set()).add(own)
        if all(len(v) == 1 for v in named_by.values()):
            differing = [k for k in differing if not inside(k)]
    label = lambda k: k[: -len(".name")] if k.endswith(".name") else k  # noqa: E731
    return {
        job: ", ".join(f"{label(k)}={json.loads(f[k])}" for k in differing if k in f)
        for job, f in flat.items()
    }


def _within_recorded(config: dict, mapping: str, key: str) -> bool:
    """Is ``key`` inside ``mapping``, and the mapping recorded in ``config``?"""
    if not key.startswith(mapping + "."):
        return False
    node = config
    for part in mapping.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return isinstance(node, dict)


def _run_world(cfg, job: Path, worlds: dict[str, object]):
    """The world a job trained in, with its turns: its recorded world (runs record it since
    the turn rate became a setting; older runs are read by ``mdac.record.upgrade``), its
    turns those of the shipped layout of the same walls where the record lists none
    (recorded before layouts carried them). ``worlds`` holds the records already rebuilt:
    a sweep's jobs mostly share one world, and rebuilding one re-validates it (its
    reachability check is most of a report's reading time)."""
    if cfg.get("world") is not None:
        record = OmegaConf.to_container(cfg.world)
        key = json.dumps(record, sort_keys=True)
        if key not in worlds:
            worlds[key] = world_from_record(record)
        layout = worlds[key]
    else:
        layout = upgrade.world_of_unrecorded_run(cfg, job)
    if is_level_set(layout):  # each seed's level is its own (find_runs)
        return layout
    if layout.turns is None:
        layout = dataclasses.replace(layout, turns=upgrade.shipped_turns(layout))
    return layout


def find_runs(root: str | Path) -> list[RunRecord]:
    """Every run below ``root``, with its condition read from its job's resolved config."""
    root = Path(root)
    runs, seen = [], {}
    # Shallowest first: a run and its copies below (``report/runs/`` of --keep-runs) are one
    # run, identified by what it recorded (its job's config and its seed), not by its path.
    jobs: dict[Path, tuple] = {}  # a job's config and world, read (and validated) once
    worlds: dict[str, object] = {}  # each distinct recorded world, rebuilt once
    for path in seed_record_dirs(root):
        files = SeedDirectory(path)
        try:
            job = job_of(path, root)
            if job not in jobs:
                recorded = read_config(job / CONFIG)
                cfg = OmegaConf.create(recorded)
                jobs[job] = (
                    recorded,
                    cfg,
                    OmegaConf.to_container(cfg),
                    _run_world(cfg, job, worlds),
                )
            recorded, cfg, config, layout = jobs[job]
            summary = read_summary(files.summary)
            seed = int(summary["seed"]) if summary and "seed" in summary else int(cfg.seed)
            if is_level_set(layout):  # the level of the seed's greedy episodes (training's)
                layout = layout.layout(greedy_level(layout, seed))
            identity = (recorded, seed)
            if identity in seen:
                log.info("%s: a copy of the run in %s, counted once", path, seen[identity])
                continue
            episodes = read_columns(files.episodes)
            if not episodes:
                log.warning("skipping %s: no episodes yet", path)
                continue
            run = RunRecord(
                maze=str(cfg.maze.name),
                method=str(cfg.method.name),
                v0=float(layout.settings.v0),
                seed=seed,
                path=path,
                job=job,
                episodes=episodes,
                evals=read_columns(files.evals),
                greedy=read_columns(files.greedy) if files.greedy.exists() else None,
                layout=layout,
                commits=commits_of(summary, config),
                config=upgrade.renamed_keys(config),
            )
        except (UnreadableRun, LayoutError, OmegaConfBaseException, KeyError, TypeError) as err:
            log.warning("skipping the run in %s: %s", path, err)
            continue
        seen[identity] = path
        runs.append(run)
    runs.sort(key=lambda r: r.path)
    if not runs:
        raise FileNotFoundError(f"no runs (episodes.csv) under {root}")
    variants = _variants({r.job: r.config for r in runs})
    for r in runs:
        r.variant = variants[r.job]
    return runs


def keep_runs(runs: list[RunRecord], root: Path, out: Path) -> None:
    """Copy each run's small files (and its job's config.yaml) to ``out`` (same layout)."""
    for run in runs:
        for src_dir, names in ((run.job, [CONFIG]), (run.path, SEED_FILES)):
            dst_dir = out / src_dir.relative_to(root)
            dst_dir.mkdir(parents=True, exist_ok=True)
            for name in names:
                if (src_dir / name).exists() and (src_dir / name) != (dst_dir / name):
                    shutil.copy2(src_dir / name, dst_dir / name)
