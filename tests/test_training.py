"""Real training runs through train.py's job: outputs, checkpoints, resume, wandb, evaluation.

In this process (``jobs.train_job``: what ``python train.py <overrides>`` runs), but for one
multirun and one kill, which only a process of its own can show."""

from __future__ import annotations

import glob
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from configs import config, resumed
from jobs import EAGER, rows, train_job, train_py

from mdac.composition import compose
from mdac.evaluate import main as evaluate_main
from mdac.record.files import EPISODE_FIELDS, EVAL_FIELDS

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    "method, modules",
    [
        ("ddpg", {"steer"}),
        ("double_ddpg", {"steer", "speed"}),
        ("mdac", {"manager", "steer", "speed"}),
    ],
)
def test_each_method_trains_through_train_py(method_run, method, modules):
    """``train.py method=<m> train.frames=1000 eval.interval=5`` (conftest's ``method_run``)."""
    tmp_path = method_run(method)
    ckpt = torch.load(tmp_path / "checkpoint.pt", weights_only=False)
    frames = ckpt["config"]["train"]["frames"]
    assert frames == 1000
    episodes = rows(tmp_path / "episodes.csv")
    assert list(episodes[0]) == EPISODE_FIELDS
    assert [int(r["episode"]) for r in episodes] == list(range(1, len(episodes) + 1))
    assert int(episodes[-1]["frames"]) <= frames and len(episodes) >= 10
    assert all(int(r["success"]) + int(r["collision"]) <= 1 for r in episodes)
    fraction = [float(r["speed_worker_fraction"]) for r in episodes]
    if method == "mdac":
        assert 0 < sum(fraction) / len(fraction) < 1
    else:
        assert set(fraction) == ({1.0} if method == "double_ddpg" else {0.0})
    noise = [float(r["noise_scale"]) for r in episodes]
    assert noise[0] == 0.5 and noise[-1] < noise[0]  # annealing per episode
    evals = rows(tmp_path / "eval.csv")
    assert list(evals[0]) == EVAL_FIELDS and int(evals[0]["episode"]) == 5
    assert "params" in ckpt["agent"]  # the fast path (StackedAgent's state) is the default
    assert ckpt["counters"]["seeds"][0]["frames"] >= frames
    assert ckpt["config"]["method"]["name"] == method
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["episodes"] == len(episodes)
    assert set(summary["updates"]) == modules
    updates = summary["updates"]
    # One update a step, from the step its memory first holds a batch (16, learner.batch_size).
    every_step = frames - 16 + 1
    assert updates["steer"] == every_step and all(0 < n <= every_step for n in updates.values())
    if method == "mdac":  # stores only the steps it acted on, so it starts learning later
        assert updates["speed"] < updates["steer"]
    greedy = rows(tmp_path / "greedy_episode.csv")
    assert len(greedy) == summary["final_greedy"]["steps"] + 1  # start pose + one per step
    assert float(greedy[0]["speed"]) == 40.0  # the start: maze1's v0, the speed it starts at
    assert (tmp_path / "config.yaml").exists() and (tmp_path / "logs").is_dir()


def test_a_second_run_in_the_same_directory_needs_resume(tmp_path):
    train_job(tmp_path, "method=ddpg", "train.episodes=3")
    before = rows(tmp_path / "episodes.csv")
    with pytest.raises(FileExistsError, match="Pass resume=true"):
        train_job(tmp_path, "method=ddpg", "train.episodes=3")
    assert rows(tmp_path / "episodes.csv") == before


