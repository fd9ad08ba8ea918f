"""Do the docs quote the numbers their results give? Every figure of ``CHECKS``, checked.

    python scripts/check_docs_numbers.py              # prints each check; exit 1 on a mismatch
    python scripts/check_docs_numbers.py --docs DIR   # check copies of the docs kept in DIR

Each check names a doc (docs/reproduction.md, docs/extensions.md), the text it must contain
and where each figure in that text comes from:

- a condition's metric in a committed report's ``results.json`` (docs/results/<name>/,
  docs/results-turn6deg/<name>/), printed as the report prints it: ``mean [low, high]
  (n/N)``, and checked against the report's own ``results.md`` cell as well, so the format
  here cannot drift from the report's; or its mean, its interval, its count of seeds, a
  seed's value, or the range over seeds;
- a difference between two methods (``differences`` of results.json), and how it moves with
  the bootstrap's resampling seed, Welch's t-test on the same per-seed values, or Fisher's
  exact test on two counts of seeds;
- a count or an episode read from the kept runs themselves (``<report>/runs/**/seed<k>/``:
  episodes.csv, eval.csv, summary.json), for figures no metric of the report holds (e.g.
  the successes of one seed after its noise has annealed).

The text is compared with its whitespace collapsed (the docs wrap their lines). Nothing is
trained and nothing but these files is read; tests/test_docs_numbers.py runs ``main``.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import functools
import json
import math
import re
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = {"": ROOT / "docs" / "results", "6deg/": ROOT / "docs" / "results-turn6deg"}

# The digits the report prints each metric with (mdac.analysis.metrics.METRICS); a change
# there shows up as a mismatch with results.md in ``cell``.
DIGITS = {
    "stable_episode": 0,
    "sustained_episode": 0,
    "first_success": 0,
    "successes": 0,
    "final_success": 2,
    "final_greedy": 2,
    "steps_to_target": 0,
    "mean_speed": 1,
    "speed_worker_fraction": 2,
    "straight_speed": 1,
    "corner_speed": 1,
    "after_speed": 1,
    "slows_at_corner": 2,
}

# The extensions' variants by the names its doc gives them.
PAPER = "obs.target=False, reward=shared, worker=ddpg"
VARIANTS = {
    "paper": PAPER,
    "td3": "obs.target=False, reward=shared, worker=td3",
    "per_module": "obs.target=False, reward=per_module, worker=ddpg",
    "target": "obs.target=True, reward=shared, worker=ddpg",
}
BASELINE = "learner.gamma=0.9, maze.settings.step_reward=None"  # the reward check's
STEP0 = "learner.gamma=0.9, maze.settings.step_reward=0"
GAMMA99 = "learner.gamma=0.99, maze.settings.step_reward=None"


class Mismatch(Exception):
    """A figure that cannot be produced as the doc means it (e.g. results.md disagrees)."""


# ---------------------------------------------------------------------------- the sources


@dataclasses.dataclass(frozen=True)
class Src:
    what: str  # where the figure comes from, printed with the check
    get: Callable[[], str]


def _folder(report: str) -> Path:
    prefix, name = ("6deg/", report[5:]) if report.startswith("6deg/") else ("", report)
    return RESULTS[prefix] / name


@functools.cache
def _results(report: str) -> dict:
    return json.loads((_folder(report) / "results.json").read_text())


def _condition(report: str, method: str, v0: float, variant: str = "", maze: str | None = None):
    found = [
        c
        for c in _results(report)["conditions"]
        if c["method"] == method
        and c["v0"] == v0
        and c["variant"] == variant
        and (maze is None or c["maze"] == maze)
    ]
    if len(found) != 1:
        raise Mismatch(f"{report}: {len(found)} conditions {method}, v0 {v0}, {variant!r}")
    return found[0]


def _number(value: float | None) -> float:
    """A value of results.json (NaN: no value, written as NaN or null)."""
    return math.nan if value is None else float(value)


def _fmt(stat: dict, digits: int, counted: bool = True) -> str:
    """As ``mdac.analysis.report._fmt`` prints a mean over seeds."""
    if stat["n"] == 0:
        return "–"
    mean, low, high = (_number(stat[k]) for k in ("mean", "low", "high"))
    if math.isnan(low) and math.isnan(high):
        text = f"{mean:.{digits}f} (n = {stat['n']}, no CI)"
    elif low == high:
        text = f"{mean:.{digits}f}"
    else:
        text = f"{mean:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"
    return text if stat["n"] == stat["of"] or not counted else f"{text} ({stat['n']}/{stat['of']})"


@functools.cache
def _markdown_cells(report: str) -> dict[tuple[str, str], str]:
    """(row label, column header) -> cell of the report's own results table."""
    cells, header = {}, None
    for line in (_folder(report) / "results.md").read_text().splitlines():
        if line.startswith("| condition | seeds |"):
            header = [c.strip() for c in line.strip().strip("|").split("|")]
        elif line.startswith("## "):
            header = None
        elif header and line.startswith("| ") and not line.startswith("|---"):
            row = [c.strip() for c in line.strip().strip("|").split("|")]
            cells.update({(row[0], h): c for h, c in zip(header, row, strict=False)})
    return cells


@functools.cache
def _headers(report: str) -> dict[str, str]:
    """metric name -> its column header, through the definitions results.md lists."""
    text = (_folder(report) / "results.md").read_text()
    by_definition = {d: h for h, d in re.findall(r"^- \*(.+?)\*: (.+)$", text, re.M)}
    return {name: by_definition[d] for name, d in _results(report)["metrics"].items()}


def _definition(report: str, metric: str) -> str:
    return _results(report)["metrics"][metric]


def _label(report: str, c: dict) -> str:
    several = len({x["maze"] for x in _results(report)["conditions"]}) > 1
    head = ", ".join([*([c["maze"]] if several else []), c["method"], f"v0 = {c['v0']:g}"])
    return head + (f" ({c['variant']})" if c["variant"] else "")


def cell(report, method, v0, metric, variant="", maze=None) -> Src:
    """A condition's metric as the results table prints it: mean [CI] (n/N)."""

    def get():
        c = _condition(report, method, v0, variant, maze)
        text = _fmt(c["stats"][metric], DIGITS[metric])
        printed = _markdown_cells(report).get((_label(report, c), _headers(report)[metric]))
        if printed != text:
            raise Mismatch(f"results.json gives {text!r}, results.md prints {printed!r}")
        return text

    return Src(f"{report} {method} v0={v0:g} {variant} {metric}", get)


def ci(report, method, v0, metric, variant="", maze=None) -> Src:
    """mean [low, high], without the count of seeds."""

    def get():
        stat = _condition(report, method, v0, variant, maze)["stats"][metric]
        return _fmt(stat, DIGITS[metric], counted=False)

    return Src(f"{report} {method} v0={v0:g} {variant} {metric} (mean, CI)", get)


def mean(report, method, v0, metric, variant="", maze=None, digits=None) -> Src:
    def get():
        stat = _condition(report, method, v0, variant, maze)["stats"][metric]
        return f"{_number(stat['mean']):.{DIGITS[metric] if digits is None else digits}f}"

    return Src(f"{report} {method} v0={v0:g} {variant} {metric} (mean)", get)


def n(report, method, v0, metric, variant="", maze=None, words=None, missing=False) -> Src:
    """How many seeds have a value (``missing``: how many have none); ``words``: a number
    the doc writes as a word (e.g. {0: "no"})."""

    def get():
        stat = _condition(report, method, v0, variant, maze)["stats"][metric]
        count = stat["of"] - stat["n"] if missing else stat["n"]
        return (words or {}).get(count, str(count))

    return Src(f"{report} {method} v0={v0:g} {variant} {metric} ({'no ' if missing else ''}n)", get)


def seeds(report, method, v0, variant="", maze=None) -> Src:
    return Src(
        f"{report} {method} v0={v0:g} {variant} (seeds)",
        lambda: str(len(_condition(report, method, v0, variant, maze)["seeds"])),
    )


