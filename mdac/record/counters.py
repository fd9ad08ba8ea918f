"""A run's counters and its history, typed; stored in its checkpoint as plain dicts.

The counters are where a run stands: steps of the batched env, and per seed its episodes,
frames and first greedy success. The history is what trained it: one entry per process
(stopped and resumed, maybe over several commits), appended, never rewritten: the commit it
ran and where each seed stood when it started and when it last checkpointed.

A checkpoint holds only data (``torch.load(weights_only=True)``), so these travel as the
dicts of ``to_dict``; ``from_dict`` also reads the counters of checkpoints written before a
field existed (no history, no seconds).
"""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass
class SeedCounters:
    episodes: int = 0
    frames: int = 0
    first_greedy_success: int | None = None  # the first evaluation episode that reached it


@dataclasses.dataclass
class Position:
    """Where every seed of a run stood: episodes and frames, seed after seed."""

    episodes: list[int]
    frames: list[int]

    @classmethod
    def of(cls, seeds: list[SeedCounters]) -> Position:
        return cls([c.episodes for c in seeds], [c.frames for c in seeds])


@dataclasses.dataclass
class HistoryEntry:
    """One process that trained the run: its code, and from where to where."""

    commit: str | None
    dirty: bool | None
    started: Position | None  # None: written before runs kept a history (not recorded)
    ended: Position

    @classmethod
    def from_dict(cls, raw: dict) -> HistoryEntry:
        started = raw.get("started")
        return cls(
            commit=raw.get("commit"),
            dirty=raw.get("dirty"),
            started=None if started is None else Position(**started),
            ended=Position(**raw["ended"]),
        )


@dataclasses.dataclass
class RunCounters:
    steps: int
    seeds: list[SeedCounters]
    history: list[HistoryEntry] = dataclasses.field(default_factory=list)
    seconds: float = 0.0  # training time over every process of the run
    # A level set's training env: the episodes each robot had finished at the checkpoint,
    # which (with its stream) decides the levels it plays next.
    level_episodes: list[int] | None = None

    @classmethod
    def fresh(cls, n_seeds: int) -> RunCounters:
        return cls(steps=0, seeds=[SeedCounters() for _ in range(n_seeds)])

    @property
    def episodes(self) -> int:
        return sum(c.episodes for c in self.seeds)

    @property
    def frames(self) -> int:
        return sum(c.frames for c in self.seeds)

    def join(self, code: dict) -> None:
        """This process joins the run's history, from where the run stands."""
        at = Position.of(self.seeds)
        self.history.append(
            HistoryEntry(code["commit"], code["dirty"], at, Position.of(self.seeds))
        )

    def advance(self) -> None:
        """The last process's end moves to where the run stands (at each checkpoint)."""
        self.history[-1].ended = Position.of(self.seeds)

    def history_dicts(self) -> list[dict]:
        return [dataclasses.asdict(h) for h in self.history]

    def to_dict(self) -> dict:
        out = {
            "steps": self.steps,
            "seeds": [dataclasses.asdict(c) for c in self.seeds],
            "history": self.history_dicts(),
            "seconds": self.seconds,
        }
        if self.level_episodes is not None:
            out["level_episodes"] = list(self.level_episodes)
        return out

    @classmethod
    def from_dict(cls, raw: dict, code: dict | None = None) -> RunCounters:
        """``raw``: a checkpoint's counters; ``code``: the checkpoint's ``code`` record, the
        one writer a checkpoint of before runs kept a history names."""
        seeds = [SeedCounters(**c) for c in raw["seeds"]]
        if "history" in raw:
            history = [HistoryEntry.from_dict(h) for h in raw["history"]]
        else:
            code = code or {"commit": None, "dirty": None}
            history = [HistoryEntry(code["commit"], code["dirty"], None, Position.of(seeds))]
        return cls(
            steps=raw["steps"],
            seeds=seeds,
            history=history,
            seconds=raw.get("seconds", 0.0),
            level_episodes=raw.get("level_episodes"),
        )
