"""Tests for stlctl.team.outputs: a team's figures drawn by the drawing process (the one the
console script starts before the solve) are the figures drawn in-process."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def team_result():
    from stlctl.team.steps import solve_team

    res = solve_team(ROOT / "missions" / "teams" / "cover-sites-3.yaml", seed=0, time_limit=60)
    assert res.solved
    return res


def test_team_figures_from_the_painter_equal_those_drawn_here(team_result) -> None:
    from stlctl.plot import Painter
    from stlctl.team.outputs import figure_stems, team_files

    here = team_files(team_result, formats=("png", "svg"))
    with Painter.start() as p:
        there = team_files(team_result, formats=("png", "svg"), painter=p)
        assert p._done == dict.fromkeys(figure_stems(team_result))  # it drew every one
    figures = {n for n in here if n.endswith((".png", ".svg"))}
    assert figures == {
        f"{s}.{f}" for s in ("plan", "trajectory", "controls", "robustness") for f in ("png", "svg")
    }
    assert {n: there[n] for n in figures} == {n: here[n] for n in figures}


def test_write_team_result_takes_the_early_painter(team_result, tmp_path: Path) -> None:
    import stlctl.plot.painter as P
    from stlctl.team.outputs import write_team_result

    P.Painter.start_early()
    early = P._EARLY
    assert early is not None
    write_team_result(team_result, tmp_path / "out")
    assert P._EARLY is None and early._proc is None  # taken, used and closed
    names = {p.name for p in (tmp_path / "out").iterdir()}
    assert {"plan.png", "trajectory.png", "controls.png", "robustness.png", "report.json"} <= names


def test_team_figures_honour_no_title(team_result) -> None:
    from stlctl.plot import FigureOptions
    from stlctl.team.outputs import figure_job

    for stem in ("plan", "trajectory", "controls", "robustness"):
        job = figure_job(team_result, stem)
        titled = job.figure(FigureOptions())
        bare = job.figure(FigureOptions(title=False))
        assert any(ax.get_title() for ax in titled.axes)
        assert not any(ax.get_title() for ax in bare.axes)
