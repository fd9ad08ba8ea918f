"""Every command README.md and docs/*.md show, checked as written, so the docs cannot drift
from the code.

    python scripts/check_doc_commands.py           # quick: each command parsed and composed
    python scripts/check_doc_commands.py --all     # each one also run end to end, tiny budgets
    python scripts/check_doc_commands.py --list    # the commands found: where, and their kind
    python scripts/check_doc_commands.py --only sweeps.md   # those whose place or text has it

The commands: each command of a ```bash block (a line ending in a backslash goes on, a
comment ends it, a line of only a comment is dropped, quotes, a here-document or a loop open
across lines make one command), and each inline `python ...` or `pip ...` span of the prose
(an inline span with no arguments names a module or script: it must exist). A block without
a language whose lines are commands is refused: mark it ```bash. The rendered docs are read,
not docs/templates/ (scripts/render_docs.py --check keeps the two the same).

Quick (.ci/run runs it: one process, nothing trained; 36 s for the 120 commands on the
2-core development machine with a search busy on the other core, OMP_NUM_THREADS=1):

- ``python train.py ARGS``: Hydra's own command line, sweeper and launcher settings from ARGS,
  in this process; each job of the sweep's first batch that takes a swept value no job
  before it took (``covering``: every value once, 7 of a 5 x 3 sweep's 15) composed, typed
  (the schema's checks, ``RunConfig.check``) and its world built, in place of training. A
  sweep override Hydra refuses, a key the schema lacks or a value out of range fails here.
- ``python -m mdac.<x> ARGS``, ``python scripts/<x>.py ARGS``: the module run in this
  process up to its argument parser, which parses ARGS and stops it before it works.
- ``python -c CODE``: run (the docs' one is a short rollout).
- ``pip install -e ".[extra]"``: every extra is one of pyproject.toml's.
- ``python -m pytest ARGS``: the paths it names exist, its -m markers are declared.
- anything else (``mkdir``, ``cp``): its shell syntax (``bash -n``); ``--all`` runs it.

``--all`` (tests/test_doc_commands.py under ``-m slow``, one test a doc; under an hour for
all of them on that machine) also runs each distinct command as a user would, every job of
a sweep, in a fresh folder of its own, with a tiny budget appended (``TINY``); what it reads
(a run, a sweep) is made first by the command that makes it (``FIXTURES``, with the same
budget) and copied in, and the committed docs/ it names are copied from the checkout. pip
commands are not run (they install; CI's set-up runs README's own), pytest commands collect
only. A command that needs an extra that is not installed is skipped, naming it.

Placeholders (``RUN``, ``...``, ``DIR``, ``<...>``) are replaced as ``PLACEHOLDERS`` says, each
with its reason; ``SKIPPED`` lists the commands not checked at all, ``NOT_RUN`` those only the
quick part checks, each with its reason. A command with a placeholder neither handles fails,
and so does an entry of those lists that no doc has any more.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import importlib.metadata
import importlib.util
import io
import logging
import os
import re
import runpy
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
import warnings
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = (ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")))
COMMAND_LANGUAGES = {"bash", "sh", "shell"}
# The first words of a command: a block without a language that starts a line with one is a
# block of commands that is not marked as one.
COMMAND_WORDS = {"python", "python3", "pip", "git", "mkdir", "cp"}
RUN_DIR = "outputs/maze1/mdac/v0_default/seed0"  # what `python train.py` writes
LEVEL_RUN_DIR = "outputs/corridor_levels200/mdac/v0_default/seed0"

# (as written, what the check puts in its place, why): applied in order to every command.
PLACEHOLDERS = (
    (
        "python train.py ... resume=true",
        "python train.py resume=true",
        "`...`: the overrides of the stopped run; the default run's are none",
    ),
    (
        r"\bRUN\b",
        LEVEL_RUN_DIR,
        "a run trained on levels: the one `python train.py maze=corridor maze.levels=200 "
        "method=mdac` writes (README, generalization.md)",
    ),
    (
        r"(?<![\w/.])\.\.\./policy\.",
        f"{RUN_DIR}/export/policy.",
        "the export of the run the lines above export (docs/export.md)",
    ),
    (r"\bDIR\b", "generated", "any new folder"),
    (r"<old checkout>", str(ROOT), "another checkout of mdac: this one stands in"),
    (r"<partition>", "debug", "the cluster's partition"),
    (
        r" \[device=cuda hydra\.launcher\.gpus_per_node=1\]",
        "",
        "optional (a GPU node); device=cuda needs a GPU",
    ),
)
# Placeholders left after PLACEHOLDERS: "...", <name>, an optional [--flag ...], a choice
# a|b, and in a simple command a capitalised word standing for a value (method=M; in a
# compound one it may end a here-document).
UNHANDLED = re.compile(r"\.\.\.|<[^<>\s]*>|(^|\s)\[|[\w-]\|[\w-]")
VALUE_WORD = re.compile(r"(^|[\s=])[A-Z][A-Z_]*(?=\s|$)")

# Commands (by how their text starts) the check does not run at all, each with its reason.
SKIPPED = {
    "python -m mdac.report <sweep dir> [--out DIR --keep-runs]": (
        "a synopsis of the report's options; each is in a command checked here"
    ),
    "python -m mdac.evaluate RUN_DIR [--episodes N] [--video gif|mp4]": (
        "a synopsis of evaluate's options; each is in a command checked here"
    ),
    "python -m mdac.evaluate <run>/seed<k>": "a synopsis: a seed's folder of a seed-batched run",
    "python -m mdac.report <both sweeps' jobs>": (
        "a folder of both generalization sweeps' jobs; the report's options are checked on "
        "multirun/generalization above it"
    ),
    "python train.py method=M": (
        "M stands for each method; method=ddpg, double_ddpg and mdac are checked"
    ),
    "git worktree add /tmp/mdac-before": (
        "the performance measurement's recipe: a checkout of an old commit, timed for minutes"
    ),
    "for tree in /tmp/mdac-before": (
        "the performance measurement's recipe: minutes of benchmarks on two checkouts"
    ),
    "git worktree add --detach /tmp/mdac-base": (
        "the side-by-side measurement's recipe: a checkout of the commit compared with"
    ),
}
# Commands the quick part checks and --all does not run, each with its reason.
NOT_RUN = {
    "python scripts/bench_pair.py --base /tmp/mdac-base": (
        "needs the second checkout the command before it makes, and two free cores for "
        "minutes; its options are parsed here"
    ),
    "python train.py -m +experiment=maze3_methods hydra/launcher=submitit_slurm": (
        "needs a SLURM cluster; hydra/launcher=submitit_local runs the same path "
        "(tests/test_launchers.py)"
    ),
}
# What --all appends to a command so that it runs in seconds: the same options a test uses.
TRAIN_TINY = (
    "train.episodes=1",
    "train.compile_update=false",
    "train.compile_physics=false",
    "train.progress=false",
    "eval.interval=0",
)
SEARCH = re.compile(r"\+experiment=tune_|hydra/sweeper=optuna")  # a recipe search (Optuna)
SEARCH_TINY = ("hydra.sweeper.n_trials=2", "hydra.sweeper.n_jobs=2")
TINY = {
    "train.py": TRAIN_TINY,
    "mdac.evaluate": ("--episodes", "1"),
    "mdac.report": ("--test-levels", "1"),
    "scripts/bench_env.py": (
        *("--mazes", "maze1", "--batch-sizes", "1", "--modes", "eager", "--seconds", "0.05"),
    ),
    "scripts/bench_train.py": (
        *("--mazes", "maze1", "--methods", "mdac", "--paths", "fused", "--seeds"),
        *("--frames", "20", "--warmup", "5", "--no-peer", "--skip-full"),
    ),
    "scripts/bench_export.py": ("--calls", "3", "--warmup", "1"),
    "scripts/drive_exported.py": ("--episodes", "1"),
    "scripts/family_stats.py": ("--levels", "3"),
    "scripts/fixed_seed_runs.py": ("--only", "mdac/stacked"),
    "scripts/reactive_limits.py": ("--speeds", "30", "--turns", "5", "--mazes", "maze1"),
    "scripts/speed_limits.py": ("--beam", "200"),
    "scripts/render_docs.py": ("--check",),  # renders without writing the checkout's docs
}
# What --all makes before a command that reads it (a path its words start with), by the
# commands that make it, with the same tiny budget, once, then copies into its folder.
FIXTURES = {
    RUN_DIR: (
        "python train.py",
        f"python -m mdac.export {RUN_DIR} --format pt2",
        f"python -m mdac.export {RUN_DIR} --format onnx",
    ),
    LEVEL_RUN_DIR: ("python train.py maze=corridor maze.levels=200 method=mdac",),
    "multirun/maze1_methods": ("python train.py -m +experiment=maze1_methods",),
    "multirun/maze1_speeds": ("python train.py -m +experiment=maze1_speeds",),
    "multirun/maze2_methods": ("python train.py -m +experiment=maze2_methods",),
    "multirun/maze3_methods": ("python train.py -m +experiment=maze3_methods",),
    "multirun/extensions": ("python train.py -m +experiment=extensions threads=1",),
    "multirun/generalization": ("python train.py -m +experiment=generalization threads=1",),
    "multirun/tune_maze3_mdac": ("python train.py -m +experiment=tune_maze3_mdac",),
    "multirun/recipe_maze3": ("python train.py -m +experiment=recipe_maze3",),
    "multirun/recipe_maze3_arrival": ("python train.py -m +experiment=recipe_maze3_arrival",),
    "multirun/recipe_maze3_anneal": ("python train.py -m +experiment=recipe_maze3_anneal",),
    "multirun/recipe_maze2": ("python train.py -m +experiment=recipe_maze2",),
    "multirun/recipe_maze3_preactivation": (
        "python train.py -m +experiment=recipe_maze3_preactivation",
    ),
    "multirun/recipe_corridor": ("python train.py -m +experiment=recipe_corridor",),
    "multirun/recipe_maze1": ("python train.py -m +experiment=recipe_maze1",),
    "multirun/recipe_maze3_long": ("python train.py -m +experiment=recipe_maze3_long",),
    "multirun/recipe_maze2_preactivation": (
        "python train.py -m +experiment=recipe_maze2_preactivation",
    ),
    "multirun/recipe_maze3_lr_anneal": (
        "python train.py -m +experiment=recipe_maze3_lr_anneal hydra.sweeper.params.method=mdac",
    ),
    "multirun/recipe_maze3_switches": (
        "python train.py -m +experiment=recipe_maze3_switches hydra.sweeper.params.method=mdac",
    ),
    "multirun/recipe_maze2_lr_anneal": (
        "python train.py -m +experiment=recipe_maze2_lr_anneal hydra.sweeper.params.method=mdac",
    ),
    "multirun/recipe_maze2_lr_anneal_fresh": (
        "python train.py -m +experiment=recipe_maze2_lr_anneal_fresh "
        "hydra.sweeper.params.method=mdac",
    ),
    "multirun/recipe_maze3_switches_lr_anneal_long": (
        "python train.py -m +experiment=recipe_maze3_switches_lr_anneal_long "
        "hydra.sweeper.params.method=mdac",
    ),
    "multirun/recipe_corridor_lr_anneal": (
        "python train.py -m +experiment=recipe_corridor_lr_anneal",
    ),
    "multirun/recipe_corridor_long": ("python train.py -m +experiment=recipe_corridor_long",),
    "multirun/recipe_maze3_clock": (
        "python train.py -m +experiment=recipe_maze3_clock hydra.sweeper.params.method=mdac",
    ),
    "multirun/reward_check": (
        "python train.py -m maze=maze1 method=mdac speed=40 seeds=5 learner.gamma=0.99 "
        "hydra.sweep.dir=multirun/reward_check",
    ),
    "tmp/export_check/run": (
        "python train.py train.episodes=50 hydra.run.dir=/tmp/export_check/run",
    ),
    "before.json": ("python scripts/fixed_seed_runs.py --out before.json",),
}
# Files a command names that a doc shows: (the doc, the first line of its block).
FILES = {"my_maze.yaml": ("docs/envs.md", "name: my_maze")}
# A command that uses one of these needs that extra of pyproject.toml installed.
NEEDS = (
    (re.compile(r"hydra/launcher=(joblib|submitit)"), "sweeps"),
    (re.compile(r"hydra/launcher=ray"), "ray"),
    (SEARCH, "tune"),
    (re.compile(r"tune_report\.py"), "tune"),
    (re.compile(r"--format onnx|\.onnx\b"), "export"),
    (re.compile(r"logger=tensorboard"), "tensorboard"),
)


# ---------------------------------------------------------------------------------------
# Extraction


@dataclasses.dataclass(frozen=True)
class Command:
    where: str  # "docs/sweeps.md:39"
    text: str  # as written: comments out, continued lines joined (a compound one keeps its lines)
    inline: bool = False  # an inline span of the prose


def strip_comment(line: str) -> str:
    """``line`` without its shell comment (a ``#`` outside quotes that starts a word)."""
    quote, escaped = None, False
    for i, ch in enumerate(line):
        if escaped:
            escaped = False
        elif ch == "\\" and quote != "'":
            escaped = True
        elif quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip()
    return line.rstrip()


def _incomplete(text: str) -> bool:
    """Whether bash reads ``text`` as a command not yet ended (an open quote, here-document,
    loop or parenthesis): ``bash -n`` parses without running."""
    done = subprocess.run(["bash", "-n"], input=text + "\n", capture_output=True, text=True)
    err = done.stderr
    return "unexpected end of file" in err or "unexpected EOF" in err or "here-document" in err


def split_commands(body: str, first_line: int) -> Iterator[tuple[int, str]]:
    """The commands of a block of shell lines, each with the line it starts on."""
    pending: list[str] = []
    start = first_line
    for number, line in enumerate(body.splitlines(), first_line):
        if not pending and (not line.strip() or line.lstrip().startswith("#")):
            continue
        if not pending:
            start = number
        pending.append(line)
        if line.rstrip().endswith("\\") or _incomplete("\n".join(pending)):
            continue
        yield start, _joined(pending)
        pending = []
    if pending:
        yield start, _joined(pending)


def _joined(lines: list[str]) -> str:
    """A command's lines as one: each without its comment, a backslash-newline a space. A
    command whose lines do not all continue (a here-document, a loop) keeps them as written."""
    parts = [strip_comment(line) for line in lines]
    if not all(part.endswith("\\") for part in parts[:-1]):
        return "\n".join(lines).strip()
    return " ".join(part.removesuffix("\\").strip() for part in parts).strip()


FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>```+|~~~+)[ \t]*(?P<lang>[\w+-]*)")
INLINE = re.compile(r"(?<!`)`([^`]+)`(?!`)")


