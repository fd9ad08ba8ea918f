"""The report's figures, and the labels its figures and tables name conditions by.

Each figure takes ``groups`` (condition -> its runs, ``mdac.analysis.runs.RunRecord``) and
writes one PNG; matplotlib is imported on first use, with the Agg backend (no display).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mdac.analysis.metrics import CORNER_RADIUS
from mdac.analysis.statistics import bootstrap_band, moving_average


def condition_label(condition, maze: bool = False, method: bool = True) -> str:
    """``[maze, ]method, v0 = 50 (variant)``: the maze where a report spans several, the
    method unless a panel's title already names it."""
    name, algo, v0, variant = condition
    head = ", ".join([*([name] if maze else []), *([algo] if method else []), f"v0 = {v0:g}"])
    return head + (f" ({variant})" if variant else "")


def spans_several_mazes(conditions) -> bool:
    """Whether a report spans several mazes (then its labels name the maze)."""
    return len({c[0] for c in conditions}) > 1


def condition_names(groups: dict) -> dict:
    """Each condition's label for the whole report (tables, route panels)."""
    several = spans_several_mazes(groups)
    return {c: condition_label(c, maze=several) for c in groups}


def _facets(groups: dict) -> tuple[dict[str, dict], dict, dict, int]:
    """The curve figures' panels: one per maze where a report spans several, and one per
    method where the jobs also differ in a setting (``worker=td3``, ...), so that each
    panel shows a method's variants side by side, each variant in the same colour in every
    panel; else one panel of every condition. Returns the panels (title -> conditions ->
    runs), each condition's colour and its label inside its panel, and the number of
    columns."""
    several = spans_several_mazes(groups)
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
            condition[3] if varied and not speeds else condition_label(condition, method=not varied)
        )
    colors = {s: f"C{k}" for k, s in enumerate(dict.fromkeys(series.values()))}
    columns = len({c[1] for c in groups}) if varied else 1
    return panels, {c: colors[s] for c, s in series.items()}, series, min(columns, 3)


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(plt, fig, path: Path) -> None:
    """A finished figure to ``path`` (its folder made), laid out tight, then closed."""
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def _curve_axes(groups: dict, height: float):
    """A figure of the ``_facets`` panels (a row, one maze, shares its y axis) and what to
    draw in each."""
    plt = pyplot()
    panels, colors, series, cols = _facets(groups)
    rows = (len(panels) + cols - 1) // cols
    width = 8 if len(panels) == 1 else 6
    fig, axes = plt.subplots(
        rows, cols, figsize=(width * cols, height * rows), dpi=120, squeeze=False, sharey="row"
    )
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    return plt, fig, list(zip(axes.flat, panels.items(), strict=False)), colors, series


def _finish_curves(plt, fig, title: str, path: Path) -> str:
    if len(fig.axes) > 1:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return title


# What a curve figure's band is (mdac.analysis.statistics.bootstrap_band), said on it.
BAND = "band: the 95% bootstrap CI of that mean over seeds"


def _note(text: str) -> str:
    """A curve figure's note under its title, in lines its width holds."""
    import textwrap

    return textwrap.fill(text, 90)


def _window(smooth: int, lengths) -> int:
    """The moving average's window as a figure may name it: never longer than its runs."""
    return max(1, min(smooth, max(lengths, default=1)))


def plot_curves(groups: dict, key: str, ylabel: str, path: Path, smooth: int, title: str) -> str:
    """Each condition's per-episode ``key``: every seed raw (light), and the mean over seeds
    of each seed's trailing ``smooth``-episode mean, with its band. Returns the figure's
    title, which says so."""
    plt, fig, panels, colors, series = _curve_axes(groups, 4.2)
    window = _window(smooth, [len(r.episodes[key]) for runs in groups.values() for r in runs])
    note = _note(
        f"light: each seed; line: the mean over seeds of its {window}-episode trailing mean; {BAND}"
    )
    for ax, (panel, conditions) in panels:
        for condition, runs in conditions.items():
            color = colors[condition]
            length = min(len(r.episodes[key]) for r in runs)
            raw = np.stack([r.episodes[key][:length] for r in runs])
            x = np.arange(1, length + 1)
            for row in raw:
                ax.plot(x, row, color=color, alpha=0.05, lw=0.5)
            mean, low, high = bootstrap_band(np.stack([moving_average(row, smooth) for row in raw]))
            ax.plot(x, mean, color=color, lw=1.8, label=f"{series[condition]} ({len(runs)} seeds)")
            ax.fill_between(x, low, high, color=color, alpha=0.15, lw=0)
        ax.set(xlabel="episode", ylabel=ylabel, title=panel or f"{title}\n{note}")
        ax.title.set_fontsize(9)
        ax.legend(loc="best", fontsize=7)
    return _finish_curves(plt, fig, f"{title}\n{note}", path)


