"""A sweep's output directory -> the paper's figures and a results table.

    python -m mdac.report multirun/maze1_speeds               # writes multirun/maze1_speeds/report/
    python -m mdac.report multirun/maze1_speeds --out docs/results/maze1_speeds --keep-runs

Every run under the directory (``episodes.csv`` beside or below a job's ``config.yaml``;
single-seed jobs and seed-batched ``seed<k>/`` folders alike) is grouped by condition (maze,
method, v0, and any other config value in which the jobs differ, e.g. ``learner.gamma=0.99``:
runs of different settings are never pooled). Written into ``--out``:

- ``reward.png``, ``steps.png``: per episode, every seed raw (light) and the mean over seeds
  of the ``--smooth``-episode moving average with its 95% bootstrap band;
- ``success.png``: greedy success rate at each evaluation, mean over seeds with its band;
- ``routes.png``, ``speed.png``: each seed's final greedy episode on the maze, and its speed
  per step; ``routes_speed.png``: the successful ones coloured by speed (the paper's route
  figures), with the tightest turn's corner region;
- ``results.md`` / ``results.json``: the table (definitions in ``METRICS``), each figure the
  mean over seeds with a 95% percentile-bootstrap CI over seeds (scipy); and, where two
  methods ran in the same condition, their difference (e.g. mdac - double_ddpg) with its CI.

A report of several mazes names the maze in every label and draws the curves one panel per
maze; where the jobs also differ in a setting (``worker=td3``, ...), one panel per maze and
method, each variant in the same colour in every panel.

``--keep-runs`` copies the runs' small files (CSVs, summaries, job config) to
``<out>/runs/``, so the report can be rebuilt from them without retraining
(``python -m mdac.report <out>/runs --out <out>``).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import shutil
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from mdac.episodes import complete_rows

log = logging.getLogger(__name__)

LAST = 100  # episodes at the end of a run that "final" figures average over
STABLE_WINDOW, STABLE_LEVEL = 50, 0.9
CORNER_RADIUS, STRAIGHT_DISTANCE = 50.0, 100.0
SLOWER, FASTER = 0.9, 1.1  # "slows at the corner" / "speeds up after": by 10% at least

METRICS = {
    "stable_episode": "episodes until stable success: the first evaluation episode e from "
    f"which the greedy success rate over the evaluations in [e, e + {STABLE_WINDOW}) is >= "
    f"{STABLE_LEVEL} (mean over the seeds that reached it; 'reached' counts them)",
    "first_success": "first training episode that reached the target",
    "successes": "training episodes that reached the target, in the whole run",
    "final_success": f"training success rate over the last {LAST} episodes",
    "final_greedy": f"greedy success rate over the evaluations of the last {LAST} episodes",
    "steps_to_target": f"steps of the successful training episodes among the last {LAST}",
    "mean_speed": f"mean speed over the last {LAST} training episodes",
    "speed_worker_fraction": "fraction of steps the speed worker acted, last "
    f"{LAST} training episodes",
    "straight_speed": "final greedy episode: mean speed on the straight before the tightest "
    f"turn (steps farther than {STRAIGHT_DISTANCE:g} from every turn's inner corner)",
    "corner_speed": "final greedy episode: mean speed at the tightest turn (steps within "
    f"{CORNER_RADIUS:g} of its inner corner)",
    "after_speed": "final greedy episode: mean speed after the tightest turn, to the end",
    "slows_at_corner": "fraction of seeds whose final greedy episode slows at the corner "
    f"(corner <= {SLOWER:g} x straight) and speeds up after (after >= {FASTER:g} x corner)",
}


# Where the paper judges speed: the inner corners of each maze's turns (world units, from the
# layouts), and of its tightest turn(s). A greedy step is "at the corner" within
# CORNER_RADIUS of a tightest-turn corner, "on a straight" farther than STRAIGHT_DISTANCE
# from every turn's corner.
TURN_CORNERS = {
    "maze1": {"tightest": [(60, 160)], "all": [(60, 160)]},
    "maze2": {"tightest": [(55, 285)], "all": [(250, 80), (260, 255), (250, 285), (55, 285)]},
    "maze3": {
        "tightest": [(420, 60), (420, 140), (60, 180), (60, 260)],  # the two hairpins
        "all": [(420, 60), (420, 140), (60, 180), (60, 260)],
    },
}


def corner_speeds(maze: str, greedy: dict[str, np.ndarray] | None) -> dict[str, float]:
    """Speeds of one greedy episode (its ``greedy_episode.csv``) around the tightest turn:
    on the straight before it, at the corner, and after it; and whether it "slows at the
    corner and speeds up after" (1/0). NaN where the maze has no turns listed or the episode
    never reached the corner."""
    out = dict.fromkeys(("straight_speed", "corner_speed", "after_speed", "slows_at_corner"),
                        np.nan)  # fmt: skip
    if maze not in TURN_CORNERS or greedy is None or len(greedy.get("x", ())) < 2:
        return out
    xy = np.column_stack([greedy["x"], greedy["y"]])[1:]  # row t: after step t
    speed = greedy["speed"][1:]  # the speed step t drove at

    def distance(points):
        return np.min(np.linalg.norm(xy[:, None, :] - np.asarray(points, float), axis=-1), 1)

    corner = distance(TURN_CORNERS[maze]["tightest"]) <= CORNER_RADIUS
    if not corner.any():
        return out
    first, last = np.flatnonzero(corner)[[0, -1]]
    straight = distance(TURN_CORNERS[maze]["all"]) > STRAIGHT_DISTANCE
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


@dataclasses.dataclass
class Run:
    maze: str
    method: str
    v0: float
    seed: int
    path: Path  # the folder with episodes.csv
    job: Path  # the folder with the job's config.yaml
    episodes: dict[str, np.ndarray]
    evals: dict[str, np.ndarray]
    greedy: dict[str, np.ndarray] | None
    layout: object  # envs.layout.MazeLayout: the world the run trained in
    variant: str = ""  # the config values that set this run apart from the others (find_runs)

    @property
    def condition(self) -> tuple[str, str, float, str]:
        return (self.maze, self.method, self.v0, self.variant)


# Config keys that do not make a different condition: the seed, where and how a job ran,
# and what the condition already names (maze, method and its definition, v0). Everything
# else that differs between the jobs of a report (learner.gamma, maze.settings.step_reward,
# ...) does, so runs of different settings are never pooled.
NOT_A_CONDITION = ("seed", "seeds", "resume", "threads", "device", "experiment", "code",
                   "world", "logger", "hydra", "speed", "maze.name", "maze.layout",
                   "method", "train.progress", "train.compile_physics",
                   "train.compile_update")  # fmt: skip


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
    # A key some jobs lack (written by code older than the setting) counts only where the
    # jobs that have it disagree: those jobs ran with the default of their time.
    differing = [k for k in keys if any(len({flat[j][k] for j in jobs if k in flat[j]}) > 1
                                        for jobs in groups.values())]  # fmt: skip
    for section in {k[: -len(".name")] for k in differing if k.endswith(".name")}:
        inside = lambda k, sec=section: k.startswith(sec + ".") and k != sec + ".name"  # noqa: E731
        named_by = {}  # section name -> its other keys' values, if the name decides them
        for f in flat.values():
            own = tuple(f.get(k) for k in differing if inside(k))
            named_by.setdefault(f.get(section + ".name"), set()).add(own)
        if all(len(v) == 1 for v in named_by.values()):
            differing = [k for k in differing if not inside(k)]
    label = lambda k: k[: -len(".name")] if k.endswith(".name") else k  # noqa: E731
    return {job: ", ".join(f"{label(k)}={json.loads(f[k])}" for k in differing if k in f)
            for job, f in flat.items()}  # fmt: skip


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    _, rows = complete_rows(path)  # a run still writing (or killed) may have a torn last row
    if not rows:
        return {}
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _job_dir(path: Path, root: Path) -> Path:
    for parent in [path, *path.parents]:
        if (parent / "config.yaml").exists():
            return parent
        if parent == root:
            break
    raise FileNotFoundError(f"no config.yaml for the run in {path} (looked up to {root})")


def _run_world(cfg, job: Path):
    """The world a job trained in: its recorded world (runs record it since the turn rate
    became a setting), else rebuilt from its config as the runs before did."""
    from envs.layout import resolve_layout
    from mdac.provenance import world_from_record

    if cfg.get("world") is not None:
        return world_from_record(OmegaConf.to_container(cfg.world))
    layout = str(cfg.maze.layout)
    if not Path(layout).exists() and (job / layout).exists():
        layout = str(job / layout)
    overrides = {k: v for k, v in (cfg.maze.get("settings") or {}).items() if v is not None}
    overrides.setdefault("max_turn_deg", 6.0)  # runs that recorded no world ran at 6deg
    return resolve_layout(layout, cfg.speed, **overrides)


def find_runs(root: str | Path) -> list[Run]:
    """Every run below ``root``, with its condition read from its job's resolved config."""
    root = Path(root)
    runs = []
    for episodes_csv in sorted(root.rglob("episodes.csv")):
        path = episodes_csv.parent
        job = _job_dir(path, root)
        cfg = OmegaConf.load(job / "config.yaml")
        layout = _run_world(cfg, job)
        v0 = layout.settings.v0
        summary = path / "summary.json"
        seed = json.loads(summary.read_text())["seed"] if summary.exists() else int(cfg.seed)
        greedy = path / "greedy_episode.csv"
        episodes = _read_csv(episodes_csv)
        if not episodes:
            log.warning("skipping %s: no episodes yet", path)
            continue
        runs.append(Run(
            maze=str(cfg.maze.name), method=str(cfg.method.name), v0=float(v0), seed=seed,
            path=path, job=job, episodes=episodes, evals=_read_csv(path / "eval.csv"),
            greedy=_read_csv(greedy) if greedy.exists() else None, layout=layout,
        ))  # fmt: skip
    if not runs:
        raise FileNotFoundError(f"no runs (episodes.csv) under {root}")
    configs = {r.job: OmegaConf.to_container(OmegaConf.load(r.job / "config.yaml"))
               for r in runs}  # fmt: skip
    variants = _variants(configs)
    for r in runs:
        r.variant = variants[r.job]
    return runs


