"""Hydra config: every maze x method composes; bad values fail before training, by name."""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import train
from mdac.hierarchy import get_method
from mdac.training import TrainSettings

CONF = str((__import__("pathlib").Path(train.__file__).parent / "conf").resolve())


def cfg(*overrides):
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose("config", overrides=list(overrides))


@pytest.mark.parametrize("maze, episodes", [("maze1", 1000), ("maze2", 1000), ("maze3", 3000)])
@pytest.mark.parametrize("method", ["ddpg", "double_ddpg", "mdac"])
def test_every_maze_and_method_composes_with_the_papers_budget(maze, method, episodes):
    c = cfg(f"maze={maze}", f"method={method}")
    s = train.settings_from_config(c)
    assert isinstance(s, TrainSettings)
    assert (s.maze, get_method(s.method).name, s.episodes) == (maze, method, episodes)
    assert s.learner.buffer_size == 1000 and s.learner.batch_size == 16
    assert (s.learner.gamma, s.learner.tau, s.learner.lr_actor) == (0.9, 0.1, 1e-4)
    assert s.hidden == (100, 20)
    assert OmegaConf.select(c, "hydra.job.chdir") is None or not c.hydra.job.chdir


def test_overrides_select_speed_seed_and_shorten_the_run():
    s = train.settings_from_config(
        cfg(
            "maze=maze2",
            "method=double_ddpg",
            "speed=60",
            "seed=3",
            "train.episodes=7",
            "maze.settings.max_steps=50",
        )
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
    ],
)
def test_invalid_configs_fail_naming_the_key(overrides, message):
    with pytest.raises(ValueError, match=message):
        train.settings_from_config(cfg(*overrides)).check()


def test_unknown_maze_or_method_lists_the_options():
    from hydra.errors import MissingConfigException

    with pytest.raises(MissingConfigException, match="maze9"):
        cfg("maze=maze9")
    with pytest.raises(MissingConfigException, match="td3"):
        cfg("method=td3")


def test_a_layout_file_that_does_not_exist_is_named(tmp_path):
    from envs import LayoutError
    from mdac.training import make_env

    s = train.settings_from_config(cfg(f"maze.layout={tmp_path / 'mine.yaml'}"))
    with pytest.raises(LayoutError, match="mine.yaml"):
        make_env(s)
