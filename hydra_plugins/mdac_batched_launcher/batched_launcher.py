"""A Hydra launcher that trains a multirun's compatible jobs in one process, as one stack.

Hydra's own launchers run one process (or one call) per job. Here the jobs a sweeper hands
over are composed as Hydra would compose each (``load_sweep_config``: the job's config, its
sweep directory and subdirectory), grouped by the keys that cannot differ inside one stack
(``mdac.config.members``: shapes, the method, the world; a job that cannot batch with the
others gets a group of its own, logged), and each group is trained by
``mdac.training.job.run_jobs``: one agent stack, one batched env, each job's directory
exactly as if it ran alone. Each job's summary goes back to the sweeper as its return value,
so any sweeper (basic, Optuna) works on top.

Written here rather than taken from a package: no published launcher groups jobs before
running them. The model it follows is hydra-joblib-launcher's ``launch``.
"""

# No ``from __future__ import annotations``: Hydra loads plugins outside sys.modules, where
# a dataclass cannot resolve string annotations.
import dataclasses
import functools
import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Dict, Optional  # noqa: UP035 (structured config types)

from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from hydra.core.utils import JobReturn, JobStatus, configure_log, filter_overrides, setup_globals
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, OmegaConf, open_dict

log = logging.getLogger(__name__)


@dataclasses.dataclass
class BatchedLauncherConf:
    _target_: str = "hydra_plugins.mdac_batched_launcher.batched_launcher.BatchedLauncher"
    # At most this many jobs in one group (None: as many as can share a stack).
    max_group: Optional[int] = None  # noqa: UP045 (a structured config's type)
    # Where the groups train: basic (this process, one group after the other) or another
    # launcher of hydra/launcher (joblib, submitit_local, submitit_slurm, ...), each of its
    # jobs one group; inner_params: that launcher's settings (n_jobs, partition, ...).
    inner: str = "basic"
    inner_params: Dict[str, Any] = dataclasses.field(default_factory=dict)  # noqa: UP006
    # Once the seeds of a group that have spent their budgets (of finished jobs or not) hold
    # this share of its stack, the others go on in a smaller stack (None: the stack stays
    # whole, stepping the spent seeds frozen). A smaller stack costs a compile, tens of
    # seconds, and saves every later step the spent seeds' share; at a half, a stack of n
    # seeds compacts at most log2(n) times.
    compact_at: Optional[float] = 0.5  # noqa: UP045 (a structured config's type)


ConfigStore.instance().store(
    group="hydra/launcher", name="batched", node=BatchedLauncherConf, provider="mdac"
)


GROUP_ENV = "MDAC_BATCHED_GROUP"  # which group an inner launcher's job trains
# What marks train.py's task function, whose jobs this launcher trains as groups; any other
# task function (a tool that only composes each job) runs job by job.
TASK_MARK = "trains_mdac_runs"


def train_group(groups: list, compact_at: float | None, cfg: DictConfig) -> list:
    """An inner launcher's job: the group its ``hydra.job.env_set`` names, as one stack."""
    from mdac.training.job import run_jobs

    return run_jobs(groups[int(os.environ[GROUP_ENV])], compact_at)


