"""The end-of-run validation a recipe search reads its objective from (docs/tuning.md):
each seed's greedy figures on validation levels and mazes, never on the test levels."""

from __future__ import annotations

import json

import pytest
import torch
from drivers import reactive_steer
from jobs import train_job

from mdac.config import ConfigError, make_config
from mdac.training.builders import make_layout
from mdac.training.validation import job_validation, validate, validation_envs


def _reactive_then_straight(td):
    """Seed 0's robots (the first half of the batch) steer by their rays, seed 1's straight
    ahead (into the first wall)."""
    obs = td["observation"].numpy()
    half = obs.shape[0] // 2
    steer = [reactive_steer(o) if i < half else 0.0 for i, o in enumerate(obs)]
    td["steer"] = torch.tensor(steer, dtype=torch.float32).unsqueeze(-1)
    return td


def test_each_seed_is_validated_on_its_own_robots_and_the_objective_averages_the_worlds():
    config = make_config(
        "method=ddpg",
        "speed=20",  # slow enough for the reactive driver to arrive everywhere
        "seeds=2",
        "validation.levels=6",
        "validation.mazes=[maze1,maze2]",
        "validation.speed_weight=0.5",
    ).check()
    envs = validation_envs(config, make_layout(config), obs_dim=25)
    assert list(envs) == ["levels", "maze1", "maze2"]
    assert envs["levels"].levels.split == "validation"
    per_seed = validate(_reactive_then_straight, envs, config, range(2), stack=2)
    run = job_validation(per_seed)
    arrived, crashed = per_seed
    for world in envs:
        assert arrived[world]["success_rate"] == 1.0 and crashed[world]["success_rate"] == 0.0
        assert arrived[world]["arrival_speed"] == 1.0  # every episode arrived at v0 = 20
        assert crashed[world]["arrival_speed"] == 0.0  # a crash earns no speed
        assert run[world]["success_rate"] == 0.5
    assert arrived["levels"]["seeds"] == [2_000_000, 2_000_006]  # never a test level
    assert arrived["levels"]["episodes"] == 6 and arrived["maze1"]["episodes"] == 1
    assert arrived["objective"] == 1.0 + 0.5 * 1.0 and crashed["objective"] == 0.0
    assert run["objective"] == 0.75


def test_each_member_of_a_group_is_validated_at_its_own_speed():
    """Two members at v0 = 20 and 25, both steering by their rays at their fixed speed:
    each one's arrival speed is its success x its mean speed over its own v0 (1 where it
    arrives everywhere), not over the first member's."""
    members = [
        make_config("method=ddpg", f"speed={v}", "seed=" + str(k), "validation.mazes=[maze1]")
        for k, v in enumerate((20, 25))
    ]
    envs = validation_envs(members, make_layout(members[0]), obs_dim=25)

    def reactive(td):
        steer = [reactive_steer(o) for o in td["observation"].numpy()]
        td["steer"] = torch.tensor(steer, dtype=torch.float32).unsqueeze(-1)
        return td

    slow, fast = validate(reactive, envs, members[0], range(2), stack=2)
    for block in (slow, fast):
        assert block["maze1"]["success_rate"] == 1.0
        assert block["maze1"]["arrival_speed"] == pytest.approx(1.0)
    assert fast["maze1"]["mean_speed"] == pytest.approx(25.0)


def test_a_run_validates_each_seed_as_the_evaluation_command_would_and_records_it(tmp_path):
    from mdac.analysis.rollouts import evaluate_levels, load_run, zero_shot_env
    from mdac.training.greedy import greedy_summary

    summary = train_job(
        tmp_path,
        "maze=corridor",
        "maze.levels=5",
        "seeds=2",
        "train.episodes=3",
        "validation.levels=4",
        "validation.mazes=[maze1]",
    )
    assert set(summary["validation"]) == {"objective", "levels", "maze1"}
    objectives = []
    for i in range(2):
        saved = json.loads((tmp_path / f"seed{i}" / "summary.json").read_text())
        mine = saved["validation"]
        assert mine == summary["per_seed"][i]["validation"]
        objectives.append(mine["objective"])
        # The seed's checkpointed policy, one seed alone, through mdac.evaluate's code.
        settings, policy, env, _ = load_run(tmp_path / f"seed{i}")
        levels = evaluate_levels(settings, policy, env.levels, "validation", 4)
        maze1 = greedy_summary(policy, zero_shot_env(settings, env, "maze1"), 1)
        for name, alone in (("levels", levels), ("maze1", maze1)):
            assert mine[name]["success_rate"] == alone["success_rate"]
            assert mine[name]["mean_steps"] == alone["mean_steps"]
            assert mine[name]["mean_speed"] == pytest.approx(alone["mean_speed"], rel=1e-6)
        assert mine["levels"]["seeds"] == levels["levels"] == [2_000_000, 2_000_004]
    assert summary["validation"]["objective"] == pytest.approx(sum(objectives) / 2)
    plain = train_job(tmp_path / "plain", "train.episodes=2")
    assert "validation" not in plain  # a run that asks for none records none


def test_validation_settings_are_refused_by_key_before_anything_is_written(tmp_path):
    for override, message in (
        ("validation.levels=-1", "validation.levels must be >= 0"),
        ("validation.mazes=[maze7]", "validation.mazes: 'maze7' is neither a maze"),
        ("validation.speed_weight=-0.5", "validation.speed_weight must be"),
    ):
        with pytest.raises(ConfigError, match=message):
            train_job(tmp_path / "refused", override)
        assert not (tmp_path / "refused").exists()
    with pytest.raises(ValueError, match="validation on maze3.*has width 29.*expects 25"):
        train_job(tmp_path / "wide", "maze=corridor", "maze.levels=3", "validation.mazes=[maze3]")
    assert not (tmp_path / "wide" / "config.yaml").exists()  # refused before the run began
