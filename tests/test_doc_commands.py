"""scripts/check_doc_commands.py: the docs' commands found as a shell reads them, and each
checked as written (the quick part in this process; --all, every command run, under -m slow)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "check_doc_commands.py"


def load_script():
    spec = importlib.util.spec_from_file_location("check_doc_commands", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


check_doc_commands = load_script()

DOC = """# A doc

Run `python train.py seeds=2` (see `python -m mdac.report`), and `python scripts/bench_env.py
--mazes maze1` wraps.

```bash
pip install -e ".[dev]"              # set-up (a comment's 'quote)
python train.py ... resume=true      # continue a run (Ctrl-C
                                     # or SIGTERM first)
python scripts/drive_exported.py a.pt2 \\
    --maze maze1 --json              # a trailing comment
for t in a b; do (cd $t && python - <<'PY'
print("# not a comment")
PY
); done
```

- in a list:
  ```bash
  python train.py -m 'hydra.sweeper.params.speed="20,40"'
  ```

```python
python = "a Python block is not a command"
```

```
python train.py unmarked
```
"""


def test_the_extractor_reads_each_command_as_a_shell_does(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text(DOC)
    commands, problems = check_doc_commands.extract(doc)
    found = [(c.where.rsplit(":", 1)[1], c.text, c.inline) for c in commands]
    assert found == [
        ("3", "python train.py seeds=2", True),
        ("3", "python -m mdac.report", True),
        ("3", "python scripts/bench_env.py --mazes maze1", True),
        ("7", 'pip install -e ".[dev]"', False),
        ("8", "python train.py ... resume=true", False),
        ("10", "python scripts/drive_exported.py a.pt2 --maze maze1 --json", False),
        (
            "12",
            "for t in a b; do (cd $t && python - <<'PY'\nprint(\"# not a comment\")\nPY\n); done",
            False,
        ),
        ("20", "python train.py -m 'hydra.sweeper.params.speed=\"20,40\"'", False),
    ]
    assert problems == [f"{doc}:27: a block of commands without a language: mark it ```bash"]


def test_each_command_is_planned_by_its_kind_with_its_placeholders_replaced(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text(DOC)
    commands, _ = check_doc_commands.extract(doc)
    plans = [check_doc_commands.plan(c) for c in commands]
    assert [p.kind for p in plans] == [
        "train",
        "reference",
        "script",
        "pip",
        "train",
        "script",
        "shell",
        "train",
    ]
    assert plans[4].text == "python train.py resume=true"
    assert plans[7].argv[-1] == 'hydra.sweeper.params.speed="20,40"'  # the shell's quotes off


def test_a_placeholder_no_list_handles_is_a_problem(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text("```bash\npython -m mdac.evaluate SOMERUN --episodes 5\n```\n")
    plans, problems = check_doc_commands.gather((doc,))
    assert [p.kind for p in plans] == ["placeholder"]
    assert len(problems) == 1 and "a placeholder without a substitution" in problems[0]


def test_the_quick_check_catches_what_the_command_would_refuse(tmp_path, capsys):
    """Hydra refusing a sweep of its own config (docs/sweeps.md's, unquoted), a value the
    schema refuses, an option a module's parser refuses; the quoted sweep passes."""
    doc = tmp_path / "doc.md"
    doc.write_text(
        "```bash\n"
        "python train.py -m +experiment=maze1_speeds hydra.sweeper.params.speed=20,40\n"
        "python train.py -m +experiment=maze1_speeds 'hydra.sweeper.params.speed=\"20,40\"'\n"
        "python train.py learner.gamma=1.5\n"
        "python -m mdac.report --smooth x multirun/maze1_speeds\n"
        "python -m mdac.report multirun/maze1_speeds --smooth 5\n"
        "```\n"
    )
    plans, problems = check_doc_commands.gather((doc,))
    outcomes = [o for _, o in check_doc_commands.check(plans, full=False)]
    assert [o.status for o in outcomes] == ["FAIL", "ok", "FAIL", "FAIL", "ok"]
    assert "Sweeping over Hydra's configuration is not supported" in outcomes[0].detail
    assert outcomes[1].detail == "2 jobs composed"
    assert "learner.gamma must be in [0, 1], got 1.5" in outcomes[2].detail
    assert "argument --smooth: invalid int value: 'x'" in outcomes[3].detail
    assert problems == []


def test_a_sweep_is_checked_on_jobs_that_take_every_swept_value():
    jobs = [[f"seed={s}", f"method={m}"] for s in range(5) for m in ("ddpg", "double_ddpg", "mdac")]
    kept = check_doc_commands.covering(jobs)
    assert len(kept) == 7
    assert {o for job in kept for o in job} == {o for job in jobs for o in job}


@pytest.mark.slow  # minutes: each distinct command of the doc trained, evaluated or run
@pytest.mark.parametrize("doc", check_doc_commands.DOCS, ids=lambda p: p.name)
def test_every_command_of_the_doc_runs_end_to_end_with_a_tiny_budget(doc):
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--all", str(doc)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stdout[-6000:] + done.stderr[-3000:]