# -- per-run figures ----------------------------------------------------------------------


def stable_episode(evals: dict[str, np.ndarray]) -> float:
    """See ``METRICS``; the window must lie inside the run (NaN: never stable)."""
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


def run_metrics(run: Run) -> dict[str, float]:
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
    return {
        "stable_episode": stable_episode(evals),
        "first_success": float(ep["episode"][reached[0]]) if len(reached) else np.nan,
        "successes": float(success.sum()),
        "final_success": float(success[tail].mean()),
        "final_greedy": greedy,
        "steps_to_target": float(steps_ok.mean()) if len(steps_ok) else np.nan,
        "mean_speed": float(ep["mean_speed"][tail].mean()),
        "speed_worker_fraction": float(ep["speed_worker_fraction"][tail].mean()),
        **corner_speeds(run.maze, run.greedy if _greedy_success(run) else None),
    }


def mean_ci(values, seed: int = 0) -> dict:
    """Mean over seeds with a 95% percentile-bootstrap CI (scipy.stats.bootstrap); NaNs
    (a seed that never got there) are left out and counted."""
    from scipy.stats import bootstrap

    values = np.asarray(values, dtype=float)
    ok = values[np.isfinite(values)]
    out = {"n": int(len(ok)), "of": int(len(values)), "mean": np.nan, "low": np.nan,
           "high": np.nan}  # fmt: skip
    if len(ok) == 0:
        return out
    out["mean"] = float(ok.mean())
    if len(ok) == 1 or np.all(ok == ok[0]):
        out["low"] = out["high"] = out["mean"]
        return out
    res = bootstrap((ok,), np.mean, confidence_level=0.95, n_resamples=5000,
                    method="percentile", rng=np.random.default_rng(seed))  # fmt: skip
    out["low"], out["high"] = (
        float(res.confidence_interval.low),
        float(res.confidence_interval.high),
    )
    return out


