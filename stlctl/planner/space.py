"""The planning space of §3.2: free space, robot limits and RRT parameters, as plain values.

A :class:`PlanningSpace` is built from the values the planner needs (free-space geometry,
regions, workspace, robot, planner options, margin, tau), not from a whole mission;
:func:`planning_space` is the convenience constructor for a :class:`~stlctl.mission.Mission`.
R(phi) of the sub-tasks is computed once per solve into a :class:`RegionTable`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import cached_property
from types import MappingProxyType

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from stlctl.geometry import Shape, grown_union, shrink_polygon
from stlctl.mission import Mission, PlannerOptions, Robot
from stlctl.planner.reserve import SpaceTimeIndex
from stlctl.regions import (
    GapSampler,
    PlanRegion,
    PointSampler,
    gap_clearance,
    gap_free,
    plan_region,
    region_of,
)
from stlctl.stl.ast import Formula, format_formula
from stlctl.stl.fragment import SubTask

EXTRA_CLEARANCE = 0.02  # m, planner obstacles are grown a little more than the corridor's
START_EXIT = 0.05
"""m: a start closer to an obstacle than the planner's clearance gets a way out, the disc
around it that reaches this far into the free space (:func:`start_exit`)."""
SLOW_TURN_RATE = 1.0
"""rad/s: a robot whose ω_max is below this and that cannot reverse at the planner's speed
cap turns in place before every edge of a plan (:attr:`PlanningSpace.steer_turns`).  Faster
turners follow plain corners while driving: a TurtleBot (1.5 rad/s, reversing at 0.26 m/s),
and forward-only random missions at 1.2-1.9 rad/s, which turn-in-place timing left without a
plan in their windows (4 of 84); at 0.4-0.66 rad/s IPOPT could not follow plain plans."""
SHARP_CORNER = 2.0
"""rad: a robot that cannot reverse (``v_min >= 0``) but turns at :data:`SLOW_TURN_RATE` or
faster rounds plain corners while driving, but not a corner sharper than this (a U-turn):
its tree paths hold before each such corner as long as turning there at ω_max takes
(:attr:`PlanningSpace.sharp_turns`).  Wide random seeds 216 and 280 (forward-only, 1.99 and
1.44 rad/s) had U-turns of 2.7-3.1 rad driven at the cap without a stop, and IPOPT called
their first plans infeasible (7.5 and 5.6 s CPU)."""
SLOW_TURN_REVERSING = 0.7
"""rad/s: a robot whose ω_max is below this turns in place before every edge even when it
reverses at the cap (the turn then to the nearer of the edge's two ways).  Reversing halves a
corner at most, and at 0.4-0.6 rad/s a 90-degree corner still takes 1.3-2 s: the trees'
edges, driven at the cap, left no time for it and IPOPT called the plans infeasible (wide
random seed 223, omega_max 0.528 rad/s, v in [-1.74, 1.74]: 4 of 4 plans, where a plan
turned at its corners solves at once; seed 95, 0.408 rad/s: 3 plans to 2)."""


@dataclass(frozen=True, eq=False)
class MovingDisc:
    """A moving obstacle (another robot's timed plan, teams): positions ``(N, 2)`` at steps
    ``0..N-1`` (after the last step it stays there) and the distance ``radius`` this robot's
    centre must keep from them, at and between steps."""

    positions: np.ndarray
    radius: float


@dataclass(frozen=True, eq=False)
class PlanningSpace:
    """Everything the sampler needs, built once per solve (frozen; ``replace`` for a new cap).

    ``free``: workspace eroded by radius + margin + clearance, minus obstacles grown as much
    (prepared); ``reach_free`` the same without the planner's extra clearance, the space the
    optimiser may use (for the quick infeasibility tests).  ``v_cap`` is the speed an edge may
    use; ``speed_margin * v_max`` is the cap the options ask for.
    """

    tau: float
    v_cap: float
    v_max: float
    speed_margin: float
    step: float  # Δh (m)
    dk: int  # δt in steps
    goal_bias: float
    tree_budget: int
    attempts: int
    backtracks: int
    free: BaseGeometry
    reach_free: BaseGeometry
    free_sampler: PointSampler
    margin: float
    workspace: BaseGeometry
    regions: Mapping[str, Shape]
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius: float = 0.0
    omega_max: float = 1.0
    reverse: bool = True  # the robot may drive backwards (v_min < 0)
    v_reverse: float = math.inf  # -v_min, the fastest it reverses
    others: tuple[MovingDisc, ...] = ()  # other robots' timed plans (teams), empty for one
    turn_time: bool = False  # re-timed edges leave time to turn at corners (re-plans)
    turn_radius: float = 0.0  # m, a car's minimum turning radius; 0: turns in place
    stage: float = 0.0  # m, a team robot waits up to this far outside its next target; 0: inside

    @property
    def nominal_cap(self) -> float:
        """``speed_margin * v_max``: the cap before re-plans slowed it or the planner raised it."""
        return self.speed_margin * self.v_max

    @property
    def start_xy(self) -> np.ndarray:
        return np.array(self.start[:2], dtype=float)

    def start_reach(self, p_from: np.ndarray, direction: np.ndarray, k_to: int) -> float:
        """Longest edge from the start position towards ``direction`` that still leaves time to
        turn from the start heading (|Δθ| / ω_max, half-turns saved by reversing); ``inf`` for
        edges that do not leave the start position."""
        if p_from[0] != self.start[0] or p_from[1] != self.start[1]:
            return math.inf
        norm = math.hypot(direction[0], direction[1])
        if norm == 0.0:
            return math.inf
        ang = abs(math.atan2(direction[1], direction[0]) - self.start[2]) % (2 * math.pi)
        ang = min(ang, 2 * math.pi - ang)
        if self.reverse:
            ang = min(ang, math.pi - ang)
        return self.v_cap * (k_to * self.tau - ang / self.omega_max)

    def edge_free(self, p0: np.ndarray, p1: np.ndarray) -> bool:
        if p0[0] == p1[0] and p0[1] == p1[1]:
            return bool(shapely.intersects_xy(self.free, p0[0], p0[1]))
        return bool(shapely.covers(self.free, shapely.linestrings([p0, p1])))

    def clear_of_others(self, p0: np.ndarray, k0: int, p1: np.ndarray, k1: int) -> bool:
        """Whether the edge ``(p0, k0) -> (p1, k1)`` (linear at tau, a hold when ``p0 == p1``)
        keeps ``radius`` from every moving disc at the grid steps in ``[k0, k1]`` and between
        them (closest approach of two linearly moving points per step), through the
        space-time index of the discs (:mod:`stlctl.planner.reserve`)."""
        if not self.others:
            return True
        return self._others_index.clear(p0, k0, p1, k1)

    def can_leave(self, p: np.ndarray, k: int) -> bool:
        """Whether a robot at ``p`` at step ``k`` can keep clear of the moving discs for a few
        steps (:meth:`~stlctl.planner.reserve.SpaceTimeIndex.escapes`); always for none."""
        if not self.others:
            return True
        return self._others_index.escapes(p, k, self.v_cap * self.tau)

    @cached_property
    def _others_index(self) -> SpaceTimeIndex:
        """The discs of ``others`` indexed by time slice (built on first use)."""
        return SpaceTimeIndex([d.positions for d in self.others], [d.radius for d in self.others])

    def plan_region(self, phi: Formula) -> PlanRegion:
        """R(phi) for the planner (exact, shrunk by the margin, sampled inside ``free``)."""
        exact = region_of(phi, dict(self.regions), self.workspace)
        return plan_region(format_formula(phi), exact, self.margin, self.free)

    def with_cap(self, v_cap: float, turn_time: bool | None = None) -> PlanningSpace:
        from dataclasses import replace

        turn = self.turn_time if turn_time is None else turn_time
        return replace(self, v_cap=v_cap, turn_time=turn)

    def turn_steps(self, came_from: np.ndarray | None, p0: np.ndarray, p1: np.ndarray) -> int:
        """Steps to turn in place at ``p0`` from the heading of ``came_from -> p0`` to that of
        ``p0 -> p1`` at ω_max (reversing may be slower than the edge); from the start heading
        at the start position when nothing came before; 0 without ``turn_time``."""
        if came_from is None:
            if p0[0] == self.start[0] and p0[1] == self.start[1]:
                return self.corner_steps(self.start[2], np.asarray(p1) - np.asarray(p0))
            return 0
        a = np.asarray(p0) - np.asarray(came_from)
        if not a.any():
            return 0
        return self.corner_steps(math.atan2(a[1], a[0]), np.asarray(p1) - np.asarray(p0))

    def corner_steps(self, heading: float, direction: np.ndarray) -> int:
        """Steps to turn in place from ``heading`` to ``direction`` at ω_max (the whole angle
        where reversing is slower than the cap; a robot that reverses at the cap turns to the
        nearer of the two ways along the edge, as from the start, :meth:`start_reach`); 0
        without ``turn_time``, for an unknown heading (NaN) or a zero ``direction``."""
        if not self.turn_time or math.isnan(heading) or not (direction[0] or direction[1]):
            return 0
        ang = abs(math.remainder(math.atan2(direction[1], direction[0]) - heading, 2 * math.pi))
        if self.reverse and self.v_reverse >= self.v_cap:
            ang = min(ang, math.pi - ang)
        return math.ceil(ang / (self.omega_max * self.tau) - 1e-9)

    @property
    def steer_turns(self) -> bool:
        """Whether every RRT edge leaves time to turn in place at its start, from the heading
        the robot arrives with (the start heading at the root): a robot slow to turn
        (:data:`SLOW_TURN_RATE`) that cannot reverse at the cap (or at all) must turn towards
        every edge, and a plan whose edges do not leave that time is one IPOPT cannot follow.
        So does any robot that turns in place slower than :data:`SLOW_TURN_REVERSING`, reversing
        or not.
        Only with ``turn_time``."""
        if not self.turn_time:
            return False
        if self.omega_max < SLOW_TURN_REVERSING and self.turn_radius <= 0.0:
            return True
        return self.omega_max < SLOW_TURN_RATE and self.v_reverse < self.v_cap

    @property
    def sharp_turns(self) -> bool:
        """Whether tree paths hold before corners sharper than :data:`SHARP_CORNER` only (and
        turn from the start heading): a robot turning in place at :data:`SLOW_TURN_RATE` or
        faster that cannot reverse at all (one that backs up, if slowly, U-turns so).  Only
        with ``turn_time``; never together with :attr:`steer_turns`."""
        return (
            self.turn_time
            and self.turn_radius <= 0.0
            and not self.reverse
            and self.omega_max >= SLOW_TURN_RATE
        )

    @property
    def turned_paths(self) -> bool:
        """Whether tree and direct paths are re-timed with turns in place
        (:func:`~stlctl.planner.rrt.turned`): :attr:`steer_turns` or :attr:`sharp_turns`."""
        return self.steer_turns or self.sharp_turns

    def path_corner_steps(self, heading: float, direction: np.ndarray, at_start: bool) -> int:
        """:meth:`corner_steps` for :func:`~stlctl.planner.rrt.turned`: with
        :attr:`sharp_turns`, 0 for a corner up to :data:`SHARP_CORNER` (the turn from the
        start heading, ``at_start``, always counts)."""
        steps = self.corner_steps(heading, direction)
        if steps and not at_start and not self.steer_turns and self.sharp_turns:
            ang = abs(math.remainder(math.atan2(direction[1], direction[0]) - heading, 2 * math.pi))
            if ang <= SHARP_CORNER:
                return 0
        return steps

    def root_heading(self, p: np.ndarray, came_from: np.ndarray | None = None) -> float:
        """The heading the robot has at a tree's root ``p``: that of ``came_from -> p``,
        the start heading at the start position when nothing came before, else unknown
        (NaN).  Unknown as well when paths are not turned (:attr:`turned_paths`)."""
        if not self.turned_paths:
            return math.nan
        if came_from is not None:
            d = np.asarray(p) - np.asarray(came_from)
            if d.any():
                return math.atan2(d[1], d[0])
        if p[0] == self.start[0] and p[1] == self.start[1]:
            return self.start[2]
        return math.nan

    def with_others(self, others: Iterable[MovingDisc]) -> PlanningSpace:
        """The same space with other robots' timed plans as moving obstacles (teams)."""
        from dataclasses import replace

        return replace(self, others=tuple(others))


@dataclass(frozen=True, eq=False)
class RegionTable:
    """R(phi) of every state formula of a decomposition, keyed by the formula's text."""

    by_text: Mapping[str, PlanRegion]
    parts: Mapping[str, tuple[PlanRegion, ...]]  # the pieces of each (a union's parts)

    def __call__(self, phi: Formula) -> PlanRegion:
        return self.by_text[format_formula(phi)]

    def pieces(self, st: SubTask) -> tuple[PlanRegion, ...]:
        """The connected parts of R(phi) of ``st``, each a target of its own."""
        return self.parts[format_formula(st.phi)]

    def of(self, st: SubTask) -> PlanRegion:
        return self(st.phi)

    def hold(self, st: SubTask) -> PlanRegion:
        """R(φ1) of an until sub-task."""
        assert st.phi1 is not None
        return self(st.phi1)


def region_table(space: PlanningSpace, subtasks: Iterable[SubTask]) -> RegionTable:
    """R(phi) (and R(φ1) of untils) of ``subtasks``, each computed once."""
    table: dict[str, PlanRegion] = {}
    for st in subtasks:
        for phi in (st.phi, st.phi1):
            if phi is not None and format_formula(phi) not in table:
                table[format_formula(phi)] = space.plan_region(phi)
    parts = {k: r.pieces(space.free) for k, r in table.items()}
    return RegionTable(MappingProxyType(table), MappingProxyType(parts))


def free_space(
    workspace: BaseGeometry, obstacles: Iterable[Shape], clearance: float
) -> BaseGeometry:
    """The workspace eroded by ``clearance`` minus the obstacles grown by it (prepared), so a
    disc of that radius around any free point touches neither walls nor obstacles."""
    grown = grown_union(tuple(obstacles), clearance)
    free = shrink_polygon(workspace, clearance)
    if not grown.is_empty:
        free = free.difference(grown)
    shapely.prepare(free)
    return free


def start_exit(
    free: BaseGeometry,
    workspace: BaseGeometry,
    obstacles: Iterable[Shape],
    start: tuple[float, float],
    radius: float,
) -> BaseGeometry | None:
    """The way out for a start that ``free`` (eroded by radius + margin + clearance) leaves
    out but ``check`` allows (a disc of the robot's radius clear): the disc around the start
    that reaches :data:`START_EXIT` into ``free``, within the space of that radius (its piece
    holding the start); None when the start is in ``free`` or not even in that space.  Without
    it no RRT edge leaves the start (wide random seeds 100 and 191: 2 mm and 1 cm short)."""
    x, y = start
    if free.is_empty or shapely.intersects_xy(free, x, y):
        return None
    legal = free_space(workspace, obstacles, radius)
    if not shapely.intersects_xy(legal, x, y):
        return None
    pt = shapely.Point(x, y)
    disc = pt.buffer(free.distance(pt) + START_EXIT).intersection(legal)
    parts = [g for g in shapely.get_parts(disc) if g.intersects(pt)]
    return parts[0] if parts else None


def _joined(space: BaseGeometry, extra: BaseGeometry | None) -> BaseGeometry:
    if extra is None:
        return space
    out = space.union(extra)
    shapely.prepare(out)
    return out


def make_space(
    *,
    workspace: BaseGeometry,
    obstacles: Iterable[Shape],
    regions: Mapping[str, Shape],
    robot: Robot,
    options: PlannerOptions,
    margin: float,
    tau: float,
    turn_radius: float = 0.0,
) -> PlanningSpace:
    """Free space and RRT parameters (defaults from the workspace's scale and the robot);
    ``turn_radius`` > 0 for a car that cannot turn in place (:mod:`stlctl.planner.car`)."""
    obstacles = tuple(obstacles)
    dyn = robot.dynamics  # the robot model: speeds, turning, start (stlctl.robots)
    v_cap = options.speed_margin * robot.v_max
    xmin, ymin, xmax, ymax = workspace.bounds
    diag = math.hypot(xmax - xmin, ymax - ymin)
    step = options.step if options.step is not None else float(np.clip(diag / 25.0, 0.2, 1.0))
    dt = options.dt if options.dt is not None else step / v_cap
    base = robot.radius + margin
    tight = gap_clearance(robot.radius)  # in a narrow gap (design decision 5)
    gaps = gap_free(
        workspace,
        obstacles,
        free_space(workspace, obstacles, base + EXTRA_CLEARANCE),
        base + EXTRA_CLEARANCE,
        tight + EXTRA_CLEARANCE / 2,
    )
    reach = free_space(workspace, obstacles, base)
    exit_ = start_exit(gaps.free, workspace, obstacles, dyn.planner_start[:2], robot.radius)
    free = _joined(gaps.free, exit_)
    return PlanningSpace(
        tau=tau,
        v_cap=v_cap,
        v_max=robot.v_max,
        speed_margin=options.speed_margin,
        step=step,
        dk=max(1, round(dt / tau)),
        goal_bias=options.goal_bias,
        tree_budget=options.tree_budget,
        attempts=options.attempts,
        backtracks=options.backtracks,
        free=free,
        reach_free=_joined(gap_free(workspace, obstacles, reach, base, tight).free, exit_),
        free_sampler=GapSampler(free, gaps.cores) if gaps.has_gaps else PointSampler.of(free),
        margin=margin,
        workspace=workspace,
        regions=MappingProxyType(dict(regions)),
        start=dyn.planner_start,
        radius=robot.radius,
        omega_max=dyn.omega_max,
        reverse=dyn.can_reverse,
        v_reverse=dyn.v_reverse,
        turn_radius=turn_radius,
    )


def moving_discs(mission: Mission, steps: int | None = None) -> tuple[MovingDisc, ...]:
    """Every one of the mission's moving obstacles, known or revealed (``solve`` is offline
    and the mission says where each goes; the online replanner hands in only those it
    knows), as discs at the steps ``0..K`` (or ``steps`` of them), each keeping the
    obstacle's radius plus the robot's, the margin and :data:`EXTRA_CLEARANCE` from the
    robot's centre."""
    grow = mission.robot.radius + mission.optimizer.margin + EXTRA_CLEARANCE
    return tuple(
        MovingDisc(ob.steps(mission.tau, steps or mission.K + 1), ob.radius + grow)
        for ob in mission.moving_obstacles
    )


def planning_space(mission: Mission, steps: int | None = None) -> PlanningSpace:
    """:func:`make_space` from a mission's values, its moving obstacles as ``others``
    (:func:`moving_discs`)."""
    space = make_space(
        workspace=mission.workspace.geom,
        obstacles=mission.obstacles,
        regions=mission.regions,
        robot=mission.robot,
        options=mission.planner,
        margin=mission.optimizer.margin,
        tau=mission.tau,
        turn_radius=mission.robot.dynamics.min_turn_radius,
    )
    discs = moving_discs(mission, steps)
    return space.with_others(discs) if discs else space


__all__ = [
    "EXTRA_CLEARANCE",
    "SLOW_TURN_RATE",
    "START_EXIT",
    "MovingDisc",
    "PlanningSpace",
    "RegionTable",
    "free_space",
    "make_space",
    "moving_discs",
    "planning_space",
    "region_table",
    "start_exit",
]
