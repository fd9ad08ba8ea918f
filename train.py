"""Train ddpg, double_ddpg or mdac on a maze.

    python train.py                                   # mdac on maze1, the paper's settings
    python train.py maze=maze2 method=double_ddpg speed=60 seed=3
    python train.py train.episodes=50                 # a short run
    python train.py ... resume=true                   # continue a stopped run (same command)
    python train.py -m seed=0,1,2 method=ddpg,mdac    # a Hydra multirun sweep
    python train.py seeds=16                          # 16 seeds in one process (batched)
    python train.py logger=wandb                      # Weights & Biases, offline by default
    python train.py -m +experiment=maze1_speeds       # a paper experiment (conf/experiment/)

Outputs go to the run directory Hydra names (see conf/config.yaml, hydra.run.dir):
episodes.csv, eval.csv, greedy_episode.csv, summary.json, checkpoint.pt, config.yaml, logs/;
with seeds > 1 each seed's CSVs and summary go to <run dir>/seed<k>/.
"""

from __future__ import annotations

import logging
import shutil
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from mdac.composition import hydra_files, register, typed
from mdac.record.directory import RunDirectory
from mdac.training.job import run_job
from mdac.training.stop import Stopped

log = logging.getLogger("train")
register()  # the schema (mdac/config/) conf/config.yaml is composed onto, and its resolvers


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig) -> dict:
    hydra_cfg = HydraConfig.get()
    run_dir = Path(hydra_cfg.runtime.output_dir)
    try:
        return run_job(typed(cfg), run_dir, hydra_files(cfg, hydra_cfg))
    except Stopped as stop:  # SIGTERM / Ctrl-C: checkpointed; the shell's code for the signal
        log.error("%s", stop)
        raise SystemExit(128 + stop.signum) from None
    except BaseException:
        _remove_if_empty(run_dir)
        raise


def _remove_if_empty(run_dir: Path) -> None:
    """Hydra makes the run directory (and its train.log) before the job runs: a job refused
    before it wrote anything (its lock aside) leaves no empty run directory behind."""
    if RunDirectory(run_dir).is_empty():
        shutil.rmtree(run_dir, ignore_errors=True)


if __name__ == "__main__":
    main()
