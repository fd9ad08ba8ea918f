"""The recipe search (docs/tuning.md): hydra/sweeper=optuna over a real SQLite study, run
through train.py's own command line in this process, and the search presets. The sweeper's
tests need the `tune` extra: pip install -e ".[tune]"."""

from __future__ import annotations

import importlib
import json
import signal
import sys
from pathlib import Path

import pytest
import yaml
from jobs import EAGER, rows, train_py

from mdac.composition import typed

ROOT = Path(__file__).resolve().parents[1]


def importable(module: str) -> bool:
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True


needs_optuna = pytest.mark.skipif(
    not importable("optuna"), reason="needs optuna, the `tune` extra: pip install -e '.[tune]'"
)
# A small search on maze1: ddpg, one episode a trial, eager; the objective here a figure
# that differs between trials (untrained, every trial's validation success is 0).
SEARCH = (
    "-m",
    "hydra/sweeper=optuna",
    "hydra.sweeper.objective=validation.maze1.mean_return",
    "method=ddpg",
    "train.episodes=1",
    "validation.mazes=[maze1]",
    "learner.gamma=interval(0.5, 0.99)",
    "network.hidden=choice([8],[16])",
    *EAGER,
)


def study_of(sweep_dir: Path, name: str | None = None):
    import optuna

    return optuna.load_study(
        study_name=name or sweep_dir.name, storage=f"sqlite:///{sweep_dir}/study.db"
    )


def summary_of(trial_dir: Path) -> dict:
    return json.loads((trial_dir / "summary.json").read_text())


@needs_optuna
def test_a_search_keeps_its_study_in_the_sweep_dir_and_a_second_run_continues_it(tmp_path):
    import optuna
    from optuna.trial import TrialState

    sweep = tmp_path / "search"
    train_py(
        *SEARCH, f"hydra.sweep.dir={sweep}", "hydra.sweeper.n_trials=2", "hydra.sweeper.n_jobs=2"
    )
    study = study_of(sweep)
    first = study.get_trials()
    assert [t.number for t in first] == [0, 1]
    assert {t.state for t in first} == {TrialState.COMPLETE}
    for t in first:  # each trial's value is its run's, its run trained with its parameters
        run = sweep / f"trial{t.number}"
        assert t.user_attrs["directory"] == str(run)
        assert t.value == summary_of(run)["validation"]["maze1"]["mean_return"]
        config = yaml.safe_load((run / "config.yaml").read_text())
        assert config["learner"]["gamma"] == t.params["learner.gamma"]
        assert config["network"]["hidden"] == json.loads(t.params["network.hidden"])
    assert len({t.value for t in first}) > 1  # the figure tells trials apart

    train_py(
        *SEARCH, f"hydra.sweep.dir={sweep}", "hydra.sweeper.n_trials=3", "hydra.sweeper.n_jobs=2"
    )
    storage = f"sqlite:///{sweep}/study.db"
    assert [s.study_name for s in optuna.get_all_study_summaries(storage)] == [sweep.name]
    again = study_of(sweep).get_trials()
    assert [t.number for t in again] == [0, 1, 2]
    assert [(t.params, t.value) for t in again[:2]] == [(t.params, t.value) for t in first]
    assert again[2].params not in [t.params for t in first]  # not the first trials drawn anew
    for t in again[2:]:
        assert (
            t.value == summary_of(sweep / f"trial{t.number}")["validation"]["maze1"]["mean_return"]
        )

    # The report: every trial with its value and figures, and Optuna's figures as PNG.
    sys.path.insert(0, str(ROOT / "scripts"))
    from tune_report import main as tune_report

    report = tune_report([str(sweep)])
    out = Path(report["out"])
    table = rows(out / "trials.csv")
    assert [float(r["objective"]) for r in table] == [t.value for t in again]
    assert [float(r["learner.gamma"]) for r in table] == [t.params["learner.gamma"] for t in again]
    assert {r["maze1 success"] for r in table} == {"0.0"}
    for name in ("optimization_history.png", "param_importances.png"):
        assert (out / name).stat().st_size > 0, report["notes"]
    seconds = [summary_of(sweep / f"trial{t.number}")["seconds"] for t in again]
    # the batches of n_jobs=2: trials 0 and 1 in one process, then 2
    assert report["core_hours"] == pytest.approx((max(seconds[:2]) + seconds[2]) / 3600)
    figures = json.loads((out / "study.json").read_text())  # what the docs quote
    assert figures["core_hours"] == report["core_hours"] and figures["complete"] == 3
    assert figures["best_trial"] == study_of(sweep).best_trial.number
    best = yaml.safe_load((out / "best.yaml").read_text())
    assert best["trial"] == study_of(sweep).best_trial.number
    assert f"learner.gamma={again[best['trial']].params['learner.gamma']!r}" in best["overrides"]


