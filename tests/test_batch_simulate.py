"""``stlctl batch --simulate`` (issue 25): each mission x seed runs as ``stlctl simulate``
does, its folder as simulate writes it; the summary, JSON and JUnit are the solve's."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from stlctl.cli import app

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "batch"
REACH = DATA / "reach.yaml"
TEAM = ROOT / "missions" / "teams" / "door-swap.yaml"
runner = CliRunner()
SIM = ["--simulate", "--noise", "0.01", "--budget", "0"]  # iteration caps only: reproducible


def _cli(*args: str | Path):  # type: ignore[no-untyped-def]
    return runner.invoke(app, list(map(str, args)))


def test_batch_simulate_is_simulate_per_seed_and_resumes(tmp_path: Path) -> None:
    out, junit = tmp_path / "out", tmp_path / "junit.xml"
    res = _cli("batch", REACH, *SIM, "--seeds", "0..1", "-j", "1", "-o", out,
               "--junit", junit, "--json", "-q")  # fmt: skip
    assert res.exit_code == 0, res.output
    obj = json.loads(res.stdout)
    assert [(r["seed"], r["status"]) for r in obj["runs"]] == [(0, "solved"), (1, "solved")]
    assert obj["summary"]["solved"] == 2 and obj["summary"]["exit_code"] == 0
    run = out / "reach" / "seed-1"
    assert {"trajectory.json", "replans.json", "report.json", "mission.yaml"} <= {
        p.name for p in run.iterdir()
    }
    report = json.loads((run / "report.json").read_text())
    assert report["simulate"]["noise"] == 0.01 and report["simulate"]["tracking"] == "feedback"
    assert report["replans"] >= 1
    # the same run as `stlctl simulate` (the same trajectory, byte for byte)
    one = _cli("simulate", REACH, "--noise", "0.01", "--budget", "0", "--seed", "1",
               "-o", tmp_path / "one", "--no-plots", "-q")  # fmt: skip
    assert one.exit_code == 0, one.output
    assert (tmp_path / "one" / "trajectory.json").read_bytes() == (
        run / "trajectory.json"
    ).read_bytes()
    assert _cli("check", run / "trajectory.json").exit_code == 0
    cases = ET.parse(junit).getroot().findall(".//testcase")
    assert [c.get("name") for c in cases] == ["seed-0", "seed-1"]
    assert not any(c.find("failure") is not None for c in cases)
    # --resume keeps a closed loop with the same options, not one with others or a solve's
    again = _cli("batch", REACH, *SIM, "--seeds", "0..1", "-j", "1", "-o", out, "--json", "-q")
    assert [r["resumed"] for r in json.loads(again.stdout)["runs"]] == [False, False]
    again = _cli("batch", REACH, *SIM, "--seeds", "0..1", "-j", "1", "-o", out, "--json",
                 "-q", "--resume")  # fmt: skip
    assert [r["resumed"] for r in json.loads(again.stdout)["runs"]] == [True, True]
    other = _cli("batch", REACH, *SIM[:-1], "1", "--seeds", "0", "-j", "1", "-o", out,
                 "--json", "-q", "--resume")  # fmt: skip
    assert [r["resumed"] for r in json.loads(other.stdout)["runs"]] == [False]
    solve = _cli("batch", REACH, "--seeds", "0", "-j", "1", "-o", out, "--json", "-q", "--resume")
    assert [r["resumed"] for r in json.loads(solve.stdout)["runs"]] == [False]


def test_batch_simulate_failures_are_the_runs_verdicts(tmp_path: Path) -> None:
    """A goal too far for its deadline is that run's ``infeasible`` (the first plan's proof;
    a JUnit failure, exit 1); a team mission is that run's bad input (a JUnit error)."""
    junit = tmp_path / "junit.xml"
    res = _cli("batch", DATA / "unreachable.yaml", TEAM, *SIM, "-j", "1",
               "-o", tmp_path / "out", "--junit", junit, "--json", "-q")  # fmt: skip
    assert res.exit_code == 1, res.output
    runs = json.loads(res.stdout)["runs"]
    assert [(r["status"], r["reason"]) for r in runs] == [
        ("infeasible", "unreachable"),
        ("error", "bad_input"),
    ]
    assert "cannot be met" in runs[0]["message"] and "one-robot mission" in runs[1]["message"]
    assert (tmp_path / "out" / "unreachable" / "seed-0" / "rejected-trajectory.json").is_file()
    cases = ET.parse(junit).getroot().findall(".//testcase")
    assert cases[0].find("failure") is not None and cases[1].find("error") is not None


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--noise", "0.02"], "--noise: only with --simulate"),
        (["--simulate", "--rate", "0"], "--rate: expected a number > 0"),
        (["--simulate", "--tracking", "pid"], "--tracking: expected plan, feedback or auto"),
    ],
)
def test_batch_simulate_bad_options_exit_2(args: list[str], message: str, tmp_path: Path) -> None:
    res = _cli("batch", REACH, *args, "-o", tmp_path)
    assert res.exit_code == 2, res.output
    assert message in res.stderr and "Traceback" not in res.output
    assert list(tmp_path.iterdir()) == []
