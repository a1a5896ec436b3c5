"""A local task's end (issue 22, Sun et al.'s rover): a lookahead tree sized to the steps left,
and the coarser grid of the planner's estimates."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import box

from stlctl.deadline import Deadline
from stlctl.decompose import decompose
from stlctl.mission import load_mission_file
from stlctl.planner import local as local_mod
from stlctl.planner import planning_space, region_table
from stlctl.planner.geodesic import CELLS, WALL_CELL, Fields, estimate_cells
from stlctl.stl.strengthen import strengthenings

from .conftest import ROOT

WALLED = ROOT / "missions" / "either-or-walled.yaml"  # a partition y 3.0-3.3 over x 0-8.4


def _walled(turn_time: bool = True):  # type: ignore[no-untyped-def]
    """The partitioned room's space (turning timed), a local task and charger1's sub-tasks."""
    mission = load_mission_file(WALLED)
    space = planning_space(mission)
    space = space.with_cap(space.v_cap, turn_time=turn_time)
    for cand in strengthenings(mission.formula, mission.tau):
        near = [s for s in cand.subtasks if str(s.phi) == "charger1"]
        if near:
            decomp = decompose(cand.subtasks)
            table = region_table(space, cand.subtasks)
            return space, table, decomp.local_tasks[0], near
    raise AssertionError("no branch to charger1")


def _attempt(space, table, task, p0, came_from, now):  # type: ignore[no-untyped-def]
    att = local_mod.Attempt(
        space, table, task, (), p0, np.random.default_rng(0), Deadline.after(60.0),
        came_from=came_from,
    )  # fmt: skip
    att.path = [(p0.copy(), now)]
    return att


@pytest.mark.parametrize("left", [1, 3, 60])
def test_a_lookahead_tree_has_a_few_vertices_per_step_left(monkeypatch, left: int) -> None:  # type: ignore[no-untyped-def]
    """Behind the partition: the best-effort tree towards charger1 has at most
    ``LOOKAHEAD_PER_STEP`` vertices per step to the task's end (gen_tree takes a quarter of
    the budget), and the lookahead's usual budget when the time left is long."""
    space, table, task, near = _walled()
    budgets: list[int] = []

    def spy(s, *args, **kw):  # type: ignore[no-untyped-def]
        budgets.append(s.tree_budget)
        return None

    monkeypatch.setattr(local_mod, "gen_tree", spy)
    p0 = np.array([6.0, 2.2])
    att = _attempt(space, table, task, p0, np.array([6.0, 2.0]), task.interval[1] - left)
    att.lookahead(near)
    assert len(budgets) == 1
    if left < 10:
        assert budgets[0] == local_mod.LOOKAHEAD_PER_STEP * 4 * left
    else:
        assert budgets[0] > local_mod.LOOKAHEAD_PER_STEP * 4 * 10
    assert budgets[0] <= space.tree_budget


def test_estimate_cells_are_coarser_but_keep_every_wall() -> None:
    free = box(0, 0, 12, 8)
    assert estimate_cells(free, 0.0) == CELLS  # a point robot: no coarser
    assert estimate_cells(free, 1.0) == CELLS // 2  # at most twice the cell
    h = 12 / estimate_cells(free, 0.2)
    assert 12 / CELLS < h <= WALL_CELL * 0.2 + 1e-12  # between: no larger than 0.7 radius
    assert estimate_cells(free, 0.1) == CELLS  # 0.7 radius below the finer cell
    assert estimate_cells(box(0, 0, 0, 0).difference(box(0, 0, 1, 1)), 0.3) == CELLS


@pytest.mark.parametrize("radius", [0.06, 0.18, 0.4])
def test_the_coarser_fields_keep_the_walls_the_finer_ones_keep(radius: float) -> None:
    """A partition 1 cm thick, grown by the radius: where the finer grid's estimate goes round
    it, so does the coarser one's, within a few cells of it (a 6 cm robot: the band is
    thinner than the finer grid sees, and the estimate grid is no coarser)."""
    room, wall = box(0, 0, 10, 7), box(0.0, 3.0, 8.4, 3.01)
    free = shapely.buffer(room, -radius).difference(shapely.buffer(wall, radius))
    p, goal = np.array([2.0, 1.0]), box(1.5, 4.0, 2.5, 5.0)
    fine = Fields(free).way(p, goal)
    cells = estimate_cells(free, radius)
    coarse = Fields(free, cells).way(p, goal)
    assert abs(coarse - fine) <= 4 * 10 / cells
    if radius >= 0.18:
        assert cells < CELLS
        around = math.dist((2.0, 1.0), (8.4 + radius, 3.0)) + math.dist(
            (8.4 + radius, 3.0), (2.5, 4.0)
        )
        assert coarse >= around - 3 * 10 / cells
    else:
        assert cells == CELLS
