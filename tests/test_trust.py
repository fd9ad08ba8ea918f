"""Trust: no shared file runs code, and a bad input is refused up front, by name, in the
precision it is used in (each case failed on 7407ec7: ran the file's code, crashed late or
ran on with inf poses)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import gymnasium
import pytest
import torch
import yaml
from configs import config, resumed

from envs import LayoutError, MazeEnv
from envs.layout import LAYOUT_DIR, load_layout
from mdac.config import ConfigError
from mdac.evaluate import main as evaluate_main
from mdac.export.exporter import main as export_main
from mdac.record.checkpoint import CheckpointError, read_checkpoint, save_checkpoint
from mdac.training import run_job
from mdac.training.builders import make_layout

OLD_RUN = Path(__file__).parent / "data" / "run_7407ec7_stacked"


class RunsCode:
    """Unpickling this calls ``os.system``: what a crafted checkpoint could carry."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


@pytest.fixture
def shared_run(tmp_path):
    """A run directory as someone else shared it (written by 7407ec7)."""
    run = tmp_path / "shared"
    shutil.copytree(OLD_RUN, run)
    return run


def test_a_checkpoint_that_would_run_code_is_refused_and_runs_nothing(shared_run, capsys):
    marker = shared_run.parent / "pwned"
    state = torch.load(shared_run / "checkpoint.pt", weights_only=False)  # our own file
    state["agent"] = RunsCode(marker)
    torch.save(state, shared_run / "checkpoint.pt")
    with pytest.raises(SystemExit):
        evaluate_main([str(shared_run)])
    assert "is refused" in capsys.readouterr().err and not marker.exists()
    with pytest.raises((SystemExit, CheckpointError)):  # the export reads it as data too
        export_main([str(shared_run), "--out", str(shared_run / "policy.pt2")])
    assert not marker.exists()
    with pytest.raises(CheckpointError, match=r"checkpoint.pt is refused.*run code"):
        run_job(
            resumed(
                config(
                    "method=mdac",
                    "learner.buffer_size=64",
                    "network.hidden=[8]",
                    "train.episodes=5",
                )
            ),
            shared_run,
        )
    assert not marker.exists()


@pytest.mark.parametrize("damage", ["empty", "truncated", "garbage"])
def test_a_damaged_checkpoint_is_named_with_what_is_wrong(shared_run, damage, capsys):
    path = shared_run / "checkpoint.pt"
    data = path.read_bytes()
    path.write_bytes(
        {"empty": b"", "truncated": data[: len(data) // 2], "garbage": b"not a checkpoint at all"}[
            damage
        ]
    )
    with pytest.raises(CheckpointError, match=rf"{path} is not a readable checkpoint"):
        read_checkpoint(path)
    with pytest.raises(SystemExit):
        evaluate_main([str(shared_run)])
    assert f"{path} is not a readable checkpoint" in capsys.readouterr().err


def test_a_full_disk_while_checkpointing_names_the_path_and_keeps_the_previous(tmp_path):
    path = tmp_path / "checkpoint.pt"
    save_checkpoint(path, {"n": torch.ones(3)})
    (tmp_path / "checkpoint.tmp").symlink_to("/dev/full")  # every write: ENOSPC
    with pytest.raises(OSError, match=rf"could not write the checkpoint {path}") as err:
        save_checkpoint(path, {"n": torch.zeros(3)})
    assert err.value.errno == 28  # ENOSPC
    assert not (tmp_path / "checkpoint.tmp").exists()
    assert torch.equal(torch.load(path, weights_only=True)["n"], torch.ones(3))


def write(tmp_path, name: str, **changes) -> Path:
    raw = yaml.safe_load((LAYOUT_DIR / "maze1.yaml").read_text()) | changes
    path = tmp_path / name
    path.write_text(yaml.safe_dump(raw))
    return path


def test_a_layout_whose_start_lies_inside_the_target_is_refused(tmp_path):
    path = write(tmp_path, "inside.yaml", start=[280, 180, 0])
    with pytest.raises(LayoutError, match=r"start \(280.*inside the target"):
        load_layout(path)


def test_a_layout_of_too_many_vertices_is_refused_before_any_quadratic_work(tmp_path, monkeypatch):
    import envs.layout

    def never(*args):  # the polygons' parsing and the all-pairs crossing test (23 s here)
        raise AssertionError("a layout of too many vertices reached the work it costs")

    monkeypatch.setattr(envs.layout, "_ring", never)
    monkeypatch.setattr(envs.layout, "segments_touch", never)
    ring = [[20 + 0.05 * i, 20] for i in range(5000)] + [[300, 20], [300, 200], [20, 200], [20, 20]]
    path = write(tmp_path, "big.yaml", walls=[ring])
    with pytest.raises(LayoutError, match=r"5004 vertices in all; at most 1000"):
        load_layout(path)


def test_a_non_utf8_file_or_a_directory_given_as_layout_is_named(tmp_path):
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes("name: caf\xe9\n".encode("latin-1"))
    with pytest.raises(LayoutError, match=r"latin1.yaml: not a text file in UTF-8"):
        load_layout(bad)
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    with pytest.raises(LayoutError, match=r"folder.yaml' is not a file"):
        load_layout(folder)


@pytest.mark.parametrize(
    "overrides, key",
    [
        (["noise.sigma_init=1e39"], "noise.sigma_init"),
        (["reward.name=per_module", "reward.progress.speed=1e39"], "reward.progress.speed"),
        (["learner.lr_actor=1e39"], "learner.lr_actor"),
        (["learner.adam_eps=1e-40"], "learner.adam_eps"),
    ],
)
def test_a_value_beyond_float32_is_refused_by_its_key(overrides, key):
    with pytest.raises(ConfigError, match=rf"^{key}="):
        config(*overrides).check()


def test_a_maze_setting_beyond_float32_is_refused_by_its_key():
    with pytest.raises(
        LayoutError, match=r"maze.settings.step_reward must be a finite number \(in float32"
    ):
        make_layout(config("maze.settings.step_reward=1e39"))


def test_a_speed_faster_than_one_world_per_step_is_refused():
    with pytest.raises(LayoutError, match=r"speed=1e\+38: at most 3571.43"):
        MazeEnv("maze1", batch_size=[1], speed=1e38)
    with pytest.raises(LayoutError, match=r"speed=1e\+38"):
        make_layout(config("speed=1e38"))
    assert MazeEnv("maze1", batch_size=[1], speed=3500).layout.settings.v0 == 3500


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"speed_control": "no"}, "speed_control"),
        ({"target_in_obs": 1}, "target_in_obs"),
        ({"speed": "fast"}, "speed"),
    ],
)
def test_gymnasium_keyword_arguments_of_the_wrong_type_are_refused(kwargs, name):
    with pytest.raises(TypeError, match=rf"{name}="):
        gymnasium.make("mdac/Maze1-v0", **kwargs)


