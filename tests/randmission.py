"""Seeded random missions in the planning fragment (eq. 4), each with a witness trajectory.

``random_mission(seed)`` returns a mission mapping as a user's YAML gives it (DESIGN §1):
a box, L- or U-shaped workspace, up to 40 obstacles (boxes, polygons, circles), regions that
overlap, and a spec that is a conjunction of every sub-task kind of the fragment (``F``, ``G``
-- a stay, or an avoidance ``G !p`` --, ``U``, ``F G``, ``G F``) over state formulas with
``& | !``.  Nested sub-tasks get application time intervals that do not overlap (Assumption 2),
so every mission is in today's fragment.

The design is witness-first: the generator drives a stop-and-turn unicycle (turn in place at
0.8 omega_max, drive at 0.5 v_max) from the start through one point of each target, and then
sets the windows around the witness's visits, puts obstacles at least ``radius + 0.25`` away
from its path and regions to avoid at least ``radius + 0.2`` away.  ``random_case(seed)``
returns the mission with that witness (states and controls of eq. 23), so every random mission
is feasible by construction, and the witness can be checked too.

With ``fragment_only=False`` the specs go beyond today's fragment (docs/design.md, "beyond the
fragment"), still with a witness: nested sub-tasks whose ATIs overlap, disjunctions of temporal
sub-tasks (``F[a,b] p | F[a,b] decoy``), a true until whose φ1 region (a door) lies on the
witness's path after it reached φ2, and responses ``G[a,b] (!p | F[0,e] q)`` and
``G[a,b] (q | F[0,e] q)`` with e the longest wait the witness needs.

With ``wide=True`` (issue 22; a seed family of its own, so ``wide=False`` draws the missions
it always drew) each mission also draws: a forward-only robot (``v: [0, v_max]``; the witness
never reverses, it turns in place), a slow one (v_max 0.2-0.5 m/s), slow turns (omega_max
0.4-0.6 rad/s), a long horizon (a late last target puts K in 2000-5000), exact-time windows
(``G[t,t] p``, ``F[t,t] G[c,c+d] p``), shuttle patrols ``G[a,g] F[0,e] p`` whose period e is
1.0-1.25 times the witness's cycle to a second target and back, and walls across the witness's
path with a door of ``2 radius + 10 cm`` (the witness passes it ``radius + 5 cm`` from both
sides).  Each appears in ``RandomCase.kinds`` (``G=``, ``FG=``, ``GF~``, ``forward-only``,
``slow``, ``turn<=0.6``, ``K>=2000``, ``door``).

Coordinates are built in a canonical frame (the L's corner and the U's base at the bottom
left) and mapped to the final one by one of the eight symmetries of the square and a shift.
The module imports nothing from ``stlctl``.
"""

from __future__ import annotations

import itertools
import math
import random
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry import box as sbox

TAUS = (0.05, 0.08, 0.1, 0.125, 0.15, 0.2)
OBSTACLE_CLEARANCE = 0.25  # witness path to obstacles, beyond the radius (m)
AVOID_CLEARANCE = 0.2  # witness path to regions it must avoid, beyond the radius (m)
TARGET_DEPTH = 0.2  # how deep inside its target region the witness's visit point lies (m)
DRIVE = 0.5  # the witness drives at this fraction of v_max
TURN = 0.8  # and turns in place at this fraction of omega_max
MAX_OBSTACLES = 40
MAX_HORIZON_S = 100.0
MAX_K = 1200
WIDE_MAX_HORIZON_S = 1000.0  # the widened generator (``wide=True``) plans up to this
WIDE_MAX_K = 5000
LONG_K = (2000, 5000)  # a long-horizon wide mission's K is drawn from this range
DOOR_SLACK = 0.1  # a narrow door's gap is the robot's diameter plus this (m)

_NAMES = (
    "dock",
    "bay",
    "well",
    "yard",
    "gate",
    "hall",
    "pad",
    "lab",
    "shed",
    "pier",
    "nest",
    "cove",
    "den",
    "ramp",
    "deck",
    "loft",
    "barn",
    "mill",
    "vault",
    "pond",
    "pit",
    "moat",
    "marsh",
    "reef",
    "cliff",
    "ridge",
    "dune",
    "crag",
)

Shape = tuple[str, tuple[float, ...]]  # ("box", (x0, y0, x1, y1)) | ("circle", (cx, cy, r)) |
# ("polygon", (x0, y0, x1, y1, ...)) in the canonical frame


@dataclass(frozen=True)
class Witness:
    """A trajectory of eq. (23) that satisfies the mission: ``t`` (K+1,), ``states`` (K+1, 3),
    ``controls`` (K, 2)."""

    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray


@dataclass(frozen=True)
class RandomCase:
    """A random mission mapping, its witness and what it is made of."""

    seed: int
    mission: dict[str, Any]
    witness: Witness
    kinds: tuple[str, ...]  # one entry per sub-task: F, G, G!, U, FG, GF (and, wide: G=, FG=,
    # GF~) followed by the mission's wide features (forward-only, slow, turn<=0.6, K>=2000, door)
    workspace_kind: str  # box, L, U


# --------------------------------------------------------------------------------------------
# geometry in the canonical frame


def _r(x: float, nd: int = 3) -> float:
    return round(float(x), nd)


def _geom(s: Shape) -> Polygon:
    kind, p = s
    if kind == "box":
        return sbox(*p)
    if kind == "circle":
        return Point(p[0], p[1]).buffer(p[2], quad_segs=32)
    return Polygon(list(zip(p[0::2], p[1::2], strict=True)))


