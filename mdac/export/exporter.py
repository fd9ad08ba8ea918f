"""Export a trained run's greedy policy to one standalone file, and load such a file back.

    python -m mdac.export outputs/maze1/mdac/v0_default/seed0 --format pt2
    python -m mdac.export outputs/maze1/mdac/v0_default/seed0 --format onnx --out mdac.onnx

A policy that runs only inside this package cannot go onto a robot, into another simulator
or into someone else's notebook. The exported file holds the whole greedy hierarchy --
manager, workers and speed gate -- as one graph with no exploration noise. It takes the
observation and returns exactly the env's action keys (``steer``; with speed control also
``speed_cmd`` and ``speed_on``). A JSON file beside it, with the same stem, says what each
number means and which world and code the weights came from. With those two files,
torch or onnxruntime alone can drive a maze (``scripts/drive_exported.py``). The contract
is in docs/export.md.

- ``pt2``: ``torch.export`` of the TensorDictSequential itself (``select_out_keys``, the
  observation as a keyword argument), saved by ``torch.export.save``. Load it with
  ``torch.export.load(path).module()`` and call it as ``module(observation=x)``.
- ``onnx``: the same graph through ``torch.onnx.export(..., dynamo=True)``: one input,
  ``observation``, and one output for each action key. It needs the ``export`` extra.

Both formats have a dynamic batch dimension, so B = 1 and B = 4096 work the same way. The
observation width is fixed, and a wrong width is refused. ``load_exported`` checks the
contract and the file before anything of the file runs (``mdac.export.reading``: a file
that could run code when loaded is refused), and the width against the JSON before it
calls the file, naming the width the file expects.
"""

from __future__ import annotations

import argparse
import io
import json
import logging
from pathlib import Path

import numpy as np
import torch
from torchrl.envs.utils import ExplorationType, set_exploration_type

from mdac.analysis.rollouts import load_run
from mdac.export.contract import (
    FORMATS,
    build_contract,
    contract_json,
    refuse_foreign_contract,
)
from mdac.export.reading import (
    EXPORT_EXTRA,
    INPUT_NAME,
    check_contract,
    check_observation,
    contract_path,
    load_onnx,
    load_pt2,
    read_bytes,
    read_contract,
)
from mdac.record.files import write_together

log = logging.getLogger(__name__)
# The example batch the graph is traced with. It is not 1, because torch.export would
# specialise a size-1 dimension; the batch dimension is declared dynamic (min 1) anyway.
EXAMPLE_BATCH = 8
CHECK_BATCH = 256  # random observations on which the file must agree with the policy
CHECK_ATOL = 1e-5
# Random ops in the graph would mean exploration noise was traced in.
RANDOM_OPS = ("rand", "normal", "bernoulli", "multinomial", "uniform", "exponential")


def _greedy_graph(policy, keys: list[str]):
    """The policy restricted to the env's action keys, in eval mode, with frozen weights.

    The noise modules (present on the reference path) check the exploration type in
    Python, so tracing under DETERMINISTIC leaves them out of the graph.
    """
    policy = policy.select_out_keys(*keys)
    policy.eval()
    policy.requires_grad_(False)  # the outputs carry no autograd history
    return policy


def _dynamic_batch() -> dict:
    return {INPUT_NAME: {0: torch.export.Dim("batch", min=1)}}


def _check_no_noise(program: torch.export.ExportedProgram) -> None:
    ops = {str(n.target) for n in program.graph.nodes if n.op == "call_function"}
    noisy = sorted(op for op in ops if any(r in op for r in RANDOM_OPS))
    if noisy:
        raise RuntimeError(
            f"the exported graph draws random numbers ({noisy}): exploration noise was traced "
            "in; export under ExplorationType.DETERMINISTIC"
        )


def _as_tuple(out) -> tuple:
    return out if isinstance(out, tuple) else (out,)  # one action key: a bare tensor


def export_pt2(graph, example: torch.Tensor) -> bytes:
    """The .pt2 file's bytes. Saved into memory, not to the file: ``torch.export.save`` writes
    a file from C++, which aborts the process where the disk is full."""
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        program = torch.export.export(
            graph,
            args=(),
            kwargs={INPUT_NAME: example},
            dynamic_shapes=_dynamic_batch(),
            strict=False,
        )
    _check_no_noise(program)
    buffer = io.BytesIO()
    torch.export.save(program, buffer)
    return buffer.getvalue()


def export_onnx(graph, example: torch.Tensor, names: list[str]) -> bytes:
    """The .onnx file's bytes: one model, the weights inside (no external data)."""
    try:
        import onnxscript  # noqa: F401  (torch.onnx's dynamo exporter needs it)
    except ImportError as err:
        raise ImportError(f"--format onnx {EXPORT_EXTRA}") from err
    # torch.onnx warns once per missing torchvision op: noise to anyone exporting an MLP.
    registration = logging.getLogger("torch.onnx._internal.exporter._registration")
    level = registration.level
    registration.setLevel(logging.ERROR)
    try:
        with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
            program = torch.onnx.export(
                graph,
                args=(),
                kwargs={INPUT_NAME: example},
                f=None,
                dynamo=True,
                dynamic_shapes=_dynamic_batch(),
                input_names=[INPUT_NAME],
                output_names=names,
                verbose=False,
            )
    finally:
        registration.setLevel(level)
    _check_no_noise(program.exported_program)
    return program.model_proto.SerializeToString()


