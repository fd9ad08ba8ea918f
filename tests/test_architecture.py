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


def module_name(path: Path) -> str:
    return ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")


MODULES = {
    module_name(path): path
    for path in sorted([*(ROOT / "mdac").rglob("*.py"), *(ROOT / "envs").rglob("*.py")])
}


def imported_modules(module: str) -> dict[str, list[str]]:
    """The modules of mdac/ and envs/ that ``module`` imports anywhere (at the top or
    deferred inside a function: the whole AST), each with the names it takes from it:
    ``from mdac.agents import networks`` imports the module ``mdac.agents.networks``,
    ``from mdac.agents import make_agent`` the name ``make_agent`` of ``mdac.agents``."""
    found: dict[str, list[str]] = {}
    for node in ast.walk(ast.parse(MODULES[module].read_text())):
        if isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{module}:{node.lineno}: a relative import"
            for alias in node.names:
                if f"{node.module}.{alias.name}" in MODULES:
                    found.setdefault(f"{node.module}.{alias.name}", [])
                elif node.module in MODULES:
                    found.setdefault(node.module, []).append(alias.name)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name in MODULES:
                    found.setdefault(alias.name, [])
    found.pop(module, None)
    return found


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan): each a set of
    modules every one of which imports, through the others, every other."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while (w := stack.pop()) != v:
                component.append(w)
            if component:
                cycles.append(sorted([v, *component]))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return cycles


def test_the_cycle_finder_finds_a_cycle_through_three_modules_and_no_other():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"d"}}
    assert import_cycles(graph) == [["a", "b", "c"]]
    assert import_cycles({**graph, "c": {"d"}}) == []


def test_no_two_modules_import_each_other_even_inside_a_function():
    """A deferred import hides a cycle from Python, not from the design: the two modules
    are one, or share something that belongs to a third (envs/robot.py for the layout and
    the physics)."""
    graph = {m: set(imported_modules(m)) for m in MODULES}
    assert import_cycles(graph) == []


def test_no_module_imports_a_private_name_of_another():
    """A name with a leading underscore is its module's own: what another module needs is
    public where it is written."""
    private = [
        f"{module} imports {source}.{name}"
        for module in MODULES
        for source, names in imported_modules(module).items()
        for name in names
        if name.startswith("_") and not name.startswith("__")
    ]
    assert private == []


def test_no_two_modules_share_a_name():
    """A module is named by what it holds: two of one name (``reference``, ``evaluate``) leave
    a reader to find which one a text means."""
    names: dict[str, list[str]] = {}
    for module in MODULES:
        if MODULES[module].name not in ("__init__.py", "__main__.py"):
            names.setdefault(module.rsplit(".", 1)[-1], []).append(module)
    assert {name: found for name, found in names.items() if len(found) > 1} == {}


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
    from mdac.record import directory

    names = {
        value for key, value in vars(directory).items() if key.isupper() and isinstance(value, str)
    }
    assert {"summary.json", "config.yaml", "checkpoint.pt", "episodes.csv"} <= names
    owner = ROOT / "mdac" / "record" / "directory.py"
    elsewhere = [
        f"{path.relative_to(ROOT)}:{line}: {value!r}"
        for path in sorted([*(ROOT / "mdac").rglob("*.py"), ROOT / "train.py"])
        if path != owner
        for line, value in _string_literals(path)
        if value in names
    ]
    assert elsewhere == []
