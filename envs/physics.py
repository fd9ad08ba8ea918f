"""The maze physics of MAZES.md, in one place: ray sensors, the swept-disk move, rewards.

Everything is batched tensor math over N robots, with no Python loop over robots, rays or
walls, so the same code steps 1 robot or 4096 and can be handed to ``torch.compile`` whole.
``MazeEnv`` (TorchRL) and ``MazeGymEnv`` (Gymnasium) both call ``MazePhysics`` and only
translate its tensors, so the two faces cannot drift apart.

State is one ``(N, 5)`` float tensor ``(x, y, theta, v, steps)``: a single tensor is cheap
to update in place and to mask on partial resets.
"""

from __future__ import annotations

import logging
import math
from typing import NamedTuple

import numpy as np
import torch
from torch import nn

from envs.layout import LayoutError, MazeLayout, geodesic_field, grid_node
from envs.robot import (
    DT,
    N_RAYS,
    RAY_FAN,
    RAY_RANGE,
    ROBOT_RADIUS,
    SPEED_RATE_MAX,
    SPEED_RATE_MIN,
    SPEED_RATE_SPAN,
)

log = logging.getLogger(__name__)

POSE_DIM = 4  # x, y, theta, v appended to the readings when pose is observed
TARGET_DIM = 3  # the target's bearing (cos, sin) and distance, when it is observed
CLOCK_DIM = 1  # the episode's elapsed steps / max_steps, when the clock is observed
X, Y, THETA, V, STEPS = range(5)
STATE_DIM = 5
PAD_AT = -1.0e4  # where per-robot worlds park their padding segments: far outside any world
TWO_PI = 2 * math.pi


def wrap_angle(theta: torch.Tensor) -> torch.Tensor:
    """Into [0, 2pi): float remainder of a tiny negative angle can round up to 2pi itself."""
    theta = torch.remainder(theta, TWO_PI)
    return torch.where(theta >= TWO_PI, theta - TWO_PI, theta)


class StepOutput(NamedTuple):
    """Per-robot results, each (N, k): shaped for the env's keys inside the (compiled) step,
    so the env does no per-key reshaping on the hot path."""

    state: torch.Tensor  # (N, 5)
    observation: torch.Tensor | None  # (N, obs_dim); None when the step was not observed
    pose: torch.Tensor  # (N, 3) x, y, theta
    speed: torch.Tensor  # (N, 1)
    reward: torch.Tensor  # (N, 1)
    terminated: torch.Tensor  # (N, 1) bool
    truncated: torch.Tensor  # (N, 1) bool
    done: torch.Tensor  # (N, 1) bool
    success: torch.Tensor  # (N, 1) bool
    collision: torch.Tensor  # (N, 1) bool
    actions_finite: torch.Tensor  # () bool: False if any steer or speed command was NaN/inf
    state_finite: torch.Tensor  # () bool: False if any robot's new pose or speed is NaN/inf
    progress: torch.Tensor | None  # (N, 1) geodesic progress of the step; None when not asked


