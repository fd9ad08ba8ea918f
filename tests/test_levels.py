"""Generated levels: the corridor family, level sets split by seed, one maze per
robot in the batched env, training on levels and evaluating on held-out ones."""

from __future__ import annotations

import hashlib
import json
import math
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest
import torch
from drivers import reactive_steer
from gymnasium.utils.env_checker import check_env
from jobs import train_job
from torchrl.envs.utils import check_env_specs

from envs import MazeEnv
from envs.generation import (
    CorridorFamily,
    generate_corridor,
    sensing_radius,
    turn_radius_bound,
)
from envs.layout import (
    LayoutError,
    _check_crossings,
    layout_digest,
    layout_to_dict,
    parse_layout,
)
from envs.levels import INFINITE, TEST_START, VALIDATION_START, LevelSet
from envs.robot import DT, RAY_RANGE, SPEED_RATE_MIN
from mdac.config import ConfigError
from mdac.evaluate import main as evaluate_main

REPO = Path(__file__).resolve().parents[1]
FAMILY = CorridorFamily()
V0 = FAMILY.settings["v0"]
MAX_TURN = math.radians(FAMILY.settings["max_turn_deg"])
# Levels 0-3, the first two with a block (6, 9) and the first test level of the default
# family, as generated when the family was made: the same on every machine. A change to how
# levels are made changes them: then bump envs.generation.GENERATOR_VERSION (runs record it).
DIGESTS = {
    0: "39649fdcf6373f3d",
    1: "25f0f392e4a9c54a",
    2: "d969e37d62eebad4",
    3: "b7219c786b0a1b75",
    6: "d514f8d6c9530cc7",
    9: "e968c9a0fc73cc43",
    1_000_000: "8ebd0b558032a1a8",
}
GENERATOR_VERSION_OF_THESE_DIGESTS = 1
# A fixed-action rollout of each paper maze with every measurement on, on the commit before
# levels existed (542364c): a single-maze env steps bitwise as it did.
SINGLE_MAZE_ROLLOUTS = {
    "maze1": "577a7cb8ed4ee727",
    "maze2": "1880bd68f7fb6d39",
    "maze3": "d1329a8b3b11f60c",
}


# -- the family ------------------------------------------------------------------------------


def test_a_level_is_the_same_layout_whenever_and_wherever_it_is_generated():
    from envs.generation import GENERATOR_VERSION

    assert GENERATOR_VERSION == GENERATOR_VERSION_OF_THESE_DIGESTS
    assert any(f["kind"] == "block" for f in FAMILY.generate(6).generated["features"])
    for seed, digest in DIGESTS.items():
        first, again = generate_corridor(FAMILY, seed), generate_corridor(FAMILY, seed)
        assert layout_to_dict(first) == layout_to_dict(again)
        assert layout_digest(first) == digest


def test_generate_mazes_writes_the_same_files_each_time(tmp_path):
    sys.path.insert(0, str(REPO / "scripts"))
    from generate_mazes import main

    for out in ("a", "b"):
        main(["--family", "corridor", "--seeds", "0", "1", "2", "3", "--out", str(tmp_path / out)])
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == [
        "corridor-0.yaml",
        "corridor-1.yaml",
        "corridor-2.yaml",
        "corridor-3.yaml",
        "sheet.png",
    ]
    for name in names:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    env = MazeEnv(tmp_path / "a" / "corridor-2.yaml")  # a level file loads like any layout
    assert layout_digest(env.layout) == DIGESTS[2]


