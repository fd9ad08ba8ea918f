"""Export: the file acts exactly as the in-process greedy policy, with no mdac.

Tiny runs of every method, plus one with the extension switches, are trained once for the
module. Each is exported through ``python -m mdac.export`` (its ``main``) to pt2 and onnx.
The ONNX tests skip where the ``export`` extra is not installed.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from configs import config
from tensordict import TensorDict
from torchrl.envs.utils import ExplorationType, set_exploration_type

from envs.layout import layout_digest
from mdac.analysis.rollouts import load_run
from mdac.export import ObservationWidthError, load_exported
from mdac.export import main as export_main
from mdac.training import run_job
from mdac.training.greedy import greedy_episodes

REPO = Path(__file__).resolve().parents[1]
TINY = ("train.episodes=3", "network.hidden=[16]", "eval.interval=0", "checkpoint.interval=0")
RUNS = {
    "ddpg": ("method=ddpg",),
    "double_ddpg": ("method=double_ddpg",),
    # Seeds whose tiny policies open MDAC's gate on some observations and not on others,
    # and both open and close it during their greedy episode: the gate is really tested.
    "mdac": ("method=mdac", "seed=7"),
    # The paper's future work, all switched on (the target observed, rewards per module).
    "mdac_extensions": (
        "method=mdac",
        "seed=4",
        "worker=td3",
        "reward=per_module",
        "obs.target=true",
    ),
    # The time limit seen: the clock is the observation's last entry.
    "mdac_clock": ("method=mdac", "seed=7", "obs.clock=true", "learner.time_limit=terminal"),
    # The reference update path keeps noise modules inside the policy: they must not export.
    "mdac_reference": ("method=mdac", "seed=7", "train.stacked=false"),
}
ALL = list(RUNS)
FORMATS = ["pt2", "onnx"]
OBSERVATIONS = 1000
ATOL = 1e-5
EXTRA = "needs the 'export' extra: pip install -e '.[export]'"


def needs_runtime(fmt: str) -> None:
    if fmt == "onnx":
        pytest.importorskip("onnxruntime", reason=EXTRA)
        pytest.importorskip("onnxscript", reason=EXTRA)


def overrides(name: str) -> tuple[str, ...]:
    switches = RUNS[name]
    if "worker=td3" not in switches:
        return (*switches, *TINY)
    # conf/worker/td3.yaml and conf/reward/per_module.yaml as the schema's keys (``config``
    # composes no Hydra groups).
    rest = [s for s in switches if s not in ("worker=td3", "reward=per_module")]
    return (
        *rest,
        *TINY,
        "worker.name=td3",
        "worker.twin_critics=true",
        "worker.policy_noise=0.2",
        "worker.policy_delay=2",
        "reward.name=per_module",
        "reward.progress.speed=1.0",
    )


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Each run trained once, lazily: ``runs(name) -> run directory``."""
    root, done = tmp_path_factory.mktemp("export_runs"), {}

    def get(name: str) -> Path:
        if name not in done:
            run_dir = root / name
            run_job(config(*overrides(name)), run_dir)
            done[name] = run_dir
        return done[name]

    return get


@pytest.fixture(scope="module")
def exported(runs, tmp_path_factory):
    """``exported(name, fmt) -> file``, written by the command's own main, once each."""
    root, done = tmp_path_factory.mktemp("exported"), {}

    def get(name: str, fmt: str) -> Path:
        needs_runtime(fmt)
        if (name, fmt) not in done:
            out = root / f"{name}.{fmt}"
            export_main([str(runs(name)), "--format", fmt, "--out", str(out)])
            done[name, fmt] = out
        return done[name, fmt]

    return get


def greedy_actions(run_dir: Path, obs: torch.Tensor) -> TensorDict:
    _, policy, _, _ = load_run(run_dir, device="cpu")
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        return policy(TensorDict(observation=obs, batch_size=obs.shape[:1]))


