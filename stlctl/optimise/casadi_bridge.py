"""Problem (22)'s numpy oracle as CasADi Functions, the signatures ``nlpsol`` expects.

:func:`nlp_functions` wraps an :class:`~stlctl.optimise.oracle.NLPOracle` in CasADi
``Callback`` objects that evaluate numpy code on CasADi's buffers.  An
:class:`~stlctl.interrupt.Interrupt` shared by all of them makes every evaluation fail once
a Ctrl-C arrived, which ends IPOPT (``eval_errors_fatal``, :mod:`stlctl.optimise.ipopt`).
CasADi is imported lazily, on the first build.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.interrupt import Interrupt
from stlctl.optimise.oracle import NLPOracle, colind
from stlctl.optimise.rows import Split

if TYPE_CHECKING:
    from stlctl.optimise.problem import OptimiseProblem


_CALLBACK: Any = None


def callback_type() -> Any:
    """A CasADi ``Callback`` evaluating numpy code on CasADi's buffers (defined on first use,
    so that importing this module does not import CasADi)."""
    global _CALLBACK
    if _CALLBACK is not None:
        return _CALLBACK
    import casadi as ca

    class NumpyFunction(ca.Callback):  # type: ignore[misc]
        """``fn(inputs, outputs)`` on numpy views of the nonzeros; ``rev`` the same for the
        reverse derivative (inputs, outputs, output seeds) -> input sensitivities.

        ``jac`` (optional) computes the Jacobian blocks ``d out_o / d in_i`` (inputs, outputs)
        -> blocks in row-major ``(o, i)`` order, of sparsities ``jac_sp[o][i]``; ``rev_jac``
        and ``rev_jac_sp`` give the reverse derivative the same.  With both, CasADi takes
        gradients, Jacobians and the Lagrangian's Hessian from them (FATROP's nlpsol has no
        ``grad_f``/``jac_g``/``hess_lag`` options).  ``stop`` is anything true once
        evaluations must fail (a Ctrl-C; with FATROP also a spent time budget).  With
        ``asked``, an output CasADi did not ask for reaches ``fn`` as ``None`` (``fn``
        skips it) rather than as scratch space to fill: IPOPT asks ``fg`` for f and for g in
        two calls, ``grad_f`` and ``jac_g`` for their derivative only.
        """

        def __init__(
            self,
            name: str,
            sp_in: list[Any],
            sp_out: list[Any],
            fn: Any,
            rev: Any = None,
            stop: Any = None,
            jac: Any = None,
            jac_sp: list[list[Any]] | None = None,
            rev_jac: Any = None,
            rev_jac_sp: list[list[Any]] | None = None,
            asked: bool = False,
        ):
            ca.Callback.__init__(self)
            self._asked = asked
            self._sp_in, self._sp_out, self._fn, self._rev = sp_in, sp_out, fn, rev
            self._jac, self._jac_sp = jac, jac_sp
            self._rev_jac, self._rev_jac_sp = rev_jac, rev_jac_sp
            self._stop = stop if stop is not None else Interrupt()
            self._keep: list[Any] = []
            self.construct(name, {})

        def get_n_in(self) -> int:
            return len(self._sp_in)

        def get_n_out(self) -> int:
            return len(self._sp_out)

        def get_sparsity_in(self, i: int) -> Any:
            return self._sp_in[i]

        def get_sparsity_out(self, i: int) -> Any:
            return self._sp_out[i]

        def has_eval_buffer(self) -> bool:
            return True

        def eval_buffer(self, arg: list[Any], res: list[Any]) -> int:
            ins = [
                np.frombuffer(a, dtype=np.float64) if a is not None else np.zeros(sp.nnz())
                for a, sp in zip(arg, self._sp_in, strict=True)
            ]
            outs = [
                np.frombuffer(r, dtype=np.float64)
                if r is not None
                else (None if self._asked else np.empty(sp.nnz()))
                for r, sp in zip(res, self._sp_out, strict=True)
            ]
            if self._stop:
                return 1
            try:
                with np.errstate(all="ignore"):  # IPOPT itself rejects non-finite values
                    self._fn(ins, outs)
            except KeyboardInterrupt:  # a Ctrl-C handler raised in here: stop IPOPT too
                self._stop.set()
                return 1
            return 0

        def has_reverse(self, nadj: int) -> bool:
            return self._rev is not None and nadj == 1

        def get_reverse(self, nadj: int, name: str, inames: Any, onames: Any, opts: Any) -> Any:
            sp = [*self._sp_in, *self._sp_out, *self._sp_out]
            fn = NumpyFunction(
                name,
                sp,
                list(self._sp_in),
                self._rev,
                stop=self._stop,
                jac=self._rev_jac,
                jac_sp=self._rev_jac_sp,
            )
            self._keep.append(fn)  # CasADi holds the C++ side only
            return fn

        def has_jacobian(self) -> bool:
            return self._jac is not None

        def has_jac_sparsity(self, oind: int, iind: int) -> bool:
            return self._jac_sp is not None

        def get_jac_sparsity(self, oind: int, iind: int, symmetric: bool) -> Any:
            assert self._jac_sp is not None
            return self._jac_sp[oind][iind]

        def get_jacobian(self, name: str, inames: Any, onames: Any, opts: Any) -> Any:
            assert self._jac_sp is not None
            sp_out = [b for row in self._jac_sp for b in row]
            sp_in = [*self._sp_in, *self._sp_out]
            fn = NumpyFunction(name, sp_in, sp_out, self._jac, stop=self._stop)
            self._keep.append(fn)
            return fn

    _CALLBACK = NumpyFunction
    return _CALLBACK


def nlp_functions(
    problem: OptimiseProblem, split: Split, steps: np.ndarray | None = None
) -> dict[str, Any]:
    """Problem (22) as CasADi Functions evaluated by an :class:`NLPOracle`.

    Returns ``fg`` (x) -> (f, g) (with a reverse derivative), and ``grad_f`` (x, p) -> (f, ∇f),
    ``jac_g`` (x, p) -> (g, ∂g/∂x) and ``hess_lag`` (x, p, lam_f, lam_g) -> triu ∇²L, the
    signatures nlpsol expects, plus the ``oracle`` and ``interrupted``, an
    :class:`~stlctl.interrupt.Interrupt` set once a Ctrl-C arrived (every later evaluation
    then fails, which stops IPOPT: ``eval_errors_fatal``).  Nothing is symbolic: building is
    a few numpy index computations, linear in K, and evaluations are vectorised numpy.
    """
    import casadi as ca

    K = problem.K
    o = NLPOracle(problem, split, np.full(K, problem.tau) if steps is None else steps)
    cb = callback_type()
    dense = ca.Sparsity.dense
    x_sp, p_sp, s_sp, g_sp = dense(o.n_w, 1), ca.Sparsity(0, 1), dense(1, 1), dense(o.n_g, 1)
    order = o._jac_order
    jac_sp = ca.Sparsity(o.n_g, o.n_w, colind(o.jac_cols[order], o.n_w), o.jac_rows[order].tolist())
    hess_sp = ca.Sparsity(o.n_w, o.n_w, colind(o.hess_cols, o.n_w), o.hess_rows.tolist())

    last: list[np.ndarray] = [np.empty(0), np.empty(0)]  # the point and ∇f there

    def fg(i: list[Any], r: list[Any]) -> None:
        if r[0] is not None:
            r[0][0] = o.f(i[0])
        if r[1] is not None:
            o.g(i[0], r[1])

    def fg_rev(i: list[np.ndarray], r: list[np.ndarray]) -> None:
        o.vjp(i[0], float(i[3][0]), i[4], r[0])

    def grad_f(i: list[Any], r: list[Any]) -> None:
        if r[0] is not None:
            r[0][0] = o.f(i[0])
        if r[1] is not None:  # IPOPT asks twice an iteration at the same point
            if not np.array_equal(last[0], i[0]):
                last[0] = i[0].copy()
                last[1] = np.empty(o.n_w)
                o.grad_f(i[0], last[1])
            r[1][:] = last[1]

    def jac_g(i: list[Any], r: list[Any]) -> None:
        if r[0] is not None:
            o.g(i[0], r[0])
        if r[1] is not None:
            o.jac_g(i[0], r[1])

    def hess_lag(i: list[np.ndarray], r: list[np.ndarray]) -> None:
        o.hess_lag(i[0], float(i[2][0]), i[3], r[0])

    stop = Interrupt()  # set once a Ctrl-C arrived (the SIGINT handler or a callback)
    return {
        "oracle": o,
        "interrupted": stop,
        "fg": cb("fg_22", [x_sp], [s_sp, g_sp], fg, fg_rev, stop=stop, asked=True),
        "grad_f": cb("grad_f", [x_sp, p_sp], [s_sp, x_sp], grad_f, stop=stop, asked=True),
        "jac_g": cb("jac_g", [x_sp, p_sp], [g_sp, jac_sp], jac_g, stop=stop, asked=True),
        "hess_lag": cb("hess_lag", [x_sp, p_sp, s_sp, g_sp], [hess_sp], hess_lag, stop=stop),
    }


__all__ = ["callback_type", "nlp_functions"]