# -- figures --------------------------------------------------------------------------------


def _smooth(x: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average (shorter at the start), so episode t uses episodes <= t."""
    c = np.cumsum(np.insert(x, 0, 0.0))
    n = np.arange(1, len(x) + 1)
    lo = np.maximum(n - window, 0)
    return (c[n] - c[lo]) / (n - lo)


def _band(curves: np.ndarray, seed: int = 0, resamples: int = 1000):
    """Mean over seeds (rows) and its 95% percentile-bootstrap band, per column."""
    rng = np.random.default_rng(seed)
    pick = rng.integers(0, len(curves), size=(resamples, len(curves)))
    means = np.nanmean(curves[pick], axis=1)
    return np.nanmean(curves, 0), np.nanpercentile(means, 2.5, 0), np.nanpercentile(means, 97.5, 0)


def _label(condition, maze: bool = False, method: bool = True) -> str:
    """``[maze, ]method, v0 = 50 (variant)``: the maze where a report spans several, the
    method unless a panel's title already names it."""
    name, algo, v0, variant = condition
    head = ", ".join([*([name] if maze else []), *([algo] if method else []), f"v0 = {v0:g}"])
    return head + (f" ({variant})" if variant else "")


def _several_mazes(conditions) -> bool:
    """Whether a report spans several mazes (then its labels name the maze)."""
    return len({c[0] for c in conditions}) > 1


def _names(groups: dict) -> dict:
    """Each condition's label for the whole report (tables, route panels)."""
    several = _several_mazes(groups)
    return {c: _label(c, maze=several) for c in groups}


def _facets(groups: dict) -> tuple[dict[str, dict], dict, dict, int]:
    """The curve figures' panels: one per maze where a report spans several, and one per
    method where the jobs also differ in a setting (``worker=td3``, ...), so that each
    panel shows a method's variants side by side, each variant in the same colour in every
    panel; else one panel of every condition. Returns the panels (title -> conditions ->
    runs), each condition's colour and its label inside its panel, and the number of
    columns."""
    several = _several_mazes(groups)
    varied = any(c[3] for c in groups)
    panels: dict[str, dict] = {}
    series: dict = {}
    for condition, runs in groups.items():
        maze, method = condition[:2]
        title = ", ".join([*([maze] if several else []), *([method] if varied else [])])
        panels.setdefault(title, {})[condition] = runs
    speeds = any(len({c[2] for c in panel}) > 1 for panel in panels.values())
    for condition in groups:  # a variant is named alike in every panel, so coloured alike
        series[condition] = (
            condition[3] if varied and not speeds else _label(condition, method=not varied)
        )
    colors = {s: f"C{k}" for k, s in enumerate(dict.fromkeys(series.values()))}
    columns = len({c[1] for c in groups}) if varied else 1
    return panels, {c: colors[s] for c, s in series.items()}, series, min(columns, 3)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _curve_axes(groups: dict, height: float):
    """A figure of the ``_facets`` panels (a row, one maze, shares its y axis) and what to
    draw in each."""
    plt = _plt()
    panels, colors, series, cols = _facets(groups)
    rows = (len(panels) + cols - 1) // cols
    width = 8 if len(panels) == 1 else 6
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), dpi=120,
                             squeeze=False, sharey="row")  # fmt: skip
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    return plt, fig, list(zip(axes.flat, panels.items(), strict=False)), colors, series


