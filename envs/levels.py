"""Level sets: which generated levels a robot plays, split into train, test and validation
by seed.

As in Procgen, a level is a seed of a family (``envs.generation``): the training levels are
seeds [0, N) (or ``infinite``: a new seed nearly every episode, always below
``TEST_START``), the test levels a disjoint range [``TEST_START``, ``VALIDATION_START``), and
the validation levels, on which a search for a recipe measures its trials (so that no choice
made sees the test levels), the seeds from ``VALIDATION_START``. On each reset a robot draws
its next level (``LevelSet.draw``) from a counter-based hash of its *stream* and its episode
number, not from a generator's state: a robot's sequence of levels is the same whether it
trains alone or beside other seeds, and a resumed run continues it from the episode count
alone.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
from typing import Any

import torch

from envs.generation import FAMILIES, GENERATOR_VERSION, CorridorFamily
from envs.layout import LayoutError, MazeLayout, MazeSettings, check_step, layout_digest

TEST_START = 1_000_000  # test levels are seeds from here; training seeds stay below it
VALIDATION_START = 2_000_000  # validation levels are seeds from here; test seeds stay below it
# Where each split's seeds begin: a set lies inside one split (checked when it is made).
SPLIT_STARTS = {"train": 0, "test": TEST_START, "validation": VALIDATION_START}
MEASURED_SEGMENTS = 2000  # sets up to this size are padded to their own largest level
INFINITE = "infinite"
DRAWS = ("random", "fixed")  # random: hashed draws from the set; fixed: robot i plays level i
_PRIME = 2_147_483_647  # 2^31 - 1: the hash's products stay inside int64


@dataclasses.dataclass(frozen=True)
class LevelSet:
    """Seeds ``start .. start + count - 1`` of ``family`` (``count`` None: infinite), every
    level with the same world ``settings`` (the family's, or a run's overrides of them: the
    geometry is generated at the family's own v0, so the levels do not depend on the speed a
    run drives at)."""

    family: CorridorFamily
    count: int | None
    start: int = 0
    draw_mode: str = "random"
    settings: MazeSettings | None = None

    def __post_init__(self):
        count = self.count
        if count is not None and (
            isinstance(count, bool) or not isinstance(count, int) or count < 1
        ):
            raise LayoutError(
                f"levels={count!r}: expected a number of levels (an integer >= 1) or {INFINITE!r}"
            )
        if count is None and self.start != 0:
            raise LayoutError("an infinite level set is the training set (start 0)")
        if self.draw_mode not in DRAWS:
            raise LayoutError(f"draw_mode={self.draw_mode!r}: expected one of {DRAWS}")
        if self.start < 0:
            raise LayoutError(f"levels from seed {self.start}: seeds are >= 0")
        for below, above in (("training", "test"), ("test", "validation")):
            start = SPLIT_STARTS[above]
            if count is not None and self.start < start < self.start + count:
                raise LayoutError(
                    f"levels [{self.start}, {self.start + count}) straddle the "
                    f"{above} range's start {start}: {below} seeds stay below it"
                )
        if self.settings is None:
            object.__setattr__(self, "settings", MazeSettings(**self.family.settings))

    @classmethod
    def train(cls, family: CorridorFamily, levels: int | str, **kw) -> LevelSet:
        return cls(family, None if levels == INFINITE else levels, 0, **kw)

    @classmethod
    def test(cls, family: CorridorFamily, levels: int = 100, **kw) -> LevelSet:
        return cls(family, levels, TEST_START, **kw)

    @classmethod
    def validation(cls, family: CorridorFamily, levels: int = 100, **kw) -> LevelSet:
        """Levels neither trained on nor tested on: what a search measures its trials on."""
        return cls(family, levels, VALIDATION_START, **kw)

    @property
    def split(self) -> str:
        """Which split the set's seeds belong to: train, test or validation."""
        return next(s for s, start in reversed(SPLIT_STARTS.items()) if self.start >= start)

    @property
    def name(self) -> str:
        return self.family.name

    @property
    def world_size(self) -> float:
        return self.family.world_size

    @property
    def seeds(self) -> range:
        if self.count is None:
            raise LayoutError("an infinite level set has no list of seeds")
        return range(self.start, self.start + self.count)

    def replace(self, **changes) -> LevelSet:
        return dataclasses.replace(self, **changes)

    def with_overrides(
        self, speed: float | None = None, overrides_key: str = "overrides", **overrides
    ) -> LevelSet:
        """This set with its world settings overridden as ``resolve_layout`` overrides a
        layout's (``speed`` is v0); the levels' geometry stays the family's."""
        if speed is not None:
            overrides["v0"] = speed
        if not overrides:
            return self
        settings = self.settings.replace(what=overrides_key, **overrides)
        check_step(
            settings, self.world_size, "speed" if speed is not None else f"{overrides_key}.v0"
        )
        return dataclasses.replace(self, settings=settings)

    @functools.cached_property
    def _family_key(self) -> str:  # the family's parameters, as the level cache keys them
        return json.dumps(self.family.to_dict(), sort_keys=True)

    def layout(self, seed: int) -> MazeLayout:
        """Level ``seed`` with this set's settings (generated once per process)."""
        layout = _generated(self.family.name, self._family_key, int(seed))
        return dataclasses.replace(layout, settings=self.settings)

    @functools.cached_property
    def _max_segments(self) -> int:
        if self.count is not None and self.count <= MEASURED_SEGMENTS:
            return max(len(self.layout(seed).segments) for seed in self.seeds)
        return self.family.max_segments()

    def max_segments(self) -> int:
        """Wall segments of the set's largest level: what a per-robot world is padded to
        (a step's cost grows with it). A set of up to MEASURED_SEGMENTS levels, its own
        largest (all its levels are generated); a larger or infinite one, the largest the
        family can make (``CorridorFamily.max_segments``)."""
        return self._max_segments

    def contains(self, seed: int) -> bool:
        """Whether level ``seed`` belongs to this set."""
        if self.count is None:
            return 0 <= seed < TEST_START
        return self.start <= seed < self.start + self.count

    def size(self) -> int:
        """How many seeds the set holds (an infinite one: every training seed)."""
        return TEST_START if self.count is None else self.count

    def draw(self, streams: torch.Tensor, episodes: torch.Tensor) -> torch.Tensor:
        """The level seed of each robot's episode (int64 tensors of equal shape)."""
        if self.draw_mode == "fixed":
            return self.start + (streams % self.count if self.count else streams)
        x = streams.to(torch.int64) * 1_000_003 + episodes.to(torch.int64) * 7_919 + 12_345
        x = x % _PRIME
        for salt in (0x9E3779B1 % _PRIME, 0x85EBCA77 % _PRIME, 0xC2B2AE3D % _PRIME):
            x = (x * x + salt) % _PRIME  # x < 2^31: x * x < 2^62
            x = x ^ (x >> 13)
        return self.start + x % self.size()

    def record(self) -> dict[str, Any]:
        """What a run stores of its world: the family, the seeds, the settings, a digest."""
        record = {
            "name": self.name,
            "family": self.family.to_dict(),
            "levels": {"start": self.start, "count": self.count or INFINITE},
            "settings": dataclasses.asdict(self.settings),
            "world_size": self.world_size,
        }
        # The generator's version and the first levels' own digests stand for how levels are
        # made: a change to it changes the digest where the parameters are the same (the
        # version for what the first levels do not show; tests pin levels with and without
        # blocks, so a change is seen there and the version bumped). Version 1 is hashed as
        # runs recorded it before the version was written down: their digests stay valid.
        first_seeds = range(self.start, self.start + min(self.count or 4, 4))
        first = [layout_digest(self.layout(s)) for s in first_seeds]
        hashed = {**record, "first_levels": first}
        if GENERATOR_VERSION != 1:
            hashed["generator_version"] = GENERATOR_VERSION
        record["generator_version"] = GENERATOR_VERSION
        text = json.dumps(hashed, sort_keys=True)
        return {
            **record,
            "digest": hashlib.sha256(text.encode()).hexdigest()[:16],
            "source": f"{self.name} family",
        }

    @classmethod
    def from_record(cls, record: dict) -> LevelSet:
        family = FAMILIES[record["name"]]
        levels = record["levels"]
        count = None if levels["count"] == INFINITE else int(levels["count"])
        return cls(
            family.from_dict(record["family"]),
            count,
            int(levels["start"]),
            settings=MazeSettings(**record["settings"]),
        )


@functools.lru_cache(maxsize=4096)
def _generated(name: str, family_json: str, seed: int) -> MazeLayout:
    return FAMILIES[name].from_dict(json.loads(family_json)).generate(seed)


def is_level_set(world: Any) -> bool:
    return isinstance(world, LevelSet)


def seeds_text(levels: LevelSet) -> str:
    """The seeds of a set, as a range in words (for errors)."""
    return (
        f"[0, {TEST_START})"
        if levels.count is None
        else f"[{levels.start}, {levels.start + levels.count})"
    )
