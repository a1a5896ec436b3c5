"""Planning a batch: seeds, mission files, one :class:`Run` per file and seed, its job.

Without ``seeds`` each mission runs once with its own ``planner.seed``; a file that does not
load is one run (seed ``None``) with its ``error``; two files with the same ``name`` get
distinct folders (``name-2``, ...) with a warning; folder search skips hidden folders, the
output folder and the ``mission.yaml`` copies inside earlier result folders.
"""

from __future__ import annotations

import os
import re
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from stlctl.errors import BatchError, StlctlError, StlctlWarning

JOB_FORMAT = "stlctl.batch.job/1"
DEFAULT_OUT = Path("out/batch")
_SEED_ITEM = re.compile(r"\s*(\d+)\s*(?:\.\.\s*(\d+)\s*)?\Z")


def default_jobs() -> int:
    """The number of cores this process may use (the default ``-j``)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def parse_seeds(text: str) -> list[int]:
    """``"A..B"`` (inclusive), ``"N"`` or a comma list of those -> the seeds, in order, once."""
    seeds: list[int] = []
    for item in text.split(","):
        m = _SEED_ITEM.match(item)
        if m is None:
            raise BatchError(
                f"--seeds: cannot read {item.strip()!r} in {text!r}; expected A..B "
                "(e.g. 0..9), N, or a comma list like 0..4,7"
            )
        a = int(m.group(1))
        b = int(m.group(2)) if m.group(2) is not None else a
        if b < a:
            raise BatchError(f"--seeds: {a}..{b} is empty; expected A <= B")
        if b - a >= 1_000_000:
            raise BatchError(f"--seeds: {a}..{b} holds more than a million seeds")
        seeds.extend(s for s in range(a, b + 1) if s not in seeds)
    return seeds


def _is_within(path: Path, folder: Path) -> bool:
    try:
        path.relative_to(folder)
    except ValueError:
        return False
    return True


def find_missions(paths: Sequence[Path | str], *, exclude: Path | None = None) -> list[Path]:
    """Mission files: given files as they are, folders searched recursively for ``*.yaml``.

    Hidden folders, anything under ``exclude`` (the output folder) and the ``mission.yaml``
    copies inside earlier result folders are skipped; the same
    file is returned once.  A path that does not exist or a search that finds nothing raises
    :class:`BatchError`.
    """
    if not paths:
        raise BatchError("no mission files or folders given")
    skip = Path(exclude).resolve() if exclude is not None else None
    found: list[Path] = []
    seen: set[Path] = set()

    def add(p: Path) -> None:
        key = p.resolve()
        if key not in seen:
            seen.add(key)
            found.append(p)

    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            hits = []
            for f in sorted(p.rglob("*.yaml")):
                rel = f.relative_to(p)
                if any(part.startswith(".") for part in rel.parts[:-1]):
                    continue
                if skip is not None and _is_within(f.resolve(), skip):
                    continue
                if (f.parent / "report.json").is_file() and f.name == "mission.yaml":
                    continue  # the copy inside an earlier result folder, not a mission
                if f.is_file():
                    hits.append(f)
            if not hits:
                raise BatchError(f"{p}: no mission files (*.yaml) in this folder")
            for f in hits:
                add(f)
        elif p.exists():
            add(p)
        else:
            raise BatchError(f"{p}: no such file or folder")
    return found


@dataclass(frozen=True)
class Run:
    """One mission file x one seed.  ``mission`` is the normalised mission dict (``None`` when
    the file did not load; ``error`` then says why); ``out_dir`` is ``None`` for such runs."""

    index: int
    file: Path
    name: str
    seed: int | None
    mission: dict[str, Any] | None
    error: str | None
    out_dir: Path | None
    warnings: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        return self.name if self.seed is None else f"{self.name} seed {self.seed}"


def _load_file(path: Path) -> tuple[dict[str, Any] | None, str | None, str | None, list[str]]:
    """-> (mission dict, name, error message, warnings) for one mission file."""
    from stlctl.mission import mission_to_dict
    from stlctl.team.mission import TeamMission, load_any, team_mission_to_dict

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            m = load_any(path)  # a team mission (robots:) runs stlctl.team.steps
            dump = team_mission_to_dict if isinstance(m, TeamMission) else mission_to_dict
            data, name, err = dump(m), m.name, None  # type: ignore[arg-type]
        except StlctlError as exc:
            data, name, err = None, None, str(exc)
        except Exception as exc:  # a loader bug must not stop the other missions
            data, name, err = None, None, f"{path}: cannot load ({type(exc).__name__}: {exc})"
    return data, name, err, [str(w.message) for w in caught]


def plan_runs(
    files: Sequence[Path], seeds: Sequence[int] | None, out_dir: Path | str = DEFAULT_OUT
) -> list[Run]:
    """Load the mission files and make one :class:`Run` per file and seed (file order, then
    seed order); output folders ``out_dir/<name>/seed-<n>``."""
    out_dir = Path(out_dir)
    runs: list[Run] = []
    taken: dict[str, Path] = {}
    for path in files:
        data, name, err, warns = _load_file(Path(path))
        base = name or Path(path).stem
        unique, n = base, 1
        while unique in taken:
            n += 1
            unique = f"{base}-{n}"
        if unique != base and data is not None:
            msg = (
                f"{path}: mission name '{base}' is also used by {taken[base]}; "
                f"its results go to {out_dir / unique}"
            )
            warnings.warn(msg, StlctlWarning, stacklevel=2)
            warns.append(msg)
        taken[unique] = Path(path)
        run_seeds: list[int | None]
        if data is None:
            run_seeds = [None]  # one error per broken file, whatever the seeds
        else:
            run_seeds = list(seeds) if seeds else [int(data["planner"]["seed"])]
        for s in run_seeds:
            where = None if data is None else out_dir / unique / f"seed-{s}"
            runs.append(Run(len(runs), Path(path), unique, s, data, err, where, tuple(warns)))
    return runs


def make_job(
    run: Run,
    *,
    time_limit: float | None = None,
    plots: bool = False,
    simulate: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The plain-data job :func:`run_one` takes (picklable, no stlctl objects); ``simulate``:
    the closed loop's options (:func:`stlctl.online.files.simulate_request`) instead of a
    solve."""
    if run.mission is None:
        raise ValueError("a run without a mission has no job")
    return {
        "format": JOB_FORMAT,
        "mission": run.mission,
        "source": str(run.file),
        "seed": run.seed,
        "time_limit": time_limit,
        "plots": bool(plots),
        "simulate": None if simulate is None else dict(simulate),
    }
