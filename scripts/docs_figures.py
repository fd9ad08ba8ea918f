"""The names a docs template's placeholders start from (scripts/render_docs.py): the committed
results, read as they are, each figure formatted by ``mdac.analysis.formatting``.

Reports: every folder of docs/results/ with a results.json by its name (``maze1_speeds``,
``maze1_methods``, ``maze2_methods``, ``maze3_methods``, ``reward_check``, ``extensions``,
``generalization``), those of docs/results-turn6deg/ as ``turn6deg.<name>``. A Report:

- ``report(method, v0, variant="", maze=None)``: a condition of its results.json
  (``variant``: the exact text, or a name of ``VARIANTS``); ``report.conditions``: all;
- ``report.difference(maze, variant="", methods=("mdac", "double_ddpg"))``: first -
  second of its ``differences``;
  ``report.differences``: all;
- ``report.definition(metric)``: the metric's definition as results.json gives it;
- ``report.run(*parts, seed=k)``, ``report.runs(*parts, seeds=None)``: the kept runs (under
  ``<report>/runs/``) of the seed(s) whose folder path holds every part, e.g.
  ``maze3_methods.run("mdac", seed=4)``; ``report.runs()``: every kept run (what they give:
  scripts/docs_runs.py);
- generalization.json: ``report.row(arm, levels)`` and ``report.rows`` (its table: a
  contender at N, or on a paper maze), ``report.on_levels`` (the rows of level-trained
  runs), ``report.contrast(first, second, levels)`` and ``report.contrasts`` (its
  differences; ``levels="pooled"``: the row over every N).

A condition (a table row, a contrast, a difference) gives each metric as a Stat: ``.cell``
(as the report's table prints it: mean [low, high] (n/N)), ``.ci`` (the same without the
count), ``.signed`` (+mean [low, high]: a difference), ``.bounds`` ([low, high]), ``.mean``
(the mean at the table's digits), ``.value``, ``.low``, ``.high`` (floats, NaN where
missing), ``.n``, ``.of``, ``.missing`` (of - n), ``.values`` (the seeds' values that exist),
``.seed(k)`` (seed k's, formatted; ``.by_seed``: every seed's float). A condition also has
``.seeds`` (how many), ``.episodes`` (each seed's), ``.variant_name`` and ``.cells`` (its
row of results.md after the label; ``.cells_up_to(metric)`` for a doc's shorter copy). A
difference's Stat also has ``.robustly`` (the docs' bold) and ``.resampled_highs``; the
difference ``.welch_p(metric)`` and ``.holm_p(metric)`` (Holm over the difference's
metrics). A row of generalization.json has ``.arm``, ``.levels``,
``.label``, ``.on_levels``, ``.welch_p``, ``.holm_p``, ``.tested``.

Actor saturation: ``saturation(report, method, module, end)``, from a report's saturation.json
(scripts/actor_saturation.py): ``.seeds``, ``.least[figure]``, ``.most[figure]`` over the
seeds of ``method`` whose final greedy episode ended ``end``.

Recipe searches: ``search(name)``, a search kept under docs/results/search/<name>/ as
its report's ``study.json`` has it (scripts/tune_report.py): ``.trials``, ``.complete``,
``.trials_a_batch``, ``.core_hours``, ``.best_trial``, ``.best_objective``,
``.trials_at_best``, ``.validation`` (the best trial's validation block of its summary.json);
``search_cost(prefix)``: the core-hours of the kept searches named ``prefix<method>``
(``"tune_maze3_"``: the maze-3 recipe's three); ``trial_runs(name, k)``: the
kept seeds of its trial k, as Runs (scripts/docs_runs.py).

Learning curves: ``greedy_curve(report, method)``, a method's mean greedy success against
env steps (results/<report>/greedy_curves.json, scripts/greedy_curves.py): ``.at(steps)``,
``.lowest(after=steps)`` (``.steps`` with thousands' commas, ``.mean``), ``.seeds``.

Conditions of two reports (the same condition trained two ways): ``compare(first, second,
metric)``, first - second over their seeds (``.signed``, bootstrap CI) and ``.welch_p``;
``.higher`` and ``.lower``: how many seeds of both have the higher, the lower value in the
first (the same seeds trained on, or trained two ways).
A paper maze's route: ``route(maze)``, ``.length`` (the progress reward's geodesic from the
start), ``.lowest_rate``, ``.lowest_speed``, ``.lowest_step``, ``.steps_at_lowest`` (the
steps it takes at the lowest speed), ``.max_steps``, ``.settings`` (its rewards).

Beside them: ``corridor_family`` (docs/results/corridor_family.json as it is, from
scripts/family_stats.py), ``metrics`` (``mdac.analysis.metrics``: its settings, e.g.
``SUSTAINED_WINDOW``), ``fisher_p(a, b)`` (Fisher's exact test on how many seeds of two
Stats have a value) and ``greedy_after_stable(condition, runs)`` (scripts/docs_runs.py).
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path
from types import SimpleNamespace

from docs_runs import Run, Runs, greedy_after_stable

from mdac.analysis import formatting, metrics
from mdac.analysis.generalization import COLUMNS, CONTRASTED
from mdac.analysis.metrics import METRICS
from mdac.analysis.rollouts import ZERO_SHOT
from mdac.analysis.statistics import holm, mean_difference, welch_p

DIGITS = {m.name: m.digits for m in METRICS} | {k: d for k, _, d in (*COLUMNS, *CONTRASTED)}
RESAMPLING_SEEDS = range(20)  # the bootstrap seeds a "robust" interval excludes 0 for

# The docs' names for the settings a report's conditions differ in (results.json "variant").
VARIANTS = {
    "extensions": {
        "paper": "obs.target=False, reward=shared, worker=ddpg",
        "td3": "obs.target=False, reward=shared, worker=td3",
        "per_module": "obs.target=False, reward=per_module, worker=ddpg",
        "target": "obs.target=True, reward=shared, worker=ddpg",
    },
    "reward_check": {
        "paper": "learner.gamma=0.9, maze.settings.step_reward=None",
        "step_reward0": "learner.gamma=0.9, maze.settings.step_reward=0",
        "gamma0.99": "learner.gamma=0.99, maze.settings.step_reward=None",
    },
}


class FigureError(LookupError):
    """A figure the results do not hold as asked (no such condition, two of them, ...)."""


def _float(value) -> float:
    return math.nan if value is None else float(value)


def _one(found: list, what: str):
    if len(found) != 1:
        raise FigureError(f"{len(found)} {what}, not one")
    return found[0]


class Stat:
    """One figure over seeds (a ``mdac.analysis.statistics`` dict) at its table's digits."""

    def __init__(self, stat: dict, digits: int, values=(), seeds=(), levels: bool = False):
        self.stat, self.digits, self._levels = stat, digits, levels
        self._values, self._seeds = [_float(v) for v in values], list(seeds)

    n = property(lambda self: self.stat["n"])
    of = property(lambda self: self.stat["of"])
    missing = property(lambda self: self.stat["of"] - self.stat["n"])
    value = property(lambda self: _float(self.stat["mean"]))
    low = property(lambda self: _float(self.stat["low"]))
    high = property(lambda self: _float(self.stat["high"]))
    mean = property(lambda self: formatting.number(self.value, self.digits))
    signed = property(lambda self: formatting.interval(self.stat, self.digits, signed=True))
    bounds = property(lambda self: formatting.bounds(self.stat, self.digits))
    values = property(lambda self: [v for v in self._values if math.isfinite(v)])

    @property
    def cell(self) -> str:
        if self._levels:
            return formatting.levels_cell(self.stat, self.digits)
        return formatting.table_cell(self.stat, self.digits)

    @property
    def ci(self) -> str:
        if self._levels:
            return formatting.levels_cell(self.stat, self.digits)
        return formatting.table_cell(self.stat, self.digits, counted=False)

    by_seed = property(lambda self: dict(zip(self._seeds, self._values, strict=True)))

    def seed(self, k: int) -> str:
        return formatting.number(self.by_seed[k], self.digits)


