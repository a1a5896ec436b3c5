"""Local planning: Algorithm 2 for one local task (lines 4-12: targets, GenTree, Con).

``select`` (the order of TarList's targets) is a short tour that meets the windows by the
travel-time estimates (:mod:`stlctl.planner.tour`), a pending ``G`` a visit by its start that
holds the robot to its end; least laxity first on every other attempt (for variety). Targets a
standing constraint walls off are visited after the constraint ends. A vertex inside the target
(shrunk by the optimiser's margin) within its window ends GenTree. Stays (``F G``), patrols
(``G F``) and the end of a local task use a *hold*: the robot waits where it is. An until's φ1
is a constraint from the start of its ATI until the step ``k*`` the robot reaches φ2 (§2.1),
and free after it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from stlctl.deadline import Deadline
from stlctl.decompose import LocalTask
from stlctl.deferred import deferred
from stlctl.planner.direct import direct_way
from stlctl.planner.geodesic import Fields
from stlctl.planner.reach import component
from stlctl.planner.reserve import in_a_passage, room_region, staging_region
from stlctl.planner.rrt import Constraint, Path, edge_ok, gen_tree
from stlctl.planner.space import PlanningSpace, RegionTable
from stlctl.planner.timegrid import grid_spot, grid_way
from stlctl.planner.tour import Visit, nearest_point, tour, travel_steps
from stlctl.planner.waiting import waiting_spot, waiting_way
from stlctl.regions import GapSampler, PlanRegion, PointSampler
from stlctl.stl.fragment import Kind, SubTask

car = deferred("stlctl.planner.car")  # the car's tree (and its curves) for a car only

LOOKAHEAD_MIN = 100  # vertices of a best-effort lookahead tree at least (a quarter budget at most)
LOOKAHEAD_PER_EDGE = 40  # ... and per edge (dk steps) the time to the local task's end leaves
VISIT_PER_EDGE = 100  # a visit's tree: this per edge its window leaves, a quarter budget at least


@dataclass
class Req:
    """A local sub-task being worked on (the TarList entry of eq. 20 with its progress)."""

    st: SubTask
    region: PlanRegion
    hold: PlanRegion | None = None  # R(φ1) of an until
    done: bool = False
    last_hit: int | None = None  # G F progress
    con: int | None = None  # index of an until's φ1 constraint once active
    early: bool = False  # an earlier piece of a split F (D_n), tried when it can be met
    pulled: bool = False  # an until piece before the last: reach φ2 here when it can be

    def window(self) -> tuple[int, int]:
        """(earliest, deadline) for the next visit of the target region."""
        st = self.st
        if st.kind == Kind.F:
            return st.I
        if st.kind == Kind.G:
            return (0, st.I[0])
        assert st.I2 is not None
        if st.kind == Kind.U:
            return (max(st.I2[0], st.I[0]), st.I[1])
        if st.kind == Kind.FG:
            return (0, st.I[1] + st.I2[0])
        lo, _ = st.ati
        e = st.I2[1] - st.I2[0]
        if self.last_hit is None:
            return (lo, lo + e)
        return (self.last_hit + 1, self.last_hit + e + 1)

    def until(self) -> int:
        """The step before which the robot cannot leave for good: a ``G``'s end, a patrol's
        last window."""
        if self.st.kind == Kind.G:
            return self.st.I[1]
        if self.st.kind == Kind.GF:
            assert self.st.I2 is not None
            return self.st.ati[1] - (self.st.I2[1] - self.st.I2[0])
        return 0

    def period(self) -> int:
        """A patrol's ``e`` (``G F[0,e]``): the robot may leave its region and be back within
        it (0 for every other kind)."""
        if self.st.kind == Kind.GF:
            assert self.st.I2 is not None
            return self.st.I2[1] - self.st.I2[0]
        return 0

    @property
    def optional(self) -> bool:
        """An until piece before the last: φ2 may be reached in it, else φ1 holds through; or
        an earlier piece of a split F pulled into this local task (its last piece stays)."""
        if self.early:
            return True
        return self.st.kind == Kind.U and self.st.I2 is not None and self.st.I[1] < self.st.I2[1]

    def stay_from(self) -> int:
        """The earliest step an ``F G``'s stay may begin (``a + c`` of ``F[a,b] G[c,d]``)."""
        if self.st.kind == Kind.FG:
            assert self.st.I2 is not None
            return self.st.I[0] + self.st.I2[0]
        return 0

    def stay(self) -> int:
        """Steps spent in the target after arriving (an ``F G``'s stay)."""
        if self.st.kind == Kind.FG:
            assert self.st.I2 is not None
            return self.st.I2[1] - self.st.I2[0]
        return 0


