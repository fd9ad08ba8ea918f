"""A sweep's output directory -> the paper's figures and a results table.

    python -m mdac.report multirun/maze1_speeds               # writes multirun/maze1_speeds/report/
    python -m mdac.report multirun/maze1_speeds --out docs/results/maze1_speeds --keep-runs

Every run under the directory (``episodes.csv`` beside or below a job's ``config.yaml``;
single-seed jobs and seed-batched ``seed<k>/`` folders alike) is grouped by condition (maze,
method, v0). Written into ``--out``:

- ``reward.png``, ``steps.png``: per episode, every seed raw (light) and the mean over seeds
  of the ``--smooth``-episode moving average with its 95% bootstrap band;
- ``success.png``: greedy success rate at each evaluation, mean over seeds with its band;
- ``routes.png``, ``speed.png``: each seed's final greedy episode on the maze, and its speed
  per step;
- ``results.md`` / ``results.json``: the table (definitions in ``METRICS``), each figure the
  mean over seeds with a 95% percentile-bootstrap CI over seeds (scipy).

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
}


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

    @property
    def condition(self) -> tuple[str, str, float]:
        return (self.maze, self.method, self.v0)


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


def find_runs(root: str | Path) -> list[Run]:
    """Every run below ``root``, with its condition read from its job's resolved config."""
    from envs.layout import resolve_layout

    root = Path(root)
    runs = []
    for episodes_csv in sorted(root.rglob("episodes.csv")):
        path = episodes_csv.parent
        job = _job_dir(path, root)
        cfg = OmegaConf.load(job / "config.yaml")
        layout = cfg.maze.layout
        if not Path(str(layout)).exists() and (job / str(layout)).exists():
            layout = str(job / str(layout))
        v0 = cfg.speed if cfg.speed is not None else resolve_layout(layout).settings.v0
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
            greedy=_read_csv(greedy) if greedy.exists() else None,
        ))  # fmt: skip
    if not runs:
        raise FileNotFoundError(f"no runs (episodes.csv) under {root}")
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


def _label(condition) -> str:
    maze, method, v0 = condition
    return f"{method}, v0 = {v0:g}"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_curves(groups: dict, key: str, ylabel: str, path: Path, smooth: int, title: str):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4.2), dpi=120)
    for c, (condition, runs) in enumerate(groups.items()):
        color = f"C{c}"
        length = min(len(r.episodes[key]) for r in runs)
        raw = np.stack([r.episodes[key][:length] for r in runs])
        x = np.arange(1, length + 1)
        for row in raw:
            ax.plot(x, row, color=color, alpha=0.05, lw=0.5)
        mean, low, high = _band(np.stack([_smooth(row, smooth) for row in raw]))
        ax.plot(x, mean, color=color, lw=1.8, label=f"{_label(condition)} ({len(runs)} seeds)")
        ax.fill_between(x, low, high, color=color, alpha=0.15, lw=0)
    ax.set(xlabel="episode", ylabel=ylabel, title=f"{title} (smoothed over {smooth} episodes)")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_success(groups: dict, path: Path, title: str, window: int = 5):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 3.6), dpi=120)
    for c, (condition, runs) in enumerate(groups.items()):
        runs = [r for r in runs if r.evals]
        if not runs:
            continue
        length = min(len(r.evals["episode"]) for r in runs)
        x = runs[0].evals["episode"][:length]
        curves = [_smooth(r.evals["success_rate"][:length], window) for r in runs]
        mean, low, high = _band(np.stack(curves))
        ax.plot(x, mean, color=f"C{c}", lw=1.5, label=_label(condition))
        ax.fill_between(x, low, high, color=f"C{c}", alpha=0.15, lw=0)
    ax.set(xlabel="episode", ylabel="greedy success rate", ylim=(-0.03, 1.03),
           title=f"{title} (mean of the last {window} evaluations)")  # fmt: skip
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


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
    from envs.layout import resolve_layout

    plt, fig, axes = _panels(len(groups), 3.6, 3.8)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        cfg = OmegaConf.load(runs[0].job / "config.yaml")
        layout = resolve_layout(cfg.maze.layout)
        for ring in layout.walls:
            ax.plot(ring[:, 0], ring[:, 1], color="black", lw=1.2)
        x0, y0, x1, y1 = layout.target
        ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, color="tab:green", alpha=0.35))
        for k, r in enumerate(sorted(runs, key=lambda r: r.seed)):
            if r.greedy is None:
                continue
            ok = _greedy_success(r)
            label = f"seed {r.seed}" + ("" if ok else " (fails)")
            ax.plot(r.greedy["x"], r.greedy["y"], color=f"C{k}", lw=1.2,
                    ls="-" if ok else ":", label=label)  # fmt: skip
        walls = np.concatenate(layout.walls)
        lo, hi = walls.min(0) - 10, walls.max(0) + 10  # the maze, not the whole world
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), aspect="equal", xticks=[], yticks=[],
               title=_label(condition))  # fmt: skip
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, loc="lower right")
    fig.suptitle(f"{title}: final greedy route of each seed", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _greedy_success(run: Run) -> bool:
    summary = run.path / "summary.json"
    if summary.exists():
        return bool(json.loads(summary.read_text()).get("final_greedy", {}).get("success"))
    return False


def plot_speeds(groups: dict, path: Path, title: str):
    plt, fig, axes = _panels(len(groups), 3.8, 2.6)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        for k, r in enumerate(sorted(runs, key=lambda r: r.seed)):
            if r.greedy is not None:
                ax.plot(r.greedy["step"][1:], r.greedy["speed"][1:], color=f"C{k}", lw=1,
                        label=f"seed {r.seed}")  # fmt: skip
        ax.axhline(condition[2], color="grey", lw=0.8, ls="--")
        ax.set(xlabel="step", ylabel="speed", title=_label(condition))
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
]