class MazePhysics(nn.Module):
    """The world of one layout: walls as buffers, the step as ``forward``.

    Three measurements beyond MAZES.md, all off by default (the paper's robot has none):
    ``target_in_obs`` appends the target's bearing in the robot's frame, as (cos + 1) / 2
    and (sin + 1) / 2, and its straight-line distance / world size, to the observation (the
    target's centre; all in [0, 1]). ``clock_in_obs`` appends the episode's elapsed steps /
    ``max_steps`` (0 at the start, 1 on the step that truncates), last: without it the time
    limit is a part of the world the robot cannot see (Pardo et al. 2018, "Time Limits in
    Reinforcement Learning"). ``progress`` reports each step's progress along the
    free-space geodesic to the target, (g(p_t) - g(p_t+1)) / g(start), with g the geodesic
    distance (``geodesic_field``, looked up at the nearest 1-unit grid node): an episode
    that reaches the target sums to about 1, a collision step (the robot stays) to 0.
    """

    def __init__(
        self,
        layout: MazeLayout,
        dtype: torch.dtype = torch.float32,
        target_in_obs: bool = False,
        progress: bool = False,
        robots: int | None = None,
        max_segments: int | None = None,
        speeds: list[float] | None = None,
        clock_in_obs: bool = False,
    ):
        super().__init__()
        s = layout.settings
        self.v0 = float(s.v0)
        # v0 / the fastest speed, the pose observation's scale: a Python float (cast to
        # float32 by each operation), or a float32 tensor of the same values per robot.
        self.v_scale = SPEED_RATE_MAX * self.v0
        self.step_reward = float(s.step_reward)
        self.collision_reward = float(s.collision_reward)
        self.success_divisor = float(s.success_divisor)
        self.max_steps = int(s.max_steps)
        self.pose_in_obs = bool(s.pose_in_obs)
        self.max_turn = math.radians(s.max_turn_deg)  # per step, at |steer| = 1
        self.world_size = float(layout.world_size)
        self.target_in_obs, self.progress = bool(target_in_obs), bool(progress)
        self.obs_dim = N_RAYS + (POSE_DIM if self.pose_in_obs else 0)
        self.obs_dim += TARGET_DIM if self.target_in_obs else 0
        self.clock_in_obs = bool(clock_in_obs)
        self.obs_dim += CLOCK_DIM if self.clock_in_obs else 0
        self.dtype = dtype
        self.register_buffer(
            "ray_offsets", torch.linspace(-RAY_FAN, RAY_FAN, N_RAYS, dtype=torch.float64).to(dtype)
        )
        # One world for every robot, or (``robots``) a world per robot: then every buffer of
        # ``world_tensors`` gets a leading robot dimension, the walls padded to
        # ``max_segments`` (``place`` puts a layout in a robot's slot). The step's code is
        # the same for both: it broadcasts over the walls either way.
        self.per_robot = robots is not None
        self.max_segments = max_segments
        self.per_robot_speed = speeds is not None
        world = self.world_tensors(layout)
        for name, value in world.items():
            if self.per_robot:
                value = value.expand(robots, *value.shape).clone()
            self.register_buffer(name, value)
        if self.progress:
            self.grid_size = self.geodesic.shape[-2:]
        # A speed per robot (``speeds``, one per robot): v0 and the pose's scale become
        # (N,) tensors of the values a single-speed physics holds as floats, each computed
        # in double and rounded once, as a float is when it meets a float32 tensor; so
        # robot i steps bitwise as in a physics of its own speed (eager, on the CPU). The
        # start state and observation then are per robot too.
        if self.per_robot_speed:
            speeds = [float(v) for v in speeds]
            if robots is not None and len(speeds) != robots:
                raise ValueError(f"{len(speeds)} speeds for {robots} robots")
            del self.v0, self.v_scale  # plain attributes: buffers take their names
            self.register_buffer("v0", torch.tensor(speeds, dtype=dtype))
            self.register_buffer(
                "v_scale", torch.tensor([SPEED_RATE_MAX * v for v in speeds], dtype=dtype)
            )
            if not self.per_robot:
                self.start_state = self.start_state.expand(len(speeds), -1).clone()
                self.start_obs = self.start_obs.expand(len(speeds), -1).clone()
            self._start_own_speed(torch.arange(len(speeds)))

    def world_tensors(self, layout: MazeLayout) -> dict[str, torch.Tensor]:
        """The tensors of one layout's world: its walls (as segment starts and edges), its
        target, its start state and, with ``progress``, its geodesic field and grid origin.
        Per-robot worlds pad the walls to ``max_segments`` with zero-length segments far
        outside the world (a ray is parallel to them, a move never comes near them: they
        change no reading and no collision) and the field to the world's grid."""
        dtype, s = self.dtype, layout.settings
        theirs = (int(s.max_steps), math.radians(s.max_turn_deg), float(layout.world_size))
        theirs += (bool(s.pose_in_obs),)
        mine = (self.max_steps, self.max_turn, self.world_size, self.pose_in_obs)
        if not self.per_robot_speed:  # with a speed per robot, the robots' own replace v0
            theirs, mine = (float(s.v0), *theirs), (self.v0, *mine)
        if theirs != mine:
            raise LayoutError(
                f"{layout.source}: its settings differ from the other worlds' "
                "(one physics steps worlds of one set of settings)"
            )
        segs = torch.as_tensor(layout.segments, dtype=dtype)
        wall_a, wall_e = segs[:, :2].contiguous(), (segs[:, 2:] - segs[:, :2]).contiguous()
        if self.per_robot:
            pad = self.max_segments - len(segs)
            if pad < 0:
                raise LayoutError(
                    f"{layout.source}: {len(segs)} wall segments, more than the "
                    f"{self.max_segments} this physics holds per robot"
                )
            far = torch.full((pad, 2), PAD_AT, dtype=dtype)
            wall_a = torch.cat([wall_a, far])
            wall_e = torch.cat([wall_e, torch.zeros(pad, 2, dtype=dtype)])
        x, y, heading = layout.start
        tx0, ty0, tx1, ty1 = layout.target
        world = {
            "wall_a": wall_a,  # (S, 2) segment starts
            "wall_e": wall_e,  # (S, 2) edges
            "target": torch.as_tensor(layout.target, dtype=dtype),
            "start_state": torch.tensor(
                [x, y, math.radians(heading) % TWO_PI, s.v0, 0.0], dtype=dtype
            ),
            "target_centre": torch.tensor([(tx0 + tx1) / 2, (ty0 + ty1) / 2], dtype=dtype),
        }
        if self.progress:
            xs, ys, dist = geodesic_field(layout)
            dist = _fill_walled(dist)
            g_start = dist[grid_node(xs, ys, x, y)]
            if not (math.isfinite(g_start) and g_start > 0):  # the layout's checks exclude it
                raise LayoutError(
                    f"{layout.source}: the geodesic distance from the start to "
                    f"the target is {g_start}: progress is undefined"
                )
            dist = dist / g_start
            if self.per_robot:  # edge values repeated: clamping to the grid reads the same
                side = int(math.ceil(self.world_size)) + 4  # nodes of a 1-unit grid, +-1
                dist = np.pad(
                    dist, [(0, side - dist.shape[0]), (0, side - dist.shape[1])], mode="edge"
                )
            world["geodesic"] = torch.as_tensor(dist, dtype=dtype)
            # in the step's precision: the offset a position is measured from, once, not per step
            world["grid_origin"] = torch.tensor([xs[0], ys[0]], dtype=dtype)
        v_scale = SPEED_RATE_MAX * float(s.v0)  # the layout's (a speed per robot: see place)
        world["start_obs"] = self.observe(world["start_state"][None], world, v_scale)[0]
        return world

    def place(self, robots: list[int], worlds: list[dict[str, torch.Tensor]]) -> None:
        """Put ``worlds`` (``world_tensors`` of each) in the slots of ``robots``."""
        if not self.per_robot:
            raise RuntimeError("place() needs a physics made with robots=N")
        if not robots:
            return
        index = torch.as_tensor(robots, device=self.wall_a.device)
        for name in worlds[0]:
            buffer = getattr(self, name)
            rows = torch.stack([w[name] for w in worlds]).to(buffer.device)
            buffer.index_copy_(0, index, rows)
        if self.per_robot_speed:
            self._start_own_speed(index)

    def _start_own_speed(self, robots: torch.Tensor) -> None:
        """The start of ``robots`` at their own speeds: v0 in the state, and the
        observation of it (the pose's speed is measured against each robot's own v0)."""
        index = robots.to(self.start_state.device)
        self.start_state[index, V] = self.v0[index]
        world = {"wall_a": self.wall_a, "wall_e": self.wall_e, "target_centre": self.target_centre}
        if self.per_robot:  # each robot's own walls and target
            world = {k: v[index] for k, v in world.items()}
        self.start_obs[index] = self.observe(self.start_state[index], world, self.v_scale[index])

    def speed_from_command(self, u: torch.Tensor) -> torch.Tensor:
        """Speed command u in [-1, 1] -> rate 0.4 .. 1.4 of v0 (u = 0.2 keeps v0), each
        robot's own v0 with a speed per robot."""
        return self.v0 * (SPEED_RATE_MIN + 0.5 * SPEED_RATE_SPAN * (u.clamp(-1, 1) + 1))

    def readings(
        self, xy: torch.Tensor, theta: torch.Tensor, walls: tuple[torch.Tensor, ...] | None = None
    ) -> torch.Tensor:
        """Normalized ray distances (N, 25): first wall crossing, clipped to the range.
        ``walls``: (starts, edges) of another world than this physics' own."""
        wall_a, wall_e = walls if walls is not None else (self.wall_a, self.wall_e)
        angles = theta[:, None] + self.ray_offsets  # (N, R)
        dx, dy = torch.cos(angles)[..., None], torch.sin(angles)[..., None]  # (N, R, 1)
        # (1, S), or (N, 1, S) with a world per robot: broadcast over the rays either way.
        ex, ey = wall_e[..., 0].unsqueeze(-2), wall_e[..., 1].unsqueeze(-2)
        wx = (wall_a[..., 0] - xy[:, 0:1])[:, None, :]  # (N, 1, S): wall start - robot
        wy = (wall_a[..., 1] - xy[:, 1:2])[:, None, :]
        # Solve p + t d = a + s e:  t = (w x e) / (d x e),  s = (w x d) / (d x e).
        denom = dx * ey - dy * ex  # (N, R, S)
        t = (wx * ey - wy * ex) / denom
        s = (wx * dy - wy * dx) / denom
        hit = (denom != 0) & (t >= 0) & (s >= 0) & (s <= 1)
        dist = torch.where(hit, t, RAY_RANGE).amin(-1)
        return dist.clamp(max=RAY_RANGE) / RAY_RANGE

    def swept_clearance2(self, p0: torch.Tensor, p1: torch.Tensor) -> torch.Tensor:
        """Squared distance (N,) between each move p0 -> p1 and the nearest wall segment.

        Segment-to-segment distance: zero if they cross, else the least of the four
        endpoint-to-segment distances. Testing the whole swept segment, not p1 alone, is
        what rules out tunnelling through a wall at high speed.
        """
        a, e = self.wall_a, self.wall_e  # (S, 2), or (N, S, 2): broadcast with (N, 1, 2)
        m = p1 - p0  # (N, 2) the move
        p0_ = p0[:, None, :]  # (N, 1, 2)
        m_ = m[:, None, :]

        def point_to_segment2(q, origin, edge):  # all broadcast to (N, S, 2)
            t = ((q - origin) * edge).sum(-1) / (edge * edge).sum(-1).clamp_min(1e-12)
            closest = origin + t.clamp(0, 1)[..., None] * edge
            return ((q - closest) ** 2).sum(-1)

        d2 = torch.minimum(
            torch.minimum(point_to_segment2(p0_, a, e), point_to_segment2(p1[:, None, :], a, e)),
            torch.minimum(point_to_segment2(a, p0_, m_), point_to_segment2(a + e, p0_, m_)),
        )

        def cross(u, v):
            return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

        # Proper crossing: each segment's endpoints lie strictly on both sides of the other.
        o1, o2 = cross(e, p0_ - a), cross(e, p1[:, None, :] - a)
        o3, o4 = cross(m_, a - p0_), cross(m_, a + e - p0_)
        crossing = (o1 * o2 < 0) & (o3 * o4 < 0)
        return torch.where(crossing, 0.0, d2).amin(-1)

    def observe(
        self,
        state: torch.Tensor,
        world: dict[str, torch.Tensor] | None = None,
        v_scale: float | torch.Tensor | None = None,
    ):
        """The observation (N, obs_dim) of robots in ``state``, in this physics' worlds or
        in ``world`` (``world_tensors`` of one layout; ``v_scale``: the pose's speed scale
        of those robots, default this physics')."""
        v_scale = self.v_scale if v_scale is None else v_scale
        walls = None if world is None else (world["wall_a"], world["wall_e"])
        target_centre = self.target_centre if world is None else world["target_centre"]
        obs = self.readings(state[:, X:THETA], state[:, THETA], walls)
        if self.pose_in_obs:
            pose = torch.stack(
                [
                    state[:, X] / self.world_size,
                    state[:, Y] / self.world_size,
                    state[:, THETA] / TWO_PI,
                    state[:, V] / v_scale,
                ],
                dim=-1,
            )
            obs = torch.cat([obs, pose.clamp(0, 1)], dim=-1)
        if self.target_in_obs:
            to_target = target_centre - state[:, X:THETA]  # (N, 2)
            bearing = torch.atan2(to_target[:, 1], to_target[:, 0]) - state[:, THETA]
            distance = torch.linalg.vector_norm(to_target, dim=-1) / self.world_size
            target = torch.stack(
                [(torch.cos(bearing) + 1) / 2, (torch.sin(bearing) + 1) / 2, distance.clamp(0, 1)],
                dim=-1,
            )
            obs = torch.cat([obs, target], dim=-1)
        if self.clock_in_obs:
            obs = torch.cat([obs, (state[:, STEPS, None] / self.max_steps).clamp(0, 1)], dim=-1)
        return obs

    def geodesic_fraction(self, xy: torch.Tensor) -> torch.Tensor:
        """g(p) / g(start) at each position (N, 2), from the nearest grid node."""
        nx, ny = self.grid_size
        i = torch.round(xy[:, 0] - self.grid_origin[..., 0]).long().clamp(0, nx - 1)
        j = torch.round(xy[:, 1] - self.grid_origin[..., 1]).long().clamp(0, ny - 1)
        if self.per_robot:
            return self.geodesic[torch.arange(len(xy), device=xy.device), i, j]
        return self.geodesic[i, j]

    def forward(
        self,
        state: torch.Tensor,
        steer: torch.Tensor,
        speed_cmd: torch.Tensor | None = None,
        speed_on: torch.Tensor | None = None,
        observe: bool = True,
    ) -> StepOutput:
        """One step of MAZES.md "One step" for every robot.

        ``steer``, ``speed_cmd`` are (N,) in any range (clipped here); ``speed_on`` (N,) bool
        says where the speed command applies. With no speed command the speed is held.
        ``observe=False`` skips the ray readings (``observation`` is None): for searches
        that only need where the robots go, the readings are most of a step's cost.
        """
        x, y, theta, v, steps = state.unbind(-1)
        # Checked here, inside the (compiled) step, so validation costs one flag, not a pass.
        actions_finite = torch.isfinite(steer).all()
        if speed_cmd is not None:
            actions_finite = actions_finite & torch.isfinite(speed_cmd).all()
            new_v = self.speed_from_command(speed_cmd)
            v = new_v if speed_on is None else torch.where(speed_on, new_v, v)
        theta = wrap_angle(theta + steer.clamp(-1, 1) * self.max_turn)
        step = v * DT
        p0 = torch.stack([x, y], dim=-1)
        p1 = p0 + torch.stack([step * torch.cos(theta), step * torch.sin(theta)], dim=-1)
        collision = self.swept_clearance2(p0, p1) < ROBOT_RADIUS**2
        p = torch.where(collision[:, None], p0, p1)
        steps = steps + 1
        tx0, ty0, tx1, ty1 = self.target.unbind(-1)  # scalars, or (N,) per robot
        success = (
            ~collision & (p[:, 0] >= tx0) & (p[:, 0] <= tx1) & (p[:, 1] >= ty0) & (p[:, 1] <= ty1)
        )
        reward = torch.where(
            collision,
            self.collision_reward,
            torch.where(success, -steps / self.success_divisor, self.step_reward),
        )
        terminated = collision | success
        truncated = ~terminated & (steps >= self.max_steps)
        new_state = torch.stack([p[:, 0], p[:, 1], theta, v, steps], dim=-1)
        return StepOutput(
            state=new_state,
            observation=self.observe(new_state) if observe else None,
            pose=new_state[:, X : THETA + 1],
            speed=new_state[:, V : V + 1],
            reward=reward[:, None],
            terminated=terminated[:, None],
            truncated=truncated[:, None],
            done=(terminated | truncated)[:, None],
            success=success[:, None],
            collision=collision[:, None],
            actions_finite=actions_finite,
            state_finite=torch.isfinite(new_state).all(),
            progress=(self.geodesic_fraction(p0) - self.geodesic_fraction(p))[:, None]
            if self.progress
            else None,
        )


def _fill_walled(dist: np.ndarray) -> np.ndarray:
    """Walled nodes (inf) take the value of their nearest free node: a robot's centre near a
    wall can round to one of them."""
    from scipy import ndimage

    walled = ~np.isfinite(dist)
    _, (i, j) = ndimage.distance_transform_edt(walled, return_indices=True)
    return dist[i, j]