class Condition:
    """A condition of a report's results.json: its metrics as Stats (``condition.<metric>``)."""

    def __init__(self, raw: dict, metrics: list[str]):
        self.raw, self.metrics = raw, metrics
        self.maze, self.method, self.v0 = raw["maze"], raw["method"], raw["v0"]
        self.variant, self.seeds = raw["variant"], len(raw["seeds"])
        self.episodes = raw["episodes"]  # each seed's, in the order of ``raw["seeds"]``

    def __getattr__(self, metric: str) -> Stat:
        if metric not in self.raw["stats"]:
            raise AttributeError(metric)
        values = [p[metric] for p in self.raw["per_seed"]]
        return Stat(self.raw["stats"][metric], DIGITS[metric], values, self.raw["seeds"])

    def cells_up_to(self, last: str) -> str:
        names = self.metrics[: self.metrics.index(last) + 1]
        return " | ".join([str(self.seeds), *(getattr(self, m).cell for m in names)])

    cells = property(lambda self: self.cells_up_to(self.metrics[-1]))


class Difference:
    """A row of results.json's ``differences``: first - second (its ``methods``)."""

    def __init__(self, raw: dict, first: Condition, second: Condition):
        self.raw, self.first, self.second = raw, first, second
        self.maze, self.variant = raw["maze"], raw["variant"]

    def __getattr__(self, metric: str) -> DifferenceStat:
        if metric not in self.raw["stats"]:
            raise AttributeError(metric)
        return DifferenceStat(self, metric)

    def pair(self, metric: str) -> tuple[list[float], list[float]]:
        """The two conditions' per-seed values of ``metric``."""
        return tuple(getattr(c, metric).values for c in (self.first, self.second))

    def welch_p(self, metric: str) -> float:
        """Welch's t-test on the two conditions' per-seed values."""
        first, second = self.pair(metric)
        return welch_p([first], [second])

    def holm_p(self, metric: str) -> float:
        """``welch_p(metric)``, Holm-adjusted over every metric of the difference (a
        family of tests of one comparison)."""
        names = list(self.raw["stats"])
        return holm([self.welch_p(m) for m in names])[names.index(metric)]