def test_two_hundred_levels_meet_every_guarantee():
    slowest_radius = SPEED_RATE_MIN * V0 * DT / MAX_TURN
    sensing_limited = 0
    for seed in [*range(150), *range(TEST_START, TEST_START + 50)]:
        level = FAMILY.generate(seed)
        again = parse_layout(layout_to_dict(level), source=f"level {seed}")  # every layout check
        assert layout_digest(again) == layout_digest(level)
        points = np.concatenate(level.walls)
        assert points.min() >= FAMILY.margin and points.max() <= FAMILY.world_size - FAMILY.margin
        _check_crossings(level)  # no self-overlap (raises)
        features = level.generated["features"]
        assert any(f["kind"] == "turn" for f in features)
        for f in features:  # passable at the slowest speed, by each feature's geometry
            assert f["radius_bound"] >= slowest_radius
            assert f["speed_bound"] >= SPEED_RATE_MIN * V0
            if f["kind"] == "turn":  # the stored bounds are the formulas'
                assert f["radius_bound"] <= turn_radius_bound(f["angle_deg"], f["width"]) + 0.01
                sensing = sensing_radius(f["angle_deg"], RAY_RANGE) * MAX_TURN / DT
                assert f["sensing_speed"] == pytest.approx(sensing, abs=0.01)
        sensing_limited += any(f["kind"] == "turn" and f["sensing_speed"] < V0 for f in features)
    assert sensing_limited >= 0.6 * 200  # most levels have a turn a reacting robot misses at v0


def test_the_turn_bounds_are_the_world_notes_right_angle_figures():
    assert turn_radius_bound(90, 40) == pytest.approx(78.28, abs=0.01)  # maze1's road
    assert turn_radius_bound(-90, 35) == pytest.approx(61.21, abs=0.01)  # maze2's upper left
    assert sensing_radius(90, RAY_RANGE) == pytest.approx(40.0)  # 50 - 10
    assert sensing_radius(90, RAY_RANGE) * MAX_TURN / DT == pytest.approx(34.9, abs=0.01)


@pytest.mark.slow  # ~5 s: the same figures as scripts/family_stats.py, on fewer levels
def test_a_robot_reacting_to_its_rays_finishes_block_free_levels_slowly_but_not_at_v0():
    finished = {V0 * SPEED_RATE_MIN: 0, V0: 0}
    levels = [
        s
        for s in range(24)
        if all(f["kind"] == "turn" for f in FAMILY.generate(s).generated["features"])
    ]
    for speed in finished:
        for seed in levels:
            env = MazeEnv(FAMILY.generate(seed), speed=speed)
            td = env.reset()
            while not td["done"]:
                td["steer"] = torch.tensor([reactive_steer(td["observation"].numpy())])
                td = env.step(td)["next"]
            finished[speed] += bool(td["success"])
    assert finished[V0 * SPEED_RATE_MIN] == len(levels)
    assert finished[V0] <= len(levels) // 2


def test_a_level_sets_digest_is_the_one_its_runs_recorded_before_the_generator_had_a_version():
    """Runs of eedc91c (the generalization sweep's first jobs) recorded this digest for their
    world, 100 training levels at v0 30: they still resume and evaluate."""
    assert LevelSet.train(FAMILY, 100).with_overrides(30.0).record()["digest"] == "ad0e52ecc16324e4"


def test_bad_family_parameters_are_refused_by_name():
    for raw, message in (
        ({"widht": [40, 50]}, "unknown parameter.*'widht'"),
        ({"width": [15, 30]}, "width 15 leaves no room"),
        ({"turns": 3}, r"turns must be \[low, high\], two whole numbers"),
        ({"turns": [1.5, 3]}, r"turns must be \[low, high\], two whole numbers"),
        ({"obstacle_rate": "often"}, "obstacle_rate must be a number"),
        ({"settings": {"v0": 0}}, r"settings.v0 must be > 0"),
        ({"settings": {"vee0": 40}}, r"unknown maze setting\(s\) \['vee0'\]"),
    ):
        with pytest.raises(LayoutError, match=message):
            CorridorFamily.from_dict(raw)
    with pytest.raises(LayoutError, match="no drivable level.*none is passable"):
        CorridorFamily.from_dict({"straight": [600, 700]}).generate(0)
    with pytest.raises(LayoutError, match="levels='200': expected a number of levels"):
        LevelSet.train(FAMILY, "200")
    with pytest.raises(TypeError, match="levels='200'"):
        gymnasium.make("mdac/Corridor-v0", levels="200")