# The extensions' exact resume is pinned in-process in test_extensions.py (every switch at
# once by default); a second SIGKILL run, with them on, under -m slow.
@pytest.mark.parametrize(
    "switches",
    [
        [],
        pytest.param(
            [
                "worker=td3",
                "reward=per_module",
                "obs.target=true",
                "noise.per_module.speed.sigma_init=0.2",
            ],
            marks=pytest.mark.slow,
        ),
    ],
    ids=["paper", "all-extensions"],
)
def test_resume_after_a_kill_gives_the_rows_of_a_straight_run(tmp_path, switches):
    """A real ``python train.py`` killed with SIGKILL between two checkpoints, then resumed
    (in this process, as train.py's job): the rows of a straight run."""
    args = [
        "method=double_ddpg",
        "train.episodes=40",
        "checkpoint.interval=10",
        "eval.interval=5",
        *switches,
    ]
    train_job(tmp_path / "straight", *args)

    killed = tmp_path / "killed"
    cmd = [sys.executable, "train.py", f"hydra.run.dir={killed}", *EAGER, *args]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        path = killed / "episodes.csv"
        if path.exists() and len(rows(path)) >= 25:  # past the checkpoint at 20, before 30
            proc.send_signal(signal.SIGKILL)
            break
        time.sleep(0.02)
    assert proc.wait() == -signal.SIGKILL, "the run ended before it could be killed"
    assert len(rows(killed / "episodes.csv")) < 40

    train_job(killed, *args, "resume=true")
    assert rows(killed / "episodes.csv") == rows(tmp_path / "straight" / "episodes.csv")
    assert rows(killed / "eval.csv") == rows(tmp_path / "straight" / "eval.csv")
    # One record: TorchRL's CSVLogger is cut back with the run's CSVs, not appended twice.
    for scalars in (tmp_path / "straight" / "logs").glob("*/scalars"):
        for path in scalars.rglob("*.csv"):
            rel = path.relative_to(scalars)
            (continued,) = (killed / "logs").glob(f"*/scalars/{rel}")
            steps = [int(line.split(",")[0]) for line in continued.read_text().splitlines()]
            assert steps == sorted(set(steps)), rel  # each episode once, in order
            straight = [line.split(",")[0] for line in path.read_text().splitlines()]
            assert [str(s) for s in steps] == straight, rel


@pytest.mark.slow  # a process, a straight run and a resume: the kill test above stays default
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_signalled_run_checkpoints_its_last_step_and_resumes_to_a_straight_run(tmp_path, signum):
    """SIGTERM (a scheduler's preemption) or Ctrl-C: ``python train.py`` checkpoints at the
    next step, exits with the shell's code for the signal, and loses nothing since its last
    periodic checkpoint; resumed, its rows are a straight run's."""
    from mdac.record.checkpoint import counters_of, read_checkpoint

    args = ["method=double_ddpg", "train.episodes=40", "checkpoint.interval=10", "eval.interval=5"]
    train_job(tmp_path / "straight", *args)
    stopped = tmp_path / "stopped"
    cmd = [sys.executable, "train.py", f"hydra.run.dir={stopped}", *EAGER, *args]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        path = stopped / "episodes.csv"
        if path.exists() and len(rows(path)) >= 25:  # past the checkpoint at 20, before 30
            proc.send_signal(signum)
            break
        time.sleep(0.02)
    output = proc.communicate(timeout=300)[0].decode()
    assert proc.returncode == 128 + signum, output[-2000:]
    assert "resume=true continues it" in output and "Traceback" not in output
    recorded = len(rows(stopped / "episodes.csv"))
    assert 25 <= recorded < 40
    state = read_checkpoint(stopped / "checkpoint.pt")
    assert counters_of(state).episodes == recorded  # every recorded episode is in it

    train_job(stopped, *args, "resume=true")
    assert rows(stopped / "episodes.csv") == rows(tmp_path / "straight" / "episodes.csv")
    assert rows(stopped / "eval.csv") == rows(tmp_path / "straight" / "eval.csv")