def _distance(s: Shape, g: Any) -> float:
    """Distance from geometry ``g`` to the shape (0 on contact), exact for circles."""
    kind, p = s
    if kind == "circle":
        return max(0.0, g.distance(Point(p[0], p[1])) - p[2])
    return float(_geom(s).distance(g))


def _depth(s: Shape, x: float, y: float) -> float:
    """Signed distance of a point to the shape's boundary, positive inside."""
    kind, p = s
    if kind == "circle":
        return p[2] - math.hypot(x - p[0], y - p[1])
    g = _geom(s)
    pt = Point(x, y)
    d = g.exterior.distance(pt)
    return d if g.covers(pt) else -d


@dataclass
class _Workspace:
    kind: str
    rects: list[tuple[float, float, float, float]]
    outline: list[tuple[float, float]]
    hubs: dict[tuple[int, int], tuple[float, float]]  # (i, j) -> a point in rects i and j
    W: float
    H: float

    @property
    def geom(self) -> Polygon:
        return Polygon(self.outline)

    def rects_of(self, x: float, y: float, er: float) -> list[int]:
        return [
            i
            for i, (x0, y0, x1, y1) in enumerate(self.rects)
            if x0 + er - 1e-3 <= x <= x1 - er + 1e-3 and y0 + er - 1e-3 <= y <= y1 - er + 1e-3
        ]  # the tolerance covers points rounded to mm after sampling

    def sample(self, rng: random.Random, er: float) -> tuple[float, float]:
        areas = [max(0.0, (x1 - x0 - 2 * er) * (y1 - y0 - 2 * er)) for x0, y0, x1, y1 in self.rects]
        x0, y0, x1, y1 = rng.choices(self.rects, weights=areas)[0]
        return _r(rng.uniform(x0 + er, x1 - er)), _r(rng.uniform(y0 + er, y1 - er))

    def route(
        self, p: tuple[float, float], q: tuple[float, float], er: float
    ) -> list[tuple[float, float]]:
        """Points after ``p`` up to ``q``; each leg inside one eroded rectangle (convex)."""
        rp, rq = self.rects_of(*p, er), self.rects_of(*q, er)
        best: list[int] | None = None
        for i in rp:
            for j in rq:
                chain = self._chain(i, j)
                if best is None or len(chain) < len(best):
                    best = chain
        assert best is not None, (p, q)
        via = [self.hubs[(min(a, b), max(a, b))] for a, b in itertools.pairwise(best)]
        return [*via, q]

    def _chain(self, i: int, j: int) -> list[int]:
        if i == j:
            return [i]
        if (min(i, j), max(i, j)) in self.hubs:
            return [i, j]
        return [i, 0, j]  # the U: arms 1 and 2 meet through the base 0


def _workspace(rng: random.Random) -> _Workspace:
    kind = rng.choices(["box", "L", "U"], weights=[0.4, 0.35, 0.25])[0]
    if kind == "box":
        W, H = _r(rng.uniform(4.5, 13.0), 2), _r(rng.uniform(4.0, 10.0), 2)
        return _Workspace(kind, [(0, 0, W, H)], [(0, 0), (W, 0), (W, H), (0, H)], {}, W, H)
    if kind == "L":
        W, H = _r(rng.uniform(7.0, 15.0), 2), _r(rng.uniform(6.0, 12.0), 2)
        tx, ty = _r(rng.uniform(2.0, 0.55 * W), 2), _r(rng.uniform(2.0, 0.55 * H), 2)
        outline = [(0, 0), (W, 0), (W, ty), (tx, ty), (tx, H), (0, H)]
        rects = [(0, 0, W, ty), (0, 0, tx, H)]
        return _Workspace(kind, rects, outline, {(0, 1): (tx / 2, ty / 2)}, W, H)
    W, H = _r(rng.uniform(8.0, 16.0), 2), _r(rng.uniform(6.0, 12.0), 2)
    t1, t2 = _r(rng.uniform(2.0, 0.35 * W), 2), _r(rng.uniform(2.0, 0.35 * W), 2)
    ty = _r(rng.uniform(2.0, 0.5 * H), 2)
    outline = [(0, 0), (W, 0), (W, H), (W - t2, H), (W - t2, ty), (t1, ty), (t1, H), (0, H)]
    rects = [(0, 0, W, ty), (0, 0, t1, H), (W - t2, 0, W, H)]
    hubs = {(0, 1): (t1 / 2, ty / 2), (0, 2): (W - t2 / 2, ty / 2)}
    return _Workspace(kind, rects, outline, hubs, W, H)


def _star(rng: random.Random, cx: float, cy: float, rmin: float, rmax: float) -> Shape:
    n = rng.randint(3, 7)
    # keep the corners apart in angle so that the polygon is not a sliver
    angles = [i * 2 * math.pi / n + rng.uniform(-0.3, 0.3) * math.pi / n for i in range(n)]
    off = rng.uniform(0, 2 * math.pi)
    pts: list[float] = []
    for a in angles:
        rr = rng.uniform(rmin, rmax)
        pts += [_r(cx + rr * math.cos(a + off)), _r(cy + rr * math.sin(a + off))]
    return ("polygon", tuple(pts))