def _finish_curves(plt, fig, title: str, path: Path) -> None:
    if len(fig.axes) > 1:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_curves(groups: dict, key: str, ylabel: str, path: Path, smooth: int, title: str):
    plt, fig, panels, colors, series = _curve_axes(groups, 4.2)
    for ax, (panel, conditions) in panels:
        for condition, runs in conditions.items():
            color = colors[condition]
            length = min(len(r.episodes[key]) for r in runs)
            raw = np.stack([r.episodes[key][:length] for r in runs])
            x = np.arange(1, length + 1)
            for row in raw:
                ax.plot(x, row, color=color, alpha=0.05, lw=0.5)
            mean, low, high = _band(np.stack([_smooth(row, smooth) for row in raw]))
            ax.plot(x, mean, color=color, lw=1.8,
                    label=f"{series[condition]} ({len(runs)} seeds)")  # fmt: skip
            ax.fill_between(x, low, high, color=color, alpha=0.15, lw=0)
        ax.set(xlabel="episode", ylabel=ylabel,
               title=panel or f"{title} (smoothed over {smooth} episodes)")  # fmt: skip
        ax.legend(loc="best", fontsize=7)
    _finish_curves(plt, fig, f"{title} (smoothed over {smooth} episodes)", path)


def plot_success(groups: dict, path: Path, title: str, window: int = 5):
    plt, fig, panels, colors, series = _curve_axes(groups, 3.6)
    for ax, (panel, conditions) in panels:
        for condition, runs in conditions.items():
            runs = [r for r in runs if r.evals]
            if not runs:
                continue
            length = min(len(r.evals["episode"]) for r in runs)
            x = runs[0].evals["episode"][:length]
            curves = [_smooth(r.evals["success_rate"][:length], window) for r in runs]
            mean, low, high = _band(np.stack(curves))
            color = colors[condition]
            ax.plot(x, mean, color=color, lw=1.5, label=series[condition])
            ax.fill_between(x, low, high, color=color, alpha=0.15, lw=0)
        ax.set(xlabel="episode", ylabel="greedy success rate", ylim=(-0.03, 1.03),
               title=panel or f"{title} (mean of the last {window} evaluations)")  # fmt: skip
        ax.legend(loc="best", fontsize=7)
    _finish_curves(plt, fig, f"{title} (mean of the last {window} evaluations)", path)