def export_run(run_dir: str | Path, fmt: str = "pt2", out: str | Path | None = None) -> Path:
    """Export the greedy policy of ``run_dir`` (one seed's directory of a seed-batched run)
    to ``out`` (default ``<run_dir>/export/policy.<fmt>``) and its contract to the JSON
    beside it. The file is checked against the in-process policy before it is written, and
    both are written whole (a full disk leaves an earlier export at ``out`` as it was)."""
    if fmt not in FORMATS:
        raise ValueError(f"format {fmt!r}: expected one of {FORMATS}")
    run_dir = Path(run_dir)
    settings, policy, env, counters = load_run(run_dir, device="cpu")
    keys = list(env.action_spec.keys())  # the env's action keys, in the env's order
    contract = build_contract(run_dir, settings, env, counters, policy)
    if keys != contract["output_names"]:
        raise RuntimeError(f"env action keys {keys} != contract outputs {contract['output_names']}")
    out = Path(out) if out else run_dir / "export" / f"policy.{fmt}"
    if out.suffix != f".{fmt}":
        raise ValueError(f"--out {out}: a {fmt} file must end in .{fmt}")
    refuse_foreign_contract(out, contract)
    out.parent.mkdir(parents=True, exist_ok=True)

    width = contract["observation"]["width"]
    example = torch.rand(EXAMPLE_BATCH, width, generator=torch.Generator().manual_seed(0))
    graph = _greedy_graph(policy, keys)
    data = export_pt2(graph, example) if fmt == "pt2" else export_onnx(graph, example, keys)
    _check_agrees(out, data, contract, graph)
    write_together({out: data, contract_path(out): contract_json(contract)})  # both or neither
    log.info(
        "exported %s (%s, %s) to %s and %s",
        run_dir,
        contract["method"],
        fmt,
        out,
        contract_path(out).name,
    )
    return out


def _check_agrees(path: Path, data: bytes, contract: dict, graph) -> None:
    """A file that disagrees with the policy it came from is worse than none: compare them
    on random observations, if the runtime for this format is installed. ``data`` is read
    back as a user reads the file that will be at ``path`` (``mdac.export.reading``'s
    checks included), before it is written."""
    try:
        exported = ExportedPolicy(path, data, contract)
    except ImportError as err:  # onnxruntime or onnx missing: the message says which extra
        log.warning("%s is not checked: %s", path, err)
        return
    width = exported.width
    obs = torch.rand(CHECK_BATCH, width, generator=torch.Generator().manual_seed(1))
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        want = _as_tuple(graph(observation=obs))
    got = exported(obs)
    for name, w in zip(exported.output_names, want, strict=True):
        g = got[name]
        same = torch.equal(g, w) if w.dtype == torch.bool else torch.allclose(g, w, atol=CHECK_ATOL)
        if not same:
            raise RuntimeError(f"{path}: output {name!r} differs from the in-process policy")


# -- loading a file back ------------------------------------------------------------------


class ExportedPolicy:
    """An exported file with its contract: call it on ``(B, width)`` observations; get
    ``{output name: tensor (B, 1)}``. The contract and the file are checked before anything
    of the file runs (``mdac.export.reading``), and the width before each call."""

    def __init__(self, path: str | Path, data: bytes | None = None, contract: dict | None = None):
        """``data`` and ``contract``: the file's bytes and contract, where they are not (yet)
        read from ``path`` and the JSON beside it."""
        self.path = Path(path)
        self.format = self.path.suffix.lstrip(".")
        if self.format not in FORMATS:
            raise ValueError(f"{self.path}: expected a .pt2 or .onnx file")
        if contract is None:
            contract = read_contract(self.path)
        else:
            check_contract(contract, str(contract_path(self.path)))
        self.contract = contract
        self.output_names: list[str] = list(self.contract["output_names"])
        data = read_bytes(self.path) if data is None else data
        if self.format == "pt2":
            self._module = load_pt2(data, self.contract, str(self.path))
            self._session = None
        else:
            self._session = load_onnx(data, self.contract, str(self.path))

    @property
    def width(self) -> int:
        return self.contract["observation"]["width"]

    def __call__(self, observation) -> dict[str, torch.Tensor]:
        obs = torch.as_tensor(observation, dtype=torch.float32)
        check_observation(obs.shape, self.contract)
        if self._session is not None:
            outs = self._session.run(self.output_names, {INPUT_NAME: obs.numpy()})
            outs = [torch.from_numpy(np.asarray(o)) for o in outs]
        else:
            with torch.no_grad():
                outs = _as_tuple(self._module(**{INPUT_NAME: obs}))
        return dict(zip(self.output_names, outs, strict=True))


def load_exported(path: str | Path) -> ExportedPolicy:
    """An exported ``.pt2`` or ``.onnx`` file with the contract beside it."""
    return ExportedPolicy(path)


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(
        prog="python -m mdac.export", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument(
        "run_dir",
        help="a training run directory (for a seed-batched run, "
        "one seed's directory <run>/seed<k>)",
    )
    parser.add_argument("--format", choices=FORMATS, default="pt2", help="default: pt2")
    parser.add_argument(
        "--out", default=None, help="the file to write (default <run_dir>/export/policy.<format>)"
    )
    args = parser.parse_args(argv)
    if not Path(args.run_dir).is_dir():
        parser.error(f"{args.run_dir} is not a directory")
    logging.basicConfig(level=logging.WARNING)
    try:
        out = export_run(args.run_dir, args.format, args.out)
    except (OSError, ValueError, ImportError) as err:  # a full disk among them
        parser.error(str(err))
    contract = json.loads(contract_path(out).read_text())
    print(
        f"{contract['method']} policy of {args.run_dir} -> {out} ({args.format}); contract: "
        f"{contract_path(out)}; observation width {contract['observation']['width']}, "
        f"outputs {', '.join(contract['output_names'])}"
    )
    return out