def _random_shape(
    rng: random.Random, cx: float, cy: float, size: float, kinds: tuple[float, float, float]
) -> Shape:
    """A box, circle or star-shaped polygon of about ``size`` (half-width) around (cx, cy)."""
    kind = rng.choices(["box", "circle", "polygon"], weights=kinds)[0]
    if kind == "box":
        w, h = size * rng.uniform(0.5, 1.3), size * rng.uniform(0.5, 1.3)
        return ("box", (_r(cx - w), _r(cy - h), _r(cx + w), _r(cy + h)))
    if kind == "circle":
        return ("circle", (_r(cx), _r(cy), _r(size)))
    return _star(rng, cx, cy, 0.6 * size, 1.3 * size)


def _inside_workspace(s: Shape, ws: _Workspace, gap: float = 0.02) -> bool:
    g = ws.geom
    kind, p = s
    if kind == "circle":
        c = Point(p[0], p[1])
        return g.covers(c) and g.exterior.distance(c) >= p[2] + gap
    sg = _geom(s)
    return sg.is_valid and sg.area > 1e-3 and g.buffer(-gap).covers(sg)


def _region_around(
    rng: random.Random, ws: _Workspace, x: float, y: float, *, depth: float = TARGET_DEPTH
) -> Shape:
    """A region (inside the workspace) that holds (x, y) at least ``depth`` inside."""
    for _ in range(40):
        size = rng.uniform(0.35, 1.1)
        off = max(0.0, size - depth - 0.1)
        cx, cy = x + rng.uniform(-off, off) * 0.7, y + rng.uniform(-off, off) * 0.7
        s = _random_shape(rng, cx, cy, size, (0.4, 0.3, 0.3))
        if _inside_workspace(s, ws) and _depth(s, x, y) >= depth:
            return s
    return ("circle", (_r(x), _r(y), 0.3))


# --------------------------------------------------------------------------------------------
# the witness


@dataclass
class _Driver:
    """A stop-and-turn unicycle: in-place turns, straight drives, waits (controls of eq. 23)."""

    x: float
    y: float
    th: float
    tau: float
    v_max: float
    w_max: float
    controls: list[tuple[float, float]] = field(default_factory=list)
    path: list[tuple[float, float]] = field(default_factory=list)

    @property
    def k(self) -> int:
        return len(self.controls)

    def go(self, q: tuple[float, float]) -> None:
        dx, dy = q[0] - self.x, q[1] - self.y
        L = math.hypot(dx, dy)
        if L < 1e-9:
            return
        dth = math.remainder(math.atan2(dy, dx) - self.th, 2 * math.pi)
        n = math.ceil(abs(dth) / (TURN * self.w_max * self.tau) - 1e-9)
        if n > 0:
            self.controls += [(0.0, dth / (n * self.tau))] * n
            self.th += dth
        n = max(1, math.ceil(L / (DRIVE * self.v_max * self.tau) - 1e-9))
        self.controls += [(L / (n * self.tau), 0.0)] * n
        self.x, self.y = q
        self.path.append(q)

    def wait(self, until: int) -> None:
        if until > self.k:
            self.controls += [(0.0, 0.0)] * (until - self.k)


def _simulate(start: tuple[float, float, float], u: np.ndarray, tau: float) -> np.ndarray:
    X = np.empty((len(u) + 1, 3))
    X[0] = start
    for k, (v, w) in enumerate(u):
        x, y, th = X[k]
        X[k + 1] = (x + tau * v * math.cos(th), y + tau * v * math.sin(th), th + tau * w)
    return X


# --------------------------------------------------------------------------------------------
# symmetry of the final frame


@dataclass(frozen=True)
class _Frame:
    fx: bool
    fy: bool
    swap: bool
    W: float
    H: float
    ox: float
    oy: float

    def pt(self, x: float, y: float) -> tuple[float, float]:
        if self.fx:
            x = self.W - x
        if self.fy:
            y = self.H - y
        if self.swap:
            x, y = y, x
        return (_r(x + self.ox, 6), _r(y + self.oy, 6))

    def heading(self, th: float) -> float:
        if self.fx:
            th = math.pi - th
        if self.fy:
            th = -th
        if self.swap:
            th = math.pi / 2 - th
        return math.remainder(th, 2 * math.pi)

    @property
    def mirrored(self) -> bool:
        return self.fx ^ self.fy ^ self.swap

    def shape(self, s: Shape) -> dict[str, Any]:
        kind, p = s
        if kind == "circle":
            return {"circle": {"center": list(self.pt(p[0], p[1])), "radius": p[2]}}
        if kind == "box":
            (ax, ay), (bx, by) = self.pt(p[0], p[1]), self.pt(p[2], p[3])
            return {"box": [min(ax, bx), min(ay, by), max(ax, bx), max(ay, by)]}
        return {"polygon": [list(self.pt(x, y)) for x, y in zip(p[0::2], p[1::2], strict=True)]}


# --------------------------------------------------------------------------------------------
# the mission


def _fmt(k: int, tau: float) -> str:
    return f"{round(k * tau, 9):.10g}"


def _paren(phi: str) -> str:
    return phi if phi.replace("!", "").isidentifier() else f"({phi})"


