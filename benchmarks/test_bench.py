"""Tests of the benchmark helpers (run with ``.venv/bin/pytest benchmarks/test_bench.py``)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import shapely

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_common
import bench_figures
import bench_parts
import bench_profile
import bench_report
import bench_scaling
import bench_success
import bench_whole


def test_median_and_percentile() -> None:
    assert bench_common.median([3.0, 1.0, 2.0]) == 2.0
    assert bench_common.median([4.0, 1.0, 2.0, 3.0]) == 2.5
    assert bench_common.median([]) is None
    assert bench_common.median([float("nan"), 1.0]) == 1.0
    assert bench_common.percentile(list(range(11)), 90) == pytest.approx(9.0)
    assert bench_common.percentile([1.0, 2.0], 50) == pytest.approx(1.5)


def test_scale_spec_times_scales_every_interval_only() -> None:
    spec = "G[0,10] F[0,10] (p1 & p2) & (!p4 U[0,30] p3) & G[30,46] F[0, 4] p5 & F[0,60] p6"
    out = bench_scaling.scale_spec_times(spec, 2)
    assert out == (
        "G[0,20] F[0,20] (p1 & p2) & (!p4 U[0,60] p3) & G[60,92] F[0,8] p5 & F[0,120] p6"
    )
    assert bench_scaling.scale_spec_times("F[0.5,1.5] p1", 4) == "F[2,6] p1"


def test_scaled_scenario_1_has_scaled_horizon() -> None:
    from stlctl.mission import load_mission

    base = bench_scaling.base_dict()
    m1 = load_mission(base)
    m4 = load_mission(bench_scaling.with_horizon(base, 4))
    assert m4.K == 4 * m1.K
    assert load_mission(bench_scaling.with_tau(base, 0.01)).K == 10 * m1.K


@pytest.mark.parametrize("n", [1, 2, 7, 12])
def test_subtask_spec_loads_and_has_n_subtasks(n: int) -> None:
    from stlctl.mission import load_mission
    from stlctl.stl.fragment import subtasks

    d = bench_scaling.with_subtasks(bench_scaling.base_dict(), n)
    m = load_mission(d)
    assert len(subtasks(m.formula, m.tau)) == n
    assert m.K == 600
    assert d["spec"].count("&") == n - 1


def test_random_boxes_respect_gaps_and_keep_out() -> None:
    rng = np.random.default_rng(3)
    keep = [shapely.box(0, 0, 2, 2)]
    boxes = bench_scaling.random_boxes(40, rng, (0, 0, 10, 6), keep, gap=0.25)
    assert len(boxes) == 40
    geoms = [shapely.box(*b) for b in boxes]
    for i, g in enumerate(geoms):
        assert g.distance(keep[0]) >= 0.25 - 1e-9
        assert shapely.box(0, 0, 10, 6).buffer(-0.25 + 1e-9).contains(g)
        for h in geoms[i + 1 :]:
            assert g.distance(h) >= 0.25 - 1e-3  # boxes are rounded to 1e-4
    # a full map gives up and returns fewer boxes
    assert len(bench_scaling.random_boxes(500, rng, (0, 0, 2, 2), [], tries=300)) < 500


def test_with_obstacles_replaces_obstacles_and_loads() -> None:
    from stlctl.mission import load_mission

    m = load_mission(bench_scaling.with_obstacles(bench_scaling.base_dict(), 30, seed=1))
    assert len(m.obstacles) == 30
    for o in m.obstacles:
        assert not any(o.geom.intersects(r.geom) for r in m.regions.values())


def test_check_waypoints_flags_speed_collision_and_spec() -> None:
    from stlctl.mission import load_mission

    d = {
        "workspace": {"box": [0, 0, 10, 6]},
        "tau": 1.0,
        "robot": {"start": [0.5, 0.5, 0.0], "v": [-1, 1]},
        "obstacles": [{"box": [4, 0, 5, 1]}],
        "regions": {"goal": {"box": [8, 0, 9, 1]}},
        "spec": "F[0,10] goal",
    }
    m = load_mission(d)
    t = np.arange(11.0)
    # straight through the obstacle at 0.8 m/s, reaching goal at t = 10
    line = np.column_stack([t, 0.5 + 0.8 * t, np.full_like(t, 0.5)])
    r = bench_success.check_waypoints(m, line)
    assert r["collisions"] > 0 and r["speed_ok"] and r["spec_ok"] and not r["ok"]
    # over the obstacle (y = 2), too fast in one step, never reaching the goal
    fast = np.column_stack([t, np.r_[0.5, 2.5, np.full(9, 3.0)], np.full_like(t, 2.0)])
    fast[0, 2] = 0.5
    r = bench_success.check_waypoints(m, fast)
    assert not r["speed_ok"] and not r["spec_ok"] and r["max_speed"] > 1.0 and not r["ok"]


def test_parse_importtime() -> None:
    text = "\n".join(
        [
            "import time: self [us] | cumulative | imported package",
            "import time:       100 |        100 |     _io",
            "import time:      2000 |      50000 |   numpy",
            "import time:       300 |        300 |       shapely.lib",
            "import time:      1000 |       8000 |   shapely",
            "import time:       700 |        700 |     numpy",
            "import time:      1500 |      60000 | stlctl.geometry",
            "import time:       500 |        500 | stlctl.cli",
        ]
    )
    out = bench_profile.parse_importtime(text)
    pk = out["packages_s"]
    assert pk["numpy"] == pytest.approx(0.0027)
    assert pk["shapely"] == pytest.approx(0.0013)
    assert pk["stlctl (own modules)"] == pytest.approx(0.002)
    assert pk[bench_profile.OTHER] == pytest.approx(0.0001)
    assert out["total_s"] == pytest.approx(0.0605)
    assert sum(pk.values()) == pytest.approx(0.0061)


def test_read_usage(tmp_path: Path) -> None:
    f = tmp_path / "u"
    f.write_text("Command exited with non-zero status 1\n204800 0.50 0.25\n")
    assert bench_whole.read_usage(f) == (200.0, pytest.approx(0.75))
    assert bench_whole.read_usage(tmp_path / "missing") == (None, None)


def test_readme_markers(tmp_path: Path) -> None:
    f = tmp_path / "README.md"
    f.write_text(f"head\n{bench_report.START}\nold\n{bench_report.END}\ntail\n")
    assert bench_report.update_readme("new text\n", f)
    assert f.read_text() == f"head\n{bench_report.START}\nnew text\n{bench_report.END}\ntail\n"
    g = tmp_path / "other.md"
    g.write_text("no markers\n")
    assert not bench_report.update_readme("x\n", g)
    assert g.read_text() == "no markers\n"


def _scaling(t600: float, t6000: float) -> dict:
    def pt(tau: float, k: int, s: float) -> dict:
        return {"value": tau, "K": k, "seconds_median": s, "cpu_median_s": s}

    return {"sweeps": {"tau": [pt(0.1, 600, t600), pt(0.01, 6000, t6000)]}}


def test_targets_marks() -> None:
    whole = {
        "summary": {
            "paper-scenario-1": {
                "K": 600,
                "runs": 20,
                "wall_median_s": 0.8,
                "wall_p90_s": 0.9,
                "cpu_median_s": 0.7,
                "peak_mb_median": 90.0,
                "peak_mb_max": 320.0,
            }
        }
    }
    success = {
        "meta": {"seeds": 100},
        "summary": {
            "a": {"seeds": 100, "planner_ok": 100, "full_seeds": 100, "full_ok": 98},
            "b": {"seeds": 100, "planner_ok": 99, "full_seeds": 100, "full_ok": 100},
        },
    }
    marks = [ok for _, _, ok in bench_report.targets(whole, success, _scaling(0.3, 2.7))]
    assert marks == [True, False, True, False, True]
    marks = [ok for _, _, ok in bench_report.targets(None, None, _scaling(0.3, 3.3))]
    assert marks == [False]


def test_solve_command_measures_one_process(tmp_path: Path) -> None:
    cmd = bench_whole.solve_command(Path("m.yaml"), tmp_path / "o", 3, tmp_path / "rss")
    assert "--seed" in cmd and "3" in cmd and "--no-plots" in cmd and "-q" in cmd
    assert cmd[-8:-6] == ["solve", "m.yaml"]


def test_finer_missions_have_ten_times_the_steps() -> None:
    from stlctl.mission import load_mission, load_mission_file

    for path in bench_common.mission_files():
        m = load_mission_file(path)
        fine = load_mission(bench_scaling.finer(path, bench_scaling.FINER))
        assert fine.K == bench_scaling.FINER * m.K and fine.spec == m.spec


def test_report_lists_every_finer_mission() -> None:
    row = {
        "mission": "either-or",
        "K": 4000,
        "seeds": 2,
        "verified": 1,
        "seconds_median": 0.5,
        "seconds_max": 0.7,
        "stage_median_s": {"optimise": 0.4},
        "coarse_converged": 2,
        "failures": ["infeasible (optimiser_failed): seed(s) 1"],
    }
    scaling = {
        "meta": {
            "seeds": 2,
            "date": "d",
            "cpu_count": 2,
            "cpu_model": "cpu",
            "python": "3.11",
            "versions": {"casadi": "3.8"},
        },
        "sweeps": {"tau": [], "horizon": [], "obstacles": [], "subtasks": []},
        "finer": {"factor": 10, "missions": [row]},
    }
    text = bench_report.render(None, None, scaling, None)
    assert "**Every mission at tau / 10**" in text
    line = next(ln for ln in text.splitlines() if ln.startswith("| either-or"))
    assert "| 4000 | 1/2 |" in line and "| 2/2 |" in line and "seed(s) 1" in line


def test_figures_summary_targets_and_render() -> None:
    rows = [
        {"exit": 0, "wall_s": w, "cpu_s": 1.0, "status": "solved", "seconds": {"plot": 0.2,
         "write": 0.02}, "pngs": ["plan.png"]}
        for w in (0.8, 0.9, 1.4)
    ]  # fmt: skip
    s = bench_figures._summary(rows)
    assert s["runs"] == 3 and s["solved"] == 3 and s["wall_median_s"] == 0.9
    assert s["plot_median_s"] == 0.2 and s["pngs"] == ["plan.png"]
    none = bench_figures._summary([dict(rows[0], wall_s=0.5, seconds={})])
    assert none["plot_median_s"] is None
    data = {
        "meta": {
            "date": "d", "cpu_count": 2, "cpu_model": "cpu", "load_average": [1.0],
            "git": {"commit": "0123456789abcdef"},
        },
        "solve": {"figures": s, "no_plots": none},
        "render": {"import_and_warm_up_s": 0.3, "png": {"plan": 0.1}, "png_pdf_svg": {}},
        "animate": {"mission_seconds": 60.0, "fps": 10, "frames": 601, "wall_median_s": 3.0,
                    "cpu_median_s": 2.5, "gif_mb": 1.2},
    }  # fmt: skip
    ((target, measured, ok),) = bench_figures.targets(data)
    assert "with its figures" in target
    assert ok is True and "0.90 s median" in measured and "0.50 s" in measured
    text = bench_figures.render(data)
    assert "| plan | 0.100 | - |" in text and "601 frames" in text
    assert bench_figures.targets(None) == [] and "fills this part" in bench_figures.render(None)


def test_part_targets_pass_and_fail_on_their_limits() -> None:
    import bench_parts

    maps = {"cells": 10, "polygons": 3, "load_s": 0.5, "solve_median_s": 3.5, "verified": 2}
    maps["solve_runs"] = [{}, {}]
    (load, solve) = bench_parts.maps_targets(maps)
    assert load[2] is True and solve[2] is False
    assert bench_parts.maps_targets(None) == []
    rnd = {"summary": {"missions": 1000, "infeasible_with_witness": 5, "errors": 0}}
    assert bench_parts.random_give_up_target(rnd)[0][2] is True
    rnd["summary"]["errors"] = 1
    assert bench_parts.random_give_up_target(rnd)[0][2] is False
    cx = {"results": {"parse/a": {"ratio": 9.0}, "decompose/F": {"ratio": 40.0}}}
    (p, d) = bench_parts.complexity_targets(cx)
    assert p[2] is True and d[2] is False


def test_success_merge_replaces_only_the_missions_run_now() -> None:
    old = {
        "meta": {"git": "a"},
        "summary": {"m1": {"full_ok": 90}, "m2": {"full_ok": 100}},
        "runs": {"m1": [1], "m2": [2]},
    }
    new = {"meta": {"git": "b"}, "summary": {"m1": {"full_ok": 100}}, "runs": {"m1": [3]}}
    out = bench_success.merge(old, new)
    assert out["summary"] == {"m1": {"full_ok": 100}, "m2": {"full_ok": 100}}
    assert out["runs"] == {"m1": [3], "m2": [2]}
    assert out["meta"]["git"] == "b" and out["meta"]["missions_run_here"] == ["m1"]
    assert out["meta"]["earlier_missions_meta"] == {"git": "a"}
    assert bench_success.merge(None, new) is new
    assert bench_success.merge({"summary": {"m1": {}}, "runs": {}}, new) is new  # nothing kept


def test_before_targets_pass_only_when_every_mission_is_as_fast_and_as_often_solved() -> None:
    import bench_before

    def row(b: float, n: float, solved: tuple[int, int] = (20, 20)) -> dict:
        side = lambda c, s: {"cpu_median_s": c, "wall_median_s": 2 * c, "solved": s}  # noqa: E731
        return {"before": side(b, solved[0]), "now": side(n, solved[1]), "ratio": round(n / b, 3)}

    data = {
        "meta": {"before": {"ref": "v1"}},
        "missions": {"paper-scenario-1": row(0.5, 0.44), "mixed-shapes": row(0.6, 0.6)},
    }
    [(target, measured, ok)] = bench_before.targets(data)
    assert ok and "v1" in target and "S1 0.50→0.44 s" in measured and "mixed-shapes" in measured
    data["missions"]["mixed-shapes"] = row(0.6, 0.62)  # CPU 3 % more: within the 5 %
    assert bench_before.targets(data)[0][2] is True
    data["missions"]["mixed-shapes"] = row(0.6, 0.66)
    assert bench_before.targets(data)[0][2] is False
    data["missions"]["mixed-shapes"] = row(0.6, 0.5, solved=(20, 19))
    assert bench_before.targets(data)[0][2] is False
    assert bench_before.targets(None) == [] and bench_before.targets({"missions": {}}) == []


def test_online_targets_need_95_of_100_seeds_and_a_verdict_for_the_rest() -> None:
    import bench_online

    def file(date: str, seeds: range, bad: dict[int, str]) -> dict:
        runs = [
            {"seed": s, "accepted": s not in bad, "status": bad.get(s, "solved"),
             "reason": "none" if s not in bad else "planner_budget",
             "message": "" if bad.get(s) == "solved" else "said"}
            for s in seeds
        ]  # fmt: skip
        meta = {"date": date, "git": {"commit": "abcdef0"}}
        return {"meta": meta, "scenarios": [{"mission": "x/s-crossing.yaml", "runs": runs}]}

    # seeds over two files add up; the newer file's run of a seed replaces the older one's
    files = [file("2", range(50, 100), {}), file("1", range(50), {9: "unsolved", 60: "x"})]
    ((_, measured, ok),) = bench_online.targets(None, files)
    assert ok is True and measured.startswith("99/100 accepted; seed 9: unsolved")
    files.append(file("3", range(5), {1: "unsolved", 2: "unsolved", 3: "unsolved"}))
    files.append(file("4", range(5, 8), {5: "unsolved", 6: "unsolved"}))
    assert bench_online.targets(None, files)[0][2] is False  # 94/100
    silent = [file("1", range(100), {4: "solved"})]  # rejected but said solved
    assert "1 without a verdict" in bench_online.targets(None, silent)[0][1]
    assert bench_online.targets(None, silent)[0][2] is False
    assert bench_online.targets(None, [file("1", range(20), {})])[0][2] is False  # 20 seeds
    lat = {"meta": {"load_before": [3.0], "git": {"commit": "abc"}}, "met": True}
    lat["summary"] = {"median_s": 0.05, "p95_s": 0.1, "median_cpu_s": 0.02, "p95_cpu_s": 0.04}
    lat["summary"]["n"] = 60
    assert bench_online.targets(lat, [])[0][2] is True


def test_uncertified_finds_only_infeasible_verdicts_without_a_kind() -> None:
    data = {
        "runs": {
            "a": [
                {"status": "infeasible", "reason": "unreachable", "certificate": "too_far"},
                {"status": "infeasible", "reason": "unreachable", "certificate": None},
                {"status": "solved", "reason": "none"},
            ],
            "b": [{"status": "infeasible", "reason": "unreachable", "certificate": {"kind": ""}}],
        },
        "ipopt": {"status": "infeasible"},  # a solver's status, not a verdict: no reason
        "report": {"status": "infeasible", "reason": "unreachable",
                   "certificate": {"kind": "disconnected", "subtask": "F[0,5] g"}},
    }  # fmt: skip
    assert bench_common.uncertified(data) == [".runs.a[1]", ".runs.b[0]"]
    rows = bench_parts.certificate_targets({"x": data, "y": None})
    ((target, measured, ok),) = rows
    assert "certificate kind" in target
    assert ok is False and "2/4" in measured and "x 2" in measured
    data["runs"]["a"][1]["certificate"] = "empty"
    data["runs"]["b"][0]["certificate"] = {"kind": "start_outside"}
    assert bench_parts.certificate_targets({"x": data})[0][2] is True
    assert bench_common.certificate_kind({"certificate": {"kind": "too_far"}}) == "too_far"
    assert bench_common.certificate_kind({"certificate": None}) is None


def test_whole_process_row_carries_the_certificate_kind(tmp_path: Path) -> None:
    row = bench_whole.run_one(bench_common.MISSIONS / "infeasible-too-far.yaml", 0, tmp_path)
    assert row["status"] == "infeasible" and row["certificate"] == "too_far", row
    assert bench_whole.summarise([row])["failures"] == {"infeasible (unreachable)": 1}
    row["certificate"] = None
    assert bench_whole.summarise([row])["failures"] == {"infeasible without a certificate": 1}


def test_merge_missions_keeps_what_the_run_did_not_measure() -> None:
    old = {"meta": {"git": "a"}, "baseline": {"s": 1}, "no_bytecode_cache": {"runs": 5},
           "summary": {"m1": 1, "m2": 2}, "runs": {"m1": [1], "m2": [2]}}  # fmt: skip
    new = {"meta": {"git": "b"}, "baseline": {"s": 2}, "no_bytecode_cache": None,
           "summary": {"m1": 3}, "runs": {"m1": [3]}}  # fmt: skip
    out = bench_common.merge_missions(old, new)
    assert out["summary"] == {"m1": 3, "m2": 2} and out["baseline"] == {"s": 1}
    assert out["no_bytecode_cache"] == {"runs": 5}
    assert out["meta"]["measured_here"] == {"baseline": {"s": 2}}
    assert out["meta"]["earlier_missions_meta"] == {"git": "a"}
