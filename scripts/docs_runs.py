"""The kept runs (``<report>/runs/**/seed<k>/``: episodes.csv, eval.csv, summary.json) as the
docs' templates read them (scripts/render_docs.py), for the figures no metric of a report
holds: when a seed reached the target after its noise had annealed, how long a job trained,
how its last episodes ended. ``Report.run`` and ``Report.runs`` (scripts/docs_figures.py)
give them.

A Run: ``.seed``; ``.successes`` and ``.greedy_successes`` (Episodes: the training episodes
that reached the target, the greedy evaluations that did); ``.first_success_steps`` (the env
steps it had trained at its first arrival); ``.noise_end`` (the last episode with
exploration noise) and ``.successes_after_noise``; ``.seconds`` (the job's training time,
summary.json); ``.final_greedy_success`` (its final greedy episode arrived);
``.final_successes`` and ``.final_collisions`` (in its last 100 episodes, the report's
"final"), ``.earlier_successes`` (in the 100 before); ``.greedy_rate_from(episode)``;
how its final greedy episode ended: ``.final_greedy_timed_out`` (at the world's max_steps,
no wall touched), ``.final_greedy_speed``, ``.final_greedy_route_left`` (the share of the
route to the target still ahead of where it stopped, by the progress reward's own geodesic:
``envs.physics.MazePhysics.geodesic_fraction``); ``.final_speed`` (the mean speed of its last
100 training episodes), ``.final_noise`` (its last episode's noise scale), ``.played``
(the episodes it trained), ``.config`` (the config its config.yaml records). Runs,
a list of them: ``.successes`` pooled, ``.arrived()`` (the seeds of which one did),
``.success_rate("final" | "earlier")`` (the mean over seeds of those training success
rates), ``.greedy_peak(window)`` (the highest mean over seeds of the last ``window`` greedy
evaluations: success.png's curve), ``.test_failures()`` (the held-out test levels of a levels
report that its seeds did not finish: how many, run out of time or at a wall, at what
speed; a Run's ``.test_levels`` and ``.test_failures()`` are its own). Episodes: ``.count``,
``.first``, ``.final``, ``.after(e)``, ``.before(e)``, ``.between(a, b)`` (bounds excluded).
"""

from __future__ import annotations

import csv
import functools
import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import torch

from mdac.analysis.metrics import LAST
from mdac.record.directory import CONFIG, GREEDY, LEVELS_EVAL
from mdac.record.files import recorded_config


class NoEpisode(LookupError):
    """A first or last episode asked of none."""


class Episodes:
    """Episode numbers (in order) that reached the target."""

    def __init__(self, episodes):
        self.episodes = sorted(int(e) for e in episodes)

    def __iter__(self):
        return iter(self.episodes)

    def __len__(self):
        return len(self.episodes)

    count = property(len)
    first = property(lambda self: self._end(0))
    final = property(lambda self: self._end(-1))

    def _end(self, i: int) -> int:
        if not self.episodes:
            raise NoEpisode("no episode reached the target")
        return self.episodes[i]

    def after(self, e: float) -> Episodes:
        return Episodes(x for x in self.episodes if x > e)

    def before(self, e: float) -> Episodes:
        return Episodes(x for x in self.episodes if x < e)

    def between(self, a: float, b: float) -> Episodes:
        return self.after(a).before(b)


@functools.cache
def _physics(maze: str):
    """A paper maze's physics with its geodesic to the target (the progress reward's)."""
    from envs import MazeEnv

    return MazeEnv(maze, batch_size=[1], progress=True).physics


@functools.cache
def _csv(path: Path) -> dict[str, list[float]]:
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