def table(groups: dict) -> tuple[list[dict], str]:
    rows = []
    for condition, runs in groups.items():
        per_seed = [run_metrics(r) for r in sorted(runs, key=lambda r: r.seed)]
        stats = {m: mean_ci([p[m] for p in per_seed]) for m, _, _ in COLUMNS}
        rows.append({
            "maze": condition[0], "method": condition[1], "v0": condition[2],
            "seeds": sorted(r.seed for r in runs),
            "episodes": [int(r.episodes["episode"][-1]) for r in runs],
            "stats": stats, "per_seed": per_seed,
        })  # fmt: skip
    header = "| condition | seeds | " + " | ".join(h for _, h, _ in COLUMNS) + " |"
    lines = [header, "|" + "---|" * (len(COLUMNS) + 2)]
    for row in rows:
        cells = [_fmt(row["stats"][m], d) for m, _, d in COLUMNS]
        name = _label((row["maze"], row["method"], row["v0"]))
        lines.append(f"| {name} | {len(row['seeds'])} | " + " | ".join(cells) + " |")
    notes = [
        "",
        "Mean over seeds [95% percentile-bootstrap CI over seeds]; (n/N): only n of the N "
        "seeds have a value (e.g. reached stable success).",
        "",
        *[f"- *{h}*: {METRICS[m]}" for m, h, _ in COLUMNS],
    ]
    return rows, "\n".join(lines + notes) + "\n"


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
    for run in sorted(runs, key=lambda r: (r.maze, r.method, r.v0, r.seed)):
        groups.setdefault(run.condition, []).append(run)
    experiments = {OmegaConf.load(r.job / "config.yaml").get("experiment") for r in runs}
    title = title or (experiments.pop() if len(experiments) == 1 and None not in experiments
                      else root.name)  # fmt: skip
    plot_curves(groups, "return", "reward per episode", out / "reward.png", smooth, title)
    plot_curves(groups, "steps", "steps per episode", out / "steps.png", smooth, title)
    plot_success(groups, out / "success.png", title)
    plot_routes(groups, out / "routes.png", title)
    plot_speeds(groups, out / "speed.png", title)
    rows, markdown = table(groups)
    (out / "results.md").write_text(f"# {title}\n\n" + markdown)
    (out / "results.json").write_text(json.dumps(
        {"source": str(root), "metrics": METRICS, "conditions": rows}, indent=2,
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