# -- level sets ------------------------------------------------------------------------------


def test_training_and_test_levels_are_disjoint_and_resets_draw_from_their_own_set():
    streams, episodes = torch.arange(64).repeat(50), torch.arange(50).repeat_interleave(64)
    train = LevelSet.train(FAMILY, 1000).draw(streams, episodes)
    infinite = LevelSet.train(FAMILY, INFINITE).draw(streams, episodes)
    test = LevelSet.test(FAMILY, 100).draw(streams, episodes)
    assert int(train.min()) >= 0 and int(train.max()) < 1000
    assert int(infinite.max()) < TEST_START and len(set(infinite.tolist())) > 0.99 * 3200
    assert set(test.tolist()) <= set(range(TEST_START, TEST_START + 100))
    assert len(set(train.tolist())) > 900  # the draws cover the set

    env = MazeEnv(LevelSet.train(FAMILY, 5), batch_size=[6])
    seen = set(env.level.tolist())
    td = env.reset()
    for _ in range(150):  # straight ahead: every robot collides and redraws, again and again
        td["steer"] = torch.zeros(6, 1)
        td, td_root = env.step_and_maybe_reset(td)
        seen |= set(env.level.tolist())
        td = td_root
    assert seen == set(range(5))


def test_validation_levels_are_neither_training_nor_test_levels():
    """A search measures its trials on the validation levels: no training set (infinite
    included) and no test set may hold one of them, so the test levels stay unseen by the
    search and the validation levels unseen by training."""
    validation = LevelSet.validation(FAMILY, 100)
    assert validation.split == "validation" and validation.seeds == range(2_000_000, 2_000_100)
    assert VALIDATION_START == 2 * TEST_START
    train, infinite = LevelSet.train(FAMILY, TEST_START), LevelSet.train(FAMILY, INFINITE)
    widest_test = LevelSet.test(FAMILY, VALIDATION_START - TEST_START)
    assert (train.split, infinite.split, widest_test.split) == ("train", "train", "test")
    for seed in (VALIDATION_START, VALIDATION_START + 99):
        assert not train.contains(seed) and not infinite.contains(seed)
        assert not widest_test.contains(seed) and validation.contains(seed)
    assert max(widest_test.seeds) < VALIDATION_START <= min(validation.seeds)
    with pytest.raises(LayoutError, match="straddle the validation range's start 2000000"):
        LevelSet.test(FAMILY, VALIDATION_START - TEST_START + 1)
    # An infinite set's draw is ``hash % TEST_START``: below the test (and validation) seeds
    # for every stream and episode, the largest a run can reach included.
    streams = torch.tensor([0, 1, 7, 2**20, 2**31 - 2, 2**40]).repeat_interleave(2000)
    episodes = torch.arange(2000).repeat(6) * 7_777
    drawn = infinite.draw(streams, episodes)
    assert int(drawn.min()) >= 0 and int(drawn.max()) < TEST_START
    assert len(set(drawn.tolist())) > 0.99 * len(drawn)  # spread over the training seeds
    fixed = validation.replace(draw_mode="fixed").draw(torch.arange(250), torch.zeros(250))
    assert set(fixed.tolist()) == set(validation.seeds)  # robot i plays level i, cyclically


def test_a_robot_plays_the_same_levels_alone_as_beside_others():
    family_set = LevelSet.train(FAMILY, 50)
    together = MazeEnv(family_set, batch_size=[4], level_streams=[0, 1, 2, 3])
    alone = MazeEnv(family_set, batch_size=[1], level_streams=[2])
    others = torch.tensor([[1], [1], [0], [1]])  # robot 2's neighbours end episodes too
    for _ in range(5):
        together.reset(together.reset().set("_reset", others.bool()))
        alone.reset()
    assert int(together.level[2]) == int(alone.level[0])


