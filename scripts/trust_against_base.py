"""The trust tests of issue 21 on a base commit (default 7407ec7) and on this tree, side by
side: each defect's test must fail on the base and pass now.

    OMP_NUM_THREADS=1 python scripts/trust_against_base.py [--base 7407ec7] [--now REV]
        [--json FILE] [--markdown FILE]

Why a script: the tests import today's module paths, and the package was laid out anew after
7407ec7 (mdac.training.checkpoint, mdac.analysis.report, ... were mdac/training.py,
mdac/report.py, ...), so they cannot just be pointed at the old tree. This makes (or reuses) a
git worktree of the base in the temp dir, copies the tests and what they need there
(``COPIED``), rewrites each import of a moved name through one table (``MOVED``: today's line
-> the base's, and why; a name the base lacked maps to ``trust_base_shims``: the base's own way
of doing it, or, where the missing thing is the defect, a stand-in that fails), and runs pytest
there with the base tree first on PYTHONPATH and the base's own ``mdac_gymnasium.pth``
processed at interpreter start, as its installation would have (one test is about that hook;
the installed one is this tree's). A guard added to the copied conftest.py fails the run if
``mdac`` or ``envs`` is imported from anywhere but the base tree. It then runs the same tests
on this tree (or a worktree of ``--now``), one pytest after the other, and tabulates both
outcomes from ``--junitxml``. Exits 1 if a test does not pass now.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TESTS = ["tests/test_trust.py", "tests/test_docs_numbers.py"]
COPIED = [
    *TESTS,
    "tests/conftest.py",
    "tests/configs.py",
    "tests/jobs.py",
    "tests/data/run_7407ec7_stacked",
    "scripts/render_docs.py",
    "scripts/docs_figures.py",
    "scripts/docs_runs.py",
    "docs/templates",
]
THREADS = os.environ.get("OMP_NUM_THREADS", "1")  # one torch thread, here and in the tests
SHIMS = "trust_base_shims"  # written to the base's tests/: names the base did not have
MOVED = [  # (file, a line today (an import but one), the base's line(s), why)
    (
        "tests/test_trust.py",
        "from mdac.analysis.evaluate import main as evaluate_main",
        "from mdac.evaluate import main as evaluate_main",
        "moved",
    ),
    (
        "tests/test_trust.py",
        "from mdac.training.builders import make_layout",
        "from mdac.training import make_layout",
        "moved",
    ),
    (
        "tests/test_trust.py",
        "from mdac.training.checkpoint import CheckpointError, read_checkpoint, save_checkpoint",
        f"from mdac.training import save_checkpoint\nfrom {SHIMS} import CheckpointError, "
        "read_checkpoint",
        "save_checkpoint moved; read_checkpoint: the base's own read, torch.load(weights_only="
        "False); CheckpointError: not in base, a class nothing raises (the refusal is the defect)",
    ),
    (
        "tests/test_trust.py",
        "from mdac.training.provenance import code_version",
        "from mdac.provenance import code_version",
        "moved",
    ),
    (
        "tests/test_trust.py",
        "from mdac.analysis.report import report",
        "from mdac.report import report",
        "moved",
    ),
    (
        "tests/jobs.py",
        "from mdac.composition import compose, hydra_files, typed",
        f"from {SHIMS} import compose, hydra_files, typed",
        "not in base: train_job runs the base's train.py command line instead",
    ),
    (
        "tests/jobs.py",
        "from mdac.training.job import run_job",
        f"from {SHIMS} import run_job",
        "not in base: the job was train.py's Hydra main; run as a process",
    ),
    (
        "tests/test_docs_numbers.py",
        "from mdac.analysis import metrics",
        f"from {SHIMS} import metrics",
        "the base's registry: mdac.report.METRICS (a dict of definitions)",
    ),
    (
        "tests/test_docs_numbers.py",
        "from mdac.analysis.metrics import METRICS, sustained_episode",
        f"from {SHIMS} import METRICS, sustained_episode",
        "METRICS from mdac.report; sustained_episode: not in base, a stub raising AssertionError "
        "(the missing metric is the defect)",
    ),
]
SHIMS_TEXT = '''"""The base commit's counterparts of names the trust tests import and it lacked
(written by scripts/trust_against_base.py; see its MOVED table)."""

import json
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import torch

import mdac.report as _report

BASE = Path(__file__).resolve().parents[1]


class CheckpointError(ValueError):
    """Not in base: nothing there raises it, so a test expecting the refusal fails."""


def read_checkpoint(path):
    """How the base read a checkpoint (load_resume_point, mdac/evaluate.py's load_run)."""
    return torch.load(path, weights_only=False, map_location="cpu")


def sustained_episode(*args, **kwargs):
    raise AssertionError("not in base: sustained_episode")


_HEADERS = {name: header for name, header, _ in _report.COLUMNS}
METRICS = tuple(SimpleNamespace(name=k, header=_HEADERS.get(k), definition=v,
                                differences=k in _report.DIFFERENCES)
                for k, v in _report.METRICS.items())
metrics = SimpleNamespace(METRICS=METRICS, definitions=lambda: dict(_report.METRICS))


def compose(*overrides):  # jobs.train_job: the overrides, for run_job's command line
    return SimpleNamespace(overrides=list(overrides), hydra=None)


def typed(cfg):
    return cfg


def hydra_files(cfg, hydra_cfg):
    return None


def run_job(cfg, run_dir, files):
    """``python train.py hydra.run.dir=<run_dir> <overrides>`` of the base tree."""
    cmd = [sys.executable, str(BASE / "train.py"), f"hydra.run.dir={run_dir}", *cfg.overrides]
    out = subprocess.run(cmd, cwd=BASE, capture_output=True, text=True, timeout=600)
    if out.returncode:
        raise RuntimeError(f"the base's train.py exited {out.returncode}: {out.stderr[-1500:]}")
    summary = Path(run_dir) / "summary.json"
    return json.loads(summary.read_text()) if summary.exists() else {}
'''
GUARD = """

# Added by scripts/trust_against_base.py: fail unless the code tested is this tree's.
import envs as _envs  # noqa: E402
import mdac as _mdac  # noqa: E402

for _module in (_envs, _mdac):
    assert Path(_module.__file__).resolve().is_relative_to(Path(__file__).resolve().parents[1]), (
        f"{_module.__name__} imported from {_module.__file__}, not from the base tree"
    )
"""
SITE = '''"""Process the base's mdac_gymnasium.pth at interpreter start, as its installation did
(written by scripts/trust_against_base.py)."""
import os
import site

site.addsitedir(os.path.dirname(os.path.abspath(__file__)))
'''
ITEMS = {  # a word of the test's name -> the item
    "would_run_code": "weights_only checkpoints",
    "damaged_checkpoint": "corrupt checkpoint",
    "full_disk": "ENOSPC while checkpointing",
    "start_lies_inside": "start inside the target",
    "too_many_vertices": "too many vertices",
    "non_utf8": "non-UTF-8 / directory layout",
    "beyond_float32": "float32 range of config values",
    "speed_faster": "speed=1e38",
    "pose_that_would_not_be_finite": "speed=1e38",
    "gymnasium_keyword": "Gymnasium kwargs of the wrong type",
    "change_the_noise": "noise change refused on resume",
    "counts_the_runs_it_kept": "report counted kept runs twice",
    "one_seed_condition": "one-seed condition / unreadable run",
    "over_two_commits": "provenance history on resume",
    "own_envs_package": "`envs` taken over by mdac_gymnasium.pth",
    "unknown_logger": "refused up front: an unknown logger",
    "no_empty_run_directory": "refused config leaves an empty run dir",
    "test_docs_numbers.py": "docs vs data, sustained metric",
}


def git(cwd: Path, *args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=cwd, capture_output=True, text=True, check=True
    ).stdout.strip()


def worktree(rev: str, where: Path) -> tuple[Path, str]:
    """A detached worktree of ``rev`` under ``where`` (made once, then reused)."""
    sha = git(ROOT, "rev-parse", "--verify", f"{rev}^{{commit}}")
    path = where / sha[:12]
    if not path.exists():
        git(ROOT, "worktree", "add", "-f", "--detach", str(path), sha)  # -f: one tmp cleaned up
    elif git(path, "rev-parse", "HEAD") != sha:
        raise SystemExit(f"{path} is not a worktree of {sha}")
    return path, sha


def rewrite(rel: str, text: str) -> str:
    """``text`` with each of ``rel``'s MOVED lines (at any indent) replaced by the base's."""
    for file, new, old, _ in MOVED:
        if file != rel:
            continue
        pattern = re.compile(rf"^([ \t]*){re.escape(new)}$", re.M)
        indented = lambda m, old=old: "\n".join(m[1] + line for line in old.split("\n"))
        text, n = pattern.subn(indented, text)
        if not n:
            raise SystemExit(f"{rel}: no line {new!r}: MOVED is out of date")
    return text


def prepare_base(base: Path) -> list[str]:
    """Copy COPIED into the base tree, rewritten; return its PYTHONPATH's extra entries."""
    for rel in COPIED:
        src, dst = ROOT / rel, base / rel
        if src.is_dir():
            shutil.copytree(src, dst, dirs_exist_ok=True)
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        guard = GUARD if rel == "tests/conftest.py" else ""
        dst.write_text(rewrite(rel, src.read_text()) + guard)
    (base / "tests" / f"{SHIMS}.py").write_text(SHIMS_TEXT)
    site = base.parent / f"{base.name}-site"
    site.mkdir(exist_ok=True)
    (site / "sitecustomize.py").write_text(SITE)
    if (base / "envs" / "mdac_gymnasium.pth").exists():
        shutil.copy2(base / "envs" / "mdac_gymnasium.pth", site / "mdac_gymnasium.pth")
    return [str(site)]


def run_tests(tree: Path, extra: list[str], xml: Path) -> dict[str, dict]:
    """Pytest on ``tree``'s TESTS, that tree's code first on the path; outcomes by test."""
    path = os.pathsep.join([str(tree), *extra, os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, OMP_NUM_THREADS=THREADS, PYTHONPATH=path)
    where = subprocess.run(
        [sys.executable, "-c", "import envs, mdac; print(envs.__file__); print(mdac.__file__)"],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    if not all(Path(f).resolve().is_relative_to(tree.resolve()) for f in where):
        raise SystemExit(f"{tree}: envs and mdac imported from {where}")
    print(f"-- {tree}: envs, mdac from {', '.join(where)}", flush=True)
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-p",
            "no:cacheprovider",
            "-q",
            f"--junitxml={xml}",
            *TESTS,
        ],
        cwd=tree,
        env=env,
        timeout=1500,
    )
    out = {}
    for case in ET.parse(xml).iter("testcase"):
        module = case.get("classname", "").rsplit(".", 1)[-1]
        name = f"{module}.py::{case.get('name')}" if module else case.get("name")
        result = {"outcome": "passed", "message": "", "where": ""}
        for tag, outcome in (("failure", "failed"), ("error", "error"), ("skipped", "skipped")):
            el = case.find(tag)
            if el is not None:
                lines = (el.get("message") or "").strip().splitlines() or [""]
                at = re.findall(r"^tests/(test_\w+\.py:\d+)", el.text or "", re.M)
                result = {
                    "outcome": outcome,
                    "message": lines[0][:200],
                    "where": at[-1] if at else "",
                }
                break
        out[name] = result
    return out


def cell(result: dict | None) -> str:
    if result is None:
        return "not collected"
    if result["outcome"] == "passed":
        return "passed"
    where = f" ({result['where']})" if result["where"] else ""
    return f"{result['outcome']}{where}: {result['message']}".replace("|", "\\|")


def markdown(rows: list[dict], meta: dict) -> str:
    lines = [
        f"# Issue 21's trust tests at {meta['base'][:7]} and now\n",
        f"Command (run {meta['date']}, {meta['seconds']:.0f} s): `{meta['command']}`\n",
        f"Base {meta['base']}; now {meta['now']}. Each base failure gives the line of the "
        "test where it stopped and the first line of its message.\n",
        f"| item | test | at {meta['base'][:7]} | now |",
        "|---|---|---|---|",
    ]
    pipe = lambda text: text.replace("|", "\\|")  # inside a table cell
    lines += [
        f"| {r['item']} | `{pipe(r['test'])}` | {cell(r['base'])} | {cell(r['now'])} |"
        for r in rows
    ]
    lines += [
        "",
        "Lines rewritten in the base's copies (`MOVED` of this script):",
        "",
        "| file | today | at the base | why |",
        "|---|---|---|---|",
    ]
    code = lambda text: "<br>".join(f"`{line}`" for line in text.split("\n"))
    lines += [f"| {f} | {code(n)} | {code(o)} | {w} |" for f, n, o, w in MOVED]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", default="7407ec7", help="the commit the tests must fail on")
    parser.add_argument("--now", help="a commit for the second column (default: this tree)")
    parser.add_argument(
        "--workdir",
        type=Path,
        help="where the worktrees go (default: <temp dir>/trust_against_base)",
        default=Path(tempfile.gettempdir()) / "trust_against_base",
    )
    parser.add_argument("--json", type=Path, help="write the table (and the run's facts) here")
    parser.add_argument("--markdown", type=Path, help="write the table as markdown here")
    args = parser.parse_args(argv)
    start = datetime.datetime.now(datetime.UTC)
    args.workdir.mkdir(parents=True, exist_ok=True)
    base, base_sha = worktree(args.base, args.workdir)
    at_base = run_tests(base, prepare_base(base), args.workdir / "junit-base.xml")
    if args.now:
        now, now_sha = worktree(args.now, args.workdir)
    else:
        dirty = git(ROOT, "status", "--porcelain", "--untracked-files=no")
        now, now_sha = ROOT, git(ROOT, "rev-parse", "HEAD") + (" + edits" if dirty else "")
    at_now = run_tests(now, [], args.workdir / "junit-now.xml")
    item = lambda test: next((v for k, v in ITEMS.items() if k in test), "")
    rows = [{"item": item(t), "test": t, "base": at_base.get(t), "now": at_now[t]} for t in at_now]
    rows += [
        {"item": "(base only)", "test": t, "base": r, "now": None}
        for t, r in at_base.items()
        if t not in at_now
    ]
    meta = {
        "base": base_sha,
        "now": now_sha,
        "date": start.strftime("%Y-%m-%d %H:%M UTC"),
        "seconds": (datetime.datetime.now(datetime.UTC) - start).total_seconds(),
        "command": f"OMP_NUM_THREADS={THREADS} "
        + shlex.join(["python", "scripts/trust_against_base.py", *(argv or sys.argv[1:])]),
    }
    text = markdown(rows, meta)
    print(text)
    failing_at_base = sum((r["base"] or {}).get("outcome") in ("failed", "error") for r in rows)
    passing_now = sum(r["now"] is not None and r["now"]["outcome"] == "passed" for r in rows)
    print(
        f"{failing_at_base} of {len(at_now)} tests fail at {base_sha[:7]}; "
        f"{passing_now} pass now ({meta['seconds']:.0f} s)"
    )
    if args.json:
        args.json.write_text(json.dumps({**meta, "rows": rows, "moved": MOVED}, indent=1) + "\n")
    if args.markdown:
        args.markdown.write_text(text)
    return 0 if passing_now == len(at_now) else 1


if __name__ == "__main__":
    sys.exit(main())
