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
import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Optional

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


ConfigStore.instance().store(
    group="hydra/launcher", name="batched", node=BatchedLauncherConf, provider="mdac"
)


class BatchedLauncher(Launcher):
    def __init__(self, max_group: int | None = None) -> None:
        if max_group is not None and max_group < 1:
            raise ValueError(f"hydra.launcher.max_group={max_group}: expected >= 1 or null")
        self.max_group = max_group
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
        from mdac.training.job import JobSpec, run_jobs
        from mdac.training.stop import Stopped

        setup_globals()
        assert self.config is not None and self.hydra_context is not None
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
        returns: list[JobReturn | None] = [None] * len(specs)
        for group in groups:
            for i in group:
                log.info(
                    "\t#%d : %s", initial_job_idx + i, " ".join(filter_overrides(composed[i][0]))
                )
            try:
                results = run_jobs([specs[i] for i in group])
                status = JobStatus.COMPLETED
            except Stopped as stop:  # checkpointed: the sweep stops, as train.py would
                log.error("%s", stop)
                raise SystemExit(128 + stop.signum) from None
            except Exception as err:  # the group's jobs fail together; the sweeper decides
                results, status = [err] * len(group), JobStatus.FAILED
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
