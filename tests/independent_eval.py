"""An evaluator of trajectories written independently of ``stlctl`` (no stlctl import).

It reads a mission *mapping* (as in a mission file or a ``trajectory.json``'s ``mission``) and
judges a sampled trajectory by the Boolean discrete-time semantics of the STL in DESIGN §2:

- its own recursive-descent parser (atoms, ``true``/``false``, ``! & | ->`` and their words,
  ``F G U`` with ``[a,b]``, parentheses; precedence ``!``/unary temporal > ``U`` > ``&`` >
  ``|`` > ``->``, ``->`` right-associative);
- an atom holds when the position is in the region, boundary included (circles exact);
- sample k is at k·tau; a bound is rounded inwards to a multiple of tau (a up, b down); a window
  is cut at the last sample (an empty ``F`` window is false, an empty ``G`` window true);
- ``φ U[a,b] ψ`` holds at k when some t1 in [k+a, k+b] has ψ and φ holds on all of [k, t1]
  (t1 included, as the paper's §2.1).

Besides the spec it checks, with shapely: every segment p_k -> p_{k+1} keeps at least the
robot's radius from every obstacle (circles exact) and stays inside the workspace (the point
inside and the segment at least the radius from its boundary); the inputs are within their
bounds; the states follow x+ = x + tau (v cos θ, v sin θ, ω) (residual <= 1e-6); and the first
state is the robot's start.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Point, Polygon
from shapely.geometry import box as sbox

DYNAMICS_TOL = 1e-6
BOUND_TOL = 1e-6
START_TOL = 1e-6
GEOM_TOL = 1e-9
_REL = 1e-9  # relative tolerance when rounding bounds to multiples of tau
DEFAULT_V = (-4.0, 4.0)
DEFAULT_OMEGA = (-math.pi / 3, math.pi / 3)


# --------------------------------------------------------------------------------------------
# syntax


@dataclass(frozen=True)
class Node:
    """A formula: ``op`` one of atom, true, false, not, and, or, implies, F, G, U."""

    op: str
    args: tuple[Node, ...] = ()
    name: str = ""
    a: float = 0.0
    b: float = 0.0

    def __str__(self) -> str:
        if self.op == "atom":
            return self.name
        if self.op in ("true", "false"):
            return self.op
        if self.op == "not":
            return f"!{self.args[0]}"
        if self.op in ("and", "or", "implies"):
            sym = {"and": " & ", "or": " | ", "implies": " -> "}[self.op]
            return "(" + sym.join(map(str, self.args)) + ")"
        iv = f"[{self.a:g},{self.b:g}]"
        if self.op == "U":
            return f"({self.args[0]} U{iv} {self.args[1]})"
        return f"{self.op}{iv} {self.args[0]}"


class ParseError(ValueError):
    """A spec this evaluator cannot read; says the column."""


_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<id>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<sym>->|[!&|()\[\],]))"
)
_WORDS = {
    "not": "!",
    "and": "&",
    "or": "|",
    "implies": "->",
    "eventually": "F",
    "always": "G",
    "until": "U",
}


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out: list[tuple[str, str, int]] = []
    i = 0
    while i < len(text):
        if text[i:].strip() == "":
            break
        m = _TOKEN.match(text, i)
        if not m:
            j = len(text) - len(text[i:].lstrip())
            raise ParseError(f"unexpected character {text[j]!r} at column {j + 1}")
        pos = m.start(m.lastgroup or 0)
        kind = m.lastgroup or ""
        val = m.group(kind)
        if kind == "id" and val in _WORDS:
            kind, val = "sym", _WORDS[val]
        elif kind == "id" and val in ("F", "G", "U"):
            kind = "sym"
        out.append((kind, val, pos))
        i = m.end()
    out.append(("end", "", len(text)))
    return out


class _Parser:
    def __init__(self, text: str) -> None:
        self.toks = _tokens(text)
        self.i = 0

    def peek(self) -> tuple[str, str, int]:
        return self.toks[self.i]

    def take(self, val: str | None = None, kind: str | None = None) -> tuple[str, str, int]:
        tok = self.toks[self.i]
        if (val is not None and tok[1] != val) or (kind is not None and tok[0] != kind):
            want = repr(val) if val is not None else kind
            got = repr(tok[1]) if tok[0] != "end" else "the end"
            raise ParseError(f"expected {want} at column {tok[2] + 1}, got {got}")
        self.i += 1
        return tok

    def at(self, val: str) -> bool:
        tok = self.peek()
        return tok[0] == "sym" and tok[1] == val

    def formula(self) -> Node:
        node = self.implies()
        self.take(kind="end")
        return node

    def implies(self) -> Node:
        left = self.disj()
        if self.at("->"):
            self.take("->")
            return Node("implies", (left, self.implies()))
        return left

    def disj(self) -> Node:
        kids = [self.conj()]
        while self.at("|"):
            self.take("|")
            kids.append(self.conj())
        return kids[0] if len(kids) == 1 else Node("or", tuple(kids))

    def conj(self) -> Node:
        kids = [self.until()]
        while self.at("&"):
            self.take("&")
            kids.append(self.until())
        return kids[0] if len(kids) == 1 else Node("and", tuple(kids))

    def until(self) -> Node:
        left = self.unary()
        while self.at("U"):
            self.take("U")
            a, b = self.interval()
            left = Node("U", (left, self.unary()), a=a, b=b)
        return left

    def interval(self) -> tuple[float, float]:
        self.take("[")
        a = float(self.take(kind="num")[1])
        self.take(",")
        tok = self.take(kind="num")
        b = float(tok[1])
        self.take("]")
        if b < a:
            raise ParseError(f"interval [{a:g},{b:g}] is empty (column {tok[2] + 1})")
        return a, b

    def unary(self) -> Node:
        if self.at("!"):
            self.take("!")
            return Node("not", (self.unary(),))
        if self.at("F") or self.at("G"):
            op = self.take()[1]
            a, b = self.interval()
            return Node(op, (self.unary(),), a=a, b=b)
        if self.at("("):
            self.take("(")
            node = self.implies()
            self.take(")")
            return node
        tok = self.take(kind="id")
        if tok[1] == "true":
            return Node("true")
        if tok[1] == "false":
            return Node("false")
        return Node("atom", name=tok[1])


def parse_spec(text: str) -> Node:
    """The formula of a spec string (DESIGN §2 syntax); raises :class:`ParseError`."""
    return _Parser(text).formula()


def atoms(node: Node) -> set[str]:
    """The region names a formula uses."""
    if node.op == "atom":
        return {node.name}
    return set().union(*(atoms(c) for c in node.args)) if node.args else set()


def horizon_steps(node: Node, tau: float) -> int:
    """How many steps past k the formula at k looks (its horizon in samples)."""
    if node.op in ("atom", "true", "false"):
        return 0
    inner = max(horizon_steps(c, tau) for c in node.args)
    if node.op in ("F", "G", "U"):
        return _steps(node.a, node.b, tau)[1] + inner
    return inner


def _steps(a: float, b: float, tau: float) -> tuple[int, int]:
    """[a, b] in steps, rounded inwards (a up, b down) with a relative tolerance."""
    qa, qb = a / tau, b / tau
    ka = round(qa) if abs(qa - round(qa)) <= _REL * max(1.0, abs(qa)) else math.ceil(qa)
    kb = round(qb) if abs(qb - round(qb)) <= _REL * max(1.0, abs(qb)) else math.floor(qb)
    return ka, kb


# --------------------------------------------------------------------------------------------
# geometry from the mapping


@dataclass(frozen=True)
class _Shape:
    kind: str
    poly: Polygon | None = None  # box / polygon
    center: tuple[float, float] = (0.0, 0.0)
    r: float = 0.0

    def contains(self, xy: np.ndarray) -> np.ndarray:
        """Closed membership of points (N, 2), boundary included."""
        if self.kind == "circle":
            return np.hypot(xy[:, 0] - self.center[0], xy[:, 1] - self.center[1]) <= self.r
        return np.asarray(shapely.covers(self.poly, shapely.points(xy)), dtype=bool)

    def distance(self, g: Any) -> np.ndarray:
        """Distance from geometries to the shape (0 where they meet)."""
        if self.kind == "circle":
            return np.maximum(shapely.distance(Point(self.center), g) - self.r, 0.0)
        return np.asarray(shapely.distance(self.poly, g), dtype=float)

    def enters(self, g: Any) -> np.ndarray:
        """Whether geometries reach the shape's interior."""
        if self.kind == "circle":
            return np.asarray(shapely.distance(Point(self.center), g) < self.r - GEOM_TOL)
        return np.asarray(shapely.intersects(self.poly, g) & ~shapely.touches(self.poly, g))


