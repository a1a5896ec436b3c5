"""Algorithm 2 over all local tasks: retries, backtracking and the adaptive speed cap.

``sample`` first looks for what no tree can change (:mod:`stlctl.planner.reach`), then plans
the local tasks in order with bounded retries and backtracking (``docs/design.md``, decision
1).  When the speed cap is what keeps a target out of reach, it plans again with a higher cap,
up to ``v_max``, before it gives up (the pipeline then says ``unsolved``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from shapely.geometry.base import BaseGeometry

from stlctl.deadline import Deadline
from stlctl.decompose import Decomposition, LocalTask
from stlctl.errors import Reason
from stlctl.pairs import SatisfactionPair
from stlctl.planner.geodesic import Fields
from stlctl.planner.local import Attempt, Req
from stlctl.planner.reach import unreachable
from stlctl.planner.space import PlanningSpace, RegionTable, region_table
from stlctl.planner.stlsat import drops, pairs_of
from stlctl.planner.wording import apart
from stlctl.stl.fragment import Kind, SubTask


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
    headings: np.ndarray | None = None  # (k1-k0+1,) a car's heading at each step, else None


@dataclass(frozen=True)
class SampleResult:
    """Outcome of the sampling stage for all local tasks; ``v_cap`` the speed cap it used."""

    ok: bool
    local: tuple[LocalResult, ...]
    reason: Reason = Reason.NONE
    failed_task: int | None = None  # 1-based
    failed_subtasks: tuple[str, ...] = ()
    attempts: tuple[int, ...] = ()
    backtracks: int = 0
    message: str = ""
    v_cap: float = 0.0
    cap_bound: bool = False  # attempts kept ending out of reach at the cap (raise it)


Walls = dict[tuple[str, ...], BaseGeometry]
GEODESIC_FROM = 0.25  # straight-line share of v_cap x window above which the way is measured
SLACK = 1.15  # a tree's path is longer than the shortest way: a target needing more than
# v_cap / SLACK is out of reach at the cap


def plan_local(
    space: PlanningSpace,
    table: RegionTable,
    decomp: Decomposition,
    task: LocalTask,
    gamma: np.ndarray,
    rng: np.random.Generator,
    deadline: Deadline,
    next_subs: Sequence[SubTask] = (),
    walls: Walls | None = None,
    fields: Fields | None = None,
    pull: frozenset[int] = frozenset(),
    pull_until: frozenset[str] = frozenset(),
    ahead: Sequence[SubTask] = (),
    heading: float = math.nan,
) -> tuple[LocalResult | None, int, str]:
    """Algorithm 2 for one local task, from the last waypoint of ``gamma`` (steps ``0..k0``):
    attempts (lines 2-11), then STLSat on the points (lines 13-19).  No attempt is made when
    the way to a target through the free space is too long for the speed cap (``fields``).
    ``pull``: split Fs (indices into ``decomp.fsets``) whose piece in this task is met here
    when it can be, so that their last piece is dropped later (Alg. 2's rule for D_n);
    ``pull_until``: sources of split untils whose φ2 is reached here when it can be;
    ``ahead``: sub-tasks of later local tasks that were out of reach from where an earlier
    plan of this one ended: an attempt must end within reach of them (at the cap);
    ``heading``: a car's heading at the task's start (NaN: the start heading)."""
    k0, k1 = task.interval
    dropped, pre_pairs = drops(decomp, task, table, gamma)
    subs = tuple(s for s in task.subtasks if id(s) not in dropped)
    early = _early_pieces(decomp, task, table, gamma, pull)
    if fields is not None:
        v, st = needed_speed(space, table, subs, gamma[-1], k0, fields)
        slack = SLACK if space.v_cap < space.v_max * (1 - 1e-9) else 1.0  # at v_max: try
        if st is not None and v * slack > space.v_cap:
            return None, 0, str(st)
    why = ""
    walls = {} if walls is None else walls
    far = 0
    moved = np.flatnonzero(np.any(gamma != gamma[-1], axis=1))
    came_from = gamma[moved[-1]] if len(moved) else None
    fallback: LocalResult | None = None  # met its own sub-tasks, but ended far from `ahead`
    short = 0  # attempts that ended with a target out of reach at the cap
    below_max = space.v_cap < space.v_max * (1 - 1e-9)
    for attempt in range(1, space.attempts + 1):
        if deadline.expired():
            return fallback, attempt - 1, "" if fallback else "time limit"
        some = early if attempt % 3 else ()  # early pieces are optional: some attempts skip them
        run = Attempt(
            space, table, task, subs, gamma[-1], rng, deadline, walls, attempt % 2 == 1, some,
            pull_until, came_from, heading, attempt % 4 in (1, 2),
        )  # fmt: skip
        q, why = run.run(next_subs, ahead)
        if q is None:
            short += run.out_of_reach
            if below_max and short >= SHORT_TRIES and fallback is None:
                return None, attempt, CAP_BOUND + why  # the chain needs more than the cap
            continue
        pairs = list(pre_pairs)
        for st in subs:
            ok, found = pairs_of(q, k0, st, table)
            if not ok:
                why = str(st)
                break
            pairs.extend(found)
        else:
            met = []
            for st in early:  # optional: their pairs keep the optimiser on the early visit
                ok, found = pairs_of(q, k0, st, table)
                if ok:
                    pairs.extend(found)
                    met.append(st)
            done = (*subs, *met)
            heads = run.headings() if space.turn_radius > 0.0 else None
            res = LocalResult(task.index, k0, k1, q, tuple(pairs), done, attempt, heads)
            v, st = needed_speed(space, table, ahead, q[-1], k1, fields)
            if st is None or v * SLACK <= space.v_cap:
                return res, attempt, ""
            why, far, fallback = f"{AHEAD}{st}", far + 1, fallback or res
            if far >= AHEAD_TRIES and task.index > 0:  # the earlier task should end nearer
                return None, attempt, why
            if far >= AHEAD_TRIES and below_max:  # the first: the cap, raised, may reach it
                return fallback, attempt, ""
    return fallback, space.attempts, "" if fallback else why


def _early_pieces(
    decomp: Decomposition,
    task: LocalTask,
    table: RegionTable,
    gamma: np.ndarray,
    pull: frozenset[int],
) -> tuple[SubTask, ...]:
    """The pieces in ``task`` of the pulled split Fs, but for their last piece and for those an
    earlier piece of which ``gamma`` already meets."""
    out = []
    for n in sorted(pull):
        d = decomp.fsets[n]
        for j, (piece, where) in enumerate(zip(d.pieces[:-1], d.local_tasks[:-1], strict=True)):
            if where != task.index:
                continue
            if not any(pairs_of(gamma, 0, p, table)[0] for p in d.pieces[:j]):
                out.append(piece)
    return tuple(out)


def _to_pull(decomp: Decomposition, task: LocalTask, failed: Sequence[str]) -> dict[int, int]:
    """Split Fs whose last piece in the failed ``task`` is among ``failed`` and that have a
    piece in an earlier local task: index -> that earliest local task."""
    out = {}
    for n in task.fsets:
        d = decomp.fsets[n]
        if str(d.pieces[-1]) in failed and d.local_tasks[0] < task.index:
            out[n] = d.local_tasks[0]
    return out


def _until_to_pull(decomp: Decomposition, task: LocalTask, failed: Sequence[str]) -> dict[str, int]:
    """Split untils whose last piece in the failed ``task`` is among ``failed`` and whose φ2
    may already hold in an earlier local task: source -> that earliest local task."""
    out = {}
    for st in task.subtasks:
        if st.kind != Kind.U or st.I2 is None or str(st) not in failed or st.I[0] == 0:
            continue
        for lt in decomp.local_tasks[: task.index]:
            if any(
                s.kind == Kind.U and s.source == st.source and max(st.I2[0], s.I[0]) <= s.I[1]
                for s in lt.subtasks
            ):
                out[st.source] = lt.index
                break
    return out


AHEAD = "ending within reach of "
CHAIN_RAISE = 1.5  # the cap's factor when a chain of visits kept ending out of reach
CAP_BOUND = "out of reach at the speed cap: "
SHORT_TRIES = 2
"""Attempts of a local task that end with a target out of reach at the cap, straight or by
the free space's shortest way (the visits before it took the time: a tour, a stay then a
reach, a chain of keys and doors) before the search stops
and :func:`sample` raises the cap, instead of spending every attempt on the same shortfall
(Sun et al.'s stlcg-2: a 5-s stay, then 2.4 m in 3.4 s at a cap of 0.6 m/s)."""
AHEAD_TRIES = 6  # attempts that end out of reach of a later target before the task gives up


def _out_of_reach(
    task: LocalTask, why: str, used: int, ahead: Sequence[SubTask]
) -> tuple[SubTask, ...]:
    """The targets the previous local task should end within reach of: a sub-task of ``task``
    out of reach from its start (no attempt made), or the later ones ``task`` itself could not
    end near."""
    if used == 0:
        return tuple(s for s in task.subtasks if str(s) == why)
    if why.startswith(AHEAD):
        return tuple(ahead)
    return ()


TaskProgress = Callable[[int, int, int], None]  # (local task i from 1, of n, attempt)


def _search(
    space: PlanningSpace,
    table: RegionTable,
    decomp: Decomposition,
    rng: np.random.Generator,
    deadline: Deadline,
    progress: TaskProgress | None = None,
) -> tuple[SampleResult, np.ndarray]:
    """Every local task in order, with backtracking; also the start point of the task that
    failed (for the speed-cap test)."""
    done: list[LocalResult] = []
    tasks = decomp.local_tasks
    tries = [0] * len(tasks)
    backtracks, i, walls = 0, 0, {}
    pull: set[int] = set()  # split Fs met in an earlier piece when they can be
    pull_until: set[str] = set()  # split untils whose φ2 is reached early when it can be
    must_reach: dict[int, list[SubTask]] = {}  # task -> later targets it must end near
    fields = Fields(space.free)
    gamma = space.start_xy[None, :]
    while i < len(tasks):
        task = tasks[i]
        gamma = np.vstack([space.start_xy[None, :]] + [lr.points[1:] for lr in done])
        nxt = tasks[i + 1].subtasks if i + 1 < len(tasks) else ()
        if progress is not None:
            progress(i + 1, len(tasks), tries[i] + 1)
        ahead = tuple(must_reach.get(i, ()))
        res, used, why = plan_local(
            space, table, decomp, task, gamma, rng, deadline, nxt, walls, fields, frozenset(pull),
            frozenset(pull_until), ahead, _last_heading(space, done),
        )  # fmt: skip
        tries[i] += used
        if res is not None:
            done.append(res)
            i += 1
            continue
        cap_bound = why.startswith(CAP_BOUND)
        why = why.removeprefix(CAP_BOUND)
        named = {str(s) for s in task.subtasks}
        failed = (why,) if why in named else tuple(str(s) for s in task.subtasks)
        where = f"local task {i + 1} {decomp.describe_interval(task.interval)}"
        if cap_bound:  # no backtracking helps: the same chain is too slow at this cap
            msg = (
                f"{where}: {why} kept ending out of reach at the speed cap "
                f"{space.v_cap:.2f} m/s after {tries[i]} attempts"
            )
            out = SampleResult(
                False, tuple(done), Reason.PLANNER_BUDGET, i + 1, failed, tuple(tries),
                cap_bound=True,
            )  # fmt: skip
            return _with(out, backtracks, msg, space), gamma[-1]
        if deadline.expired():
            msg = f"time limit reached while planning {where}; failing: {', '.join(failed)}"
            out = SampleResult(False, tuple(done), Reason.TIME_LIMIT, i + 1, failed, tuple(tries))
            return _with(out, backtracks, msg, space), gamma[-1]
        fresh = {n: j for n, j in _to_pull(decomp, task, failed).items() if n not in pull}
        fresh_u = {
            u: j for u, j in _until_to_pull(decomp, task, failed).items() if u not in pull_until
        }
        if fresh or fresh_u:  # the last piece of a split F / until failed: meet it earlier
            pull.update(fresh)
            pull_until.update(fresh_u)
            back = min([*fresh.values(), *fresh_u.values()])
            del done[back:]
            i = back
            continue
        later = _out_of_reach(task, why, used, ahead)
        earlier = must_reach.setdefault(i - 1, []) if i > 0 else []
        if later and i > 0 and not all(any(s is e for e in earlier) for s in later):
            # out of reach from where the previous task ended: plan it again to end near
            earlier.extend(s for s in later if not any(s is e for e in earlier))
            backtracks += 1
            done.pop()
            i -= 1
            continue
        if i > 0 and backtracks < space.backtracks and used > 0:
            backtracks += 1
            done.pop()
            i -= 1
            continue
        msg = (
            f"{where} failed after {tries[i]} attempts and {backtracks} backtracks; "
            f"failing: {', '.join(failed)}"
        )
        out = SampleResult(False, tuple(done), Reason.PLANNER_BUDGET, i + 1, failed, tuple(tries))
        return _with(out, backtracks, msg, space), gamma[-1]
    out = SampleResult(True, tuple(done), attempts=tuple(tries))
    return _with(out, backtracks, "", space), gamma[-1]


def _last_heading(space: PlanningSpace, done: Sequence[LocalResult]) -> float:
    """A car's heading where the planned local tasks end (the start heading first)."""
    if done and done[-1].headings is not None:
        return float(done[-1].headings[-1])
    return float(space.start[2])


def plan_headings(res: SampleResult, start_heading: float) -> np.ndarray | None:
    """A car's heading at every global step ``0..K`` (aligned with the positions of
    :func:`stlctl.stitch.stitch`: the start, then each local task's steps after its first),
    for the optimiser's warm start; None when the plan has none (a robot that turns in
    place)."""
    heads = [lr.headings for lr in res.local]
    if not heads or any(h is None for h in heads):
        return None
    return np.concatenate([[start_heading], *(h[1:] for h in heads if h is not None)])


def _with(r: SampleResult, backtracks: int, message: str, space: PlanningSpace) -> SampleResult:
    from dataclasses import replace

    return replace(r, backtracks=backtracks, message=message, v_cap=space.v_cap)


def needed_speed(
    space: PlanningSpace,
    table: RegionTable,
    subs: Sequence[SubTask],
    p0: np.ndarray,
    k0: int,
    fields: Fields | None = None,
) -> tuple[float, SubTask | None]:
    """The highest speed a target of ``subs`` needs from ``(p0, k0)``: straight-line, or, where
    that is above ``GEODESIC_FROM`` of the cap, the estimated length of the way through the
    free space."""
    best: tuple[float, SubTask | None] = (0.0, None)
    for st in subs:
        if st.kind not in (Kind.F, Kind.FG, Kind.U, Kind.GF, Kind.G):  # G: be in by its start
            continue
        region = table.of(st)
        req = Req(st, region)
        if req.optional:  # an until piece before the last need not reach φ2
            continue
        late = req.window()[1]
        d, T = region.distance(p0), (late - k0) * space.tau
        if T <= 0 or not np.isfinite(d):
            continue
        if fields is not None and d > GEODESIC_FROM * space.v_cap * T:
            d = max(d, fields.way(p0, region.shrunk))
        if d / T > best[0]:
            best = (d / T, st)
    return best


def _all_subtasks(decomp: Decomposition) -> list[SubTask]:
    pieces = [p for d in decomp.fsets for p in d.pieces]
    return [*decomp.subtasks, *pieces, *(s for lt in decomp.local_tasks for s in lt.subtasks)]


def _as_deadline(deadline: float | Deadline) -> Deadline:
    """The pipeline's monotonic time, or a :class:`Deadline`."""
    if isinstance(deadline, Deadline):
        return deadline
    import time

    return Deadline(float(deadline), max(0.0, float(deadline) - time.monotonic()))


def _unreachable(space: PlanningSpace, decomp: Decomposition, table: RegionTable) -> SampleResult:
    """``Reason.UNREACHABLE`` for a target no plan can reach, else an ok result."""
    bad = unreachable(space, decomp, table)
    if bad is None:
        return SampleResult(True, ())
    st = bad.subtask
    same = [
        (lt, s)
        for lt in decomp.local_tasks
        for s in lt.subtasks
        if s.source == st.source and s.kind == st.kind and str(s.phi) == str(st.phi)
    ]
    lt, piece = next(
        ((lt, s) for lt, s in same if lt.index == bad.task),
        same[-1] if same else (decomp.local_tasks[bad.task], st),
    )
    where = f"local task {lt.index + 1} {decomp.describe_interval(lt.interval)}"
    also = "" if str(piece) == st.source else f" (of {st.source})"
    msg = f"{where}: {piece}{also} cannot be met: its target {bad.why}"
    return SampleResult(False, (), Reason.UNREACHABLE, lt.index + 1, (str(piece),), message=msg)


def _no_way(space: PlanningSpace, st: SubTask, p: np.ndarray) -> str:
    """The hint when :func:`needed_speed` found no way at all (an infinite speed): the
    target cannot be reached from ``p`` through the planner's free space, whose distance
    field (a superset of the cells any free path crosses) never meets it.  That space keeps
    :data:`~stlctl.planner.space.EXTRA_CLEARANCE` more from obstacles than the optimiser's, so a
    passage narrower than the difference is closed to the planner only."""
    from stlctl.planner.space import EXTRA_CLEARANCE

    keep = space.radius + space.margin + EXTRA_CLEARANCE
    return (
        f" ({st}: from ({p[0]:.2f}, {p[1]:.2f}) no way through the planner's free space "
        f"reaches its target, at any speed: the planner keeps {keep:.3g} m from obstacles "
        f"(radius {space.radius:g} + optimizer.margin {space.margin:g} + "
        f"{EXTRA_CLEARANCE:g} m of its own), so it cannot pass a gap narrower than "
        f"{2 * keep:.3g} m)"
    )


def _cap_note(space: PlanningSpace, caps: Sequence[float]) -> str:
    """What the message says about the speed cap: raised by the planner, slowed by re-plans."""
    notes = []
    if space.v_cap < space.nominal_cap * (1 - 1e-9):
        notes.append(
            f"re-plans after the optimiser failed had slowed the planner's speed cap to "
            f"{space.v_cap:.2f} m/s (planner.speed_margin x v_max = {space.nominal_cap:.2f} m/s)"
        )
    if len(caps) > 1:
        notes.append(
            f"planned again with the speed cap raised from {caps[0]:.2f} to {caps[-1]:.2f} m/s "
            f"(v_max = {space.v_max:g} m/s)"
        )
    return "".join(f"; {n}" for n in notes)


def sample(
    space: PlanningSpace,
    decomp: Decomposition,
    rng: np.random.Generator,
    *,
    deadline: float | Deadline,
    progress: TaskProgress | None = None,
) -> SampleResult:
    """Alg. 2 for every local task: unreachable targets first, then the search, again with a
    higher speed cap while the cap is what keeps a target out of reach (up to ``v_max``).
    ``progress(i, n, attempt)`` is called as local task ``i`` of ``n`` starts."""
    from dataclasses import replace

    dl = _as_deadline(deadline)
    table = region_table(space, _all_subtasks(decomp))
    quick = _unreachable(space, decomp, table)
    if not quick.ok:
        return replace(quick, v_cap=space.v_cap)
    res, p_fail = _search(space, table, decomp, rng, dl, progress)
    caps = [space.v_cap]
    hint = ""
    fields = Fields(space.free)
    for _ in itertools.count():
        if res.ok or res.reason != Reason.PLANNER_BUDGET or res.failed_task is None:
            break
        task = decomp.local_tasks[res.failed_task - 1]
        v, st = needed_speed(space, table, task.subtasks, p_fail, task.interval[0], fields)
        if st is not None and not np.isfinite(v):  # no way at all, not a speed
            hint = _no_way(space, st, p_fail)
            break
        if st is not None and v > space.v_max:
            need, most = apart(v, space.v_max, 3, "g")
            hint = (
                f" ({st} needs about {need} m/s, more than v_max = {most} m/s, to the planner's"
                f" target, its region kept optimizer.margin = {space.margin:g} m inside; the spec"
                " itself may still be feasible)"
            )
            break
        if caps[-1] >= space.v_max * (1 - 1e-9):
            break
        if res.cap_bound:  # a chain of visits, not one target, is too slow at the cap
            caps.append(min(space.v_max, max(caps[-1] * CHAIN_RAISE, v * SLACK * 1.1)))
        elif st is None or 2.0 * v <= caps[-1]:
            break
        else:
            caps.append(min(space.v_max, max(caps[-1] * 1.25, v * SLACK * 1.1)))
        res, p_fail = _search(space.with_cap(caps[-1]), table, decomp, rng, dl, progress)
    if res.ok:
        return res
    return replace(res, message=res.message + hint + _cap_note(space, caps))


__all__ = ["LocalResult", "SampleResult", "needed_speed", "plan_headings", "plan_local", "sample"]
