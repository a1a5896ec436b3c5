"""Local planning (§3.2): goal-biased space-time RRT, Con, STLSat (Alg. 1) and Alg. 2.

Time is in integer steps of ``tau`` throughout: RRT vertices ``q = (p, k)`` sit on the sampling
grid, so Con (linear interpolation at ``tau``) reproduces every vertex exactly.

- ``Sample``: ``p`` uniform in the target region with probability δ_tar, else uniform in free
  space; ``k`` uniform in ``(k_start, min(deadline, ξ_ı + λ1)]``.
- ``Nearest``: the vertex closest in space among those earlier than the sample.
- ``Steer``: at most Δh in space and δt in time, and never faster than
  ``speed_margin * v_max`` (DESIGN decision 2); the edge must lie in free space as a segment,
  and every grid sample on it must satisfy the ``G`` sub-tasks active at its time (a region to
  avoid is a space-time obstacle).

``select`` (the order in which TarList's targets are taken) is least-laxity-first: the target
whose deadline minus estimated travel time comes first.  A vertex inside the target (shrunk by
the optimiser's margin) within the target's time window ends GenTree.  Stays (``F G``),
patrols (``G F``) and the end of a local task use a *hold*: the robot waits where it is.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from stlctl.deadline import Deadline
from stlctl.decompose import Decomposition, LocalTask
from stlctl.errors import Reason
from stlctl.geometry import polygon_signed_distance, shrink_polygon
from stlctl.mission import Mission
from stlctl.regions import PlanRegion, PointSampler, plan_region, region_of
from stlctl.stitch import SatisfactionPair
from stlctl.stl.ast import format_formula
from stlctl.stl.fragment import Kind, SubTask

EXTRA_CLEARANCE = 0.02  # m, planner obstacles are grown a little more than the corridor's


# ----------------------------------------------------------------------------- space


@dataclass(frozen=True, eq=False)
class PlanningSpace:
    """Everything the sampler needs about a mission, built once per solve."""

    mission: Mission
    tau: float
    v_cap: float  # m/s an edge may use
    step: float  # Δh (m)
    dk: int  # δt in steps
    lambda1_k: int
    goal_bias: float
    tree_budget: int
    free: BaseGeometry  # workspace shrunk by margin minus grown obstacles (prepared)
    free_sampler: PointSampler
    margin: float
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    omega_max: float = 1.0
    reverse: bool = True  # the robot may drive backwards (v_min < 0)
    regions: dict[str, PlanRegion] = field(default_factory=dict)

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

    def region(self, st: SubTask) -> PlanRegion:
        """R(phi) of a sub-task's state formula, cached by its text."""
        key = format_formula(st.phi)
        r = self.regions.get(key)
        if r is None:
            exact = region_of(st.phi, self.mission.regions, self.mission.workspace.geom)
            r = plan_region(key, exact, self.margin)
            self.regions[key] = r
        return r

    def edge_free(self, p0: np.ndarray, p1: np.ndarray) -> bool:
        if p0[0] == p1[0] and p0[1] == p1[1]:
            return bool(shapely.intersects_xy(self.free, p0[0], p0[1]))
        return bool(shapely.covers(self.free, shapely.linestrings([p0, p1])))


def planning_space(mission: Mission) -> PlanningSpace:
    """Free space and RRT parameters (defaults from the mission's scale and the robot)."""
    po, oo = mission.planner, mission.optimizer
    tau = mission.tau
    margin = oo.margin
    v_cap = po.speed_margin * mission.robot.v_max
    ws = mission.workspace.geom
    xmin, ymin, xmax, ymax = ws.bounds
    diag = math.hypot(xmax - xmin, ymax - ymin)
    step = po.step if po.step is not None else float(np.clip(diag / 25.0, 0.2, 1.0))
    dt = po.dt if po.dt is not None else step / v_cap
    dk = max(1, round(dt / tau))
    grow = mission.robot.radius + margin + EXTRA_CLEARANCE
    obstacles = shapely.union_all([o.outer(grow) for o in mission.obstacles])
    free = shrink_polygon(ws, grow)  # the footprint stays inside the walls too
    if not obstacles.is_empty:
        free = free.difference(obstacles)
    shapely.prepare(free)
    return PlanningSpace(
        mission=mission,
        tau=tau,
        v_cap=v_cap,
        step=step,
        dk=dk,
        lambda1_k=max(0, round(po.lambda1 / tau)),
        goal_bias=po.goal_bias,
        tree_budget=po.tree_budget,
        free=free,
        free_sampler=PointSampler.of(free),
        margin=margin,
        start=tuple(float(x) for x in mission.robot.start),  # type: ignore[arg-type]
        omega_max=max(abs(mission.robot.omega[0]), abs(mission.robot.omega[1])),
        reverse=mission.robot.v[0] < 0,
    )


