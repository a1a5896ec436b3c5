"""Turns ``benchmarks/results/*.json`` into the README's benchmark section and scaling.png.

Only the text between ``<!-- bench:start -->`` and ``<!-- bench:end -->`` of README.md is
replaced; the markers stay.  Targets are design §6.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import bench_random
from bench_common import PAPER_TABLE_1, RESULTS, ROOT

START, END = "<!-- bench:start -->", "<!-- bench:end -->"

TARGET_WALL_S = 1.0
TARGET_PEAK_MB = 300.0
TARGET_K_RATIO = 10.0
TARGET_SUCCESS = 0.99


def _s(x: float | None, nd: int = 2) -> str:
    return "–" if x is None else f"{x:.{nd}f}"


def _mark(ok: bool | None) -> str:
    return "n/a" if ok is None else ("✅ pass" if ok else "❌ FAIL")


def _table(head: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def _fails(d: dict[str, int]) -> str:
    return ", ".join(f"{k}: {v}" for k, v in sorted(d.items())) or "–"


def _seeds(seeds: list[int] | None, most: int = 8) -> str:
    if not seeds:
        return ""
    more = f", … ({len(seeds)})" if len(seeds) > most else ""
    return " (seeds " + ", ".join(map(str, seeds[:most])) + more + ")"


def _point(sweep: list[dict[str, Any]], value: float) -> dict[str, Any] | None:
    return next((p for p in sweep if abs(p["value"] - value) < 1e-12), None)


def k_ratio(
    scaling: dict[str, Any] | None, key: str = "seconds_median"
) -> tuple[float | None, float | None, float | None]:
    """(seconds at K = 600, seconds at K = 6000, their ratio) from the tau sweep; ``key``
    ``seconds_median`` (wall) or ``cpu_median_s``."""
    if not scaling:
        return None, None, None
    sw = scaling["sweeps"]["tau"]
    lo, hi = _point(sw, 0.1), _point(sw, 0.01)
    if not lo or not hi or not lo.get(key) or hi.get(key) is None:
        return None, None, None
    return lo[key], hi[key], hi[key] / lo[key]


def _worst(rates: dict[str, float]) -> str:
    lo = min(rates.values())
    names = [k for k, v in rates.items() if v == lo]
    if len(names) == len(rates):
        return f"{lo:.0%} on every mission"
    return f"worst {lo:.0%} ({', '.join(names)})"


def targets(
    whole: dict[str, Any] | None,
    success: dict[str, Any] | None,
    scaling: dict[str, Any] | None,
    random: dict[str, Any] | None = None,
) -> list[tuple[str, str, bool | None]]:
    """(target, measured, pass?) for design §6."""
    out: list[tuple[str, str, bool | None]] = []
    s1 = (whole or {}).get("summary", {}).get("paper-scenario-1")
    if s1:
        w, m = s1["wall_median_s"], s1["peak_mb_max"]
        cores = (whole or {}).get("meta", {}).get("cpu_count")
        out.append(
            (
                f"Scenario 1 (K = {s1['K']}): whole `stlctl solve --no-plots -q` "
                f"≤ {TARGET_WALL_S:g} s median",
                f"{_s(w)} s median, {_s(s1['wall_p90_s'])} s p90, "
                f"{_s(s1.get('cpu_median_s'))} s CPU ({s1['runs']} runs; load average "
                f"{_s(s1.get('load1_median'), 1)} on {cores} cores)",
                None if w is None else w <= TARGET_WALL_S,
            )
        )
        out.append(
            (
                f"Scenario 1: peak memory ≤ {TARGET_PEAK_MB:g} MB",
                f"{_s(s1['peak_mb_median'], 0)} MB median, {_s(m, 0)} MB max",
                None if m is None else m <= TARGET_PEAK_MB,
            )
        )
    lo, hi, r = k_ratio(scaling)
    if r is not None:
        clo, chi, rc = k_ratio(scaling, "cpu_median_s")
        cpu = (
            f"; CPU time {rc:.1f}x ({_s(chi)} s vs {_s(clo)} s: at large K the linear algebra "
            "runs on both cores, so CPU > wall)"
            if rc is not None
            else ""
        )
        cli = {p["value"]: p for p in scaling.get("tau_cli", [])}
        c600, c6000 = cli.get(0.1, {}).get("wall_median_s"), cli.get(0.01, {}).get("wall_median_s")
        if c600 and c6000:
            out.append(
                (
                    f"K = 6000 within {TARGET_K_RATIO:g}x of K = 600 (whole `stlctl solve "
                    "--no-plots -q` process, wall, as issue 5 times it)",
                    f"{c6000 / c600:.1f}x ({_s(c6000)} s vs {_s(c600)} s)",
                    c6000 / c600 <= TARGET_K_RATIO,
                )
            )
        out.append(
            (
                f"K = 6000 within {TARGET_K_RATIO:g}x of K = 600 (in-process solve only, wall; "
                "stricter: no start-up cost to share)",
                f"{r:.1f}x ({_s(hi)} s vs {_s(lo)} s){cpu}",
                r <= TARGET_K_RATIO,
            )
        )
    if success:
        summ = success["summary"]
        n = success["meta"]["seeds"]
        full = {k: v["full_ok"] / max(1, v["full_seeds"]) for k, v in summ.items()}
        plan = {k: v["planner_ok"] / max(1, v["seeds"]) for k, v in summ.items()}
        if full:
            out.append(
                (
                    f"≥ {TARGET_SUCCESS:.0%} full-solve success over {n} seeds, every mission",
                    _worst(full) + f"; {sum(v['full_ok'] for v in summ.values())}/"
                    f"{sum(v['full_seeds'] for v in summ.values())} overall",
                    all(v >= TARGET_SUCCESS for v in full.values()),
                )
            )
        out.append(
            (
                "issue 3: planner waypoints valid on ≥ 99 of 100 seeds, every mission "
                f"({n} seeds run)",
                _worst(plan),
                all(v >= TARGET_SUCCESS for v in plan.values()),
            )
        )
    row = bench_random.target(random)
    if row:
        out.append(row)
    return out


def _meta_line(meta: dict[str, Any]) -> str:
    git = meta.get("git", {})
    commit = (git.get("commit") or "?")[:10]
    dirty = git.get("dirty_files") or []
    extra = f" + {len(dirty)} uncommitted file(s) in stlctl/ or missions/" if dirty else ""
    la = meta.get("load_average")
    load = f", load average at the end {la[0]:.1f} / {la[1]:.1f} (1 / 5 min)" if la else ""
    return (
        f"{meta['date']}, {meta['cpu_count']} × {meta['cpu_model']}, Python {meta['python']}, "
        f"CasADi {meta['versions'].get('casadi')}, commit `{commit}`{extra}{load}"
    )


def render(
    whole: dict[str, Any] | None,
    success: dict[str, Any] | None,
    scaling: dict[str, Any] | None,
    profile: dict[str, Any] | None,
    random: dict[str, Any] | None = None,
    extra: list[tuple[str, str, bool | None]] | None = None,
    sections: list[str] | None = None,
) -> str:
    """The markdown between the README markers (``extra``: more target rows, e.g. maps, teams;
    ``sections``: more markdown lines at the end, e.g. the team table)."""
    lines: list[str] = []
    metas = [d["meta"] for d in (whole, success, scaling, profile, random) if d]
    if not metas:
        return "(`make bench` fills this section.)"
    lines.append(
        "Measured by `make bench` (`benchmarks/run.py`); method, profile and where the time "
        "goes: [benchmarks/README.md](benchmarks/README.md); every run's raw numbers: "
        "`benchmarks/results/*.json`."
    )
    lines.append("")
    parts = (("whole process", whole), ("success", success), ("scaling", scaling))
    for name, d in (*parts, ("random missions", random)):
        if d:
            q = " (`--quick`)" if d["meta"].get("quick") else ""
            lines.append(f"- {name}{q}: {_meta_line(d['meta'])}")
    lines.append("")

    lines += ["**Targets (design §6)**", ""]
    lines += _table(
        ["target", "measured", ""],
        [[a, b, _mark(c)] for a, b, c in targets(whole, success, scaling, random) + (extra or [])],
    )
    lines += [
        "",
        "Wall times come from a shared 2-core machine (other jobs ran meanwhile: see the load "
        "averages above). The in-process K = 600 solve is only ~0.1 s, so a few hundredths of "
        "a second of noise there move the K = 6000 / K = 600 ratio by 1-2x between runs; where "
        "the time goes: [benchmarks/README.md](benchmarks/README.md).",
        "",
    ]

    if whole:
        n = whole["meta"]["seeds"]
        base = whole.get("baseline", {})
        lines += [
            f"**Whole process**: `stlctl solve M.yaml --no-plots -q --seed s` as a subprocess, "
            f"seeds 0..{n - 1}; wall time around the process; peak memory = max RSS of the "
            f"process (`{whole['meta']['memory_tool']}`); stage seconds from `report.json`; "
            "every trajectory judged again by a separate `stlctl check --json` process. "
            f"Start-up floor: `python -c pass` {_s(base.get('python_startup_s'), 3)} s, "
            f"`stlctl --help` {_s(base.get('stlctl_help_s'), 3)} s.",
            "",
        ]
        rows = []
        for name, s in whole["summary"].items():
            st = s["stage_median_s"]
            rows.append(
                [
                    name,
                    "–" if s["K"] is None else str(s["K"]),  # proved infeasible: no plan, no K
                    f"{s['solved']}/{s['runs']}",
                    f"{s['check_passed']}/{s['runs']}",
                    _s(s["wall_median_s"]),
                    _s(s["wall_p90_s"]),
                    _s(s.get("cpu_median_s")),
                    f"{_s(s['peak_mb_median'], 0)} ({_s(s['peak_mb_max'], 0)})",
                    _s(s["path_length_median"]),
                    _s(st.get("sample"), 3),
                    _s(st.get("corridor"), 3),
                    _s(st.get("optimise"), 3),
                    _s(st.get("check"), 3),
                    _s(st.get("total"), 3),
                ]
            )
        lines += _table(
            [
                "mission",
                "K",
                "solved",
                "check ok",
                "wall med s",
                "p90 s",
                "CPU s med",
                "peak MB med (max)",
                "path m",
                "sample",
                "corridor",
                "optimise",
                "check",
                "solve total",
            ],
            rows,
        )
        bad = {k: s["failures"] for k, s in whole["summary"].items() if s["failures"]}
        if bad:
            lines += ["", "Failures: " + "; ".join(f"{k}: {_fails(v)}" for k, v in bad.items())]
        lines.append("")

    if success:
        n = success["meta"]["seeds"]
        lines += [
            f"**Success over {n} seeds** (in-process, `stlctl.pipeline.solve`): (a) planner only "
            '(`stop_after="stitch"`): the global waypoints Γ as a trajectory satisfy the spec '
            "by the monitor, every segment is off the obstacles and in the workspace, and no "
            "step is faster than v_max; (b) full solve `solved` and `check_trajectory` "
            "satisfied.",
            "",
        ]
        rows = []
        for name, s in success["summary"].items():
            vmax = s.get("planner_max_speed")
            rows.append(
                [
                    name
                    + (
                        " (must say infeasible, unreachable, < 5 s)"
                        if s.get("expect") == "infeasible"
                        else ""
                    ),
                    f"{s['planner_ok']}/{s['seeds']}",
                    _s(vmax),
                    _fails(s["planner_failures"]) + _seeds(s.get("planner_failed_seeds")),
                    f"{s['full_ok']}/{s['full_seeds']}",
                    str(s["retried_plans"]),
                    _fails(s["full_failures"]) + _seeds(s.get("full_failed_seeds")),
                ]
            )
        lines += _table(
            [
                "mission",
                "(a) planner Γ valid",
                "max Γ speed m/s",
                "(a) failures",
                "(b) solved + verified",
                "needed > 1 plan",
                "(b) failures",
            ],
            rows,
        )
        lines.append("")

    if whole:
        lines += [
            "**Paper comparison** (Table 1 of the paper: MATLAB, their machine). The paper "
            "prints no coordinates for regions and obstacles; ours are our own designs that fit "
            "its descriptions (`missions/paper-scenario-*.yaml`), so path lengths compare in "
            "kind, not exactly. Our seconds are the whole `stlctl solve --no-plots` process "
            "(interpreter start-up, imports, solve, output files; median) and, beside them, "
            "the solve alone (`report.json` total, median).",
            "",
        ]
        rows = []
        for name, paper in PAPER_TABLE_1.items():
            s = whole["summary"].get(name)
            ours = paper["ours"]
            milp = paper["milp"]
            rows.append(
                [
                    name,
                    _s(s["wall_median_s"]) if s else "–",
                    _s(s["stage_median_s"].get("total")) if s else "–",
                    _s(s["path_length_median"]) if s else "–",
                    f"{ours[0]:.2f}" if ours else "–",
                    f"{ours[1]:.2f}" if ours else "–",
                    f"{milp[0]:.2f}" if milp else "–",
                    f"{milp[1]:.2f}" if milp else "–",
                ]
            )
        lines += _table(
            [
                "scenario",
                "stlctl s (process)",
                "stlctl s (solve)",
                "stlctl m",
                "paper s",
                "paper m",
                "MILP s",
                "MILP m",
            ],
            rows,
        )
        lines.append("")

    lines += bench_random.render_lines(random)

    if scaling:
        n = scaling["meta"]["seeds"]
        sw = scaling["sweeps"]
        lines += [
            f"**Scaling on Scenario 1** (in-process solve seconds after a warm-up, median over "
            f"{n} seed(s); verified = solved and self-check satisfied).",
            "",
        ]
        lo = _point(sw["tau"], 0.1)
        base = lo["seconds_median"] if lo else None
        cli = {p["value"]: p for p in scaling.get("tau_cli", [])}
        rows = []
        for p in sw["tau"]:
            st = p["stage_median_s"]
            c = cli.get(p["value"], {})
            rows.append(
                [
                    f"{p['value']:g}",
                    str(p["K"]),
                    _s(p["seconds_median"]),
                    _s(p["seconds_median"] / base, 1) + "x" if base else "–",
                    _s(p.get("cpu_median_s")),
                    _s(st.get("sample"), 3),
                    _s(st.get("corridor"), 3),
                    _s(st.get("optimise"), 3),
                    _s(st.get("check"), 3),
                    f"{p['verified']}/{p['seeds']}",
                    _s(c.get("wall_median_s")),
                    _s(c.get("peak_mb_max"), 0),
                ]
            )
        lines += _table(
            [
                "tau s",
                "K",
                "solve s",
                "vs K=600",
                "CPU s",
                "sample",
                "corridor",
                "optimise",
                "check",
                "verified",
                "whole process s",
                "peak MB",
            ],
            rows,
        )
        lines.append("")
        for key, label, col in (
            ("horizon", "horizon x", "K"),
            ("obstacles", "random boxes", "placed"),
            ("subtasks", "sub-tasks", "K"),
        ):
            rows = []
            for p in sw[key]:
                st = p["stage_median_s"]
                rows.append(
                    [
                        f"{p['value']:g}",
                        str(p["K"]) if col == "K" else _s(p["obstacles"], 0),
                        _s(p["seconds_median"]),
                        _s(st.get("sample"), 3),
                        _s(st.get("corridor"), 3),
                        _s(st.get("optimise"), 3),
                        f"{p['verified']}/{p['seeds']}",
                        ", ".join(p["failures"]) or "–",
                    ]
                )
            lines += _table(
                [label, col, "solve s", "sample", "corridor", "optimise", "verified", "failures"],
                rows,
            )
            lines.append("")
        fine = scaling.get("finer") or {}
        if fine.get("missions"):
            f = fine["factor"]
            lines += [
                f"**Every mission at tau / {f}** (K x {f}; in-process, median over {n} seed(s); "
                "coarse = runs whose coarse-to-fine start converged).",
                "",
            ]
            rows = [
                [
                    p["mission"],
                    str(p["K"]),
                    f"{p['verified']}/{p['seeds']}",
                    _s(p["seconds_median"]),
                    _s(p.get("seconds_max")),
                    _s(p["stage_median_s"].get("optimise"), 3),
                    f"{p.get('coarse_converged', 0)}/{p['seeds']}",
                    ", ".join(p["failures"]) or "–",
                ]
                for p in fine["missions"]
            ]
            lines += _table(
                ["mission", "K", "verified", "solve s", "max s", "optimise", "coarse", "failures"],
                rows,
            )
            lines.append("")
        lines += ["![scaling](benchmarks/results/scaling.png)", ""]
    lines += sections or []
    return "\n".join(lines).rstrip() + "\n"


def update_between(path: Path, text: str, start: str = START, end: str = END) -> bool:
    """Replace the text between two markers of ``path``; ``False`` (file untouched) when they
    are missing."""
    old = path.read_text()
    i, j = old.find(start), old.find(end)
    if i < 0 or j < i:
        return False
    new = old[: i + len(start)] + "\n" + text + old[j:]
    if new != old:
        path.write_text(new)
    return True


def update_readme(text: str, readme: Path = ROOT / "README.md") -> bool:
    """README.md's benchmark section (between ``START`` and ``END``)."""
    return update_between(readme, text)