class DifferenceStat(Stat):
    """A difference's figure, with what the docs say of its interval's robustness."""

    def __init__(self, difference: Difference, metric: str):
        super().__init__(difference.raw["stats"][metric], DIGITS[metric])
        self.difference, self.metric = difference, metric

    @functools.cached_property
    def resampled(self) -> list[dict]:
        """The difference's interval with each of RESAMPLING_SEEDS as the bootstrap's seed."""
        a, b = self.difference.pair(self.metric)
        return [mean_difference(a, b, seed=k) for k in RESAMPLING_SEEDS]

    resampled_highs = property(lambda self: [s["high"] for s in self.resampled])

    @property
    def robustly(self) -> str:
        """``.signed``, in bold where the interval excludes 0 for every resampling seed, with
        "(not robust)" where it does so for seed 0 (the report's) but not for every one."""
        if not formatting.excludes_zero(self.stat):
            return self.signed
        if all(formatting.excludes_zero(s) for s in self.resampled):
            return f"**{self.signed}**"
        return f"{self.signed} (not robust)"


class LevelRow:
    """A row of generalization.json's ``table`` or ``differences`` (``contrast``); an arm's
    row from ``Report.row`` carries its seeds' figures too (generalization.json's ``rows``),
    so that ``compare`` takes it as it takes a Condition."""

    def __init__(self, raw: dict, per_seed: list[dict] = ()):
        self.raw, self.levels, self.per_seed = raw, str(raw["levels"]), list(per_seed)
        self.on_levels = self.levels not in ZERO_SHOT  # trained on levels (or pooled over N)
        self.arm, self.seeds = raw.get("arm"), raw.get("seeds")
        self.first, self.second = raw.get("first"), raw.get("second")
        self.label = f"{self.arm or f'{self.first} - {self.second}'} at N = {self.levels}"
        self.welch_p = _float(raw.get("welch_p_test_success"))
        self.holm_p = _float(raw.get("holm_p_test_success"))
        self.tested = math.isfinite(self.welch_p)  # a comparison the report made a test of

    def __getattr__(self, key: str) -> Stat:
        if not isinstance(self.raw.get(key), dict):
            raise AttributeError(key)
        values = [r[key] for r in self.per_seed]  # an arm's row: its seeds' figures
        seeds = [r["seed"] for r in self.per_seed]
        return Stat(self.raw[key], DIGITS[key], values, seeds, levels=True)


