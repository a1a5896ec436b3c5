"""``make bench``: measure stlctl (issue 5, benchmark parts of issues 3 and 4).

Parts (``--only`` picks some; the README section is rebuilt from whatever results exist):

- ``whole``: every mission x ``--seeds`` whole ``stlctl solve --no-plots -q`` processes
  (wall time, peak memory, stage seconds, success, path length, ``stlctl check``);
- ``success``: every mission x ``--success-seeds`` in-process solves: planner-only waypoints
  (issue 3) and full solves;
- ``scaling``: Scenario 1 swept over tau (K), horizon, obstacle count and sub-task count;
- ``profile``: ``-X importtime`` and pyinstrument of one Scenario 1 solve;
- ``figures``: Scenario 1 whole processes with and without figures, per-figure render times,
  ``stlctl animate`` of a 60 s mission (issue 15).
- ``random``: ``--random-count`` seeded random missions, each ``solved`` re-judged by
  ``stlctl check`` in another process and by tests/independent_eval.py (bench_random.py).
- ``maps``: a 50 x 50 m occupancy map at 0.05 m cells, loaded and solved (bench_maps.py).
- ``team``: every mission in ``missions/teams/``: whole processes and success over
  ``--team-seeds`` seeds, each result checked in another process (bench_team.py).
- ``complexity``: cost growth of the parser and the decomposition (bench_complexity.py).
- ``field``: the field's benchmark scenarios (stlpy, STLPlanning) in ``benchmarks/field/`` x
  ``--field-seeds`` whole processes, each ``solved`` checked in another process, beside the
  published STL-GCS and stlpy figures (bench_field.py).
- ``solvers``: IPOPT and FATROP (``optimizer.solver``) on the same problem (22) of every
  one-robot mission x ``--solver-seeds``, and at K = 600 and 6000 (bench_solvers.py).
- ``ros``: ``stlctl check`` of a 10-minute 50 Hz odometry bag, whole process (bench_ros.py).
- ``own``: issue 22's own missions (patrol-hazard, response-doorway, either-or-walled,
  forward-only-30) over ``--own-seeds`` in-process seeds, each trajectory judged by ``stlctl
  check`` in another process, whole-process CPU over ``--seeds``, and the ``time`` and
  ``robust`` objectives on the deliveries over 20 seeds (bench_own.py).
- ``online``: replan latency in process at ~600 remaining steps on the paper's scenarios,
  median and p95 with the stage seconds (bench_online.py).
- ``teamscale``: the mastl-gcbf Cover and Sequence missions at 8, 16 and 32 robots, whole
  processes over ``--seeds`` seeds (3 with --quick), each ``solved`` checked in another
  process, beside Eappen et al.'s published MILP rows (bench_teamscale.py).

Not a part of ``make bench``: ``make bench-before`` (bench_before.py) installs an earlier
version beside this one and times both on the missions it had; its row joins the README table.

Writes ``benchmarks/results/<part>.json`` for each part, ``scaling.png``,
``profile-paper-scenario-1.txt`` and README.md's benchmark section.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_common as common
import bench_figures
import bench_parts
import bench_report as report

PARTS = (
    "whole",
    "success",
    "scaling",
    "profile",
    "figures",
    "random",
    "maps",
    "team",
    "complexity",
    "field",
    "solvers",
    "ros",
    "teamscale",
    "online",
    "own",
)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    """Command-line options (``--quick`` shrinks every part to a smoke run)."""
    p = argparse.ArgumentParser(prog="benchmarks/run.py", description=__doc__.split("\n")[0])
    p.add_argument("--seeds", type=int, default=None, help="whole-process seeds (20; quick 3)")
    p.add_argument(
        "--success-seeds", type=int, default=None, help="in-process seeds (100; quick 10)"
    )
    p.add_argument("--scaling-seeds", type=int, default=None, help="seeds per point (5; quick 1)")
    p.add_argument("--profile-repeats", type=int, default=None, help="profiles (3; quick 1)")
    p.add_argument(
        "--figure-runs", type=int, default=None, help="solves with/without figures (10; quick 3)"
    )
    p.add_argument(
        "--random-count", type=int, default=None, help="random missions (1000; quick 50)"
    )
    p.add_argument("--maps-seeds", type=int, default=None, help="map solves (5; quick 2)")
    p.add_argument(
        "--team-seeds", type=int, default=None, help="seeds per team mission (100; quick 5)"
    )
    p.add_argument(
        "--field-seeds", type=int, default=None, help="seeds per field scenario (100; quick 5)"
    )
    p.add_argument(
        "--field-budget",
        type=float,
        default=None,
        help="s per field scenario at most, then its other seeds are skipped (none; quick 120)",
    )
    p.add_argument(
        "--solver-seeds", type=int, default=None, help="seeds per mission and solver (3; quick 1)"
    )
    p.add_argument(
        "--own-seeds", type=int, default=None, help="in-process seeds, part own (100; quick 5)"
    )
    p.add_argument("--quick", action="store_true", help="a few seeds, short sweeps (~2 min)")
    p.add_argument(
        "--only",
        action="append",
        choices=PARTS,
        help="run only this part (repeatable); others keep their last results",
    )
    p.add_argument(
        "--mission",
        action="append",
        help="only this mission stem (repeatable; whole/success: the other rows are kept)",
    )
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="success workers")
    p.add_argument("--no-readme", action="store_true", help="do not rewrite README.md")
    p.add_argument(
        "--report-only",
        action="store_true",
        help="measure nothing; rebuild the README sections and scaling.png from results/",
    )
    a = p.parse_args(argv)
    a.seeds = a.seeds if a.seeds is not None else (3 if a.quick else 20)
    a.success_seeds = a.success_seeds if a.success_seeds is not None else (10 if a.quick else 100)
    a.scaling_seeds = a.scaling_seeds if a.scaling_seeds is not None else (1 if a.quick else 5)
    a.profile_repeats = (
        a.profile_repeats if a.profile_repeats is not None else (1 if a.quick else 3)
    )
    a.figure_runs = a.figure_runs if a.figure_runs is not None else (3 if a.quick else 10)
    a.random_count = a.random_count if a.random_count is not None else (50 if a.quick else 1000)
    a.maps_seeds = a.maps_seeds if a.maps_seeds is not None else (2 if a.quick else 5)
    a.team_seeds = a.team_seeds if a.team_seeds is not None else (5 if a.quick else 100)
    a.field_seeds = a.field_seeds if a.field_seeds is not None else (5 if a.quick else 100)
    a.own_seeds = a.own_seeds if a.own_seeds is not None else (5 if a.quick else 100)
    a.solver_seeds = a.solver_seeds if a.solver_seeds is not None else (1 if a.quick else 3)
    for name in (
        "seeds",
        "success_seeds",
        "scaling_seeds",
        "profile_repeats",
        "jobs",
        "figure_runs",
        "random_count",
        "maps_seeds",
        "team_seeds",
        "field_seeds",
        "solver_seeds",
        "own_seeds",
    ):
        if getattr(a, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    return a


def main(argv: list[str] | None = None) -> int:
    """Run the chosen parts, write the results, rebuild the README section."""
    args = parse_args(argv)
    parts = [] if args.report_only else (args.only or list(PARTS))
    missions = common.mission_files(args.mission)
    t0 = time.perf_counter()
    if "whole" in parts:
        import bench_whole

        data = bench_whole.run(missions, args.seeds)
        data["meta"]["quick"] = args.quick
        if args.mission:  # only those rows: keep the others of results/whole.json
            data = common.merge_missions(common.read_json("whole"), data)
        common.say(f"wrote {common.write_json('whole', data)}")
    if "success" in parts:
        import bench_success

        data = bench_success.run(missions, args.success_seeds, args.jobs)
        data["meta"]["quick"] = args.quick
        if args.mission:  # only those rows: keep the others of results/success.json
            data = bench_success.merge(common.read_json("success"), data)
        common.say(f"wrote {common.write_json('success', data)}")
    if "scaling" in parts:
        import bench_scaling

        data = bench_scaling.run(args.quick, args.scaling_seeds)
        common.say(f"wrote {common.write_json('scaling', data)}")
    if "profile" in parts:
        import bench_profile

        data = bench_profile.run(args.profile_repeats)
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('profile', data)}")

    if "figures" in parts:
        data = bench_figures.run(args.figure_runs)
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('figures', data)}")

    if "random" in parts:
        import bench_random

        data = bench_random.run(args.random_count, args.jobs)
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('random', data)}")
        common.say(data["summary"]["line"])

    if "maps" in parts:
        import bench_maps

        bench_maps.main(["--seeds", str(args.maps_seeds)])

    if "team" in parts:
        import bench_team

        data = bench_team.run(args.team_seeds, 3 if args.quick else 10, args.jobs)
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('team', data)}")

    if "complexity" in parts:
        import bench_complexity

        data = {"meta": common.machine_info(part="complexity"), "results": bench_complexity.main()}
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('complexity', data)}")

    if "field" in parts:
        import bench_field

        budget = (
            args.field_budget if args.field_budget is not None else (120.0 if args.quick else None)
        )
        data = bench_field.run(args.field_seeds, budget=budget)
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('field', data)}")

    if "solvers" in parts:
        import bench_solvers

        data = bench_solvers.run(args.solver_seeds, 1, args.mission)
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('solvers', data)}")

    if "ros" in parts:
        import bench_ros

        bench_ros.main(["--runs", str(2 if args.quick else 5)])

    if "online" in parts:
        import bench_online

        bench_online.main(["--replans", str(5 if args.quick else 20)])

    if "teamscale" in parts:
        import bench_teamscale

        data = bench_teamscale.run(args.seeds, sizes=(8, 16) if args.quick else (8, 16, 32))
        data["meta"]["quick"] = args.quick
        common.say(f"wrote {common.write_json('teamscale', data)}")

    if "own" in parts:
        import bench_own

        bench_own.run_success(args.own_seeds)
        bench_own.run_missions(args.seeds)
        bench_own.run_objective(3 if args.quick else 20)

    res = {name: common.read_json(name) for name in PARTS}
    import bench_before
    import bench_field
    import bench_online
    import bench_own
    import bench_random
    import bench_ros
    import bench_solvers
    import bench_team
    import bench_teamscale

    bench_team_targets = bench_team.targets
    extra = (
        bench_parts.random_give_up_target(res["random"])
        + bench_parts.maps_targets(res["maps"])
        + bench_team_targets(res["team"])
        + bench_parts.complexity_targets(res["complexity"])
        + bench_figures.targets(res["figures"])
        + bench_before.targets(common.read_json("before"))
        + bench_before.targets(common.read_json(f"before-{bench_before.REDESIGN_REF}"))
        + bench_field.targets(res["field"])
        + bench_solvers.targets(res["solvers"])
        + bench_ros.targets(res["ros"])
        + bench_random.wide_targets(common.read_json("random-wide"))
        + bench_own.targets(res["own"], common.read_json("own-missions"))
        + bench_online.targets(common.read_json("online"), bench_online.crossing_files())
        + bench_parts.certificate_targets(
            {
                **res,
                **{n: common.read_json(n) for n in ("field-success", "own-missions")},
                **{
                    f.stem: common.read_json(f.stem)
                    for f in sorted(common.RESULTS.glob("online-crossings*.json"))
                },
            }
        )
    )
    if res["scaling"]:
        common.say(f"wrote {report.plot_scaling(res['scaling'])}")
    text = report.render(
        res["whole"],
        res["success"],
        res["scaling"],
        res["profile"],
        random=res["random"],
        extra=extra,
        sections=bench_team.render_lines(res["team"])
        + bench_field.render_lines(res["field"])
        + bench_solvers.render_lines(res["solvers"])
        + bench_teamscale.render_lines(res["teamscale"])
        + bench_random.render_wide_lines(common.read_json("random-wide"))
        + bench_own.render_lines(res["own"], common.read_json("own-missions")),
    )
    if not args.no_readme:
        if report.update_readme(text):
            common.say("updated README.md (benchmark section)")
        else:
            common.say("README.md has no bench markers; section not written")
        prof_text = report.render_profile(res["profile"], res["whole"])
        bench_readme = common.ROOT / "benchmarks" / "README.md"
        if bench_readme.exists() and report.update_between(
            bench_readme, prof_text, report.PROFILE_START, report.PROFILE_END
        ):
            common.say("updated benchmarks/README.md (profile tables)")
        if bench_readme.exists() and report.update_between(
            bench_readme,
            bench_figures.render(res["figures"]),
            bench_figures.START,
            bench_figures.END,
        ):
            common.say("updated benchmarks/README.md (figures)")
    rows = report.targets(res["whole"], res["success"], res["scaling"], random=res["random"])
    for target, measured, ok in rows + extra:
        common.say(f"{report._mark(ok):8} {target}: {measured}")
    common.say(f"benchmarks done in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
