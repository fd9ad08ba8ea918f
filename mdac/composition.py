"""Composing conf/ with Hydra: the schema and the resolvers conf/ uses, and the step from a
composed config to the typed ``RunConfig`` the rest of mdac takes.

The one module of mdac that knows Hydra. ``train.py`` calls ``register`` before
``hydra.main`` composes; ``compose`` gives code without a command line (tests, notebooks)
exactly what ``python train.py <overrides>`` composes.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from omegaconf import DictConfig, OmegaConf, open_dict
from omegaconf.errors import OmegaConfBaseException

from mdac.config import ConfigError, RunConfig, free_keys, omegaconf_message
from mdac.record.directory import HYDRA_CONFIG, HYDRA_HYDRA, HYDRA_OVERRIDES

CONF_DIR = Path(__file__).resolve().parent.parent / "conf"  # the Hydra config train.py reads
CONF_NAME = "config"  # its primary config, conf/config.yaml


def _variant_tag(worker: str, reward: str, target: bool) -> str:
    """ "" for the paper's modules, reward and observation, else e.g. "/td3-per_module-target",
    so a run with a switch on gets a directory of its own."""
    if (worker, reward, target) == ("ddpg", "shared", False):
        return ""
    return "/" + "-".join([worker, reward] + (["target"] if target else []))


# The keys the run directory's template names (conf/config.yaml: maze and its levels,
# method, variant, speed, seed) and the groups whose options set only such keys
# (conf/variant/, conf/arm/; an experiment preset names its sweep's folder itself).
NAMED_BY_PATH = (
    "maze",
    "maze.name",
    "maze.levels",
    "method",
    "worker",
    "worker.name",
    "reward",
    "reward.name",
    "obs.target",
    "speed",
    "seed",
    "seeds",
    "variant",
    "arm",
)
# A directory name stays readable and portable: these characters as typed, any other
# (a layout's path's '/', a list's brackets, quotes, spaces) becomes '_', and so does a
# name longer than OVERRIDES_MAX cut short; either way a digest of the overrides as typed
# follows, so two jobs still get two directories.
SAFE = re.compile(r"[^A-Za-z0-9._,=+-]")
OVERRIDES_MAX = 120


def dirname_excluded() -> list[str]:
    """The keys left out of ``hydra.job.override_dirname`` (conf/config.yaml sets Hydra's
    ``exclude_keys`` to this): those the template names, and those that do not change what a
    run is (``mdac.config.free_keys``: budgets, intervals, how it runs), so that a resume
    with a larger ``train.episodes`` finds the run it continues."""
    return sorted(set(NAMED_BY_PATH) | set(free_keys()))


def _overrides_tag(dirname: str) -> str:
    """ "" for a run with no override beyond those the path names, else its directory of
    its own, "/learner.gamma=0.99,network.activation=tanh" (Hydra's override_dirname:
    ``key=value`` as typed, sorted, comma-separated), made a safe file name."""
    if not dirname:
        return ""
    name = SAFE.sub("_", dirname)
    if name != dirname or len(name) > OVERRIDES_MAX:
        digest = hashlib.sha256(dirname.encode()).hexdigest()[:8]
        name = f"{name[: OVERRIDES_MAX - len(digest) - 1]}-{digest}"
    return "/" + name


# Hydra plugins that come with an extra of pyproject.toml, by the config Hydra looks them up
# as: a command that names one that is not installed is told which extra installs it (our
# own hydra/sweeper=optuna is always found; without Optuna it says so when made).
PLUGIN_EXTRAS = {
    "hydra/launcher/joblib": "sweeps",
    "hydra/launcher/submitit_local": "sweeps",
    "hydra/launcher/submitit_slurm": "sweeps",
    "hydra/launcher/ray": "ray",
}


def missing_plugin(config: str, options) -> str:
    """The one line for a config Hydra did not find (``hydra/launcher/joblib``, or a
    ``maze/maze9``), with the options it has and, for a plugin of an extra, how to install it."""
    group, _, option = config.rpartition("/")
    if group == "recipe_values":  # conf/config.yaml picks <recipe>_<method> itself
        methods = sorted(config_groups()["method"], key=len, reverse=True)  # double_ddpg first
        method = next((m for m in methods if option.endswith(f"_{m}")), "?")
        recipe = option.removesuffix(f"_{method}")
        return (
            f"recipe={recipe}: it has no values for method={method} (conf/{config}.yaml; "
            "scripts/make_recipe.py writes them from the method's search: docs/recipe.md)"
        )
    line = f"{group}={option}: not an option of {group}" + (
        f" ({', '.join(options)})" if options else ""
    )
    extra = PLUGIN_EXTRAS.get(config)
    if extra:
        line += f"; it comes with the {extra!r} extra: pip install -e '.[{extra}]'"
    return line


def config_groups() -> dict[str, list[str]]:
    """conf/'s groups and their options (``maze``: corridor, maze1, ...), as Hydra finds
    them, in the order of their names."""
    return {
        d.name: sorted(p.stem for p in d.glob("*.yaml"))
        for d in sorted(CONF_DIR.iterdir())
        if d.is_dir() and any(d.glob("*.yaml"))
    }


def default_options() -> dict[str, str]:
    """The option conf/config.yaml's defaults list takes of each group it names (``maze``:
    maze1); the other groups are added with a ``+`` (``+experiment=maze1_speeds``)."""
    import yaml

    defaults = yaml.safe_load((CONF_DIR / f"{CONF_NAME}.yaml").read_text())["defaults"]
    # an entry such as ``recipe_values@_global_: ${recipe}_${method}`` names its group before
    # the package (and after Hydra's ``optional``)
    group = lambda key: key.removeprefix("optional ").partition("@")[0]
    return {group(k): v for d in defaults if isinstance(d, dict) for k, v in d.items()}


def layout_name(layout: str | None, family: str | None = None) -> str:
    """A drawn maze's name from its layout (conf/maze/maze*.yaml's ``name``, unless the
    command sets ``maze.name``): a shipped layout's own (maze2), a layout file's stem
    (``my_maze`` for ``mazes/my_maze.yaml``; other characters than ``SAFE``'s made ``_``), so
    that a file names its run's directory, its progress bar and its report; a family's name
    where there is no layout."""
    if layout is None:
        return str(family)
    path = Path(str(layout))
    return SAFE.sub("_", path.stem) if path.suffix in (".yaml", ".yml") else str(layout)


RESOLVERS = {
    # v0_40 (the schema makes speed a float: 40.0), v0_default for the maze's own
    "speed_tag": lambda v: "default" if v is None else f"{v:g}",
    "first": lambda *v: next((x for x in v if x is not None), None),
    "variant_tag": _variant_tag,
    # seed3 for one seed; seeds0-15 for a seed-batched run of 16 (each in seeds0-15/seed<k>/)
    "seed_tag": lambda seed, n: f"seed{seed}" if n == 1 else f"seeds{seed}-{seed + n - 1}",
    # corridor_levels200, corridor_levelsinfinite: a level set's size names its runs' folder
    "levels_tag": lambda levels: "" if levels is None else f"_levels{levels}",
    "layout_name": layout_name,
    # learner.gamma=0.99 for a job that sets a key the rest of the path does not name
    "overrides_tag": _overrides_tag,
    # Hydra's override_dirname.exclude_keys, derived from the schema (not a second list)
    "dirname_excluded": dirname_excluded,
}


def register() -> None:
    """Store the schema as ``run_schema`` (conf/config.yaml's defaults list names it first)
    and the resolvers conf/ uses. Idempotent; ``train.py`` and ``compose`` call it."""
    from hydra.core.config_store import ConfigStore

    ConfigStore.instance().store(name="run_schema", node=RunConfig)
    for name, fn in RESOLVERS.items():
        OmegaConf.register_new_resolver(name, fn, replace=True)


def compose(*overrides: str) -> DictConfig:
    """What ``python train.py <overrides>`` composes from conf/ (Hydra's compose API), with
    its ``hydra`` node: the same groups, presets (``+experiment=...``) and type checks."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir

    register()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return hydra_compose(CONF_NAME, overrides=list(overrides), return_hydra_config=True)


def without_hydra(cfg: DictConfig) -> DictConfig:
    """The job's config as ``hydra.main`` hands it over (no ``hydra`` node), still typed."""
    if "hydra" not in cfg:
        return cfg
    cfg = cfg.copy()
    with open_dict(cfg):
        del cfg["hydra"]
    return cfg


def typed(cfg: DictConfig) -> RunConfig:
    """A composed config (without its ``hydra`` node) -> the typed, checked ``RunConfig``."""
    cfg = without_hydra(cfg)
    try:
        config: RunConfig = OmegaConf.to_object(cfg)
    except OmegaConfBaseException as err:
        raise ConfigError(omegaconf_message(err)) from None
    except ValueError as err:  # a section's own validation, e.g. the method's modules
        raise ConfigError(str(err)) from None
    return config.check()


def hydra_files(cfg: DictConfig, hydra_cfg: DictConfig | None) -> dict[str, str]:
    """Hydra's own record of a job (``.hydra/config.yaml``, ``hydra.yaml``,
    ``overrides.yaml``) as texts, for the run to write once its settings are accepted
    (conf/config.yaml stops Hydra writing them itself: ``hydra.output_subdir: null``)."""
    files = {HYDRA_CONFIG: OmegaConf.to_yaml(without_hydra(cfg))}
    if hydra_cfg is not None:
        files[HYDRA_HYDRA] = OmegaConf.to_yaml(OmegaConf.create({"hydra": hydra_cfg}))
        files[HYDRA_OVERRIDES] = OmegaConf.to_yaml(OmegaConf.create(list(hydra_cfg.overrides.task)))
    return files