def fenced_blocks(text: str) -> tuple[list[tuple[int, str, str]], list[tuple[int, str]]]:
    """A Markdown text's fenced blocks, each as (its first body line's number, its language,
    its body), and its other lines as (number, line), a fence left as a blank line."""
    lines = text.splitlines()
    blocks, prose = [], []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            prose.append((i + 1, lines[i]))
            i += 1
            continue
        indent, fence = len(m["indent"]), m["fence"]
        j = i + 1
        while j < len(lines) and not re.match(rf"^[ \t]*{re.escape(fence)}[ \t]*$", lines[j]):
            j += 1
        body = "\n".join(_dedent(line, indent) for line in lines[i + 1 : j])
        blocks.append((i + 2, m["lang"].lower(), body))
        prose.append((i + 1, ""))  # a fence ends a paragraph
        i = j + 1
    return blocks, prose


def extract(path: Path, text: str | None = None) -> tuple[list[Command], list[str]]:
    """The commands of one Markdown file, in order, and the problems found reading it."""
    text = path.read_text() if text is None else text
    name = _display(path)
    commands: list[Command] = []
    problems: list[str] = []
    blocks, prose = fenced_blocks(text)
    for first, lang, body in blocks:
        if lang in COMMAND_LANGUAGES:
            for number, command in split_commands(body, first):
                commands.append(Command(f"{name}:{number}", command))
        elif not lang and _looks_like_commands(body):
            problems.append(
                f"{name}:{first - 1}: a block of commands without a language: mark it ```bash"
            )
    for number, paragraph in _paragraphs(prose):
        for m in INLINE.finditer(paragraph):
            span = " ".join(m[1].split())
            if span.split(" ", 1)[0] in ("python", "python3") or span.startswith("pip "):
                line = number + paragraph.count("\n", 0, m.start())
                commands.append(Command(f"{name}:{line}", span, inline=True))
    commands.sort(key=lambda c: int(c.where.rsplit(":", 1)[1]))
    return commands, problems