PROFILE_START, PROFILE_END = "<!-- profile:start -->", "<!-- profile:end -->"


def render_profile(profile: dict[str, Any] | None, whole: dict[str, Any] | None) -> str:
    """benchmarks/README.md's generated profile tables."""
    if not profile:
        return "(`benchmarks/run.py --only profile` fills this part.)\n"
    meta = profile["meta"]
    imp, prof = profile["importtime"], profile["pyinstrument"]
    lines = [f"Measured {_meta_line(meta)}; medians of {meta['repeats']} run(s).", ""]
    if whole:
        base = whole.get("baseline", {})
        s1 = whole["summary"].get(meta["mission"], {})
        lines += _table(
            ["whole process", "s"],
            [
                ["`python -c pass` (interpreter start-up)", _s(base.get("python_startup_s"), 3)],
                ["`stlctl --help` (start-up + CLI imports)", _s(base.get("stlctl_help_s"), 3)],
                [
                    "`stlctl --help` without a bytecode cache (`PYTHONDONTWRITEBYTECODE=1`)",
                    _s(base.get("stlctl_help_no_pyc_s"), 3),
                ],
                [f"`stlctl solve {meta['mission']}` wall, median", _s(s1.get("wall_median_s"), 3)],
                [
                    "  of which `pipeline.solve` (report.json total)",
                    _s((s1.get("stage_median_s") or {}).get("total"), 3),
                ],
                [
                    "  of which building problem (22) (numpy oracle + nlpsol)",
                    _s(s1.get("ipopt_build_median_s"), 3),
                ],
                ["  of which IPOPT solve", _s(s1.get("ipopt_solve_median_s"), 3)],
                [
                    "the same solve without a bytecode cache, median",
                    _s((whole.get("no_bytecode_cache") or {}).get("wall_median_s"), 3),
                ],
            ],
        )
        lines.append("")
    pk = sorted(imp["packages_s"].items(), key=lambda kv: -(kv[1] or 0.0))
    lines += [
        "`python -X importtime` of the same solve (seconds; each group is the sum of its "
        "modules' self times, so the groups add up to the total):",
        "",
    ]
    lines += _table(
        ["package", "s"],
        [[k, _s(v, 3)] for k, v in pk] + [["**all top-level imports**", _s(imp["total_s"], 3)]],
    )
    lines += [
        "",
        f"pyinstrument, 1 ms sampling, whole CLI run inside the interpreter "
        f"({_s(prof['duration_s'], 3)} s profiled; profiling slows it down): self time by "
        "the deepest recognised frame (`imports` = finding, reading, unmarshalling, "
        "loading extension modules and running module bodies, wherever the import happens; "
        "`cli / typer` = Typer's own work outside the command).",
        "",
    ]
    cats = [(k, v) for k, v in prof["categories_s"].items() if v and v >= 0.0005]
    lines += _table(
        ["category", "s", "share"],
        [[k, _s(v, 3), f"{v / prof['duration_s']:.0%}"] for k, v in cats],
    )
    lines += ["", f"Full call tree of the last run: `{profile['tree_file']}`.", ""]
    return "\n".join(lines)