class Run:
    """One seed's kept folder: episodes.csv, eval.csv, summary.json."""

    def __init__(self, folder: Path):
        self.folder, self.seed = folder, int(folder.name.removeprefix("seed"))

    episodes = property(lambda self: _csv(self.folder / "episodes.csv"))
    evals = property(lambda self: _csv(self.folder / "eval.csv"))
    summary = property(lambda self: json.loads((self.folder / "summary.json").read_text()))
    seconds = property(lambda self: self.summary["seconds"])
    final_greedy_success = property(lambda self: bool(self.summary["final_greedy"]["success"]))
    final_collisions = property(lambda self: int(sum(self.episodes["collision"][-LAST:])))
    final_successes = property(lambda self: int(sum(self.episodes["success"][-LAST:])))
    # the LAST episodes before those: is the success rate still rising at the run's end?
    earlier_successes = property(lambda self: int(sum(self.episodes["success"][-2 * LAST : -LAST])))

    config = property(lambda self: recorded_config(self.folder / CONFIG))
    played = property(lambda self: len(self.episodes["episode"]))  # episodes it trained
    final_noise = property(lambda self: self.episodes["noise_scale"][-1])  # its last episode's
    final_speed = property(lambda self: float(np.mean(self.episodes["mean_speed"][-LAST:])))
    final_greedy_speed = property(lambda self: self.summary["final_greedy"]["mean_speed"])

    @property
    def final_greedy_timed_out(self) -> bool:
        """Its final greedy episode ran to max_steps without arriving, and its last step
        moved: a collision leaves the robot where it was (MAZES.md, step 4)."""
        greedy, settings = self.summary["final_greedy"], self.summary["world"]["settings"]
        if greedy["success"] or greedy["steps"] < settings["max_steps"]:
            return False
        path = _csv(self.folder / GREEDY)
        return (path["x"][-1], path["y"][-1]) != (path["x"][-2], path["y"][-2])

    @property
    def final_greedy_route_left(self) -> float:
        end = _csv(self.folder / GREEDY)
        xy = torch.tensor([[end["x"][-1], end["y"][-1]]])
        return float(_physics(self.summary["world"]["name"]).geodesic_fraction(xy)[0])

    def _reached(self, table: dict, key: str) -> Episodes:
        return Episodes(e for e, s in zip(table["episode"], table[key], strict=True) if s > 0)

    successes = property(lambda self: self._reached(self.episodes, "success"))

    @property
    def first_success_steps(self) -> int:
        """The env steps it had trained when its first training episode reached the target
        (episodes.csv's frames at that episode's end): whether a seed found the route while
        it still explored, against the noise's anneal in steps."""
        first = self.successes.first
        table = self.episodes
        return int(table["frames"][table["episode"].index(first)])

    @functools.cached_property
    def test_levels(self) -> list[dict]:
        """Its final policy's greedy episode on each held-out test level (a levels report's
        levels_eval.json, which the report writes beside the kept CSVs); read once and kept,
        since ``test_failures`` and each of the docs' figures over the failures use it."""
        return json.loads((self.folder / LEVELS_EVAL).read_text())["test"]["per_level"]

    def test_failures(self) -> list[dict]:
        """The test levels it did not finish, each with ``timed_out``: it ran to max_steps
        (else a collision ended it: an episode ends only at the target, a wall or the limit).
        A collision on the limit's own step counts as a time-out here: unlike the final
        greedy episode (``final_greedy_timed_out``), a test level's record keeps no last
        positions to tell the two apart."""
        limit = self.summary["world"]["settings"]["max_steps"]
        return [
            {**level, "timed_out": level["steps"] >= limit}
            for level in self.test_levels
            if not level["success"]
        ]

    greedy_successes = property(lambda self: self._reached(self.evals, "success_rate"))
    noise_end = property(lambda self: self._reached(self.episodes, "noise_scale").final)
    successes_after_noise = property(lambda self: self.successes.after(self.noise_end))

    def greedy_rate_from(self, episode: float) -> float:
        rates = [
            s
            for e, s in zip(self.evals["episode"], self.evals["success_rate"], strict=True)
            if e >= episode
        ]
        return sum(rates) / len(rates)


class Runs(list):
    """Several seeds' Runs."""

    successes = property(lambda self: Episodes(e for run in self for e in run.successes))

    def arrived(self) -> Runs:
        """The seeds of which a training episode reached the target."""
        return Runs(run for run in self if run.successes.count)

    def __add__(self, other) -> Runs:
        return Runs([*self, *other])

    def success_rate(self, which: str = "final") -> float:
        """The mean over seeds of the training success rate in the last ``LAST`` episodes
        (``which="final"``) or the ``LAST`` before them (``"earlier"``)."""
        counts = [getattr(run, f"{which}_successes") for run in self]
        return sum(counts) / LAST / len(counts)

    def final_greedy_timeouts(self) -> Runs:
        """The seeds whose final greedy episode ran out of time (``final_greedy_timed_out``)."""
        return Runs(run for run in self if run.final_greedy_timed_out)

    def test_failures(self) -> SimpleNamespace:
        """The seeds' unfinished test levels together: how many (``count``), how many ran out
        of time and how many hit a wall, their mean speed against that of the finished ones,
        and the share of them that the ``worst`` two seeds make."""
        failed = [run.test_failures() for run in self]
        every = [f for fs in failed for f in fs]
        finished = [lv for run in self for lv in run.test_levels if lv["success"]]
        timed_out = sum(f["timed_out"] for f in every)
        worst = sorted((len(fs) for fs in failed), reverse=True)[:2]
        return SimpleNamespace(
            count=len(every),
            timed_out=timed_out,
            collided=len(every) - timed_out,
            speed=float(np.mean([f["mean_speed"] for f in every])),
            finished_speed=float(np.mean([lv["mean_speed"] for lv in finished])),
            worst=sum(worst) / len(every),
        )

    def mean(self, figure: str) -> float:
        """The mean over seeds of a Run's figure (``"final_greedy_speed"``, ...)."""
        if not self:
            raise NoEpisode(f"no runs to take the mean {figure} of")
        return float(np.mean([getattr(run, figure) for run in self]))

    def greedy_peak(self, window: int) -> float:
        rates = np.array([run.evals["success_rate"] for run in self])
        mean = rates.mean(axis=0)
        return max(float(mean[max(0, i - window + 1) : i + 1].mean()) for i in range(len(mean)))


def greedy_after_stable(condition, runs: Runs) -> float:
    """The mean, over the seeds of ``condition`` (scripts/docs_figures.py) that reached stable
    success, of their greedy success rate over the evaluations from their stable episode to
    the end of the run (their ``runs``)."""
    stable = condition.stable_episode.by_seed
    rates = [r.greedy_rate_from(stable[r.seed]) for r in runs if math.isfinite(stable[r.seed])]
    return sum(rates) / len(rates)