def _dedent(line: str, indent: int) -> str:
    """A fenced line without the fence's own indentation (a list item's block)."""
    return line[indent:] if not line[:indent].strip() else line.lstrip()


def _looks_like_commands(body: str) -> bool:
    words = [line.split()[0] for line in body.splitlines() if line.strip()]
    return any(w in COMMAND_WORDS for w in words)


def _paragraphs(prose: list[tuple[int, str]]) -> Iterator[tuple[int, str]]:
    """Runs of non-blank prose lines (an inline span may wrap inside one), each with its
    first line's number."""
    run: list[tuple[int, str]] = []
    for number, line in [*prose, (0, "")]:
        if line.strip():
            run.append((number, line))
        elif run:
            yield run[0][0], "\n".join(text for _, text in run)
            run = []


def _display(path: Path) -> str:
    try:
        return path.resolve().relative_to(ROOT).as_posix()
    except ValueError:
        return str(path)


# ---------------------------------------------------------------------------------------
# What each command is


@dataclasses.dataclass
class Plan:
    command: Command
    text: str  # placeholders replaced
    kind: str  # train, module, script, python-c, pytest, pip, reference, shell
    argv: list[str] | None  # the words (None: a compound shell command)
    skip: str | None = None  # why it is not checked
    not_run: str | None = None  # why --all does not run it
    needs: str | None = None  # the extra it needs