def _rollout(env: MazeEnv, steps: int, seed: int = 0):
    """(observation, reward, done, progress) of every step under fixed random actions."""
    g = torch.Generator().manual_seed(seed)
    n = env.batch_size.numel()
    td, out = env.reset(), []
    for _ in range(steps):
        td["steer"] = torch.rand(n, 1, generator=g) * 2 - 1
        td["speed_cmd"] = torch.rand(n, 1, generator=g) * 2 - 1
        td["speed_on"] = torch.rand(n, 1, generator=g) < 0.5
        td, root = env.step_and_maybe_reset(td)
        nxt = td["next"]
        out.append(
            torch.cat(
                [
                    nxt["observation"],
                    nxt["reward"],
                    nxt["done"].float(),
                    nxt["progress"],
                    nxt["pose"],
                ],
                -1,
            )
        )
        td = root
    return torch.stack(out)  # (T, B, k)


@pytest.mark.parametrize("compiled", [False, pytest.param(True, marks=pytest.mark.slow)])
def test_robots_in_their_own_levels_step_bitwise_like_one_env_per_level(compiled):
    """Eager, bitwise; compiled (``torch.compile`` may fuse float operations differently from
    eager, for one maze as for many), to float32 rounding with the same episode ends."""
    levels = LevelSet.train(FAMILY, 6, draw_mode="fixed")  # robot i keeps level i
    kw = dict(speed_control=True, progress=True, target_in_obs=True)
    batched = MazeEnv(levels, batch_size=[6], compile_physics=compiled, **kw)
    many = _rollout(batched, 300)
    g = torch.Generator().manual_seed(0)
    singles = [MazeEnv(levels.layout(i), batch_size=[1], **kw) for i in range(6)]
    tds = [env.reset() for env in singles]
    for t in range(300):
        actions = (
            torch.rand(6, 1, generator=g) * 2 - 1,
            torch.rand(6, 1, generator=g) * 2 - 1,
            torch.rand(6, 1, generator=g) < 0.5,
        )
        for i, env in enumerate(singles):
            td = tds[i]
            td["steer"], td["speed_cmd"], td["speed_on"] = (a[i : i + 1] for a in actions)
            td, tds[i] = env.step_and_maybe_reset(td)
            nxt = td["next"]
            row = torch.cat(
                [
                    nxt["observation"],
                    nxt["reward"],
                    nxt["done"].float(),
                    nxt["progress"],
                    nxt["pose"],
                ],
                -1,
            )[0]
            if compiled:
                torch.testing.assert_close(row, many[t, i], atol=1e-3, rtol=1e-5)
                done = row.shape[-1] - 5  # the done flag's column
                assert row[done] == many[t, i, done], (t, i)
            else:
                assert torch.equal(row, many[t, i]), (t, i)


def test_a_single_maze_env_steps_bitwise_as_before_levels_existed():
    for maze, digest in SINGLE_MAZE_ROLLOUTS.items():
        g = torch.Generator().manual_seed(7)
        env = MazeEnv(maze, batch_size=[8], speed_control=True, progress=True, target_in_obs=True)
        td, h = env.reset(), hashlib.sha256()
        for _ in range(400):
            td["steer"] = torch.rand(8, 1, generator=g) * 2 - 1
            td["speed_cmd"] = torch.rand(8, 1, generator=g) * 2 - 1
            td["speed_on"] = torch.rand(8, 1, generator=g) < 0.5
            td, root = env.step_and_maybe_reset(td)
            for k in ("observation", "pose", "speed", "reward", "done", "progress"):
                h.update(td["next", k].numpy().tobytes())
            td = root
        assert h.hexdigest()[:16] == digest, maze