def _panel_title(text: str) -> str:
    import textwrap

    return textwrap.fill(text, 48)


def _panels(n: int, width: float, height: float):
    plt = _plt()
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), dpi=110,
                             squeeze=False)  # fmt: skip
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return plt, fig, list(axes.flat[:n])


def plot_routes(groups: dict, path: Path, title: str):
    names = _names(groups)
    plt, fig, axes = _panels(len(groups), 3.6, 3.8)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        _draw_maze(plt, ax, runs[0].layout)
        for k, r in enumerate(sorted(runs, key=lambda r: r.seed)):
            if r.greedy is None:
                continue
            ok = _greedy_success(r)
            label = f"seed {r.seed}" + ("" if ok else " (fails)")
            ax.plot(r.greedy["x"], r.greedy["y"], color=f"C{k}", lw=1.2,
                    ls="-" if ok else ":", label=label)  # fmt: skip
        ax.set_title(_panel_title(names[condition]), fontsize=8)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, loc="lower right")
    fig.suptitle(f"{title}: final greedy route of each seed", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _draw_maze(plt, ax, layout) -> None:
    """Walls, target and the frame of the maze itself (not the whole world)."""
    for ring in layout.walls:
        ax.plot(ring[:, 0], ring[:, 1], color="black", lw=1.2)
    x0, y0, x1, y1 = layout.target
    ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, color="tab:green", alpha=0.35))
    walls = np.concatenate(layout.walls)
    lo, hi = walls.min(0) - 10, walls.max(0) + 10
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), aspect="equal", xticks=[], yticks=[])


