"""A local Dask cluster for the batch tests (two worker processes, closed at the end)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import pytest


@contextmanager
def local_cluster() -> Iterator[Any]:
    """Skips the test when ``distributed`` is not installed."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2,
        processes=True,
        threads_per_worker=1,
        dashboard_address=":0",  # any free port: two suites may run at once
    )
    try:
        yield cluster
    finally:
        cluster.close()
