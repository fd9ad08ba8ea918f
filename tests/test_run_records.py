"""A run's record can be trusted: it names its world and code, one process writes it, a
refused or repeated command leaves it as it was, and a torn row does not survive.

The commands run in this process (``jobs.train_job``: train.py's job; the evaluate and
report commands' ``main``), but for one real ``python train.py`` and a second process
holding a run's lock."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml
from configs import config, resumed
from hydra.errors import HydraException
from jobs import EAGER, train_job, train_py

from mdac.evaluate import main as evaluate_main
from mdac.record.directory import LOCK
from mdac.record.lock import RunDirectoryBusy, run_lock
from mdac.report import main as report_main
from mdac.training import run_job

ROOT = Path(__file__).resolve().parents[1]
TINY = config("method=ddpg", "train.episodes=3")
COMMANDS = {"mdac.evaluate": evaluate_main, "mdac.report": report_main}


def snapshot(run_dir: Path) -> dict[str, bytes]:
    """Every file of a run (but Hydra's own log of the attempt), by relative path."""
    return {
        str(p.relative_to(run_dir)): p.read_bytes()
        for p in sorted(run_dir.rglob("*"))
        if p.is_file() and p.name not in ("train.log", LOCK)
    }


def test_a_run_records_its_resolved_world_and_code_version(tmp_path):
    """``python train.py`` (its ``__main__``, in this process), from its command line to the
    run's files."""
    train_py(f"hydra.run.dir={tmp_path}", *EAGER, "method=ddpg", "train.episodes=2")
    config = yaml.safe_load((tmp_path / "config.yaml").read_text())
    assert config["world"]["settings"]["max_turn_deg"] == 5.0  # MAZES.md: 5deg per step
    assert "max_turn_deg: 5.0" in (tmp_path / "config.yaml").read_text()
    assert config["world"]["settings"]["v0"] == 40.0 and len(config["world"]["digest"]) == 16
    commit = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    assert config["code"]["commit"] == commit and isinstance(config["code"]["dirty"], bool)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["world"]["settings"]["max_turn_deg"] == 5.0
    assert summary["code"] == config["code"]
    ckpt = torch.load(tmp_path / "checkpoint.pt", weights_only=False)
    assert ckpt["world"] == config["world"] and ckpt["code"] == config["code"]
    assert (tmp_path / ".hydra" / "overrides.yaml").exists()  # written by train.py, once accepted


def test_the_old_world_is_one_override_away_and_recorded_as_such(tmp_path):
    train_job(tmp_path, "method=ddpg", "train.episodes=1", "maze.settings.max_turn_deg=6")
    assert (
        yaml.safe_load((tmp_path / "config.yaml").read_text())["world"]["settings"]["max_turn_deg"]
        == 6
    )


def test_a_refused_resume_rewrites_nothing_of_the_run(tmp_path):
    train_job(tmp_path, "method=ddpg", "speed=60", "train.episodes=2")
    before = snapshot(tmp_path)
    with pytest.raises(ValueError, match="speed: 60.0 -> 70.0"):
        train_job(tmp_path, "method=ddpg", "speed=70", "train.episodes=2", "resume=true")
    assert snapshot(tmp_path) == before  # config.yaml and .hydra/* still say 60


@pytest.mark.parametrize(
    "override, message",
    [
        ("seed=-1", "seed must be in"),
        ("speed=fast", "Value 'fast' of type 'str' could not be converted to Float"),
        ("learner.tau=5", "learner.tau must be in"),
        ("maze.settings.max_steps=0", "maze.settings.max_steps must be a positive integer"),
    ],
)
def test_a_bad_value_is_refused_before_anything_is_written(tmp_path, override, message):
    run_dir = tmp_path / "run"
    # A type Hydra's composition refuses (its cause names the value), a range the typed
    # config refuses, a world setting the layout refuses: all as train.py reports them.
    with pytest.raises((ValueError, HydraException)) as refused:
        train_job(run_dir, "method=ddpg", "logger=wandb", override)
    assert message in f"{refused.value}\n{refused.value.__cause__}"
    assert not (run_dir / "config.yaml").exists() and not (run_dir / "wandb").exists()
    assert not (run_dir / ".hydra").exists()


def test_an_edited_layout_file_is_refused_on_resume_and_evaluation_uses_the_stored_world(
    tmp_path, write_layout, monkeypatch
):
    layout = Path(write_layout())
    run_dir = tmp_path / "run"
    # A relative layout path, from the layout's folder: stored resolved.
    with monkeypatch.context() as m:
        m.chdir(layout.parent)
        train_job(run_dir, "method=ddpg", "train.episodes=2", f"maze.layout={layout.name}")
    ckpt = torch.load(run_dir / "checkpoint.pt", weights_only=False)
    assert ckpt["settings"]["maze"]["layout"] == str(layout)
    layout.write_text(layout.read_text().replace("step_reward: 0.001", "step_reward: 0.5"))
    before = snapshot(run_dir)
    with pytest.raises(ValueError) as refused:
        train_job(
            run_dir, "method=ddpg", "train.episodes=4", f"maze.layout={layout}", "resume=true"
        )
    message = str(refused.value)
    assert "different world" in message and "maze.settings.step_reward: 0.001 -> 0.5" in message
    assert snapshot(run_dir) == before
    # Evaluation, from another directory, rebuilds the world the run trained in.
    layout.unlink()
    monkeypatch.chdir(tmp_path)
    evaluate_main([str(run_dir)])
    report = json.loads((run_dir / "eval" / "report.json").read_text())
    assert report["world"]["settings"]["step_reward"] == 0.001


def test_a_second_process_cannot_write_a_run_directory_in_use(tmp_path):
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from mdac.record.lock import run_lock\n"
            f"with run_lock({str(tmp_path)!r}):\n    print('held', flush=True); time.sleep(60)",
        ],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(
            RunDirectoryBusy, match=rf"in use by another training process \(pid {holder.pid}\)"
        ):
            run_job(TINY, tmp_path)
        with pytest.raises(RunDirectoryBusy, match=f"pid {holder.pid}"):  # train.py's job
            train_job(tmp_path, "method=ddpg", "train.episodes=2", "resume=true")
        assert not (tmp_path / "episodes.csv").exists()
    finally:
        holder.send_signal(signal.SIGKILL)  # a killed holder leaves a stale lock file...
        holder.wait()
    assert (tmp_path / LOCK).exists()
    assert run_job(TINY, tmp_path)["episodes"] == 3  # ... which does not block