def test_the_level_env_passes_torchrl_and_gymnasium_checks():
    check_env_specs(MazeEnv(LevelSet.train(FAMILY, 10), batch_size=[3], speed_control=True))
    env = gymnasium.make("mdac/Corridor-v0", levels=10)
    check_env(env.unwrapped, skip_render_check=True)
    _, info = env.reset(seed=1, options={"level": 7})
    assert info["level"] == 7
    levels = {env.reset()[1]["level"] for _ in range(40)}
    assert levels <= set(range(10)) and len(levels) > 5
    with pytest.raises(ValueError, match=r"options\['level'\]=12: not a level of this set"):
        env.reset(options={"level": 12})
    test = gymnasium.make("mdac/Corridor-v0", levels=5, split="test")
    assert test.reset(seed=0)[1]["level"] in range(TEST_START, TEST_START + 5)


# -- training and evaluating on levels --------------------------------------------------------


def test_training_on_five_levels_then_evaluating_on_held_out_ones(tmp_path, capsys):
    run = tmp_path / "run"
    summary = train_job(
        run, "maze=corridor", "maze.levels=5", "method=mdac", "train.episodes=4", "eval.interval=2"
    )
    assert summary["episodes"] == 4 and summary["world"]["name"] == "corridor"
    world = json.loads((run / "summary.json").read_text())["world"]
    assert world["digest"] == summary["world"]["digest"]
    report = evaluate_main([str(run), "--levels", "train", "test", "--episodes", "3"])
    assert report["train"]["levels"] == [0, 3] and report["test"]["levels"] == [
        TEST_START,
        TEST_START + 3,
    ]
    assert [e["level"] for e in report["test"]["per_level"]] == [TEST_START + k for k in range(3)]
    assert report["gap"]["success_rate"] == (
        report["train"]["success_rate"] - report["test"]["success_rate"]
    )
    saved = json.loads((run / "eval" / "levels-train-test" / "report.json").read_text())
    assert saved["test"] == report["test"]
    assert (run / "eval" / "levels-train-test" / "test_route.png").exists()
    zero_shot = evaluate_main([str(run), "--maze", "maze1"])
    assert zero_shot["world"]["name"] == "maze1" and zero_shot["world"]["settings"]["v0"] == V0
    # each world its own folder: the zero-shot report did not overwrite the levels' one
    assert (
        json.loads((run / "eval" / "maze1" / "report.json").read_text())["world"]["name"] == "maze1"
    )
    assert json.loads((run / "eval" / "levels-train-test" / "report.json").read_text()) == saved
    assert "on maze1" in capsys.readouterr().out
    from mdac.export.exporter import main as export_main

    export_main([str(run), "--out", str(tmp_path / "policy.pt2")])  # its contract: the levels
    contract = json.loads((tmp_path / "policy.json").read_text())
    assert contract["world"]["digest"] == summary["world"]["digest"]
    assert contract["world"]["levels"]["levels"] == {"start": 0, "count": 5}
    gym_kwargs = contract["gymnasium"]["kwargs"]
    assert contract["gymnasium"]["id"] == "mdac/Corridor-v0" and gym_kwargs["levels"] == 5
    env = gymnasium.make(contract["gymnasium"]["id"], **gym_kwargs)  # the run's own levels
    assert env.unwrapped.levels.record()["digest"] == summary["world"]["digest"]


def test_a_resumed_level_run_plays_the_levels_it_would_have_played(tmp_path):
    args = ("maze=corridor", "maze.levels=20", "method=ddpg", "checkpoint.interval=3")
    straight = train_job(tmp_path / "straight", *args, "train.episodes=6")
    train_job(tmp_path / "stopped", *args, "train.episodes=3")
    resumed = train_job(tmp_path / "stopped", *args, "train.episodes=6", "resume=true")
    for name in ("episodes.csv", "eval.csv"):
        assert (tmp_path / "straight" / name).read_text() == (
            tmp_path / "stopped" / name
        ).read_text()
    assert straight["final_greedy"] == resumed["final_greedy"]