def requests(subs: Sequence[SubTask], table: RegionTable) -> list[Req]:
    out = []
    for st in subs:
        if st.kind == Kind.GF and st.I2 is not None and st.I2[0] == st.I2[1]:
            st = SubTask(Kind.G, st.ati, st.phi, st.tau, None, st.source)  # e = 0: always
        out.append(Req(st, table.of(st), table.hold(st) if st.kind == Kind.U else None))
    return out


class Attempt:
    """One pass of Alg. 2 lines 4-12 for a local task from ``p0``; :meth:`run` gives the local
    points (Con) or None and the name of the sub-task that failed."""

    def __init__(
        self,
        space: PlanningSpace,
        table: RegionTable,
        task: LocalTask,
        subs: Sequence[SubTask],
        p0: np.ndarray,
        rng: np.random.Generator,
        deadline: Deadline,
        walls: dict[tuple[str, ...], BaseGeometry] | None = None,
        tour: bool = True,
        early: Sequence[SubTask] = (),
        pulled: frozenset[str] = frozenset(),
        came_from: np.ndarray | None = None,
        heading: float = math.nan,
        direct: bool = False,
        fields: Fields | None = None,
    ) -> None:
        self.space, self.table, self.task = space, table, task
        self.fields = fields  # distance fields of the free space (ways around obstacles)
        self.use_tour = tour  # else least laxity first (the v1 order), for variety
        self.direct = direct  # visits try the free space's shortest way before a tree
        self.out_of_reach = False  # a visit failed because the cap cannot reach its target
        self.rng, self.deadline = rng, deadline
        self.reqs = requests(subs, table)
        for st in early:  # earlier pieces of split Fs: met here if they can be (Alg. 2, D_n)
            self.reqs.append(Req(st, table.of(st), early=True))
        for r in self.reqs:  # untils whose last piece failed: reach φ2 in an earlier piece
            lo, hi = r.window()
            r.pulled = r.optional and r.st.kind == Kind.U and r.st.source in pulled and lo <= hi
        self.cons: list[Constraint] = []
        self.path: Path = [(p0.copy(), task.interval[0])]
        self.came_from = came_from  # the point before p0 (the turn there), if any
        self.walls = {} if walls is None else walls  # constrained free space, by labels
        # a car (space.turn_radius > 0): its heading and gear now, the headings it had
        self.heading0 = space.start[2] if math.isnan(heading) else heading
        self.heading, self.gear = self.heading0, 0
        self.heads: list[tuple[int, float]] = []
        self.spaces: dict[tuple[str, ...], PlanningSpace] = {}  # ... as trees' spaces
        self.after: tuple[tuple[PlanRegion, ...], ...] = ()  # the targets after this task

    @property
    def pos(self) -> np.ndarray:
        return self.path[-1][0]

    @property
    def before(self) -> np.ndarray | None:
        """The last point the robot came from that differs from where it is (for turns)."""
        p = self.pos
        for q, _ in reversed(self.path):
            if q[0] != p[0] or q[1] != p[1]:
                return q
        return self.came_from

    @property
    def now(self) -> int:
        return self.path[-1][1]

    def hold(self, until: int) -> bool:
        if until <= self.now:
            return True
        if not edge_ok(self.space, self.cons, self.pos, self.now, self.pos, until):
            return False
        self.path.append((self.pos.copy(), until))
        self.gear = 0
        return True

    def inside(self, region: PlanRegion) -> bool:
        return bool(region.contains(self.pos)[0])

    def activate(self, r: Req) -> None:
        self.cons.append(Constraint(min(self.now, r.st.I[0]), r.st.I[1], r.region))
        r.done = True

    def start_constraints(self) -> str:
        """G sub-tasks whose interval has begun, and untils' φ1, constrain from now on; the
        name of one the robot breaks already, else ""."""
        for r in self.reqs:
            if r.done or r.st.I[0] > self.now:
                continue
            if r.st.kind == Kind.G:
                if not self.inside(r.region):
                    return str(r.st)
                self.activate(r)
            elif r.st.kind == Kind.U and r.con is None:
                assert r.hold is not None
                if not self.inside(r.hold):
                    return str(r.st)
                r.con = len(self.cons)
                self.cons.append(Constraint(r.st.I[0], r.st.I[1], r.hold))
                r.done = r.window()[0] > r.st.I[1]  # φ2 not allowed yet: just φ1
        return ""

    def wanted(self, r: Req) -> bool:
        """Whether to work on ``r`` now: an optional until piece only when φ1 would keep
        another pending target out of reach."""
        if r.done:
            return False
        if not r.optional or r.early or r.pulled:
            return True
        assert r.hold is not None
        others = [o for o in self.reqs if not o.done and not o.optional]
        return any(not shapely.intersects(o.region.shrunk, r.hold.shrunk) for o in others)

    def run(
        self, next_subs: Sequence[SubTask] = (), ahead: Sequence[SubTask] = ()
    ) -> tuple[np.ndarray | None, str]:
        """Con of the attempt's path, or None and the sub-task that failed; ``ahead``: targets
        of the next local task to head for at the end (else its most urgent one)."""
        self.after = self.targets_after(ahead or next_subs)
        while True:
            why = self.start_constraints()
            if why:
                return None, why
            pending = [r for r in self.reqs if self.wanted(r)]
            if not pending:
                break
            if self.deadline.expired():
                return None, "time limit"
            r, target = self.select(pending)
            if not self.visit(r, target):
                if not r.optional:
                    return None, str(r.st)
                r.done = True  # φ1 holds through the piece instead
            elif not self.settle(r, pending):
                return None, str(r.st)
        self.lookahead(ahead or next_subs)
        if not self.hold(self.task.interval[1]) and not self.make_room(self.task.interval[1]):
            return None, "hold until the local task's end"
        return self.con(), ""

    def targets_after(self, subs: Sequence[SubTask]) -> tuple[tuple[PlanRegion, ...], ...]:
        """The pieces of each target of ``subs`` (the next local task's, or those the task
        must end within reach of) the tour's last union heads for: one a stay in the far
        piece of a union leaves out of reach in time (wide seed 340: a stay in the cliff
        pocket, then a stay in the bay next to the well and a deadline far left)."""
        out = []
        for r in requests(subs, self.table):
            if not r.optional and r.region.sampler is not None:
                out.append(self.table.pieces(r.st))
        return tuple(out)

    def laxity(self, r: Req) -> float:
        _, late = r.window()
        eta = 0 if self.inside(r.region) else travel_steps(self.space, r.region.distance(self.pos))
        return late - self.now - eta

    def walled_off(self, r: Req, late: int) -> bool:
        """Whether constraints standing until ``late`` wall ``r``'s target off from here."""
        limits = [c.region for c in self.cons if c.hi >= late and c.lo <= self.now + 1]
        if not limits or self.inside(r.region):
            return False
        part = component(self.walled(limits)[1], self.pos)
        return not bool(shapely.intersects(part, r.region.shrunk))

    def walled(self, limits: Sequence[PlanRegion]) -> tuple[tuple[str, ...], BaseGeometry]:
        """The free space inside ``limits``, the regions of standing constraints (cached by
        their labels, prepared), and its key."""
        key = tuple(sorted({c.label for c in limits}))
        if key not in self.walls:
            free = self.space.free
            for c in limits:
                free = free.intersection(c.shrunk)
            shapely.prepare(free)
            self.walls[key] = free
        return key, self.walls[key]

    def tree_space(self, late: int) -> PlanningSpace:
        """The planning space of a tree grown until ``late``: its free space (sampled and
        checked edge by edge) inside the regions of the constraints that stand from now to
        ``late`` (a region to avoid is a wall the whole time: no sample is wasted in it)."""
        limits = [c.region for c in self.cons if c.hi >= late and c.lo <= self.now + 1]
        if not limits:
            return self.space
        key, free = self.walled(limits)
        if key not in self.spaces:
            s = self.space
            cores = s.free_sampler.cores.geom if isinstance(s.free_sampler, GapSampler) else None
            sampler = PointSampler.of(free) if cores is None else GapSampler(free, cores)
            self.spaces[key] = replace(s, free=free, free_sampler=sampler)
        return self.spaces[key]

    def select(self, pending: list[Req]) -> tuple[Req, PlanRegion]:
        """The next target (the request and the piece of its region to aim at)."""
        cand = [r for r in pending if not self.walled_off(r, r.window()[1])] or pending
        if self.use_tour:  # a G pending is a visit by its start, held to its end
            visits = [self.as_visit(r) for r in cand]
            order = tour(self.space, self.pos, self.now, visits, self.after)
            first = cand[order[0][0]]
            if len(order) > 1 and first.period() > 0 and first.last_hit == self.now:
                # a patrol hit now, its stay already as long as the others allow: the tour
                # would visit it again one step later, and again (wide seed 175: 400 tours
                # of one step each); go on to the visit after it instead
                return cand[order[1][0]], order[1][1]
            return first, order[0][1]
        r = min(cand, key=self.laxity)
        return r, r.region

    def as_visit(self, r: Req) -> Visit:
        """``r`` as a visit of the tour (a G pending is a visit by its start, held to its end)."""
        lo, hi = r.window()
        pieces = self.table.pieces(r.st)
        return Visit(lo, hi, pieces, r.stay(), r.until(), r.stay_from(), r.period())

    def visit(self, r: Req, target: PlanRegion) -> bool:
        """Reach ``target`` within ``r``'s window (at once if already inside)."""
        early, late = r.window()
        early = max(early, self.now)
        if late < self.now or r.region.sampler is None:
            return False
        reach = self.space.v_cap * self.space.tau * (late - self.now)
        if target.distance(self.pos) > reach:
            target = r.region  # the tour's piece is out of reach: any piece will do
        if r.region.distance(self.pos) > reach:
            self.out_of_reach = True
            return False  # out of reach at the planner's speed: no tree can help
        if self.inside(r.region) and (
            r.st.kind in (Kind.G, Kind.FG) or early == self.now or self.hold(early)
        ):
            return True
        if not self.wait_out(target, late):
            return False
        s = self.tree_space(late)
        edges = math.ceil((late - self.now) / s.dk)  # a short window: a smaller tree, another
        budget = max(s.tree_budget // 4, VISIT_PER_EDGE * edges)  # attempt sooner
        if budget < s.tree_budget:
            s = replace(s, tree_budget=budget)
        # the free space's shortest way: the path on direct attempts; on every attempt, the
        # test whether the cap (not the tree) keeps the target out of reach
        seg, slow = direct_way(
            s, self.pos, self.now, target, max(early, self.now), late, self.cons, self.before
        )
        if slow and target is r.region and s.v_cap < s.v_max * (1 - 1e-9):
            self.out_of_reach = True  # the shortest way is too long at the cap: raise it
            return False  # (an estimate, never the last word at v_max: the tree tries)
        if not self.direct:
            seg = None
        elif seg is None and s.others and not slow:  # blocked by another robot: wait for it
            seg = waiting_way(
                s, self.pos, self.now, target, max(early, self.now), late, self.cons, self.before
            )
        if seg is None:
            seg = self.grow(target, max(early, self.now), late, space=s)
        if seg is None and s.others and not slow:  # the tree failed among others: the grid
            seg = grid_way(s, self.pos, self.now, target, max(early, self.now), late, self.cons)
        if seg is None:
            return False
        self.path.extend(seg)
        return True

    def wait_out(self, target: PlanRegion, late: int) -> bool:
        """Hold while a standing constraint the target lies outside of keeps the robot in its
        region (no tree can leave it before it ends); False if that is past ``late``."""
        until = self.now
        for c in self.cons:
            standing = c.lo <= self.now + 1 and c.hi > self.now
            if standing and not shapely.intersects(c.region.shrunk, target.shrunk):
                until = max(until, c.hi)
        if until == self.now:
            return True
        return until < late and self.hold(until)

    def settle(self, r: Req, pending: list[Req]) -> bool:
        """What reaching ``r``'s target at ``now`` does: done, a constraint, a stay or a patrol
        visit."""
        k, st = self.now, r.st
        if st.kind == Kind.F:
            r.done = True
        elif st.kind == Kind.G:
            self.activate(r)
        elif st.kind == Kind.U:  # k* = k: φ1 is free from here on
            assert r.con is not None
            c = self.cons[r.con]
            self.cons[r.con] = Constraint(c.lo, k, c.region)
            r.done = True
        elif st.kind == Kind.FG:
            assert st.I2 is not None
            t1 = max(st.I[0], k - st.I2[0])
            if not self.hold(t1 + st.I2[1]):
                return False
            r.done = True
        else:
            self.patrol(r, pending)
        return True

    def patrol(self, r: Req, pending: list[Req]) -> None:
        """A G F visit at ``now``: stay as long as the next windows and the others allow."""
        st = r.st
        assert st.I2 is not None
        k, hi, e = self.now, st.ati[1], st.I2[1] - st.I2[0]
        r.last_hit = k
        stay = min(hi - e, k + e + 1)
        for other in pending:
            if other is not r:
                d = self.way_to(other.region)
                stay = min(stay, other.window()[1] - (travel_steps(self.space, d) or self.space.dk))
        if stay > k and self.space.turned_paths:
            stay = self.leave_in_time(r, pending, stay)
        if stay > k and self.hold(stay):
            r.last_hit = stay
        if r.last_hit >= hi - e:
            r.done = True

    def leave_in_time(self, r: Req, pending: list[Req], stay: int) -> int:
        """The latest step up to ``stay`` at which a robot that turns in place before its
        edges (:attr:`PlanningSpace.turned_paths`) may leave patrol ``r``'s target so that the
        tour of the other pending targets, each way driven after its turn in place
        (:meth:`PlanningSpace.corner_steps` from the heading before), is no later than leaving
        now.  Each other target's own deadline alone (:meth:`patrol`) misses a chain: wide
        seed 511 stayed at the ramp until the way to the pier still fitted, and the pit's
        window after the pier then left no time for the 175-degree turn there (a
        forward-only robot at 0.55 rad/s; the tree's path that dropped the turn was a plan
        IPOPT found infeasible, four times)."""
        others = [o for o in pending if o is not r and not o.done]
        if not others:
            return stay
        s, k = self.space, self.now
        visits = [self.as_visit(o) for o in others]
        order = tour(s, self.pos, k, visits, self.after)
        heading0 = s.root_heading(self.pos, self.before)

        def late(leave: int) -> int:
            p, t, h, worst = self.pos, leave, heading0, -(10**9)
            for i, piece in order:
                v = visits[i]
                d, q = nearest_point(piece, p)
                if d > 0.0:
                    t += travel_steps(s, d) + s.corner_steps(h, q - p)
                    h = math.atan2(q[1] - p[1], q[0] - p[0])
                t = max(t, v.early)
                worst = max(worst, t - v.late)
                t = max(t, v.stay_from) + v.stay
                if v.period <= 0:
                    t = max(t, v.until)
                p = q
            return worst

        allowed = max(0, late(k))
        if late(stay) <= allowed:
            return stay
        lo, hi = k, stay  # late(lo) <= allowed < late(hi); late grows with the step left
        while hi - lo > 1:
            mid = (lo + hi) // 2
            lo, hi = (mid, hi) if late(mid) <= allowed else (lo, mid)
        return lo

    def way_to(self, region: PlanRegion) -> float:
        """The length of the way from here to ``region``: the straight line, or the way
        through the free space where the distance fields know it and it is longer (a patrol
        left by the straight line for a target behind a wall came too late: wide seed 474,
        12 m straight, 17 m round a U-shaped room)."""
        d = region.distance(self.pos)
        if self.fields is None or d <= 0.0 or not math.isfinite(d):
            return d
        return max(d, self.fields.way(self.pos, region.shrunk))

    def lookahead(self, next_subs: Sequence[SubTask]) -> None:
        """With every local sub-task met before the local task ends, head for the most urgent
        target of the next local task instead of waiting (the paper's horizon ξ_ı + λ1); a
        team robot (``space.stage > 0``) heads for a free spot next to it instead, so that a
        shared goal is not a waiting room (:func:`staging_region`)."""
        k1 = self.task.interval[1]
        if not next_subs or self.now >= k1:
            return
        ahead = [r for r in requests(next_subs, self.table) if r.region.sampler is not None]
        if not ahead:
            return
        r = min(
            ahead,
            key=lambda r: r.window()[1] - travel_steps(self.space, r.region.distance(self.pos)),
        )
        target, early = r.region, self.now
        if self.space.stage > 0:  # a team: wait near the target, not in it (issue 23)
            s = self.space
            body = s.radius + s.margin
            spot = staging_region(r.region, self.pos, s.stage, body, s.margin, s.free)
            passage = spot is not None and in_a_passage(spot, s.free, body)
            if passage and self.hold(k1):  # the goal's band is a passage: wait here instead
                return
            target = spot or r.region
            if self.inside(target) and self.hold(k1):
                return
            early = k1  # a spot the robot can wait at until k1, clear of the others
        elif self.inside(r.region):
            return
        if self.space.stage > 0:  # the team's spot near the target, from k1: a free point
            seg = waiting_spot(  # of it reached directly (waiting for others), else a tree
                self.space, self.pos, self.now, target, k1, self.cons, self.rng, self.before
            )
            if seg is None:
                seg = self.grow(target, early, k1, best_effort=True, space=self.ahead_space(k1))
        else:
            seg = None if self.space.turn_radius > 0.0 else self.straight_towards(target, k1)
        if seg is None and self.space.stage <= 0:  # a best-effort tree
            seg = self.grow(target, early, k1, best_effort=True, space=self.ahead_space(k1))
        if seg:
            self.path.extend(seg)

    def ahead_space(self, k1: int) -> PlanningSpace:
        """The space of a best-effort lookahead tree until ``k1``: its budget scaled to the
        edges ``k1`` leaves room for (a quarter budget at most), for one robot and a team
        robot alike (a team's tree that cannot reach the spot -- a hold still to keep -- spent
        the whole quarter: patrol-meet 0.6 s CPU of 2 s per such tree); one robot's in the
        :meth:`tree_space` of its standing constraints."""
        s = self.tree_space(k1) if self.space.stage <= 0 else self.space
        edges = math.ceil((k1 - self.now) / s.dk)
        budget = min(s.tree_budget, max(LOOKAHEAD_MIN, LOOKAHEAD_PER_EDGE * edges) * 4)
        return replace(s, tree_budget=budget) if budget < s.tree_budget else s

    def make_room(self, k1: int) -> bool:
        """A team robot (``space.stage > 0``) that cannot wait where it is until ``k1`` (another
        robot passes there) moves to a spot within ``stage`` m where it can, keeping every
        constraint; False when there is none (or for one robot)."""
        if self.space.stage <= 0 or self.now >= k1:
            return False
        near = room_region(self.pos, self.space.stage, self.space.free)
        if near is None:
            return False
        seg = waiting_spot(
            self.space, self.pos, self.now, near, k1, self.cons, self.rng, self.before
        )
        if seg is None:
            seg = grid_spot(self.space, self.pos, self.now, near, k1, self.cons)
        if seg is None:
            seg = self.grow(near, k1, k1)
        if not seg:
            return False
        self.path.extend(seg)
        return self.hold(k1)

    def grow(
        self,
        target: PlanRegion,
        early: int,
        late: int,
        best_effort: bool = False,
        space: PlanningSpace | None = None,
    ) -> Path | None:
        """GenTree from where the robot is, in ``space`` (default the attempt's): :func:`gen_tree`,
        or for a car (``turn_radius > 0``) :func:`car_tree` from its heading and gear, whose
        headings are kept."""
        s = self.space if space is None else space
        if s.turn_radius <= 0.0:
            return gen_tree(
                s, self.pos, self.now, target, early, late, self.cons, self.rng, self.deadline,
                best_effort=best_effort, came_from=self.before,
            )  # fmt: skip
        found = car.car_tree(
            s, self.pos, self.now, self.heading, self.gear, target, early, late, self.cons,
            self.rng, self.deadline, best_effort=best_effort,
        )  # fmt: skip
        if found is None:
            return None
        self.heads.extend(zip((k for _, k in found.path), found.headings.tolist(), strict=True))
        self.heading, self.gear = float(found.headings[-1]), found.gear
        return found.path

    def headings(self) -> np.ndarray:
        """A car's heading at each step of the local task (that of its last tree vertex at or
        before the step; holds keep it), continuous across trees."""
        k0, k1 = self.task.interval
        grid = np.arange(k0, k1 + 1)
        if not self.heads:
            return np.full(len(grid), self.heading0)
        ks = np.array([k for k, _ in self.heads])
        hs = np.array([h for _, h in self.heads])
        idx = np.searchsorted(ks, grid, side="right") - 1
        return np.where(idx >= 0, hs[np.maximum(idx, 0)], self.heading0)

    def straight_towards(self, region: PlanRegion, k1: int) -> Path | None:
        """A straight drive at the cap towards the nearest point of ``region`` for as far as
        ``k1`` allows (after the turn there, with ``turn_time``), held to ``k1``, when it is
        free and meets the constraints; else None (a best-effort tree then).  Not from the
        start position (its heading) nor for robots whose edges steer turns."""
        s, p = self.space, self.pos
        if s.steer_turns or (p[0] == s.start[0] and p[1] == s.start[1]):
            return None
        d, q = nearest_point(region, p)
        if not 0.0 < d < np.inf:
            return None
        k0 = self.now + s.turn_steps(self.before, p, q)
        reach = s.v_cap * s.tau * (k1 - k0)
        if reach <= 1e-9:
            return None
        p1 = p + min(1.0, reach / d) * (q - p)
        k_arr = min(k1, k0 + max(1, math.ceil(min(d, reach) / (s.v_cap * s.tau) - 1e-9)))
        legs = [(p, self.now, p, k0), (p, k0, p1, k_arr), (p1, k_arr, p1, k1)]
        if not s.edge_free(p, p1) or not all(
            edge_ok(s, self.cons, a, ka, b, kb) for a, ka, b, kb in legs if kb > ka
        ):
            return None
        out: Path = [(p.copy(), k0)] if k0 > self.now else []
        out.append((p1, k_arr))
        if k1 > k_arr:
            out.append((p1.copy(), k1))
        return out

    def con(self) -> np.ndarray:
        """Con: linear interpolation at tau; holds repeat a step, keep the last vertex per step."""
        k0, k1 = self.task.interval
        ks = np.array([k for _, k in self.path], dtype=float)
        ps = np.array([p for p, _ in self.path])
        grid = np.arange(k0, k1 + 1, dtype=float)
        keep = np.r_[ks[1:] != ks[:-1], True]
        ks, ps = ks[keep], ps[keep]
        return np.c_[np.interp(grid, ks, ps[:, 0]), np.interp(grid, ks, ps[:, 1])]


__all__ = ["Attempt", "Req", "requests"]
