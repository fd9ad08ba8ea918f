"""How saturated each module's actor is along a seed's greedy episode, and what its critic
says it should do (docs/recipe.md, "The greedy speed worker cannot speed up").

    python scripts/actor_saturation.py multirun/recipe_maze3_clock \
        --out docs/results/recipe_maze3_clock/saturation.json

Every actor ends in tanh, so its gradient is the critic's dQ/da times 1 - tanh(z)^2 of its
pre-activation z. Where |z| is large that factor is 0 in float32 and the actor cannot move,
whatever the critic says. For each seed of a stacked run (its checkpoint), this replays the
seed's greedy episode (``mdac.analysis.rollouts.load_agent``: the trained seed, its world)
and reports per module, over the episode's steps: the mean pre-activation, the share of steps
with |z| > 5 (1 - tanh^2 < 2e-4), the mean 1 - tanh(z)^2 in float32, the share of steps on
which the module's first critic's dQ/da at the greedy action is positive (the critic would
raise the action), and its mean |dQ/da|. Needs the runs' checkpoints: the kept runs under
docs/results hold only their CSVs.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

import torch

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's mdac

SATURATED = 5.0  # |z| beyond which 1 - tanh(z)^2 < 2e-4

log = logging.getLogger("actor_saturation")


def greedy_end(episode: dict) -> str:
    """How a greedy episode (``mdac.training.greedy.greedy_episodes``) ended."""
    if episode["success"]:
        return "arrived"
    return "collided" if episode["collision"] else "timed out"


def module_figures(agent, i: int, module: str, obs: torch.Tensor) -> dict:
    """Pre-activation and critic figures of seed i's ``module`` over ``obs``."""
    from mdac.agents.networks import make_actor, make_critic, pre_tanh
    from mdac.methods import ACTION_KEYS

    k = agent.modules.index(module)
    actor = make_actor(agent.obs_dim, ACTION_KEYS[module], agent.network)
    critic = make_critic(agent.obs_dim, ACTION_KEYS[module], agent.network)
    with torch.no_grad():
        actor.module.load_state_dict({n: p[i, k] for n, p in agent.params["actor"].items()})
        critic.module.load_state_dict({n: p[i, k] for n, p in agent.params["critic"].items()})
        z = pre_tanh(actor.module)(obs)[:, 0]
    action = torch.tanh(z)[:, None].requires_grad_(True)
    q = critic.module(obs, action)
    (dq,) = torch.autograd.grad(q.sum(), action)
    return {
        "mean_preactivation": float(z.mean()),
        "saturated_share": float((z.abs() > SATURATED).float().mean()),
        "mean_tanh_slope": float((1 - torch.tanh(z) ** 2).mean()),
        "critic_raises_share": float((dq[:, 0] > 0).float().mean()),
        "mean_critic_slope": float(dq[:, 0].abs().mean()),
        "mean_action": float(torch.tanh(z).mean()),
    }


def seed_dirs(sweep: Path) -> list[Path]:
    """Every seed's directory below ``sweep``: a one-seed run's own, a seed-batched run's
    seed<k>."""
    return sorted({p.parent for p in sweep.rglob("episodes.csv")})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", type=Path, help="a sweep (or run) directory with checkpoints")
    parser.add_argument("--out", type=Path, help="write the figures here as JSON")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")

    from mdac.analysis.rollouts import load_agent
    from mdac.training.greedy import greedy_episodes

    seeds = seed_dirs(args.sweep)
    if not seeds:
        parser.error(f"{args.sweep}: no run below it (no episodes.csv)")
    out = {}
    for seed_dir in seeds:
        _, agent, i, env, _ = load_agent(seed_dir, device="cpu")
        if not hasattr(agent, "params"):
            parser.error(f"{seed_dir}: a reference-path run (train.stacked=false) is not read")
        (episode,) = greedy_episodes(agent.single_policy(i), env)
        obs, end = torch.from_numpy(episode["observations"]), greedy_end(episode)
        figures = {m: module_figures(agent, i, m, obs) for m in agent.modules}
        out[seed_dir.relative_to(args.sweep).as_posix()] = {
            "method": agent.method.name,
            "steps": len(obs),
            "end": end,
            **figures,
        }
        speed = figures.get("speed", {})
        log.info(
            "%s: %d steps, %s; speed actor z %.2f, saturated %.2f, critic raises %.2f",
            seed_dir.relative_to(args.sweep),
            len(obs),
            end,
            speed.get("mean_preactivation", float("nan")),
            speed.get("saturated_share", float("nan")),
            speed.get("critic_raises_share", float("nan")),
        )
    if args.out:
        args.out.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
