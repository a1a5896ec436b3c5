"""Shared helpers of the benchmarks: paths, machine info, statistics, JSON results.

Every results file under ``benchmarks/results/`` is ``{"meta": machine_info(...), ...}`` so a
number can always be traced to the machine, the versions and the git commit it came from.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
MISSIONS = ROOT / "missions"
RESULTS = ROOT / "benchmarks" / "results"
SCENARIO_1 = MISSIONS / "paper-scenario-1.yaml"
TIME_TOOL = "/usr/bin/time"
PYCACHE = Path(tempfile.gettempdir()) / "stlctl-bench-pycache"

# Pan, Fang & Ren, Table 1: (seconds, path length in m); MILP None where the paper gives "-".
PAPER_TABLE_1: dict[str, dict[str, tuple[float, float] | None]] = {
    "paper-scenario-1": {"ours": (5.30, 32.15), "milp": None},
    "paper-scenario-2": {"ours": (3.93, 20.50), "milp": (1.85, 23.77)},
    "paper-scenario-3": {"ours": (3.44, 14.97), "milp": (10.66, 20.50)},
}


def child_env(bytecode_cache: bool = True) -> dict[str, str]:
    """Environment of measured subprocesses.

    With ``bytecode_cache`` (the default) Python may write and reuse ``.pyc`` files, as an
    installed tool does; they go to :data:`PYCACHE` (``PYTHONPYCACHEPREFIX``), not into the
    source tree.  Without it, ``PYTHONDONTWRITEBYTECODE`` is left as the caller has it (set in
    some sandboxes, where every run then compiles stlctl's own sources again).
    """
    env = dict(os.environ)
    if bytecode_cache:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = str(PYCACHE)
    return env


def stlctl_exe() -> Path:
    """The ``stlctl`` console script of the interpreter running the benchmarks."""
    return Path(sys.executable).parent / "stlctl"


def mission_files(only: Sequence[str] | None = None) -> list[Path]:
    """Every ``missions/*.yaml``, sorted, optionally only the given stems."""
    files = sorted(MISSIONS.glob("*.yaml"))
    if only:
        want = set(only)
        files = [f for f in files if f.stem in want]
        missing = want - {f.stem for f in files}
        if missing:
            raise SystemExit(f"unknown mission(s): {', '.join(sorted(missing))}")
    return files


def _git(*args: str) -> str:
    try:
        out = subprocess.run(
            ["git", *args], cwd=ROOT, capture_output=True, text=True, check=True, timeout=10
        )
    except (OSError, subprocess.SubprocessError):
        return ""
    return out.stdout.rstrip("\n")


def git_state() -> dict[str, Any]:
    """HEAD's hash and which files under stlctl/ and missions/ differ from it (others' work)."""
    dirty = [
        line[3:] for line in _git("status", "--porcelain", "--", "stlctl", "missions").splitlines()
    ]
    return {"commit": _git("rev-parse", "HEAD").strip(), "dirty_files": dirty}


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _dist_version(name: str) -> str | None:
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def machine_info(**extra: Any) -> dict[str, Any]:
    """Date, CPU, Python, package versions and git state for a results file."""
    pkgs = ("stlctl", "numpy", "shapely", "casadi", "typer", "rich", "pyyaml", "matplotlib")
    return {
        "date": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "cpu_count": os.cpu_count(),
        "cpu_model": _cpu_model(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "versions": {p: _dist_version(p) for p in pkgs},
        "git": git_state(),
        "load_average": [round(x, 2) for x in os.getloadavg()],
        "bytecode_cache": f"PYTHONPYCACHEPREFIX={PYCACHE}",
        "caller_PYTHONDONTWRITEBYTECODE": os.environ.get("PYTHONDONTWRITEBYTECODE"),
        "memory_tool": TIME_TOOL if shutil.which(TIME_TOOL) else "ru_maxrss wrapper",
        **extra,
    }


def median(xs: Iterable[float]) -> float | None:
    """Median of the finite values, ``None`` when there are none."""
    v = sorted(x for x in xs if x is not None and math.isfinite(x))
    if not v:
        return None
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def percentile(xs: Iterable[float], q: float) -> float | None:
    """The ``q``-th percentile (0..100) of the finite values, linear interpolation."""
    v = sorted(x for x in xs if x is not None and math.isfinite(x))
    if not v:
        return None
    pos = (len(v) - 1) * q / 100.0
    lo = math.floor(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def write_json(name: str, data: dict[str, Any]) -> Path:
    """Write ``benchmarks/results/<name>.json`` (indented, sorted keys kept in insertion order)."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"{name}.json"
    path.write_text(json.dumps(data, indent=1) + "\n")
    return path


def read_json(name: str) -> dict[str, Any] | None:
    """``benchmarks/results/<name>.json`` or ``None`` when it has not been produced yet."""
    path = RESULTS / f"{name}.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())


def certificate_kind(source: Any) -> str | None:
    """The certificate kind of an ``infeasible`` verdict (issue 20: ``infeasible`` only with a
    proof), from a ``report.json`` mapping or a result object; ``None`` when there is none."""
    if isinstance(source, Mapping):
        cert = source.get("certificate")
    else:
        cert = getattr(source, "certificate", None)
    if cert is None:
        return None
    kind = cert.get("kind") if isinstance(cert, Mapping) else getattr(cert, "kind", None)
    return str(kind) if kind else None


def uncertified(data: Any, where: str = "") -> list[str]:
    """Where in a results document a verdict row (a mapping with ``status`` and ``reason``)
    says ``infeasible`` without a certificate kind (``certificate``: the kind, or report.json's
    mapping with one): the key paths, none when every ``infeasible`` is certified."""
    out: list[str] = []
    if isinstance(data, Mapping):
        if data.get("status") == "infeasible" and "reason" in data:
            cert = data.get("certificate")
            kind = cert.get("kind") if isinstance(cert, Mapping) else cert
            if not kind:
                out.append(where or ".")
        for k, v in data.items():
            out += uncertified(v, f"{where}.{k}")
    elif isinstance(data, list):
        for i, v in enumerate(data):
            out += uncertified(v, f"{where}[{i}]")
    return out


def infeasible_verdicts(data: Any) -> int:
    """How many verdict rows (mappings with ``status`` and ``reason``) say ``infeasible``."""
    if isinstance(data, Mapping):
        here = int(data.get("status") == "infeasible" and "reason" in data)
        return here + sum(infeasible_verdicts(v) for v in data.values())
    if isinstance(data, list):
        return sum(infeasible_verdicts(v) for v in data)
    return 0


KEEP_ON_MERGE = ("baseline", "bench_seconds")
"""Top-level values of a results file that describe the run of most of its rows (the
start-up floor, the whole run's seconds): a partial re-run keeps the earlier ones (its own go
under ``meta.measured_here``)."""


def merge_missions(previous: dict[str, Any] | None, data: dict[str, Any]) -> dict[str, Any]:
    """``data`` (a run over some missions) laid over ``previous`` (the part's last results):
    the ``summary`` and ``runs`` of the missions run now replace theirs, the other missions'
    are kept with their meta under ``meta.earlier_missions_meta``; other top-level values that
    the run did not measure (``None``) and :data:`KEEP_ON_MERGE` keep their earlier ones."""
    if not previous or "summary" not in previous:
        return data
    here = list(data["summary"])
    summary = {k: v for k, v in previous["summary"].items() if k not in here}
    runs = {k: v for k, v in previous.get("runs", {}).items() if k not in here}
    if not summary:
        return data
    summary.update(data["summary"])
    runs.update(data["runs"])
    meta = dict(data["meta"])
    meta["missions_run_here"] = here
    meta["earlier_missions_meta"] = previous.get("meta", {})  # nests the ones before it
    kept = {k: v for k, v in previous.items() if data.get(k) is None or k in KEEP_ON_MERGE}
    if any(k in data and k in previous for k in KEEP_ON_MERGE):
        meta["measured_here"] = {k: data[k] for k in KEEP_ON_MERGE if k in data}
    return {
        **data,
        **kept,
        "meta": meta,
        "summary": dict(sorted(summary.items())),
        "runs": dict(sorted(runs.items())),
    }


def say(msg: str) -> None:
    """Progress on stderr (the benchmarks print nothing else)."""
    print(msg, file=sys.stderr, flush=True)