class Report:
    """A report folder: docs/results/<name>/ (results.json, generalization.json, runs/)."""

    def __init__(self, folder: Path):
        self.folder, self.name = folder, folder.name
        self.variants = VARIANTS.get(self.name, {})

    @functools.cached_property
    def results(self) -> dict:
        return json.loads((self.folder / "results.json").read_text())

    @functools.cached_property
    def levels(self) -> dict:
        return json.loads((self.folder / "generalization.json").read_text())

    @functools.cached_property
    def conditions(self) -> list[Condition]:
        metrics = list(self.results["metrics"])
        return [self._named(Condition(c, metrics)) for c in self.results["conditions"]]

    def _named(self, x):
        """``x.variant_name``: the docs' name of its variant (``VARIANTS``), else its text."""
        x.variant_name = {v: k for k, v in self.variants.items()}.get(x.variant, x.variant)
        return x

    def __call__(self, method: str, v0: float, variant: str = "", maze: str | None = None):
        variant = self.variants.get(variant, variant)
        found = [
            c
            for c in self.conditions
            if (c.method, c.v0, c.variant) == (method, v0, variant) and maze in (None, c.maze)
        ]
        return _one(found, f"conditions {method}, v0 {v0}, {variant!r}, {maze} in {self.name}")

    @functools.cached_property
    def differences(self) -> list[Difference]:
        out = []
        for d in self.results["differences"]:
            first, second = (self(m, d["v0"], d["variant"], d["maze"]) for m in d["methods"])
            out.append(self._named(Difference(d, first, second)))
        return out

    def difference(
        self, maze: str, variant: str = "", methods: tuple = ("mdac", "double_ddpg")
    ) -> Difference:
        variant = self.variants.get(variant, variant)
        found = [
            d
            for d in self.differences
            if (d.maze, d.variant, tuple(d.raw["methods"])) == (maze, variant, tuple(methods))
        ]
        return _one(found, f"differences {maze} {variant!r} {'-'.join(methods)} in {self.name}")

    def definition(self, metric: str) -> str:
        return self.results["metrics"][metric]

    @functools.cached_property
    def kept(self) -> list[Run]:
        """Every kept run, by folder and seed."""
        found = (Run(p.parent) for p in (self.folder / "runs").rglob("seed*/episodes.csv"))
        return sorted(found, key=lambda r: (str(r.folder.parent), r.seed))

    def runs(self, *parts: str, seeds=None) -> Runs:
        return Runs(
            r
            for r in self.kept
            if all(p in r.folder.parts for p in parts) and (seeds is None or r.seed in seeds)
        )

    def run(self, *parts: str, seed: int) -> Run:
        return _one(self.runs(*parts, seeds=[seed]), f"runs of seed {seed} under {parts}")

    rows = property(lambda self: [LevelRow(r) for r in self.levels["table"]])
    on_levels = property(lambda self: [r for r in self.rows if r.on_levels])
    contrasts = property(lambda self: [LevelRow(d) for d in self.levels["differences"]])

    def row(self, arm: str, levels) -> LevelRow:
        found = [r for r in self.rows if (r.arm, r.levels) == (arm, str(levels))]
        row = _one(found, f"rows {arm} at N = {levels}")
        seeds = [
            r for r in self.levels["rows"] if (r["arm"], str(r["levels"])) == (arm, row.levels)
        ]
        return LevelRow(row.raw, seeds)

    def contrast(self, first: str, second: str, levels) -> LevelRow:
        found = [
            d
            for d in self.contrasts
            if (d.first, d.second) == (first, second)
            and (d.levels == str(levels) or levels == "pooled" == d.levels.split(":")[0])
        ]
        return _one(found, f"differences {first} - {second} at N = {levels}")


