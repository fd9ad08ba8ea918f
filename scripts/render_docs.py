"""The docs' figures, generated: each doc whose prose quotes results (docs/<name>.md) is
rendered from its template (docs/templates/<name>.md) and the committed results, so no
figure is typed by hand and none can drift from the data.

    python scripts/render_docs.py                   # write every docs/<name>.md
    python scripts/render_docs.py --check           # exit 1 naming each doc, line and figure
                                                    # that differs from its rendering
    python scripts/render_docs.py --check --results DIR   # results read from DIR/results*/

A template is the doc's Markdown with each figure a placeholder, ``{{ expression }}``, kept
on one line (an expression may not hold "}}"). The doc is the template with every
placeholder replaced by its value, line for line, under a first line, an HTML comment
GitHub does not show, that names the template to edit. An expression is Jinja2's
expression language: names, attributes, calls, lists and filters. It starts from a name of
scripts/docs_figures.py (each committed report by its folder's name, the corridor family's
figures, ...: that module's docstring lists them) and ends in text formatted by the
report's own formatter, ``mdac.analysis.formatting``: a Stat's ``.cell``, ``.ci``, ``.mean``
or ``.signed``, a count, or a number through the filters ``fixed(digits)``,
``signed(digits)`` (+0.27), ``p(digits=3)``, ``steps`` (27,474); ``word({0: "no"})``
writes a count the prose spells out. A bare float is refused: it has no digits yet. A
figure the results hold only by computation (a count over seeds, a test's p, a run's
episodes) is a named property or function of docs_figures.py or docs_runs.py, never a
number typed here. For example

    {{ maze1_speeds("ddpg", 20).sustained_episode.n }}                        9
    {{ maze1_methods("mdac", 60).sustained_episode.ci }}                      544 [374, 710]
    {{ extensions.difference("maze2", "paper").mean_speed.robustly }}         **+17.9 [7.2, 29.2]**
    {{ maze3_methods.run("mdac", seed=4).successes.after(2400).count }}       167
    {{ generalization.contrast("mdac", "double_ddpg", 100).welch_p | p }}     0.059
    {{ maze1_speeds("ddpg", 37).sustained_episode.n | word({0: "no"}) }}      no

Why Jinja2's expressions, each placeholder evaluated on its own, rather than a whole Jinja2
template or ``string.Template``: the check must name the figure that differs, so each value
stays tied to its line and placeholder, and the docs need no loops or blocks;
``string.Template`` only substitutes names, with no path into the results; and a
well-kept library's expression language is better than a parser of our own. Jinja2 comes
with torch and is declared in the dev extra.
"""

from __future__ import annotations

import argparse
import dataclasses
import difflib
import functools
import re
import sys
from pathlib import Path

import docs_figures
import jinja2

from mdac.analysis import formatting

ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = ROOT / "docs" / "templates"
PLACEHOLDER = re.compile(r"\{\{(.*?)\}\}")
HEADER = (
    "<!-- Generated from docs/templates/{name} by scripts/render_docs.py: edit the template "
    "and run the script; its figures come from docs/results*/. -->"
)


class TemplateError(Exception):
    """Placeholders that give no figure, each named with its template and line."""

    def __init__(self, messages: list[str]):
        super().__init__("\n".join(messages))
        self.messages = messages


@dataclasses.dataclass(frozen=True)
class Line:
    """One rendered line: the template's text around its placeholders, and their values."""

    template: str  # where it comes from: docs/templates/<name>.md:<line>
    text: list[str]  # the literal text, one more piece than figures
    figures: list[tuple[str, str]]  # (placeholder, value)

    def __str__(self) -> str:
        out = self.text[0]
        for (_, value), text in zip(self.figures, self.text[1:], strict=True):
            out += value + text
        return out


ENV = jinja2.Environment(undefined=jinja2.StrictUndefined)  # a missing name or key raises
ENV.filters.update(
    fixed=lambda x, digits: formatting.number(x, digits),
    signed=lambda x, digits: formatting.number(x, digits, signed=True),
    p=formatting.p_value,
    steps=formatting.steps,
    word=lambda count, words: words.get(count, count),
)


