"""A run's records: per-episode accounting of a batch of robots, the CSV files a run
writes, and its summaries.

The CSVs are the run's record: one row per finished episode, one per evaluation. They are
appended and flushed row by row, and cut back to the last checkpoint on resume, so a run
killed at any moment and resumed has each episode exactly once. At the end each seed gets
``summary.json`` and its final greedy episode, step by step (``greedy_episode.csv``).
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

import numpy as np
import torch
from tensordict import TensorDictBase

from mdac.methods import GATE_KEY
from mdac.training.builders import seed_dirs

EPISODES_CSV = "episodes.csv"
EVAL_CSV = "eval.csv"
GREEDY_CSV = "greedy_episode.csv"  # the final greedy episode, step by step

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


class EpisodeTracker:
    """Running sums per robot; a row per robot whose episode ended."""

    def __init__(self, n_robots: int, device: torch.device | str = "cpu"):
        zeros = lambda: torch.zeros(n_robots, dtype=torch.float64, device=device)
        self.ret, self.steps, self.speed, self.acted = zeros(), zeros(), zeros(), zeros()

    def add(self, steps: TensorDictBase) -> list[dict]:
        """``steps``: one env step of every robot, flat ``[n_robots]``."""
        nxt = steps.get("next")
        self.ret += nxt.get("reward").reshape(-1).double()
        self.steps += 1
        self.speed += nxt.get("speed").reshape(-1).double()
        if GATE_KEY in steps.keys():
            self.acted += steps.get(GATE_KEY).reshape(-1).double()
        done = nxt.get("done").reshape(-1)
        if not done.any():
            return []
        rows = []
        success, collision = nxt.get("success").reshape(-1), nxt.get("collision").reshape(-1)
        for i in done.nonzero().flatten().tolist():
            n = self.steps[i].item()
            rows.append(
                {
                    "robot": i,
                    "return": self.ret[i].item(),
                    "steps": int(n),
                    "success": int(success[i]),
                    "collision": int(collision[i]),
                    "mean_speed": self.speed[i].item() / n,
                    "speed_worker_fraction": self.acted[i].item() / n,
                }
            )
            self.ret[i] = self.steps[i] = self.speed[i] = self.acted[i] = 0.0
        return rows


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


def write_atomic(path: Path, text: str) -> None:
    """Replace ``path`` with ``text`` whole: a kill mid-write leaves the old file."""
    tmp = Path(path).with_suffix(".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def complete_rows(path: Path) -> tuple[list[str], list[dict]]:
    """The header and the whole rows of a run's CSV. A row torn by a kill mid-write (fewer
    fields than the header, or an empty field) is dropped: it is the one being written."""
    with Path(path).open(newline="") as f:
        reader = csv.DictReader(f)
        rows = [r for r in reader if None not in r.values() and "" not in r.values()]
        return reader.fieldnames or [], rows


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
    theta and speed per row, row t after step t (row 0 the start: no speed yet, NaN)."""
    poses = episode["poses"]
    return {
        "x": poses[:, 0],
        "y": poses[:, 1],
        "theta": poses[:, 2],
        "speed": np.concatenate([[np.nan], episode["speeds"]]),
    }


def write_summaries(config, agent, final: list[dict], run_dir, counters, provenance) -> dict:
    """Per seed: summary.json and the ``final`` greedy episode (route and speeds, for the
    report's pictures); for several seeds also the run's summary.json. Written atomically."""
    seconds = counters["seconds"]
    dirs = seed_dirs(config, run_dir)
    per_seed = []
    for i, (d, c) in enumerate(zip(dirs, counters["seeds"], strict=True)):
        episode = final[i]
        text = io.StringIO(newline="")
        writer = csv.writer(text)
        columns = greedy_columns(episode)
        writer.writerow(["step", *columns])
        for t, row in enumerate(zip(*columns.values(), strict=True)):
            writer.writerow([t, *(f"{x:.4f}" for x in row)])
        write_atomic(d / GREEDY_CSV, text.getvalue())
        summary = {
            "seed": config.seed_list[i],
            "episodes": c["episodes"],
            "frames": c["frames"],
            "seconds": round(seconds, 2),  # all the run's processes together
            "frames_per_second": round(c["frames"] / max(seconds, 1e-9), 1),
            "first_greedy_success": c["first_greedy_success"],
            "final_greedy": {k: episode[k] for k in ("success", "steps", "return", "mean_speed")},
            "updates": agent.module_updates(i),
            **provenance,
        }
        write_atomic(d / "summary.json", json.dumps(summary, indent=2))
        per_seed.append(summary)
    if config.seeds == 1:
        return per_seed[0]
    summary = {
        "seeds": config.seed_list,
        "steps": counters["steps"],
        "seconds": round(seconds, 2),
        "frames_per_second": round(
            sum(c["frames"] for c in counters["seeds"]) / max(seconds, 1e-9), 1
        ),  # all seeds together
        "per_seed": per_seed,
        **provenance,
    }
    write_atomic(run_dir / "summary.json", json.dumps(summary, indent=2))
    return summary