def plan(command: Command, used: set[str] | None = None) -> Plan:
    """What ``command`` is and how it is checked. ``used`` collects the keys of SKIPPED and
    NOT_RUN that matched."""
    used = set() if used is None else used
    for key, reason in SKIPPED.items():
        if command.text.startswith(key):
            used.add(key)
            return Plan(command, command.text, "skipped", None, skip=reason)
    text = command.text
    for pattern, replacement, _why in PLACEHOLDERS:
        text = re.sub(pattern, replacement, text)
    text = _tmp_to_here(text)
    argv = _words(text)
    if UNHANDLED.search(text) or (argv is not None and VALUE_WORD.search(text)):
        return Plan(command, text, "placeholder", argv)
    result = Plan(command, text, _kind(argv, command.inline), argv)
    for key, reason in NOT_RUN.items():
        if command.text.startswith(key):
            used.add(key)
            result.not_run = reason
    for pattern, extra in NEEDS:
        if pattern.search(text):
            result.needs = extra
    return result


def _tmp_to_here(text: str) -> str:
    """An absolute /tmp/ path as a folder of the check's own (tmp/ in its working folder)."""
    return re.sub(r"(^|[\s=])/tmp/", r"\1tmp/", text)


def _words(text: str) -> list[str] | None:
    """A simple command's words (shell quoting removed); None for a compound one."""
    if "\n" in text:
        return None
    lexer = shlex.shlex(text, posix=True, punctuation_chars=";&|()")
    lexer.whitespace_split = True
    try:
        words = list(lexer)
    except ValueError:
        return None
    if any(w in {";", "&&", "||", "|", "(", ")", "&"} for w in words):
        return None
    return words


