"""What the report measures of each run: every metric declared once, in ``METRICS``.

A metric's declaration holds everything the report says about it: its name (the key in
results.json), its column header and digits in the results table, its definition (under the
table and in results.json's "metrics") and whether it enters the method-differences table.
The table, results.json and the differences read the registry and nothing else, so a metric
is added, renamed or redefined in one place. ``run_metrics`` computes the values of one run
(several come from one computation, e.g. the speeds around the tightest turn).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mdac.analysis.runs import RunRecord

LAST = 100  # episodes at the end of a run that "final" figures average over
STABLE_WINDOW, STABLE_LEVEL = 50, 0.9
SUSTAINED_WINDOW, SUSTAINED_LEVEL = 50, 0.8  # training episodes; success rate in every window
CORNER_RADIUS, STRAIGHT_DISTANCE = 50.0, 100.0
SLOWER, FASTER = 0.9, 1.1  # "slows at the corner" / "speeds up after": by 10% at least


@dataclasses.dataclass(frozen=True)
class Metric:
    name: str  # its key in results.json and in ``run_metrics``
    header: str  # its column in the results table
    digits: int  # decimals shown in the tables
    definition: str  # what it is, under the table and in results.json
    # In the method-differences table: only metrics every seed has a value of (a mean
    # difference needs no "n of N").
    differences: bool = False


METRICS: tuple[Metric, ...] = (
    Metric(
        "stable_episode",
        "stable success at episode",
        0,
        "episodes until stable success: the first evaluation episode e from which the "
        f"greedy success rate over the evaluations in [e, e + {STABLE_WINDOW}) is >= "
        f"{STABLE_LEVEL} (mean over the seeds that reached it; 'reached' counts them)",
    ),
    Metric(
        "sustained_episode",
        "sustained success from episode",
        0,
        "episodes until sustained success: the first training episode e that starts a "
        f"window of {SUSTAINED_WINDOW} consecutive training episodes inside the run, such "
        f"that every such window [s, s + {SUSTAINED_WINDOW}) with s >= e (and s + "
        f"{SUSTAINED_WINDOW - 1} <= the run's last episode) has a training success rate "
        f">= {SUSTAINED_LEVEL:g}, i.e. at least {SUSTAINED_LEVEL * SUSTAINED_WINDOW:.0f} of "
        f"its {SUSTAINED_WINDOW} episodes reach the target; no value where the run's last "
        f"{SUSTAINED_WINDOW} episodes are below that (mean over the seeds that reached it; "
        "'reached' counts them)",
    ),
    Metric(
        "first_success",
        "first success (episode)",
        0,
        "first training episode that reached the target",
    ),
    Metric(
        "successes",
        "successful episodes",
        0,
        "training episodes that reached the target, in the whole run",
        differences=True,
    ),
    Metric(
        "final_success",
        f"success, last {LAST}",
        2,
        f"training success rate over the last {LAST} episodes",
        differences=True,
    ),
    Metric(
        "final_greedy",
        "greedy success, last evals",
        2,
        f"greedy success rate over the evaluations of the last {LAST} episodes",
        differences=True,
    ),
    Metric(
        "steps_to_target",
        "steps to target",
        0,
        f"steps of the successful training episodes among the last {LAST}",
    ),
    Metric(
        "mean_speed",
        "mean speed",
        1,
        f"mean speed over the last {LAST} training episodes",
        differences=True,
    ),
    Metric(
        "speed_worker_fraction",
        "speed worker acted",
        2,
        f"fraction of steps the speed worker acted, last {LAST} training episodes",
    ),
    Metric(
        "straight_speed",
        "speed: straight",
        1,
        "final greedy episode: mean speed on the straight before the tightest turn (steps "
        f"farther than {STRAIGHT_DISTANCE:g} from every turn's inner corner)",
    ),
    Metric(
        "corner_speed",
        "speed: corner",
        1,
        "final greedy episode: mean speed at the tightest turn (steps within "
        f"{CORNER_RADIUS:g} of its inner corner)",
    ),
    Metric(
        "after_speed",
        "speed: after",
        1,
        "final greedy episode: mean speed after the tightest turn, to the end",
    ),
    Metric(
        "slows_at_corner",
        "slows at corner, speeds up after",
        2,
        "fraction of seeds whose final greedy episode slows at the corner (corner <= "
        f"{SLOWER:g} x straight) and speeds up after (after >= {FASTER:g} x corner)",
    ),
)


def definitions() -> dict[str, str]:
    """Each metric's definition by name, in the registry's order (results.json's "metrics")."""
    return {m.name: m.definition for m in METRICS}


def in_differences() -> list[Metric]:
    """The metrics of the method-differences table, in the registry's order."""
    return [m for m in METRICS if m.differences]


def corner_speeds(turns: dict | None, greedy: dict[str, np.ndarray] | None) -> dict[str, float]:
    """Speeds of one greedy episode (its ``greedy_episode.csv``) around the tightest turn of
    its maze's ``turns`` (``MazeLayout.turns``): on the straight before it, at the corner,
    and after it; and whether it "slows at the corner and speeds up after" (1/0). A step is
    "at the corner" within CORNER_RADIUS of a tightest-turn corner, "on a straight" farther
    than STRAIGHT_DISTANCE from every turn's corner. NaN where the maze has no turns listed
    or the episode never reached the corner."""
    out = dict.fromkeys(
        ("straight_speed", "corner_speed", "after_speed", "slows_at_corner"), np.nan
    )
    if turns is None or greedy is None or len(greedy.get("x", ())) < 2:
        return out
    xy = np.column_stack([greedy["x"], greedy["y"]])[1:]  # row t: after step t
    speed = greedy["speed"][1:]  # the speed step t drove at

    def distance(points):
        return np.min(np.linalg.norm(xy[:, None, :] - np.asarray(points, float), axis=-1), 1)

    corner = distance(turns["tightest"]) <= CORNER_RADIUS
    if not corner.any():
        return out
    first, last = np.flatnonzero(corner)[[0, -1]]
    straight = distance(turns["corners"]) > STRAIGHT_DISTANCE
    before = straight[:first]
    out["corner_speed"] = float(speed[corner].mean())
    if before.any():
        out["straight_speed"] = float(speed[:first][before].mean())
    if last + 1 < len(speed):
        out["after_speed"] = float(speed[last + 1 :].mean())
    if np.isfinite(out["straight_speed"]) and np.isfinite(out["after_speed"]):
        out["slows_at_corner"] = float(
            out["corner_speed"] <= SLOWER * out["straight_speed"]
            and out["after_speed"] >= FASTER * out["corner_speed"]
        )
    return out


def stable_episode(evals: dict[str, np.ndarray]) -> float:
    """See ``stable_episode`` in ``METRICS``; the window must lie inside the run (NaN: never
    stable)."""
    if not evals:
        return np.nan
    episode, success = evals["episode"], evals["success_rate"]
    interval = episode[1] - episode[0] if len(episode) > 1 else STABLE_WINDOW
    for e in episode:
        if e + STABLE_WINDOW > episode[-1] + interval:  # window not complete
            break
        if success[(episode >= e) & (episode < e + STABLE_WINDOW)].mean() >= STABLE_LEVEL:
            return float(e)
    return np.nan


def sustained_episode(episodes: dict[str, np.ndarray]) -> float:
    """See ``sustained_episode`` in ``METRICS``: the start of the first window after which no
    window inside the run falls below the level (NaN: the run's last window is below it, or
    the run is shorter than one window)."""
    if not episodes or len(episodes["success"]) < SUSTAINED_WINDOW:
        return np.nan
    success = (episodes["success"] > 0).astype(float)
    counts = np.cumsum(np.insert(success, 0, 0.0))
    # Successes in the window starting at row i, in whole episodes (no rounding question).
    in_window = counts[SUSTAINED_WINDOW:] - counts[:-SUSTAINED_WINDOW]
    below = np.flatnonzero(in_window < SUSTAINED_LEVEL * SUSTAINED_WINDOW - 1e-9)
    if len(below) == 0:
        return float(episodes["episode"][0])
    if below[-1] == len(in_window) - 1:  # the last window of the run is below the level
        return np.nan
    return float(episodes["episode"][below[-1] + 1])


def run_metrics(run: RunRecord) -> dict[str, float]:
    """Every metric of ``METRICS`` for one run, in the registry's order."""
    ep = run.episodes
    tail = slice(-LAST, None)
    success = ep["success"]
    reached = np.flatnonzero(success > 0)
    tail_success = success[tail] > 0
    steps_ok = ep["steps"][tail][tail_success]
    evals = run.evals
    if evals:
        recent = evals["episode"] > ep["episode"][-1] - LAST
        greedy = float(evals["success_rate"][recent].mean()) if recent.any() else np.nan
    else:
        greedy = np.nan
    values = {
        "stable_episode": stable_episode(evals),
        "sustained_episode": sustained_episode(ep),
        "first_success": float(ep["episode"][reached[0]]) if len(reached) else np.nan,
        "successes": float(success.sum()),
        "final_success": float(success[tail].mean()),
        "final_greedy": greedy,
        "steps_to_target": float(steps_ok.mean()) if len(steps_ok) else np.nan,
        "mean_speed": float(ep["mean_speed"][tail].mean()),
        "speed_worker_fraction": float(ep["speed_worker_fraction"][tail].mean()),
        **corner_speeds(run.layout.turns, run.greedy if run.final_greedy_success else None),
    }
    if set(values) != {m.name for m in METRICS}:  # a metric declared but not computed, or
        raise RuntimeError(  # computed but not declared
            f"run_metrics computes {sorted(values)}, METRICS declares "
            f"{sorted(m.name for m in METRICS)}"
        )
    return {m.name: values[m.name] for m in METRICS}
