"""Cost growth of the parser and the decomposition (moved out of the test suite: timings on a
shared machine are a benchmark, not a test).

``python benchmarks/bench_complexity.py`` prints, for each input shape, the best of a few
timings at two sizes and their ratio: the parser at 1000 and 8000 (linear is 8x, quadratic
64x), the decomposition at 100 and 400 sub-tasks (quadratic is 16x, cubic 64x).
"""

from __future__ import annotations

import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from stlctl.errors import SpecError, SpecSyntaxError
from stlctl.stl.parser import parse


def best_of(fn: Callable[[], object], repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _parse(text: str) -> None:
    try:
        parse(text, regions=("p", "q"))
    except (SpecSyntaxError, SpecError) as exc:
        str(exc)


def main() -> dict[str, dict[str, float]]:
    from test_fuzz import SHAPES

    from stlctl.decompose import decompose
    from stlctl.stl.fragment import subtasks

    out: dict[str, dict[str, float]] = {}
    for name, make, _ in SHAPES:
        small_text, big_text = make(1000), make(8000)
        best_of(lambda t=small_text: _parse(t), 1)
        small = best_of(lambda t=small_text: _parse(t), 3)
        big = best_of(lambda t=big_text: _parse(t), 3)
        out[f"parse/{name}"] = {"small_s": small, "big_s": big, "ratio": big / small}

    def dec(n: int) -> Callable[[], object]:
        subs = subtasks(parse(" & ".join(f"F[0,{i + 1}] p" for i in range(n)), tau=1.0), 1.0)
        return lambda: decompose(subs)

    small, big = best_of(dec(100), 7), best_of(dec(400), 2)
    out["decompose/F-chain"] = {"small_s": small, "big_s": big, "ratio": big / small}
    return out


if __name__ == "__main__":
    res = main()
    if "--json" in sys.argv:
        print(json.dumps(res, indent=1))
    else:
        for k, v in res.items():
            small, big = v["small_s"] * 1e3, v["big_s"] * 1e3
            print(f"{k:45s} {small:8.2f} ms {big:9.2f} ms  x{v['ratio']:.1f}")
