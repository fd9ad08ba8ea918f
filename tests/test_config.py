"""Hydra config: every maze x method composes; bad values fail before training, by name."""

from __future__ import annotations

import dataclasses

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import train
from mdac.hierarchy import get_method
from mdac.training import ConfigError, TrainSettings, settings_from_config

CONF = str((__import__("pathlib").Path(train.__file__).parent / "conf").resolve())


def cfg(*overrides):
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose("config", overrides=list(overrides))


def settings(*overrides) -> TrainSettings:
    return settings_from_config(OmegaConf.to_container(cfg(*overrides), resolve=True))


@pytest.mark.parametrize("maze, episodes", [("maze1", 1000), ("maze2", 1000), ("maze3", 3000)])
@pytest.mark.parametrize("method", ["ddpg", "double_ddpg", "mdac"])
def test_every_maze_and_method_composes_with_the_papers_budget(maze, method, episodes):
    c = cfg(f"maze={maze}", f"method={method}")
    s = settings(f"maze={maze}", f"method={method}")
    assert isinstance(s, TrainSettings)
    assert (s.maze, get_method(s.method).name, s.episodes) == (maze, method, episodes)
    assert s.learner.buffer_size == 1000 and s.learner.batch_size == 16
    assert (s.learner.gamma, s.learner.tau, s.learner.lr_actor) == (0.9, 0.1, 1e-4)
    assert s.network.hidden == (100, 20) and s.network.activation == "relu"
    assert OmegaConf.select(c, "hydra.job.chdir") is None or not c.hydra.job.chdir


def test_overrides_select_speed_seed_and_shorten_the_run():
    s = settings(
        "maze=maze2",
        "method=double_ddpg",
        "speed=60",
        "seed=3",
        "train.episodes=7",
        "maze.settings.max_steps=50",
    )
    assert (s.speed, s.seed, s.episodes, s.env_overrides) == (60, 3, 7, {"max_steps": 50})


def test_method_configs_match_the_built_in_methods():
    for name in ("ddpg", "double_ddpg", "mdac"):
        assert get_method(OmegaConf.to_container(cfg(f"method={name}").method)) == get_method(name)


@pytest.mark.parametrize(
    "overrides, message",
    [
        (["speed=0"], "speed must be > 0"),
        (["speed=-5"], "speed must be > 0"),
        (["train.episodes=-1"], r"train.episodes must be >= 1"),
        (["train.frames=0"], r"train.frames must be >= 1"),
        (["train.num_envs=0"], r"train.num_envs must be >= 1"),
        (["network.hidden=[]"], r"network.hidden=\[\]"),
        (["noise.sigma_init=0.1", "noise.sigma_end=0.5"], "sigma_end <= sigma_init"),
        (["method.gate=sometimes"], r"gate='sometimes', expected one of"),
        (["method.modules=[steer]"], r"gate 'manager' goes with modules"),
        # Types, named by the key as typed (each was a bare TypeError before).
        (["speed=fast"], r"speed='fast': expected a number or null"),
        (["speed='60'"], r"speed='60': expected a number or null"),
        (["train.frames=abc"], r"train.frames='abc': expected an integer or null"),
        (["train.episodes=2.5"], r"train.episodes=2.5: expected an integer"),
        (["network.hidden=[100,x]"], r"network.hidden\[1\]='x': expected an integer"),
        (["train.progress=maybe"], r"train.progress='maybe': expected true or false"),
        # Ranges, by the config key (not the settings field).
        (["seeds=0"], r"^seeds must be >= 1, got 0"),
        (["eval.interval=-1"], r"^eval.interval must be >= 0, got -1"),
        (["checkpoint.interval=-2"], r"^checkpoint.interval must be >= 0"),
        (["seed=-1"], r"^seed must be in \[0, 2\^32 - seeds\), got -1"),
        # The learner's values (none was checked before).
        (
            ["learner.batch_size=5000"],
            r"learner.batch_size must be in \[1, learner.buffer_size = 1000\]",
        ),
        (["learner.batch_size=0"], r"learner.batch_size must be in \[1,"),
        (["learner.buffer_size=0"], r"learner.buffer_size must be >= 1, got 0"),
        (["learner.gamma=nan"], r"learner.gamma must be in \[0, 1\], got nan"),
        (["learner.gamma=1.5"], r"learner.gamma must be in \[0, 1\]"),
        (["learner.tau=5"], r"learner.tau must be in \(0, 1\], got 5"),
        (["learner.tau=0"], r"learner.tau must be in \(0, 1\]"),
        (["learner.lr_actor=-1"], r"learner.lr_actor must be a finite number > 0, got -1"),
        (["learner.lr_critic=inf"], r"learner.lr_critic must be a finite number > 0"),
        (["learner.gamma=high"], r"learner.gamma='high': expected a number"),
        (["learner.adam_betas=[0.9,1.5]"], r"learner.adam_betas must be two numbers in \[0, 1\)"),
        (["learner.adam_betas=[0.9]"], r"learner.adam_betas must be two numbers"),
        (["learner.adam_eps=0"], r"learner.adam_eps must be a finite number > 0"),
        (["network.activation=sigmoid"], r"network.activation='sigmoid': expected one of"),
        (["network.activation=1"], r"network.activation=1: expected a string"),
    ],
)
def test_invalid_configs_fail_naming_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        settings(*overrides).check()


def test_every_setting_names_a_key_that_the_config_has():
    """The settings' field metadata is the one list of config keys they are read from."""
    c = OmegaConf.to_container(cfg(), resolve=True)
    for f in dataclasses.fields(TrainSettings):
        assert OmegaConf.select(OmegaConf.create(c), f.metadata["key"]) is not None or (
            f.metadata["key"] in ("speed", "train.frames")  # null by default
        ), f.metadata["key"]


def test_a_relative_layout_path_is_stored_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = settings("maze.layout=mine.yaml")
    assert s.maze == str(tmp_path / "mine.yaml")


def test_unknown_maze_or_method_lists_the_options():
    from hydra.errors import MissingConfigException

    with pytest.raises(MissingConfigException, match="maze9"):
        cfg("maze=maze9")
    with pytest.raises(MissingConfigException, match="td3"):
        cfg("method=td3")


def test_a_layout_file_that_does_not_exist_is_named(tmp_path):
    from envs import LayoutError
    from mdac.training import make_env

    s = settings(f"maze.layout={tmp_path / 'mine.yaml'}")
    with pytest.raises(LayoutError, match="mine.yaml"):
        make_env(s)
