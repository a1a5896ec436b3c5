"""A CasADi SX Function's algorithm replayed in numpy over many evaluation points at once.

Problem (22) evaluates the step's derivatives at all K steps on every solver iteration; a
CasADi ``Function.map(K)`` called from Python costs ~2 ms at K = 600 (argument conversion and
a serial loop), ten times the vectorised numpy of the hand-derived formulas it replaces.
:class:`NumpyAlgorithm` reads the Function's instruction list once (``instruction_id``,
``instruction_input``, ``instruction_output``, ``instruction_constant``: CasADi's own
expression graph, after its common-subexpression elimination) and replays it on numpy arrays,
one array of K values per work register: the same numbers as the CasADi Function, at the
speed of the hand-written numpy (tests/test_robots_unicycle.py compares them).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

_UNARY: dict[str, Callable[..., Any]] = {
    "OP_NEG": np.negative,
    "OP_SQ": np.square,
    "OP_SQRT": np.sqrt,
    "OP_SIN": np.sin,
    "OP_COS": np.cos,
    "OP_TAN": np.tan,
    "OP_ASIN": np.arcsin,
    "OP_ACOS": np.arccos,
    "OP_ATAN": np.arctan,
    "OP_SINH": np.sinh,
    "OP_COSH": np.cosh,
    "OP_TANH": np.tanh,
    "OP_EXP": np.exp,
    "OP_LOG": np.log,
    "OP_FABS": np.abs,
    "OP_SIGN": np.sign,
}
_BINARY: dict[str, Callable[..., Any]] = {
    "OP_ADD": np.add,
    "OP_SUB": np.subtract,
    "OP_MUL": np.multiply,
    "OP_DIV": np.divide,
    "OP_POW": np.power,
    "OP_CONSTPOW": np.power,
    "OP_FMIN": np.minimum,
    "OP_FMAX": np.maximum,
    "OP_ATAN2": np.arctan2,
}
# unary operations written as a binary ufunc with a constant first operand
_SCALED: dict[str, tuple[Callable[..., Any], float]] = {
    "OP_TWICE": (np.multiply, 2.0),
    "OP_INV": (np.divide, 1.0),
}

# instruction kinds, in the order of how often they run
_BIN, _UN, _INPUT, _OUTPUT, _CONST, _COPY = range(6)


class NumpyAlgorithm:
    """``fn``'s algorithm as numpy: :meth:`__call__` takes each input as an array ``(nnz_i,
    K)`` and returns each output as ``(nnz_o, K)``.  Raises ``NotImplementedError`` at
    construction for an operation it does not know (the caller may then map ``fn``).

    Every work register owns a ``(K,)`` buffer that its operations write into (ufuncs with
    ``out=``, kept per K between calls), so a call allocates only its outputs; an input
    register holds a view of the input, which no operation writes to (an operation writes
    its own register's buffer; an assignment copies)."""

    def __init__(self, fn: Any) -> None:
        import casadi as ca

        names = {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")}
        self.n_work = int(fn.sz_w())
        self.n_out = [int(fn.nnz_out(i)) for i in range(fn.n_out())]
        prog: list[tuple[Any, ...]] = []
        for k in range(fn.n_instructions()):
            op = names.get(fn.instruction_id(k), str(fn.instruction_id(k)))
            ins, outs = list(fn.instruction_input(k)), list(fn.instruction_output(k))
            if op == "OP_CONST":
                prog.append((_CONST, outs[0], float(fn.instruction_constant(k)), 0))
            elif op == "OP_INPUT":
                prog.append((_INPUT, outs[0], ins[0], ins[1]))
            elif op == "OP_OUTPUT":
                prog.append((_OUTPUT, ins[0], outs[0], outs[1]))
            elif op == "OP_ASSIGN":
                prog.append((_COPY, outs[0], ins[0], 0))
            elif op in _UNARY:
                prog.append((_UN, outs[0], _UNARY[op], ins[0], 0))
            elif op in _SCALED:
                ufunc, c = _SCALED[op]
                prog.append((_BIN, outs[0], ufunc, c, ins[0], True))
            elif op in _BINARY:
                prog.append((_BIN, outs[0], _BINARY[op], ins[0], ins[1], False))
            else:
                raise NotImplementedError(f"no numpy replay of CasADi's {op}")
        self.prog = tuple(prog)
        self._work: dict[int, np.ndarray] = {}

    def _registers(self, K: int) -> np.ndarray:
        """The work registers' buffers ``(n_work, K)``, made once per K."""
        got = self._work.get(K)
        if got is None:
            if len(self._work) > 4:  # a few grids (fine, coarse) at most stay
                self._work.clear()
            got = self._work[K] = np.empty((self.n_work, K))
        return got

    def __call__(self, *inputs: Sequence[np.ndarray]) -> list[np.ndarray]:
        """Each input as its nonzeros' rows (an ``(nnz_i, K)`` array or a list of ``(K,)``
        arrays); each output ``(nnz_o, K)``."""
        K = max((np.shape(a[0])[-1] for a in inputs if len(a)), default=1)
        buf = self._registers(K)
        w: list[Any] = [0.0] * self.n_work
        outs = [np.empty((n, K)) for n in self.n_out]
        for ins in self.prog:
            kind = ins[0]
            if kind == _BIN:
                _, r, f, a, b, const_a = ins
                w[r] = f(a if const_a else w[a], w[b], out=buf[r])
            elif kind == _UN:
                w[ins[1]] = ins[2](w[ins[3]], out=buf[ins[1]])
            elif kind == _INPUT:
                w[ins[1]] = inputs[ins[2]][ins[3]]
            elif kind == _OUTPUT:
                outs[ins[2]][ins[3]] = w[ins[1]]
            elif kind == _CONST:
                w[ins[1]] = ins[2]
            else:  # an assignment: a copy, so that no register aliases another's buffer
                r = ins[1]
                buf[r] = w[ins[2]]
                w[r] = buf[r]
        return outs


def replay(fn: Any) -> Callable[..., list[np.ndarray]]:
    """:class:`NumpyAlgorithm` of ``fn``, or, for an operation it cannot replay, ``fn``
    mapped over the inputs' columns (slower, the same numbers)."""
    try:
        return NumpyAlgorithm(fn)
    except NotImplementedError:
        maps: dict[int, Any] = {}

        def mapped(*inputs: Sequence[np.ndarray]) -> list[np.ndarray]:
            rows = [np.atleast_2d(np.asarray(a, dtype=float)) for a in inputs]
            K = max(a.shape[-1] for a in rows)
            if K not in maps:
                maps[K] = fn.map(K)
            got = maps[K](*rows)
            got = got if isinstance(got, list | tuple) else [got]
            return [np.asarray(g.full()) for g in got]

        return mapped


__all__ = ["NumpyAlgorithm", "replay"]
