"""``hydra/launcher=batched``: a multirun's jobs that differ only in values trained as one
stack, each job's directory as if it had run alone."""

from __future__ import annotations

import importlib.util
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from jobs import EAGER, ROOT, rows, sweep_dirs, train_job, train_py

from mdac.record.checkpoint import read_checkpoint
from mdac.record.directory import EPISODES, EVALS, checkpoint_of
from mdac.record.files import read_summary

COMMON = (
    "method=mdac",
    "train.episodes=6",
    "eval.interval=2",
    "checkpoint.interval=3",
    "threads=1",
)
# Two gammas x two speeds x one seed: four jobs of one group (values only).
SWEEP = ("learner.gamma=0.9,0.99", "speed=30,40")
JOBS = [  # (overrides of the job alone, its directory in the sweep)
    (("learner.gamma=0.9", "speed=30"), "maze1/mdac/v0_30/learner.gamma=0.9/seed0"),
    (("learner.gamma=0.99", "speed=30"), "maze1/mdac/v0_30/learner.gamma=0.99/seed0"),
    (("learner.gamma=0.9", "speed=40"), "maze1/mdac/v0_40/learner.gamma=0.9/seed0"),
    (("learner.gamma=0.99", "speed=40"), "maze1/mdac/v0_40/learner.gamma=0.99/seed0"),
]


def _flat(block: dict, prefix: str = "") -> dict:
    """A nested summary block as one level of keys (what ``pytest.approx`` compares)."""
    out = {}
    for key, value in block.items():
        if isinstance(value, dict):
            out |= _flat(value, f"{prefix}{key}/")
        else:
            out[f"{prefix}{key}"] = value
    return out


def _files(run: Path) -> dict[str, str]:
    return {name: (run / name).read_text() for name in (EPISODES, EVALS)}


def test_a_group_of_jobs_that_differ_in_values_trains_each_as_if_alone(tmp_path, capfd):
    sweep = tmp_path / "sweep"
    train_py("-m", "hydra/launcher=batched", *EAGER, *COMMON, *SWEEP, f"hydra.sweep.dir={sweep}")
    log = "".join(capfd.readouterr())  # Hydra's log, on the console
    assert "4 jobs in 1 group(s)" in log
    # two jobs end first; the others go on in a smaller stack (hydra.launcher.compact_at)
    assert "2 of 4 seeds of the stack finished" in log and "go on in a stack of 2" in log, log
    for overrides, where in JOBS:
        alone = train_job(tmp_path / "alone" / where, *COMMON, *overrides)
        run = sweep / where
        assert _files(run) == _files(tmp_path / "alone" / where), where
        summary = read_summary(run / "summary.json")
        assert summary["world"] == alone["world"] and summary["updates"] == alone["updates"]
        # its checkpoint holds its own seed's state only, not the group's whole stack
        size, alone_size = (
            checkpoint_of(r).stat().st_size for r in (run, tmp_path / "alone" / where)
        )
        assert 0.9 < size / alone_size < 1.1, (where, size, alone_size)


def test_a_job_s_spent_seeds_leave_the_stack_and_its_records_are_as_if_it_ran_alone(
    tmp_path, capfd
):
    """One job of four seeds through the batched launcher: once half of them have spent
    their budgets they leave the stack, the others go on in a smaller one, and every seed's
    rows, summary and final greedy episode, the job's summary and its checkpoint (every
    seed's state) are those of the job trained alone in one stack."""
    common = (*COMMON, "seeds=4", "speed=40")
    sweep = tmp_path / "sweep"
    train_py("-m", "hydra/launcher=batched", *EAGER, *common, f"hydra.sweep.dir={sweep}")
    log = "".join(capfd.readouterr())
    assert "of 4 seeds of the stack finished" in log, log  # seeds left before the job ended
    where = "maze1/mdac/v0_40/seeds0-3"
    alone = train_job(tmp_path / "alone" / where, *common)
    for k in range(4):
        run, solo = sweep / where / f"seed{k}", tmp_path / "alone" / where / f"seed{k}"
        assert _files(run) == _files(solo), k
        assert (run / "greedy_episode.csv").read_text() == (solo / "greedy_episode.csv").read_text()
        mine, theirs = (read_summary(d / "summary.json") for d in (run, solo))
        for key in ("episodes", "frames", "first_greedy_success", "final_greedy", "updates"):
            assert mine[key] == theirs[key], (k, key)
    summary = read_summary(sweep / where / "summary.json")
    assert summary["steps"] == alone["steps"] and summary["seeds"] == alone["seeds"]
    # the checkpoint holds every seed, those that left put back: it resumes as the job alone
    saved, solo = (
        read_checkpoint(checkpoint_of(sweep / where)),
        read_checkpoint(checkpoint_of(tmp_path / "alone" / where)),
    )
    params, solo_params = saved["agent"]["params"], solo["agent"]["params"]
    for group in solo_params:
        for name, p in solo_params[group].items():
            assert torch.equal(params[group][name], p), (group, name)
    assert torch.equal(saved["agent"]["updates"], solo["agent"]["updates"])


