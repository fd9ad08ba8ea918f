"""Where a run goes: its directory names maze, method, variant, speed and seed, and any other
setting a job was given that changes what it is, so no two jobs of a sweep share one; the
paper's presets keep the directories their committed runs have; a budget never names one,
so a resumed sweep finds each job's run."""

from __future__ import annotations

import itertools
import json
import logging
import re

import pytest
from hydra.core.override_parser.overrides_parser import OverridesParser
from jobs import EAGER, ROOT, rows, sweep_dirs, train_job, train_py

from mdac.composition import OVERRIDES_MAX, compose, dirname_excluded
from mdac.config import free_keys, identity_keys

RESULTS = ROOT / "docs" / "results"
# The presets whose sweeps the committed results of docs/results/<report> are.
PRESETS = {
    "maze1_speeds": ["maze1_speeds"],
    "maze1_methods": ["maze1_methods"],
    "maze2_methods": ["maze2_methods"],
    "maze3_methods": ["maze3_methods"],
    "extensions": ["extensions"],
    "generalization": ["generalization", "generalization_paper"],
}
# Overrides that change no run's identity: a resume's, a budget's, the way a job runs.
HOW_IT_RUNS = ("resume=true", "threads=1", "train.episodes=3", "eval.interval=1", "logger=wandb")


def run_dir(*overrides: str) -> str:
    return compose(*overrides).hydra.run.dir


def preset_jobs(preset: str) -> list[tuple[str, ...]]:
    """Each job's overrides in ``python train.py -m +experiment=<preset>``: the preset's
    ``hydra.sweeper.params``, each parsed by Hydra, crossed as its basic sweeper does."""
    params = compose(f"+experiment={preset}").hydra.sweeper.params
    parsed = OverridesParser.create().parse_overrides([f"{k}={v}" for k, v in params.items()])
    choices = [
        [
            f"{o.get_key_element()}={v}"
            for v in (
                o.sweep_string_iterator()
                if o.is_sweep_override()
                else [o.get_value_element_as_str()]
            )
        ]
        for o in parsed
    ]
    return [(f"+experiment={preset}", *job) for job in itertools.product(*choices)]


def test_a_sweep_over_a_key_the_path_does_not_name_gives_each_job_its_own_directory(tmp_path):
    sweep = ("method=mdac", "speed=30,40", "seed=0,1", "learner.gamma=0.9,0.99", "train.episodes=6")
    dirs = sweep_dirs(tmp_path, *sweep)
    assert sorted(dirs) == sorted(
        f"maze1/mdac/v0_{v}/learner.gamma={g}/seed{s}"
        for v in (30, 40)
        for s in (0, 1)
        for g in (0.9, 0.99)
    )


@pytest.mark.parametrize("report", sorted(PRESETS))
def test_the_papers_presets_keep_the_directories_of_their_committed_runs(report, tmp_path):
    committed = sorted(
        p.parent.relative_to(RESULTS / report / "runs").as_posix()
        for p in (RESULTS / report / "runs").rglob("config.yaml")
    )
    jobs = [job for preset in PRESETS[report] for job in preset_jobs(preset)]
    assert sorted(compose(*job, *HOW_IT_RUNS).hydra.sweep.subdir for job in jobs) == committed


def test_the_reward_checks_documented_commands_give_each_variant_its_own_folder(tmp_path):
    """docs/reproduction.md: two variants trained into the sweep folder the report reads, and
    the baseline copied in beside them from the maze1_methods preset's folder."""
    text = (ROOT / "docs" / "reproduction.md").read_text().splitlines()
    lines = [line.split("#")[0].split() for line in text if "multirun/reward_check" in line]
    trains = [words[3:] for words in lines if words[:3] == ["python", "train.py", "-m"]]
    assert len(trains) == 2 and all("hydra.sweep.dir=multirun/reward_check" in t for t in trains)
    jobs = [d for t in trains for d in sweep_dirs(tmp_path / "reward_check", *t)]
    cp = next(words for words in lines if words[:2] == ["cp", "-r"])
    source, target = cp[2].split("/"), cp[3].rstrip("/").split("/")
    assert source[:2] == ["multirun", "maze1_methods"] and target[:2] == [
        "multirun",
        "reward_check",
    ]
    # the preset's job (its directories are its committed runs': the test above)
    assert (RESULTS.joinpath("maze1_methods", "runs", *source[2:]) / "config.yaml").exists()
    baseline = "/".join([*target[2:], source[-1]])
    assert sorted(jobs + [baseline]) == [
        "maze1/mdac/v0_40/learner.gamma=0.99/seeds0-4",
        "maze1/mdac/v0_40/maze.settings.step_reward=0/seeds0-4",
        "maze1/mdac/v0_40/seeds0-9",
    ]
    report = next(words for words in lines if words[:3] == ["python", "-m", "mdac.report"])
    assert report[3] == "multirun/reward_check"


def test_a_single_run_with_a_setting_of_its_own_does_not_share_the_default_runs_directory():
    assert run_dir() == "outputs/maze1/mdac/v0_default/seed0"
    assert run_dir(*HOW_IT_RUNS, "seeds=5", "speed=40") == "outputs/maze1/mdac/v0_40/seeds0-4"
    assert run_dir("maze.settings.step_reward=0", "learner.gamma=0.99", "speed=40") == (
        "outputs/maze1/mdac/v0_40/learner.gamma=0.99,maze.settings.step_reward=0/seed0"
    )
    # As typed, sorted: the order on the command line does not matter.
    assert run_dir("network.activation=tanh", "learner.tau=0.2") == run_dir(
        "learner.tau=0.2", "network.activation=tanh"
    )