def test_a_resume_that_would_change_the_noise_schedule_is_refused_by_key(tmp_path):
    """On 7407ec7 this ran on silently: noise_scale jumped from 0.4988 to 0.2989 at episode
    4 and config.yaml then said 0.3 for the whole run."""
    run_job(config("train.episodes=3"), tmp_path)
    with pytest.raises(
        ValueError,
        match=r"noise.per_module.manager.sigma_init: None -> 0.1, "
        r"noise.sigma_init: 0.5 -> 0.3",
    ):
        run_job(
            resumed(
                config(
                    "train.episodes=6",
                    "noise.sigma_init=0.3",
                    "noise.per_module.manager.sigma_init=0.1",
                )
            ),
            tmp_path,
        )
    for changed in ("train.updates_per_step=2", "obs.target=true"):
        with pytest.raises(ValueError, match=changed.split("=")[0]):
            run_job(resumed(config("train.episodes=6", changed)), tmp_path)
    summary = run_job(resumed(config("train.episodes=4", "eval.interval=2")), tmp_path)
    assert summary["episodes"] == 4  # budgets and intervals may change


# -- the report reads each run once, and one bad or lonely run does not stop it ----------

COMMITTED = Path(__file__).parents[1] / "docs" / "results" / "maze1_methods" / "runs" / "maze1"


def sweep(tmp_path, seeds: dict[str, int]) -> Path:
    """A sweep of committed maze1 runs at v0 40: ``seeds[method]`` seeds of each method."""
    root = tmp_path / "sweep"
    for method, n in seeds.items():
        src = COMMITTED / method / "v0_40" / "seeds0-9"
        dst = root / "maze1" / method / "v0_40" / "seeds0-9"
        dst.mkdir(parents=True)
        shutil.copy2(src / "config.yaml", dst / "config.yaml")
        for k in range(n):
            shutil.copytree(src / f"seed{k}", dst / f"seed{k}")
    return root


def test_a_report_counts_the_runs_it_kept_once(tmp_path):
    from mdac.analysis.results import report

    root = sweep(tmp_path, {"mdac": 2, "double_ddpg": 2})
    first = report(root, keep=True)  # copies the runs into <root>/report/runs
    again = report(root)  # ... which lie below the sweep: the same runs, read once
    assert (first["runs"], again["runs"]) == (4, 4)
    assert [c["seeds"] for c in again["conditions"]] == [[0, 1], [0, 1]]