@pytest.mark.slow  # the maze-1 group above pins compaction in the default suite
def test_a_group_on_a_level_set_goes_on_without_its_finished_job_as_if_each_ran_alone(
    tmp_path, capfd
):
    """Two 2-seed jobs on corridor levels (each robot its own level stream), validated on
    held-out levels: the faster job ends first, the other goes on in a stack of its own."""
    common = (
        *COMMON,
        "maze=corridor",
        "maze.levels=4",
        "seeds=2",
        "train.episodes=6",
        "validation.levels=2",
    )
    sweep = tmp_path / "sweep"
    train_py(
        "-m", "hydra/launcher=batched", *EAGER, *common, "speed=20,40", f"hydra.sweep.dir={sweep}"
    )
    assert "2 of 4 seeds of the stack finished" in "".join(capfd.readouterr())
    for speed in (20, 40):
        where = f"corridor_levels4/mdac/v0_{speed}/seeds0-1"
        alone = train_job(tmp_path / "alone" / where, *common, f"speed={speed}")
        for seed in ("seed0", "seed1"):
            assert _files(sweep / where / seed) == _files(tmp_path / "alone" / where / seed)
        summary = read_summary(sweep / where / "summary.json")
        assert summary["validation"] == alone["validation"], where


@pytest.mark.slow  # the maze-1 job above pins a job's seeds leaving in the default suite
def test_a_job_s_spent_seeds_leave_a_level_set_stack_with_their_levels_and_validation(
    tmp_path, capfd
):
    """One job of four seeds of two robots each on corridor levels (each robot its own
    level stream), validated on held-out levels: the seeds that leave the stack early keep
    their levels' sequence in the job's checkpoints and their validation in its summary, as
    the job alone has them."""
    common = (*COMMON, "maze=corridor", "maze.levels=4", "seeds=4", "validation.levels=2")
    common += ("train.num_envs=2",)
    sweep = tmp_path / "sweep"
    train_py("-m", "hydra/launcher=batched", *EAGER, *common, f"hydra.sweep.dir={sweep}")
    assert "of 4 seeds of the stack finished" in "".join(capfd.readouterr())
    where = "corridor_levels4/mdac/v0_default/train.num_envs=2/seeds0-3"
    alone = train_job(tmp_path / "alone" / where, *common)
    for k in range(4):
        run, solo = sweep / where / f"seed{k}", tmp_path / "alone" / where / f"seed{k}"
        assert _files(run) == _files(solo), k
        # A seed that left is validated in a stack of another size than alone, and the
        # policy's batched matmuls may then round otherwise (docs/sweeps.md): equal to float
        # precision, not always to the bit.
        mine = read_summary(run / "summary.json")["validation"]
        theirs = read_summary(solo / "summary.json")["validation"]
        assert _flat(mine) == pytest.approx(_flat(theirs), rel=1e-6), k
    mine = read_summary(sweep / where / "summary.json")["validation"]
    assert _flat(mine) == pytest.approx(_flat(alone["validation"]), rel=1e-6)
    saved, solo = (
        read_checkpoint(checkpoint_of(d)) for d in (sweep / where, tmp_path / "alone" / where)
    )
    # Every seed's level sequence is in the checkpoint, in seed order. A seed that left
    # stopped driving there, while alone it drove on, frozen and unrecorded, until the last
    # seed ended (docs/sweeps.md): only the last seed's entry is the same in both.
    last = max(range(4), key=lambda k: alone["per_seed"][k]["frames"])
    mine, theirs = saved["counters"]["level_episodes"], solo["counters"]["level_episodes"]
    assert len(mine) == len(theirs) == 8  # two robots a seed
    assert mine[2 * last : 2 * last + 2] == theirs[2 * last : 2 * last + 2]


def test_jobs_that_cannot_share_a_stack_get_groups_of_their_own(tmp_path, capfd):
    sweep = tmp_path / "sweep"
    train_py(
        "-m",
        "hydra/launcher=batched",
        *EAGER,
        *COMMON,
        "train.episodes=2",
        "learner.batch_size=16,32",  # a shape: two stacks
        f"hydra.sweep.dir={sweep}",
    )
    log = "".join(capfd.readouterr())
    assert "2 jobs in 2 group(s)" in log
    assert "a group of its own (differs from job 0 in learner.batch_size)" in log
    assert len(list(sweep.rglob("summary.json"))) == 2