# ----------------------------------------------------------------------------- STLSat


def stlsat(q: np.ndarray, k0: int, st: SubTask, region: PlanRegion) -> tuple[bool, list[int]]:
    """Algorithm 1 on points ``q`` ``(N+1, 2)`` at steps ``k0 .. k0+N``.

    Returns the verdict and the steps of the satisfaction pair set (Definition 3.4), all with
    region R(phi).  For ``F`` one pair (the deepest hit); for ``G F`` a smallest subset of the
    hits that still has a hit in every patrol window, which leaves the optimiser free elsewhere.
    """
    n = len(q)
    lo, hi = st.ati
    a, b = max(lo, k0), min(hi, k0 + n - 1)
    if a > b or lo < k0 or hi > k0 + n - 1:
        return False, []
    idx = np.arange(a, b + 1)
    inside = region.contains(q[idx - k0])
    if st.kind == Kind.F:
        if not inside.any():
            return False, []
        hits = idx[inside]
        depth = polygon_signed_distance(region.exact, q[hits - k0]) if len(hits) > 1 else [0]
        return True, [int(hits[int(np.argmax(depth))])]
    if st.kind == Kind.G:
        return bool(inside.all()), [int(k) for k in idx] if inside.all() else []
    assert st.I2 is not None
    if st.kind == Kind.FG:
        a1, b1 = st.I
        a2, b2 = st.I2
        ok = np.r_[inside, False]
        for t1 in range(a1, b1 + 1):
            w = np.arange(t1 + a2, t1 + b2 + 1)
            if ok[w - a].all():
                return True, [int(k) for k in w]
        return False, []
    # G F (Alg. 1, last case): every patrol window [s, s+e], s in [lo, hi-e], holds a hit.
    # Windows hold e+1 samples, so consecutive hits may be e+1 steps apart (the paper's
    # continuous-time "gap <= e" is one step stricter than the discrete semantics of §2.1).
    e = st.I2[1] - st.I2[0]
    hits = idx[inside]
    if len(hits) == 0:
        return False, []
    count = np.r_[0, np.cumsum(inside)]  # hits in idx[:j] = count[j]
    starts = np.arange(lo, hi - e + 1) - a
    if (count[starts + e + 1] - count[starts] <= 0).any():
        return False, []
    chosen: list[int] = []
    limit = lo + e
    while True:
        h = int(hits[hits <= limit][-1])
        chosen.append(h)
        if h >= hi - e:
            break
        limit = h + e + 1
    return True, chosen


# ----------------------------------------------------------------------------- RRT


@dataclass(frozen=True)
class Constraint:
    """Positions at steps ``lo..hi`` must lie in ``region`` (an active G sub-task)."""

    lo: int
    hi: int
    region: PlanRegion


def _points_ok(
    cons: Sequence[Constraint], p0: np.ndarray, k0: int, p1: np.ndarray, k1: int
) -> bool:
    """Grid samples on the edge ``(p0, k0) -> (p1, k1)`` (times in (k0, k1]) meet ``cons``."""
    for c in cons:
        a, b = max(c.lo, k0 + 1), min(c.hi, k1)
        if a > b:
            continue
        s = (np.arange(a, b + 1) - k0) / (k1 - k0)
        pts = p0 + s[:, None] * (p1 - p0)
        if not c.region.contains(pts).all():
            return False
    return True


class _Clock:
    def __init__(self, deadline: float | Deadline) -> None:
        self.deadline = deadline

    def expired(self) -> bool:
        if isinstance(self.deadline, Deadline):
            return self.deadline.expired()
        return time.monotonic() > self.deadline


