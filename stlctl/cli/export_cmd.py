"""``stlctl export DIR -o run.mcap``: a result folder as a ROS 2 bag (:mod:`stlctl.ros.writer`).

Needs the optional ``rosbags`` library (``pip install 'stlctl[ros]'``); without it the command
says how to get it (exit 2)."""

from __future__ import annotations

import json
import math
import time
from datetime import UTC, datetime
from pathlib import Path
from typing import Annotated

import typer

from stlctl.cli.app import EXIT_OK, app, guarded, stderr
from stlctl.deferred import deferred
from stlctl.errors import StlctlError

ros_deps = deferred("stlctl.ros.deps")
ros_writer = deferred("stlctl.ros.writer")


def parse_t0(text: str) -> int:
    """``--t0``: ``now``, seconds since the epoch (``1767225600.5``) or an ISO 8601 time
    (``2026-01-01T00:00:00Z``; without a zone: UTC) -> nanoseconds since the epoch."""
    s = text.strip()
    if s.lower() == "now":
        return time.time_ns()
    try:
        x = float(s)
    except ValueError:
        try:
            d = datetime.fromisoformat(s)
        except ValueError:
            raise StlctlError(
                f"--t0: expected 'now', seconds since the epoch or an ISO 8601 time "
                f"(e.g. 2026-01-01T00:00:00Z), got {text!r}"
            ) from None
        if d.tzinfo is None:
            d = d.replace(tzinfo=UTC)
        x = d.timestamp()
    if not math.isfinite(x) or x < 0 or x >= 2**31:
        raise StlctlError(f"--t0: expected a time from 1970 to 2038 in seconds, got {text!r}")
    return round(x * 1e9)


def _format_of(fmt: str | None, out: Path | None) -> str:
    suffix = out.suffix.lower() if out is not None else ""
    if fmt is None:
        return "ros2-sqlite3" if suffix == ".db3" else "mcap"
    if fmt not in ros_writer.FORMATS:
        raise StlctlError(f"--format: expected one of {', '.join(ros_writer.FORMATS)}, got {fmt!r}")
    other = [f for f, sfx in ros_writer.SUFFIX.items() if sfx == suffix and f != fmt]
    if other:
        raise StlctlError(
            f"-o {out}: a {suffix} file is {other[0]}, but --format is {fmt}; name it "
            f"{out.with_suffix(ros_writer.SUFFIX[fmt]) if out is not None else ''} or a folder"
        )
    return fmt


@app.command("export")
@guarded
def export_cmd(
    source: Annotated[
        Path, typer.Argument(help="Result folder of stlctl solve (or its trajectory.json).")
    ],
    output: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--out",
            help="The bag: a .mcap or .db3 file, or a rosbag2 folder (no suffix); default "
            "SOURCE/run.mcap (SOURCE/run for ros2-sqlite3).",
        ),
    ] = None,
    fmt: Annotated[
        str | None,
        typer.Option(
            "--format",
            metavar="mcap|ros2-sqlite3",
            help="Storage: MCAP (rosbag2's default) or SQLite 3 (older setups); default from "
            "the -o suffix, else mcap.",
        ),
    ] = None,
    t0: Annotated[
        str,
        typer.Option(
            "--t0", help="Stamp of t = 0: now, seconds since the epoch, or an ISO 8601 time."
        ),
    ] = "now",
    map_file: Annotated[
        Path | None,
        typer.Option(
            "--map",
            metavar="MAP.yaml",
            help="An occupancy map (map_server YAML) to publish on /map; default the "
            "map.yaml that solve copied into the folder when the mission's obstacles come "
            "from an occupancy map.",
        ),
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Replace an existing bag at -o.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print a JSON summary.")] = False,
    quiet: Annotated[bool, typer.Option("-q", "--quiet", help="No summary line.")] = False,
) -> None:
    """Write a solved mission as a ROS 2 bag (MCAP or SQLite 3), no ROS install needed.

    Topics: /plan, /pose, /cmd_vel, /tf, /stl/regions, /stl/obstacles, /map (an occupancy map),
    /stl/robustness[/i]; a team gets /<robot>/... per robot.
    """

    t0_ns = parse_t0(t0)
    kind = _format_of(fmt, output)
    ros_deps.require_rosbags("stlctl export")

    if output is None:
        base = source if source.is_dir() else source.parent
        output = base / ("run.mcap" if kind == "mcap" else "run")
    summary = ros_writer.export(
        source, output, fmt=kind, t0_ns=t0_ns, map_file=map_file, force=force
    )
    if as_json:
        typer.echo(json.dumps(summary))
    elif not quiet:
        n = sum(v["count"] for v in summary["topics"].values())
        stderr.print(
            f"wrote {output} ({kind}, {len(summary['topics'])} topics, {n} messages, "
            f"{summary['duration']:g} s)",
            markup=False,
            highlight=False,
        )
    for note in summary["notes"]:
        stderr.print(f"note: {note}", markup=False, highlight=False)
    raise typer.Exit(EXIT_OK)