def test_another_task_than_train_py_s_runs_job_by_job_and_trains_nothing(tmp_path, capfd):
    # tests/jobs.py's sweep_dirs: Hydra's sweeper and this launcher around a task that only
    # records each job's directory
    dirs = sweep_dirs(tmp_path, "hydra/launcher=batched", *COMMON, *SWEEP)
    assert sorted(dirs) == sorted(where for _, where in JOBS)
    assert "its jobs run one by one" in "".join(capfd.readouterr())
    assert not list(tmp_path.rglob("config.yaml")) and not list(tmp_path.rglob("*.csv"))


@pytest.mark.slow  # two groups of four jobs and a process (about a minute on a quiet machine)
def test_a_group_killed_mid_run_resumes_to_the_rows_of_an_uninterrupted_group(tmp_path):
    """kill -9 of the group's process between two checkpoints, then the same command with
    resume=true: every job's rows are those of the group that was never stopped."""
    args = ["-m", "hydra/launcher=batched", *EAGER, *COMMON, "train.episodes=12", *SWEEP]
    train_py(*args, f"hydra.sweep.dir={tmp_path / 'straight'}")
    killed = tmp_path / "killed"
    cmd = [sys.executable, "train.py", *args, f"hydra.sweep.dir={killed}"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = killed / JOBS[0][1] / EPISODES
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        if first.exists() and len(rows(first)) >= 4:  # past its checkpoint at 3
            proc.send_signal(signal.SIGKILL)
            break
        time.sleep(0.02)
    assert proc.wait() == -signal.SIGKILL, "the group ended before it could be killed"
    train_py(*args, "resume=true", f"hydra.sweep.dir={killed}")
    for _, where in JOBS:
        assert _files(killed / where) == _files(tmp_path / "straight" / where), where


@pytest.mark.slow  # a process to kill (about a minute)
def test_a_job_killed_after_its_seeds_left_the_stack_resumes_to_the_uninterrupted_rows(tmp_path):
    """kill -9 after two of a job's four seeds have left its stack and a checkpoint has put
    them back beside the others, then resume=true: every seed's rows are those of the
    job that never stopped."""
    args = ["-m", "hydra/launcher=batched", *EAGER, *COMMON, "train.episodes=12", "seeds=4"]
    args += ["checkpoint.interval=1", "speed=40"]
    train_py(*args, f"hydra.sweep.dir={tmp_path / 'straight'}")
    killed = tmp_path / "killed"
    cmd = [sys.executable, "train.py", *args, f"hydra.sweep.dir={killed}"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    job = killed / "maze1/mdac/v0_40/seeds0-3"
    csvs = [job / f"seed{k}" / EPISODES for k in range(4)]
    deadline, seen = time.time() + 300, None
    while time.time() < deadline and proc.poll() is None:
        counts = [len(rows(c)) if c.exists() else 0 for c in csvs]
        if seen is None and sum(n == 12 for n in counts) >= 2:
            seen = sum(counts)  # two seeds spent: they leave at this step
        elif seen is not None and sum(counts) >= seen + 5:  # a checkpoint (every 4) since
            proc.send_signal(signal.SIGKILL)
            break
        time.sleep(0.01)
    assert proc.wait() == -signal.SIGKILL, "the job ended before it could be killed"
    assert not (job / "summary.json").exists()
    train_py(*args, "resume=true", f"hydra.sweep.dir={killed}")
    for k in range(4):
        where = f"maze1/mdac/v0_40/seeds0-3/seed{k}"
        assert _files(killed / where) == _files(tmp_path / "straight" / where), k


@pytest.mark.slow
@pytest.mark.skipif(
    importlib.util.find_spec("hydra_plugins.hydra_joblib_launcher") is None,
    reason="needs hydra_plugins.hydra_joblib_launcher: pip install -e '.[sweeps]'",
)
def test_groups_go_out_through_an_inner_launcher_each_group_one_of_its_jobs(tmp_path):
    """hydra.launcher.inner=joblib: the two groups (two batch sizes) train in two joblib
    processes, each as one stack of its two seeds; every job as it would alone."""
    sweep, alone = tmp_path / "sweep", tmp_path / "alone"
    args = (*EAGER, *COMMON, "train.episodes=3", "method=ddpg")
    train_py(
        "-m",
        "hydra/launcher=batched",
        "hydra.launcher.inner=joblib",
        "+hydra.launcher.inner_params.n_jobs=2",
        *args,
        "learner.batch_size=16,32",
        "seed=0,1",
        f"hydra.sweep.dir={sweep}",
    )
    for batch in (16, 32):
        for seed in (0, 1):
            where = f"maze1/ddpg/v0_default/learner.batch_size={batch}/seed{seed}"
            train_job(
                alone / where,
                *COMMON,
                "train.episodes=3",
                "method=ddpg",
                f"learner.batch_size={batch}",
                f"seed={seed}",
            )
            assert _files(sweep / where) == _files(alone / where), where
