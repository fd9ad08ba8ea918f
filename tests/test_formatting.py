"""One formatter writes every figure (mdac.analysis.formatting): its conventions, and every
committed report's tables written again from its JSON by it, to the byte."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from mdac.analysis import formatting, metrics
from mdac.analysis.generalization import differences_table, summary_table

ROOT = Path(__file__).resolve().parents[1]


def stat(mean, low, high, n=5, of=5):
    return {"n": n, "of": of, "mean": mean, "low": low, "high": high}


def test_a_value_is_written_to_its_digits_signed_on_request_and_a_dash_when_missing():
    assert formatting.number(0.2749, 2) == "0.27"
    assert formatting.number(0.2749, 2, signed=True) == "+0.27"
    assert formatting.number(-3, 1, signed=True) == "-3.0"
    assert formatting.number(None, 2) == formatting.number(math.nan, 2) == "–"
    assert formatting.p_value(0.07149) == "0.071" and formatting.p_value(None) == "–"


def test_an_interval_is_the_mean_then_its_bounds_and_only_the_mean_is_signed():
    s = stat(0.27, 0.05, 0.49)
    assert formatting.interval(s, 2) == "0.27 [0.05, 0.49]"
    assert formatting.interval(s, 2, signed=True) == "+0.27 [0.05, 0.49]"
    assert formatting.bounds(stat(-57, -224.4, 119.6), 0) == "[-224, 120]"


@pytest.mark.parametrize(
    ("s", "digits", "counted", "cell"),
    [
        (stat(717.3, 262.0, 949.2, n=3, of=10), 0, True, "717 [262, 949] (3/10)"),
        (stat(717.3, 262.0, 949.2, n=3, of=10), 0, False, "717 [262, 949]"),
        (stat(20.0, 20.0, 20.0), 1, True, "20.0"),  # no spread: the mean alone
        (stat(0.5, math.nan, math.nan, n=1, of=1), 2, True, "0.50 (n = 1, no CI)"),
        (stat(None, None, None, n=0), 2, True, "–"),  # as read back from strict JSON
    ],
)
def test_a_results_table_cell_follows_the_reports_convention(s, digits, counted, cell):
    assert formatting.table_cell(s, digits, counted) == cell


def test_the_generalization_tables_keep_their_own_cells():
    assert formatting.levels_cell(stat(0.0, 0.0, 0.0), 2) == "0.00 [0.00, 0.00]"
    assert formatting.levels_cell(stat(0.8, None, None, n=1), 2) == "0.80 (n = 1)"
    assert formatting.contrast_cell(stat(0.27, 0.05, 0.49), 2) == "**+0.27 [0.05, 0.49]**"
    assert formatting.contrast_cell(stat(0.05, -0.04, 0.16), 2) == "+0.05 [-0.04, 0.16]"
    assert formatting.contrast_cell(stat(0.1, math.nan, math.nan, n=1), 2) == (
        "+0.10 (n = 1, no CI)"
    )


def _table_rows(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith("| ") and " | " in line[2:]]


@pytest.mark.parametrize(
    "folder",
    sorted(p.parent for p in ROOT.glob("docs/results*/*/results.json")),
    ids=lambda folder: f"{folder.parent.name}/{folder.name}",
)
def test_every_committed_results_table_is_the_formatter_over_its_results_json(folder):
    results = json.loads((folder / "results.json").read_text())
    digits = {m.name: m.digits for m in metrics.METRICS}
    rows = _table_rows((folder / "results.md").read_text())[1:]  # under the header
    written = [
        [str(len(c["seeds"]))]
        + [formatting.table_cell(c["stats"][k], digits[k]) for k in results["metrics"]]
        for c in results["conditions"]
    ] + [
        [" - ".join(d["methods"])]
        + [formatting.table_cell(d["stats"][m.name], m.digits) for m in metrics.in_differences()]
        for d in results["differences"]
    ]
    rows = [r for r in rows if not r.startswith("| condition |")]
    assert len(rows) == len(written)
    for row, cells in zip(rows, written, strict=True):
        assert row.split(" | ", 1)[1] == " | ".join(cells) + " |"


def test_the_committed_generalization_tables_are_written_again_to_the_byte():
    folder = ROOT / "docs" / "results" / "generalization"
    rows = json.loads((folder / "generalization.json").read_text())["rows"]
    text = (folder / "generalization.md").read_text()
    assert summary_table(rows)[1] in text and differences_table(rows)[1] in text


def test_a_report_s_json_writes_a_missing_figure_as_null_never_a_bare_nan():
    text = formatting.strict_json({"mean": math.nan, "bounds": (-math.inf, 1.5), "n": 0})
    assert json.loads(text) == {"mean": None, "bounds": [None, 1.5], "n": 0}
    assert "NaN" not in text and "Infinity" not in text


@pytest.mark.parametrize(
    "path",
    sorted(ROOT.glob("docs/results*/*/*.json")),
    ids=lambda path: str(path.relative_to(ROOT / "docs")),
)
def test_every_committed_report_json_is_strict_json(path):
    def refuse(constant):
        raise ValueError(f"{path}: {constant} is not JSON")

    json.loads(path.read_text(), parse_constant=refuse)
