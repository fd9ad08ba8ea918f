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
from mdac.agents.seed_slices import concat_seeds
from mdac.training.builders import greedy_levels, make_env
from mdac.training.rng import seed_everything, set_rng_state
from mdac.training.run import Job, TrainingRun
from mdac.training.stop import Stopped, stop_requests
from mdac.training.validation import validation_envs

log = logging.getLogger(__name__)


def train(jobs: list[Job]) -> list[dict]:
    """Train the ``jobs`` (each started by ``start_run``: checked, locked, not finished) in
    one stack: one job, or a group whose configs differ only in values
    (``mdac.config.members``). Each job's seed directories get episodes.csv, eval.csv,
    greedy_episode.csv and summary.json, its run directory checkpoint.pt, exactly as if it
    trained alone. Returns each job's summary."""
    starts = [job.start for job in jobs]
    configs = [s.config for s in starts]
    first, layout = configs[0], starts[0].layout
    restored = [s.restored for s in starts]

    # Env (every robot of every seed of every job in one batch), agent, records, collector.
    seed_everything(first.seed)
    env = make_env(configs, layout=layout)
    greedy_world, greedy_streams = greedy_levels(layout, configs)  # an evaluation slot a seed
    seeds = sum(c.seeds for c in configs)
    eval_env = make_env(configs, batch=seeds, layout=greedy_world, streams=greedy_streams)
    obs_dim = env.observation_spec["observation"].shape[-1]
    agent = make_agent(configs, obs_dim)
    held_out = validation_envs(configs, layout, obs_dim)  # validation.levels / .mazes, or none
    records = [
        {"config": j.resolved, "world": s.world, "code": s.code, "obs_dim": obs_dim}
        for j, s in zip(jobs, starts, strict=True)
    ]
    run = TrainingRun(jobs, agent, eval_env, records, env, held_out)
    run.open()
    resumed = [r for r in restored if r is not None]
    if resumed:  # jobs resume together from one step (run_jobs): their robots as they were
        run.resume_robots()
    collector = Collector(
        env,
        agent.policy,
        frames_per_batch=seeds * first.train.num_envs,  # one env step of every robot
        total_frames=-1,
        trust_policy=True,
        auto_register_policy_transforms=False,
        track_traj_ids=False,
    )
    if resumed:  # after the collector: its construction runs the policy once
        # (which draws exploration noise); jobs resume together from one step (start_group)
        states = [r["agent"] for r in restored]
        agent.load_state_dict(concat_seeds(states, [c.seeds for c in configs]))
        set_rng_state(resumed[0]["rng"])
    run.freeze_spent()
    run.finish_spent()  # a job killed after its last checkpoint, before its summaries

    # The loop: one env step of every robot, then store, learn, record.
    try:
        with stop_requests() as stop:
            for data in collector if not run.finished() else ():
                steps = data.reshape(-1)  # seed after seed, robot after robot
                losses = run.store_and_update(steps)
                run.record_episodes(steps, losses)  # a job whose seeds are all done ends here
                if run.finished():
                    break
                if stop:  # SIGTERM or Ctrl-C: keep everything up to this step, then leave
                    live = run.unfinished()
                    run.checkpoint(live)
                    raise Stopped(stop[0], [j.directory.path for j in live])
                run.checkpoint_if_due()
    finally:
        run.close()
        collector.shutdown()
    return [j.summary for j in run.jobs]