def plot_speed_routes(groups: dict, path: Path, title: str):
    """The paper's route figures: each seed's successful final greedy route, coloured by
    speed (one scale per panel, the 0.4..1.4 v0 range), with the tightest turn's corner
    region (where ``corner_speed`` is measured) dashed."""
    from matplotlib.collections import LineCollection

    names = _names(groups)
    plt, fig, axes = _panels(len(groups), 3.8, 3.8)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        maze, _, v0, _ = condition
        _draw_maze(plt, ax, runs[0].layout)
        for cx, cy in TURN_CORNERS.get(maze, {}).get("tightest", []):
            ax.add_patch(plt.Circle((cx, cy), CORNER_RADIUS, fill=False, ls="--", lw=0.7,
                                    color="grey"))  # fmt: skip
        norm = plt.Normalize(0.4 * v0, 1.4 * v0)
        shown = 0
        for r in runs:
            if r.greedy is None or not _greedy_success(r):
                continue
            xy = np.column_stack([r.greedy["x"], r.greedy["y"]])
            lines = LineCollection(np.stack([xy[:-1], xy[1:]], 1), cmap="plasma", norm=norm,
                                   lw=1.6, alpha=0.8)  # fmt: skip
            lines.set_array(r.greedy["speed"][1:])  # segment t is driven at step t's speed
            ax.add_collection(lines)
            shown += 1
        fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap="plasma"), ax=ax, shrink=0.7,
                     label="speed")  # fmt: skip
        ax.set_title(_panel_title(f"{names[condition]}: {shown}/{len(runs)} seeds"), fontsize=8)
    fig.suptitle(f"{title}: successful final greedy routes, coloured by speed", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _greedy_success(run: Run) -> bool:
    summary = run.path / "summary.json"
    if summary.exists():
        return bool(json.loads(summary.read_text()).get("final_greedy", {}).get("success"))
    return False


def plot_speeds(groups: dict, path: Path, title: str):
    names = _names(groups)
    plt, fig, axes = _panels(len(groups), 3.8, 2.6)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        for k, r in enumerate(sorted(runs, key=lambda r: r.seed)):
            if r.greedy is not None:
                ax.plot(r.greedy["step"][1:], r.greedy["speed"][1:], color=f"C{k}", lw=1,
                        label=f"seed {r.seed}")  # fmt: skip
        ax.axhline(condition[2], color="grey", lw=0.8, ls="--")
        ax.set(xlabel="step", ylabel="speed")
        ax.set_title(_panel_title(names[condition]), fontsize=8)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6)
    fig.suptitle(f"{title}: speed per step of the final greedy episode", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# -- the table ------------------------------------------------------------------------------


def _fmt(stat: dict, digits: int) -> str:
    if stat["n"] == 0:
        return "–"
    if stat["low"] == stat["high"]:
        text = f"{stat['mean']:.{digits}f}"
    else:
        text = f"{stat['mean']:.{digits}f} [{stat['low']:.{digits}f}, {stat['high']:.{digits}f}]"
    return text if stat["n"] == stat["of"] else f"{text} ({stat['n']}/{stat['of']})"


COLUMNS = [  # (metric, header, digits)
    ("stable_episode", "stable success at episode", 0),
    ("first_success", "first success (episode)", 0),
    ("successes", "successful episodes", 0),
    ("final_success", f"success, last {LAST}", 2),
    ("final_greedy", "greedy success, last evals", 2),
    ("steps_to_target", "steps to target", 0),
    ("mean_speed", "mean speed", 1),
    ("speed_worker_fraction", "speed worker acted", 2),
    ("straight_speed", "speed: straight", 1),
    ("corner_speed", "speed: corner", 1),
    ("after_speed", "speed: after", 1),
    ("slows_at_corner", "slows at corner, speeds up after", 2),
]


def table(groups: dict) -> tuple[list[dict], str]:
    names = _names(groups)
    rows = []
    for condition, runs in groups.items():
        per_seed = [run_metrics(r) for r in sorted(runs, key=lambda r: r.seed)]
        stats = {m: mean_ci([p[m] for p in per_seed]) for m, _, _ in COLUMNS}
        worlds = {r.layout.settings.max_turn_deg for r in runs}
        if len(worlds) > 1:
            raise ValueError(f"{names[condition]} mixes runs of turn rates {sorted(worlds)}")
        rows.append({
            "maze": condition[0], "method": condition[1], "v0": condition[2],
            "variant": condition[3],
            "max_turn_deg": worlds.pop(),
            "seeds": sorted(r.seed for r in runs),
            "episodes": [int(r.episodes["episode"][-1]) for r in runs],
            "stats": stats, "per_seed": per_seed,
        })  # fmt: skip
    header = "| condition | seeds | " + " | ".join(h for _, h, _ in COLUMNS) + " |"
    lines = [header, "|" + "---|" * (len(COLUMNS) + 2)]
    for row in rows:
        cells = [_fmt(row["stats"][m], d) for m, _, d in COLUMNS]
        name = names[(row["maze"], row["method"], row["v0"], row["variant"])]
        lines.append(f"| {name} | {len(row['seeds'])} | " + " | ".join(cells) + " |")
    notes = [
        "",
        "Mean over seeds [95% percentile-bootstrap CI over seeds]; (n/N): only n of the N "
        "seeds have a value (e.g. reached stable success).",
        "",
        *[f"- *{h}*: {METRICS[m]}" for m, h, _ in COLUMNS],
    ]
    return rows, "\n".join(lines + notes) + "\n"


# Metrics every seed has a value of (a mean difference needs no "n of N").
DIFFERENCES = ("successes", "final_success", "final_greedy", "mean_speed")


def mean_difference(a, b, seed: int = 0) -> dict:
    """mean(a) - mean(b) over two independent sets of seeds, with a 95% percentile-bootstrap
    CI (each set resampled on its own, scipy.stats.bootstrap)."""
    from scipy.stats import bootstrap

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    out = {"n": int(min(len(a), len(b))), "of": int(min(len(a), len(b))),
           "mean": float(a.mean() - b.mean())}  # fmt: skip
    if np.all(a == a[0]) and np.all(b == b[0]):
        out["low"] = out["high"] = out["mean"]
        return out
    res = bootstrap((a, b), lambda x, y, axis=-1: x.mean(axis) - y.mean(axis),
                    confidence_level=0.95, n_resamples=5000, method="percentile",
                    rng=np.random.default_rng(seed))  # fmt: skip
    out["low"], out["high"] = (
        float(res.confidence_interval.low),
        float(res.confidence_interval.high),
    )
    return out


def differences(rows: list[dict], maze: bool = False) -> tuple[list[dict], str]:
    """For every two methods run in the same condition (maze, v0, variant): the difference
    of their means, later method name minus earlier (mdac - double_ddpg), with its CI, so
    that "which method is ahead, and by more than the seeds' spread?" is read off one table
    rather than from two overlapping intervals. ``maze``: name the maze in the labels."""
    by_condition: dict[tuple, dict[str, dict]] = {}
    for row in rows:
        key = (row["maze"], row["v0"], row["variant"])
        by_condition.setdefault(key, {})[row["method"]] = row
    out = []
    for (name, v0, variant), methods in by_condition.items():
        ordered = sorted(methods)
        for k, later in enumerate(ordered):
            for earlier in ordered[:k]:
                a, b = methods[later]["per_seed"], methods[earlier]["per_seed"]
                stats = {m: mean_difference([p[m] for p in a], [p[m] for p in b])
                         for m in DIFFERENCES}  # fmt: skip
                label = _label((name, later, v0, variant), maze=maze, method=False)
                out.append({"maze": name, "v0": v0, "variant": variant, "label": label,
                            "methods": [later, earlier], "stats": stats})  # fmt: skip
    if not out:
        return out, ""
    headers = {m: h for m, h, _ in COLUMNS}
    digits = {m: d for m, _, d in COLUMNS}
    lines = ["## Differences between methods", "",
             "| condition | difference | " + " | ".join(headers[m] for m in DIFFERENCES) + " |",
             "|" + "---|" * (len(DIFFERENCES) + 2)]  # fmt: skip
    for row in out:
        cells = [_fmt(row["stats"][m], digits[m]) for m in DIFFERENCES]
        pair = " - ".join(row["methods"])
        lines.append(f"| {row['label']} | {pair} | " + " | ".join(cells) + " |")
    lines += ["", "Difference of the two methods' means over seeds [95% percentile-bootstrap "
              "CI, each method's seeds resampled on their own]; an interval that excludes 0 "
              "puts one method ahead beyond the seeds' spread."]  # fmt: skip
    return out, "\n".join(lines) + "\n"


def keep_runs(runs: list[Run], root: Path, out: Path) -> None:
    """Copy each run's small files (and its job's config.yaml) to ``out`` (same layout)."""
    for run in runs:
        for src_dir, names in ((run.job, ["config.yaml"]),
                               (run.path, ["episodes.csv", "eval.csv", "greedy_episode.csv",
                                           "summary.json"])):  # fmt: skip
            dst_dir = out / src_dir.relative_to(root)
            dst_dir.mkdir(parents=True, exist_ok=True)
            for name in names:
                if (src_dir / name).exists() and (src_dir / name) != (dst_dir / name):
                    shutil.copy2(src_dir / name, dst_dir / name)


def report(root: str | Path, out: str | Path | None = None, smooth: int = 20,
           title: str | None = None, keep: bool = False) -> dict:  # fmt: skip
    root = Path(root)
    out = Path(out) if out is not None else root / "report"
    out.mkdir(parents=True, exist_ok=True)
    runs = find_runs(root)
    if keep:
        keep_runs(runs, root, out / "runs")
    groups: dict = {}
    for run in sorted(runs, key=lambda r: (r.maze, r.method, r.v0, r.variant, r.seed)):
        groups.setdefault(run.condition, []).append(run)
    experiments = {OmegaConf.load(r.job / "config.yaml").get("experiment") for r in runs}
    title = title or (experiments.pop() if len(experiments) == 1 and None not in experiments
                      else root.name)  # fmt: skip
    plot_curves(groups, "return", "reward per episode", out / "reward.png", smooth, title)
    plot_curves(groups, "steps", "steps per episode", out / "steps.png", smooth, title)
    plot_success(groups, out / "success.png", title)
    plot_routes(groups, out / "routes.png", title)
    plot_speeds(groups, out / "speed.png", title)
    plot_speed_routes(groups, out / "routes_speed.png", title)
    rows, markdown = table(groups)
    contrasts, contrast_md = differences(rows, maze=_several_mazes(groups))
    if contrast_md:
        markdown += "\n" + contrast_md
    worlds = ", ".join(sorted({f"{r['max_turn_deg']:g}deg" for r in rows}))
    (out / "results.md").write_text(f"# {title}\n\nWorld: turn per step {worlds}.\n\n"
                                    + markdown)  # fmt: skip
    (out / "results.json").write_text(json.dumps(
        {"source": str(root), "metrics": METRICS, "conditions": rows,
         "differences": contrasts}, indent=2,
        default=lambda x: None if isinstance(x, float) and not np.isfinite(x) else str(x),
    ))  # fmt: skip
    log.info("report of %d runs in %d conditions written to %s", len(runs), len(groups), out)
    return {"out": out, "runs": len(runs), "conditions": rows, "markdown": markdown}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep_dir", help="a sweep's output directory (or a kept runs/ copy)")
    parser.add_argument("--out", default=None, help="output folder (default <sweep>/report)")
    parser.add_argument("--smooth", type=int, default=20, help="moving-average window (episodes)")
    title_help = "title (default: the runs' experiment preset, else the folder name)"
    parser.add_argument("--title", default=None, help=title_help)
    keep_help = "copy the runs' CSVs to <out>/runs (rebuild without retraining)"
    parser.add_argument("--keep-runs", action="store_true", help=keep_help)
    args = parser.parse_args(argv)
    if args.smooth < 1:
        parser.error(f"--smooth must be >= 1, got {args.smooth}")
    if not Path(args.sweep_dir).is_dir():
        parser.error(f"{args.sweep_dir} is not a directory")
    try:
        result = report(args.sweep_dir, args.out, args.smooth, args.title, args.keep_runs)
    except FileNotFoundError as err:
        parser.error(str(err))
    print(result["markdown"])
    print(f"{result['runs']} runs; figures and tables in {result['out']}")
    return result


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO)
    main()