@dataclass
class _Builder:
    rng: random.Random
    ws: _Workspace
    tau: float
    radius: float
    names: list[str] = field(default_factory=list)
    regions: dict[str, Shape] = field(default_factory=dict)

    def name(self) -> str:
        base = self.rng.choice(_NAMES)
        n = sum(1 for x in self.names if x.rstrip("0123456789") == base)
        nm = base if n == 0 else f"{base}{n + 1}"
        self.names.append(nm)
        return nm

    def add(self, s: Shape) -> str:
        nm = self.name()
        self.regions[nm] = s
        return nm

    def steps(self, seconds: float) -> int:
        return max(1, round(seconds / self.tau))

    def target(self, x: float, y: float) -> str:
        """A state formula true at (x, y) with margin: p, p & q, p | q or p & !q."""
        rng = self.rng
        p = self.add(_region_around(rng, self.ws, x, y))
        form = rng.choices(["p", "and", "or", "andnot"], weights=[0.55, 0.15, 0.15, 0.15])[0]
        if form == "and":
            return f"{p} & {self.add(_region_around(rng, self.ws, x, y))}"
        if form == "or":
            ox, oy = self.ws.sample(rng, 0.4)
            q = self.add(_region_around(rng, self.ws, ox, oy))
            return f"{p} | {q}" if rng.random() < 0.5 else f"{q} | {p}"
        if form == "andnot":
            for _ in range(30):
                size = rng.uniform(0.3, 0.8)
                a = rng.uniform(0, 2 * math.pi)
                d = size + rng.uniform(0.3, 0.6)
                s = _random_shape(
                    rng, x + d * math.cos(a), y + d * math.sin(a), size, (0.4, 0.3, 0.3)
                )
                if _inside_workspace(s, self.ws) and _depth(s, x, y) <= -0.25:
                    return f"{p} & !{self.add(s)}"
        return p


def random_mission(seed: int, *, fragment_only: bool = True, wide: bool = False) -> dict[str, Any]:
    """A random mission mapping (DESIGN §1) for ``seed``; see :func:`random_case`."""
    return random_case(seed, fragment_only=fragment_only, wide=wide).mission


def random_case(seed: int, *, fragment_only: bool = True, wide: bool = False) -> RandomCase:
    """The random mission of ``seed`` with its witness trajectory.

    ``fragment_only`` (the default) keeps the spec in today's planning fragment (Assumption 2
    holds); with ``False``, nested sub-tasks may also overlap in time (the witness still
    satisfies them).  ``wide=True`` draws from the widened generator, a separate family of
    seeds (the missions of ``wide=False`` are unchanged): see :func:`_wide_robot`.
    """
    tag = "wide" if wide else "mission"
    rng = random.Random(f"stlctl-random-{tag}-{seed}")
    for _ in range(200):
        case = _attempt(rng, seed, fragment_only, wide)
        if case is not None:
            return case
    raise RuntimeError(f"no random mission for seed {seed}")  # pragma: no cover


@dataclass(frozen=True)
class _WideDraw:
    """What a wide mission is made of, drawn once per mission."""

    forward_only: bool  # v in [0, v_max]: the stop-and-turn witness never reverses
    slow: bool  # v_max in [0.2, 0.5] m/s
    low_turn: bool  # omega_max in [0.4, 0.6] rad/s
    long: bool  # a late sub-task puts K in LONG_K
    doors: int  # walls across the witness's path with a gap of 2 radius + DOOR_SLACK
    exact: float  # chance that a stay (G, F G) gets an exact time: G[t,t] p, F[t,t] G[0,d] p
    shuttle: float  # weight of the shuttle patrol (period close to the witness's cycle time)


def _wide_robot(
    rng: random.Random,
) -> tuple[float, float, float, float, float, _WideDraw]:
    """tau, v_min, v_max, omega_max, radius and the wide features of one mission (issue 22):
    forward-only robots, slow robots, low turn rates, long horizons, narrow doors, exact-time
    windows and patrols whose period is close to the witness's travel time."""
    d = _WideDraw(
        forward_only=rng.random() < 0.4,
        slow=rng.random() < 0.4,
        low_turn=rng.random() < 0.4,
        long=rng.random() < 0.3,
        doors=rng.choices([0, 1, 2], weights=[0.6, 0.3, 0.1])[0],
        exact=0.4,
        shuttle=0.2,
    )
    tau = rng.choice((0.05, 0.08, 0.1)) if d.long else rng.choice(TAUS)
    v_max = _r(rng.uniform(0.2, 0.5), 2) if d.slow else _r(rng.uniform(0.5, 2.5), 2)
    v_min = 0.0 if d.forward_only else -v_max if rng.random() < 0.7 else -_r(0.5 * v_max, 2)
    w_max = _r(rng.uniform(0.4, 0.6), 3) if d.low_turn else _r(rng.uniform(0.6, 2.0), 3)
    radius = 0.0 if rng.random() < 0.2 else _r(rng.uniform(0.05, 0.3), 2)
    return tau, v_min, v_max, w_max, radius, d


