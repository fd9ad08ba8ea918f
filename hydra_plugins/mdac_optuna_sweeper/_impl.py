"""The search: an Optuna study asked and told around Hydra's launcher.

Each round asks ``n_jobs`` trials (their parameters from the search space), hands their
override lists to the launcher as one batch (a launcher may train them in one process), and
tells each trial the objective read from its job's return value, or FAIL where the job
failed or returned none; the search goes on. The study's size is ``n_trials``: a second run of
the same command continues the study (``load_if_exists``) up to it, and a larger
``n_trials`` adds trials to it.

A trial that was running when its search was killed is left RUNNING in the study. The next
search from the same sweep directory (a lock file keeps a second one out while the first
lives) runs each such trial again, first, with its own parameters, into its own directory
(``trial_subdir``, by trial number) and with ``resume`` (``resume=true``), so the run
continues from its last checkpoint instead of starting over. A sweep directory knows its
trials by the search id it keeps (``.search_id``): searches on other machines that share the
study's database keep theirs, and their running trials are left to them.
"""

from __future__ import annotations

import contextlib
import fcntl
import logging
import math
import re
import uuid
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import optuna
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override, Transformer
from hydra.core.plugins import Plugins
from hydra.core.utils import JobReturn
from hydra.plugins.sweeper import Sweeper
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, OmegaConf
from optuna.distributions import (
    BaseDistribution,
    CategoricalDistribution,
    FloatDistribution,
    IntDistribution,
)
from optuna.trial import TrialState

from hydra_plugins.mdac_optuna_sweeper.overrides import override_text

log = logging.getLogger(__name__)

STUDY_FILE = "study.db"  # the default storage: a SQLite file in the sweep directory
LOCK_FILE = ".sweep.lock"  # held by the one search that works in a sweep directory
ID_FILE = ".search_id"  # the sweep directory's search id, made on its first search
SEARCH_ATTR = "search"  # a trial's user attribute: the id of the sweep directory that runs it
DIRECTORY_ATTR = "directory"  # a trial's user attribute: its job directory


_INTERVAL = re.compile(r"interval\(\s*([^,\s]+)\s*,\s*([^)\s]+)\s*\)")
_WHOLE = re.compile(r"[+-]?\d+")


def distribution(override: Override) -> BaseDistribution | None:
    """The Optuna distribution of a sweep override (None: a value fixed for every trial).

    ``interval(a, b)``: uniform on [a, b], integers where both ends are written as whole
    numbers (``interval(1000, 300000)``; ``interval(0.0, 2.0)`` is real); ``tag(log,
    interval(a, b))``: log-uniform; ``choice(x, y, ...)``: one of the values (a list such as
    ``[64,64]`` stays one value); ``range(a, b, step)``: Python's range, b excluded."""
    if not override.is_sweep_override():
        return None
    value = override.value()
    if override.is_choice_sweep() or (override.is_range_sweep() and value.shuffle):
        return CategoricalDistribution(
            list(override.sweep_iterator(transformer=Transformer.encode))
        )
    if override.is_range_sweep():
        values = list(override.sweep_iterator(transformer=Transformer.encode))
        if not values:
            raise ValueError(f"{override.input_line}: an empty range")
        if all(isinstance(v, int) for v in values):
            step = values[1] - values[0] if len(values) > 1 else 1
            return IntDistribution(values[0], values[-1], step=step)
        return CategoricalDistribution(values)
    if override.is_interval_sweep():
        log_scale = "log" in value.tags
        # Hydra reads both ends as floats; ends written as whole numbers mean integers.
        ends = _INTERVAL.search(override.input_line or "")
        if ends and all(_WHOLE.fullmatch(e) for e in ends.groups()):
            return IntDistribution(int(value.start), int(value.end), log=log_scale)
        return FloatDistribution(float(value.start), float(value.end), log=log_scale)
    raise ValueError(f"{override.input_line}: not a search dimension the sweeper knows")


