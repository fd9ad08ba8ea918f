"""Runs trained by earlier code stay usable: a run directory written by 7407ec7 (the last
commit before the package was laid out by concept; tests/data/run_7407ec7_<path>, made by
``python train.py`` of that commit with the overrides in its .hydra/overrides.yaml)
evaluates, and resumes on today's code exactly as a run of today's code would have gone on."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from jobs import recorded_overrides, rows, train_job

from mdac.analysis.rollouts import load_run

DATA = Path(__file__).parent / "data"


@pytest.mark.parametrize("path", ["stacked", "reference"])
def test_a_run_of_an_earlier_release_resumes_as_todays_code_would_have_gone_on(tmp_path, path):
    old = DATA / f"run_7407ec7_{path}"
    resumed, fresh = tmp_path / "resumed", tmp_path / "fresh"
    shutil.copytree(old, resumed)
    more = recorded_overrides(old, "train.episodes")
    train_job(resumed, *more, "train.episodes=5", "resume=true")
    train_job(fresh, *more, "train.episodes=5")
    for name in ("episodes.csv", "eval.csv"):
        kept = rows(resumed / name)
        assert kept[:3] == rows(old / name)  # the old episodes are the run's, untouched
        assert kept == rows(fresh / name)  # ... and it went on exactly as today's code does
    assert len(kept) == 5


@pytest.mark.parametrize("path", ["stacked", "reference"])
def test_a_run_of_an_earlier_release_evaluates_in_the_world_it_recorded(path):
    settings, policy, env, counters = load_run(DATA / f"run_7407ec7_{path}")
    assert counters.episodes == 3 and settings.method.name == "mdac"
    assert settings.train.stacked == (path == "stacked")
    assert env.layout.settings.max_turn_deg == 5.0