def plot_success(groups: dict, path: Path, title: str, window: int = 5) -> str:
    """Each condition's greedy success rate at each evaluation: the mean over seeds of each
    seed's mean over its last ``window`` evaluations, with its band. Returns the figure's
    title, which says so."""
    plt, fig, panels, colors, series = _curve_axes(groups, 3.6)
    window = _window(
        window, [len(r.evals["episode"]) for rs in groups.values() for r in rs if r.evals]
    )
    note = _note(f"line: the mean over seeds of the mean of its last {window} evaluations; {BAND}")
    for ax, (panel, conditions) in panels:
        for condition, runs in conditions.items():
            runs = [r for r in runs if r.evals]
            if not runs:
                continue
            length = min(len(r.evals["episode"]) for r in runs)
            x = runs[0].evals["episode"][:length]
            curves = [moving_average(r.evals["success_rate"][:length], window) for r in runs]
            mean, low, high = bootstrap_band(np.stack(curves))
            color = colors[condition]
            ax.plot(x, mean, color=color, lw=1.5, label=series[condition])
            ax.fill_between(x, low, high, color=color, alpha=0.15, lw=0)
        ax.set(
            xlabel="episode",
            ylabel="greedy success rate",
            ylim=(-0.03, 1.03),
            title=panel or f"{title}\n{note}",
        )
        ax.title.set_fontsize(9)
        ax.legend(loc="best", fontsize=7)
    return _finish_curves(plt, fig, f"{title}\n{note}", path)


def _panel_title(text: str) -> str:
    import textwrap

    return textwrap.fill(text, 48)


def _panels(n: int, width: float, height: float):
    plt = pyplot()
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(
        rows, cols, figsize=(width * cols, height * rows), dpi=110, squeeze=False
    )
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return plt, fig, list(axes.flat[:n])


def plot_routes(groups: dict, path: Path, title: str):
    names = condition_names(groups)
    plt, fig, axes = _panels(len(groups), 3.6, 3.8)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        draw_maze(plt, ax, runs[0].layout)
        for k, r in enumerate(sorted(runs, key=lambda r: r.seed)):
            if r.greedy is None:
                continue
            ok = r.final_greedy_success
            label = f"seed {r.seed}" + ("" if ok else " (fails)")
            ax.plot(
                r.greedy["x"],
                r.greedy["y"],
                color=f"C{k}",
                lw=1.2,
                ls="-" if ok else ":",
                label=label,
            )
        ax.set_title(_panel_title(names[condition]), fontsize=8)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, loc="lower right")
    fig.suptitle(f"{title}: final greedy route of each seed", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def draw_maze(plt, ax, layout) -> None:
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

    names = condition_names(groups)
    plt, fig, axes = _panels(len(groups), 3.8, 3.8)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        v0 = condition[2]
        draw_maze(plt, ax, runs[0].layout)
        for cx, cy in (runs[0].layout.turns or {}).get("tightest", []):
            ax.add_patch(
                plt.Circle((cx, cy), CORNER_RADIUS, fill=False, ls="--", lw=0.7, color="grey")
            )
        norm = plt.Normalize(0.4 * v0, 1.4 * v0)
        shown = 0
        for r in runs:
            if r.greedy is None or not r.final_greedy_success:
                continue
            xy = np.column_stack([r.greedy["x"], r.greedy["y"]])
            lines = LineCollection(
                np.stack([xy[:-1], xy[1:]], 1), cmap="plasma", norm=norm, lw=1.6, alpha=0.8
            )
            lines.set_array(r.greedy["speed"][1:])  # segment t is driven at step t's speed
            ax.add_collection(lines)
            shown += 1
        fig.colorbar(
            plt.cm.ScalarMappable(norm=norm, cmap="plasma"), ax=ax, shrink=0.7, label="speed"
        )
        ax.set_title(_panel_title(f"{names[condition]}: {shown}/{len(runs)} seeds"), fontsize=8)
    fig.suptitle(f"{title}: successful final greedy routes, coloured by speed", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_speeds(groups: dict, path: Path, title: str):
    names = condition_names(groups)
    plt, fig, axes = _panels(len(groups), 3.8, 2.6)
    for ax, (condition, runs) in zip(axes, groups.items(), strict=True):
        for k, r in enumerate(sorted(runs, key=lambda r: r.seed)):
            if r.greedy is not None:
                ax.plot(
                    r.greedy["step"][1:],
                    r.greedy["speed"][1:],
                    color=f"C{k}",
                    lw=1,
                    label=f"seed {r.seed}",
                )
        ax.axhline(condition[2], color="grey", lw=0.8, ls="--")
        ax.set(xlabel="step", ylabel="speed")
        ax.set_title(_panel_title(names[condition]), fontsize=8)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6)
    fig.suptitle(f"{title}: speed per step of the final greedy episode", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