def fisher_p(a: Stat, b: Stat) -> float:
    """Fisher's exact test (two-sided) on how many of two conditions' seeds have a value."""
    from scipy.stats import fisher_exact

    return float(fisher_exact([[a.n, a.missing], [b.n, b.missing]]).pvalue)


def search(docs: Path, name: str) -> SimpleNamespace:
    """A recipe search's figures (its report's study.json) and, as ``.validation``, its best
    trial's validation figures (the trial's summary.json: the means over its seeds)."""
    path = docs / "results" / "search" / name / "report" / "study.json"
    if not path.exists():
        raise FigureError(f"no search {name!r}: {path} (python scripts/tune_report.py writes it)")
    figures = json.loads(path.read_text())
    best = path.parents[1] / f"trial{figures['best_trial']}" / "summary.json"
    if not best.exists():
        raise FigureError(f"search {name!r}: its best trial's record {best} is not kept")
    return SimpleNamespace(**figures, validation=json.loads(best.read_text())["validation"])


def trial_runs(docs: Path, name: str, trial: int) -> Runs:
    """The kept seeds of one trial of a recipe search (docs/results/search/<name>/trial<k>)."""
    folder = docs / "results" / "search" / name / f"trial{trial}"
    runs = Runs(Run(p.parent) for p in sorted(folder.glob("seed*/episodes.csv")))
    if not runs:
        raise FigureError(f"no kept seeds of trial {trial} in {folder}")
    return runs


def saturation(docs: Path, name: str, method: str, module: str, end: str) -> SimpleNamespace:
    """The greedy-episode saturation figures (``scripts/actor_saturation.py``'s
    results/<name>/saturation.json) of ``module`` over the seeds of ``method`` whose final
    greedy episode ended ``end`` ("timed out", "arrived", "collided"): how many, and the
    least and greatest of each figure over them."""
    path = docs / "results" / name / "saturation.json"
    if not path.exists():
        raise FigureError(f"no {path} (python scripts/actor_saturation.py writes it)")
    seeds = [
        s[module]
        for s in json.loads(path.read_text()).values()
        if s["method"] == method and s["end"] == end
    ]
    if not seeds:
        raise FigureError(f"{path}: no {method} seed whose greedy episode {end}")
    figures = {k: [s[k] for s in seeds] for k in seeds[0]}
    return SimpleNamespace(
        seeds=len(seeds),
        least={k: min(v) for k, v in figures.items()},
        most={k: max(v) for k, v in figures.items()},
    )


def greedy_curve(docs: Path, name: str, method: str) -> SimpleNamespace:
    """A method's mean greedy success against env steps (``scripts/greedy_curves.py``'s
    results/<name>/greedy_curves.json): ``.at(steps)`` the mean there, ``.lowest(after)``
    the (steps, mean) of the lowest point past ``after`` steps, ``.seeds``."""
    path = docs / "results" / name / "greedy_curves.json"
    if not path.exists():
        raise FigureError(f"no {path} (python scripts/greedy_curves.py writes it)")
    curves = json.loads(path.read_text())["methods"]
    if method not in curves:
        raise FigureError(f"{path}: no curve of {method} (it has {sorted(curves)})")
    points = dict(zip(curves[method]["steps"], curves[method]["mean"], strict=True))

    def at(steps: int) -> str:
        if steps not in points:
            raise FigureError(f"{path}: no point of {method} at {steps} steps")
        return formatting.number(points[steps], 2)

    def lowest(after: int = 0) -> SimpleNamespace:
        steps = min((k for k in points if k > after), key=lambda k: (points[k], k))
        return SimpleNamespace(
            steps=formatting.steps(steps), mean=formatting.number(points[steps], 2)
        )

    return SimpleNamespace(at=at, lowest=lowest, seeds=curves[method]["seeds"])


