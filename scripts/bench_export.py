"""Latency per action of an exported policy: pt2, onnx, and the in-process policy.

    python scripts/bench_export.py /tmp/export_check/run
    python scripts/bench_export.py RUN_DIR --batch 1 64 --calls 5000 --json

The run's policy is exported to both formats in a temporary folder. Each of the three
forms is then called on the same observations, and the median wall time of one call is
reported, after warm-up. A robot acts on one observation at a time, so B = 1 is the
figure that matters. Per call this times:

- in-process: ``policy(td)``, the TensorDictSequential under DETERMINISTIC and no_grad, on
  a TensorDict that already holds the observation (the env gives one);
- pt2: ``torch.export.load(...).module()(observation=x)`` under no_grad;
- onnx: ``onnxruntime.InferenceSession.run(None, {"observation": x})`` on a numpy array.

Threads: torch and onnxruntime get ``--threads`` (default 1). Figures on a shared machine
move with its load: run it on a quiet one (``uptime``). docs/export.md quotes the figures.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import torch
from tensordict import TensorDict
from torchrl.envs.utils import ExplorationType, set_exploration_type

from mdac.analysis.rollouts import load_run
from mdac.export import export_run


def median_seconds(call, calls: int, warmup: int) -> float:
    for _ in range(warmup):
        call()
    times = []
    for _ in range(calls):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", help="a training run directory (or one seed's <run>/seed<k>)")
    parser.add_argument("--batch", type=int, nargs="+", default=[1], help="batch sizes (1)")
    parser.add_argument("--calls", type=int, default=2000, help="timed calls per figure")
    parser.add_argument("--warmup", type=int, default=200, help="untimed calls first")
    parser.add_argument("--threads", type=int, default=1, help="torch and onnxruntime threads")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    torch.set_num_threads(args.threads)

    import onnxruntime

    _, policy, env, _ = load_run(args.run_dir, device="cpu")
    width = env.observation_spec["observation"].shape[-1]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        pt2 = export_run(args.run_dir, "pt2", Path(tmp) / "policy.pt2")
        onnx = export_run(args.run_dir, "onnx", Path(tmp) / "policy.onnx")
        module = torch.export.load(str(pt2)).module()
        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = args.threads
        session = onnxruntime.InferenceSession(
            str(onnx), options, providers=["CPUExecutionProvider"]
        )
        for batch in args.batch:
            obs = torch.rand(batch, width, generator=torch.Generator().manual_seed(0))
            obs_np = obs.numpy()
            td = TensorDict(observation=obs, batch_size=[batch])
            with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
                forms = {
                    "in-process": lambda td=td: policy(td),
                    "pt2": lambda obs=obs: module(observation=obs),
                    "onnx": lambda x=obs_np: session.run(None, {"observation": x}),
                }
                for form, call in forms.items():
                    s = median_seconds(call, args.calls, args.warmup)
                    rows.append({"form": form, "batch": batch, "median_us": s * 1e6})
    if args.json:
        print(json.dumps({"threads": args.threads, "calls": args.calls, "rows": rows}, indent=2))
    else:
        print(
            f"median latency per call ({args.calls} calls after {args.warmup} warm-up, "
            f"{args.threads} thread(s))"
        )
        for r in rows:
            print(f"  {r['form']:>10}  B={r['batch']:<5} {r['median_us']:8.1f} us")
    return rows


if __name__ == "__main__":
    main()
