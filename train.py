"""Train ddpg, double_ddpg or mdac on a maze.

    python train.py                                   # mdac on maze1, the paper's settings
    python train.py maze=maze2 method=double_ddpg speed=60 seed=3
    python train.py train.episodes=50                 # a short run
    python train.py ... resume=true                   # continue a stopped run (same command)
    python train.py maze.layout=my_maze.yaml          # your own layout file (docs/envs.md)
    python train.py -m seed=0,1,2 method=ddpg,mdac    # a Hydra multirun sweep
    python train.py seeds=16                          # 16 seeds in one process (batched)
    python train.py logger=wandb                      # Weights & Biases, offline by default
    python train.py -m +experiment=maze1_speeds       # a paper experiment (conf/experiment/)

Outputs go to the run directory Hydra names (see conf/config.yaml, hydra.run.dir):
episodes.csv, eval.csv, greedy_episode.csv, summary.json, checkpoint.pt, config.yaml, logs/;
with seeds > 1 each seed's CSVs and summary go to <run dir>/seed<k>/.

A refused command line, config or run (a value out of range, a layout that does not
validate, an unknown option, a run already in the directory) is one line on stderr and exit
status 2; Ctrl-C or SIGTERM during training checkpoints and says how to resume (exit status
128 + the signal's number). A traceback is a bug.
"""

from __future__ import annotations

import contextlib
import logging
import os
import shutil
import signal
import sys
import textwrap
from pathlib import Path

log = logging.getLogger("train")

USAGE_ERROR = 2  # the exit status of a refusal: the shell's "usage error"
INTERRUPTED = 128 + signal.SIGINT  # the shell's status of a Ctrl-C
HELP = ("--help", "-h")