def shape_of(body: Mapping[str, Any]) -> _Shape:
    """A mission-file shape ``{box: ...}``, ``{polygon: ...}`` or ``{circle: ...}``."""
    ((kind, v),) = body.items()
    if kind == "box":
        return _Shape("box", sbox(*map(float, v)))
    if kind == "polygon":
        return _Shape("polygon", Polygon([(float(x), float(y)) for x, y in v]))
    if kind == "circle":
        cx, cy = v["center"]
        return _Shape("circle", center=(float(cx), float(cy)), r=float(v["radius"]))
    raise ValueError(f"unknown shape {kind!r}")


# --------------------------------------------------------------------------------------------
# semantics


def signals(node: Node, inside: Mapping[str, np.ndarray], tau: float, n: int) -> np.ndarray:
    """The Boolean signal of a formula at every sample 0..n-1."""
    op = node.op
    if op == "atom":
        return inside[node.name]
    if op == "true":
        return np.ones(n, dtype=bool)
    if op == "false":
        return np.zeros(n, dtype=bool)
    kids = [signals(c, inside, tau, n) for c in node.args]
    if op == "not":
        return ~kids[0]
    if op == "and":
        return np.logical_and.reduce(kids)
    if op == "or":
        return np.logical_or.reduce(kids)
    if op == "implies":
        return ~kids[0] | kids[1]
    ka, kb = _steps(node.a, node.b, tau)
    if kb < ka:
        raise ParseError(f"interval [{node.a:g},{node.b:g}] holds no multiple of tau {tau:g}")
    k = np.arange(n)
    lo = k + ka
    hi = np.minimum(k + kb, n - 1)
    if op == "U":
        phi, psi = kids
        # first sample >= k where phi fails (n when none): phi holds on [k, t1] iff t1 < it
        fail = np.where(~phi, k, n)
        first_fail = np.minimum.accumulate(fail[::-1])[::-1]
        hi = np.minimum(hi, first_fail - 1)
        return _count(psi, lo, hi) > 0
    x = kids[0]
    cnt = _count(x, lo, hi)
    if op == "F":
        return cnt > 0
    return cnt == np.maximum(hi - lo + 1, 0)  # G: all of a (possibly empty) window


