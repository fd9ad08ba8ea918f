"""The experiment presets through Hydra's parallel and cluster launchers (slow: several
processes each). Needs the `sweeps` extra: pip install -e ".[dev,sweeps]"."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TINY = [
    "+experiment=maze1_methods",
    "seeds=2",
    "train.episodes=3",
    "eval.interval=3",
    "threads=1",
    "train.progress=false",
    "train.compile_update=false",
    "train.compile_physics=false",
]


def sweep(tmp_path, *launcher):
    cmd = [sys.executable, "train.py", "-m", *TINY, *launcher, f"hydra.sweep.dir={tmp_path}"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    summaries = sorted(tmp_path.glob("maze1/*/v0_*/seeds0-1/summary.json"))
    assert [p.parent.parent.parent.name + "/" + p.parent.parent.name for p in summaries] == [
        "double_ddpg/v0_40",
        "double_ddpg/v0_60",
        "mdac/v0_40",
        "mdac/v0_60",
    ]
    for path in summaries:
        assert json.loads(path.read_text())["seeds"] == [0, 1]
    return done


def installed(module: str) -> bool:
    """``find_spec`` of a dotted name imports its parents, and raises when a parent package
    (here ``hydra_plugins``, absent until a plugin is installed) is missing."""
    try:
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


def needs(module: str, extra: str = "sweeps"):
    return pytest.mark.skipif(
        not installed(module), reason=f"needs {module}: pip install -e '.[{extra}]'"
    )


@pytest.mark.parametrize("name", ["hydra_plugins.no_such_launcher", "no_such_package.sub"])
def test_an_absent_optional_package_is_reported_not_raised(name):
    assert installed(name) is False


@pytest.mark.slow
@needs("hydra_plugins.hydra_joblib_launcher")
def test_experiment_runs_in_parallel_with_the_joblib_launcher(tmp_path):
    sweep(tmp_path, "hydra/launcher=joblib", "hydra.launcher.n_jobs=2")


@pytest.mark.slow
@needs("hydra_plugins.hydra_submitit_launcher")
def test_experiment_runs_through_submitit_like_on_a_cluster(tmp_path):
    """submitit's local executor: the code path of submitit_slurm, without a SLURM."""
    sweep(
        tmp_path,
        "hydra/launcher=submitit_local",
        "hydra.launcher.timeout_min=15",
        "hydra.launcher.cpus_per_task=1",
    )
    assert list(tmp_path.glob(".submitit/*/*_log.out"))  # submitit's own per-job logs


@pytest.mark.slow
@needs("hydra_plugins.hydra_ray_launcher", extra="ray")
def test_experiment_runs_on_a_local_ray_instance(tmp_path):
    """Ray on loopback: the launcher starts a local Ray (no cluster address) and runs each
    job as a Ray task; a real cluster is `hydra.launcher.ray.init.address=<head>:6379`."""
    sweep(
        tmp_path,
        "hydra/launcher=ray",
        "+hydra.launcher.ray.init.num_cpus=2",
        "+hydra.launcher.ray.init.include_dashboard=false",
    )