def _kind(argv: list[str] | None, inline: bool) -> str:
    if argv is None:
        return "shell"
    if argv[0] in ("python", "python3") and len(argv) >= 2:
        if inline and (len(argv) == 2 or (argv[1] == "-m" and len(argv) == 3)):
            return "reference"
        if argv[1] == "train.py":
            return "train"
        if argv[1] == "-m" and len(argv) >= 3:
            return "pytest" if argv[2] == "pytest" else "module"
        if argv[1] == "-c":
            return "python-c"
        if argv[1].startswith("scripts/"):
            return "script"
    if argv[:2] == ["pip", "install"]:
        return "pip"
    return "shell"


# ---------------------------------------------------------------------------------------
# Checking


@dataclasses.dataclass
class Outcome:
    status: str  # ok, FAIL, skip
    detail: str = ""
    seconds: float = 0.0


class _Parsed(Exception):
    """A module's arguments parsed: stop it before it works."""


class _Launched(Exception):
    """The sweep's first batch of jobs composed and checked: stop before any trains."""


def _extra_missing(extra: str) -> bool:
    """Whether a requirement of pyproject.toml's ``extra`` is not installed."""
    for req in _pyproject()["project"]["optional-dependencies"].get(extra, ["?"]):
        name = re.match(r"[A-Za-z0-9_.-]+", req)[0]
        try:
            importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            return True
    return False


def _pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


@contextlib.contextmanager
def _in_process(argv0: str, args: list[str], cwd: Path) -> Iterator[io.StringIO]:
    """``sys.argv``, the working folder, stdout and stderr and the root logger as a command
    started as ``argv0 ARGS`` in ``cwd`` has them, and all as they were after; the command's
    output (both streams) is yielded."""
    root = logging.getLogger()
    saved = sys.argv, list(sys.path), os.getcwd(), root.handlers[:], root.level
    out = io.StringIO()
    sys.argv = [argv0, *args]
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                yield out
    finally:
        for handler in set(root.handlers) - set(saved[3]):
            handler.close()
        sys.argv, sys.path[:], _, root.handlers[:], root.level = saved
        os.chdir(saved[2])


def _last_line(text: str) -> str:
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    return lines[-1] if lines else ""


def named_paths(p: Plan) -> Iterator[str]:
    """The words of ``p`` that may be paths: each word, and the value of a key=value."""
    for word in p.argv if p.argv is not None else p.text.split():
        yield word
        if "=" in word:
            yield word.split("=", 1)[1]


def write_files(p: Plan, cwd: Path) -> None:
    """The files of FILES that ``p`` names, written into ``cwd`` from their docs' blocks."""
    for word in named_paths(p):
        if word in FILES and not (cwd / word).exists():
            doc, first_line = FILES[word]
            blocks, _ = fenced_blocks((ROOT / doc).read_text())
            body = next(b for _, _, b in blocks if b.splitlines()[:1] == [first_line])
            (cwd / word).write_text(body + "\n")


def quick(p: Plan, cwd: Path) -> Outcome:
    """The quick check of one command, in this process, in the empty folder ``cwd``."""
    if p.kind == "train":
        return _compose_only(p.argv[2:], cwd)
    if p.kind in ("module", "script"):
        return _parse_only(p.argv, cwd)
    if p.kind == "reference":
        target = p.argv[-1]
        found = (ROOT / target).is_file() if p.argv[1] != "-m" else _module_exists(target)
        return Outcome("ok", "exists") if found else Outcome("FAIL", f"no such {target}")
    if p.kind == "python-c":
        with _in_process("-c", [], cwd):
            exec(compile(p.argv[2], "<string>", "exec"), {"__name__": "__main__"})
        return Outcome("ok", "ran")
    if p.kind == "pip":
        return _pip_extras(p.argv)
    if p.kind == "pytest":
        return _pytest_arguments(p.argv[3:])
    return Outcome("ok", "shell syntax (bash -n); --all runs it")


def _module_exists(name: str) -> bool:
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    return importlib.util.find_spec(name) is not None