def per_seed(report, method, v0, metric, seed, variant="", maze=None, digits=None) -> Src:
    def get():
        c = _condition(report, method, v0, variant, maze)
        value = _number(c["per_seed"][c["seeds"].index(seed)][metric])
        return f"{value:.{DIGITS[metric] if digits is None else digits}f}"

    return Src(f"{report} {method} v0={v0:g} {variant} {metric} seed {seed}", get)


def over_seeds(conditions, metric, pick, digits=None, keep=lambda x: True) -> Src:
    """``pick`` (min, max, len, ...) of the seeds' finite values that ``keep`` accepts, over
    one or several conditions ((report, method, v0[, variant]), ...)."""

    def get():
        values = []
        for report, method, v0, *variant in conditions:
            c = _condition(report, method, v0, *variant)
            values += [
                float(p[metric])
                for p in c["per_seed"]
                if p[metric] is not None and math.isfinite(p[metric]) and keep(p[metric])
            ]
        value = pick(values)
        return (
            str(value)
            if pick is len
            else f"{value:.{DIGITS[metric] if digits is None else digits}f}"
        )

    return Src(f"{pick.__name__} over seeds of {metric} in {conditions}", get)


def _difference(report, maze, variant, methods=("mdac", "double_ddpg")) -> dict:
    found = [
        d
        for d in _results(report)["differences"]
        if d["maze"] == maze and d["variant"] == variant and d["methods"] == list(methods)
    ]
    if len(found) != 1:
        raise Mismatch(f"{report}: {len(found)} differences {maze} {variant!r} {methods}")
    return found[0]


def difference(report, maze, variant, metric, robust=False) -> Src:
    """A method difference as the docs print it: signed mean [low, high]. ``robust``: only if
    the interval excludes 0 for every bootstrap resampling seed 0-19 (the docs' bold)."""

    def get():
        stat = _difference(report, maze, variant)["stats"][metric]
        d = DIGITS[metric]
        text = f"{stat['mean']:+.{d}f} [{stat['low']:.{d}f}, {stat['high']:.{d}f}]"
        if robust:
            bounds = _bootstrap_bounds(report, maze, variant, metric)
            if not all(low > 0 or high < 0 for low, high in bounds):
                return text + " (NOT ROBUST: some resampling seed's interval holds 0)"
        return text

    return Src(f"{report} {maze} {variant} {metric} (mdac - double_ddpg)", get)


def _per_seed_pair(report, maze, variant, metric, methods=("mdac", "double_ddpg")):
    rows = {
        c["method"]: c
        for c in _results(report)["conditions"]
        if c["maze"] == maze and c["variant"] == variant
    }
    return [[float(p[metric]) for p in rows[m]["per_seed"]] for m in methods]


@functools.cache
def _bootstrap_bounds(report, maze, variant, metric, seeds=tuple(range(20))):
    from mdac.analysis.statistics import mean_difference

    a, b = _per_seed_pair(report, maze, variant, metric)
    return tuple((s["low"], s["high"]) for s in (mean_difference(a, b, seed=k) for k in seeds))


def bootstrap_bound(report, maze, variant, metric, bound, pick, fmt="+.3f") -> Src:
    """The least or greatest (``pick``) low or high end (``bound``) of the difference's
    interval over the bootstrap resampling seeds 0-19."""

    def get():
        value = pick(b[bound == "high"] for b in _bootstrap_bounds(report, maze, variant, metric))
        return f"{value:{fmt}}"

    return Src(f"{report} {maze} {variant} {metric}: {pick.__name__} {bound} over seeds 0-19", get)


def welch(report, maze, variant, metric, digits=2) -> Src:
    def get():
        from scipy.stats import ttest_ind

        a, b = _per_seed_pair(report, maze, variant, metric)
        return f"{ttest_ind(a, b, equal_var=False).pvalue:.{digits}f}"

    return Src(f"{report} {maze} {variant} {metric}: Welch p", get)


def fisher(first, second, metric, digits=2) -> Src:
    """Fisher's exact test (two-sided) on how many seeds of two conditions have a value."""

    def get():
        from scipy.stats import fisher_exact

        table = []
        for report, method, v0, *variant in (first, second):
            stat = _condition(report, method, v0, *variant)["stats"][metric]
            table.append([stat["n"], stat["of"] - stat["n"]])
        return f"{fisher_exact(table).pvalue:.{digits}f}"

    return Src(f"Fisher p of {metric} counts, {first} vs {second}", get)


def count_differences(report, keep) -> Src:
    return Src(
        f"{report}: differences counted",
        lambda: str(sum(keep(d) for d in _results(report)["differences"])),
    )


def differences_range(report, metric, pick, keep) -> Src:
    def get():
        values = [d["stats"][metric]["mean"] for d in _results(report)["differences"] if keep(d)]
        return f"{pick(values):+.{DIGITS[metric]}f}"

    return Src(f"{report}: {pick.__name__} of the {metric} differences", get)


# -- the kept runs' own files


def _run(report: str, *parts: str, seed: int) -> Path:
    """The run folder of ``seed`` under ``<report>/runs`` whose path holds every part."""
    found = [
        p.parent
        for p in (_folder(report) / "runs").rglob(f"seed{seed}/episodes.csv")
        if all(part in p.parent.parts for part in parts)
    ]
    if len(found) != 1:
        raise Mismatch(f"{report}: {len(found)} runs of seed {seed} under {parts}")
    return found[0]


@functools.cache
def _csv(path: Path) -> dict[str, list[float]]:
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def _successes(run: Path) -> list[float]:
    ep = _csv(run / "episodes.csv")
    return [e for e, s in zip(ep["episode"], ep["success"], strict=True) if s > 0]


def _greedy(run: Path) -> list[float]:
    ev = _csv(run / "eval.csv")
    return [e for e, s in zip(ev["episode"], ev["success_rate"], strict=True) if s > 0]


def from_runs(what: str, fn: Callable[[], object], fmt: str = "") -> Src:
    return Src(what, lambda: format(fn(), fmt))


def train_successes(report, *parts, seed, after=-math.inf, before=math.inf) -> Src:
    """Training successes of one run in the episodes e with after < e < before."""
    return from_runs(
        f"{report} {parts} seed {seed}: successes in ({after}, {before})",
        lambda: sum(after < e < before for e in _successes(_run(report, *parts, seed=seed))),
    )


def success_episode(report, *parts, seed, pick, after=-math.inf, greedy=False) -> Src:
    """The first or last (``pick``) episode after ``after`` that reached the target, in
    training or (``greedy``) in a greedy evaluation."""

    def get():
        episodes = (_greedy if greedy else _successes)(_run(report, *parts, seed=seed))
        return f"{pick(e for e in episodes if e > after):.0f}"

    return Src(f"{report} {parts} seed {seed}: {pick.__name__} {'greedy ' * greedy}success", get)


def pooled_successes(report, *parts, seeds, after=-math.inf, before=math.inf) -> Src:
    """Training successes in (after, before) summed over several seeds."""

    def get():
        return str(
            sum(
                sum(after < e < before for e in _successes(_run(report, *parts, seed=k)))
                for k in seeds
            )
        )

    return Src(f"{report} {parts} seeds {list(seeds)}: successes in ({after}, {before})", get)


def seeds_with(report, *parts, seeds, test) -> Src:
    """How many of the seeds' runs pass ``test(run folder)``."""
    return Src(
        f"{report} {parts}: seeds passing {test.__name__}",
        lambda: str(sum(bool(test(_run(report, *parts, seed=k))) for k in seeds)),
    )


def reached_greedily(run: Path) -> bool:
    return bool(_greedy(run))


def final_greedy_fails(run: Path) -> bool:
    return not json.loads((run / "summary.json").read_text())["final_greedy"]["success"]


def seconds(report, *parts, seed=0) -> Src:
    """A batched job's training time (its summary.json; every seed of the job has it)."""
    return from_runs(
        f"{report} {parts}: training seconds",
        lambda: json.loads((_run(report, *parts, seed=seed) / "summary.json").read_text())[
            "seconds"
        ],
        ".0f",
    )


def noise_ends(report, *parts, seed=0) -> Src:
    """The last training episode with exploration noise above 0."""

    def get():
        ep = _csv(_run(report, *parts, seed=seed) / "episodes.csv")
        return (
            f"{max(e for e, s in zip(ep['episode'], ep['noise_scale'], strict=True) if s > 0):.0f}"
        )

    return Src(f"{report} {parts}: last episode with noise", get)