def test_wandb_offline_run_records_the_metrics(tmp_path):
    import wandb

    train_job(tmp_path, "method=mdac", "train.episodes=6", "eval.interval=3", "logger=wandb")
    # What train.py's exit does: wandb's service writes out the run file (the job's finish()
    # can return before its last block reaches the disk).
    wandb.teardown()
    runs = glob.glob(str(tmp_path / "wandb" / "offline-run-*" / "run-*.wandb"))
    assert len(runs) == 1
    data = Path(runs[0]).read_bytes()
    for key in (
        b"train/return",
        b"train/speed_worker_fraction",
        b"eval/success_rate",
        b"maze1-mdac-v0_default",
    ):  # the last is the run's group
        assert key in data, key


def test_evaluate_command_reports_and_draws(tmp_path, capsys):
    run_dir = tmp_path / "run"
    train_job(run_dir, "method=mdac", "train.episodes=4", "network.hidden=[32,8]", "maze=maze3")
    capsys.readouterr()
    evaluate_main([str(run_dir), "--episodes", "2", "--video", "gif"])  # python -m mdac.evaluate
    assert "greedy success rate" in capsys.readouterr().out
    for name in ("route.png", "speed.png", "episode.gif", "report.json"):
        assert (run_dir / "eval" / name).stat().st_size > 0
    report = json.loads((run_dir / "eval" / "report.json").read_text())
    # The saved architecture, not today's default (100, 20), was rebuilt.
    assert (
        report["settings"]["network"]["hidden"] == [32, 8]
        and report["settings"]["maze"]["layout"] == "maze3"
    )


@pytest.mark.slow
def test_ddpg_learns_maze1_at_speed_20(tmp_path):
    """Can fail: greedy DDPG must reach the target within 4000 frames. Measured here in the
    5deg world (`train.py method=ddpg speed=20 seeds=3 train.frames=10000 eval.interval=5`):
    first greedy success at 5433, 1238 and 1649 frames for seeds 0, 1, 2 (episodes 75, 30,
    75); every later evaluation of seed 1 succeeded. The default, compiled path."""
    train_job(
        tmp_path,
        "method=ddpg",
        "speed=20",
        "seed=1",
        "train.frames=4000",
        "eval.interval=5",
        compiled=True,
    )
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["first_greedy_success"] is not None, summary
    evals = rows(tmp_path / "eval.csv")
    assert float(evals[-1]["success_rate"]) == 1.0
    assert 150 < float(evals[-1]["mean_steps"]) < 250  # 174 steps to the target at speed 20


def test_multirun_sweep_writes_one_directory_per_job(tmp_path):
    """``python train.py -m``: Hydra's multirun, one job after another in a process."""
    train_py(
        "-m", "seed=0,1", "method=ddpg", "train.episodes=2", *EAGER, f"hydra.sweep.dir={tmp_path}"
    )
    done = sorted(p.parent.name for p in tmp_path.glob("maze1/ddpg/v0_default/*/summary.json"))
    assert done == ["seed0", "seed1"]


def test_tensorboard_logger_without_the_package_says_how_to_get_it(tmp_path, monkeypatch):
    import importlib.util

    from mdac.training.loggers import make_logger

    if importlib.util.find_spec("tensorboard") is not None:
        pytest.skip("tensorboard is installed here")
    with pytest.raises(ImportError, match=r"pip install -e '\.\[tensorboard\]'"):
        make_logger("tensorboard", tmp_path, "x")
    with pytest.raises(ValueError, match=r"pip install -e '\.\[tensorboard\]'"):  # at once
        config("logger.backend=tensorboard").check()


def test_unknown_logger_backend_lists_the_choices(tmp_path):
    from mdac.training.loggers import make_logger

    with pytest.raises(ValueError, match=r"logger.backend='mlflow'.*csv"):
        make_logger("mlflow", tmp_path, "x")


def test_resuming_with_other_settings_is_refused(tmp_path):
    from mdac.training import run_job

    run_job(config("method=ddpg", "train.episodes=3"), tmp_path)
    changed = r"differ from the checkpoint's: .*method\.name: 'ddpg' -> 'double_ddpg'"
    with pytest.raises(ValueError, match=changed):
        run_job(resumed(config("method=double_ddpg", "train.episodes=3")), tmp_path)