def _compose_only(args: list[str], cwd: Path) -> Outcome:
    """``python train.py ARGS`` through Hydra's own command line, sweeper and launcher
    settings, nothing trained: train.py's job is replaced by composing, typing and building
    the world of each job, and the launcher by Hydra's basic one (the command's own
    launcher is still made from its settings), which runs those jobs of the sweep's first
    batch that take every swept value once (``covering``); --all runs every job."""
    import hydra
    from hydra._internal.core_plugins.basic_launcher import BasicLauncher
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.hydra_config import HydraConfig
    from hydra.core.plugins import Plugins
    from hydra.plugins.sweeper import Sweeper

    from mdac.composition import CONF_DIR, register, typed
    from mdac.training.builders import make_layout

    register()
    jobs: list[str] = []
    swept = [0]

    @hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
    def job(cfg) -> None:
        make_layout(typed(cfg))
        jobs.append(str(HydraConfig.get().runtime.output_dir))

    class ComposeOnly(BasicLauncher):
        def launch(self, job_overrides, initial_job_idx):
            swept[0] = len(job_overrides)
            for ret in super().launch(covering(job_overrides), initial_job_idx):
                ret.return_value  # noqa: B018 (re-raises the job's error)
            raise _Launched()

    instantiate, validate = Plugins.instantiate_launcher, Sweeper.validate_batch_is_legal

    def compose_only(self, *, hydra_context, task_function, config):
        instantiate(self, hydra_context=hydra_context, task_function=task_function, config=config)
        launcher = ComposeOnly()
        launcher.setup(hydra_context=hydra_context, task_function=task_function, config=config)
        return launcher

    full_error = os.environ.get("HYDRA_FULL_ERROR")
    os.environ["HYDRA_FULL_ERROR"] = "1"  # the error itself, not Hydra's print and exit
    Plugins.instantiate_launcher = compose_only
    # The sweeper's own check composes every job once more: the launcher composes them.
    Sweeper.validate_batch_is_legal = lambda self, batch: None
    try:
        with _in_process(str(ROOT / "train.py"), args, cwd) as out:
            try:
                job()
            except _Launched:
                pass
            except SystemExit as stop:
                if stop.code not in (0, None):
                    return Outcome("FAIL", _last_line(out.getvalue()))
            except Exception as err:  # the command's error, as train.py would report it
                return Outcome("FAIL", f"{type(err).__name__}: {_first_line(str(err))}")
    finally:
        Plugins.instantiate_launcher, Sweeper.validate_batch_is_legal = instantiate, validate
        GlobalHydra.instance().clear()
        if full_error is None:
            del os.environ["HYDRA_FULL_ERROR"]
        else:
            os.environ["HYDRA_FULL_ERROR"] = full_error
    if swept[0] > len(jobs):
        return Outcome("ok", f"{len(jobs)} of {swept[0]} jobs composed (every swept value)")
    return Outcome("ok", f"{len(jobs)} job{'s' * (len(jobs) != 1)} composed")


def covering(job_overrides):
    """The jobs, in order, that set some ``key=value`` no job before them set: every value
    of every swept key once (7 of seed=0,1,2,3,4 x method=ddpg,double_ddpg,mdac's 15)."""
    seen: set[str] = set()
    kept = []
    for overrides in job_overrides:
        if not seen.issuperset(overrides):
            kept.append(overrides)
            seen.update(overrides)
    return kept


def _first_line(text: str) -> str:
    return text.strip().splitlines()[0] if text.strip() else ""


def _parse_only(argv: list[str], cwd: Path) -> Outcome:
    """``python -m NAME ARGS`` or ``python scripts/NAME.py ARGS`` run in this process until
    its parser has parsed ARGS (an argparse error or --help ends it as it ends the
    command)."""
    parse_args = argparse.ArgumentParser.parse_args

    def parsed(self, args=None, namespace=None):
        raise _Parsed(parse_args(self, args, namespace))

    module = argv[1] == "-m"
    target, args = (argv[2], argv[3:]) if module else (str(ROOT / argv[1]), argv[2:])
    if not module and not Path(target).is_file():
        return Outcome("FAIL", f"no such script {argv[1]}")
    argparse.ArgumentParser.parse_args = parsed
    try:
        with _in_process(target, args, cwd) as out:
            if str(ROOT) not in sys.path:
                sys.path.insert(0, str(ROOT))
            try:
                if module:
                    runpy.run_module(target, run_name="__main__", alter_sys=True)
                else:
                    sys.path.insert(0, str(Path(target).parent))
                    runpy.run_path(target, run_name="__main__")
            except _Parsed:
                return Outcome("ok", "arguments parsed")
            except SystemExit as stop:
                if stop.code in (0, None):
                    return Outcome("ok", "exits 0")
                return Outcome("FAIL", _last_line(out.getvalue()) or f"exit {stop.code}")
    finally:
        argparse.ArgumentParser.parse_args = parse_args
    return Outcome("FAIL", "ran to its end without parsing arguments (give it an argparse parser)")


def _pip_extras(argv: list[str]) -> Outcome:
    targets = [w for w in argv[2:] if not w.startswith("-")]
    extras = _pyproject()["project"]["optional-dependencies"]
    for target in targets:
        m = re.fullmatch(r"\.(?:\[([\w,-]+)\])?", target)
        if not m:
            return Outcome("FAIL", f"{target}: not this checkout (.) or .[extra]")
        unknown = [e for e in (m[1] or "").split(",") if e and e not in extras]
        if unknown:
            return Outcome("FAIL", f"pyproject.toml has no extra {', '.join(unknown)}")
    return Outcome("ok", "extras declared")