def greedy_after_stable(report, *parts, method, v0, digits=2) -> Src:
    """Mean over the seeds that reached stable success of their greedy success rate over
    the evaluations from their stable episode to the end of the run."""

    def get():
        c = _condition(report, method, v0)
        rates = []
        for seed, p in zip(c["seeds"], c["per_seed"], strict=True):
            if p["stable_episode"] is None or not math.isfinite(p["stable_episode"]):
                continue
            ev = _csv(_run(report, *parts, seed=seed) / "eval.csv")
            later = [
                s
                for e, s in zip(ev["episode"], ev["success_rate"], strict=True)
                if e >= p["stable_episode"]
            ]
            rates.append(sum(later) / len(later))
        return f"{sum(rates) / len(rates):.{digits}f}"

    return Src(f"{report} {method} v0={v0:g}: greedy success after stable", get)


def plotted_greedy_peak(report, *parts, seeds, window=5) -> Src:
    """The highest mean over seeds of the last ``window`` greedy evaluations (success.png)."""

    def get():
        rates = [_csv(_run(report, *parts, seed=k) / "eval.csv")["success_rate"] for k in seeds]
        mean = [sum(r[i] for r in rates) / len(rates) for i in range(len(rates[0]))]
        trailing = [
            sum(mean[max(0, i - window + 1) : i + 1]) / len(mean[max(0, i - window + 1) : i + 1])
            for i in range(len(mean))
        ]
        return f"{max(trailing):.2f}"

    return Src(f"{report} {parts}: peak of the plotted greedy success", get)


def collisions_last(report, *parts, seeds, pick, last=100) -> Src:
    """``pick`` (min, max) over seeds of the collisions in their last episodes."""

    def get():
        counts = [
            sum(_csv(_run(report, *parts, seed=k) / "episodes.csv")["collision"][-last:])
            for k in seeds
        ]
        return f"{pick(counts):.0f}"

    return Src(f"{report} {parts}: {pick.__name__} collisions in the last {last}", get)


# ----------------------------------------------------------------------------- the checks


@dataclasses.dataclass(frozen=True)
class Check:
    doc: str  # a file under docs/
    text: str  # what the doc must contain, {0}, {1}, ... filled from ``sources``
    sources: tuple[Src, ...] = ()


def _row(doc, report, method, v0, variant="", maze=None) -> Check:
    """A doc's copy of a results-table row, its first columns: condition, seeds, stable
    success, sustained success, first success."""
    label = (
        (f"{maze}, " if maze else "")
        + f"{method}, v0 = {v0:g}"
        + (f" ({variant})" if variant else "")
    )
    return Check(
        doc,
        f"| {label} | {{0}} | {{1}} | {{2}} | {{3}} |",
        (
            seeds(report, method, v0, variant, maze),
            *(
                cell(report, method, v0, m, variant, maze)
                for m in ("stable_episode", "sustained_episode", "first_success")
            ),
        ),
    )


def C(doc: str, text: str, *sources: Src) -> Check:
    """One check, as the list below writes it."""
    return Check(doc, text, sources)


R, E = "reproduction.md", "extensions.md"
M1S, M1M, M2, M3 = "maze1_speeds", "maze1_methods", "maze2_methods", "maze3_methods"
RC, EXT = "reward_check", "extensions"
S6, M6, T6, U6 = (f"6deg/{name}" for name in (M1S, M1M, M2, M3))
DD, MD, SUS, STB = "double_ddpg", "mdac", "sustained_episode", "stable_episode"
NONE, NO = {0: "none"}, {0: "no"}
TD3, PROGRESS, TARGET = VARIANTS["td3"], VARIANTS["per_module"], VARIANTS["target"]


def _s(what: str, get: Callable[[], object]) -> Src:
    return Src(what, lambda: str(get()))


G = "generalization.md"


@functools.cache
def _family() -> dict:
    return json.loads((RESULTS[""] / "corridor_family.json").read_text())


def family(*keys: str) -> Src:
    """A figure of scripts/family_stats.py's docs/results/corridor_family.json."""

    def get():
        node = _family()
        for key in keys:
            node = node[key]
        return f"{node:g}" if isinstance(node, float) else str(node)

    return Src(f"corridor_family.json {'.'.join(keys)}", get)


@functools.cache
def _generalization() -> dict:
    return json.loads((RESULTS[""] / "generalization" / "generalization.json").read_text())


def _gen_stat(stat: dict, digits: int, signed: bool = False) -> str:
    sign = "+" if signed else ""
    return f"{stat['mean']:{sign}.{digits}f} [{stat['low']:.{digits}f}, {stat['high']:.{digits}f}]"


def gen(arm: str, levels, key: str, digits: int = 2, signed: bool = False) -> Src:
    """A contender's mean [CI] at N in docs/results/generalization/generalization.json."""

    def get():
        row = next(
            r
            for r in _generalization()["table"]
            if r["arm"] == arm and str(r["levels"]) == str(levels)
        )
        return _gen_stat(row[key], digits, signed)

    return Src(f"generalization.json {arm} N={levels} {key}", get)


def _gen_difference(first: str, second: str, levels) -> dict:
    """The row first - second at N of ``differences`` in generalization.json."""
    return next(
        d
        for d in _generalization()["differences"]
        if d["first"] == first and d["second"] == second and str(d["levels"]) == str(levels)
    )


def gen_diff(first: str, second: str, levels, key: str, digits: int = 2) -> Src:
    """first - second at N: mean [CI] (``differences`` of generalization.json)."""

    def get():
        return _gen_stat(_gen_difference(first, second, levels)[key], digits, signed=True)

    return Src(f"generalization.json {first} - {second} N={levels} {key}", get)


def test_curve(arm: str) -> Src:
    """A contender's mean test success at N = 10, 100, 1000 and infinite."""

    def get():
        rows = {str(r["levels"]): r for r in _generalization()["table"] if r["arm"] == arm}
        return ", ".join(
            f"{rows[n]['test_success']['mean']:.2f}" for n in ("10", "100", "1000", "infinite")
        )

    return Src(f"generalization.json {arm}: test success against N", get)


def gen_welch(first: str, second: str, levels, test: str = "welch") -> Src:
    """first - second at N: the p of its test success, Welch's (or ``test="holm"``, Holm's
    adjusted one)."""

    def get():
        return f"{_gen_difference(first, second, levels)[f'{test}_p_test_success']:.3f}"

    return Src(f"generalization.json {first} - {second} N={levels} {test} p", get)


def _maze3_late_seeds() -> int:
    """Speed-controlling seeds of maze 3 that reach the target after the noise is gone."""
    return sum(
        any(e > 2400 for e in _successes(_run(M3, m, seed=k))) for m in (DD, MD) for k in range(5)
    )


def _maze3_after(episode: float) -> int:
    return sum(
        sum(e > episode for e in _successes(_run(M3, m, seed=k)))
        for m in ("ddpg", DD, MD)
        for k in range(5)
    )


def _count(report: str, metric: str, keep) -> int:
    return sum(c["stats"][metric]["n"] for c in _results(report)["conditions"] if keep(c))


def _last_of(report, method, seeds_) -> Src:
    return from_runs(
        f"{report} {method} seeds {seeds_}: last training success",
        lambda: max(_successes(_run(report, method, seed=k))[-1] for k in seeds_),
        ".0f",
    )


