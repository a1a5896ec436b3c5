"""What each start-up trick of ``stlctl/entry.py`` saves (docs/design.md §7), measured.

Runs the whole ``stlctl solve missions/paper-scenario-1.yaml`` process, ``--no-plots`` and
with figures, with every trick (``all``) and with one trick turned off at a time, the variants
interleaved round by round so that a busy machine slows them alike, with a bytecode cache
(``bench_common.child_env``) as an installed tool has.  A trick is turned off by
replacing its function in :mod:`stlctl.entry` (or the painter with one that draws nothing, so
the figures are drawn in the process) before ``main`` runs.  Prints the median wall and CPU
seconds (user + system, children included) of each, and the difference to ``all``::

    .venv/bin/python benchmarks/bench_startup.py [--runs 9] [--mission M.yaml]
        [--variant "no dataclass cache"] [--mode no-plots]

``--variant`` (repeatable) measures only those variants against ``all``; ``--mode`` only
``--no-plots`` or only with figures.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_common import ROOT, child_env

OFF = {
    "all": "",
    "no gc.freeze": (
        "entry._pause_collector = entry._no_trick; entry._freeze_collector = entry._no_trick"
    ),
    "no gc threshold": "entry._collect_less = entry._no_trick",
    "no plain coercion": "entry._coerce_without_pydantic = entry._no_trick",
    "all commands": (  # every command's module, as before cli.app.Commands imported the one named
        "import importlib; f = entry._freeze_collector; entry._freeze_collector = lambda: ("
        "[importlib.import_module(m) for m in importlib.import_module('stlctl.cli.app')"
        ".Commands.modules.values()], f())"
    ),
    "no os._exit": "entry._leave = lambda code: None",
    "no dataclass cache": "entry._cache_dataclass_code = entry._no_trick",
    "no early painter": "entry._start_painter = entry._no_trick",
    "no lazy yaml pattern": "entry._defer_yaml_printable = entry._no_trick",
    "no painter": (
        "import stlctl.plot.painter as pp; pp.Painter.start = classmethod(lambda cls: cls(None))"
    ),
}
"""Each variant: the Python that turns its trick off before ``main`` (``all``: none)."""


def wrapper(off: str) -> str:
    return (
        "import sys; sys.argv[0] = 'stlctl'; import stlctl.entry as entry; "
        + (off + "; " if off else "")
        + "entry.main()"
    )


def one(off: str, args: list[str]) -> tuple[float, float]:
    """(wall, cpu) seconds of one whole process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", wrapper(off), *args],
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        cwd=ROOT,
        env=child_env(),  # a bytecode cache (and the dataclass code beside it), as installed
    )
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=9)
    ap.add_argument("--mission", default="missions/paper-scenario-1.yaml")
    ap.add_argument("--json", type=Path, default=None, help="also write the figures here")
    ap.add_argument("--variant", action="append", choices=[v for v in OFF if v != "all"])
    ap.add_argument("--mode", choices=("no-plots", "plots", "both"), default="both")
    opts = ap.parse_args()
    out: dict[str, dict[str, dict[str, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for plots in (False, True):
            mode = "plots" if plots else "no-plots"
            if opts.mode not in ("both", mode):
                continue
            variants = [v for v in OFF if plots or "painter" not in v]
            if opts.variant:
                variants = [v for v in variants if v == "all" or v in opts.variant]
            times: dict[str, list[tuple[float, float]]] = {v: [] for v in variants}
            for i in range(opts.runs + 1):  # the first round warms the caches, not counted
                for v in variants:
                    folder = Path(tmp) / f"{mode}-{i}-{variants.index(v)}"
                    args = ["solve", opts.mission, "-o", str(folder), "-q"]
                    args += [] if plots else ["--no-plots"]
                    wall, cpu = one(OFF[v], args)
                    if i:
                        times[v].append((wall, cpu))
            base = statistics.median(w for w, _ in times["all"])
            base_cpu = statistics.median(c for _, c in times["all"])
            out[mode] = {}
            for v, ts in times.items():
                wall = statistics.median(w for w, _ in ts)
                cpu = statistics.median(c for _, c in ts)
                out[mode][v] = {"wall": wall, "cpu": cpu}
                print(
                    f"{mode:<9} {v:<17} wall {wall:6.3f} s ({1000 * (wall - base):+5.0f} ms)"
                    f"  cpu {cpu:6.3f} s ({1000 * (cpu - base_cpu):+5.0f} ms)",
                    flush=True,
                )
    if opts.json is not None:
        opts.json.write_text(json.dumps({"runs": opts.runs, "cpus": os.cpu_count(), **out}))


if __name__ == "__main__":
    main()
