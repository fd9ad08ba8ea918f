"""Every key of the run config with its default and its one-line help, read from the schema
itself: the comment on a field's line (or, where it has none, the comment lines right above
it) in the dataclasses of ``mdac.config.sections`` and ``run_config``, and in
``mdac.methods.Method``. ``python train.py --help`` prints them, so the help is the schema's
and cannot drift from it.
"""

from __future__ import annotations

import ast
import dataclasses
import functools
import inspect
import io
import textwrap
import tokenize


@dataclasses.dataclass(frozen=True)
class KeyHelp:
    key: str  # dotted, as a command line writes it (learner.gamma)
    default: str  # as a command line writes it (null, true, [100,20])
    help: str  # the schema's comment ("" where the field has none)


def key_help(cls=None) -> list[KeyHelp]:
    """Every leaf key of ``cls`` (default: ``RunConfig``), its sections' keys included, in
    the schema's order. A default is the schema's own: null where the maze's value fills it
    in (``train.episodes``), not the value a composed run gets."""
    if cls is None:
        from mdac.config.run_config import RunConfig

        cls = RunConfig
    return list(_walk(cls, ""))


def _walk(cls, prefix: str, instance=None):
    """The leaf keys of ``cls``; a section's values are those of the instance its field's
    factory makes (the method's: mdac's)."""
    comments = _field_comments(cls)
    for f in dataclasses.fields(cls):
        if instance is not None:
            value = getattr(instance, f.name)
        elif f.default is not dataclasses.MISSING:
            value = f.default
        else:
            value = f.default_factory()
        key = prefix + f.name
        if dataclasses.is_dataclass(value):
            yield from _walk(type(value), key + ".", value)
        else:
            yield KeyHelp(key, written(value), comments.get(f.name, ""))


def written(value) -> str:
    """A value as an override writes it (``null``, ``true``, ``[100,20]``, ``{}``)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(written(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ",".join(f"{k}:{written(v)}" for k, v in value.items()) + "}"
    return str(value)


@functools.cache
def _field_comments(cls) -> dict[str, str]:
    """Each field of ``cls`` -> its help: the comment at the end of its line (the first
    line of a field written over several), else the block of comment lines right above."""
    lines, _ = inspect.getsourcelines(cls)
    source = textwrap.dedent("".join(lines))
    comments: dict[int, str] = {}  # line (1-based, in ``source``) -> its comment's text
    code_lines: set[int] = set()  # lines that hold code as well
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            comments[token.start[0]] = token.string.lstrip("#").strip()
        elif token.type not in (tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT):
            code_lines.add(token.start[0])
    out = {}
    (body,) = ast.parse(source).body
    for node in body.body:
        if not (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)):
            continue
        line = node.lineno
        if line in comments:
            out[node.target.id] = comments[line]
            continue
        above = []
        line -= 1
        while line in comments and line not in code_lines:
            above.insert(0, comments[line])
            line -= 1
        out[node.target.id] = " ".join(above)
    return out