def search_space(arguments: Sequence[str]) -> tuple[dict[str, BaseDistribution], list[str]]:
    """The search dimensions and the fixed overrides of ``arguments`` (hydra.sweeper.params,
    then the command line: a later value of a key replaces an earlier one)."""
    by_key: dict[str, Override] = {}
    for override in OverridesParser.create().parse_overrides(list(arguments)):
        by_key.pop(override.get_key_element(), None)  # keeps the command line's order
        by_key[override.get_key_element()] = override
    space, fixed = {}, []
    for key, override in by_key.items():
        dist = distribution(override)
        if dist is None:
            fixed.append(f"{key}={override.get_value_element_as_str()}")
        else:
            space[key] = dist
    return space, fixed


def objective_of(ret: JobReturn, key: str) -> float:
    """The objective at dotted ``key`` of a job's return value (a run's summary); raises
    the job's own error where it failed."""
    node = ret.return_value  # re-raises a failed job's exception
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            raise ValueError(
                f"the job's result has no {key!r} (hydra.sweeper.objective; a run records "
                "validation.objective where validation.levels or validation.mazes is set)"
            )
        node = node[part]
    value = float(node)
    if not math.isfinite(value):
        raise ValueError(f"the job's {key} is {value}")
    return value


def make_sampler(spec: dict[str, Any], trials: int = 0) -> optuna.samplers.BaseSampler:
    """``{"name": "TPESampler", "seed": 0, ...}``: the sampler class of that name in
    ``optuna.samplers``, made with the other keys as its arguments. A seed is offset by the
    ``trials`` the study already holds, so a continued search does not draw its first
    trials' parameters again (its random start-up trials among them)."""
    spec = dict(spec)
    name = spec.pop("name", "TPESampler")
    if spec.get("seed") is not None:
        spec["seed"] = int(spec["seed"]) + trials
    cls = getattr(optuna.samplers, str(name), None)
    if not (isinstance(cls, type) and issubclass(cls, optuna.samplers.BaseSampler)):
        raise ValueError(f"hydra.sweeper.sampler.name={name!r}: not a sampler of optuna.samplers")
    return cls(**spec)


@contextlib.contextmanager
def sweep_lock(sweep_dir: Path) -> Iterator[None]:
    """One search per sweep directory: held for the search's life, released by the kernel
    however it ends (a kill included)."""
    with (sweep_dir / LOCK_FILE).open("a+") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise RuntimeError(
                f"{sweep_dir} is in use by another search; wait for it to finish or stop it"
            ) from None
        yield


def search_id(sweep_dir: Path) -> str:
    """The id of the search that works in ``sweep_dir`` (made on its first search)."""
    path = sweep_dir / ID_FILE
    if not path.exists():
        path.write_text(uuid.uuid4().hex)
    return path.read_text().strip()