def gen_tree(
    space: PlanningSpace,
    p_start: np.ndarray,
    k_start: int,
    target: PlanRegion,
    k_early: int,
    k_late: int,
    cons: Sequence[Constraint],
    rng: np.random.Generator,
    clock: _Clock,
    *,
    best_effort: bool = False,
) -> list[tuple[np.ndarray, int]] | None:
    """GenTree: grow a goal-biased space-time RRT from ``(p_start, k_start)`` until a vertex is
    in ``target`` at a step in ``[k_early, k_late]`` (arriving early and holding is allowed).

    Returns the path's vertices after the root, or None when the budget or clock runs out.
    With ``best_effort`` the budget is a quarter and, when no vertex reaches the target, the
    path to the vertex closest to it that can hold until ``k_late`` is returned instead.
    """
    if k_late <= k_start or target.sampler is None:
        return None
    budget = space.tree_budget // 4 if best_effort else space.tree_budget
    best_d, best_i = (target.distance(p_start), 0) if best_effort else (np.inf, -1)
    cap = budget + 1
    P = np.empty((cap, 2))
    Kt = np.empty(cap, dtype=np.int64)
    parent = np.empty(cap, dtype=np.int64)
    P[0] = p_start
    Kt[0] = k_start
    parent[0] = -1
    n = 1
    k_hi = k_late
    tau, v_cap, step, dk = space.tau, space.v_cap, space.step, space.dk

    def path_to(j: int) -> list[tuple[np.ndarray, int]]:
        out: list[tuple[np.ndarray, int]] = []
        while j > 0:
            out.append((P[j].copy(), int(Kt[j])))
            j = int(parent[j])
        out.reverse()
        return shortcut(space, (p_start, k_start), out, cons)

    def best() -> list[tuple[np.ndarray, int]] | None:
        if best_i <= 0:
            return None
        out = path_to(best_i)
        if Kt[best_i] < k_late:
            out.append((P[best_i].copy(), k_late))
        return out

    for it in range(budget * 4):
        if n >= cap:
            break
        if it % 64 == 0 and clock.expired():
            return best()
        if rng.random() < space.goal_bias:
            ps = target.sampler.sample(rng)[0]
        else:
            ps = space.free_sampler.sample(rng)[0]
        ks = int(rng.integers(k_start + 1, k_hi + 1))
        d2 = ((P[:n] - ps) ** 2).sum(axis=1)
        d2[Kt[:n] >= ks] = np.inf
        i = int(np.argmin(d2))
        if not np.isfinite(d2[i]):
            continue
        pn, kn = P[i], int(Kt[i])
        dkk = min(dk, ks - kn)
        k_new = kn + dkk
        reach = min(step, v_cap * dkk * tau, space.start_reach(pn, ps - pn, k_new))
        if reach <= 0.0:
            continue
        dist = math.sqrt(d2[i])
        p_new = ps if dist <= reach else pn + (ps - pn) * (reach / dist)
        if not space.edge_free(pn, p_new) or not _points_ok(cons, pn, kn, p_new, k_new):
            continue
        P[n], Kt[n], parent[n] = p_new, k_new, i
        n += 1
        if target.contains(p_new)[0]:
            hold_to = max(k_new, k_early)
            if hold_to <= k_late and _points_ok(cons, p_new, k_new, p_new, hold_to):
                out = path_to(n - 1)
                if hold_to > k_new:
                    out.append((p_new.copy(), hold_to))
                return out
        elif best_effort:
            d = target.distance(p_new)
            if d < best_d and _points_ok(cons, p_new, k_new, p_new, k_late):
                best_d, best_i = d, n - 1
    return best()


def shortcut(
    space: PlanningSpace,
    root: tuple[np.ndarray, int],
    path: list[tuple[np.ndarray, int]],
    cons: Sequence[Constraint],
) -> list[tuple[np.ndarray, int]]:
    """Greedy shortcutting of a tree path, keeping the vertices' times.

    A direct edge between two vertices of a path is never faster than the path between them
    (triangle inequality), so only free space and the active G sub-tasks need checking.
    """
    pts = [root, *path]
    out: list[tuple[np.ndarray, int]] = []
    i = 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1:
            (pa, ka), (pb, kb) = pts[i], pts[j]
            if (
                space.edge_free(pa, pb)
                and _points_ok(cons, pa, ka, pb, kb)
                and math.dist(pa, pb) <= space.start_reach(pa, pb - pa, kb)
            ):
                break
            j -= 1
        out.append(pts[j])
        i = j
    return out


