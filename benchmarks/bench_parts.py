"""Target rows of the parts that live in their own scripts: ``maps`` (bench_maps.py, issue 15
point 7), ``complexity`` (bench_complexity.py, issue 11),
and the give-up rate of ``random`` (bench_random.py, issue 13).

Each ``*_targets`` takes that part's ``results/<part>.json`` (or ``None``) and returns
``(target, measured, pass?)`` rows for the README's target table.
"""

from __future__ import annotations

from typing import Any

from bench_common import infeasible_verdicts, uncertified

MAP_LOAD_S = 1.0
MAP_SOLVE_S = 3.0
RANDOM_GIVE_UP = 0.005
PARSE_RATIO = 24.0  # 8x the input: linear is 8x, quadratic 64x
DECOMPOSE_RATIO = 32.0  # 4x the sub-tasks: quadratic is 16x, cubic 64x


def _s(x: float | None, nd: int = 2) -> str:
    return "-" if x is None else f"{x:.{nd}f}"


def _load(meta: dict[str, Any] | None) -> str:
    la = (meta or {}).get("load_average")
    return f"load average {la[0]:.1f}" if la else "load average not recorded"


def maps_targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """A 50 x 50 m occupancy map at 0.05 m: load ≤ 1 s, whole 5-sub-task solve ≤ 3 s median."""
    if not data:
        return []
    cells, polys = data.get("cells"), data.get("polygons")
    load, solve = data.get("load_s"), data.get("solve_median_s")
    runs = data.get("solve_runs") or []
    ok = data.get("verified")
    where = f"{cells:,} cells, {polys} wall polygons" if cells else "the map"
    return [
        (
            f"50 x 50 m occupancy map at 0.05 m: mission load ≤ {MAP_LOAD_S:g} s",
            f"{_s(load)} s (best of repeats; {where})",
            None if load is None else load <= MAP_LOAD_S,
        ),
        (
            f"that map, 5 sub-tasks: whole `stlctl solve --no-plots` ≤ {MAP_SOLVE_S:g} s median",
            f"{_s(solve)} s median, {ok}/{len(runs)} verified ({_load(data.get('meta'))})",
            None if solve is None else solve <= MAP_SOLVE_S and ok == len(runs),
        ),
    ]


def complexity_targets(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """The parser near-linear, the decomposition at most quadratic (best-of timings' ratios)."""
    if not data:
        return []
    res = data.get("results") or {}
    parse = {k: v["ratio"] for k, v in res.items() if k.startswith("parse/")}
    dec = {k: v["ratio"] for k, v in res.items() if k.startswith("decompose/")}
    rows: list[tuple[str, str, bool | None]] = []
    if parse:
        worst = max(parse, key=parse.__getitem__)
        rows.append(
            (
                f"parser: 8x the input costs < {PARSE_RATIO:g}x (linear 8x, quadratic 64x)",
                f"worst {parse[worst]:.1f}x ({worst.removeprefix('parse/')}, "
                f"{len(parse)} input shapes)",
                parse[worst] < PARSE_RATIO,
            )
        )
    if dec:
        worst = max(dec, key=dec.__getitem__)
        rows.append(
            (
                f"decomposition: 4x the sub-tasks costs < {DECOMPOSE_RATIO:g}x (quadratic 16x)",
                f"{dec[worst]:.1f}x (100 -> 400 sub-tasks)",
                dec[worst] < DECOMPOSE_RATIO,
            )
        )
    return rows


def random_give_up_target(data: dict[str, Any] | None) -> list[tuple[str, str, bool | None]]:
    """At most 0.5 % of the random missions (each has a witness, so feasible) give up."""
    if not data or not data.get("summary"):
        return []
    s = data["summary"]
    n = s.get("missions") or 0
    gave_up = s.get(
        "gave_up_with_witness", s.get("infeasible_with_witness", s.get("infeasible", 0))
    ) + s.get("errors", 0)
    if not n:
        return []
    seeds = [g.get("seed") for g in s.get("give_ups") or []]
    shown = ", ".join(str(x) for x in seeds[:12]) + (" ..." if len(seeds) > 12 else "")
    return [
        (
            f"random feasible missions: ≤ {RANDOM_GIVE_UP:.1%} give up",
            f"{gave_up}/{n} = {gave_up / n:.1%}" + (f" (seeds {shown})" if seeds else ""),
            gave_up / n <= RANDOM_GIVE_UP,
        )
    ]


def certificate_targets(results: dict[str, Any]) -> list[tuple[str, str, bool | None]]:
    """Issue 20: every ``infeasible`` verdict in the results (``name`` -> a results document)
    carries a certificate kind; the documents without one are named with their count."""
    docs = {name: data for name, data in results.items() if data}
    if not docs:
        return []
    bad = {name: len(uncertified(data)) for name, data in docs.items()}
    bad = {k: v for k, v in bad.items() if v}
    total = sum(infeasible_verdicts(data) for data in docs.values())
    measured = f"{total - sum(bad.values())}/{total} infeasible verdicts with a certificate kind"
    if bad:
        measured += "; without: " + ", ".join(f"{k} {v}" for k, v in sorted(bad.items()))
    return [("every `infeasible` in make bench carries a certificate kind", measured, not bad)]