def _checks() -> list[Check]:
    c: list[Check] = []
    # -- every results-table row the docs copy: its first columns, the sustained one among them
    tables = (
        (M1S, [("ddpg", v) for v in (20, 25, 30, 37, 40)]),
        (M1M, [(m, v) for m in (DD, MD) for v in (40, 60)]),
        (M2, [(DD, 50), (MD, 50)]),
        (M3, [("ddpg", 40), (DD, 40), (MD, 40)]),
    )
    for report, conditions in tables:
        c += [_row(R, report, m, v) for m, v in conditions]
        c += [_row(R, "6deg/" + report, m, v) for m, v in conditions]
    c += [
        _row(E, EXT, m, 50 if z == "maze2" else 40, VARIANTS[k], maze=z)
        for z in ("maze2", "maze3")
        for m in (DD, MD)
        for k in VARIANTS
    ]
    for variant in (BASELINE, STEP0, GAMMA99):  # the reward check's own table
        c.append(
            C(
                R,
                "| {0} | {1} | {2} |",
                *(cell(RC, MD, 40, m, variant) for m in ("steps_to_target", STB, SUS)),
            )
        )
    for key, vs in VARIANTS.items():  # the switches' table: each method on its own
        for z, v0 in (("maze2", 50), ("maze3", 40)):
            bold = "**" if key == "per_module" and z == "maze2" else ""  # the doc's highlight
            c.append(
                C(
                    E,
                    f"| {key} | {{0}} | {bold}{{1}}{bold} | {{2}} | {bold}{{3}}{bold} "
                    "| {4} | {5} |",
                    *(
                        cell(EXT, m, v0, metric, vs, z)
                        for m in (DD, MD)
                        for metric in ("successes", "final_success")
                    ),
                    cell(EXT, DD, v0, SUS, vs, z),
                    cell(EXT, MD, v0, SUS, vs, z),
                )
            )

    for doc, report in ((R, M1M), (R, S6), (E, EXT)):  # the docs' copies of the definition
        c.append(
            C(
                doc,
                "- *sustained success from episode*: {0}",
                _s(
                    f"{report}: the sustained metric's definition",
                    lambda report=report: _definition(report, SUS),
                ),
            )
        )

    # -- reproduction.md: "In short" and the two criteria
    speeds3 = [(M3, DD, 40), (M3, MD, 40)]
    crawl = lambda x: x < 19  # noqa: E731 (maze 3's crawling seeds)
    c += [
        C(
            R,
            "(0.83-0.93 final success at 20-30; sustained success in {0}, {1} and {2} of 10 seeds)",
            *(n(M1S, "ddpg", v, SUS) for v in (20, 25, 30)),
        ),
        C(R, "(0.00 at 37 and 40; {0} seed sustains success)", n(M1S, "ddpg", 37, SUS, words=NO)),
        C(
            R,
            "sustained success: **partly**, at 60 in {0} of 10 seeds at {1}, at 40 in only {2} of "
            "10 | stable: does not hold (earlier); sustained: partly ({3}/5 at 40, {4}/5 at 60) |",
            n(M1M, MD, 60, SUS),
            ci(M1M, MD, 60, SUS),
            n(M1M, MD, 40, SUS),
            n(M6, MD, 40, SUS),
            n(M6, MD, 60, SUS),
        ),
        C(
            R,
            "(0.78, 0.87; sustained success in {0} and {1} of 10 seeds)",
            n(M1M, MD, 40, SUS),
            n(M1M, MD, 60, SUS),
        ),
        C(
            R,
            "(stable at {0}, as early as mdac; sustained in {1} of 10 seeds at {2} against "
            "mdac's {3} of 10)",
            mean(M1M, DD, 40, STB),
            n(M1M, DD, 40, SUS),
            mean(M1M, DD, 40, SUS),
            n(M1M, MD, 40, SUS),
        ),
        C(
            R,
            "sustained success: **partly** ({0} of 10 seeds, {1} never) | does not hold "
            "(sustained in {2} of 5) |",
            n(M1M, DD, 60, SUS),
            n(M1M, DD, 60, SUS, missing=True),
            n(M6, DD, 60, SUS),
        ),
        C(
            R,
            "stable earlier, sustained in {0} of 10 seeds against mdac's {1} | holds in direction "
            "(750 vs 599; sustained in {2} of 5 mdac seeds, {3} of 5 double_ddpg)",
            n(M2, DD, 50, SUS),
            n(M2, MD, 50, SUS),
            n(T6, MD, 50, SUS),
            n(T6, DD, 50, SUS),
        ),
        C(
            R,
            "300 per seed, from episode {0} to {1} (seed 0: {2} more at {3}-{4}) |",
            over_seeds([(M3, DD, 40)], "first_success", min),
            _last_of(M3, DD, (1, 2, 3, 4)),
            train_successes(M3, DD, seed=0, after=2400),
            success_episode(M3, DD, seed=0, pick=min, after=2400),
            success_episode(M3, DD, seed=0, pick=max),
        ),
        C(
            R,
            "302 per seed in bursts, stable in {0} of 5 seeds, sustained in {1}, final success 0 "
            "for all",
            n(M3, MD, 40, STB),
            n(M3, MD, 40, SUS, words=NONE),
        ),
        C(
            R,
            "in the last 100 episodes {0} of the 10 speed-controlling seeds crawl at {1}-{2} on "
            "average (double_ddpg seed 2: {3})",
            *(over_seeds(speeds3, "mean_speed", pick, keep=crawl) for pick in (len, min, max)),
            per_seed(M3, DD, 40, "mean_speed", 2),
        ),
        C(
            R,
            "(annealed to 0 by episode {0} in mazes 1 and 2, {1} in maze 3)",
            noise_ends(M1M, MD, "v0_40"),
            noise_ends(M3, MD),
        ),
        C(
            R,
            "every window of {0} consecutive training episodes, up to the run's end, has a "
            "training success rate >= {1} (at least {2} of {0})",
            *(
                _s(
                    f"the sustained metric's definition in results.json: {pattern}",
                    lambda pattern=pattern: re.search(pattern, _definition(M1M, SUS)).group(1),
                )
                for pattern in (
                    r"window of (\d+) consecutive",
                    r"success rate >= ([\d.]+)",
                    r"at least (\d+) of",
                )
            ),
        ),
    ]
    # -- maze 1, ddpg at fixed speeds
    c += [
        C(
            R,
            "sustained success in {0}, {1} and {2} of 10 seeds, from episode {3}, {4} and {5} on "
            "average | holds (0.64-0.91; sustained in {6}, {7} and {8} of 5 seeds",
            *(n(M1S, "ddpg", v, SUS) for v in (20, 25, 30)),
            *(mean(M1S, "ddpg", v, SUS) for v in (20, 25, 30)),
            *(n(S6, "ddpg", v, SUS) for v in (20, 25, 30)),
        ),
        C(
            R,
            "no seed's final greedy episode succeeds, {0} seed reaches sustained success | "
            "partly: at 37 it learns (0.75; sustained in {1} of 5 seeds), at 40 it degrades "
            "(0.37; {2} of 5) |",
            n(M1S, "ddpg", 40, SUS, words=NO),
            n(S6, "ddpg", 37, SUS),
            n(S6, "ddpg", 40, SUS),
        ),
        C(
            R,
            "At 37, {0} of 10 seeds reach the target in a greedy evaluation and {1} meet the "
            "stable criterion (from episode {2}-{3}), but all {1} lose it: over their evaluations "
            "from that episode to the end their greedy success is {4} on average, and in their "
            "last 100 training episodes the 10 seeds reach the target {5} between them; at 40, "
            "{6} seeds reach the target greedily and {7} meet the stable criterion.",
            seeds_with(M1S, "v0_37", seeds=range(10), test=reached_greedily),
            n(M1S, "ddpg", 37, STB),
            over_seeds([(M1S, "ddpg", 37)], STB, min),
            over_seeds([(M1S, "ddpg", 37)], STB, max),
            greedy_after_stable(M1S, "v0_37", method="ddpg", v0=37),
            _s(
                "maze1_speeds v0 37: training successes of every seed in its last 100 episodes",
                lambda: {1: "once"}.get(
                    round(
                        100
                        * sum(p["final_success"] for p in _condition(M1S, "ddpg", 37)["per_seed"])
                    ),
                    "NOT",
                ),
            ),
            seeds_with(M1S, "v0_40", seeds=range(10), test=reached_greedily),
            n(M1S, "ddpg", 40, STB),
        ),
    ]
    # -- maze 1, double_ddpg vs mdac
    c += [
        C(
            R,
            "Sustained success: **partly**: at v0 60 {0} of 10 seeds, from episode {1} on "
            "average (per seed {2}-{3}), an interval that reaches the paper's 600-700; at v0 40 "
            "only {4} of 10 seeds ever sustain it ({5}) | stable: does not hold (114, 188); "
            "sustained: partly ({6} in {7} of 5 seeds at 40, {8} in {9} of 5 at 60) |",
            n(M1M, MD, 60, SUS),
            ci(M1M, MD, 60, SUS),
            over_seeds([(M1M, MD, 60)], SUS, min),
            over_seeds([(M1M, MD, 60)], SUS, max),
            n(M1M, MD, 40, SUS),
            ci(M1M, MD, 40, SUS),
            mean(M6, MD, 40, SUS),
            n(M6, MD, 40, SUS),
            mean(M6, MD, 60, SUS),
            n(M6, MD, 60, SUS),
        ),
        C(
            R,
            "in every 50-episode window to the end) in {0} of 10 seeds at 40 and {1} of 10 at 60 |",
            n(M1M, MD, 40, SUS),
            n(M1M, MD, 60, SUS),
        ),
        C(
            R,
            "sustained in {0} of 10 seeds, from {1}, against mdac's {2} of 10 (Fisher p = {3});",
            n(M1M, DD, 40, SUS),
            ci(M1M, DD, 40, SUS),
            n(M1M, MD, 40, SUS),
            fisher((M1M, DD, 40), (M1M, MD, 40), SUS),
        ),
        C(
            R,
            "| does not hold (stable 106 vs 114; sustained {0} vs {1}, {2} of 5 seeds each) |",
            mean(M6, DD, 40, SUS),
            mean(M6, MD, 40, SUS),
            n(M6, DD, 40, SUS),
        ),
        C(
            R,
            "{0} of 10 seeds sustain it (from {1}), {2} never do, against {3} of 10 mdac seeds at "
            "60 (Fisher p = {4}) | does not hold (0.93; sustained in {5} of 5 seeds, from {6}) |",
            n(M1M, DD, 60, SUS),
            ci(M1M, DD, 60, SUS),
            n(M1M, DD, 60, SUS, missing=True),
            n(M1M, MD, 60, SUS, missing=True),
            fisher((M1M, DD, 60), (M1M, MD, 60), SUS),
            n(M6, DD, 60, SUS),
            mean(M6, DD, 60, SUS),
        ),
        C(
            R,
            "at 40 double_ddpg keeps its success in {0} of 10 seeds and mdac in {1} (the reverse "
            "of the paper's order), at 60 mdac in {2} and double_ddpg in {3} (the paper's "
            "direction, a count difference 10 seeds do not establish); at 6deg the counts are {4} "
            "and {5} of 5 at 40, {6} (mdac) and {7} at 60.",
            n(M1M, DD, 40, SUS),
            n(M1M, MD, 40, SUS),
            n(M1M, MD, 60, SUS),
            n(M1M, DD, 60, SUS),
            n(M6, DD, 40, SUS),
            n(M6, MD, 40, SUS),
            n(M6, MD, 60, SUS),
            n(M6, DD, 60, SUS),
        ),
    ]
    # -- the reward check
    g99 = dict(variant=GAMMA99)
    c += [
        C(
            R,
            "training time {0} s (gamma 0.99) and {1} s (step reward 0)",
            seconds(RC, "gamma0.99"),
            seconds(RC, "step_reward0"),
        ),
        C(
            R,
            "({0} of 5 seeds end with a failing greedy policy; one of them, seed {1}, is a dead "
            "run that never reached the target at all, in training or greedily, and its mean "
            "speed, {2}, is in the condition's {3}; the two seeds that end succeeding drive at "
            "{4} and {5})",
            seeds_with(RC, "gamma0.99", seeds=range(5), test=final_greedy_fails),
            _s(
                "reward check, gamma 0.99: the seed with no training and no greedy success",
                lambda: ", ".join(
                    str(k)
                    for k in range(5)
                    if not _successes(_run(RC, "gamma0.99", seed=k))
                    and not _greedy(_run(RC, "gamma0.99", seed=k))
                ),
            ),
            per_seed(RC, MD, 40, "mean_speed", 3, **g99),
            mean(RC, MD, 40, "mean_speed", **g99),
            per_seed(RC, MD, 40, "mean_speed", 0, **g99),
            per_seed(RC, MD, 40, "mean_speed", 4, **g99),
        ),
        C(
            R,
            "(sustained in {0} of 5 seeds, against {1} of 10 with the paper's reward)",
            n(RC, MD, 40, SUS, STEP0),
            n(RC, MD, 40, SUS, BASELINE),
        ),
    ]
    # -- maze 2
    c += [
        C(
            R,
            "sustained success in {0} of 10 mdac seeds (from {1}, near the end) against {2} of "
            "10 double_ddpg seeds ({3}) | partly (sustained in {4} of 5 mdac seeds, {5} of "
            "double_ddpg's) |",
            n(M2, MD, 50, SUS),
            mean(M2, MD, 50, SUS),
            n(M2, DD, 50, SUS),
            ci(M2, DD, 50, SUS),
            n(T6, MD, 50, SUS),
            n(T6, DD, 50, SUS, words=NONE),
        ),
    ]
    # -- maze 3
    c += [
        C(
            R,
            "one 41 times (episodes {0}-{1})",
            success_episode(M3, "ddpg", seed=2, pick=min),
            success_episode(M3, "ddpg", seed=2, pick=max),
        ),
        C(
            R,
            "(one of them only there, episodes {0}-{1})",
            success_episode(M3, "ddpg", seed=4, pick=min, greedy=True),
            success_episode(M3, "ddpg", seed=4, pick=max, greedy=True),
        ),
        C(
            R,
            "from episode {0} to {1} (first at {2} on average; seed 1 stops at {3}, seed 0 has "
            "{4} more at {5}-{6}), as many as mdac's",
            over_seeds([(M3, DD, 40)], "first_success", min),
            _last_of(M3, DD, (1, 2, 3, 4)),
            mean(M3, DD, 40, "first_success"),
            success_episode(M3, DD, seed=1, pick=max),
            train_successes(M3, DD, seed=0, after=2400),
            success_episode(M3, DD, seed=0, pick=min, after=2400),
            success_episode(M3, DD, seed=0, pick=max),
        ),
        C(
            R,
            "(the mean over seeds of the last 5 greedy evaluations, as plotted, is at most {0}); "
            "stable greedy success in {1} of 5 seeds (from {2}), sustained success in {3} (nor in "
            "any seed of the other two methods); final success 0.00 for every seed | partly "
            "(0.40, truncated; {4} seed stable or sustained) |",
            plotted_greedy_peak(M3, MD, seeds=range(5)),
            n(M3, MD, 40, STB),
            mean(M3, MD, 40, STB),
            _s(
                "maze 3: seeds sustained, every method",
                lambda: NONE.get(_count(M3, SUS, lambda c: True), "SOME"),
            ),
            _s(
                "6deg maze 3: seeds stable or sustained, every method",
                lambda: NO.get(
                    _count(U6, SUS, lambda c: True) + _count(U6, STB, lambda c: True), "SOME"
                ),
            ),
        ),
        C(
            R,
            "in the last 100 episodes {0} of the 10 seeds of the two speed-controlling methods "
            "drive at {1}-{2} on average (double_ddpg {3} and mdac {4} over seeds), the lowest "
            "speed the command allows being 16 (0.4 v0); the tenth, double_ddpg seed 2, averages "
            "{5}",
            *(over_seeds(speeds3, "mean_speed", pick, keep=crawl) for pick in (len, min, max)),
            mean(M3, DD, 40, "mean_speed"),
            mean(M3, MD, 40, "mean_speed"),
            per_seed(M3, DD, 40, "mean_speed", 2),
        ),
        C(
            R,
            "double_ddpg mostly between episodes 100 and 1900 ({0} of its {1} successful "
            "episodes over the 5 seeds), mdac in two phases, episodes 200-1800 ({2} of {3}) and "
            "again 2100-2800 ({4}, {5} of them in seeds 1, 2 and 4). The noise anneals to 0 at "
            "episode {6}; after it {7} of the 10 seeds still reach the target in training, mdac "
            "seed 4 {8} times (the last at episode {9}; its greedy evaluations succeed up to "
            "episode {10}), mdac seed 1 {11} times (the last at {12}) and double_ddpg seed 0 {13} "
            "times ({14}-{15}), and {16} does in the last 200 episodes.",
            pooled_successes(M3, DD, seeds=range(5), after=99, before=1900),
            pooled_successes(M3, DD, seeds=range(5)),
            pooled_successes(M3, MD, seeds=range(5), after=199, before=1800),
            pooled_successes(M3, MD, seeds=range(5)),
            pooled_successes(M3, MD, seeds=range(5), after=2099, before=2800),
            pooled_successes(M3, MD, seeds=(1, 2, 4), after=2099, before=2800),
            noise_ends(M3, MD),
            _s("maze 3: seeds reaching the target after 2400", _maze3_late_seeds),
            train_successes(M3, MD, seed=4, after=2400),
            success_episode(M3, MD, seed=4, pick=max),
            success_episode(M3, MD, seed=4, pick=max, greedy=True),
            train_successes(M3, MD, seed=1, after=2400),
            success_episode(M3, MD, seed=1, pick=max),
            train_successes(M3, DD, seed=0, after=2400),
            success_episode(M3, DD, seed=0, pick=min, after=2400),
            success_episode(M3, DD, seed=0, pick=max),
            _s(
                "maze 3: training successes after episode 2800, every method",
                lambda: NONE.get(_maze3_after(2800), "SOME"),
            ),
        ),
        C(
            R,
            "(a collision ends {0} one of the last 100 episodes of every mdac seed, and {1}-{2}% "
            "of double_ddpg's",
            _s(
                "maze 3 mdac: every seed's last 100 episodes end in a collision",
                lambda: {5: "every"}.get(
                    sum(
                        sum(_csv(_run(M3, MD, seed=k) / "episodes.csv")["collision"][-100:]) == 100
                        for k in range(5)
                    ),
                    "NOT EVERY",
                ),
            ),
            collisions_last(M3, DD, seeds=range(5), pick=min),
            collisions_last(M3, DD, seeds=range(5), pick=max),
        ),
    ]
    # -- the 6deg runs
    c += [
        C(
            R,
            "learns at 20-37 (stable in every seed but one at 25, which never reaches the target: "
            "{0}/{1} there; sustained in {2}, {3}, {4} and {5} of 5 seeds at 20, 25, 30, 37); "
            "degrades at 40 ({6}/5 seeds stable, {7}/5 sustained, final success {8})",
            n(S6, "ddpg", 25, STB),
            seeds(S6, "ddpg", 25),
            *(n(S6, "ddpg", v, SUS) for v in (20, 25, 30, 37)),
            n(S6, "ddpg", 40, STB),
            n(S6, "ddpg", 40, SUS),
            mean(S6, "ddpg", 40, "final_success"),
        ),
        C(R, "at 25, which never reaches the target: {0}/5", n(S6, "ddpg", 25, "first_success")),
        C(
            R,
            "sustained success in {0} of 5 seeds at 40 (from {1}) and {2} of 5 at 60 (from {3})",
            n(M6, MD, 40, SUS),
            mean(M6, MD, 40, SUS),
            n(M6, MD, 60, SUS),
            mean(M6, MD, 60, SUS),
        ),
        C(
            R,
            "(stable ~106; sustained in {0} of 5 seeds from {1}, mdac {2} of 5 from {3})",
            n(M6, DD, 40, SUS),
            mean(M6, DD, 40, SUS),
            n(M6, MD, 40, SUS),
            mean(M6, MD, 40, SUS),
        ),
        C(
            R,
            "(every seed stable, from {0}, and sustained, from {1})",
            mean(M6, DD, 60, STB),
            mean(M6, DD, 60, SUS),
        ),
        C(
            R,
            "0.72 vs 0.53 final, sustained in {0} of 5 seeds against {1} of 5",
            n(T6, MD, 50, SUS),
            n(T6, DD, 50, SUS),
        ),
        C(
            R,
            "final training success 0.64-0.91; sustained success in {0}, {1} and {2} of 5 seeds "
            "(at 20, {3} seeds' training success sags late: below)",
            *(n(S6, "ddpg", v, SUS) for v in (20, 25, 30)),
            n(S6, "ddpg", 20, SUS, missing=True, words={3: "three"}),
        ),
        C(
            R,
            "(episode 92 on average), {0} of 5 sustained success (from {1}), and the final "
            "success is 0.75 [0.36, 0.97]: it does not fail. At 40 it degrades clearly: {2}/5 "
            "seeds reach stable success, {3}/5 sustained success",
            n(S6, "ddpg", 37, SUS),
            ci(S6, "ddpg", 37, SUS),
            n(S6, "ddpg", 40, STB),
            n(S6, "ddpg", 40, SUS),
        ),
        C(
            R,
            "(At 20, training success sags late in {0} of the five seeds — in episodes 600-800 "
            "and again at the end in one, over the last 300 episodes in another, in the last 100 "
            "({1}) in the third — so the final success is {2} and only {3} of 5 seeds reach "
            "sustained success",
            n(S6, "ddpg", 20, SUS, missing=True, words={3: "three"}),
            per_seed(S6, "ddpg", 20, "final_success", 4),
            mean(S6, "ddpg", 20, "final_success"),
            n(S6, "ddpg", 20, SUS),
        ),
        C(
            R,
            "Sustained success in {0} of 5 seeds at 40 (from {1}) and {2} of 5 at 60 (from {3}): "
            "near the paper's range on average, with seeds from {4} to {5} |",
            n(M6, MD, 40, SUS),
            ci(M6, MD, 40, SUS),
            n(M6, MD, 60, SUS),
            ci(M6, MD, 60, SUS),
            over_seeds([(M6, MD, 40), (M6, MD, 60)], SUS, min),
            over_seeds([(M6, MD, 40), (M6, MD, 60)], SUS, max),
        ),
        C(
            R,
            "sustained success in {0} of 5 seeds, from {1}, against mdac's {2} of 5 from {3};",
            n(M6, DD, 40, SUS),
            ci(M6, DD, 40, SUS),
            n(M6, MD, 40, SUS),
            mean(M6, MD, 40, SUS),
        ),
        C(
            R,
            "all 5 seeds reach stable success (episode 102) and sustained success (from {0});",
            ci(M6, DD, 60, SUS),
        ),
        C(
            R,
            "sustained success in {0} of 5 mdac seeds (from {1}) and in {2} double_ddpg seed;",
            n(T6, MD, 50, SUS),
            ci(T6, MD, 50, SUS),
            n(T6, DD, 50, SUS, words=NO),
        ),
        C(
            R,
            "but {0} seed reached stable greedy success or sustained success in its 446-605 "
            "episodes",
            _s(
                "6deg maze 3 mdac: seeds stable or sustained",
                lambda: NO.get(
                    _count(U6, STB, lambda c: c["method"] == MD)
                    + _count(U6, SUS, lambda c: c["method"] == MD),
                    "SOME",
                ),
            ),
        ),
    ]
    # -- extensions.md
    switched = lambda d: d["variant"] != PAPER  # noqa: E731
    high = functools.partial(bootstrap_bound, EXT, "maze2", PAPER, "final_success", "high")
    c += [
        C(
            E,
            "a lower training success at the end, {0}, an interval whose upper end is not "
            "robust: it moves between {1} and {2} with the bootstrap's resampling seed (0-19), "
            "and a Welch t-test gives p = {3}",
            difference(EXT, "maze2", PAPER, "final_success"),
            high(min),
            high(max),
            welch(EXT, "maze2", PAPER, "final_success"),
        ),
        C(
            E,
            "in every one of the {0} maze x variant conditions (from {1} to {2}), and so does the "
            "one of the final training success (from {3} to {4};",
            count_differences(EXT, switched),
            *(
                differences_range(EXT, metric, pick, switched)
                for metric in ("successes", "final_success")
                for pick in (min, max)
            ),
        ),
        C(
            E,
            "| maze 2 | paper | {0} | {1} (not robust) |",
            difference(EXT, "maze2", PAPER, "successes"),
            difference(EXT, "maze2", PAPER, "final_success"),
        ),
        C(E, "| **{0}** |", difference(EXT, "maze2", PAPER, "mean_speed", robust=True)),
        C(E, "| **{0}** |", difference(EXT, "maze3", TD3, "mean_speed", robust=True)),
        C(E, "| **{0}** |", difference(EXT, "maze3", TARGET, "mean_speed", robust=True)),
        C(
            E,
            "-0.29 [-0.54, -0.01], excludes 0 with seed 0 but not with every seed (its upper end "
            "moves between {0} and {1}; Welch p = {2}) and is not bold.",
            high(min),
            high(max),
            welch(EXT, "maze2", PAPER, "final_success"),
        ),
        C(
            E,
            "gives p = {0} (maze 2, paper), {1} (maze 3, td3) and {2} (maze 3, target)",
            welch(EXT, "maze2", PAPER, "mean_speed", 3),
            welch(EXT, "maze3", TD3, "mean_speed", 3),
            welch(EXT, "maze3", TARGET, "mean_speed", 2),
        ),
        C(
            E,
            "on maze 2 it is reached by {0} of 5 double_ddpg seeds and {1} mdac seed in the "
            "paper's setup, by {2} and {3} of 5 with the speed worker's own reward; on maze 3 by "
            "{4} seed of the {5} ({6} with that reward)",
            n(EXT, DD, 50, SUS, PAPER),
            n(EXT, MD, 50, SUS, PAPER, words=NO),
            n(EXT, DD, 50, SUS, PROGRESS),
            n(EXT, MD, 50, SUS, PROGRESS),
            _s(
                "maze 3: sustained seeds, every method and variant",
                lambda: {1: "one"}.get(_count(EXT, SUS, lambda c: c["maze"] == "maze3"), "NOT ONE"),
            ),
            _s(
                "maze 3: seeds, every method and variant",
                lambda: sum(
                    len(c["seeds"]) for c in _results(EXT)["conditions"] if c["maze"] == "maze3"
                ),
            ),
            _s(
                "maze 3: the method whose progress-reward runs sustain success",
                lambda: {1: DD}.get(
                    _condition(EXT, DD, 40, PROGRESS, "maze3")["stats"][SUS]["n"], "NOT"
                ),
            ),
        ),
        C(
            E,
            "-> 222 [106, 350]; sustained success in {0} of 5 seeds in both)",
            _s(
                "maze 2 double_ddpg, paper and td3: sustained seeds (one count)",
                lambda: "/".join(
                    sorted(
                        {
                            str(_condition(EXT, DD, 50, v, "maze2")["stats"][SUS]["n"])
                            for v in (PAPER, TD3)
                        }
                    )
                ),
            ),
        ),
        C(
            E,
            "[0.40, 0.71]; sustained success in {0} of 5 seeds, from {1}, against {2}) with fewer",
            n(EXT, MD, 50, SUS, TD3),
            mean(EXT, MD, 50, SUS, TD3),
            n(EXT, MD, 50, SUS, PAPER, words=NONE),
        ),
        C(
            E,
            "{0} seed reaches sustained success (from {1}; {2} of 5 in the paper's setup)",
            n(EXT, DD, 50, SUS, PROGRESS, words={5: "every"}),
            ci(EXT, DD, 50, SUS, PROGRESS),
            n(EXT, DD, 50, SUS, PAPER),
        ),
        C(
            E,
            "sustained success in {0} of 5 seeds (from {1}) against {2}, mean speed 49.8",
            n(EXT, MD, 50, SUS, PROGRESS),
            ci(EXT, MD, 50, SUS, PROGRESS),
            n(EXT, MD, 50, SUS, PAPER, words=NONE),
        ),
        C(
            E,
            "working policy (sustained from episode {0}; final success",
            mean(EXT, DD, 40, SUS, PROGRESS, "maze3"),
        ),
        C(
            E,
            "sustained success in {0} of 5 seeds, against {1} of 5); mdac likewise",
            n(EXT, DD, 50, SUS, TARGET),
            n(EXT, DD, 50, SUS, PAPER),
        ),
        C(
            E,
            "successful episodes; sustained success in {0} of 5 seeds, from {1}).",
            n(EXT, MD, 50, SUS, TARGET),
            mean(EXT, MD, 50, SUS, TARGET),
        ),
    ]
    c += [  # docs/generalization.md: the corridor family (scripts/family_stats.py)
        C(
            G,
            "(`python scripts/family_stats.py --levels 200 --out "
            "docs/results/corridor_family.json`, levels 0-199): {0} have two turns, {1} three "
            "and {2} four; {3} have a block; {4} to {5} walls (median {6}). **{7} of the 200 "
            "have a turn above the sensing limit at v0**, and {8} a turn or block whose bound "
            "lies below v0 itself (the lowest, {9}; every one at least 16 = 0.4 v0).",
            family("turns_per_level", "2"),
            family("turns_per_level", "3"),
            family("turns_per_level", "4"),
            family("levels_with_a_block"),
            family("walls_per_level", "min"),
            family("walls_per_level", "max"),
            _s("median walls", lambda: f"{_family()['walls_per_level']['median']:.0f}"),
            family("levels_with_a_turn_over_the_sensing_limit_at_v0"),
            family("levels_whose_tightest_bound_is_below_v0"),
            family("lowest_bound"),
        ),
        C(
            G,
            "finishes **{0} of the {0} block-free levels among levels 0-49 at 16 (0.4 v0) and "
            "{1} of them at 40 (v0)**",
            family("driver", "block_free_levels"),
            family("driver", "finished_at_speed", "40"),
        ),
        C(
            G,
            "{0} of the 200 levels have a turn or block whose stored bound lies below 30",
            family("levels_whose_tightest_bound_is_below_30"),
        ),
    ]
    GM, GD, GP, GS = "mdac", "double_ddpg", "ddpg at 30", "mdac + per_module reward"
    TS = "test_success"

    def gap_range(bound):
        def get():
            gaps = [
                r["gap"]["mean"]
                for r in _generalization()["table"]
                if str(r["levels"]) in ("100", "1000", "infinite")
            ]
            return f"{bound(gaps):+.2f}"

        return Src(f"generalization.json: the {bound.__name__} gap from N = 100 on", get)

    from mdac.analysis.generalization import ZERO_SHOT, pooled_levels

    ALL = pooled_levels([10, 100, 1000, "infinite"])

    def comparisons(where=lambda levels: True):
        """How many comparisons of test success (with a p) the table makes, of those N."""

        def get():
            return str(
                sum(
                    d["welch_p_test_success"] is not None and where(str(d["levels"]))
                    for d in _generalization()["differences"]
                )
            )

        return Src("generalization.json: the comparisons of test success", get)

    def paper(levels):
        return levels in ZERO_SHOT  # the paper mazes' rows of the table

    def level_span(key, signed=False):
        """The lowest and highest mean of ``key`` over the level-trained rows."""

        def get():
            means = [
                r[key]["mean"] for r in _generalization()["table"] if not paper(str(r["levels"]))
            ]
            sign = "+" if signed else ""
            return f"{min(means):{sign}.2f} to {max(means):{sign}.2f}"

        return Src(f"generalization.json: {key} of the level-trained rows", get)

    def means(levels, key, arms=(GP, GD, GM, GS)):
        """The four contenders' means at N (or a paper maze), ", " and "and" between."""

        def get():
            rows = {r["arm"]: r for r in _generalization()["table"] if str(r["levels"]) == levels}
            values = [f"{rows[a][key]['mean']:.2f}" for a in arms]
            return ", ".join(values[:-1]) + " and " + values[-1]

        return Src(f"generalization.json: the means of {key} at {levels}", get)

    def only_climbing(arm, levels):
        """arm's late change at N, signed, if only its interval lies above 0 on levels."""

        def get():
            up = [
                (r["arm"], str(r["levels"]))
                for r in _generalization()["table"]
                if not paper(str(r["levels"])) and r["late_change"]["low"] > 0
            ]
            if up != [(arm, str(levels))]:
                raise Mismatch(f"late_change above 0: {up}")
            return gen(arm, levels, "late_change", signed=True).get()

        return Src("generalization.json: the rows still climbing", get)

    def every(levels, key, value):
        """``value`` (2 digits), if it is every contender's mean of ``key`` at N."""

        def get():
            values = [
                r[key]["mean"] for r in _generalization()["table"] if str(r["levels"]) == levels
            ]
            if len(values) != 4 or any(v != value for v in values):
                raise Mismatch(f"{key} at {levels}: {values}")
            return f"{value:.2f}"

        return Src(f"generalization.json: {key} at {levels} for every contender", get)

    def only_arrives(levels, key, arm):
        """arm's mean [CI] of ``key``, if it is the only contender above 0 at N."""

        def get():
            above = [
                r["arm"]
                for r in _generalization()["table"]
                if str(r["levels"]) == levels and r[key]["mean"] > 0
            ]
            if above != [arm]:
                raise Mismatch(f"{key} above 0 at {levels}: {above}")
            return gen(arm, levels, key).get()

        return Src(f"generalization.json: the only {key} above 0 at {levels}", get)

    def only_below(first, second, levels, threshold=0.05):
        """The word one, if first - second at N is the only comparison whose Holm p is
        below ``threshold``; else a mismatch naming those that are."""

        def get():
            found = [
                (d["first"], d["second"], str(d["levels"]))
                for d in _generalization()["differences"]
                if (d["holm_p_test_success"] or 1.0) < threshold
            ]
            if found != [(first, second, str(levels))]:
                raise Mismatch(f"Holm p < {threshold}: {found}")
            return "one"

        return Src(f"generalization.json: the comparisons with Holm p < {threshold}", get)

    c += [  # docs/generalization.md: the benchmark (docs/results/generalization/)
        C(
            G,
            "each N has 5 seeds a contender, and the table makes {0} comparisons of test "
            "success ({1} on the levels, {2} for the paper mazes).",
            comparisons(),
            comparisons(lambda lv: not paper(lv)),
            comparisons(paper),
        ),
        C(
            G,
            "every contender reaches maze1's target in every seed ({0} for each), but "
            "finishes few of the held-out levels: ddpg at 30 {1}, double_ddpg {2}, mdac {3} and "
            "mdac with its own reward {4}, against {5} for the same four trained on levels "
            "(their means at each N).",
            every("maze1", "train_success", 1.0),
            gen(GP, "maze1", TS),
            gen(GD, "maze1", TS),
            gen(GM, "maze1", TS),
            gen(GS, "maze1", TS),
            level_span(TS),
        ),
        C(
            G,
            "(own-maze success {0} in the same order), they finish {1} of the held-out levels.",
            means("maze2", "train_success"),
            means("maze2", TS),
        ),
        C(
            G,
            "zero-shot, every maze1 policy fails on maze2 ({0} for each contender), and of the "
            "maze2 policies only double_ddpg's arrive on maze1, in {1} of the seeds.",
            every("maze1", "maze2_success", 0.0),
            only_arrives("maze2", "maze1_success", GD),
        ),
        C(
            G,
            "plain mdac by {0} (Welch p = {1}) and mdac with the speed worker's own reward by "
            "{2} (p = {3}); the reward switch is also ahead of double_ddpg by {4} (p = {5}), "
            "while plain mdac and double_ddpg are level ({6}, p = {7}).",
            gen_diff(GM, GP, ALL, TS),
            gen_welch(GM, GP, ALL),
            gen_diff(GS, GP, ALL, TS),
            gen_welch(GS, GP, ALL),
            gen_diff(GS, GD, ALL, TS),
            gen_welch(GS, GD, ALL),
            gen_diff(GM, GD, ALL, TS),
            gen_welch(GM, GD, ALL),
        ),
        C(
            G,
            "Corrected for the whole table (Holm), only {3} comparison stays below 0.05: the "
            "reward switch against ddpg at N = 10 ({0}, Holm p = {1}); the pooled switch - "
            "ddpg becomes {2}.",
            gen_diff(GS, GP, 10, TS),
            gen_welch(GS, GP, 10, "holm"),
            gen_welch(GS, GP, ALL, "holm"),
            only_below(GS, GP, 10),
        ),
        C(
            G,
            "Plain mdac's lead at N = 100 ({0} of the held-out levels against double_ddpg's "
            "{1} and ddpg's {2}; mdac - double_ddpg {3}, the bootstrap interval above 0 but "
            "Welch p = {4}) is not repeated at N = 1000 ({5}) or infinite ({6}).",
            gen(GM, 100, TS),
            gen(GD, 100, TS),
            gen(GP, 100, TS),
            gen_diff(GM, GD, 100, TS),
            gen_welch(GM, GD, 100),
            gen_diff(GM, GD, 1000, TS),
            gen_diff(GM, GD, "infinite", TS),
        ),
        C(
            G,
            "ddpg at 30 {0}, double_ddpg {1}, mdac {2} and mdac with its own reward {3} at "
            "N = 10, 100, 1000 and infinite",
            test_curve(GP),
            test_curve(GD),
            test_curve(GM),
            test_curve(GS),
        ),
        C(
            G,
            "from the fourth fifth of training to the last, greedy success changes by {0} "
            "(the report's last column, on levels), its interval above 0 only for double_ddpg "
            "at N = infinite ({1});",
            level_span("late_change", signed=True),
            only_climbing(GD, "infinite"),
        ),
        C(G, "levels (mdac {0}), so levels 0-9", gen(GM, 10, "gap")),
        C(G, "from N = 100 on it lies between {0} and {1}.", gap_range(min), gap_range(max)),
        C(
            G,
            "At N = infinite, mdac with its own reward drives {0} on the test levels' "
            "straights and {1} at their tightest corners, mdac {2} and {3}, double_ddpg {4} "
            "and {5};",
            gen(GS, "infinite", "test_straight_speed", 1),
            gen(GS, "infinite", "test_corner_speed", 1),
            gen(GM, "infinite", "test_straight_speed", 1),
            gen(GM, "infinite", "test_corner_speed", 1),
            gen(GD, "infinite", "test_straight_speed", 1),
            gen(GD, "infinite", "test_corner_speed", 1),
        ),
        C(
            G,
            "share {0} at N = 100, {1} at infinite); with the speed worker's own reward it "
            "does so in {2} and {3} of the episodes, and is faster on the test levels by {4} "
            "pooled over the N, at a test success not told apart from plain mdac's ({5}).",
            gen(GM, 100, "test_slows_at_corner"),
            gen(GM, "infinite", "test_slows_at_corner"),
            gen(GS, 100, "test_slows_at_corner"),
            gen(GS, "infinite", "test_slows_at_corner"),
            gen_diff(GS, GM, ALL, "test_speed", 1),
            gen_diff(GS, GM, ALL, TS),
        ),
        C(
            G,
            "at about the same mean speed or faster ({0} pooled);",
            gen_diff(GS, GP, ALL, "test_speed", 1),
        ),
        C(
            G,
            "(mdac at N = 100: {0}, one greedy episode a seed, at the run's v0 40); on maze2, "
            "whose road narrows to 35, less often ({1}).",
            gen(GM, 100, "maze1_success"),
            gen(GM, 100, "maze2_success"),
        ),
    ]
    return c