def test_a_run_refuses_to_resume_on_other_levels_or_under_a_changed_generator(
    tmp_path, monkeypatch, capsys
):
    import envs.levels

    args = ("maze=corridor", "method=ddpg", "train.episodes=2")
    train_job(tmp_path / "run", *args, "maze.levels=5")
    with pytest.raises(ValueError, match=r"maze.levels: 5 -> 6"):
        train_job(tmp_path / "run", *args, "maze.levels=6", "resume=true")
    monkeypatch.setattr(envs.levels, "GENERATOR_VERSION", 2)  # levels made another way
    with pytest.raises(ValueError, match=r"different world.*generator_version: 1 -> 2"):
        train_job(tmp_path / "run", *args, "maze.levels=5", "train.episodes=4", "resume=true")
    with pytest.raises(SystemExit):
        evaluate_main([str(tmp_path / "run"), "--levels", "test", "--episodes", "2"])
    assert "a generator that has changed since" in capsys.readouterr().err


def test_level_options_are_checked_before_anything_is_written(tmp_path):
    for overrides, message in (
        (("maze.levels=0",), "maze.levels=0"),
        (("maze.levels=lots",), "maze.levels='lots'"),
        (("maze.layout=maze1",), "maze.layout='maze1' and maze.family='corridor'"),
        (("+maze.family_parameters.width=[5,10]",), "maze.family_parameters: corridor family"),
    ):
        with pytest.raises((ConfigError, LayoutError), match=message):
            train_job(tmp_path / "refused", "maze=corridor", *overrides)
        assert not (tmp_path / "refused").exists()


@pytest.mark.slow  # ~8 s: three jobs trained and reported four times
def test_the_report_tests_each_level_trained_seed_on_held_out_levels_and_rebuilds_from_kept_runs(
    tmp_path,
):
    from mdac.report import main as report_main

    sweep = tmp_path / "sweep"
    short = ("seeds=2", "train.episodes=3", "eval.interval=3")
    train_job(
        sweep / "corridor_levels4/mdac", "maze=corridor", "maze.levels=4", "+arm=mdac", *short
    )
    train_job(
        sweep / "corridor_levelsinfinite/ddpg",
        "maze=corridor",
        "maze.levels=infinite",
        "+arm=ddpg_30",
        *short,
    )
    train_job(sweep / "maze1/mdac", "maze=maze1", "+arm=mdac", *short)  # tested on levels too
    out = tmp_path / "report"
    result = report_main([str(sweep), "--out", str(out), "--test-levels", "3", "--keep-runs"])
    rows = result["generalization"]["rows"]
    assert sorted((r["arm"], str(r["levels"]), r["seed"]) for r in rows) == [
        ("ddpg at 30", "infinite", 0),
        ("ddpg at 30", "infinite", 1),
        ("mdac", "4", 0),
        ("mdac", "4", 1),
        ("mdac", "maze1", 0),
        ("mdac", "maze1", 1),
    ]
    for row in rows:  # each seed on its own training levels and the held-out ones
        saved = json.loads((sweep / _seed_dir(row) / "levels_eval.json").read_text())
        assert [e["level"] for e in saved["test"]["per_level"]] == [
            TEST_START + k for k in range(3)
        ]
        assert row["test_success"] == saved["test"]["success_rate"]
        if row["levels"] == "maze1":  # its own maze is its training success; maze2 zero-shot
            assert "per_level" not in saved["train"] and "maze1" not in saved
            assert row["train_success"] == saved["train"]["success_rate"]
            assert row["maze2_success"] == saved["maze2"]["success_rate"]
            assert math.isnan(row["maze1_success"])
        else:
            assert row["gap"] == row["train_success"] - row["test_success"]
            assert len(saved["train"]["per_level"]) == 3
    for name in (
        "generalization.csv",
        "generalization.md",
        "test_success_vs_levels.png",
        "routes_test_levels.png",
    ):
        assert (out / name).exists(), name
    saved_maze2 = json.loads((sweep / "maze1/mdac/seed0/levels_eval.json").read_text())["maze2"]
    rebuilt = report_main(
        [str(out / "runs"), "--out", str(tmp_path / "again"), "--test-levels", "3"]
    )
    # from the kept evaluations, with no checkpoint (json: NaN is equal to itself there)
    assert json.dumps(rebuilt["generalization"]["rows"]) == json.dumps(rows)
    (sweep / "corridor_levels4/mdac/seed1/summary.json").unlink()  # as if still training
    partial = report_main([str(sweep), "--out", str(tmp_path / "partial"), "--test-levels", "3"])
    assert ("mdac", 4, 1) not in {
        (r["arm"], r["levels"], r["seed"]) for r in partial["generalization"]["rows"]
    }
    assert len(partial["generalization"]["rows"]) == len(rows) - 1
    # An evaluation cached by code that evaluated less (no zero-shot maze2) is done again.
    cached = sweep / "maze1/mdac/seed0" / "levels_eval.json"
    older = json.loads(cached.read_text())
    del older["maze2"]
    cached.write_text(json.dumps(older))
    report_main([str(sweep), "--out", str(tmp_path / "again2"), "--test-levels", "3"])
    assert json.loads(cached.read_text())["maze2"] == saved_maze2


