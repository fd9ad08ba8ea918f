"""The formats of a run's files, each written and read here: the CSVs, the summaries, the
final greedy episode and config.yaml.

The CSVs are the run's record: one row per finished episode, one per evaluation. They are
appended and flushed row by row, and cut back to the last checkpoint on resume, so a run
killed at any moment and resumed has each episode exactly once. Every other file is replaced
whole (``write_atomic``): a kill mid-write leaves the previous one.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

EPISODE_FIELDS = [
    "episode",
    "frames",
    "return",
    "steps",
    "success",
    "collision",
    "mean_speed",
    "speed_worker_fraction",
    "noise_scale",
]
EVAL_FIELDS = ["episode", "frames", "success_rate", "mean_steps", "mean_return", "mean_speed"]


class UnreadableRun(ValueError):
    """A run's file that cannot be read as its format says; the message names the file."""


def write_atomic(path: Path, data: str | bytes) -> None:
    """Replace ``path`` with ``data`` (text or bytes) whole: a kill or a full disk mid-write
    leaves the old file (``write_together``)."""
    write_together({Path(path): data})


def write_together(files: dict[Path, str | bytes]) -> None:
    """Replace each path with its data, all of them or none where a write fails: each is
    written to ``<name>.tmp`` beside it first, and only then are they moved into place. A
    failed write (a full disk) removes the temporary files, names its path and leaves every
    old file as it was."""
    written = []
    try:
        for path, data in files.items():
            tmp = path.with_name(path.name + ".tmp")
            written.append((tmp, path))
            if isinstance(data, bytes):
                tmp.write_bytes(data)
            else:
                tmp.write_text(data)
    except OSError as err:
        for tmp, _ in written:
            tmp.unlink(missing_ok=True)
        kept = "the previous files are kept" if len(files) > 1 else "the previous file is kept"
        raise OSError(err.errno, f"could not write {path} ({err.strerror}); {kept}") from err
    for tmp, path in written:
        os.replace(tmp, path)


def write_json(path: Path, value, indent: int | None = 2) -> None:
    write_atomic(path, json.dumps(value, indent=indent))


def read_json(path: Path) -> dict | list | None:
    """A run's JSON file (None where it does not exist); an ``UnreadableRun`` naming it where
    it is not JSON."""
    path = Path(path)
    if not path.exists():
        return None
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise UnreadableRun(f"{path}: not valid JSON ({err})") from None


def read_summary(path: Path) -> dict | None:
    """A seed's or a run's ``summary.json`` (None where there is none yet)."""
    summary = read_json(path)
    if summary is not None and not isinstance(summary, dict):
        raise UnreadableRun(f"{path}: not a run's summary")
    return summary


# config.yaml's keys beside the config's own: the world and code a run started with, and
# its history (every start and resume).
RECORD_KEYS = ("world", "code", "history")


def config_record(config: dict, world: dict, code: dict) -> dict:
    """What config.yaml fixes at a run's start: the resolved config, its world and code."""
    return {**config, "world": world, "code": code}


def write_config(path: Path, resolved: dict, history: list[dict]) -> None:
    """config.yaml: ``config_record``'s dict and the run's history so far."""
    write_atomic(path, OmegaConf.to_yaml(OmegaConf.create({**resolved, "history": history})))


def recorded_config(path: Path) -> dict:
    """The config part of a config.yaml (``write_config``): without its world, code and
    history. ``mdac.record.upgrade.stored_config`` reads it into today's schema."""
    recorded = OmegaConf.to_container(OmegaConf.load(path))
    return {k: v for k, v in recorded.items() if k not in RECORD_KEYS}


def read_config(path: Path) -> str:
    """config.yaml's text, as the run wrote it (the report identifies a run by it)."""
    return Path(path).read_text()


class CsvLog:
    """An append-only CSV with a header, flushed per row."""

    def __init__(self, path: Path, fields: list[str]):
        self.path, self.fields = Path(path), fields
        new = not self.path.exists() or self.path.stat().st_size == 0
        self._file = self.path.open("a", newline="")
        self._writer = csv.DictWriter(self._file, fieldnames=fields)
        if new:
            self._writer.writeheader()
            self._file.flush()

    def write(self, row: dict) -> None:
        # One write() of the whole line, flushed: a kill can tear at most this last row,
        # which ``complete_rows`` then drops.
        self._writer.writerow({k: row[k] for k in self.fields})
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def complete_rows(path: Path) -> tuple[list[str], list[dict]]:
    """The header and the whole rows of a run's CSV. A row torn by a kill mid-write (fewer
    fields than the header, or an empty field) is dropped: it is the one being written."""
    with Path(path).open(newline="") as f:
        reader = csv.DictReader(f)
        rows = [r for r in reader if None not in r.values() and "" not in r.values()]
        return reader.fieldnames or [], rows


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """A run's CSV as columns of floats ({} where it has no whole row yet)."""
    _, rows = complete_rows(path)  # a run still writing (or killed) may have a torn last row
    if not rows:
        return {}
    try:
        return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    except ValueError as err:
        raise UnreadableRun(f"{path}: {err}") from None