def _pytest_arguments(args: list[str]) -> Outcome:
    config = _pyproject()["tool"]["pytest"]["ini_options"]
    markers = {m.split(":", 1)[0].strip() for m in config.get("markers", [])}
    words = iter(args)
    for word in words:
        if word == "-m":
            expression = next(words, "")
            names = set(re.findall(r"\w+", expression)) - {"and", "or", "not"}
            if names - markers:
                return Outcome("FAIL", f"-m {expression}: no marker {', '.join(names - markers)}")
        elif word in ("-k", "-n", "-p", "--durations"):
            next(words, None)
        elif not word.startswith("-") and not (ROOT / word.split("::")[0]).exists():
            return Outcome("FAIL", f"no such test path {word}")
    return Outcome("ok", "paths and markers exist")


# ---------------------------------------------------------------------------------------
# --all: each command run end to end, tiny budgets


class Runner:
    """Runs commands as a user would, each in a fresh folder under ``root``, with what it
    reads made first (FIXTURES, in ``root/fixtures``) and copied in."""

    def __init__(self, root: Path, timeout: float) -> None:
        self.root, self.timeout = root, timeout
        self.fixtures = root / "fixtures"
        self.fixtures.mkdir(parents=True)
        self.made: dict[str, Outcome] = {}
        self.count = 0

    def run(self, p: Plan) -> Outcome:
        if p.kind == "pip":
            return Outcome("skip", "not run: it installs (CI's set-up runs README's own)")
        if p.kind == "reference":
            return Outcome("ok", "a name, not a command: it exists")
        self.count += 1
        cwd = self.root / f"cmd{self.count}"
        cwd.mkdir()
        try:
            failed = self._bring(p, cwd)
            if failed:
                return failed
            return self._execute(p, cwd)
        finally:
            shutil.rmtree(cwd, ignore_errors=True)

    def _bring(self, p: Plan, cwd: Path) -> Outcome | None:
        """Copy into ``cwd`` the runs and committed docs ``p``'s words name. A run is made
        for a word that reads it: not for a training command's (it writes its runs) nor for
        the word after --out."""
        write_files(p, cwd)
        words = list(named_paths(p))
        for before, word in zip(["", *words], words, strict=False):
            reads = p.kind != "train" and before != "--out"
            for key in [k for k in FIXTURES if reads and (word + "/").startswith(k + "/")]:
                made = self._fixture(key)
                if made.status != "ok":
                    return Outcome("FAIL", f"making {key}: {made.detail}")
                _copy(self.fixtures / key, cwd / key)
            if (word == "docs" or word.startswith("docs/")) and (ROOT / word).exists():
                top = word.split("/")[0] if word == "docs" else "/".join(word.split("/")[:3])
                _copy(ROOT / top, cwd / top)
        return None

    def _fixture(self, key: str) -> Outcome:
        if key not in self.made:
            outcome = Outcome("ok")
            for text in FIXTURES[key]:
                step = plan(Command("fixture", text))
                if step.needs and _extra_missing(step.needs):
                    continue
                outcome = self._execute(step, self.fixtures)
                if outcome.status != "ok":
                    break
            self.made[key] = outcome
        return self.made[key]

    def _execute(self, p: Plan, cwd: Path) -> Outcome:
        env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"}
        env.setdefault("WANDB_MODE", "offline")
        if p.argv is None or p.kind == "shell":
            cmd, shell = p.text, True
        else:
            cmd, shell = self._argv(p), False
        run_in = ROOT if p.kind == "pytest" else cwd
        try:
            done = subprocess.run(
                cmd,
                cwd=run_in,
                env=env,
                shell=shell,
                executable="/bin/bash" if shell else None,
                capture_output=True,
                text=True,
                timeout=self.timeout,
            )
        except subprocess.TimeoutExpired:
            return Outcome("FAIL", f"still running after {self.timeout:.0f} s")
        if done.returncode != 0:
            said = _last_line(done.stderr) or _last_line(done.stdout)
            return Outcome("FAIL", f"exit {done.returncode}: {said}")
        return Outcome("ok", "ran")

    @staticmethod
    def _argv(p: Plan) -> list[str]:
        argv = list(p.argv)
        if argv[0] in ("python", "python3"):
            argv[0] = sys.executable
        if p.kind == "train":
            search = SEARCH_TINY if SEARCH.search(p.text) else ()
            return [argv[0], str(ROOT / "train.py"), *argv[2:], *TRAIN_TINY, *search]
        if p.kind == "script":
            return [argv[0], str(ROOT / argv[1]), *argv[2:], *TINY.get(argv[1], ())]
        if p.kind == "module":
            return [*argv, *TINY.get(argv[2], ())]
        if p.kind == "pytest":
            return [*argv, "--collect-only", "-q", "-n", "0", "-p", "no:cacheprovider"]
        return argv