def job(cfg) -> dict:
    """Hydra's task function: train the composed config in the run directory Hydra made (in
    a sweep, once per job). Only a bug leaves it as an exception."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    hydra_cfg = HydraConfig.get()
    run_dir = Path(hydra_cfg.runtime.output_dir)
    try:
        from mdac.composition import hydra_files, typed

        config = typed(cfg)  # checked before torch loads: a refused value costs a second
        from mdac.training.job import run_job  # torch: seconds, a Ctrl-C among them

        return run_job(config, run_dir, hydra_files(cfg, hydra_cfg))
    except BaseException as err:
        stop = sys.modules.get("mdac.training.stop")  # (not imported: not a Stopped)
        if stop is not None and isinstance(err, stop.Stopped):  # SIGTERM / Ctrl-C in the loop:
            log.error("%s", err)  # checkpointed; the shell's status for the signal
            raise SystemExit(128 + err.signum) from None
        _remove_if_empty(run_dir)
        if isinstance(err, KeyboardInterrupt):  # before the loop listens (imports, compiling)
            _leave(_interrupted(run_dir), INTERRUPTED)
        reason = refusal(err)
        if reason is None or hydra_cfg.mode == RunMode.MULTIRUN:  # a sweeper decides (a
            raise  # search records a refused trial and goes on); main says it if it stops
        _leave(reason, USAGE_ERROR)


def _remove_if_empty(run_dir: Path) -> None:
    """Hydra makes the run directory (and its train.log) before the job runs: a job refused
    before it wrote anything (its lock aside) leaves no empty run directory behind."""
    from mdac.record.directory import RunDirectory

    if RunDirectory(run_dir).is_empty():
        shutil.rmtree(run_dir, ignore_errors=True)


def _interrupted(run_dir: Path) -> str:
    from mdac.record.directory import RunDirectory

    if RunDirectory(run_dir).checkpoint.exists():
        return (
            f"interrupted (Ctrl-C) outside the training loop: {run_dir} keeps its last "
            "checkpoint; the same command with resume=true continues it"
        )
    return (
        f"interrupted (Ctrl-C) before the first checkpoint of {run_dir}: nothing to resume; "
        "the same command starts the run again"
    )


def refusal(err: BaseException) -> str | None:
    """The one line for an error that refuses the command, not a bug: the project's own
    checks (a config value, a layout, a checkpoint or run record, a busy or taken run
    directory) and Hydra's (an unknown group option or key, an override it cannot parse or
    type, a plugin that cannot be made for want of its package). None: a bug."""
    from hydra.errors import (
        CompactHydraException,
        InstantiationException,
        MissingConfigException,
    )
    from omegaconf.errors import OmegaConfBaseException

    from envs.layout import LayoutError
    from mdac.composition import missing_plugin
    from mdac.config import ConfigError, omegaconf_message

    if isinstance(err, MissingConfigException) and err.missing_cfg_file:
        return missing_plugin(err.missing_cfg_file, err.options)
    if isinstance(err, InstantiationException):  # a plugin's package missing, or its setting
        if isinstance(err.__cause__, ConfigError):
            return str(err.__cause__)
        return str(err) if isinstance(err.__cause__, ImportError) else None
    if isinstance(err, CompactHydraException):
        cause = err.__cause__
        if isinstance(cause, OmegaConfBaseException):  # the key first, then Hydra's words
            return f"{omegaconf_message(cause)} ({' '.join(str(err).split())})"
        return str(err)
    if isinstance(err, (ConfigError, LayoutError)):
        return str(err)
    from mdac.record.checkpoint import CheckpointError
    from mdac.record.files import UnreadableRun
    from mdac.record.lock import RunDirectoryBusy
    from mdac.training.start import RunExists

    if isinstance(err, (CheckpointError, UnreadableRun, RunDirectoryBusy, RunExists)):
        return str(err)
    return None


def _leave(message: str, status: int) -> None:
    print(f"train.py: {message}", file=sys.stderr, flush=True)
    raise SystemExit(status) from None


@contextlib.contextmanager
def _errors_raised():
    """Hydra prints an error outside the job (composing, a launcher, a sweeper) with a
    traceback and exits 1; told to raise it (its HYDRA_FULL_ERROR), ``main`` says it in one
    line where it is a refusal."""
    before = os.environ.get("HYDRA_FULL_ERROR")
    os.environ["HYDRA_FULL_ERROR"] = "1"
    try:
        yield
    finally:
        if before is None:
            del os.environ["HYDRA_FULL_ERROR"]
        else:
            os.environ["HYDRA_FULL_ERROR"] = before


def usage() -> str:
    """``--help``: the examples, conf/'s groups and every key of the schema with its default
    and its one-line help (``mdac.config.help``), without loading torch or composing."""
    from mdac.composition import config_groups, default_options
    from mdac.config.help import key_help

    head, _, rest = __doc__.partition("\n\n")
    examples, _, outputs = rest.partition("\n\n")
    defaults = default_options()
    lines = [
        "usage: python train.py [GROUP=OPTION ...] [KEY=VALUE ...]   "
        "(-m KEY=A,B,...: a sweep, one job a value)",
        "",
        head,
        "",
        examples,
        "",
        "Groups (conf/<group>/<option>.yaml; + adds one the defaults do not name):",
    ]
    for group, options in config_groups().items():
        default = defaults.get(group)
        if default and "${" in default:  # picked by the others (recipe_values: the recipe's)
            continue
        name = group if default else f"+{group}"
        listed = ", ".join(options) + (f" (default {default})" if default else "")
        lines += _row(f"  {name}=", listed)
    lines += ["", "Keys (the schema, mdac/config/; default after =):"]
    for key in key_help():
        lines += _row(f"  {key.key}={key.default}", key.help)
    lines += [
        "",
        outputs,
        "",
        "python train.py --cfg job prints the composed config (with your overrides);",
        "--hydra-help: Hydra's own flags. More: docs/training.md, docs/sweeps.md.",
    ]
    return "\n".join(lines)


def _row(name: str, text: str, column: int = 44, width: int = 100) -> list[str]:
    """``name`` and its ``text`` beside it, wrapped under the column (below, if too long)."""
    if not text:
        return [name]
    wrapped = textwrap.wrap(text, width - column)
    first = (
        [name.ljust(column) + wrapped[0]]
        if len(name) < column
        else [name, " " * column + wrapped[0]]
    )
    return first + [" " * column + line for line in wrapped[1:]]


def main() -> None:
    """``python train.py``: ``--help`` at once; else Hydra composes conf/ with the command
    line and runs ``job`` (or a sweep of jobs), every refusal one line (exit 2)."""
    if any(arg in HELP for arg in sys.argv[1:]):  # before Hydra and torch load
        print(usage())
        return
    try:
        import hydra

        from hydra_plugins.mdac_batched_launcher.batched_launcher import TASK_MARK
        from mdac.composition import CONF_DIR, CONF_NAME, register

        # hydra/launcher=batched trains this task's jobs as groups (run_jobs); any other task
        # it runs job by job, as Hydra's basic launcher would
        setattr(job, TASK_MARK, True)
        register()  # the schema (mdac/config/) conf/config.yaml is composed onto, its resolvers
        with _errors_raised():
            hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name=CONF_NAME)(job)()
    except KeyboardInterrupt:
        _leave(  # outside the loop of train.py's job: composing, a launcher's own loop
            "interrupted (Ctrl-C) outside the training loop: the same command with resume=true "
            "continues each job from its last checkpoint (one without starts afresh)",
            INTERRUPTED,
        )
    except Exception as err:
        reason = refusal(err)
        if reason is None:
            raise
        _leave(reason, USAGE_ERROR)


if __name__ == "__main__":
    main()