def test_a_one_seed_condition_and_an_unreadable_run_do_not_stop_the_report(tmp_path, caplog):
    from mdac.analysis.results import report

    root = sweep(tmp_path, {"mdac": 1, "double_ddpg": 3})
    bad = root / "maze1" / "double_ddpg" / "v0_40" / "seeds0-9"
    (bad / "seed1" / "summary.json").write_text("{not json")
    rows = (bad / "seed2" / "episodes.csv").read_text().splitlines()
    rows[5] = rows[5].replace(rows[5].split(",")[2], "abc", 1)  # a non-numeric return
    (bad / "seed2" / "episodes.csv").write_text("\n".join(rows) + "\n")
    with caplog.at_level("WARNING"):
        result = report(root)
    assert result["runs"] == 2 and (root / "report" / "routes.png").exists()
    assert f"{bad / 'seed1' / 'summary.json'}: not valid JSON" in caplog.text
    assert f"{bad / 'seed2' / 'episodes.csv'}: could not convert" in caplog.text
    assert "(n = 1, no CI)" in (root / "report" / "results.md").read_text()


# -- a run's record: what trained it, appended ---------------------------------------------


def test_a_run_trained_over_two_commits_records_both_everywhere_and_the_report_says_so(
    shared_run,
):
    """On 7407ec7 every start rewrote config.yaml with its own commit: a resumed run named
    only the last, and config.yaml and summary.json could name different commits."""
    from jobs import recorded_overrides, train_job

    from mdac.analysis.results import report
    from mdac.record.provenance import code_version

    overrides = [
        *recorded_overrides(shared_run, "train.episodes"),
        "train.episodes=5",
        "resume=true",
    ]
    train_job(shared_run, *overrides)
    old, code = "7407ec7f7d6c2121368bec527da85f4f77990db5", code_version()
    now = code["commit"]
    recorded = yaml.safe_load((shared_run / "config.yaml").read_text())["history"]
    summary = yaml.safe_load((shared_run / "summary.json").read_text())["history"]
    checkpoint = read_checkpoint(shared_run / "checkpoint.pt")["counters"]["history"]
    assert recorded == summary == checkpoint
    assert [h["commit"] for h in recorded] == [old, now]
    assert recorded[0]["ended"] == recorded[1]["started"] == {"episodes": [3], "frames": [76]}
    assert recorded[1]["ended"]["episodes"] == [5]
    # Resuming the finished run writes nothing: its record stays as it is.
    before = (shared_run / "config.yaml").read_text()
    train_job(shared_run, *overrides)
    assert (shared_run / "config.yaml").read_text() == before
    result = report(shared_run.parent)
    today = f"{str(now)[:7]}{'+dirty' if code['dirty'] else ''}"
    assert f"shared: {old[:7]}, {today}" in result["markdown"]


def test_a_users_own_envs_package_wins_in_their_project(tmp_path):
    """Interpreter start-up (only a process shows it): on 7407ec7 the installed start-up
    hook imported this project's ``envs``, so ``import envs`` in any project gave ours."""
    import subprocess
    import sys

    (tmp_path / "envs").mkdir()
    (tmp_path / "envs" / "__init__.py").write_text("MINE = 1\n")
    code = "import envs; print(envs.__file__, envs.MINE)"
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    assert out.stdout.split() == [str(tmp_path / "envs" / "__init__.py"), "1"]


def test_an_unknown_logger_is_refused_with_the_other_settings_before_anything_is_written():
    with pytest.raises(ConfigError, match=r"logger.backend='mlflow': expected one of"):
        config("logger.backend=mlflow").check()


def test_a_refused_command_leaves_no_empty_run_directory(tmp_path):
    """Hydra makes the run directory before the job runs (only a process shows it)."""
    import subprocess
    import sys

    run_dir = tmp_path / "run"
    root = Path(__file__).parents[1]
    out = subprocess.run(
        [sys.executable, str(root / "train.py"), "speed=-1", f"hydra.run.dir={run_dir}"],
        capture_output=True,
        text=True,
    )
    assert out.returncode != 0 and "speed must be > 0" in out.stderr
    assert not run_dir.exists()


def test_a_pose_that_would_not_be_finite_is_refused_not_driven_on():
    """On 7407ec7 ``speed=1e38`` drove robots to inf/nan poses with a reward every step; the
    speed is now bounded, and the step refuses a non-finite pose whatever caused it."""
    env = MazeEnv("maze1", batch_size=[2])
    td = env.reset()
    env._state[1, 0] = float("inf")  # a pose gone bad, as overflow made it
    td["steer"] = torch.zeros(2, 1)
    with pytest.raises(ValueError, match=r"pose of robot\(s\) \[1\] would not be finite"):
        env.step(td)