# ----------------------------------------------------------------------------- Alg. 2


@dataclass
class _Req:
    """A local sub-task being worked on (the TarList entry of eq. 20 with its progress)."""

    st: SubTask
    region: PlanRegion
    done: bool = False
    last_hit: int | None = None  # G F progress

    def window(self) -> tuple[int, int]:
        """(earliest, deadline) for the next visit of the target region."""
        st = self.st
        if st.kind == Kind.F:
            return st.I
        if st.kind == Kind.G:
            return (0, st.I[0])
        assert st.I2 is not None
        if st.kind == Kind.FG:
            return (0, st.I[1] + st.I2[0])
        lo, _ = st.ati
        e = st.I2[1] - st.I2[0]
        if self.last_hit is None:
            return (lo, lo + e)
        return (self.last_hit + 1, self.last_hit + e + 1)


@dataclass(frozen=True)
class LocalResult:
    """Γ_ı and Υ_ı of Alg. 2: points at steps ``k0..k1`` and their pairs."""

    index: int
    k0: int
    k1: int
    points: np.ndarray  # (k1-k0+1, 2)
    pairs: tuple[SatisfactionPair, ...]
    subtasks: tuple[SubTask, ...]
    attempts: int


def _travel_steps(space: PlanningSpace, p: np.ndarray, region: PlanRegion) -> int:
    d = region.distance(p)
    if not math.isfinite(d):
        return 10**9
    return math.ceil(1.5 * d / (space.v_cap * space.tau)) + space.dk


