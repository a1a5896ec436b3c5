"""Team figures that read (issue 23): time on the paths, regions apart from robots, bounds
on the controls, a team robustness figure, a layout for 32 robots."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import to_hex

from stlctl.team import plot as tp
from stlctl.team.mission import TeamMission, load_team_mission


def team(n: int, spec: str | None = None) -> TeamMission:
    robots = {f"r{i}": {"start": [1.0 + 0.5 * (i % 8), 1.0 + 0.5 * (i // 8), 0.0],
                        "v": [-1, 1], "omega": [-1.5, 1.5], "radius": 0.1}
              for i in range(n)}  # fmt: skip
    return load_team_mission(
        {
            "workspace": {"box": [0, 0, 8, 8]},
            "tau": 0.5,
            "robots": robots,
            "separation": 0.05,
            "regions": {"g0": {"box": [5, 5, 6, 6]}, "g1": {"box": [1, 6, 2, 7]}},
            "spec": spec or " & ".join(f"F[0,20] r{i}.g0" for i in range(n)),
        }
    )


def paths(m: TeamMission, K: int = 40) -> dict[str, np.ndarray]:
    """Each robot straight from its start towards g0 and on (x, y, theta rows)."""
    out = {}
    for r, rb in m.robots.items():
        a = np.asarray(rb.start[:2])
        s = np.linspace(0.0, 1.0, K + 1)[:, None]
        xy = a + s * (np.array([5.5, 5.5]) - a)
        out[r] = np.c_[xy, np.zeros(K + 1)]
    return out


@pytest.mark.parametrize(("T", "dt"), [(45.0, 5.0), (63.0, 5.0), (90.0, 10.0), (6.0, 0.5)])
def test_tick_step_is_round(T: float, dt: float) -> None:
    assert tp.tick_step(T) == pytest.approx(dt)


def test_time_ticks_are_multiples_of_the_step_inside_the_path() -> None:
    ks = tp.time_ticks(41, 0.5, 20.0)  # a dot every 2 s, the start left out
    assert list(ks * 0.5) == [2.0 * i for i in range(1, 11)]
    assert list(tp.time_ticks(30, 0.5, 20.0) * 0.5) == [2.0 * i for i in range(1, 8)]


def test_robot_colours_are_distinct_and_apart_from_region_colours() -> None:
    for n in (2, 8, 16, 32):
        m = team(n)
        cs = [tp.colour(m, r) for r in m.names]
        assert len(set(cs)) == n
        assert not set(cs) & set(tp.region_colours(m).values())


def _patch_colours(fig) -> set[str]:
    return {to_hex(p.get_edgecolor()) for ax in fig.axes for p in ax.patches}


def test_trajectory_shows_time_and_keeps_regions_apart_from_robots() -> None:
    m = team(4)
    fig = tp.trajectory_figure(m, paths(m))
    ax = fig.axes[0]
    dots = [c for c in ax.collections if c.get_array() is not None]
    assert len(dots) == 4  # one set of time dots per robot, coloured by time
    assert np.allclose(dots[0].get_array(), np.arange(1, 11) * 2.0)  # every 2 s of 20 s
    assert any("t (s)" in a.get_ylabel() for a in fig.axes[1:])  # the colourbar
    labels = {t.get_text() for t in ax.texts}
    assert {"2", "4", "10"} <= labels  # up to 4 robots each dot says its time
    robots = {tp.colour(m, r) for r in m.names}
    regions = set(tp.region_colours(m).values())
    edges = _patch_colours(fig)
    assert regions <= edges and robots & edges  # both drawn, in colours of their own
    assert not regions & robots


def test_controls_draw_the_bounds_of_u() -> None:
    m = team(3)
    K = 40
    t = np.arange(K + 1) * m.tau
    u = {r: np.c_[np.full(K, 0.5), np.full(K, -0.2)] for r in m.names}
    fig = tp.controls_figure(m, t, u)
    ax_v, ax_w = fig.axes[:2]

    def dashed(ax) -> set[float]:
        return {ln.get_ydata()[0] for ln in ax.lines if ln.get_linestyle() == "--"}

    assert dashed(ax_v) == {-1.0, 1.0} and dashed(ax_w) == {-1.5, 1.5}


def test_robustness_figure_colours_sub_tasks_by_robot_and_shows_the_pair_margin() -> None:
    m = team(3, "F[0,20] r0.g0 & F[0,20] r1.g0 & F[10,20] (r1.g1 | r2.g1)")
    st = paths(m)
    fig = tp.robustness_figure(m, np.arange(41) * m.tau, st)
    ax_r, ax_p = fig.axes[:2]
    colours = [to_hex(ln.get_color()) for ln in ax_r.lines if len(ln.get_xdata()) > 2]
    assert colours[:2] == [tp.colour(m, "r0"), tp.colour(m, "r1")]
    assert colours[2] == "#000000"  # across robots
    # the closest pair: they all end at one point, so the margin goes negative
    (margin,) = [ln for ln in ax_p.lines if len(ln.get_xdata()) > 2]
    assert float(np.min(margin.get_ydata())) < 0
    assert any("closest" in t.get_text() for t in ax_p.texts)


def test_thirty_two_robots_get_a_legend_below_the_map_in_rows() -> None:
    m = team(32)
    fig = tp.trajectory_figure(m, paths(m))
    (leg,) = fig.legends
    assert len(leg.get_texts()) == 32 and leg._ncols == tp.LEGEND_COLS
    fig.canvas.draw()
    leg_box = leg.get_window_extent()
    map_box = fig.axes[0].get_window_extent()
    assert leg_box.y1 < map_box.y0  # below the map, not over the paths
    named = [t.get_text() for t in fig.axes[0].texts if t.get_text()]
    # each robot named at its start, the regions by name; no time labels (dots only)
    assert sorted(named) == sorted([*m.names, *m.regions])


def test_check_figure_marks_collisions_pairs_and_failures() -> None:
    """``check --plot`` of a team: a robot's collision, a pair too close and a violated
    sub-task are each marked and named in a legend of their own, below the robots'."""
    from stlctl.team.check import Approach

    m = team(2)
    s = paths(m)
    t = np.arange(41) * m.tau
    bad = Approach("r0", "r1", 0.02, 5.0, 10, 0.0, 0.25, 3)
    fig = tp.check_figure(
        m,
        t,
        s,
        collisions={"r0": [{"segment": 7, "t": 3.5, "obstacle": 0}], "r1": []},
        pairs=[bad],
        failures=[("F[0,20] r1.g0", 20.0, ["r1"])],
    )
    stamps = [x.get_text() for x in fig.axes[0].texts]
    assert "r0 3.5 s" in stamps and "r0-r1 0.02 m, 5 s" in stamps and "1" in stamps
    assert len(fig.legends) == 2
    robots = [x.get_text() for x in fig.legends[0].get_texts()]
    marks = [x.get_text() for x in fig.legends[1].get_texts()]
    assert robots == ["r0", "r1"]
    assert marks == [
        "collision (r0), first time stamped",
        "too close (the pair at its closest, stamped)",
        "1: F[0,20] r1.g0 fails, t = 20 s",
    ]
    # the robots' legend sits above the marks' (both below the map)
    fig.canvas.draw()
    r_box = fig.legends[0].get_window_extent()
    m_box = fig.legends[1].get_window_extent()
    assert r_box.y0 >= m_box.y1 - 1 and fig.axes[0].get_window_extent().y0 >= r_box.y1 - 1
    plain = tp.check_figure(m, t, s, pairs=[Approach("r0", "r1", 1.0, 5.0, 10, 0.0, 0.25)])
    assert len(plain.legends) == 1  # nothing went wrong: the trajectory figure as it is
