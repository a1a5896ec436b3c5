"""Reports of a batch: summary counts, the ``--json`` object, JUnit XML, the exit code.

A run passes when it ends as its mission expects (the mission key ``expect``): ``solved`` by
default, ``infeasible`` (proved, with a certificate) for ``expect: infeasible``.  Every other
ending fails: ``unsolved`` always, ``infeasible`` unless expected, ``solved`` when
``infeasible`` was expected.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from stlctl.batch.runner import Outcome
from stlctl.errors import BatchError, Status

JSON_FORMAT = "stlctl.batch/1"


SUMMARY_STATUSES = (Status.SOLVED, Status.INFEASIBLE, Status.UNSOLVED, Status.ERROR)


def expected(o: Outcome) -> Status:
    """The status the run's mission expects (``expect:``; ``solved`` when not given)."""
    want = (o.run.mission or {}).get("expect")
    return Status.INFEASIBLE if want == Status.INFEASIBLE.value else Status.SOLVED


def passed(o: Outcome) -> bool:
    """Whether the run ended as its mission expects."""
    return o.status == expected(o)


def summary(outcomes: Iterable[Outcome], seconds: float | None = None) -> dict[str, Any]:
    """Counts per status (plus ``passed``, ``failed``, ``resumed``) and the exit code."""
    outs = list(outcomes)
    counts = {s.value: 0 for s in SUMMARY_STATUSES}
    for o in outs:
        counts[o.status.value] = counts.get(o.status.value, 0) + 1
    out: dict[str, Any] = {"runs": len(outs), **counts}
    out["passed"] = sum(passed(o) for o in outs)
    out["failed"] = len(outs) - out["passed"]
    out["resumed"] = sum(o.resumed for o in outs)
    if seconds is not None:
        out["seconds"] = round(seconds, 3)
    out["exit_code"] = exit_code(outs)
    return out


def exit_code(outcomes: Iterable[Outcome]) -> int:
    """0 when every run ended as its mission expects (solved, or infeasible for
    ``expect: infeasible``), else 1 (2 is for a bad command line, raised earlier)."""
    return 0 if all(passed(o) for o in outcomes) else 1


def batch_json(
    outcomes: Sequence[Outcome], *, seconds: float | None = None, engine: str = "local"
) -> dict[str, Any]:
    """The ``--json`` object: ``{"runs": [...], "summary": {...}, ...}``."""
    return {
        "format": JSON_FORMAT,
        "engine": engine,
        "runs": [o.to_dict() for o in outcomes],
        "summary": summary(outcomes, seconds),
    }


_VERDICTS = (Status.SOLVED, Status.INFEASIBLE, Status.UNSOLVED)
"""The statuses a finished search ends in (the others are JUnit errors)."""

_XML_BAD = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _xml_text(s: str) -> str:
    return _XML_BAD.sub("?", s)


def junit_xml(outcomes: Sequence[Outcome], *, seconds: float | None = None) -> str:
    """JUnit XML: one ``testcase`` per run (classname = mission, name = ``seed-<n>``).  A run
    that ends as expected passes (``solved``; ``infeasible`` for ``expect: infeasible``); a
    ``failure`` for ``unsolved``, an unexpected ``infeasible`` or ``solved``; an ``error``
    for bad input, a crash or an interrupt."""
    outs = list(outcomes)
    errors = sum(o.status not in _VERDICTS for o in outs)
    fails = sum(not passed(o) for o in outs) - errors
    total = seconds if seconds is not None else sum(o.seconds or 0.0 for o in outs)
    attrs = {
        "name": "stlctl batch",
        "tests": str(len(outs)),
        "failures": str(fails),
        "errors": str(errors),
        "skipped": "0",
        "time": f"{total:.3f}",
    }
    root = ET.Element("testsuites", attrs)
    suite = ET.SubElement(
        root,
        "testsuite",
        {**attrs, "timestamp": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S")},
    )
    for o in outs:
        case = ET.SubElement(
            suite,
            "testcase",
            {
                "classname": o.run.name,
                "name": "load" if o.run.seed is None else f"seed-{o.run.seed}",
                "file": str(o.run.file),
                "time": f"{o.seconds or 0.0:.3f}",
            },
        )
        detail = o.message
        if o.failed_subtasks:
            detail += "\nfailed sub-tasks: " + ", ".join(o.failed_subtasks)
        if o.output is not None:
            detail += f"\noutput: {o.output}"
        want = expected(o)
        if o.status in _VERDICTS and o.status != want:
            kind = f"{o.status.value}.{o.reason}"
            first = o.message.split("\n")[0]
            if want != Status.SOLVED:
                kind = f"expected-{want.value}.{o.status.value}"
                first = f"expected {want.value}, got {o.status.value}: {first}"
                detail = f"expected {want.value} (mission key 'expect'), got {o.status.value}: "
                detail += o.message
            el = ET.SubElement(case, "failure", {"type": kind, "message": _xml_text(first)})
            el.text = _xml_text(detail)
        elif o.status not in _VERDICTS:
            el = ET.SubElement(
                case,
                "error",
                {
                    "type": f"{o.status.value}.{o.reason}",
                    "message": _xml_text(o.message.split("\n")[0]),
                },
            )
            el.text = _xml_text(detail)
        notes = [*(["resumed: complete result kept"] if o.resumed else []), *o.warnings]
        if o.status == want == Status.INFEASIBLE:
            notes.insert(0, f"infeasible as expected: {o.message.split(chr(10))[0]}")
        if o.output is not None:
            notes.append(f"output: {o.output}")
        if notes:
            ET.SubElement(case, "system-out").text = _xml_text("\n".join(notes))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_text_atomic(path: Path | str, text: str) -> None:
    """Write a report file (JUnit) aside and rename it into place."""
    from stlctl.outputs import atomic_file

    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_file(path, text)
    except OSError as exc:
        raise BatchError(f"cannot write {path}: {exc.strerror or exc}") from None
