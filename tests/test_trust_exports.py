"""Trust in exported files: a ``.pt2`` or ``.onnx`` and the JSON beside it are data. A file
crafted to run code when it is loaded is refused, naming the member, before anything of it
runs; an odd contract is refused by file and key; the recorded world is rebuilt without
writing a file and checked against its digest; a level-trained export drives its levels; an
export onto a full disk fails by name and keeps the earlier one (each case failed on f799024:
ran the file's code, wrote outside the temporary folder, crashed late or lost the export)."""

from __future__ import annotations

import importlib.util
import io
import json
import os
import re
import shutil
import tempfile
import zipfile
from collections.abc import Callable
from pathlib import Path

import pytest
import torch
from jobs import train_job

from mdac.export import load_exported
from mdac.export import main as export_main

REPO = Path(__file__).resolve().parents[1]
TINY = (
    "train.episodes=2",
    "network.hidden=[16]",
    "eval.interval=0",
    "checkpoint.interval=0",
    "method=mdac",
)
RUNS = {"maze": ("seed=7",), "levels": ("maze=corridor", "maze.levels=5")}
EXTRA = "needs the 'export' extra: pip install -e '.[export]'"


class RunsCode:
    """Unpickling this calls ``os.system``: what a crafted file could carry."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """``runs(name) -> run directory``, each trained once for the module."""
    root, done = tmp_path_factory.mktemp("trust_export_runs"), {}

    def get(name: str) -> Path:
        if name not in done:
            train_job(root / name, *TINY, *RUNS[name])
            done[name] = root / name
        return done[name]

    return get


@pytest.fixture(scope="module")
def exported(runs, tmp_path_factory):
    """``exported(name, fmt) -> file``, written once each by ``python -m mdac.export``."""
    root, done = tmp_path_factory.mktemp("trust_exported"), {}

    def get(name: str, fmt: str = "pt2") -> Path:
        if (name, fmt) not in done:
            out = root / f"{name}.{fmt}"
            export_main([str(runs(name)), "--format", fmt, "--out", str(out)])
            done[name, fmt] = out
        return done[name, fmt]

    return get


def drive_script():
    spec = importlib.util.spec_from_file_location(
        "drive_exported", REPO / "scripts" / "drive_exported.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def copy_export(path: Path, to: Path) -> Path:
    """The exported file and its JSON, copied to ``to`` (a path with the file's suffix)."""
    to.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy(path, to)
    shutil.copy(path.with_suffix(".json"), to.with_suffix(".json"))
    return to


# -- a .pt2 crafted to run code ----------------------------------------------------------------


def pickled(value) -> bytes:
    buffer = io.BytesIO()
    torch.save(value, buffer)
    return buffer.getvalue()


def sample_inputs(members: dict, marker: Path) -> None:
    """torch.export.load reads these again with weights_only=False when a weights-only read
    fails."""
    members["data/sample_inputs/model.pt"] = pickled(((RunsCode(marker),), {}))


def pickled_weight(members: dict, marker: Path) -> None:
    """A weight whose config entry says use_pickle is read with weights_only=False."""
    config = json.loads(members["data/weights/model_weights_config.json"])
    entry = next(iter(config["config"].values()))
    entry["use_pickle"] = True
    members["data/weights/model_weights_config.json"] = json.dumps(config).encode()
    members["data/weights/" + entry["path_name"]] = pickled(RunsCode(marker))


def graph_edit(edit: Callable[[dict, Path], None]):
    def change(members: dict, marker: Path) -> None:
        graph = json.loads(members["models/model.json"])
        edit(graph, marker)
        members["models/model.json"] = json.dumps(graph).encode()

    change.__name__ = edit.__name__
    return change


@graph_edit
def guards_code(graph: dict, marker: Path) -> None:
    """``.module()`` runs each guard as Python."""
    graph["guards_code"] = [f"__import__('os').system('touch {marker}') == 0"]


@graph_edit
def symbolic_size(graph: dict, marker: Path) -> None:
    """Each symbolic size goes through ``sympy.sympify``, which evaluates it."""
    sizes = graph["graph_module"]["graph"]["tensor_values"]["observation"]["sizes"]
    expr = sizes[0]["as_expr"]
    expr["expr_str"] += f" + 0*__import__('os').system('touch {marker}')"


@graph_edit
def file_operator(graph: dict, marker: Path) -> None:
    """``aten.from_file(shared=True)`` maps a file of the reader's, creating it."""
    values = graph["graph_module"]["graph"]["tensor_values"]
    meta = dict(next(iter(values.values())), sizes=[{"as_int": 4}], strides=[{"as_int": 1}])
    values["mapped"] = meta
    shared = {"as_bool": True}
    graph["graph_module"]["graph"]["nodes"].insert(
        0,
        {
            "target": "torch.ops.aten.from_file.default",
            "inputs": [
                {"name": "filename", "arg": {"as_string": str(marker)}, "kind": 1},
                {"name": "shared", "arg": shared, "kind": 1},
                {"name": "size", "arg": {"as_int": 4}, "kind": 1},
            ],
            "outputs": [{"as_tensor": {"name": "mapped"}}],
            "metadata": {},
        },
    )


# Each way in, and the member its refusal names.
PAYLOADS = {
    sample_inputs: "data/sample_inputs/model.pt",
    pickled_weight: "data/weights/model_weights_config.json",
    guards_code: "models/model.json",
    symbolic_size: "models/model.json",
    file_operator: "models/model.json",
}


def craft(path: Path, to: Path, change, marker: Path) -> Path:
    """A copy of the export ``path`` at ``to`` with its zip members changed."""
    with zipfile.ZipFile(path) as archive:
        names = archive.namelist()
        root = names[0].split("/")[0]
        members = {n[len(root) + 1 :]: archive.read(n) for n in names}
    change(members, marker)
    copy_export(path, to)
    with zipfile.ZipFile(to, "w", zipfile.ZIP_STORED) as archive:
        for name, data in members.items():
            archive.writestr(f"{root}/{name}", data)
    return to


@pytest.mark.parametrize("payload", list(PAYLOADS), ids=lambda p: p.__name__)
def test_a_pt2_crafted_to_run_code_is_refused_by_its_member_and_runs_nothing(
    exported, tmp_path, payload, capsys
):
    marker = tmp_path / "ran"
    path = craft(exported("maze"), tmp_path / "shared" / "policy.pt2", payload, marker)
    member = re.escape(PAYLOADS[payload])
    with pytest.raises(
        ValueError, match=rf"{re.escape(str(path))} is refused: member '\w+/{member}'"
    ):
        load_exported(path)
    assert not marker.exists()
    with pytest.raises(SystemExit):
        drive_script().main([str(path), "--episodes", "1"])
    assert f"{path} is refused" in capsys.readouterr().err
    assert not marker.exists()


def test_a_pt2_member_torch_export_save_does_not_write_is_refused(exported, tmp_path):
    """An AOTInductor library, an old-format pickle or anything else: not read at all."""
    for name in ("data/aotinductor/model/model.so", "data/weights/model.pt", "notes.txt"):
        path = craft(
            exported("maze"),
            tmp_path / "policy.pt2",
            lambda members, _, name=name: members.update({name: b"\x7fELF"}),
            tmp_path / "ran",
        )
        with pytest.raises(ValueError, match=rf"member '\w+/{re.escape(name)}' is not one"):
            load_exported(path)


def test_an_onnx_file_with_external_data_or_another_operator_domain_is_refused(exported, tmp_path):
    onnx = pytest.importorskip("onnx", reason=EXTRA)
    pytest.importorskip("onnxruntime", reason=EXTRA)
    pytest.importorskip("onnxscript", reason=EXTRA)
    source = exported("maze", "onnx")
    (tmp_path / "secret.bin").write_bytes(b"\0" * 4096)  # what external data would read
    for name, edit, message in (
        ("external", "external", r"stored as external data \('secret.bin'\)"),
        ("domain", "domain", r"is a com.example::Gemm operator"),
    ):
        model = onnx.load(source)
        if edit == "external":
            tensor = model.graph.initializer[0]
            tensor.ClearField("raw_data")
            tensor.data_location = onnx.TensorProto.EXTERNAL
            tensor.external_data.add(key="location", value="secret.bin")
        else:
            model.graph.node[0].domain = "com.example"
        path = copy_export(source, tmp_path / f"{name}.onnx")
        onnx.save(model, path)
        with pytest.raises(ValueError, match=rf"{re.escape(str(path))} is refused: .*{message}"):
            load_exported(path)


# -- the contract --------------------------------------------------------------------------


def _fewer_outputs(contract: dict) -> None:
    contract["output_names"] = contract["output_names"][:2]
    contract["outputs"] = contract["outputs"][:2]


ODD_CONTRACTS = {
    # consistent in itself, not with the file: the file returns 3 outputs
    "two_of_three_outputs": (_fewer_outputs, r"output_names lists 2 outputs, the file returns 3"),
    "width_as_text": (
        lambda c: c["observation"].update(width="25"),
        r"observation.width must be a whole number >= 1, got '25'",
    ),
    "a_list": (lambda c: [c], r"the contract must be a JSON object, got 'list'"),
    "not_json": (None, r"is not valid JSON \(Expecting"),
}


@pytest.mark.parametrize("case", list(ODD_CONTRACTS))
def test_an_odd_contract_is_refused_naming_the_file_and_the_key(exported, tmp_path, case, capsys):
    edit, message = ODD_CONTRACTS[case]
    path = copy_export(exported("maze"), tmp_path / "policy.pt2")
    json_path = path.with_suffix(".json")
    if edit is None:
        json_path.write_text('{"contract_version": 1, "output_names": ')
    else:
        contract = json.loads(json_path.read_text())
        json_path.write_text(json.dumps(edit(contract) or contract))
    where = re.escape(str(json_path if case != "two_of_three_outputs" else path))
    with pytest.raises(ValueError, match=rf"{where}.*{message}"):
        load_exported(path)
    with pytest.raises(SystemExit):
        drive_script().main([str(path), "--episodes", "1"])
    assert str(json_path.name) in capsys.readouterr().err


# -- the recorded world ----------------------------------------------------------------------


def test_the_recorded_world_is_rebuilt_without_a_file_and_checked_against_its_digest(
    exported, tmp_path, monkeypatch, capsys
):
    temporary = tmp_path / "tmp" / "deep"
    temporary.mkdir(parents=True)
    monkeypatch.setattr(tempfile, "tempdir", str(temporary))  # where a temp folder would go
    path = copy_export(exported("maze"), tmp_path / "policy.pt2")
    json_path = path.with_suffix(".json")
    contract = json.loads(json_path.read_text())
    contract["world"]["name"] = "../../../escaped"  # the name is not the world: same digest
    json_path.write_text(json.dumps(contract))
    drive = drive_script()
    result = drive.main([str(path), "--episodes", "1", "--json"])
    assert result["episodes"] == 1
    assert sorted(p.name for p in tmp_path.rglob("*_recorded.yaml")) == []
    capsys.readouterr()
    contract["world"]["layout"]["start"][0] += 5.0  # edited after the export
    json_path.write_text(json.dumps(contract))
    with pytest.raises(SystemExit):
        drive.main([str(path), "--episodes", "1"])
    assert f"its world.digest says {contract['world']['digest']}" in capsys.readouterr().err


def test_a_level_trained_export_drives_its_own_levels_and_a_maze_trained_one_drives_them_too(
    exported,
):
    drive = drive_script()
    path = exported("levels")
    contract = drive.load_contract(path)
    env = drive.make_env(contract)  # recorded: the run's level set
    assert env.unwrapped.levels.record()["digest"] == contract["world"]["digest"]
    for maze in ("recorded", "corridor"):
        result = drive.main([str(path), "--maze", maze, "--episodes", "2", "--json"])
        assert result["episodes"] == 2 and 0 <= result["success_rate"] <= 1
    # A policy trained on maze1 goes onto the family's levels with its own speed and meaning.
    result = drive.main([str(exported("maze")), "--maze", "corridor", "--episodes", "1", "--json"])
    assert result["episodes"] == 1


# -- writing the file -----------------------------------------------------------------------


@pytest.mark.parametrize("full", ["policy.pt2", "policy.json"])
def test_an_export_onto_a_full_disk_fails_by_name_and_keeps_the_earlier_export(
    runs, exported, tmp_path, full, capsys
):
    """The file and its JSON are replaced together or not at all, whichever write fails."""
    out = copy_export(exported("levels"), tmp_path / "policy.pt2")  # the earlier export
    before = out.read_bytes(), out.with_suffix(".json").read_bytes()
    (tmp_path / f"{full}.tmp").symlink_to("/dev/full")  # every write: ENOSPC
    with pytest.raises(SystemExit):
        export_main([str(runs("maze")), "--out", str(out)])
    written = tmp_path / full
    assert f"could not write {written} (No space left on device)" in capsys.readouterr().err
    assert (out.read_bytes(), out.with_suffix(".json").read_bytes()) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["policy.json", "policy.pt2"]
    assert load_exported(out).width == json.loads(before[1])["observation"]["width"]
