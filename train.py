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

import dataclasses
import logging
from pathlib import Path

import hydra
import torch
from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from mdac.config import ConfigError, RunConfig
from mdac.loggers import close_logger, make_logger
from mdac.provenance import code_version, world_record
from mdac.runlock import run_lock
from mdac.training import load_resume_point, make_layout, train

log = logging.getLogger("train")

# The schema conf/config.yaml is composed onto (its defaults list names it first): every key
# with its type, default and help is in mdac/config.py.
ConfigStore.instance().store(name="run_schema", node=RunConfig)

# v0_40 (the schema makes speed a float: 40.0), v0_default for the maze's own
OmegaConf.register_new_resolver("speed_tag", lambda v: "default" if v is None else f"{v:g}",
                                replace=True)  # fmt: skip
OmegaConf.register_new_resolver("first", lambda *v: next((x for x in v if x is not None), None),
                                replace=True)  # fmt: skip
# "" for the paper's modules, reward and observation, else e.g. "/td3-per_module-target", so a
# run with a switch on gets a directory of its own
OmegaConf.register_new_resolver(
    "variant_tag",
    lambda worker, reward, target: "" if (worker, reward, target) == ("ddpg", "shared", False)
    else "/" + "-".join([worker, reward] + (["target"] if target else [])),
    replace=True,
)  # fmt: skip
# seed3 for one seed; seeds0-15 for a seed-batched run of 16 (each seed in seeds0-15/seed<k>/)
OmegaConf.register_new_resolver(
    "seed_tag",
    lambda seed, n: f"seed{seed}" if n == 1 else f"seeds{seed}-{seed + n - 1}",
    replace=True,
)


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig) -> dict:
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    # Everything is checked before anything of the run is written: the types (by the schema,
    # as Hydra composed), the ranges, the world (a bad layout file fails here), and that a
    # resume continues the same run in the same world. Only then the config files and the
    # logger (a wandb run) are created.
    try:
        config: RunConfig = OmegaConf.to_object(cfg)
    except ValueError as err:  # a section's own validation, e.g. the method's modules
        raise ConfigError(str(err)) from None
    config.check()
    world = world_record(make_layout(config))
    if config.threads is not None:
        torch.set_num_threads(config.threads)
    with run_lock(run_dir):
        load_resume_point(run_dir, config, world, config.resume)
        resolved = {**dataclasses.asdict(config), "world": world, "code": code_version()}
        write_run_config(run_dir, cfg, resolved)
        lg = config.logger
        logger = make_logger(
            lg.backend, run_dir, f"{config.maze.name}-{config.method.name}-{run_dir.name}",
            project=lg.project, group=lg.group, mode=lg.mode, config=resolved,
        )  # fmt: skip
        try:
            summary = train(config, run_dir, logger=logger, resume=config.resume, config=resolved)
        finally:
            close_logger(logger)
    log.info("run directory: %s", run_dir)
    return summary


def write_run_config(run_dir: Path, cfg: DictConfig, resolved: dict) -> None:
    """``config.yaml`` (the resolved config, the world and the code version) and Hydra's own
    ``.hydra/`` files, which conf/config.yaml stops Hydra from writing before the run is
    accepted (``hydra.output_subdir: null``)."""
    (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.create(resolved)))
    hydra_dir = run_dir / ".hydra"
    hydra_dir.mkdir(exist_ok=True)
    hydra_cfg = HydraConfig.get()
    OmegaConf.save(cfg, hydra_dir / "config.yaml")
    OmegaConf.save(OmegaConf.create({"hydra": hydra_cfg}), hydra_dir / "hydra.yaml")
    OmegaConf.save(OmegaConf.create(list(hydra_cfg.overrides.task)), hydra_dir / "overrides.yaml")


if __name__ == "__main__":
    main()