def _attempt(
    space: PlanningSpace,
    task: LocalTask,
    subs: Sequence[SubTask],
    p0: np.ndarray,
    rng: np.random.Generator,
    clock: _Clock,
    next_subs: Sequence[SubTask] = (),
) -> tuple[np.ndarray | None, str]:
    """One pass of Alg. 2 lines 4-11 + Con: the local points, or None and a reason.

    When every local sub-task is met before the local task ends, the robot heads for the most
    urgent target of the next local task (``next_subs``) instead of waiting — the paper's
    sampling horizon ξ_ı + λ1 serves the same purpose.
    """
    k0, k1 = task.interval
    reqs: list[_Req] = []
    for st in subs:
        if st.kind == Kind.GF and st.I2 is not None and st.I2[0] == st.I2[1]:
            st = SubTask(Kind.G, st.ati, st.phi, st.tau, None, st.source)  # e = 0: always
        reqs.append(_Req(st, space.region(st)))
    cons: list[Constraint] = []
    path: list[tuple[np.ndarray, int]] = [(p0.copy(), k0)]

    def pos() -> np.ndarray:
        return path[-1][0]

    def now() -> int:
        return path[-1][1]

    def hold(until: int) -> bool:
        if until <= now():
            return True
        if not _points_ok(cons, pos(), now(), pos(), until):
            return False
        path.append((pos().copy(), until))
        return True

    def activate(r: _Req) -> None:
        cons.append(Constraint(min(now(), r.st.I[0]), r.st.I[1], r.region))
        r.done = True

    while True:
        for r in reqs:  # a G sub-task whose interval has begun constrains from now on
            if not r.done and r.st.kind == Kind.G and r.st.I[0] <= now():
                if not r.region.contains(pos())[0]:
                    return None, str(r.st)
                activate(r)
        pending = [r for r in reqs if not r.done]
        if not pending:
            break
        if clock.expired():
            return None, "time limit"

        def laxity(r: _Req) -> float:
            _, late = r.window()
            return (
                late
                - now()
                - (0 if r.region.contains(pos())[0] else _travel_steps(space, pos(), r.region))
            )

        r = min(pending, key=laxity)
        early, late = r.window()
        early = max(early, now())
        if late < now() or r.region.sampler is None:
            return None, str(r.st)
        gap = r.region.distance(pos())
        if gap > 0 and gap > space.v_cap * space.tau * (late - now()):
            return None, str(r.st)  # out of reach at the planner's speed: no tree can help
        inside = bool(r.region.contains(pos())[0])
        if (inside and (r.st.kind == Kind.G or r.st.kind == Kind.FG or early == now())) or (
            inside and early > now() and hold(early)
        ):
            reached = True
        else:
            seg = gen_tree(space, pos(), now(), r.region, early, late, cons, rng, clock)
            if seg is None:
                return None, str(r.st)
            path.extend(seg)
            reached = True
        assert reached
        k = now()
        st = r.st
        if st.kind == Kind.F:
            r.done = True
        elif st.kind == Kind.G:
            activate(r)
        elif st.kind == Kind.FG:
            assert st.I2 is not None
            t1 = max(st.I[0], k - st.I2[0])
            if not hold(t1 + st.I2[1]):
                return None, str(st)
            r.done = True
        else:  # G F
            assert st.I2 is not None
            hi = st.ati[1]
            e = st.I2[1] - st.I2[0]
            r.last_hit = k
            stay = min(hi - e, k + e + 1)
            for other in pending:
                if other is r:
                    continue
                _, o_late = other.window()
                stay = min(stay, o_late - _travel_steps(space, pos(), other.region))
            if stay > k and hold(stay):
                r.last_hit = stay
            if r.last_hit >= hi - e:
                r.done = True
    if next_subs and now() < k1:
        ahead = [_Req(st, space.region(st)) for st in next_subs]
        ahead = [r for r in ahead if r.region.sampler is not None]
        if ahead:
            r = min(ahead, key=lambda r: r.window()[1] - _travel_steps(space, pos(), r.region))
            if not r.region.contains(pos())[0]:
                seg = gen_tree(
                    space, pos(), now(), r.region, now(), k1, cons, rng, clock, best_effort=True
                )
                if seg:
                    path.extend(seg)
    if not hold(k1):
        return None, "hold until the local task's end"
    ks = np.array([k for _, k in path], dtype=float)
    ps = np.array([p for p, _ in path])
    grid = np.arange(k0, k1 + 1, dtype=float)
    # Con: linear interpolation at tau; holds repeat a step, keep the last vertex per step
    keep = np.r_[ks[1:] != ks[:-1], True]
    ks, ps = ks[keep], ps[keep]
    q = np.c_[np.interp(grid, ks, ps[:, 0]), np.interp(grid, ks, ps[:, 1])]
    return q, ""


@dataclass(frozen=True)
class SampleResult:
    """Outcome of the sampling stage for all local tasks."""

    ok: bool
    local: tuple[LocalResult, ...]
    reason: Reason = Reason.NONE
    failed_task: int | None = None  # 1-based
    failed_subtasks: tuple[str, ...] = ()
    attempts: tuple[int, ...] = ()
    backtracks: int = 0
    message: str = ""


def _fset_drops(
    decomp: Decomposition,
    task: LocalTask,
    space: PlanningSpace,
    gamma: np.ndarray,
) -> tuple[set[int], list[SatisfactionPair]]:
    """Alg. 2's assignment rule for D_n: drop the last piece of a split F when an earlier piece
    is already satisfied by the waypoints planned so far (``gamma`` ``(k0+1, 2)``)."""
    drops: set[int] = set()
    pairs: list[SatisfactionPair] = []
    for n in task.fsets:
        d = decomp.fsets[n]
        for piece in d.pieces[:-1]:
            region = space.region(piece)
            ok, ks = stlsat(gamma, 0, piece, region)
            if ok:
                drops.add(id(d.pieces[-1]))
                pairs.extend(SatisfactionPair(k, piece.phi, region.exact) for k in ks)
                break
    return drops, pairs