def _attempt(
    rng: random.Random, seed: int, fragment_only: bool, wide: bool = False
) -> RandomCase | None:
    ws = _workspace(rng)
    wd: _WideDraw | None = None
    if wide:
        tau, v_min, v_max, w_max, radius, wd = _wide_robot(rng)
    else:
        tau = rng.choice(TAUS)
        v_max = _r(rng.uniform(0.5, 2.5), 2)
        v_min = -v_max if rng.random() < 0.7 else -_r(0.5 * v_max, 2)
        w_max = _r(rng.uniform(0.6, 2.0), 3)
        radius = 0.0 if rng.random() < 0.3 else _r(rng.uniform(0.05, 0.3), 2)
    er = max(radius + OBSTACLE_CLEARANCE, TARGET_DEPTH + 0.15) + 0.05
    b = _Builder(rng, ws, tau, radius)

    sx, sy = ws.sample(rng, er)
    th0 = _r(rng.uniform(-math.pi, math.pi), 4)
    drv = _Driver(sx, sy, th0, tau, v_max, w_max, path=[(sx, sy)])

    n_visits = rng.choices([1, 2, 3, 4, 5], weights=[0.22, 0.3, 0.25, 0.15, 0.08])[0]
    kinds: list[str] = []
    subtasks: list[str] = []
    until_phi1: list[Callable[[], str]] = []  # filled in once the avoid regions exist
    until_steps: list[tuple[int, int]] = []  # (step of the visit, end of the window)
    visits: list[str] = []  # the first region of each target
    nested_end = -1  # last step of the previous nested sub-task's ATI
    reach = DRIVE * v_max * 14.0  # how far the next target tends to be
    for _ in range(n_visits):
        cands = [ws.sample(rng, er) for _ in range(6)]
        near = [c for c in cands if math.hypot(c[0] - drv.x, c[1] - drv.y) <= reach]
        cx, cy = (
            rng.choice(near)
            if near
            else min(cands, key=lambda c: math.hypot(c[0] - drv.x, c[1] - drv.y))
        )
        for q in ws.route((drv.x, drv.y), (cx, cy), er):
            drv.go(q)
        k_arr = drv.k
        if wd is None:
            kind = rng.choices(["F", "U", "FG", "GF", "G"], weights=[0.33, 0.17, 0.22, 0.16, 0.12])[
                0
            ]
        else:
            kind = rng.choices(
                ["F", "U", "FG", "GF", "G", "GF~"],
                weights=[0.33, 0.17, 0.22, 0.16, 0.12, wd.shuttle],
            )[0]
        n_names = len(b.names)
        phi = b.target(cx, cy)
        visits.append(b.names[n_names])
        lo = nested_end + 1 if fragment_only or rng.random() < 0.5 else 0
        if kind in ("F", "U"):
            a = 0 if rng.random() < 0.6 else int(k_arr * rng.uniform(0.3, 1.3))
            kv = max(k_arr, a)
            bb = kv + int(kv * rng.uniform(0.1, 0.8)) + b.steps(rng.uniform(0.0, 2.0))
            drv.wait(kv)
            if kind == "F":
                subtasks.append(f"F[{_fmt(a, tau)},{_fmt(bb, tau)}] {_paren(phi)}")
            else:
                iv = f"[{_fmt(a, tau)},{_fmt(bb, tau)}]"
                until_phi1.append(lambda iv=iv, phi=phi: f"({{phi1}} U{iv} {_paren(phi)})")
                until_steps.append((kv, bb))
                subtasks.append("")  # placeholder: the until is written at the end
        elif kind == "FG":
            c0 = 0 if rng.random() < 0.7 else b.steps(rng.uniform(0.5, 2.0))
            d = b.steps(rng.uniform(1.0, 5.0))
            t_star = max(k_arr - c0, lo - c0, 0)
            if rng.random() < 0.3:
                t_star += b.steps(rng.uniform(0.0, 2.0))
            a = max(lo - c0, 0) if rng.random() < 0.5 else max(lo - c0, 0, int(t_star * 0.5))
            a = min(a, t_star)
            bb = t_star + int(t_star * rng.uniform(0.1, 0.6)) + b.steps(rng.uniform(0.5, 2.0))
            if wd is not None and rng.random() < wd.exact:  # F[t,t] G[c0,c0+d]: exact start
                a = bb = t_star
                kind = "FG="
            drv.wait(t_star + c0 + d)
            nested_end = bb + c0 + d
            subtasks.append(
                f"F[{_fmt(a, tau)},{_fmt(bb, tau)}] G[{_fmt(c0, tau)},{_fmt(c0 + d, tau)}] "
                + _paren(phi)
            )
        elif kind == "GF":
            e1 = 0 if rng.random() < 0.7 else b.steps(rng.uniform(0.3, 1.5))
            e2 = e1 + b.steps(rng.uniform(1.0, 4.0))
            a = max(k_arr - e1, lo - e1, 0)
            if rng.random() < 0.3:
                a += b.steps(rng.uniform(0.0, 2.0))
            bb = a + b.steps(rng.uniform(1.0, 6.0))
            drv.wait(bb + e1)
            nested_end = bb + e2
            subtasks.append(
                f"G[{_fmt(a, tau)},{_fmt(bb, tau)}] F[{_fmt(e1, tau)},{_fmt(e2, tau)}] "
                + _paren(phi)
            )
        elif kind == "GF~":
            a = max(k_arr, lo)
            drv.wait(a)
            extra = _shuttle(rng, b, drv, ws, er, (cx, cy), reach, fragment_only)
            if extra is None:
                return None
            patrol, nested_end, more = extra
            subtasks.append(patrol.replace("{phi}", _paren(phi)))
            for sub, kd in more:
                subtasks.append(sub)
                kinds.append(kd)
        else:  # a stay at given times
            a = k_arr + (0 if rng.random() < 0.5 else b.steps(rng.uniform(0.0, 2.0)))
            bb = a + b.steps(rng.uniform(0.5, 4.0))
            if wd is not None and rng.random() < wd.exact:  # G[t,t] p: at p at one instant
                bb = a
                kind = "G="
            drv.wait(bb)
            subtasks.append(f"G[{_fmt(a, tau)},{_fmt(bb, tau)}] {_paren(phi)}")
        if not fragment_only and kind not in ("U", "GF~") and rng.random() < 0.25:
            # a disjunction of temporal formulas: the same sub-task on a decoy region
            decoy = b.add(_region_around(rng, ws, *ws.sample(rng, er)))
            alt = subtasks[-1][: -len(_paren(phi))] + decoy
            subtasks[-1] = (
                f"({subtasks[-1]} | {alt})" if rng.random() < 0.5 else f"({alt} | {subtasks[-1]})"
            )
            kind += "|"
        kinds.append(kind)

    if wd is not None and wd.long:  # a late sub-task: K in LONG_K
        late = _late(rng, b, drv, ws, er, reach, nested_end)
        if late is None:
            return None
        subtasks.append(late[0])
        kinds.append(late[1])

    # the horizon: the largest end of any window
    K = max([_ends(s, tau) for s in subtasks if s] + [0])
    for f in until_phi1:
        K = max(K, _ends(f().replace("{phi1}", "x"), tau))
    limit_s, limit_k = (MAX_HORIZON_S, MAX_K) if wd is None else (WIDE_MAX_HORIZON_S, WIDE_MAX_K)
    if K * tau > limit_s or limit_k < K or drv.k > K:
        return None
    drv.wait(K)

    # obstacles and regions to avoid, away from the witness path
    path = LineString(drv.path) if len(drv.path) > 1 else Point(drv.path[0])
    n_avoid = rng.choices([0, 1, 2], weights=[0.4, 0.4, 0.2])[0] + len(until_phi1)
    avoid: list[str] = []
    for _ in range(40 * max(1, n_avoid)):
        if len(avoid) >= n_avoid:
            break
        ax, ay = ws.sample(rng, 0.3)
        s = _random_shape(rng, ax, ay, rng.uniform(0.3, 1.2), (0.4, 0.3, 0.3))
        if _inside_workspace(s, ws) and _distance(s, path) >= radius + AVOID_CLEARANCE:
            avoid.append(b.add(s))
    if len(avoid) < len(until_phi1):
        return None
    rng.shuffle(avoid)
    P = _simulate((sx, sy, th0), np.array(drv.controls, dtype=float).reshape(-1, 2), tau)[:, :2]
    for i, f in enumerate(until_phi1):
        phi1 = _avoid_formula(rng, [avoid[i]])
        if not fragment_only and rng.random() < 0.6:
            door = _door(rng, ws, P, *until_steps[i], radius)
            if door is not None:  # a door on the way, entered only after the key
                phi1 = f"!{b.add(door)}"
                kinds[kinds.index("U")] = "U-door"
        subtasks[subtasks.index("")] = f().replace("{phi1}", phi1)
    for i in range(len(until_phi1), len(avoid)):
        group = avoid[i : i + 1]
        if rng.random() < 0.3 and len(avoid) > 1:  # avoid two at once
            group = [avoid[i], avoid[(i + 1) % len(avoid)]]
        a = 0 if rng.random() < 0.5 else int(rng.uniform(0, 0.5) * K)
        bb = K if rng.random() < 0.5 else max(a + 1, int(rng.uniform(0.5, 1.0) * K))
        subtasks.append(f"G[{_fmt(a, tau)},{_fmt(bb, tau)}] {_avoid_formula(rng, group)}")
        kinds.append("G!")
    if not fragment_only and len(visits) >= 1 and rng.random() < 0.5:
        resp = _response(rng, b, P, visits, K)
        if resp is not None:
            subtasks.append(resp[0])
            kinds.append(resp[1])

    obstacles: list[Shape] = []
    n_obs = round(MAX_OBSTACLES * rng.random() ** 1.7)
    for _ in range(30 * n_obs):
        if len(obstacles) >= n_obs:
            break
        ox, oy = ws.sample(rng, 0.1)
        size = rng.uniform(0.15, 0.8) if rng.random() < 0.8 else rng.uniform(0.8, 1.5)
        s = _random_shape(rng, ox, oy, size, (0.4, 0.3, 0.3))
        if _inside_workspace(s, ws) and _distance(s, path) >= radius + OBSTACLE_CLEARANCE:
            obstacles.append(s)
    n_doors = 0
    for _ in range(wd.doors if wd is not None else 0):
        wall = _door_wall(rng, ws, drv.path, radius)
        if wall is not None:
            obstacles += wall
            n_doors += 1
    if wd is not None:
        kinds += [
            f
            for f, on in (
                ("forward-only", wd.forward_only),
                ("slow", wd.slow),
                ("turn<=0.6", wd.low_turn),
                ("K>=2000", K >= 2000),
                ("door", n_doors > 0),
            )
            if on
        ]

    rng.shuffle(subtasks)
    spec = " & ".join(subtasks)

    # the final frame
    frame = _Frame(
        rng.random() < 0.5,
        rng.random() < 0.5,
        rng.random() < 0.5,
        ws.W,
        ws.H,
        _r(rng.uniform(-3, 3), 2),
        _r(rng.uniform(-3, 3), 2),
    )
    start = (*frame.pt(sx, sy), _r(frame.heading(th0), 6))
    u = np.array(drv.controls, dtype=float).reshape(-1, 2)
    if frame.mirrored:
        u[:, 1] = -u[:, 1]
    X = _simulate(start, u, tau)
    outline = [list(frame.pt(x, y)) for x, y in ws.outline]
    if ws.kind == "box":
        xs, ys = [p[0] for p in outline], [p[1] for p in outline]
        workspace: dict[str, Any] = {"box": [min(xs), min(ys), max(xs), max(ys)]}
    else:
        workspace = {"polygon": outline}
    mission: dict[str, Any] = {
        "name": f"random-{seed}",
        "workspace": workspace,
        "tau": tau,
        "robot": {
            "model": "unicycle",
            "start": list(start),
            "v": [v_min, v_max],
            "omega": [-w_max, w_max],
            "radius": radius,
        },
        "obstacles": [frame.shape(s) for s in obstacles],
        "regions": {nm: frame.shape(s) for nm, s in b.regions.items()},
        "spec": spec,
    }
    t = np.round(np.arange(K + 1) * tau, 12)
    return RandomCase(seed, mission, Witness(t, X, u), tuple(kinds), ws.kind)


