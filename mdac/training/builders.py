"""The builders of a run's parts from its typed config: its world, its env, where each
seed's records go. (The agent's builder, the one place that picks the update path, is
``mdac.agents.make_agent``.)"""

from __future__ import annotations

from pathlib import Path

from envs import MazeEnv
from envs.layout import MazeLayout, resolve_layout
from mdac.config import RunConfig
from mdac.methods import get_method


def make_layout(config: RunConfig) -> MazeLayout:
    """The world of a run: the maze's layout with the run's speed and setting overrides."""
    return resolve_layout(config.maze.layout, config.speed, overrides_key="maze.settings",
                          **config.maze.settings)  # fmt: skip


def make_env(config: RunConfig, batch: int | None = None, layout: MazeLayout | None = None):
    """The training env: ``num_envs`` robots per seed, seed after seed (or ``batch`` robots),
    in ``layout`` (already resolved, e.g. the world a run stored) or the config's world."""
    return MazeEnv(
        layout or make_layout(config),
        batch_size=[batch or config.train.num_envs * config.seeds],
        speed_control=get_method(config.method).speed_control,
        device=config.device,
        compile_physics=config.train.compile_physics,
        target_in_obs=config.obs.target,
        progress=any(config.reward.weights().values()),  # a module is rewarded for it
    )


def seed_dirs(config: RunConfig, run_dir: Path) -> list[Path]:
    """Where each seed's CSVs go: the run directory itself for one seed, else ``seed<k>/``."""
    run_dir = Path(run_dir)
    return [run_dir] if config.seeds == 1 else [run_dir / f"seed{k}" for k in config.seed_list]
