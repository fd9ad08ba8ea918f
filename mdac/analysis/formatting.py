"""How a figure is written: every number of the report's tables (results.md,
generalization.md) and of the docs that quote them (scripts/render_docs.py) goes through
these functions, so a figure reads the same wherever it appears and its format is changed
in one place.

A statistic is the dict of ``mdac.analysis.statistics``: ``n`` seeds with a value of ``of``,
their ``mean`` and the ``low`` and ``high`` ends of its 95% interval, any of them missing
(NaN, or None once read back from a strict JSON file). Each table keeps its own convention
for the cells that are not a plain interval (one seed, no spread, seeds without a value);
each is one function below, built on ``number`` and ``interval``.
"""

from __future__ import annotations

import json
import math

DASH = "–"  # a cell or figure with no value


def _float(value) -> float:
    return math.nan if value is None else float(value)


def number(value, digits: int, signed: bool = False) -> str:
    """A value to ``digits`` decimals (``signed``: with its sign, +0.27); DASH if missing."""
    value = _float(value)
    if not math.isfinite(value):
        return DASH
    return f"{value:{'+' if signed else ''}.{digits}f}"


def steps(count) -> str:
    """A count of env steps with thousands' commas (27,474), as the docs' prose writes them."""
    return f"{int(count):,}"


def p_value(p, digits: int = 3) -> str:
    """A test's p (0.071), DASH where no test was possible."""
    return number(p, digits)


def bounds(stat: dict, digits: int) -> str:
    """``[low, high]``: the interval alone."""
    return f"[{number(stat['low'], digits)}, {number(stat['high'], digits)}]"


def interval(stat: dict, digits: int, signed: bool = False) -> str:
    """``mean [low, high]``: a mean with its interval (``signed``: a difference, +0.27 [0.05,
    0.49]; only the mean carries the sign)."""
    return f"{number(stat['mean'], digits, signed)} {bounds(stat, digits)}"


def table_cell(stat: dict, digits: int, counted: bool = True) -> str:
    """A cell of the report's results table (results.md) and of its differences: DASH where
    no seed has a value; the mean alone where the seeds do not spread (or one seed); "(n =
    1, no CI)" for a difference of one seed; and, unless ``counted`` is False, "(n/N)"
    where only n of the N seeds have a value."""
    if stat["n"] == 0:
        return DASH
    low, high = _float(stat["low"]), _float(stat["high"])
    if math.isnan(low) and math.isnan(high):
        text = f"{number(stat['mean'], digits)} (n = {stat['n']}, no CI)"
    elif low == high:
        text = number(stat["mean"], digits)
    else:
        text = interval(stat, digits)
    return text if stat["n"] == stat["of"] or not counted else f"{text} ({stat['n']}/{stat['of']})"


def levels_cell(stat: dict, digits: int) -> str:
    """A cell of the generalization table (generalization.md): DASH where no seed has a
    value, "mean (n = 1)" for one seed, else ``mean [low, high]`` (even where they agree)."""
    if stat["n"] == 0 or not math.isfinite(_float(stat["mean"])):
        return DASH
    if stat["n"] == 1 or not math.isfinite(_float(stat["low"])):
        return f"{number(stat['mean'], digits)} (n = {stat['n']})"
    return interval(stat, digits)


def excludes_zero(stat: dict) -> bool:
    """The interval lies wholly above or below 0."""
    return _float(stat["low"]) > 0 or _float(stat["high"]) < 0


def contrast_cell(stat: dict, digits: int) -> str:
    """A cell of the generalization differences: a signed ``mean [low, high]``, bold where
    the interval excludes 0; "(n = 1, no CI)" with one seed."""
    if not math.isfinite(_float(stat["mean"])):
        return DASH
    if not math.isfinite(_float(stat["low"])):
        return f"{number(stat['mean'], digits, signed=True)} (n = {stat['n']}, no CI)"
    text = interval(stat, digits, signed=True)
    return f"**{text}**" if excludes_zero(stat) else text


def strict_json(value) -> str:
    """A report's JSON file (results.json, generalization.json, an evaluation's report.json)
    as strict JSON: every missing figure (NaN, an infinity) written ``null``, which any
    parser reads (JavaScript's, Python's ``allow_nan=False``), where ``json.dumps`` would
    write a bare ``NaN``; anything else JSON has no type for as its text."""
    return json.dumps(_nulled(value), indent=2, allow_nan=False, default=str)


def _nulled(node):
    if isinstance(node, dict):
        return {k: _nulled(v) for k, v in node.items()}
    if isinstance(node, (list, tuple)):
        return [_nulled(v) for v in node]
    if isinstance(node, float) and not math.isfinite(node):
        return None
    return node