def _count(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """How many samples of x are true in [lo, hi] (0 for an empty window)."""
    cs = np.concatenate([[0], np.cumsum(x.astype(np.int64))])
    n = len(x)
    ok = (lo <= hi) & (lo < n)
    lo_c = np.clip(lo, 0, n)
    hi_c = np.clip(hi + 1, 0, n)
    return np.where(ok, cs[hi_c] - cs[lo_c], 0)


# --------------------------------------------------------------------------------------------
# the verdict


@dataclass(frozen=True)
class Verdict:
    """``ok`` when the spec holds at t = 0 and every physical check passes."""

    ok: bool
    spec_satisfied: bool
    subtasks: tuple[tuple[str, bool], ...]
    reasons: tuple[str, ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)


def _conjuncts(node: Node) -> list[Node]:
    if node.op == "and":
        return [c for k in node.args for c in _conjuncts(k)]
    return [node]


def spec_holds(
    spec: str, regions: Mapping[str, Mapping[str, Any]], tau: float, xy: np.ndarray
) -> bool:
    """Whether the spec holds at t = 0 on positions ``xy`` (N, 2) sampled every ``tau``."""
    node = parse_spec(spec)
    inside = {nm: shape_of(regions[nm]).contains(xy) for nm in atoms(node)}
    return bool(signals(node, inside, tau, len(xy))[0])


def evaluate(
    mission: Mapping[str, Any],
    t: Sequence[float] | np.ndarray,
    states: Sequence[Sequence[float]] | np.ndarray,
    controls: Sequence[Sequence[float]] | np.ndarray | None = None,
) -> Verdict:
    """Judge a trajectory (``t`` (N,), ``states`` (N, 2|3), ``controls`` (N-1, 2) or None)."""
    tau = float(mission["tau"])
    robot = mission["robot"]
    radius = float(robot.get("radius", 0.0))
    X = np.asarray(states, dtype=float)
    t_arr = np.asarray(t, dtype=float)
    n = len(X)
    xy = X[:, :2]
    reasons: list[str] = []
    notes: list[str] = []

    if n == 0 or len(t_arr) != n:
        return Verdict(False, False, (), ("states and t do not match",))
    if np.any(np.abs(t_arr - np.arange(n) * tau) > 1e-6 * max(1.0, tau * n)):
        reasons.append("sample times are not k * tau")

    node = parse_spec(str(mission["spec"]))
    regions = mission.get("regions", {})
    names = atoms(node)
    missing = names - set(regions)
    if missing:
        raise ValueError(f"spec names unknown regions {sorted(missing)}")
    inside = {nm: shape_of(regions[nm]).contains(xy) for nm in names}
    subs = tuple((str(c), bool(signals(c, inside, tau, n)[0])) for c in _conjuncts(node))
    spec_ok = bool(signals(node, inside, tau, n)[0])
    if not spec_ok:
        failing = [s for s, ok in subs if not ok]
        reasons.append("spec violated at t = 0: " + "; ".join(failing))
    need = horizon_steps(node, tau)
    if n - 1 < need:
        notes.append(f"trajectory has {n - 1} steps, the spec looks {need} ahead (windows cut)")

    # footprint: obstacles and workspace, segment by segment
    segs = (
        shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1))
        if n > 1
        else shapely.points(xy[:1])
    )
    for i, body in enumerate(mission.get("obstacles", []) or []):
        sh = shape_of(body)
        d = sh.distance(segs)
        hit = np.flatnonzero(sh.enters(segs) if radius <= 0 else d < radius - GEOM_TOL)
        if len(hit):
            k = int(hit[0])
            reasons.append(
                f"segment {k} (t = {k * tau:g}) comes {d[k]:.6g} m from obstacle {i} "
                f"(radius {radius:g}; {len(hit)} segment(s))"
            )
    ws = shape_of(mission["workspace"])
    assert ws.poly is not None
    ring = ws.poly.exterior
    outside = np.flatnonzero(~ws.contains(xy))
    if len(outside):
        k = int(outside[0])
        reasons.append(f"sample {k} (t = {k * tau:g}) is outside the workspace")
    dw = np.asarray(shapely.distance(ring, segs), dtype=float)
    out = np.flatnonzero(
        dw < radius - GEOM_TOL if radius > 0 else ~np.asarray(shapely.covers(ws.poly, segs))
    )
    if len(out):
        k = int(out[0])
        reasons.append(
            f"segment {k} (t = {k * tau:g}): footprint leaves the workspace "
            f"({dw[k]:.6g} m from its boundary, radius {radius:g}; {len(out)} segment(s))"
        )

    # start, inputs and dynamics
    start = [float(v) for v in robot["start"]]
    dp = float(np.hypot(*(xy[0] - start[:2])))
    dth = abs(math.remainder(X[0, 2] - start[2], 2 * math.pi)) if X.shape[1] > 2 else 0.0
    if max(dp, dth) > START_TOL:
        reasons.append(f"first state is {max(dp, dth):.3g} away from the start")
    if controls is not None:
        U = np.asarray(controls, dtype=float).reshape(-1, 2)
        if len(U) != n - 1 or X.shape[1] != 3:
            reasons.append(f"{len(U)} controls for {n} states of width {X.shape[1]}")
        else:
            vb = [float(v) for v in robot.get("v", DEFAULT_V)]
            wb = [float(v) for v in robot.get("omega", DEFAULT_OMEGA)]
            for j, (lo, hi, nm) in enumerate(((*vb, "v"), (*wb, "omega"))):
                bad = np.flatnonzero((U[:, j] < lo - BOUND_TOL) | (U[:, j] > hi + BOUND_TOL))
                if len(bad):
                    k = int(bad[0])
                    reasons.append(
                        f"{nm} = {U[k, j]:.6g} at step {k} is outside [{lo:g}, {hi:g}] "
                        f"({len(bad)} step(s))"
                    )
            th = X[:-1, 2]
            pred = X[:-1] + tau * np.c_[U[:, 0] * np.cos(th), U[:, 0] * np.sin(th), U[:, 1]]
            res = float(np.abs(X[1:] - pred).max()) if n > 1 else 0.0
            if res > DYNAMICS_TOL:
                reasons.append(f"states do not follow the unicycle (residual {res:.3g})")
    return Verdict(not reasons, spec_ok, subs, tuple(reasons), tuple(notes))


__all__ = [
    "Node",
    "ParseError",
    "Verdict",
    "atoms",
    "evaluate",
    "horizon_steps",
    "parse_spec",
    "shape_of",
    "signals",
    "spec_holds",
]