@needs_optuna
def test_a_trial_killed_mid_run_is_run_again_into_its_directory_from_its_checkpoint(
    tmp_path, monkeypatch
):
    from optuna.trial import TrialState

    from hydra_plugins.mdac_optuna_sweeper._impl import SEARCH_ATTR
    from mdac.record.writer import RunWriter

    sweep = tmp_path / "search"
    command = (
        *SEARCH,
        f"hydra.sweep.dir={sweep}",
        "hydra.sweeper.n_trials=1",
        "train.episodes=2",
        "checkpoint.interval=1",
    )
    checkpoint = RunWriter.checkpoint

    def stop_after_the_first_checkpoint(self, payload):  # Ctrl-C as the first one is written
        checkpoint(self, payload)
        raise KeyboardInterrupt

    monkeypatch.setattr(RunWriter, "checkpoint", stop_after_the_first_checkpoint)
    with pytest.raises(SystemExit) as stopped:  # train.py: one line, the shell's status
        train_py(*command)
    assert stopped.value.code == 128 + signal.SIGINT
    monkeypatch.undo()
    (killed,) = study_of(sweep).get_trials()
    run = sweep / "trial0"
    assert killed.state == TrialState.RUNNING and (run / "checkpoint.pt").exists()
    assert len(rows(run / "episodes.csv")) == 1 and not (run / "summary.json").exists()

    elsewhere = study_of(sweep).ask()  # a trial another machine's search runs meanwhile
    elsewhere.set_user_attr(SEARCH_ATTR, "another sweep directory's id")

    train_py(*command)  # the same command again
    trial, other = study_of(sweep).get_trials()
    assert other.number == elsewhere.number and other.state == TrialState.RUNNING  # left alone
    assert trial.state == TrialState.COMPLETE and trial.params == killed.params
    summary = summary_of(run)
    assert trial.value == summary["validation"]["maze1"]["mean_return"]
    assert [r["episode"] for r in rows(run / "episodes.csv")] == ["1", "2"]  # each once
    assert [h["started"]["episodes"] for h in summary["history"]] == [[0], [1]]  # continued
    assert "- resume=true" in (run / ".hydra" / "overrides.yaml").read_text().splitlines()


@needs_optuna
def test_a_failing_trial_is_recorded_as_failed_and_the_search_goes_on(tmp_path):
    from optuna.trial import TrialState

    sweep = tmp_path / "search"
    train_py(
        *SEARCH,
        f"hydra.sweep.dir={sweep}",
        "learner.tau=interval(0.5, 1.5)",  # above 1 the run refuses its config
        "hydra.sweeper.sampler.name=RandomSampler",
        "hydra.sweeper.n_trials=4",
        "hydra.sweeper.n_jobs=2",
    )
    trials = study_of(sweep).get_trials()
    assert len(trials) == 4
    failed = [t.params["learner.tau"] > 1 for t in trials]
    assert [t.state == TrialState.FAIL for t in trials] == failed
    assert any(failed) and not all(failed)  # both kinds drawn: the search went on past one
    for t in trials:
        assert (sweep / f"trial{t.number}" / "summary.json").exists() != (
            t.state == TrialState.FAIL
        )


PRESETS = sorted(p.stem for p in (ROOT / "conf" / "experiment").glob("tune_*.yaml"))


def test_every_search_preset_searches_member_values_of_the_config_on_seeds_no_result_uses():
    from omegaconf import OmegaConf

    from mdac.composition import compose
    from mdac.config.members import is_member_value

    methods = ("ddpg", "double_ddpg", "mdac")
    worlds = ("corridor", "maze3", "maze3_switches")
    assert PRESETS == sorted(f"tune_{w}_{m}" for w in worlds for m in methods)
    budgets = {}
    for name in PRESETS:
        cfg = compose(f"+experiment={name}")
        sweeper = cfg.hydra.sweeper
        assert sweeper._target_.endswith("OptunaSweeper") and sweeper.direction == "maximize"
        assert sweeper.objective == "validation.objective" and sweeper.study_name == name
        absent = object()
        for key in sweeper.params:  # a key of the schema (a value, a section or a group)
            assert OmegaConf.select(cfg, key.lstrip("+"), default=absent) is not absent, key
            # ... that may differ inside a stack: a batch of trials trains as one process
            assert is_member_value(key.lstrip("+")), key
        config = typed(cfg)  # the preset's fixed settings are a valid run
        assert not set(config.seed_list) & set(range(10))  # results are reported on 0-9
        assert config.validation.enabled and config.threads == 1
        if config.maze.family is not None:
            assert config.validation.levels > 0 and config.maze.levels == "infinite"
        world = next(w for w in worlds if name in (f"tune_{w}_{m}" for m in methods))
        budget = (sweeper.n_trials, sweeper.n_jobs, config.train.episodes, config.train.frames)
        budget += (config.seeds,)
        assert budgets.setdefault(world, budget) == budget  # every method the same budget


@needs_optuna
def test_a_search_preset_runs_its_trials_on_its_validation_objective(tmp_path):
    from optuna.trial import TrialState

    sweep = tmp_path / "search"
    train_py(
        "-m",
        "+experiment=tune_maze3_double_ddpg",
        f"hydra.sweep.dir={sweep}",
        "hydra.sweeper.n_trials=1",
        "train.episodes=1",
        "learner.buffer_size=1000",  # fixed here: the search would try memories to 300,000
        *EAGER,
    )
    (trial,) = study_of(sweep, "tune_maze3_double_ddpg").get_trials()
    assert trial.state == TrialState.COMPLETE
    summary = summary_of(sweep / "trial0")
    assert summary["seeds"] == [100, 101, 102]
    assert trial.value == summary["validation"]["objective"]
    assert set(summary["validation"]) == {"objective", "maze3"}
    assert "learner.buffer_size" not in trial.params and "reward.progress.speed" in trial.params


def test_without_optuna_the_sweeper_names_the_tune_extra(monkeypatch):
    from hydra_plugins.mdac_optuna_sweeper.optuna_sweeper import OptunaSweeper

    monkeypatch.setitem(sys.modules, "optuna", None)  # as if it were not installed
    monkeypatch.delitem(sys.modules, "hydra_plugins.mdac_optuna_sweeper._impl", raising=False)
    with pytest.raises(ImportError, match=r"pip install -e '\.\[tune\]'"):
        OptunaSweeper()
