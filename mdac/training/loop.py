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

import torch
from torchrl.collectors import Collector

from mdac.agents import make_agent
from mdac.agents.seed_slices import concat_seeds
from mdac.config import RunConfig
from mdac.training.builders import greedy_levels, make_collector, make_env
from mdac.training.rng import seed_everything, set_rng_state
from mdac.training.run import Carried, Job, Stack, TrainingRun
from mdac.training.stop import Stopped, stop_requests
from mdac.training.validation import validation_envs

log = logging.getLogger(__name__)


def train(jobs: list[Job], compact_at: float | None = None) -> list[dict]:
    """Train the ``jobs`` (each started by ``start_run``: checked, locked, not finished) in
    one stack: one job, or a group whose configs differ only in values
    (``mdac.config.members``). Each job's seed directories get episodes.csv, eval.csv,
    greedy_episode.csv and summary.json, its run directory checkpoint.pt, exactly as if it
    trained alone. Once seeds that have spent their budgets hold ``compact_at`` of the
    stack's slots (None: never), the others go on in a stack of their own, as if resumed from
    checkpoints taken then: finished jobs leave it, and so do the spent seeds of the others.
    Returns each job's summary."""
    starts = [job.start for job in jobs]
    seed_everything(starts[0].config.seed)
    stack = make_stack([s.config for s in starts], starts[0].layout)
    obs_dim = stack.env.observation_spec["observation"].shape[-1]
    records = [
        {"config": j.resolved, "world": s.world, "code": s.code, "obs_dim": obs_dim}
        for j, s in zip(jobs, starts, strict=True)
    ]
    run = TrainingRun(jobs, records)
    run.use(stack)
    run.open()
    carried = run.restored_parts()  # jobs resume together from one step (run_jobs)
    try:
        with stop_requests() as stop:
            while True:
                collector = start_stack(run, stack, carried)
                carried = None
                try:  # the loop: one env step of every robot, then store, learn, record
                    # steps: (N, 1), seed after seed, robot after robot. Not flattened here:
                    # each part flattens what it reads (a reshape of the whole TensorDict
                    # would cost a step ~50 us)
                    for steps in collector if not run.finished() else ():
                        losses = run.store_and_update(steps)
                        run.record_episodes(steps, losses)  # a job whose seeds are all done ends
                        if run.finished():
                            break
                        if stop:  # SIGTERM or Ctrl-C: keep everything up to this step, then leave
                            live = run.unfinished()
                            run.checkpoint(live)
                            raise Stopped(stop[0], [j.directory.path for j in live])
                        run.checkpoint_if_due()
                        if run.compaction_due(compact_at):
                            carried = run.carry()
                            break
                finally:
                    collector.shutdown()
                if carried is None:
                    break
                live = run.unfinished()
                log.info(
                    "%d of %d seeds of the stack finished: %s go on in a stack of %d",
                    len(run.slots) - sum(len(j.in_stack) for j in live),
                    len(run.slots),
                    ", ".join(run.names(live)),
                    sum(len(j.in_stack) for j in live),
                )
                del collector, stack
                run.release()  # the old stack's memories go before the new one's are made
                stack = make_stack([c for j in live for c in j.stack_configs()], live[0].layout)
    finally:
        run.close()
    return [j.summary for j in run.jobs]


def make_stack(configs: list[RunConfig], layout) -> Stack:
    """Every robot of every seed of every job in one env, the agent of their seeds, and the
    evaluation worlds (an evaluation slot a seed). Compiled afresh: Dynamo's caches of the
    stacks before (other shapes, other constants) are dropped, so that a process that
    trains many stacks (a search's batches, a group's compactions) never reaches Dynamo's
    recompile limit, past which it would run eagerly, and a call checks one entry's guards."""
    torch._dynamo.reset()
    env = make_env(configs, layout=layout)
    greedy_world, greedy_streams = greedy_levels(layout, configs)
    seeds = sum(c.seeds for c in configs)
    eval_env = make_env(configs, batch=seeds, layout=greedy_world, streams=greedy_streams)
    obs_dim = env.observation_spec["observation"].shape[-1]
    agent = make_agent(configs, obs_dim)
    held_out = validation_envs(configs, layout, obs_dim)  # validation.levels / .mazes, or none
    return Stack(env, agent, eval_env, held_out)


def start_stack(run: TrainingRun, stack: Stack, carried: Carried | None) -> Collector:
    """The collector over ``stack``, which ``run`` trains from now on; with ``carried`` (the
    jobs' checkpoints, or their parts of the stack before) every seed and robot goes on from
    where it was."""
    run.use(stack)
    if carried is not None:
        run.resume_robots(carried.robots)  # before the collector, whose first reset puts them
    collector = make_collector(stack.env, stack.agent.policy, len(run.slots) * run.robots)
    if carried is not None:  # after the collector: its construction runs the policy once
        # (which draws exploration noise); jobs go on together from one step
        states = [stack.agent.upgraded(state) for state in carried.agent]
        sizes = [len(j.in_stack) for j in run.stacked]
        stack.agent.load_state_dict(concat_seeds(states, sizes))
        set_rng_state(carried.rng)
    run.freeze_spent()
    run.finish_spent()  # a job killed after its last checkpoint, before its summaries
    return collector
