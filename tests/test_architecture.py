"""The tree shows the architecture (docs/architecture.md): imports point one way, from the
commands down to the world, never back up."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Lower layers first; a module may import its own layer and the ones before it.
LAYERS = [
    ["envs"],
    ["mdac.methods"],
    ["mdac.config"],
    ["mdac.composition", "mdac.record"],
    ["mdac.agents"],
    ["mdac.training"],
    ["mdac.analysis"],
    ["mdac.report", "mdac.evaluate", "mdac.export"],
]


def layer_of(module: str) -> int | None:
    found = [
        (len(name), i)
        for i, names in enumerate(LAYERS)
        for name in names
        if module == name or module.startswith(name + ".")
    ]
    return max(found)[1] if found else None


def imports(path: Path) -> list[str]:
    names = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.append(node.module)
        elif isinstance(node, ast.Import):
            names += [a.name for a in node.names]
    return names


def test_imports_point_from_the_commands_down_to_the_world_never_back_up():
    upward = []
    for path in sorted([*(ROOT / "mdac").rglob("*.py"), *(ROOT / "envs").rglob("*.py")]):
        module = ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        if module == "mdac":  # the package's docstring
            continue
        mine = layer_of(module)
        assert mine is not None, f"{module} belongs to no layer of docs/architecture.md"
        upward += [
            f"{module} imports {name}" for name in imports(path) if (layer_of(name) or 0) > mine
        ]
    assert upward == []


def test_the_world_knows_nothing_of_agents():
    for path in (ROOT / "envs").rglob("*.py"):
        assert not [n for n in imports(path) if n == "mdac" or n.startswith("mdac.")], path


def _string_literals(path: Path) -> list[tuple[int, str]]:
    """The string constants of a module that are not docstrings, with their lines."""
    tree = ast.parse(path.read_text())
    docstrings = {
        id(node.body[0].value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
        and node.body
        and isinstance(node.body[0], ast.Expr)
        and isinstance(node.body[0].value, ast.Constant)
    }
    return [
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant)
        and isinstance(node.value, str)
        and id(node) not in docstrings
    ]


def test_the_run_directory_file_names_are_written_once():
    from mdac.record import layout

    names = {
        value for key, value in vars(layout).items() if key.isupper() and isinstance(value, str)
    }
    assert {"summary.json", "config.yaml", "checkpoint.pt", "episodes.csv"} <= names
    owner = ROOT / "mdac" / "record" / "layout.py"
    elsewhere = [
        f"{path.relative_to(ROOT)}:{line}: {value!r}"
        for path in sorted([*(ROOT / "mdac").rglob("*.py"), ROOT / "train.py"])
        if path != owner
        for line, value in _string_literals(path)
        if value in names
    ]
    assert elsewhere == []