def _shuttle(
    rng: random.Random,
    b: _Builder,
    drv: _Driver,
    ws: _Workspace,
    er: float,
    home: tuple[float, float],
    reach: float,
    fragment_only: bool,
) -> tuple[str, int, list[tuple[str, str]]] | None:
    """A patrol whose period is close to the witness's cycle time: the witness (at ``home``,
    a target) shuttles 2-4 times to a second target B and back; the patrol
    ``G[a,g] F[0,e] {phi}`` gets e = the longest cycle times 1.0-1.25.  B is asked for by
    reaches around each visit (in the fragment) or by a patrol of its own (beyond it, the two
    patrols' ATIs overlap).  Returns the patrol (``{phi}`` to fill in), its ATI's last step and
    the sub-tasks for B with their kinds."""
    a = drv.k
    cands = [ws.sample(rng, er) for _ in range(8)]
    far = [c for c in cands if math.dist(c, home) >= 1.0]
    if not far:
        return None
    near = [c for c in far if math.dist(c, home) <= max(reach, 1.5)]
    bx, by = rng.choice(near) if near else min(far, key=lambda c: math.dist(c, home))
    phi_b = _paren(b.target(bx, by))
    at_home, at_b = [a], []
    for _ in range(rng.randint(2, 4)):
        for q in ws.route((drv.x, drv.y), (bx, by), er):
            drv.go(q)
        at_b.append(drv.k)
        for q in ws.route((drv.x, drv.y), home, er):
            drv.go(q)
        at_home.append(drv.k)
    cycle = max(y - x for x, y in itertools.pairwise(at_home))
    e = cycle + int(cycle * rng.uniform(0.0, 0.25))
    g = max(a, at_home[-1] - int(cycle * rng.uniform(0.0, 0.5)))
    tau = b.tau
    patrol = f"G[{_fmt(a, tau)},{_fmt(g, tau)}] F[0,{_fmt(e, tau)}] {{phi}}"
    more: list[tuple[str, str]] = []
    if not fragment_only and rng.random() < 0.5:
        cb = max([y - x for x, y in itertools.pairwise(at_b)] + [1])
        eb = cb + int(cb * rng.uniform(0.0, 0.25))
        more.append(
            (f"G[{_fmt(at_b[0], tau)},{_fmt(at_b[-1], tau)}] F[0,{_fmt(eb, tau)}] {phi_b}", "GF~")
        )
    else:
        w = max(1, int(cycle * rng.uniform(0.1, 0.4)))
        more += [(f"F[{_fmt(max(0, k - w), tau)},{_fmt(k + w, tau)}] {phi_b}", "F") for k in at_b]
    return patrol, g + e, more


