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


@pytest.mark.parametrize("old_first", [True, False])
def test_jobs_checkpointed_before_and_after_the_noise_counted_steps_resume_as_one_group(old_first):
    """A group whose jobs' checkpoints were written by two releases, one from before the
    exploration state held each seed's steps (noise.anneal_frames): the old job's steps are
    0 (its noise annealed in episodes), the new job's its own, whichever job comes first."""
    from configs import config

    from mdac.agents import make_agent
    from mdac.agents.seed_slices import concat_seeds

    members = [config("method=mdac", "seed=0"), config("method=mdac", "seed=1")]
    jobs = [make_agent(c, 25) for c in members]
    jobs[0].anneal(0, 40)
    jobs[1].anneal(0, 70)
    new, old = (job.state_dict() for job in jobs)
    old["exploration"] = {k: v for k, v in old["exploration"].items() if k != "frames"}
    group = make_agent(members if not old_first else members[::-1], 25)
    states = [old, new] if old_first else [new, old]
    group.load_state_dict(concat_seeds([group.upgraded(s) for s in states], [1, 1]))
    assert group.exploration.frames == ([0, 40] if old_first else [40, 0])
    assert group.exploration.episodes == [1, 1]