def truncate_csv(path: Path, max_episode: int) -> None:
    """Keep only the whole rows with ``episode <= max_episode`` (rows written after the
    checkpoint go, and so does a torn last row). Rewritten atomically: a kill during the
    rewrite leaves the old file."""
    path = Path(path)
    if not path.exists():
        return
    fields, rows = complete_rows(path)
    text = io.StringIO(newline="")
    writer = csv.DictWriter(text, fieldnames=fields)
    writer.writeheader()
    writer.writerows(r for r in rows if int(r["episode"]) <= max_episode)
    write_atomic(path, text.getvalue())


def greedy_columns(episode: dict) -> dict[str, np.ndarray]:
    """A greedy episode (``mdac.training.greedy``) as ``greedy_episode.csv`` holds it: x, y,
    theta and speed per row, row t after step t at the speed step t drove; row 0 the start,
    at the speed the robot starts with (v0). (Files written before held NaN in row 0.)"""
    poses = episode["poses"]
    return {
        "x": poses[:, 0],
        "y": poses[:, 1],
        "theta": poses[:, 2],
        "speed": np.concatenate([[episode["start_speed"]], episode["speeds"]]),
    }


def write_greedy(path: Path, episode: dict) -> None:
    """``greedy_episode.csv``: a step per row (``greedy_columns``), four decimals."""
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    columns = greedy_columns(episode)
    writer.writerow(["step", *columns])
    for t, row in enumerate(zip(*columns.values(), strict=True)):
        writer.writerow([t, *(f"{x:.4f}" for x in row)])
    write_atomic(path, text.getvalue())


def seed_summary(
    seed: int,
    counters,
    seconds: float,
    final_greedy: dict,
    updates: dict[str, int],
    provenance: dict,
    validation: dict | None = None,
) -> dict:
    """A seed's ``summary.json``: its counts, time, final greedy episode and module updates,
    its figures on the validation worlds where the run measured them (``validation``:
    ``mdac.training.validation``), and where it came from (``provenance``: world, code,
    history)."""
    return {
        "seed": seed,
        "episodes": counters.episodes,
        "frames": counters.frames,
        "seconds": round(seconds, 2),  # all the run's processes together
        "frames_per_second": round(counters.frames / max(seconds, 1e-9), 1),
        "first_greedy_success": counters.first_greedy_success,
        "final_greedy": {k: final_greedy[k] for k in ("success", "steps", "return", "mean_speed")},
        "updates": updates,
        **({"validation": validation} if validation is not None else {}),
        **provenance,
    }


def batched_summary(
    counters,
    per_seed: list[dict],
    seeds: list[int],
    provenance: dict,
    validation: dict | None = None,
) -> dict:
    """A seed-batched run's ``summary.json``: every seed's summary, the run's rate, and its
    validation figures over the seeds (where it measured them)."""
    seconds = counters.seconds
    return {
        "seeds": seeds,
        "steps": counters.steps,
        "seconds": round(seconds, 2),
        "frames_per_second": round(counters.frames / max(seconds, 1e-9), 1),  # all seeds
        "per_seed": per_seed,
        **({"validation": validation} if validation is not None else {}),
        **provenance,
    }


def commits_of(summary: dict | None, config: dict) -> tuple[str, ...]:
    """The code that trained a run, from its history (summary.json, else config.yaml), as
    ``<commit>`` or ``<commit>+dirty`` (uncommitted changes); a run of code that kept no
    history names the one commit it recorded."""
    history = (summary or {}).get("history") or config.get("history")
    if not history:
        history = [(summary or {}).get("code") or config.get("code") or {}]
    names = [f"{h.get('commit')}{'+dirty' if h.get('dirty') else ''}" for h in history]
    return tuple(dict.fromkeys(names))  # in order, each once