@functools.cache
def _compiled(source: str):
    return ENV.compile_expression(source, undefined_to_none=False)


def _value(source: str, names: dict) -> str:
    value = _compiled(source)(**names)
    if isinstance(value, (float, bool)) or value is None:
        raise TypeError(f"gives {value!r}, not text: format it (| fixed(digits), | p, ...)")
    return str(value)  # a StrictUndefined raises here, naming what is missing


def _shown(path: Path) -> str:
    """A path as the messages give it: from the repository's root where it lies inside."""
    path = path.resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def render(template: Path, names: dict) -> list[Line]:
    """The doc's lines from its template: the header, then each template line."""
    lines, failures = [Line("header", [HEADER.format(name=template.name)], [])], []
    for number, raw in enumerate(template.read_text().splitlines(), 1):
        where = f"{_shown(template)}:{number}"
        pieces = PLACEHOLDER.split(raw)
        figures = []
        for source in pieces[1::2]:
            try:
                figures.append((source.strip(), _value(source, names)))
            except Exception as err:  # any failure of an expression is the template's
                failures.append(f"{where}: {{{{{source}}}}}: {type(err).__name__}: {err}")
                figures.append((source.strip(), "?"))
        lines.append(Line(where, pieces[0::2], figures))
    if failures:
        raise TemplateError(failures)
    return lines


def _explain(doc: str, number: int, line: Line, actual: str) -> list[str]:
    """What differs on one line: the figures whose values the doc does not have, or else its
    text."""
    pattern = "(.*?)".join(re.escape(t) for t in line.text)
    found = re.fullmatch(pattern, actual)
    if found:
        wrong = [
            f"{doc}:{number}: {{{{ {source} }}}} is {value!r} by the results, {given!r} in the doc"
            for (source, value), given in zip(line.figures, found.groups(), strict=True)
            if value != given
        ]
        if wrong:
            return [f"{w} ({line.template})" for w in wrong]
    return [
        f"{doc}:{number}: differs from {line.template}:\n  doc:      {actual}\n  rendered: {line}"
    ]


def compare(doc: str, lines: list[Line], actual: list[str]) -> list[str]:
    """Every difference between a doc's rendering and the doc, by line and figure."""
    rendered = [str(line) for line in lines]
    problems = []
    matcher = difflib.SequenceMatcher(a=rendered, b=actual, autojunk=False)
    for op, a0, a1, b0, b1 in matcher.get_opcodes():
        if op == "equal":
            continue
        for k in range(max(a1 - a0, b1 - b0)):
            i, j = a0 + k, b0 + k
            if i < a1 and j < b1:
                problems += _explain(doc, j + 1, lines[i], actual[j])
            elif i < a1:
                problems.append(f"{doc}:{j + 1}: lacks {lines[i].template}: {rendered[i]}")
            else:
                problems.append(f"{doc}:{j + 1}: not in its template: {actual[j]}")
    return problems


def templates() -> list[Path]:
    return sorted(TEMPLATES.glob("*.md"))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="compare, write nothing")
    parser.add_argument(
        "--results",
        type=Path,
        default=ROOT / "docs",
        help="the folder holding results/ and results-turn6deg/ (default: docs/)",
    )
    parser.add_argument(
        "--docs", type=Path, default=ROOT / "docs", help="the rendered docs' folder (docs/)"
    )
    args = parser.parse_args(argv)
    names = docs_figures.context(args.results)
    problems, rendered = [], {}
    for template in templates():
        try:
            rendered[template.name] = render(template, names)
        except TemplateError as err:
            problems += err.messages
    for name, lines in rendered.items():
        doc = args.docs / name
        if args.check:
            actual = doc.read_text().splitlines() if doc.exists() else []
            problems += compare(f"docs/{name}", lines, actual)
        elif not problems:
            doc.write_text("".join(f"{line}\n" for line in lines))
    for problem in problems:
        print(problem)
    figures = sum(len(line.figures) for lines in rendered.values() for line in lines)
    verb = "checked" if args.check else "written" if not problems else "not written"
    print(f"{len(rendered)} docs, {figures} figures {verb}; {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