def drive_script():
    spec = importlib.util.spec_from_file_location(
        "drive_exported", REPO / "scripts" / "drive_exported.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("name", ALL)
def test_file_actions_equal_the_in_process_greedy_policy_on_1000_observations(
    runs, exported, name, fmt
):
    policy = load_exported(exported(name, fmt))
    _, _, env, _ = load_run(runs(name), device="cpu")
    assert policy.output_names == list(env.action_spec.keys())  # exactly the env's keys
    obs = torch.rand(OBSERVATIONS, policy.width, generator=torch.Generator().manual_seed(0))
    want, got = greedy_actions(runs(name), obs), policy(obs)
    for key in policy.output_names:
        assert got[key].shape == (OBSERVATIONS, 1)
        if key == "speed_on":
            assert got[key].dtype == torch.bool
            assert torch.equal(got[key], want[key])
            if name.startswith("mdac"):
                assert 0 < int(got[key].sum()) < OBSERVATIONS  # the gate decides here
        else:
            assert got[key].dtype == torch.float32
            torch.testing.assert_close(got[key], want[key], atol=ATOL, rtol=0)
            assert got[key].abs().max() <= 1


def as_td_policy(policy):
    """The file as a TensorDict policy, for ``greedy_episodes``."""

    def act(td):
        td.update(policy(td["observation"]))
        return td

    return act


def assert_same_episode(got: dict, want: dict, atol: float) -> None:
    assert (got["success"], got["steps"]) == (want["success"], want["steps"])
    np.testing.assert_allclose(got["poses"][:, :3], want["poses"][:, :3], atol=atol, rtol=0)
    np.testing.assert_allclose(got["speeds"], want["speeds"], atol=atol, rtol=0)


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("name", ["ddpg", "double_ddpg", "mdac", "mdac_extensions"])
def test_a_greedy_episode_driven_by_the_file_equals_the_in_process_one_step_by_step(
    runs, exported, name, fmt
):
    policy = load_exported(exported(name, fmt))
    _, greedy, env, _ = load_run(runs(name), device="cpu")
    (want,) = greedy_episodes(greedy, env)
    (got,) = greedy_episodes(as_td_policy(policy), env)
    assert_same_episode(got, want, atol=1e-4)


@pytest.mark.parametrize("name", ["ddpg", "double_ddpg", "mdac", "mdac_extensions"])
def test_the_drive_script_repeats_the_in_process_episode_in_gymnasium(runs, exported, name):
    """Gymnasium has no speed_on: where MDAC's gate is closed the script sends the command
    that holds the speed, exact up to float32 rounding of the speed."""
    drive = drive_script()
    path = exported(name, "pt2")
    contract = drive.load_contract(path)
    env = drive.make_env(contract, "recorded")
    (got,) = drive.drive(drive.load_policy(path, contract), env, contract, episodes=1)
    _, greedy, torchrl_env, _ = load_run(runs(name), device="cpu")
    (want,) = greedy_episodes(greedy, torchrl_env)
    assert_same_episode(got, want, atol=1e-3)
    if name.startswith("mdac"):  # the gate opened and closed: the held speed is exercised
        assert set(got["speed_on"]) == {True, False}
    # The shipped maze under its name, with the run's settings, is the same world here.
    (again,) = drive.drive(
        drive.load_policy(path, contract), drive.make_env(contract, "maze1"), contract, episodes=1
    )
    assert_same_episode(again, got, atol=0)


@pytest.mark.parametrize("fmt", FORMATS)
def test_a_batch_of_1_and_a_batch_of_64_both_work_in_the_raw_file(exported, fmt):
    path = exported("mdac", fmt)
    width = json.loads(path.with_suffix(".json").read_text())["observation"]["width"]
    obs = np.random.default_rng(0).random((64, width), dtype=np.float32)
    if fmt == "pt2":
        module = torch.export.load(str(path)).module()
        run = lambda x: [o.numpy() for o in module(observation=torch.from_numpy(x))]  # noqa: E731
    else:
        import onnxruntime

        session = onnxruntime.InferenceSession(str(path), providers=["CPUExecutionProvider"])
        run = lambda x: session.run(None, {"observation": x})  # noqa: E731
    one, many = run(obs[:1]), run(obs)
    assert [o.shape for o in one] == [(1, 1)] * 3 and [o.shape for o in many] == [(64, 1)] * 3
    for a, b in zip(one, many, strict=True):
        np.testing.assert_allclose(a, b[:1], atol=ATOL)


@pytest.mark.parametrize("fmt", FORMATS)
def test_a_wrong_observation_width_is_refused_naming_the_expected_width(exported, fmt):
    path = exported("mdac", fmt)
    with pytest.raises(ObservationWidthError, match="width 27, the policy expects 25"):
        load_exported(path)(torch.zeros(3, 27))
    with pytest.raises(ObservationWidthError, match="the policy expects \\(B, 25\\)"):
        load_exported(path)(torch.zeros(25))
    drive = drive_script()
    run = drive.load_policy(path, drive.load_contract(path))
    with pytest.raises(ValueError, match="width 27, the policy expects 25"):
        run(np.zeros((1, 27), np.float32))
    # The graph itself refuses it too, in its runtime's words (which name the width).
    with pytest.raises(Exception, match="25"):
        if fmt == "pt2":
            torch.export.load(str(path)).module()(observation=torch.zeros(3, 27))
        else:
            import onnxruntime

            onnxruntime.InferenceSession(str(path)).run(
                None, {"observation": np.zeros((3, 27), np.float32)}
            )


def test_the_json_records_layout_actions_world_and_code(runs, exported):
    path = exported("mdac_extensions", "pt2")
    contract = json.loads(path.with_suffix(".json").read_text())
    _, _, env, _ = load_run(runs("mdac_extensions"), device="cpu")
    record = torch.load(runs("mdac_extensions") / "checkpoint.pt", weights_only=False)
    assert contract["method"] == "mdac"
    assert contract["output_names"] == ["steer", "speed_cmd", "speed_on"]
    parts = {p["name"]: (p["start"], p["stop"]) for p in contract["observation"]["parts"]}
    assert parts == {"rays": (0, 25), "target": (25, 28)}  # obs.target=true, maze1: no pose
    assert contract["observation"]["width"] == 28 == env.observation_spec["observation"].shape[-1]
    assert contract["world"]["digest"] == layout_digest(env.layout) == record["world"]["digest"]
    assert contract["run"]["code"] == record["code"]
    assert contract["world"]["settings"]["v0"] == env.layout.settings.v0
    assert [o["range"] for o in contract["outputs"]] == [[-1, 1], [-1, 1], [False, True]]
    assert contract["gymnasium"]["kwargs"]["target_in_obs"] is True


def test_a_policy_that_sees_the_clock_exports_it_as_the_last_entry_and_drives_alike(runs, exported):
    drive = drive_script()
    path = exported("mdac_clock", "pt2")
    contract = drive.load_contract(path)
    parts = {p["name"]: (p["start"], p["stop"]) for p in contract["observation"]["parts"]}
    assert parts == {"rays": (0, 25), "clock": (25, 26)}
    assert contract["gymnasium"]["kwargs"]["clock_in_obs"] is True
    assert contract["world"]["clock_in_obs"] is True
    (got,) = drive.drive(
        drive.load_policy(path, contract), drive.make_env(contract, "recorded"), contract, 1
    )
    _, greedy, torchrl_env, _ = load_run(runs("mdac_clock"), device="cpu")
    (want,) = greedy_episodes(greedy, torchrl_env)
    assert_same_episode(got, want, atol=1e-3)


def test_ddpg_exports_steer_only_and_double_ddpg_keeps_its_gate_open(exported):
    ddpg = load_exported(exported("ddpg", "pt2"))
    assert ddpg.output_names == ["steer"]
    double = load_exported(exported("double_ddpg", "pt2"))
    assert bool(double(torch.rand(64, double.width))["speed_on"].all())


def test_one_seed_of_a_seed_batched_run_exports_that_seed(tmp_path):
    run_dir = tmp_path / "batched"
    run_job(config("method=ddpg", "seeds=2", *TINY), run_dir)
    out = tmp_path / "seed1.pt2"
    export_main([str(run_dir / "seed1"), "--out", str(out)])
    obs = torch.rand(100, 25, generator=torch.Generator().manual_seed(0))
    got = load_exported(out)(obs)["steer"]
    torch.testing.assert_close(
        got, greedy_actions(run_dir / "seed1", obs)["steer"], atol=ATOL, rtol=0
    )
    assert not torch.allclose(got, greedy_actions(run_dir / "seed0", obs)["steer"])
    assert json.loads(out.with_suffix(".json").read_text())["run"]["seed"] == 1


def test_the_drive_command_prints_json_and_imports_nothing_of_mdac(exported):
    path = exported("mdac", "onnx")
    code = (
        "import json, runpy, sys\n"
        f"sys.argv = ['drive', {str(path)!r}, '--maze', 'maze1', '--episodes', '2', '--json']\n"
        "runpy.run_path('scripts/drive_exported.py', run_name='__main__')\n"
        "print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] == 'mdac')))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0, out.stderr[-2000:]
    *report, imported = out.stdout.strip().splitlines()
    result = json.loads("\n".join(report))
    assert json.loads(imported) == []
    assert set(result) >= {"success_rate", "mean_steps", "mean_speed"}
    assert result["episodes"] == 2 and 0 <= result["success_rate"] <= 1