def _copy(source: Path, target: Path) -> None:
    """``source`` (a folder, or a file with its folder's other files) to ``target``, unless
    it is there already."""
    if target.exists():
        return
    target.parent.mkdir(parents=True, exist_ok=True)
    if source.is_dir():
        shutil.copytree(source, target)
    else:
        shutil.copy2(source, target)


# ---------------------------------------------------------------------------------------


def gather(paths=DOCS) -> tuple[list[Plan], list[str]]:
    """Every command of ``paths`` as a Plan, and the problems: blocks not marked, commands
    with a placeholder no list handles, entries of SKIPPED / NOT_RUN no doc has."""
    plans, problems, used = [], [], set()
    for path in paths:
        commands, found = extract(path)
        problems += found
        plans += [plan(c, used) for c in commands]
    for p in plans:
        if p.kind == "placeholder":
            problems.append(
                f"{p.command.where}: {p.command.text}: a placeholder without a substitution "
                "(PLACEHOLDERS) or a reason to skip it (SKIPPED)"
            )
    if paths == DOCS:
        problems += [
            f"SKIPPED or NOT_RUN: {key!r} is in no doc"
            for key in (SKIPPED.keys() | NOT_RUN.keys()) - used
        ]
    return plans, problems


def check(plans: list[Plan], full: bool, timeout: float = 600.0) -> list[tuple[Plan, Outcome]]:
    """Each plan's outcome (printed as it comes): the quick check, and with ``full`` the
    command run end to end as well. The same command twice is checked once."""
    results: list[tuple[Plan, Outcome]] = []
    seen: dict[str, tuple[str, Outcome]] = {}
    with tempfile.TemporaryDirectory(prefix="doc-commands-") as tmp:
        runner = Runner(Path(tmp) / "all", timeout) if full else None
        for n, p in enumerate(plans):
            start = time.perf_counter()
            if p.kind == "placeholder":
                outcome = Outcome("FAIL", "placeholder without a substitution or a reason")
            elif p.skip:
                outcome = Outcome("skip", p.skip)
            elif p.needs and _extra_missing(p.needs):
                outcome = Outcome(
                    "skip", f'needs the {p.needs} extra: pip install -e ".[{p.needs}]"'
                )
            elif p.text in seen:
                where, earlier = seen[p.text]
                outcome = Outcome(earlier.status, f"as {where}")
            else:
                cwd = Path(tmp) / f"quick{n}"
                cwd.mkdir()
                write_files(p, cwd)
                try:
                    outcome = quick(p, cwd)
                except Exception as err:  # the command's own error (an import, python -c)
                    outcome = Outcome("FAIL", f"{type(err).__name__}: {_first_line(str(err))}")
                if runner and outcome.status == "ok":
                    if p.not_run:
                        outcome = Outcome("ok", f"quick only: {p.not_run}")
                    else:
                        outcome = runner.run(p)
                shutil.rmtree(cwd, ignore_errors=True)
                seen[p.text] = (p.command.where, outcome)
            outcome.seconds = time.perf_counter() - start
            results.append((p, outcome))
            print(_line(p, outcome), flush=True)
    return results


def _line(p: Plan, outcome: Outcome) -> str:
    text = p.command.text.splitlines()[0] + (" ..." if "\n" in p.command.text else "")
    seconds = f" ({outcome.seconds:.1f} s)" if outcome.seconds >= 0.05 else ""
    return f"{outcome.status:4} {p.command.where}: {text}\n       {outcome.detail}{seconds}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--all", action="store_true", help="also run each command, tiny budget")
    parser.add_argument("--list", action="store_true", help="list the commands, check none")
    parser.add_argument("--only", help="only the commands whose place or text contains this")
    parser.add_argument(
        "--timeout", type=float, default=600.0, help="seconds each command may run (--all)"
    )
    parser.add_argument(
        "files", nargs="*", type=Path, help="Markdown files (default: README.md, docs/*.md)"
    )
    args = parser.parse_args(argv)
    start = time.perf_counter()
    plans, problems = gather(tuple(args.files) or DOCS)
    if args.only:
        plans = [p for p in plans if args.only in p.command.where or args.only in p.command.text]
    if args.list:
        for p in plans:
            print(f"{p.kind:11} {p.command.where}: {p.text}")
        for problem in problems:
            print(f"PROBLEM {problem}")
        return 0
    results = check(plans, args.all, args.timeout)
    for problem in problems:
        print(f"PROBLEM {problem}")
    failed = [p for p, o in results if o.status == "FAIL"]
    counts = {s: sum(o.status == s for _, o in results) for s in ("ok", "skip", "FAIL")}
    print(
        f"{len(results)} commands: {counts['ok']} ok, {counts['skip']} skipped, "
        f"{counts['FAIL']} failed; {len(problems)} problems; "
        f"{time.perf_counter() - start:.0f} s ({'--all' if args.all else 'quick'})"
    )
    return 1 if failed or problems else 0


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    raise SystemExit(main())
