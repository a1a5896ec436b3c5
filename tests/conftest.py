"""Shared fixtures: the shipped missions and small hand-made ones."""

from __future__ import annotations

import signal
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ALL_MISSIONS = sorted((ROOT / "missions").glob("*.yaml"))
INFEASIBLE = [p for p in ALL_MISSIONS if p.stem.startswith("infeasible-")]  # answered at once
MISSIONS = [p for p in ALL_MISSIONS if p not in INFEASIBLE]  # each one solves
DATA = ROOT / "tests" / "data"


@pytest.fixture(scope="session")
def scenario1():
    from stlctl.mission import load_mission_file

    return load_mission_file(ROOT / "missions" / "paper-scenario-1.yaml")


def _pool_threads() -> list:
    """Live manager threads of ``concurrent.futures`` process pools (one per unclosed pool)."""
    import threading
    from concurrent.futures import process

    return [
        t
        for t in threading.enumerate()
        if isinstance(t, process._ExecutorManagerThread) and t.is_alive()
    ]


@pytest.fixture(autouse=True)
def no_pool_left_running():
    """Every process pool a test starts is shut down by the end of that test: a pool left
    running makes the interpreter wait for it at exit (a suite that never ends)."""
    before = set(_pool_threads())
    yield
    left = [t for t in _pool_threads() if t not in before]
    for t in left:
        t.join(timeout=10)
    left = [t for t in left if t.is_alive()]
    assert not left, f"the test left {len(left)} process pool(s) running: shut them down"


@pytest.fixture
def sigint_default() -> Iterator[None]:
    """Python's own SIGINT handler for in-process tests (pytest may run with SIGINT ignored)."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)