def _late(
    rng: random.Random,
    b: _Builder,
    drv: _Driver,
    ws: _Workspace,
    er: float,
    reach: float,
    nested_end: int,
) -> tuple[str, str] | None:
    """A last target reached late, so that K falls in LONG_K: an exact-time stay
    ``F[t,t] G[0,d] p`` or a reach ``F[a,t+d] p``; the witness drives there and waits."""
    k_goal = rng.randint(*LONG_K)
    cands = [ws.sample(rng, er) for _ in range(6)]
    near = [c for c in cands if math.dist(c, (drv.x, drv.y)) <= reach]
    cx, cy = rng.choice(near) if near else min(cands, key=lambda c: math.dist(c, (drv.x, drv.y)))
    for q in ws.route((drv.x, drv.y), (cx, cy), er):
        drv.go(q)
    d = b.steps(rng.uniform(1.0, 5.0))
    t = k_goal - d
    if t < max(drv.k, nested_end + 1):
        return None
    drv.wait(k_goal)
    phi = _paren(b.target(cx, cy))
    tau = b.tau
    if rng.random() < 0.5:
        return f"F[{_fmt(t, tau)},{_fmt(t, tau)}] G[0,{_fmt(d, tau)}] {phi}", "FG="
    a = max(0, t - b.steps(rng.uniform(2.0, 30.0)))
    return f"F[{_fmt(a, tau)},{_fmt(k_goal, tau)}] {phi}", "F"


