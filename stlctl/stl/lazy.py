"""Cheapest-first enumeration of lazily produced options (the order of the search over
schedules and strengthenings: the sum of the indices, each sequence pulled only as far as
needed)."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Generic, TypeVar

T = TypeVar("T")


class Lazy(Generic[T]):
    """A lazily pulled, cached sequence: ``get(i)`` is item ``i`` or ``None`` past the end."""

    def __init__(self, items: Iterable[T]) -> None:
        self._it: Iterator[T] | None = iter(items)
        self._cache: list[T] = []

    def get(self, i: int) -> T | None:
        while self._it is not None and len(self._cache) <= i:
            try:
                self._cache.append(next(self._it))
            except StopIteration:
                self._it = None
        return self._cache[i] if i < len(self._cache) else None

    def known_length(self) -> int | None:
        """The length when the sequence is exhausted, else ``None``."""
        return len(self._cache) if self._it is None else None


def diagonal(seqs: Sequence[Lazy[T]]) -> Iterator[tuple[T, ...]]:
    """Tuples of the product of ``seqs`` in order of increasing index sum (cheapest first).

    Every sequence is pulled only as far as needed; the enumeration stops at the first sum for
    which no tuple exists (sums are contiguous up to the largest).
    """
    if not seqs:
        yield ()
        return
    n = len(seqs)
    level = 0
    while True:
        found = False
        for combo in _compositions(seqs, 0, level, n):
            found = True
            yield combo
        if not found:
            return
        level += 1


def _compositions(seqs: Sequence[Lazy[T]], j: int, total: int, n: int) -> Iterator[tuple[T, ...]]:
    if j == n - 1:
        item = seqs[j].get(total)
        if item is not None:
            yield (item,)
        return
    for i in range(total + 1):
        item = seqs[j].get(i)
        if item is None:
            return
        for rest in _compositions(seqs, j + 1, total - i, n):
            yield (item, *rest)


def by_rank(groups: Sequence[Lazy[T]] | Lazy[Lazy[T]]) -> Iterator[T]:
    """Items of groups of items, by (group index + index in group): cheapest first.

    ``groups`` may itself be lazy; every group is pulled only as far as needed.
    """
    lazy: Lazy[Lazy[T]] = groups if isinstance(groups, Lazy) else Lazy(groups)
    level = 0
    while True:
        more = False
        for g in range(level + 1):
            grp = lazy.get(g)
            if grp is None:
                break
            item = grp.get(level - g)
            if item is not None:
                yield item
            n = grp.known_length()
            if n is None or g + n - 1 > level:
                more = True
        if not more and lazy.get(level + 1) is None:
            return
        level += 1


__all__ = ["Lazy", "by_rank", "diagonal"]