def test_the_report_says_which_seeds_it_evaluates_from_their_checkpoints_and_which_it_reads(
    tmp_path, caplog
):
    """Running a policy takes time and a checkpoint: the report's log names each seed whose
    checkpoint it evaluates, and counts those it read from their levels_eval.json."""
    import logging

    from mdac.analysis.generalization import tested_runs
    from mdac.analysis.rollouts import seed_evaluations
    from mdac.analysis.runs import find_runs

    short = ("train.episodes=2", "eval.interval=0")
    train_job(tmp_path / "corridor_levels2/mdac", "maze=corridor", "maze.levels=2", *short)
    runs = tested_runs(find_runs(tmp_path))
    with caplog.at_level(logging.INFO, logger="mdac.analysis.rollouts"):
        first = seed_evaluations(runs, 2)
        assert f"evaluating the checkpoint of {runs[0].path}" in caplog.text
        assert "1 seed(s) evaluated from their checkpoints" in caplog.text
        assert "0 read from their levels_eval.json" in caplog.text
        caplog.clear()
        again = seed_evaluations(runs, 2)
        assert "evaluating" not in caplog.text
        assert "0 seed(s) evaluated from their checkpoints" in caplog.text
        assert "1 read from their levels_eval.json" in caplog.text
    assert first[runs[0].path]["trained_episodes"] == 2
    assert json.dumps(list(again.values())) == json.dumps(list(first.values()))  # NaN == NaN


def _seed_dir(row: dict) -> str:
    job = {
        "4": "corridor_levels4/mdac",
        "infinite": "corridor_levelsinfinite/ddpg",
        "maze1": "maze1/mdac",
    }[str(row["levels"])]
    return f"{job}/seed{row['seed']}"


@pytest.mark.slow  # a compile (~5 s)
def test_a_compiled_level_env_reads_each_new_level_a_robot_draws():
    """The compiled step reads the per-robot walls as they are after each redraw (not as they
    were when it was compiled): it follows the eager env through a dozen levels a robot."""
    levels = LevelSet.train(FAMILY, 20)
    kw = dict(speed_control=True, progress=True, target_in_obs=True)
    eager = _rollout(MazeEnv(levels, batch_size=[6], **kw), 300)
    env = MazeEnv(levels, batch_size=[6], compile_physics=True, **kw)
    compiled = _rollout(env, 300)
    assert int(env.level_episodes.min()) > 5
    torch.testing.assert_close(compiled, eager, atol=1e-3, rtol=1e-5)
    assert torch.equal(compiled[..., -5], eager[..., -5])  # the same episode ends


