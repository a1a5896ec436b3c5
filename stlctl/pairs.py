"""Satisfaction pairs (Definition 3.4): made by the planner (Alg. 1), used by the corridor and
problem (22)."""

from __future__ import annotations

from dataclasses import dataclass

from shapely.geometry.base import BaseGeometry

from stlctl.stl.ast import Formula


@dataclass(frozen=True, eq=False)
class SatisfactionPair:
    """A satisfaction pair ``(k, R(phi))`` (Definition 3.4): position ``p_k`` must lie in R(phi).

    ``region`` is R(phi) exactly (not shrunk by the margin); ``formula`` the state formula phi.
    """

    k: int
    formula: Formula
    region: BaseGeometry

    @property
    def label(self) -> str:
        return str(self.formula)


__all__ = ["SatisfactionPair"]
