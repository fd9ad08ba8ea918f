"""What a run records about where it came from: the code it ran and the world it ran in.

A result is only comparable with another from the same world (walls, start, target and
every setting, the turn rate included) and, ideally, the same code. Both go into the run's
``config.yaml``, its ``summary.json`` and its checkpoint, so a plot can never mix runs from
different worlds unnoticed, a resume can refuse a changed one, and evaluation can rebuild
exactly the world of the run rather than whatever the layout file says today.

A run trained by several processes keeps its ``history`` of them: ``mdac.record.counters``.
"""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

from envs.layout import LayoutError, MazeLayout, layout_digest, layout_to_dict, parse_layout
from envs.levels import LevelSet

REPO = Path(__file__).resolve().parents[2]


@functools.cache
def code_version() -> dict:
    """``{"commit": sha or None, "dirty": bool or None}`` of the checkout this code runs from
    (None where it is not a git checkout, e.g. an installed wheel)."""

    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(
                ["git", "-C", str(REPO), *args], capture_output=True, text=True, timeout=10
            )
        except (OSError, subprocess.TimeoutExpired):
            return None
        return out.stdout if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    if commit is None:
        return {"commit": None, "dirty": None}
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit.strip(), "dirty": None if status is None else bool(status.strip())}


def world_record(layout: MazeLayout | LevelSet) -> dict:
    """The resolved world as stored with a run: the layout mapping, its source and digest;
    of a level set, its family's parameters, its seeds and settings (``LevelSet.record``)."""
    if isinstance(layout, LevelSet):
        return layout.record()
    return {**layout_to_dict(layout), "source": layout.source, "digest": layout_digest(layout)}


def world_from_record(record: dict) -> MazeLayout | LevelSet:
    """Rebuild (and re-validate) the world a run stored with ``world_record``."""
    if "family" in record:  # rebuilt from its family's parameters: the generator must agree
        levels = LevelSet.from_record(record)
        digest = levels.record()["digest"]
        if record.get("digest") not in (None, digest):
            raise LayoutError(
                f"{record.get('source', 'the run')}: its levels were made by a "
                f"generator that has changed since (digest {record['digest']}, "
                f"today {digest}): they cannot be rebuilt as the run saw them"
            )
        return levels
    raw = {k: v for k, v in record.items() if k not in ("source", "digest")}
    return parse_layout(raw, source=f"{record.get('source', '<run>')} (as stored by the run)")


def world_changes(saved: dict, now: dict) -> list[str]:
    """What differs between two world records, in words (empty when the worlds are equal)."""
    if "family" in saved or "family" in now:  # level sets: their records, key by key
        if saved.get("digest") == now.get("digest"):
            return []
        keys = sorted((set(saved) | set(now)) - {"digest", "source"})
        return [
            f"{k}: {saved.get(k)!r} -> {now.get(k)!r}" for k in keys if saved.get(k) != now.get(k)
        ] or ["the levels' generator changed"]
    if layout_digest(saved) == layout_digest(now):  # from the contents: robust to int/float
        return []
    changes = [
        f"maze.settings.{k}: {saved['settings'].get(k)!r} -> {v!r}"
        for k, v in now["settings"].items()
        if saved["settings"].get(k) != v
    ]
    changes += [
        f"layout {k} changed"
        for k in ("walls", "start", "target", "world_size")
        if saved.get(k) != now.get(k)
    ]
    return changes or ["the layout changed"]
