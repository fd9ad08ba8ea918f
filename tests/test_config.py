"""Hydra config: every maze x method composes onto the one schema (mdac/config/); bad
values fail before training, by the key the user typed."""

from __future__ import annotations

import dataclasses

import pytest
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from mdac.composition import CONF_DIR, compose, without_hydra
from mdac.config import ConfigError, RunConfig, identity_keys, make_config
from mdac.methods import get_method


def cfg(*overrides):
    return without_hydra(compose(*overrides))


def settings(*overrides) -> RunConfig:
    """What train.py does: compose with Hydra, then the typed config (a section's own
    validation, e.g. the method's, raises ConfigError as train.py reports it)."""
    try:
        composed = cfg(*overrides)
    except (HydraException, OmegaConfBaseException) as err:  # a type, refused by the schema
        raise ConfigError(f"{err}\n{err.__cause__ or ''}") from None  # as Hydra prints it
    try:
        return OmegaConf.to_object(composed)
    except ValueError as err:
        raise ConfigError(str(err)) from None


@pytest.mark.parametrize("maze, episodes", [("maze1", 1000), ("maze2", 1000), ("maze3", 3000)])
@pytest.mark.parametrize("method", ["ddpg", "double_ddpg", "mdac"])
def test_every_maze_and_method_composes_with_the_papers_budget(maze, method, episodes):
    c = cfg(f"maze={maze}", f"method={method}")
    s = settings(f"maze={maze}", f"method={method}")
    assert isinstance(s, RunConfig)
    assert (s.maze.layout, s.method.name, s.train.episodes) == (maze, method, episodes)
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
    assert (s.speed, s.seed, s.train.episodes, s.maze.settings) == (60, 3, 7, {"max_steps": 50})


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
        # Types, refused by the schema as Hydra composes, naming the key as typed.
        (["speed=fast"], r"(?s)'fast'.*could not be converted to Float.*full_key: speed"),
        (["train.frames=abc"], r"(?s)'abc'.*converted to Integer.*full_key: train.frames"),
        (["train.episodes=2.5"], r"(?s)'2.5'.*converted to Integer.*full_key: train.episodes"),
        (["network.hidden=[100,x]"], r"(?s)'x'.*Integer.*full_key: network.hidden\[1\]"),
        (["train.progress=maybe"], r"(?s)'maybe' is not a valid bool.*full_key: train.progress"),
        (["threads=two"], r"(?s)'two'.*converted to Integer.*full_key: threads"),
        (["resume=perhaps"], r"(?s)'perhaps' is not a valid bool.*full_key: resume"),
        (["train.bogus=1"], r"(?s)Key 'bogus' not in 'TrainConfig'.*full_key: train.bogus"),
        (["threads=0"], r"^threads must be >= 1 or null, got 0"),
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
        (["learner.gamma=high"], r"(?s)'high'.*converted to Float.*full_key: learner.gamma"),
        (["learner.adam_betas=[0.9,1.5]"], r"learner.adam_betas must be two numbers in \[0, 1\)"),
        (["learner.adam_betas=[0.9]"], r"learner.adam_betas must be two numbers"),
        (["learner.adam_eps=0"], r"learner.adam_eps must be a finite number > 0"),
        (["network.activation=sigmoid"], r"network.activation='sigmoid': expected one of"),
        (["network.activation=1"], r"network.activation='1': expected one of"),
        (["reward.arrival=nan"], r"^reward.arrival must be finite, got nan"),
        (["reward.arrival=1e39"], r"reward.arrival=1e\+39: not a finite float32 number"),
    ],
)
def test_invalid_configs_fail_naming_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        settings(*overrides).check()


def test_the_schemas_defaults_are_the_default_run_that_conf_composes():
    """One declaration of each default: composing conf/ with no overrides gives exactly the
    schema's defaults (conf/ only picks the maze1, mdac and csv options), so code and tests
    that build ``RunConfig()`` without Hydra run what ``python train.py`` runs."""
    assert settings() == RunConfig() == make_config()
    assert settings().train.compile_update and settings().train.compile_physics


def test_every_group_option_fills_its_whole_section():
    """A maze or method option that left a key out would inherit maze1's or mdac's value
    from the schema without a word."""
    for group, section in (
        ("maze", "maze"),
        ("method", "method"),
        ("logger", "logger"),
        ("worker", "worker"),
        ("reward", "reward"),
    ):
        options = sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))
        for name in options:
            keys = set(OmegaConf.load(CONF_DIR / group / f"{name}.yaml")) - {"defaults"}
            fields = {f.name for f in dataclasses.fields(type(getattr(RunConfig(), section)))}
            if group == "logger":  # a backend's own keys; the rest have no meaning there
                assert keys <= fields and "backend" in keys, name
            else:
                assert keys == fields, (group, name, fields - keys)