class OptunaSweeperImpl(Sweeper):
    def __init__(
        self,
        params: dict[str, Any] | None,
        n_trials: int,
        n_jobs: int,
        direction: str,
        study_name: str | None,
        storage: str | None,
        sampler: dict[str, Any],
        objective: str,
        trial_subdir: str,
        resume: str,
    ) -> None:
        if n_trials < 0 or n_jobs < 1:
            raise ValueError(
                f"hydra.sweeper.n_trials={n_trials}, n_jobs={n_jobs}: need n_trials >= 0 and "
                "n_jobs >= 1"
            )
        if "{number}" not in trial_subdir:
            raise ValueError(
                f"hydra.sweeper.trial_subdir={trial_subdir!r}: needs {{number}}, so each trial "
                "has a directory of its own"
            )
        self.params = dict(params or {})  # values as written: interval(...), choice(...), ...
        self.n_trials, self.n_jobs, self.direction = n_trials, n_jobs, direction
        self.study_name, self.storage = study_name, storage
        self.sampler = (
            OmegaConf.to_container(sampler) if isinstance(sampler, DictConfig) else sampler
        )
        self.objective, self.trial_subdir, self.resume = objective, trial_subdir, resume
        self.job_idx = 0

    def setup(
        self,
        *,
        hydra_context: HydraContext,
        task_function: TaskFunction,
        config: DictConfig,
    ) -> None:
        self.config, self.hydra_context = config, hydra_context
        self.launcher = Plugins.instance().instantiate_launcher(
            config=config, hydra_context=hydra_context, task_function=task_function
        )
        self.sweep_dir = Path(str(config.hydra.sweep.dir)).resolve()

    def sweep(self, arguments: list[str]) -> optuna.Study:
        params = [f"{k}={v}" for k, v in self.params.items()]
        space, self.fixed = search_space([*params, *arguments])
        self.sweep_dir.mkdir(parents=True, exist_ok=True)
        storage = self.storage or f"sqlite:///{self.sweep_dir / STUDY_FILE}"
        with sweep_lock(self.sweep_dir):
            OmegaConf.save(self.config, self.sweep_dir / "multirun.yaml")
            here = search_id(self.sweep_dir)
            study = optuna.create_study(
                study_name=self.study_name or self.sweep_dir.name,
                storage=storage,
                direction=self.direction,
                load_if_exists=True,
            )
            study.sampler = make_sampler(self.sampler, self._size(study))
            log.info(
                "study %r in %s: %d trials so far", study.study_name, storage, self._size(study)
            )
            running = study.get_trials(deepcopy=False, states=(TrialState.RUNNING,))
            orphans = [t for t in running if t.user_attrs.get(SEARCH_ATTR) == here]
            if len(running) > len(orphans):
                log.info(
                    "%d trials run in other searches of the study", len(running) - len(orphans)
                )
            for start in range(0, len(orphans), self.n_jobs):
                batch = orphans[start : start + self.n_jobs]
                log.info("running again (killed before): trials %s", [t.number for t in batch])
                self._run(study, [(t.number, t.params) for t in batch], resume=True)
            while (to_go := self.n_trials - self._size(study)) > 0:
                trials = [study.ask(space) for _ in range(min(self.n_jobs, to_go))]
                for trial in trials:
                    trial.set_user_attr(SEARCH_ATTR, here)
                    trial.set_user_attr(DIRECTORY_ATTR, str(self._directory(trial.number)))
                self._run(study, [(t.number, t.params) for t in trials], resume=False)
            self._log_best(study)
        return study

    @staticmethod
    def _size(study: optuna.Study) -> int:
        return len(study.get_trials(deepcopy=False))  # every state: the budget is the study's

    def _directory(self, number: int) -> Path:
        return self.sweep_dir / self.trial_subdir.format(number=number)

    def _run(self, study: optuna.Study, trials: list[tuple[int, dict]], resume: bool) -> None:
        """Launch one batch of trials and tell the study each one's result."""
        batch = [self._overrides(number, params, resume) for number, params in trials]
        try:
            self.validate_batch_is_legal(batch)  # a typo fails here, not in every trial
        except Exception:
            for number, _ in trials:
                study.tell(number, state=TrialState.FAIL)
            raise
        returns = self.launcher.launch(batch, initial_job_idx=self.job_idx)
        self.job_idx += len(returns)
        for (number, params), ret in zip(trials, returns, strict=True):
            try:
                value = objective_of(ret, self.objective)
            except Exception as err:  # the job's own failure, or no objective: the search goes on
                log.warning("trial %d failed: %s: %s", number, type(err).__name__, err)
                study.tell(number, state=TrialState.FAIL)
                continue
            study.tell(number, value)
            log.info("trial %d: %s = %.4f with %s", number, self.objective, value, params)

    def _overrides(self, number: int, params: dict, resume: bool) -> list[str]:
        resume_key = self.resume.split("=", 1)[0]
        fixed = [o for o in self.fixed if not (resume and o.split("=", 1)[0] == resume_key)]
        out = [*fixed, *(override_text(k, v) for k, v in params.items())]
        out.append(f"hydra.sweep.subdir={self.trial_subdir.format(number=number)}")
        return [*out, self.resume] if resume else out

    def _log_best(self, study: optuna.Study) -> None:
        done = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        if not done:
            log.warning("no trial of study %r has completed", study.study_name)
            return
        best = study.best_trial
        log.info(
            "best: trial %d, %s = %.4f, %s", best.number, self.objective, best.value, best.params
        )