def _door_wall(
    rng: random.Random, ws: _Workspace, pts: list[tuple[float, float]], radius: float
) -> list[Shape] | None:
    """A wall across a straight leg of the witness's path, from the workspace's edge to the
    edge, with a door of width ``2 radius + DOOR_SLACK`` where the path crosses it: two
    polygon obstacles that keep ``radius + DOOR_SLACK / 2`` (less mm rounding) off the path."""
    if len(pts) < 2:
        return None
    path = LineString(pts)
    legs = [(p, q) for p, q in itertools.pairwise(pts) if math.dist(p, q) >= 1.2]
    gap = 2 * radius + DOOR_SLACK
    inner = ws.geom.buffer(-0.03, join_style="mitre")
    for _ in range(20):
        if not legs:
            return None
        p, q = rng.choice(legs)
        L = math.dist(p, q)
        dx, dy = (q[0] - p[0]) / L, (q[1] - p[1]) / L
        nx, ny = -dy, dx
        s = rng.uniform(0.5, L - 0.5)
        cx, cy = p[0] + s * dx, p[1] + s * dy
        half = rng.uniform(0.05, 0.15)  # half the wall's thickness
        pieces: list[Shape] = []
        for sgn in (1.0, -1.0):
            a0, a1 = sgn * gap / 2, sgn * (gap / 2 + 100.0)
            rect = Polygon(
                [
                    (cx + a0 * nx - half * dx, cy + a0 * ny - half * dy),
                    (cx + a0 * nx + half * dx, cy + a0 * ny + half * dy),
                    (cx + a1 * nx + half * dx, cy + a1 * ny + half * dy),
                    (cx + a1 * nx - half * dx, cy + a1 * ny - half * dy),
                ]
            )
            part = rect.intersection(inner)
            comps = [g for g in getattr(part, "geoms", [part]) if isinstance(g, Polygon)]
            comps = [g for g in comps if g.area > 1e-3]
            if not comps:
                break
            g = min(comps, key=lambda g: g.distance(Point(cx, cy)))
            if g.distance(Point(cx, cy)) > gap / 2 + 0.01:  # the wall does not reach the door
                break
            coords = list(g.simplify(0.002).exterior.coords)[:-1]
            shape: Shape = ("polygon", tuple(_r(v) for xy in coords for v in xy))
            if not _inside_workspace(shape, ws):
                break
            if _distance(shape, path) < radius + DOOR_SLACK / 2 - 0.005:
                break
            pieces.append(shape)
        if len(pieces) == 2:
            return pieces
    return None


def _polyline(P: np.ndarray) -> Any:
    keep = [P[0]] + [p for q, p in itertools.pairwise(P) if np.any(p != q)]
    return LineString(keep) if len(keep) > 1 else Point(keep[0])


def _door(
    rng: random.Random, ws: _Workspace, P: np.ndarray, kv: int, bb: int, radius: float
) -> Shape | None:
    """A disc on the witness's path after step ``kv`` (before ``bb`` when it can), clear of the
    path up to ``kv``: ``!door U key`` holds, ``G !door`` until the window's end does not."""
    before = _polyline(P[: kv + 1])
    later = [k for k in range(kv + 1, min(bb, len(P) - 1) + 1)] or list(range(kv + 1, len(P)))
    if not later:
        return None
    for _ in range(30):
        k = rng.choice(later)
        s: Shape = ("circle", (_r(P[k, 0]), _r(P[k, 1]), _r(rng.uniform(0.25, 0.5))))
        if _inside_workspace(s, ws) and _distance(s, before) >= radius + AVOID_CLEARANCE:
            return s
    return None


def _response(
    rng: random.Random, b: _Builder, P: np.ndarray, visits: list[str], K: int
) -> tuple[str, str] | None:
    """``G[a,c] (!p | F[0,e] q)`` (a response) or ``G[a,c] (q | F[0,e] q)`` ("at q or soon"),
    with e the largest wait the witness ``P`` needs in the window, plus slack."""
    q = rng.choice(visits)
    in_q = np.array([_depth(b.regions[q], x, y) >= 0.05 for x, y in P])
    next_q = np.full(len(P), 10**9)
    nxt = 10**9
    for k in range(len(P) - 1, -1, -1):
        nxt = k if in_q[k] else nxt
        next_q[k] = nxt
    a = rng.randint(0, K // 2)
    c = rng.randint(a, K)
    if rng.random() < 0.5:
        p = rng.choice(visits)
        in_p = np.array([_depth(b.regions[p], x, y) >= -0.05 for x, y in P])
        ts = [t for t in range(a, c + 1) if in_p[t]]
        form, kind = f"(!{p} | F[0,{{e}}] {q})", "G->"
    else:
        ts = list(range(a, c + 1))
        form, kind = f"({q} | F[0,{{e}}] {q})", "G|F"
    if not ts:
        return None
    e = max(int(next_q[t]) - t for t in ts) + b.steps(rng.uniform(0.0, 2.0))
    if c + e > K:
        return None
    return f"G[{_fmt(a, b.tau)},{_fmt(c, b.tau)}] " + form.replace("{e}", _fmt(e, b.tau)), kind


def _avoid_formula(rng: random.Random, names: list[str]) -> str:
    if len(names) == 1:
        return f"!{names[0]}"
    p, q = names
    return rng.choice([f"(!{p} & !{q})", f"!({p} | {q})", f"!({p} | {q} | {p})"])


def _ends(sub: str, tau: float) -> int:
    """The last step a sub-task looks at: outer b plus inner b for nested ones."""
    if sub.startswith("("):  # a disjunction of two sub-tasks with the same windows
        parts = re.split(r" \| (?=[FG]\[)", sub[1:-1])
        if len(parts) > 1:
            return max(_ends(p, tau) for p in parts)
    ivs = [float(m.group(2)) for m in re.finditer(r"\[([^,\]]+),([^\]]+)\]", sub)]
    return round(sum(ivs) / tau)


__all__ = ["RandomCase", "Witness", "random_case", "random_mission"]