def test_a_budget_or_interval_changed_on_resume_keeps_the_runs_directory():
    first = run_dir("learner.gamma=0.99", "train.episodes=3")
    assert run_dir("learner.gamma=0.99", "resume=true", "train.episodes=30") == first
    assert run_dir("learner.gamma=0.99", "checkpoint.interval=5", "train.frames=100") == first


def test_a_maze_budget_that_sets_the_runs_noise_schedule_names_the_run():
    """maze.noise_anneal_episodes is noise.anneal_episodes' default, which a resume keeps."""
    assert "maze.noise_anneal_episodes" not in dirname_excluded()
    assert run_dir("maze.noise_anneal_episodes=400") != run_dir()
    assert run_dir("maze.episodes=400") == run_dir()  # train.episodes' default: a budget


def test_the_keys_that_name_no_directory_are_those_a_resume_may_change():
    within = lambda key, section: key == section or key.startswith(section + ".")  # noqa: E731
    assert not any(within(k, i) for k in free_keys() for i in identity_keys())
    assert {"train.episodes", "train.frames", "eval", "checkpoint.interval", "device"} <= set(
        free_keys()
    )
    # Of what makes a run what it is, only what the template names is left out of the name.
    assert {k for k in identity_keys() if k in dirname_excluded()} == {
        "seed",
        "seeds",
        "speed",
        "maze.levels",
        "method",
        "worker",
        "reward",
    }


@pytest.mark.parametrize(
    "value", ["[64,64]", "[64,32]", "'my maze.yaml'", "mazes/mine.yaml", "/abs/mine.yaml"]
)
def test_an_override_with_odd_characters_names_a_safe_directory_of_its_own(value):
    key = "network.hidden" if value.startswith("[") else "maze.layout"
    part = run_dir(f"{key}={value}").split("/")[-2]
    assert re.fullmatch(r"[A-Za-z0-9._,=+-]+", part) and part.startswith(key + "=")
    others = {"[64,64]": "[64,32]", "[64,32]": "[64,64]"}.get(value, "mazes_mine.yaml")
    assert part != run_dir(f"{key}={others}").split("/")[-2]


def test_a_long_set_of_overrides_names_a_directory_of_bounded_length():
    long = [f"noise.per_module.{m}.sigma_init=0.{i}" for i, m in enumerate(["manager", "steer"])]
    long += ["learner.lr_actor=0.0003", "learner.lr_critic=0.0003", "learner.buffer_size=5000"]
    part = run_dir(*long).split("/")[-2]
    assert len(part) == OVERRIDES_MAX and part.startswith("learner.buffer_size=5000,")
    changed = run_dir(*long[:-1], "learner.buffer_size=6000").split("/")[-2]
    assert len(changed) == OVERRIDES_MAX and changed != part


def test_a_sweep_resumed_with_a_larger_budget_continues_each_job_in_its_own_directory(tmp_path):
    """The default launcher through train.py itself: two jobs that differ only in gamma, then
    the same sweep again with resume=true and one more episode."""
    sweep = ("-m", "method=ddpg", "learner.gamma=0.9,0.99", "eval.interval=1", *EAGER)
    train_py(*sweep, "train.episodes=2", f"hydra.sweep.dir={tmp_path}")
    train_py(*sweep, "train.episodes=3", "resume=true", f"hydra.sweep.dir={tmp_path}")
    for gamma in ("0.9", "0.99"):
        run = tmp_path / f"maze1/ddpg/v0_default/learner.gamma={gamma}/seed0"
        assert [int(r["episode"]) for r in rows(run / "episodes.csv")] == [1, 2, 3]
        summary = json.loads((run / "summary.json").read_text())
        assert [h["ended"]["episodes"] for h in summary["history"]] == [[2], [3]]
        assert f"gamma: {gamma}\n" in (run / "config.yaml").read_text()
    assert sorted(p.parent.name for p in tmp_path.rglob("checkpoint.pt")) == ["seed0", "seed0"]


def test_a_layout_file_names_its_run_and_the_run_says_its_budget_as_it_starts(
    tmp_path, write_layout, caplog
):
    """``maze.layout=my_maze.yaml``: the maze is my_maze (its directory, progress bar and
    report), unless the command names it; the budget is the maze group's (maze1's by
    default), said with the directory in the run's first line."""
    layout = write_layout("my_maze")
    cfg = compose(f"maze.layout={layout}")
    assert cfg.maze.name == "my_maze" and cfg.hydra.run.dir.startswith("outputs/my_maze/mdac/")
    assert run_dir(f"maze.layout={layout}", "maze.name=mine").startswith("outputs/mine/mdac/")
    assert run_dir("maze=maze3").startswith("outputs/maze3/mdac/")  # a shipped maze's own
    run = tmp_path / "run"
    with caplog.at_level(logging.INFO, logger="mdac.training.job"):
        train_job(run, f"maze.layout={layout}", "method=ddpg", "train.episodes=1")
    said = [r.getMessage() for r in caplog.records]
    assert said[0] == (
        f"training ddpg on my_maze ({layout}) at v0 40, train.episodes=1 (a seed), "
        f"noise.anneal_episodes=800; run directory: {run}"
    )
