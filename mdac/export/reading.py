"""Reading an exported policy back: its contract (the JSON beside the file) checked, and the
file loaded so that nothing in it can run code (docs/export.md, "What a file may hold").

``torch.export.load`` trusts its file. It unpickles a weight or a constant whose config entry
says ``use_pickle``, reads the sample inputs again with ``weights_only=False`` where a
weights-only read fails, rebuilds custom objects with pickle, loads AOTInductor's compiled
libraries, hands each symbolic size to ``sympy.sympify`` (which evaluates the string as
Python), and ``.module()`` runs the file's ``guards_code`` strings as Python. Any of these
runs whatever a crafted file carries. So a ``.pt2`` is read into memory once (it cannot
change between the check and the load), opened as a zip and held to what
``torch.export.save`` writes for a policy: raw tensors, JSON, and sample inputs that a
weights-only read accepts; only the ATen operators a policy uses; sizes that are plain
sympy expressions; no guards code. Only then is ``torch.export.load`` given those bytes. An
``.onnx`` file is protobuf, data only, but onnxruntime reads any initializer stored as
external data from the path the file names, and a custom operator domain would need a
library registered for it. So the model is parsed with ``onnx`` first and refused if it
holds external data or an operator outside the standard domain, and onnxruntime gets the
bytes, not the path, so it has no folder to read other files from.

This file imports nothing of mdac or envs. scripts/drive_exported.py loads it by its path,
so a file is checked the same way with or without the package.
"""

from __future__ import annotations

import io
import json
import re
import zipfile
import zlib
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

CONTRACT_VERSION = 1
# The contract's top-level keys (mdac.export.contract.build_contract writes them).
CONTRACT_KEYS = (
    "contract_version",
    "input_names",
    "output_names",
    "observation",
    "outputs",
    "world",
    "gymnasium",
)
INPUT_NAME = "observation"
EXPORT_EXTRA = "needs the 'export' extra: pip install -e '.[export]'"

# What torch.export.save writes for one program named "model", under the archive's root
# folder: the zip's own records, the graph as JSON, the weights and constants as raw bytes
# with a JSON config each, and the sample inputs as a weights-only pickle.
PT2_MEMBERS = frozenset(
    {
        "archive_format",
        "archive_version",
        "byteorder",
        ".data/version",
        ".data/serialization_id",
        "models/model.json",
        "data/weights/model_weights_config.json",
        "data/constants/model_constants_config.json",
        "data/sample_inputs/model.pt",
    }
)
PT2_RAW = {"data/weights/": re.compile(r"weight_\d+"), "data/constants/": re.compile(r"tensor_\d+")}
PT2_CONFIGS = {
    "data/weights/model_weights_config.json": "data/weights/",
    "data/constants/model_constants_config.json": "data/constants/",
}
PT2_SAMPLE_INPUTS = "data/sample_inputs/model.pt"
PT2_GRAPH = "models/model.json"
# The ATen operators a policy's graph may call: arithmetic, comparisons and shapes, none that
# touches a file or anything outside its tensors (aten.from_file maps a file, for one). A graph
# that needs another one fails the exporter's own check (it loads the file back), never a user.
GRAPH_OPS = frozenset(
    {
        *("linear", "addmm", "mm", "bmm", "matmul", "t", "transpose", "permute"),
        *("relu", "tanh", "sigmoid", "hardtanh", "leaky_relu", "elu", "gelu", "softplus"),
        *("add", "sub", "mul", "div", "neg", "abs", "exp", "log", "sqrt", "rsqrt", "pow"),
        *("clamp", "clamp_min", "clamp_max", "maximum", "minimum", "max", "min", "sum", "mean"),
        *("gt", "lt", "ge", "le", "eq", "ne", "logical_and", "logical_or", "logical_not"),
        *("where", "cat", "stack", "split", "split_with_sizes", "chunk", "slice", "select"),
        *("view", "reshape", "expand", "squeeze", "unsqueeze", "flatten", "alias", "clone"),
        *("detach", "_to_copy", "to", "full", "full_like", "zeros_like", "ones_like", "sym_size"),
    }
)
_OP_TARGET = re.compile(r"torch\.ops\.aten\.(\w+)\.(\w+)")
_PLAIN_TARGETS = frozenset({"_operator.getitem"})
# The names a symbolic size may use: sympy's constructors and relations, torch's own sympy
# functions, the assumptions of a Symbol, and symbols (s35); no dots, brackets, dunders.
_SYMPY_NAMES = frozenset(
    {
        *("Symbol", "Integer", "Rational", "Float", "Add", "Mul", "Pow", "Max", "Min", "Abs"),
        *("Eq", "Ne", "Lt", "Le", "Gt", "Ge", "And", "Or", "Not", "True", "False", "oo"),
        *("FloorDiv", "ModularIndexing", "Where", "PythonMod", "Mod", "CleanDiv", "CeilDiv"),
        *("CeilToInt", "FloorToInt", "LShift", "RShift", "PowByNatural", "FloatPow"),
        *("FloatTrueDiv", "IntTrueDiv", "IsNonOverlappingAndDenseIndicator", "TruncToFloat"),
        *("TruncToInt", "RoundToInt", "RoundDecimal", "ToFloat", "Identity"),
        *("positive", "negative", "nonnegative", "nonpositive", "integer", "real", "finite"),
    }
)
_SYMBOL = re.compile(r"[a-z]+\d+")
_EXPR_TOKEN = re.compile(
    r"\s+|(?P<name>[A-Za-z_]\w*)|(?P<number>\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)"
    r"|(?P<string>'[^']*')|\*\*|//|[-+*/%(),<>=!]=?"
)
_ONNX_DOMAINS = ("", "ai.onnx")


