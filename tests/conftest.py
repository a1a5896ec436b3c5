"""Shared fixtures: the shipped missions and small hand-made ones."""

from __future__ import annotations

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