def test_a_run_started_twice_in_one_process_is_refused(tmp_path):
    with run_lock(tmp_path):
        with pytest.raises(RunDirectoryBusy, match=r"in use by this process"):
            run_job(TINY, tmp_path)
    with run_lock(tmp_path):  # released: can be taken again
        pass


def test_a_torn_last_row_is_dropped_on_resume(tmp_path):
    args = ["method=ddpg", "checkpoint.interval=3", "eval.interval=1"]
    train_job(tmp_path, *args, "train.episodes=3")
    with (tmp_path / "episodes.csv").open("a") as f:
        f.write("1")  # a kill just after writing the "1" of a row "12,..."
    with (tmp_path / "eval.csv").open("a") as f:
        f.write("2,,,,,\n")  # and a row whose values never arrived
    train_job(tmp_path, *args, "train.episodes=6", "resume=true")
    for name in ("episodes.csv", "eval.csv"):
        with (tmp_path / name).open(newline="") as f:
            records = list(csv.DictReader(f))
        assert [int(r["episode"]) for r in records] == [1, 2, 3, 4, 5, 6], name
        assert all("" not in r.values() and None not in r.values() for r in records), name
    report_main([str(tmp_path), "--out", str(tmp_path / "report")])  # reads without crashing


def test_resuming_a_finished_run_leaves_its_summary_alone(tmp_path):
    run_job(TINY, tmp_path)
    before = snapshot(tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["seconds"] > 0 and summary["frames_per_second"] > 0
    run_job(resumed(TINY), tmp_path)
    assert snapshot(tmp_path) == before


def test_a_resumed_run_reports_the_time_of_all_its_processes(tmp_path):
    settings = config("method=ddpg", "train.episodes=6", "checkpoint.interval=3")
    first = run_job(config("method=ddpg", "train.episodes=3", "checkpoint.interval=3"), tmp_path)
    second = run_job(resumed(settings), tmp_path)
    assert second["seconds"] > first["seconds"]
    assert second["frames_per_second"] == pytest.approx(second["frames"] / second["seconds"], 0.01)


# ``python -m mdac.evaluate`` / ``mdac.report`` are these ``main``s: a usage error is
# argparse's exit 2 with the message on stderr; anything else would escape as an exception
# (the traceback the command would print) and fail ``pytest.raises(SystemExit)``.
@pytest.mark.parametrize("module", list(COMMANDS))
def test_commands_on_a_missing_directory_say_so_without_a_traceback(tmp_path, module, capsys):
    with pytest.raises(SystemExit) as exit_:
        COMMANDS[module]([str(tmp_path / "nope")])
    assert exit_.value.code == 2 and "is not a directory" in capsys.readouterr().err


def test_a_directory_with_no_run_is_named_without_a_traceback(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        evaluate_main([str(tmp_path)])
    assert exit_.value.code == 2 and "no checkpoint.pt" in capsys.readouterr().err


def test_the_lock_file_names_its_holder(tmp_path):
    with run_lock(tmp_path):
        assert (tmp_path / LOCK).read_text() == str(os.getpid())