class ExportFileError(ValueError):
    """An exported file or contract that is refused: reading it could run code from it, or it
    is not what ``python -m mdac.export`` writes. The message names the file and the part."""


class ObservationWidthError(ValueError):
    """An observation whose width is not the one the exported policy was traced with."""


def contract_path(path: str | Path) -> Path:
    """The JSON beside an exported file: same stem, ``.json``."""
    return Path(path).with_suffix(".json")


def check_observation(shape: Sequence[int], contract: dict) -> None:
    """Refuse an observation that is not ``(B, width)``, naming the width the file expects.

    The graph itself refuses a wrong width as well: the pt2 module fails a guard
    (``observation.size()[1] == 25``) and onnxruntime reports invalid dimensions. Neither
    message says where the expected width comes from, so callers check first.
    """
    width = contract["observation"]["width"]
    if len(shape) != 2:
        raise ObservationWidthError(
            f"observation has shape {tuple(shape)}, the policy expects (B, {width}): "
            "a batch of observations (the JSON's observation layout)"
        )
    if shape[-1] != width:
        raise ObservationWidthError(
            f"observation has width {shape[-1]}, the policy expects {width} "
            "(the JSON's observation layout)"
        )


# -- the contract ----------------------------------------------------------------------------


def read_contract(path: str | Path) -> dict:
    """The checked contract beside the exported file ``path``."""
    json_path = contract_path(path)
    if not json_path.is_file():
        raise FileNotFoundError(
            f"no {json_path.name} beside {path}: the contract is written by python -m mdac.export"
        )
    try:
        contract = json.loads(json_path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise ExportFileError(f"{json_path} is not valid JSON ({err})") from None
    check_contract(contract, str(json_path))
    return contract


def check_contract(contract: Any, source: str) -> None:
    """Refuse a contract that is not the shape ``mdac.export`` writes, naming the key: each
    value a reader uses has its type, so none is compared or zipped as something else."""

    def need(ok: bool, key: str, want: str, got: Any) -> None:
        if not ok:
            raise ExportFileError(f"{source}: {key} must be {want}, got {got!r}")

    need(isinstance(contract, dict), "the contract", "a JSON object", type(contract).__name__)
    missing = [k for k in CONTRACT_KEYS if k not in contract]
    need(not missing, "the contract", "an export contract", f"no {missing}")
    version = contract["contract_version"]
    need(version == CONTRACT_VERSION, "contract_version", f"{CONTRACT_VERSION}", version)
    inputs = contract["input_names"]
    need(inputs == [INPUT_NAME], "input_names", f"[{INPUT_NAME!r}]", inputs)
    names = contract["output_names"]
    distinct = isinstance(names, list) and all(isinstance(n, str) for n in names)
    need(
        distinct and bool(names) and len(set(names)) == len(names),
        "output_names",
        "a non-empty list of distinct names",
        names,
    )
    outputs = contract["outputs"]
    need(
        isinstance(outputs, list) and all(isinstance(o, dict) for o in outputs),
        "outputs",
        "a list of objects",
        outputs,
    )
    listed = [o.get("name") for o in outputs]
    need(listed == names, "output_names", f"the names of outputs, {listed}", names)
    observation = contract["observation"]
    need(isinstance(observation, dict), "observation", "an object", observation)
    width = observation.get("width")
    need(_whole(width) and width >= 1, "observation.width", "a whole number >= 1", width)
    world = contract["world"]
    need(isinstance(world, dict), "world", "an object", world)
    for key, kind, want in (
        ("name", str, "a string"),
        ("digest", str, "a string"),
        ("settings", dict, "an object"),
    ):
        need(isinstance(world.get(key), kind), f"world.{key}", want, world.get(key))
    kinds = [k for k in ("layout", "levels") if isinstance(world.get(k), dict)]
    need(len(kinds) == 1, "world", "an object with one of layout and levels", sorted(world))
    gym = contract["gymnasium"]
    need(isinstance(gym, dict), "gymnasium", "an object", gym)
    kwargs = gym.get("kwargs")
    need(isinstance(kwargs, dict), "gymnasium.kwargs", "an object", kwargs)
    for key in ("speed_control", "target_in_obs"):
        value = kwargs.get(key)
        need(isinstance(value, bool), f"gymnasium.kwargs.{key}", "true or false", value)
    clock = kwargs.get("clock_in_obs", False)  # absent in contracts written before the clock
    need(isinstance(clock, bool), "gymnasium.kwargs.clock_in_obs", "true or false", clock)
    for key in ("speed_rate_min", "speed_rate_span"):
        value = gym.get(key)
        need(_number(value), f"gymnasium.{key}", "a number", value)


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


# -- the files -------------------------------------------------------------------------------


def read_bytes(path: str | Path) -> bytes:
    """The file's bytes, read once: what is checked is what is loaded."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path} is not a file")
    return path.read_bytes()


def load_pt2(data: bytes, contract: dict, source: str):
    """The checked ``.pt2`` bytes as a module: ``module(observation=x)`` returns the outputs
    (a tuple, or a bare tensor for one output)."""
    import torch

    check_pt2(data, contract, source)
    program = torch.export.load(io.BytesIO(data))
    outputs = len(program.graph_signature.user_outputs)
    if outputs != len(contract["output_names"]):
        raise ExportFileError(
            f"{source}: the contract's output_names lists {len(contract['output_names'])} "
            f"outputs, the file returns {outputs}"
        )
    return program.module()


def load_onnx(data: bytes, contract: dict, source: str):
    """The checked ``.onnx`` bytes as an onnxruntime session (CPU), made from the bytes."""
    try:
        import onnxruntime
    except ImportError as err:
        raise ImportError(f"running an .onnx file {EXPORT_EXTRA}") from err
    check_onnx(data, source)
    session = onnxruntime.InferenceSession(data, providers=["CPUExecutionProvider"])
    outputs = [o.name for o in session.get_outputs()]
    if outputs != contract["output_names"]:
        raise ExportFileError(
            f"{source}: the contract's output_names {contract['output_names']} are not the "
            f"file's outputs {outputs}"
        )
    inputs = session.get_inputs()
    if [i.name for i in inputs] != [INPUT_NAME] or inputs[0].shape[-1] != _width(contract):
        raise ExportFileError(
            f"{source}: the file's inputs {[(i.name, i.shape) for i in inputs]} are not the "
            f"contract's ({INPUT_NAME}, width {_width(contract)})"
        )
    return session


def _width(contract: dict) -> int:
    return contract["observation"]["width"]


def check_pt2(data: bytes, contract: dict, source: str) -> None:
    """Refuse a ``.pt2`` whose loading could run code (the module's docstring), naming the
    member: it must hold exactly what ``torch.export.save`` writes for a policy."""
    import torch

    def refuse(why: str) -> ExportFileError:
        return ExportFileError(f"{source} is refused: {why}")

    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
        infos = archive.infolist()
    except (zipfile.BadZipFile, OSError, ValueError) as err:
        raise refuse(f"not a zip archive, as a .pt2 is ({err})") from None
    names = [i.filename for i in infos]
    if not names or len(set(names)) != len(names):
        raise refuse("an empty archive, or one that holds a member twice")
    root = names[0].split("/", 1)[0]
    members: dict[str, str] = {}  # name under the root -> name in the zip
    for name in names:
        inner = name[len(root) + 1 :] if name.startswith(root + "/") else None
        raw = inner is not None and any(
            inner.startswith(folder) and pattern.fullmatch(inner[len(folder) :])
            for folder, pattern in PT2_RAW.items()
        )
        if inner is None or not (inner in PT2_MEMBERS or raw):
            raise refuse(
                f"member {name!r} is not one that torch.export.save writes for a policy "
                "(only the graph's JSON, raw weights and constants, their configs and the "
                "sample inputs are read)"
            )
        members[inner] = name
    missing = sorted({PT2_GRAPH, PT2_SAMPLE_INPUTS, *PT2_CONFIGS} - set(members))
    if missing:
        raise refuse(f"it has no {missing}")

    def read(inner: str) -> bytes:
        try:
            return archive.read(members[inner])
        except (zipfile.BadZipFile, zlib.error, OSError, EOFError, NotImplementedError) as err:
            raise refuse(f"member {members[inner]!r} cannot be read ({err})") from None

    def read_json(inner: str) -> Any:
        try:
            return json.loads(read(inner))
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise refuse(f"member {members[inner]!r} is not valid JSON ({err})") from None

    for inner, folder in PT2_CONFIGS.items():
        config = read_json(inner)
        entries = config.get("config") if isinstance(config, dict) else None
        if not isinstance(entries, dict):
            raise refuse(f"member {members[inner]!r} is not a payload config")
        for fqn, entry in entries.items():
            entry = entry if isinstance(entry, dict) else {}
            path_name, pattern = entry.get("path_name"), PT2_RAW[folder]
            if entry.get("use_pickle") is not False:
                raise refuse(
                    f"member {members[inner]!r} marks {fqn!r} as pickled (use_pickle): "
                    "torch.export.load would unpickle it with weights_only=False and run "
                    "whatever code it holds"
                )
            if not (isinstance(path_name, str) and pattern.fullmatch(path_name)):
                raise refuse(f"member {members[inner]!r}: {fqn!r} is not a raw tensor")
            if folder + path_name not in members:
                raise refuse(f"member {members[inner]!r}: {fqn!r} names a missing record")
    try:
        sample = torch.load(io.BytesIO(read(PT2_SAMPLE_INPUTS)), weights_only=True)
    except Exception as err:  # noqa: BLE001 (anything the weights-only reader refuses)
        lines = [line.strip() for line in str(err).splitlines() if line.strip()]
        first = next((line for line in lines if "GLOBAL" in line), lines[0] if lines else err)
        raise refuse(
            f"member {members[PT2_SAMPLE_INPUTS]!r} holds more than tensors: torch.export.load "
            f"would read it again with weights_only=False and run code from it ({first})"
        ) from None
    observation = _sample_observation(sample)
    if observation is None or tuple(observation.shape[1:]) != (_width(contract),):
        raise refuse(
            f"member {members[PT2_SAMPLE_INPUTS]!r} is not a batch of observations of the "
            f"contract's width {_width(contract)}"
        )
    graph = read_json(PT2_GRAPH)
    where = members[PT2_GRAPH]
    if not isinstance(graph, dict) or graph.get("guards_code", []) != []:
        raise refuse(f"member {where!r} has guards_code, which .module() would run as Python")
    for key, value in _items(graph):
        if key == "target" and not _allowed_target(value):
            raise refuse(
                f"member {where!r} calls {value!r}, which is not one of the operators a "
                "policy's graph may call (mdac.export.reading.GRAPH_OPS)"
            )
        if key == "expr_str" and not _plain_sympy(value):
            raise refuse(
                f"member {where!r} has the size {value!r}, which is not a plain sympy "
                "expression: sympy.sympify would evaluate it as Python"
            )
        if key in ("custom_obj_values", "sym_float_values") and value:
            raise refuse(f"member {where!r} has {key}, which a policy's graph has not")


def _sample_observation(sample: Any):
    """The observation of ``(args, kwargs)`` sample inputs, or None."""
    import torch

    if not (
        isinstance(sample, tuple)
        and len(sample) == 2
        and isinstance(sample[0], tuple)
        and isinstance(sample[1], dict)
    ):
        return None
    args, observation = sample[0], sample[1].get(INPUT_NAME)
    if args != () or not isinstance(observation, torch.Tensor) or observation.ndim != 2:
        return None
    return observation


def _items(value: Any) -> Iterator[tuple[str, Any]]:
    """Every (key, value) of a JSON document, at any depth."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield key, item
            yield from _items(item)
    elif isinstance(value, list):
        for item in value:
            yield from _items(item)


def _allowed_target(target: Any) -> bool:
    if not isinstance(target, str):
        return False
    match = _OP_TARGET.fullmatch(target)
    return target in _PLAIN_TARGETS or (match is not None and match.group(1) in GRAPH_OPS)


def _plain_sympy(expr: Any) -> bool:
    """Whether ``expr`` uses only sympy's constructors, numbers, symbols and operators: no
    attribute, subscript, string other than a symbol's name, or other Python name."""
    if not isinstance(expr, str):
        return False
    at = 0
    while at < len(expr):
        token = _EXPR_TOKEN.match(expr, at)
        if token is None or token.end() == at:
            return False
        name, string = token.group("name"), token.group("string")
        if name is not None and name not in _SYMPY_NAMES and not _SYMBOL.fullmatch(name):
            return False
        if string is not None and not _SYMBOL.fullmatch(string[1:-1]):
            return False
        at = token.end()
    return True


def check_onnx(data: bytes, source: str) -> None:
    """Refuse an ``.onnx`` model that holds external data (onnxruntime would read the file it
    names), an operator outside the standard domain, local functions or training graphs."""
    try:
        import onnx
    except ImportError as err:
        raise ImportError(f"checking an .onnx file before running it {EXPORT_EXTRA}") from err

    def refuse(why: str) -> ExportFileError:
        return ExportFileError(f"{source} is refused: {why}")

    try:
        model = onnx.load_model_from_string(data)
    except Exception as err:  # noqa: BLE001 (protobuf's DecodeError and its kin)
        raise refuse(f"not an ONNX model ({type(err).__name__}: {err})") from None
    domains = sorted({o.domain for o in model.opset_import} - set(_ONNX_DOMAINS))
    if domains:
        raise refuse(f"it imports operator domains {domains}; only the standard one is run")
    if len(model.functions) or len(model.training_info):
        raise refuse("it holds local functions or training graphs, which a policy's has not")
    for graph in _onnx_graphs(model.graph):
        for node in graph.node:
            if node.domain not in _ONNX_DOMAINS:
                raise refuse(f"node {node.name!r} is a {node.domain}::{node.op_type} operator")
        for tensor in _onnx_tensors(graph):
            if tensor.data_location == onnx.TensorProto.EXTERNAL or len(tensor.external_data):
                where = {e.key: e.value for e in tensor.external_data}.get("location")
                raise refuse(
                    f"tensor {tensor.name!r} is stored as external data ({where!r}): "
                    "the weights must be inside the file"
                )


def _onnx_graphs(graph) -> Iterator[Any]:
    """A graph and every subgraph of its nodes' attributes (If, Loop, Scan bodies)."""
    yield graph
    for node in graph.node:
        for attribute in node.attribute:
            for sub in (*([attribute.g] if attribute.HasField("g") else []), *attribute.graphs):
                yield from _onnx_graphs(sub)


def _onnx_tensors(graph) -> Iterator[Any]:
    """Every tensor one graph holds: initializers, sparse ones, and attribute constants."""
    yield from graph.initializer
    for sparse in graph.sparse_initializer:
        yield from (sparse.values, sparse.indices)
    for node in graph.node:
        for attribute in node.attribute:
            if attribute.HasField("t"):
                yield attribute.t
            yield from attribute.tensors
            sparse = [*([attribute.sparse_tensor] if attribute.HasField("sparse_tensor") else [])]
            for s in [*sparse, *attribute.sparse_tensors]:
                yield from (s.values, s.indices)