def test_what_a_resume_must_share_is_marked_in_the_schema():
    assert identity_keys() == [
        "seed",
        "seeds",
        "speed",
        "maze.layout",
        "maze.settings",
        "maze.family",
        "maze.levels",
        "maze.family_parameters",
        "method",
        "train.num_envs",
        "train.updates_per_step",
        "train.stacked",
        "train.fused_update",
        "learner",
        "worker",
        "reward",
        "obs",
        "network",
        "noise",
    ]


def test_a_checkpoints_flat_settings_of_an_earlier_release_read_into_the_schema():
    from mdac.record.upgrade import stored_config

    old = {
        "maze": "maze3",
        "method": "ddpg",
        "speed": None,
        "seed": 0,
        "seeds": 5,
        "device": "cpu",
        "episodes": 3000,
        "frames": None,
        "num_envs": 1,
        "env_overrides": {},
        "compile_physics": True,
        "hidden": (100, 20),
        "learner": {"gamma": 0.9},
        "noise_anneal_episodes": 2400,
        "eval_interval": 10,
        "checkpoint_interval": 50,
        "progress": False,
    }
    s = stored_config(old)
    assert (s.maze.layout, s.maze.name, s.method.name, s.seeds) == ("maze3", "maze3", "ddpg", 5)
    assert (s.train.episodes, s.noise.anneal_episodes, s.network.hidden) == (3000, 2400, (100, 20))
    with pytest.raises(ConfigError, match="unknown training setting 'colour'"):
        stored_config({**old, "colour": 1})


def test_a_renamed_key_is_read_under_its_new_name_with_a_warning_naming_both(caplog):
    """train.fused_update is train.stacked's earlier name: a command that sets it runs the
    same run (in the directory it always named), and says which key to use now."""
    from mdac.composition import typed

    def run_dir(*overrides):
        return compose(*overrides).hydra.run.dir

    with caplog.at_level("WARNING", logger="mdac.config.sections"):
        old = typed(compose("train.fused_update=false"))
    assert "train.fused_update=false: the key is now train.stacked" in caplog.text
    assert old == typed(compose("train.stacked=false"))
    assert (old.train.stacked, old.train.fused_update) == (False, None)
    assert run_dir("train.fused_update=false") == (
        "outputs/maze1/mdac/v0_default/train.fused_update=false/seed0"
    )
    assert (
        run_dir("train.stacked=false") == "outputs/maze1/mdac/v0_default/train.stacked=false/seed0"
    )
    with pytest.raises(ConfigError, match="train.fused_update=true and train.stacked=false"):
        typed(compose("train.stacked=false", "train.fused_update=true"))


def test_a_config_recorded_under_a_renamed_key_reads_as_todays():
    from mdac.record.upgrade import renamed_keys, stored_config

    before = {"seed": 3, "train": {"fused_update": False, "episodes": 4}}
    assert renamed_keys(before) == {"seed": 3, "train": {"stacked": False, "episodes": 4}}
    assert before["train"]["fused_update"] is False  # the record read is left as it was
    today = {"train": {"stacked": True, "fused_update": None}}
    assert renamed_keys(today) == {"train": {"stacked": True}}
    assert stored_config(before).train.stacked is False
    assert stored_config({"fused_update": False, "maze": "maze1"}).train.stacked is False  # flat


def test_a_relative_layout_path_is_stored_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = settings("maze.layout=mine.yaml")
    assert s.maze.layout == str(tmp_path / "mine.yaml")


def test_unknown_maze_or_method_lists_the_options():
    from hydra.errors import MissingConfigException

    with pytest.raises(MissingConfigException, match="maze9"):
        cfg("maze=maze9")
    with pytest.raises(MissingConfigException, match="td3"):
        cfg("method=td3")


def test_a_layout_file_that_does_not_exist_is_named(tmp_path):
    from envs import LayoutError
    from mdac.training.builders import make_env

    s = settings(f"maze.layout={tmp_path / 'mine.yaml'}")
    with pytest.raises(LayoutError, match="mine.yaml"):
        make_env(s)


def test_a_run_with_a_switch_on_gets_its_own_directory():
    def run_dir(*overrides):
        return compose(*overrides).hydra.run.dir

    assert run_dir() == "outputs/maze1/mdac/v0_default/seed0"  # the paper's: as it always was
    assert run_dir("worker=td3", "obs.target=true", "speed=60") == (
        "outputs/maze1/mdac/td3-shared-target/v0_60/seed0"
    )
    assert (
        run_dir("reward=per_module", "seeds=5")
        == "outputs/maze1/mdac/ddpg-per_module/v0_default/seeds0-4"
    )