def _k_ticks(ax: Any, sweeps: dict[str, Any]) -> None:
    from matplotlib.ticker import NullFormatter

    ks = sorted({p["K"] for p in sweeps["tau"]})  # the horizon sweep's 2400 would crowd 3000
    ax.set_xticks(ks, [str(k) for k in ks])
    ax.xaxis.set_minor_formatter(NullFormatter())


def plot_scaling(scaling: dict[str, Any], path: Path = RESULTS / "scaling.png") -> Path:
    """Four panels: seconds against K (tau and horizon sweeps), stages against K, seconds
    against obstacle count and against sub-task count."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sw = scaling["sweeps"]
    fig, ax = plt.subplots(2, 2, figsize=(10, 7.5))
    a = ax[0, 0]
    for key, label, marker in (("tau", "tau sweep", "o"), ("horizon", "horizon sweep", "s")):
        pts = [(p["K"], p["seconds_median"]) for p in sw[key] if p["seconds_median"]]
        if pts:
            a.plot(*zip(*pts, strict=True), marker=marker, label=label)
    lo = _point(sw["tau"], 0.1)
    if lo and lo["seconds_median"]:
        ks = [p["K"] for p in sw["tau"]]
        k0, t0 = lo["K"], lo["seconds_median"]
        a.plot(ks, [t0 * k / k0 for k in ks], "k:", label="linear in K")
        a.plot([k0, 10 * k0], [TARGET_K_RATIO * t0] * 2, "r--", lw=1, label="target: 10x at 10 K")
    a.set(xscale="log", yscale="log", xlabel="K (steps)", ylabel="solve s (median)")
    _k_ticks(a, sw)
    a.set_title("time against K")
    a.legend(fontsize=8)
    a = ax[0, 1]
    for stage in ("sample", "corridor", "optimise", "check"):
        pts = [(p["K"], p["stage_median_s"].get(stage)) for p in sw["tau"]]
        pts = [(k, s) for k, s in pts if s]
        if pts:
            a.plot(*zip(*pts, strict=True), marker="o", label=stage)
    a.set(xscale="log", yscale="log", xlabel="K (tau sweep)", ylabel="stage s (median)")
    _k_ticks(a, sw)
    a.set_title("stages against K")
    a.legend(fontsize=8)
    for a, key, xlabel in (
        (ax[1, 0], "obstacles", "random box obstacles"),
        (ax[1, 1], "subtasks", "sub-tasks (K = 600)"),
    ):
        xs = [p["obstacles"] if key == "obstacles" else p["value"] for p in sw[key]]
        ys = [p["seconds_median"] for p in sw[key]]
        a.plot(xs, ys, marker="o")
        for x, y, p in zip(xs, ys, sw[key], strict=True):
            a.annotate(
                f"{p['verified']}/{p['seeds']}",
                (x, y),
                fontsize=7,
                xytext=(3, 3),
                textcoords="offset points",
            )
        a.set(xlabel=xlabel, ylabel="solve s (median)")
        a.set_ylim(bottom=0)
        a.set_title(f"time against {key} (labels: verified/seeds)")
    fig.suptitle("stlctl scaling on paper Scenario 1")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