def test_resuming_a_finished_run_changes_nothing(tmp_path):
    from mdac.training import run_job

    settings = config("method=ddpg", "train.episodes=4")
    first = run_job(settings, tmp_path)
    before = rows(tmp_path / "episodes.csv")
    again = run_job(resumed(settings), tmp_path)
    assert (again["episodes"], again["frames"]) == (first["episodes"], first["frames"])
    assert again["updates"] == first["updates"]
    assert rows(tmp_path / "episodes.csv") == before


def test_seed_batched_run_through_train_py_writes_each_seed_like_a_run(tmp_path, capsys):
    args = ("seeds=3", "method=mdac", "train.episodes=6", "eval.interval=3")
    subdir = compose(*args).hydra.sweep.subdir  # the job's directory in a -m sweep
    assert subdir == "maze1/mdac/v0_default/seeds0-2"
    run = tmp_path / subdir
    train_job(run, *args)
    assert (run / "checkpoint.pt").exists()
    summary = json.loads((run / "summary.json").read_text())
    assert summary["seeds"] == [0, 1, 2] and summary["frames_per_second"] > 0
    for k in range(3):
        episodes = rows(run / f"seed{k}" / "episodes.csv")
        assert [int(r["episode"]) for r in episodes] == list(range(1, 7))
        assert [int(r["episode"]) for r in rows(run / f"seed{k}" / "eval.csv")] == [3, 6]
        assert json.loads((run / f"seed{k}" / "summary.json").read_text())["seed"] == k
    evaluate_main([str(run / "seed1")])
    assert (run / "seed1" / "eval" / "route.png").exists()
    capsys.readouterr()
    with pytest.raises(SystemExit) as refused:
        evaluate_main([str(run)])
    assert refused.value.code == 2 and "evaluate one of" in capsys.readouterr().err


def test_reference_path_resumes_exactly_where_it_stopped(tmp_path):
    """Its noise streams, TorchRL buffers, optimizers and RNG come back: 3 + 3 episodes give
    the rows of 6 straight ones."""
    from mdac.training import run_job

    args = ("method=mdac", "train.stacked=false", "checkpoint.interval=3")
    settings = config(*args, "train.episodes=6")
    first = run_job(config(*args, "train.episodes=3"), tmp_path / "split")
    assert first["episodes"] == 3
    continued = run_job(resumed(settings), tmp_path / "split")
    straight = run_job(settings, tmp_path / "straight")
    assert continued["episodes"] == 6 and continued["updates"] == straight["updates"]
    split_rows = rows(tmp_path / "split" / "episodes.csv")
    assert [int(r["episode"]) for r in split_rows] == list(range(1, 7))
    assert split_rows == rows(tmp_path / "straight" / "episodes.csv")


# The fast path by default (where it happened); the reference path, whose resume
# test_reference_path_resumes_exactly_where_it_stopped pins, under -m slow.
@pytest.mark.parametrize("stacked", ["true", pytest.param("false", marks=pytest.mark.slow)])
def test_a_finished_run_given_more_episodes_goes_on_learning(tmp_path, stacked):
    """Resuming a finished run with a larger train.episodes continues it as if it had been
    asked for the larger budget from the start (the fast path once kept its seed frozen
    and drove on without learning)."""
    from mdac.training import run_job

    args = ("method=ddpg", f"train.stacked={stacked}", "checkpoint.interval=3")
    run_job(config(*args, "train.episodes=3"), tmp_path / "split")
    continued = run_job(resumed(config(*args, "train.episodes=6")), tmp_path / "split")
    straight = run_job(config(*args, "train.episodes=6"), tmp_path / "straight")
    assert continued["updates"] == straight["updates"] and continued["frames"] == straight["frames"]
    assert rows(tmp_path / "split" / "episodes.csv") == rows(tmp_path / "straight" / "episodes.csv")