def search_cost(docs: Path, prefix: str) -> float:
    """The training core-hours of the kept searches named ``prefix<method>``, one a method
    (``tune_maze3_``: tune_maze3_mdac, ..., not tune_maze3_switches_mdac)."""
    from mdac.composition import CONF_DIR

    methods = [p.stem for p in sorted((CONF_DIR / "method").glob("*.yaml"))]
    folder = docs / "results" / "search"
    names = [f"{prefix}{m}" for m in methods if (folder / f"{prefix}{m}").is_dir()]
    if not names:
        raise FigureError(f"no search named {prefix}<method> under {folder}")
    return sum(search(docs, name).core_hours for name in names)


def compare(first: Condition, second: Condition, metric: str) -> SimpleNamespace:
    """``metric`` of two conditions of different reports (the same condition trained two
    ways), or two arms' rows of generalization reports (``Report.row``): first - second over
    their seeds, bootstrap CI (``.signed``) and Welch's p."""
    a, b = (getattr(c, metric).values for c in (first, second))
    stat = mean_difference(a, b)
    by_a, by_b = (getattr(c, metric).by_seed for c in (first, second))
    both = [k for k in by_a if k in by_b and math.isfinite(by_a[k]) and math.isfinite(by_b[k])]
    return SimpleNamespace(
        signed=formatting.interval(stat, DIGITS[metric], signed=True),
        welch_p=welch_p([a], [b]),
        higher=sum(by_a[k] > by_b[k] for k in both),  # seeds in both, first's value higher
        lower=sum(by_a[k] < by_b[k] for k in both),
    )


@functools.cache
def route(maze: str) -> SimpleNamespace:
    """A paper maze's shortest route for the robot (the progress reward's geodesic from the
    start) and how many steps it takes at the lowest speed, against the maze's max_steps."""
    from envs.layout import geodesic_field, grid_node, resolve_layout
    from envs.robot import DT, SPEED_RATE_MIN

    layout = resolve_layout(maze)
    xs, ys, dist = geodesic_field(layout)
    length = float(dist[grid_node(xs, ys, *layout.start[:2])])
    lowest = SPEED_RATE_MIN * layout.settings.v0
    return SimpleNamespace(
        length=length,
        lowest_rate=SPEED_RATE_MIN,  # the lowest speed as a share of v0
        lowest_speed=lowest,
        lowest_step=lowest * DT,  # the distance a step covers at the lowest speed
        steps_at_lowest=math.ceil(length / (lowest * DT)),
        max_steps=layout.settings.max_steps,
        settings=layout.settings,  # its rewards (envs.layout.MazeSettings)
    )


def context(docs: Path) -> dict:
    """Every name a placeholder may start from, reading the results under ``docs`` (the
    folder of results/ and results-turn6deg/)."""
    reports = {
        name: {
            p.parent.name: Report(p.parent) for p in sorted((docs / name).glob("*/results.json"))
        }
        for name in ("results", "results-turn6deg")
    }
    family = json.loads((docs / "results" / "corridor_family.json").read_text())
    return {
        **reports["results"],
        "turn6deg": SimpleNamespace(**reports["results-turn6deg"]),
        "corridor_family": family,
        "metrics": metrics,
        "fisher_p": fisher_p,
        "greedy_after_stable": greedy_after_stable,
        "search": functools.partial(search, docs),
        "search_cost": functools.partial(search_cost, docs),
        "saturation": functools.partial(saturation, docs),
        "greedy_curve": functools.partial(greedy_curve, docs),
        "trial_runs": functools.partial(trial_runs, docs),
        "route": route,
        "compare": compare,
    }