CHECKS = _checks()


def _squash(text: str) -> str:
    return " ".join(text.split())


def run_checks(docs: Path, checks: list[Check] = CHECKS) -> list[str]:
    """Every check against the docs in ``docs``; printed one a line; returns the failures."""
    failures, texts = [], {}
    for check in checks:
        if check.doc not in texts:
            texts[check.doc] = _squash((docs / check.doc).read_text())
        try:
            expected = check.text.format(*(s.get() for s in check.sources))
        except (Mismatch, LookupError, ValueError, TypeError, OSError) as err:  # a source
            failures.append(f"FAIL {check.doc}: {check.text!r}: {type(err).__name__}: {err}")
            print(failures[-1])
            continue
        if _squash(expected) in texts[check.doc]:
            print(f"ok   {check.doc}: {_squash(expected)}")
        else:
            sources = "; ".join(s.what for s in check.sources)
            failures.append(
                f"FAIL {check.doc}: does not contain {_squash(expected)!r} "
                f"(the figures from: {sources})"
            )
            print(failures[-1])
    return failures


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--docs",
        type=Path,
        default=ROOT / "docs",
        help="folder of the doc files checked (default: docs/)",
    )
    args = parser.parse_args(argv)
    failures = run_checks(args.docs)
    print(f"{len(CHECKS) - len(failures)} of {len(CHECKS)} checks pass")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