def _speed_hint(space: PlanningSpace, subs: Sequence[SubTask], p0: np.ndarray, k0: int) -> str:
    """Why a target is hopeless when only the planner's speed cap makes it so (else "")."""
    v_max = space.mission.robot.v_max
    for st in subs:
        if st.kind not in (Kind.F, Kind.FG):
            continue
        region = space.region(st)
        late = _Req(st, region).window()[1]
        d, T = region.distance(p0), (late - k0) * space.tau
        if T > 0 and space.v_cap * T < d <= v_max * T:
            return (
                f"{st} needs {d:.2f} m in {T:g} s ({d / T:.2f} m/s), more than the planner's "
                f"speed cap planner.speed_margin x v_max = {space.v_cap:.2f} m/s allows but "
                f"within v_max = {v_max:g} m/s: raise planner.speed_margin (now "
                f"{space.mission.planner.speed_margin:g}) or widen the window"
            )
    return ""


def plan_local(
    space: PlanningSpace,
    decomp: Decomposition,
    task: LocalTask,
    gamma: np.ndarray,
    rng: np.random.Generator,
    clock: _Clock,
    attempts: int,
    next_subs: Sequence[SubTask] = (),
) -> tuple[LocalResult | None, int, str]:
    """Algorithm 2 for one local task, from the last waypoint of ``gamma`` (steps ``0..k0``)."""
    k0, k1 = task.interval
    drops, pre_pairs = _fset_drops(decomp, task, space, gamma)
    subs = tuple(s for s in task.subtasks if id(s) not in drops)
    p0 = gamma[-1]
    why = ""
    for attempt in range(1, attempts + 1):
        if clock.expired():
            return None, attempt - 1, "time limit"
        q, why = _attempt(space, task, subs, p0, rng, clock, next_subs)
        if q is None:
            continue
        # speed and free-space guarantees of the discretised points (decision 2)
        pairs = list(pre_pairs)
        ok = True
        for st in subs:
            region = space.region(st)
            sat, ks = stlsat(q, k0, st, region)
            if not sat:
                ok, why = False, str(st)
                break
            pairs.extend(SatisfactionPair(k, st.phi, region.exact) for k in ks)
        if ok:
            return LocalResult(task.index, k0, k1, q, tuple(pairs), subs, attempt), attempt, ""
    return None, attempts, why


def sample(
    space: PlanningSpace,
    decomp: Decomposition,
    rng: np.random.Generator,
    *,
    deadline: float | Deadline,
) -> SampleResult:
    """Alg. 2 for every local task in order, with bounded retries and backtracking (decision 1)."""
    po = space.mission.planner
    clock = _Clock(deadline)
    start = np.asarray(space.mission.robot.start[:2], dtype=float)
    done: list[LocalResult] = []
    tries = [0] * len(decomp.local_tasks)
    backtracks = 0
    i = 0
    while i < len(decomp.local_tasks):
        task = decomp.local_tasks[i]
        gamma = np.vstack([start[None, :]] + [lr.points[1:] for lr in done])
        nxt = decomp.local_tasks[i + 1].subtasks if i + 1 < len(decomp.local_tasks) else ()
        res, used, why = plan_local(space, decomp, task, gamma, rng, clock, po.attempts, nxt)
        tries[i] += used
        if res is not None:
            done.append(res)
            i += 1
            continue
        named = {str(s) for s in task.subtasks}
        failed = (why,) if why in named else tuple(str(s) for s in task.subtasks)
        if clock.expired():
            return SampleResult(
                False,
                tuple(done),
                Reason.TIME_LIMIT,
                i + 1,
                failed,
                tuple(tries),
                backtracks,
                f"time limit reached while planning local task {i + 1}",
            )
        if i > 0 and backtracks < po.backtracks:
            backtracks += 1
            done.pop()
            i -= 1
            continue
        hint = _speed_hint(space, task.subtasks, gamma[-1], task.interval[0])
        return SampleResult(
            False,
            tuple(done),
            Reason.PLANNER_BUDGET,
            i + 1,
            failed,
            tuple(tries),
            backtracks,
            f"local task {i + 1} {decomp.describe_interval(task.interval)} failed after "
            f"{tries[i]} attempts and {backtracks} backtracks; failing: {', '.join(failed)}"
            + (f" ({hint})" if hint else ""),
        )
    return SampleResult(True, tuple(done), attempts=tuple(tries), backtracks=backtracks)


__all__ = [
    "Constraint",
    "LocalResult",
    "PlanningSpace",
    "SampleResult",
    "gen_tree",
    "plan_local",
    "planning_space",
    "sample",
    "stlsat",
]
