"""Shared fixtures: layout files written to a temporary directory, one short run of each
method for the tests that only read a run's records; torch on one thread."""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest
import yaml

# One torch thread, here and in the processes the tests start (they inherit the variable):
# the tests' networks and batches are far below what a second thread speeds up (a 1000-frame
# mdac run: 7 s with one or two on an idle 2-core machine), but beside other work every
# parallel region of a two-thread process waits for a second free core (a short mdac run:
# 36 s with 2 threads, 5.5 s with 1). The runs' records come out the same either way.
# OMP_NUM_THREADS=2 python -m pytest runs the tests on two.
os.environ.setdefault("OMP_NUM_THREADS", "1")
import torch  # noqa: E402  (after the variable: torch reads it when first imported)

torch.set_num_threads(int(os.environ["OMP_NUM_THREADS"]))

MAZE1 = Path(__file__).resolve().parents[1] / "envs" / "layouts" / "maze1.yaml"


@pytest.fixture
def write_layout(tmp_path):
    """Write a layout YAML (maze1's walls, start, target and settings, read from its shipped
    file, so no test re-types its coordinates) with fields replaced, and return its path. A
    field is YAML text (``start="[40, 40, 90]"``), None leaves the key out."""
    shipped = yaml.safe_load(MAZE1.read_text())

    def write(name: str = "custom", **fields) -> str:
        base = {
            key: yaml.safe_dump(
                shipped[key], default_flow_style=True, sort_keys=False, width=math.inf
            ).strip()
            for key in ("walls", "start", "target", "settings")
        }
        base.update(fields)
        text = "\n".join(f"{k}: {v}" for k, v in base.items() if v is not None) + "\n"
        path = tmp_path / f"{name}.yaml"
        path.write_text(text)
        return str(path)

    return write


@pytest.fixture(scope="session")
def method_run(tmp_path_factory):
    """``method_run(m)``: the run directory of ``train.py method=<m> train.frames=1000
    eval.interval=5`` (train.py's job, in this process), trained once per session on first
    use. Only for tests that read its records; a test that writes to a run makes its own."""
    from jobs import train_job

    runs: dict[str, Path] = {}

    def run(method: str) -> Path:
        if method not in runs:
            run_dir = tmp_path_factory.mktemp(f"{method}_run")
            train_job(run_dir, f"method={method}", "train.frames=1000", "eval.interval=5")
            runs[method] = run_dir
        return runs[method]

    return run
