"""Training one method on one maze: env, modules, collector, memories, losses, loop.

Reads top to bottom like TorchRL's ``sota-implementations/ddpg``. Everything comes in as
one typed config (``mdac.config.RunConfig``); ``train.py`` composes it with Hydra.

One training step, for every robot of the batched env:
1. the collector runs the hierarchical policy (manager -> workers -> speed gate, each with
   its exploration noise) and steps the env;
2. every module stores its own transitions (``mdac.agents.storage``: the speed worker of
   MDAC only where it acted);
3. every module whose memory holds a batch takes ``updates_per_step`` gradient steps;
4. finished episodes become CSV rows; at episode boundaries the noise anneals, greedy
   evaluations and checkpoints happen (``mdac.training.run.TrainingRun``).
"""

from __future__ import annotations

import logging

from torchrl.collectors import Collector

from mdac.agents import make_agent
from mdac.record.files import seed_summary
from mdac.training.builders import greedy_levels, make_env
from mdac.training.greedy import greedy_episodes
from mdac.training.rng import seed_everything, set_rng_state
from mdac.training.run import TrainingRun
from mdac.training.start import RunStart
from mdac.training.validation import validate, validation_envs

log = logging.getLogger(__name__)


def train(start: RunStart, logger=None, resolved: dict | None = None) -> dict:
    """Train one method for ``config.seeds`` seeds from ``start`` (``start_run``: the run
    checked, locked and not finished); each seed's directory gets episodes.csv, eval.csv,
    greedy_episode.csv and summary.json, the run directory checkpoint.pt.

    ``resolved``: the run's resolved config as config.yaml holds it (saved in the checkpoint
    beside the typed settings; None: no config.yaml). Returns a summary of the run.
    """
    config, layout, world, code, restored = (
        start.config,
        start.layout,
        start.world,
        start.code,
        start.restored,
    )

    # Env (every robot of every seed in one batch), agent, the run's records, collector.
    seed_everything(config.seed)
    env = make_env(config, layout=layout)
    greedy_world, greedy_streams = greedy_levels(layout, config)  # an evaluation slot a seed
    eval_env = make_env(config, batch=config.seeds, layout=greedy_world, streams=greedy_streams)
    obs_dim = env.observation_spec["observation"].shape[-1]
    agent = make_agent(config, obs_dim)
    held_out = validation_envs(config, layout, obs_dim)  # validation.levels / .mazes, or none
    record = {"config": resolved, "world": world, "code": code, "obs_dim": obs_dim}
    run = TrainingRun(start, agent, eval_env, logger, record, env)
    run.open()
    if restored is not None and env.levels is not None:  # each robot's next level, as if
        env.set_level_episodes(run.level_episodes())  # the run had not stopped
    collector = Collector(
        env,
        agent.policy,
        frames_per_batch=config.seeds * config.train.num_envs,  # one env step of every robot
        total_frames=-1,
        trust_policy=True,
        auto_register_policy_transforms=False,
        track_traj_ids=False,
    )
    if restored is not None:  # after the collector: its construction runs the policy once
        agent.load_state_dict(restored["agent"])  # (which draws exploration noise)
        set_rng_state(restored["rng"])
    run.freeze_spent()

    # The loop: one env step of every robot, then store, learn, record.
    try:
        for data in collector if not run.finished() else ():  # a finished run stays so
            steps = data.reshape(-1)  # seed after seed, robot after robot
            losses = run.learn(steps)
            run.record_episodes(steps, losses)
            if run.finished():
                break
            run.checkpoint_if_due()
    finally:
        run.bar.close()
        collector.shutdown()
    run.checkpoint()  # counts the loop's time; the final greedy episode and summaries are not in it
    run.close()

    # Each seed's final greedy episode and summary.
    for i in range(config.seeds):
        agent.snapshot(i, i)
    final = greedy_episodes(agent.eval_policy, eval_env)
    validation, run_validation = validate(agent.eval_policy, held_out, config)
    provenance = {
        "world": {k: world[k] for k in ("name", "digest", "settings")},
        "code": code,
        "history": run.counters.history_dicts(),
    }
    seconds = run.counters.seconds
    per_seed = [
        seed_summary(seed, c, seconds, final[i], agent.module_updates(i), provenance, validation[i])
        for i, (seed, c) in enumerate(zip(config.seed_list, run.counters.seeds, strict=True))
    ]
    summary = run.writer.summaries(per_seed, final, provenance, run_validation)
    log.info("finished: %s", summary)
    return summary