def test_late_change_is_the_last_fifth_of_training_against_the_fifth_before():
    from mdac.analysis.generalization import late_change

    episode = np.arange(10, 1010, 10, dtype=float)  # an evaluation every 10 of 1000 episodes
    climbing = np.where(episode > 800, 1.0, np.where(episode > 600, 0.5, 0.0))
    assert late_change({"episode": episode, "success_rate": climbing}) == pytest.approx(0.5)
    flat = np.where(episode > 300, 0.6, 0.0)  # levelled off long before the end
    assert late_change({"episode": episode, "success_rate": flat}) == pytest.approx(0.0)
    few = {"episode": episode[:3] * 300, "success_rate": climbing[:3]}  # 3000, 6000, 9000
    assert math.isnan(late_change(few)) and math.isnan(late_change({}))


def test_the_differences_of_the_benchmark_are_per_n_and_pooled_over_the_n_both_ran():
    from mdac.analysis.generalization import differences_table

    def row(arm, levels, test, gap=0.0, speed=30.0):
        return {"arm": arm, "levels": levels, "test_success": test, "gap": gap, "test_speed": speed}

    rows = [row("mdac", 100, t) for t in (0.7, 0.8, 0.9)]
    rows += [row("double_ddpg", 100, t) for t in (0.3, 0.4, 0.5)]
    rows += [row("mdac", 10, 0.5), row("double_ddpg", 10, 0.4)]  # one seed each
    rows += [row("ddpg at 30", 1000, 0.2)]  # no mdac at N = 1000: no difference
    rows += [row("mdac", "maze1", 1.0), row("double_ddpg", "maze1", 0.0)]  # a paper maze
    table, markdown = differences_table(rows)
    assert [(d["first"], d["second"], d["levels"]) for d in table] == [
        ("mdac", "double_ddpg", "maze1"),
        ("mdac", "double_ddpg", 10),
        ("mdac", "double_ddpg", 100),
        ("mdac", "double_ddpg", "pooled: 10, 100"),
    ]
    table = table[1:]
    pooled = table[2]["test_success"]  # the mean of the N = 10 and 100 differences only
    assert pooled["mean"] == pytest.approx(((0.5 - 0.4) + (0.8 - 0.4)) / 2) and pooled["n"] == 4
    assert "| mdac - double_ddpg | pooled: 10, 100 | +0.25 (n = 4, no CI) |" in markdown
    # Paper mazes by name, whatever order their rows (or a set of them) come in.
    mazes = [
        row(arm, maze, t)
        for maze in ("maze2", "maze1")
        for arm in ("mdac", "double_ddpg")
        for t in (0.1, 0.2)
    ]
    assert [d["levels"] for d in differences_table(mazes)[0]] == ["maze1", "maze2"]
    # Holm over the table's finite p: N = 100's (0.008) is the only one, so unchanged.
    assert [d["holm_p_test_success"] for d in table][1] == pytest.approx(0.0080, abs=1e-4)
    assert table[1]["test_success"]["mean"] == pytest.approx(0.4)
    assert table[1]["test_success"]["low"] > 0  # apart: bold
    assert "| mdac - double_ddpg | 100 | **+0.40 [" in markdown
    assert "| mdac - double_ddpg | 10 | +0.10 (n = 1, no CI) |" in markdown
    assert table[1]["welch_p_test_success"] == pytest.approx(0.0080, abs=1e-4)  # t = 4.90, df 4


def test_arms_that_share_a_reward_are_contrasted_mdac_against_each_baseline():
    """A recipe's arms each train with ``per_module`` reward: mdac against double_ddpg and
    ddpg at 30 under it, as the benchmark's plain arms are contrasted."""
    from mdac.analysis.generalization import differences_table

    def row(arm, test):
        return {"arm": arm, "levels": "infinite", "test_success": test, "gap": 0.0}

    rows = [
        row(f"{name} + per_module reward", t)
        for name in ("mdac", "double_ddpg", "ddpg at 30")
        for t in (0.8, 0.9)
    ]
    for r in rows:
        r["test_speed"] = 30.0
    table, _ = differences_table(rows)
    assert [(d["first"], d["second"]) for d in table] == [
        ("mdac + per_module reward", "double_ddpg + per_module reward"),
        ("mdac + per_module reward", "ddpg at 30 + per_module reward"),
    ]
