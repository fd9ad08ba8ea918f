"""``python train.py`` as a user meets it: a refusal is one line and exit status 2, a missing
plugin names the extra that installs it, Ctrl-C says how to resume, ``--help`` gives every
key of the schema with its help. Each through train.py's ``__main__`` in this process."""

from __future__ import annotations

import importlib
import runpy
import signal
import sys
import tomllib

import pytest
from jobs import EAGER, ROOT, train_py

from mdac.composition import PLUGIN_EXTRAS, compose
from mdac.config.help import key_help

TINY = (*EAGER, "method=ddpg", "train.episodes=2")


def refused(capfd, *args: str) -> str:
    """What ``python train.py ARGS`` says on stderr, once it exited with the usage status."""
    capfd.readouterr()
    with pytest.raises(SystemExit) as exit_:
        train_py(*args)
    err = capfd.readouterr().err
    assert exit_.value.code == 2, err
    assert "Traceback" not in err
    return err


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("learner.gamma=1.5", "learner.gamma must be in [0, 1], got 1.5"),
        ("maze=maze9", "maze=maze9: not an option of maze (corridor, maze1, maze2, maze3)"),
        ("speed=fast", "speed: Value 'fast' of type 'str' could not be converted to Float"),
        ("train.bogus=1", "train.bogus: Key 'bogus' not in 'TrainConfig'"),
    ],
)
def test_a_refused_value_is_one_line_naming_it_and_exit_status_2(
    tmp_path, capfd, override, message
):
    err = refused(capfd, *TINY, override, f"hydra.run.dir={tmp_path / 'run'}")
    assert err.startswith("train.py: ") and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(
    ("override", "message"),
    [
        (
            "hydra.launcher.compact_at=2",
            "hydra.launcher.compact_at=2.0: expected a share in (0, 1)",
        ),
        ("hydra.launcher.max_group=0", "hydra.launcher.max_group=0: expected >= 1 or null"),
    ],
)
def test_a_refused_launcher_setting_is_one_line_before_any_job(tmp_path, capfd, override, message):
    sweep = tmp_path / "sweep"
    err = refused(
        capfd, "-m", "hydra/launcher=batched", *TINY, override, f"hydra.sweep.dir={sweep}"
    )
    assert err.startswith("train.py: ") and message in err and err.count("\n") == 1, err
    assert not sweep.exists()


def test_a_layout_file_that_is_missing_or_open_is_one_line(tmp_path, capfd, write_layout):
    missing = tmp_path / "nope.yaml"
    err = refused(capfd, *TINY, f"maze.layout={missing}", f"hydra.run.dir={tmp_path / 'a'}")
    assert err == f"train.py: layout file '{missing}' does not exist\n"
    walls = "[[[20, 20], [60, 20], [60, 160], [20, 160]]]"  # not closed
    layout = write_layout("open", walls=walls)
    err = refused(capfd, *TINY, f"maze.layout={layout}", f"hydra.run.dir={tmp_path / 'b'}")
    assert "walls[0] is an open polygon" in err and err.count("\n") == 1


def test_a_second_fresh_run_in_a_directory_is_one_line_saying_resume(tmp_path, capfd):
    run = f"hydra.run.dir={tmp_path}"
    train_py(*TINY, run)
    err = refused(capfd, *TINY, run)
    assert err.count("\n") == 1 and "already holds a run" in err and "resume=true" in err
    err = refused(capfd, *TINY, "learner.gamma=0.5", "resume=true", run)
    assert "learner.gamma: 0.9 -> 0.5" in err and err.count("\n") == 1


@pytest.mark.parametrize("config", sorted(PLUGIN_EXTRAS))
def test_a_launcher_that_is_not_installed_names_the_extra_that_installs_it(config, capfd):
    group, _, option = config.rpartition("/")
    try:
        compose(f"{group}={option}")
        pytest.skip(f"{option} is installed here")
    except Exception:
        pass
    err = refused(capfd, *TINY, f"{group}={option}")  # refused as Hydra composes
    extra = PLUGIN_EXTRAS[config]
    assert f"{group}={option}: not an option of {group} (basic" in err
    assert f"pip install -e '.[{extra}]'" in err and err.count("\n") == 1


def test_each_plugin_extra_is_an_extra_of_pyproject_that_holds_the_plugin():
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"
    ]
    for config, extra in PLUGIN_EXTRAS.items():
        package = f"hydra-{config.rpartition('/')[2].split('_')[0]}-launcher"
        assert any(dep.startswith(package) for dep in extras[extra]), (config, extra)


def test_ctrl_c_before_the_loop_listens_exits_130_saying_what_to_run(tmp_path, capfd, monkeypatch):
    """A Ctrl-C as the job starts (in a real terminal: while torch loads or compiles, before
    the loop's own handler checkpoints): the shell's status for SIGINT and one line saying
    what to run. The KeyboardInterrupt is raised where the job builds its env, the run
    directory locked: a signal from a thread would land wherever the main thread is (it
    was once swallowed under load, and the run trained on)."""
    import mdac.training.loop as loop

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(loop, "make_env", interrupted)
    run = tmp_path / "run"
    capfd.readouterr()
    with pytest.raises(SystemExit) as exit_:
        train_py(*TINY, "train.episodes=50", f"hydra.run.dir={run}")
    out, err = capfd.readouterr()
    assert exit_.value.code == 128 + signal.SIGINT
    assert "Traceback" not in out + err and "KeyboardInterrupt" not in out + err
    assert "interrupted (Ctrl-C)" in err
    assert "resume=true" in err or "starts the run again" in err


def test_help_lists_every_key_of_the_schema_with_its_help_and_examples(capsys):
    train_py("--help")
    text = capsys.readouterr().out
    keys = key_help()
    assert all(k.help for k in keys), [k.key for k in keys if not k.help]
    for k in keys:
        assert f"  {k.key}={k.default}" in text, k.key
    gamma = next(k for k in keys if k.key == "learner.gamma")
    assert (gamma.default, gamma.help) == ("0.9", "discount")
    assert "python train.py maze=maze2 method=double_ddpg" in text
    assert "maze=" in text and "corridor, maze1, maze2, maze3 (default maze1)" in text


@pytest.mark.parametrize("command", ["mdac.evaluate", "mdac.report", "mdac.export"])
def test_a_command_s_usage_names_it_as_it_is_run(command, capsys):
    main = importlib.import_module(command).main
    with pytest.raises(SystemExit) as exit_:
        main(["--help"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.startswith(f"usage: python -m {command} ")


def test_render_mazes_help_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", ["render_mazes.py", "--help"])
    with pytest.raises(SystemExit) as exit_:
        runpy.run_path(str(ROOT / "scripts" / "render_mazes.py"), run_name="__main__")
    assert exit_.value.code == 0 and list(tmp_path.iterdir()) == []