class BatchedLauncher(Launcher):
    def __init__(
        self,
        max_group: int | None = None,
        inner: str = "basic",
        inner_params: dict | None = None,
        compact_at: float | None = 0.5,
    ) -> None:
        from mdac.config import ConfigError  # train.py says it in one line

        if max_group is not None and max_group < 1:
            raise ConfigError(f"hydra.launcher.max_group={max_group}: expected >= 1 or null")
        if compact_at is not None and not 0 < compact_at < 1:
            raise ConfigError(
                f"hydra.launcher.compact_at={compact_at}: expected a share in (0, 1), or null"
            )
        self.max_group, self.inner, self.compact_at = max_group, inner, compact_at
        self.inner_params = dict(inner_params or {})
        self.config: DictConfig | None = None
        self.hydra_context: HydraContext | None = None
        self.task_function: TaskFunction | None = None

    def setup(
        self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig
    ) -> None:
        self.config, self.hydra_context, self.task_function = config, hydra_context, task_function

    def launch(
        self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int
    ) -> Sequence[JobReturn]:

        from mdac.composition import hydra_files, typed, without_hydra
        from mdac.config.members import group_indices
        from mdac.training.job import JobSpec

        assert self.config is not None and self.hydra_context is not None
        if not getattr(self.task_function, TASK_MARK, False):
            return self._launch_one_by_one(job_overrides, initial_job_idx)
        setup_globals()
        configure_log(self.config.hydra.hydra_logging, self.config.hydra.verbose)
        Path(str(self.config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)

        composed, specs = [], []
        for idx, overrides in enumerate(job_overrides, initial_job_idx):
            sweep_config = self.hydra_context.config_loader.load_sweep_config(
                self.config, list(overrides)
            )
            with open_dict(sweep_config):
                sweep_config.hydra.job.id = f"{sweep_config.hydra.job.name}_{idx}"
                sweep_config.hydra.job.num = idx
            HydraConfig.instance().set_config(sweep_config)  # resolves ${hydra:...}
            hydra_cfg = sweep_config.hydra
            run_dir = Path(str(hydra_cfg.sweep.dir)) / str(hydra_cfg.sweep.subdir)
            task_cfg = without_hydra(sweep_config)
            composed.append((list(overrides), task_cfg, sweep_config, run_dir))
            specs.append(JobSpec(typed(task_cfg), run_dir, hydra_files(task_cfg, hydra_cfg)))
        groups = group_indices([s.config for s in specs])  # mdac.config.members decides
        if self.max_group is not None:
            groups = [
                g[i : i + self.max_group] for g in groups for i in range(0, len(g), self.max_group)
            ]
        log.info("batched launcher: %d jobs in %d group(s)", len(specs), len(groups))
        for group in groups:
            for i in group:
                log.info(
                    "\t#%d : %s", initial_job_idx + i, " ".join(filter_overrides(composed[i][0]))
                )
        if self.inner == "basic":
            outcomes = [self._train_here([specs[i] for i in g]) for g in groups]
        else:
            outcomes = self._train_through_inner(groups, specs, composed, initial_job_idx)
        returns: list[JobReturn | None] = [None] * len(specs)
        for group, (results, status) in zip(groups, outcomes, strict=True):
            for i, result in zip(group, results, strict=True):
                overrides, task_cfg, sweep_config, run_dir = composed[i]
                returns[i] = JobReturn(
                    overrides=overrides,
                    cfg=task_cfg,
                    hydra_cfg=OmegaConf.create({"hydra": sweep_config.hydra}),
                    working_dir=str(run_dir),
                    task_name=sweep_config.hydra.job.name,
                    status=status,
                    _return_value=result,
                )
        return returns

    def _launch_one_by_one(self, job_overrides, initial_job_idx) -> Sequence[JobReturn]:
        """Each job by Hydra's basic launcher: a task that is not train.py's cannot batch."""
        from hydra._internal.core_plugins.basic_launcher import BasicLauncher

        log.info("batched launcher: not train.py's task, so its jobs run one by one")
        basic = BasicLauncher()
        basic.setup(
            hydra_context=self.hydra_context, task_function=self.task_function, config=self.config
        )
        return basic.launch(job_overrides, initial_job_idx)

    def _train_here(self, specs: list) -> tuple[list, JobStatus]:
        """A group in this process: its jobs' summaries, or its error for each."""
        from mdac.training.job import run_jobs
        from mdac.training.stop import Stopped

        try:
            return run_jobs(specs, self.compact_at), JobStatus.COMPLETED
        except Stopped as stop:  # checkpointed: the sweep stops, as train.py would
            log.error("%s", stop)
            raise SystemExit(128 + stop.signum) from None
        except Exception as err:  # the group's jobs fail together; the sweeper decides
            return [err] * len(specs), JobStatus.FAILED

    def _train_through_inner(self, groups, specs, composed, initial_job_idx) -> list:
        """Each group as one job of the inner launcher (its first job's overrides, so its
        Hydra job directory is that job's run directory); each job's summary back."""
        from hydra.core.plugins import Plugins

        try:
            node = ConfigStore.instance().load(f"hydra/launcher/{self.inner}.yaml").node
        except Exception:
            raise ValueError(
                f"hydra.launcher.inner={self.inner!r}: no such launcher (hydra/launcher/"
                f"{self.inner}); joblib and submitit come with pip install -e '.[sweeps]'"
            ) from None
        config = self.config.copy()
        with open_dict(config):
            config.hydra.launcher = OmegaConf.merge(node, self.inner_params)
        groups_specs = [[specs[i] for i in g] for g in groups]
        task = functools.partial(train_group, groups_specs, self.compact_at)
        inner = Plugins.instance().instantiate_launcher(
            hydra_context=self.hydra_context, task_function=task, config=config
        )
        batch = [
            [*composed[g[0]][0], f"++hydra.job.env_set.{GROUP_ENV}={k}"]
            for k, g in enumerate(groups)
        ]
        outcomes = []
        for group, ret in zip(groups, inner.launch(batch, initial_job_idx), strict=True):
            if ret.status == JobStatus.COMPLETED:
                outcomes.append((ret.return_value, JobStatus.COMPLETED))
            else:
                outcomes.append(([ret._return_value] * len(group), JobStatus.FAILED))
        return outcomes
