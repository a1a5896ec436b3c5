"""Profiling of one whole ``stlctl solve --no-plots -q`` process (issue 5 item 3).

- ``python -X importtime``: import cost per package group (sum of its modules' self times)
  and the total of all top-level imports;
- pyinstrument (1 ms sampling) of the whole CLI run: every sample's self time is put in the
  category of its deepest recognised frame (a pipeline stage, building problem (22), IPOPT
  solve, output writing, or ``imports``: finding, reading, unmarshalling, loading extension
  modules and running module bodies, wherever the import happens);
- repeated ``repeats`` times, medians reported; the last pyinstrument tree is kept as text.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

from bench_common import RESULTS, SCENARIO_1, child_env, machine_info, median, say

# top-level module -> the group its import time is reported under
GROUPS = {
    "numpy": "numpy",
    "shapely": "shapely",
    "casadi": "casadi",
    "typer": "typer",
    "click": "typer",
    "rich": "rich",
    "pygments": "rich",
    "markdown_it": "rich",
    "mdurl": "rich",
    "yaml": "yaml",
    "_yaml": "yaml",
    "pydantic": "pydantic (typer's adapters)",
    "pydantic_core": "pydantic (typer's adapters)",
    "annotated_types": "pydantic (typer's adapters)",
    "typing_inspection": "pydantic (typer's adapters)",
    "matplotlib": "matplotlib",
    "stlctl": "stlctl (own modules)",
}
OTHER = "stdlib and the rest"

_LINE = re.compile(r"^import time:\s+(\d+)\s+\|\s+(\d+)\s+\|(\s*)(\S+)\s*$")


def _cli_code(mission: Path, out: Path) -> str:
    argv = ["stlctl", "solve", str(mission), "--no-plots", "-q", "-o", str(out)]
    return (
        f"import sys; sys.argv = {argv!r}\n"
        "from stlctl.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
    )


def parse_importtime(text: str) -> dict[str, Any]:
    """``-X importtime`` stderr -> total top-level import seconds and seconds per group.

    A group's figure is the sum of the *self* times of its modules (:data:`GROUPS`; modules
    of other packages they import count for those), so the groups add up to the total.
    """
    total_us = 0
    group_us: dict[str, int] = {}
    for line in text.splitlines():
        m = _LINE.match(line)
        if not m:
            continue
        self_us, cum_us, indent, name = int(m[1]), int(m[2]), len(m[3]), m[4]
        if indent <= 1:
            total_us += cum_us
        group = GROUPS.get(name.split(".")[0], OTHER)
        group_us[group] = group_us.get(group, 0) + self_us
    return {"total_s": total_us / 1e6, "packages_s": {k: v / 1e6 for k, v in group_us.items()}}


def importtime(mission: Path, repeats: int) -> dict[str, Any]:
    """Median ``-X importtime`` figures over ``repeats`` whole solves."""
    runs = []
    with tempfile.TemporaryDirectory(prefix="stlctl-prof-") as tmp:
        for i in range(repeats):
            code = _cli_code(mission, Path(tmp) / f"o{i}")
            p = subprocess.run(
                [sys.executable, "-X", "importtime", "-c", code],
                capture_output=True,
                text=True,
                env=child_env(),
            )
            runs.append(parse_importtime(p.stderr))
    names = sorted({k for r in runs for k in r["packages_s"]})
    return {
        "total_s": median(r["total_s"] for r in runs),
        "packages_s": {k: median(r["packages_s"].get(k, 0.0) for r in runs) for k in names},
    }


def _in(frame: Any, path_part: str, *functions: str) -> bool:
    fp = frame.file_path or ""
    return path_part in fp.replace("\\", "/") and (not functions or frame.function in functions)


# (category, test(frame, current category)); the deepest matching frame names a sample.
RULES: list[tuple[str, Callable[[Any, str], bool]]] = [
    ("cli / typer", lambda f, c: _in(f, "stlctl/cli/__init__.py", "main")),
    ("pipeline (own code)", lambda f, c: _in(f, "stlctl/pipeline.py", "solve")),
    (
        "imports",
        lambda f, c: (
            _in(f, "importlib._bootstrap", "_find_and_load") or f.function == "_gcd_import"
        ),
    ),
    ("load mission", lambda f, c: _in(f, "stlctl/mission/", "load_mission_file")),
    ("decompose", lambda f, c: _in(f, "stlctl/decompose.py", "decompose")),
    ("sample", lambda f, c: _in(f, "stlctl/planner/", "sample", "planning_space")),
    ("stitch", lambda f, c: _in(f, "stlctl/stitch.py", "stitch")),
    ("corridor", lambda f, c: _in(f, "stlctl/corridor/", "build_corridor", "pair_constraints")),
    ("optimise: setup", lambda f, c: _in(f, "stlctl/optimise/", "optimise", "for_mission")),
    (
        "optimise: build (22)",
        lambda f, c: _in(f, "stlctl/optimise/", "_build", "nlp_functions"),
    ),
    (
        "optimise: IPOPT solve",
        lambda f, c: c == "optimise: setup" and _in(f, "casadi/casadi.py", "__call__"),
    ),
    ("check", lambda f, c: _in(f, "stlctl/check.py", "check_trajectory")),
    ("outputs", lambda f, c: _in(f, "stlctl/outputs.py", "write_result")),
]


def categorise(root: Any) -> dict[str, float]:
    """Self time of every frame under ``root`` summed by category (see :data:`RULES`)."""
    acc: dict[str, float] = defaultdict(float)
    stack = [(root, "other")]
    while stack:
        frame, cat = stack.pop()
        if frame.function == "<module>" and cat != "other":
            cat = "imports"
        else:
            for name, test in RULES:
                if test(frame, cat):
                    cat = name
                    break
        acc[cat] += frame.total_self_time
        # synthetic "[self]" children are already in total_self_time
        stack.extend((ch, cat) for ch in frame.children if not ch.is_synthetic)
    return dict(acc)


def pyinstrument_profile(mission: Path, repeats: int) -> dict[str, Any]:
    """Median seconds per category over ``repeats`` profiled solves; keeps the last tree."""
    from pyinstrument.renderers import ConsoleRenderer
    from pyinstrument.session import Session

    cats: list[dict[str, float]] = []
    durations = []
    text = ""
    with tempfile.TemporaryDirectory(prefix="stlctl-prof-") as tmp:
        for i in range(repeats):
            sess_file = Path(tmp) / f"s{i}.pyisession"
            code = _cli_code(mission, Path(tmp) / f"o{i}")
            subprocess.run(
                [
                    *(sys.executable, "-m", "pyinstrument", "-i", "0.001"),
                    *("-r", "pyisession", "-o", str(sess_file), "-c", code),
                ],
                capture_output=True,
                check=True,
                env=child_env(),
            )
            session = Session.load(sess_file)
            root = session.root_frame()
            durations.append(session.duration)
            cats.append(categorise(root) if root is not None else {})
            if i == repeats - 1:
                text = ConsoleRenderer(unicode=True, color=False, short_mode=True).render(session)
    names = sorted({k for c in cats for k in c})
    per = {k: median(c.get(k, 0.0) for c in cats) for k in names}
    return {
        "duration_s": median(durations),
        "categories_s": dict(sorted(per.items(), key=lambda kv: -(kv[1] or 0.0))),
        "tree_text": text,
    }


def run(repeats: int = 3, mission: Path = SCENARIO_1) -> dict[str, Any]:
    """Both profiles of ``mission``; the pyinstrument tree goes to ``results/profile-*.txt``."""
    with tempfile.TemporaryDirectory(prefix="stlctl-prof-") as tmp:  # byte-compile first
        code = _cli_code(mission, Path(tmp) / "w")
        subprocess.run([sys.executable, "-c", code], check=False, env=child_env())
    say(f"profile: -X importtime x{repeats}")
    imp = importtime(mission, repeats)
    say(f"profile: pyinstrument x{repeats}")
    prof = pyinstrument_profile(mission, repeats)
    RESULTS.mkdir(parents=True, exist_ok=True)
    tree = RESULTS / f"profile-{mission.stem}.txt"
    tree.write_text(prof.pop("tree_text"))
    return {
        "meta": machine_info(part="profile", repeats=repeats, mission=mission.stem),
        "importtime": imp,
        "pyinstrument": prof,
        "tree_file": str(tree.relative_to(RESULTS.parent.parent)),
    }
