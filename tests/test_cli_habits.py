"""CLI habits (issue 15, points 5 and 9): --version, '-' for stdin, --set, --time-limit 0,
"did you mean", umask, light start-up, dir(stlctl), stlctl.save / stlctl.plot, exit 3."""

from __future__ import annotations

import json
import math
import os
import stat
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import pytest
from typer.testing import CliRunner

import stlctl
from stlctl.cli import app
from tests.conftest import ROOT

runner = CliRunner()
SCENARIO = ROOT / "missions" / "paper-scenario-1.yaml"

SMALL = """\
name: small
workspace: {box: [0, 0, 10, 6]}
tau: 0.5
robot: {start: [0.5, 1.0, 0.0], v: [-4, 4], omega: [-1, 1]}
obstacles:
  - {circle: {center: [4, 4], radius: 1.0}}
regions:
  goal: {box: [6, 0, 9, 2]}
spec: "F[0,10] goal"
"""


def invoke(*args: str | Path, input: str | None = None) -> Any:
    return runner.invoke(app, [str(a) for a in args], input=input)


def flat(r: Any) -> str:
    """The output on one line, without rich's error box (it wraps long messages)."""
    return " ".join(r.output.replace("│", " ").split())


def no_traceback(r: Any) -> None:
    assert "Traceback" not in r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)


# --------------------------------------------------------------------------------------------
# --version, did you mean, stages


def test_version() -> None:
    from importlib.metadata import version

    r = invoke("--version")
    assert r.exit_code == 0 and r.stdout.strip() == f"stlctl {stlctl.__version__}"
    assert stlctl.__version__ == version("stlctl")


def test_did_you_mean_for_commands_and_stages() -> None:
    r = invoke("slove", SCENARIO)
    assert r.exit_code == 2 and "Did you mean 'solve'?" in flat(r)
    r = invoke("solve", SCENARIO, "--stop-after", "optimize")
    assert r.exit_code == 2 and "did you mean 'optimise'?" in flat(r)
    r = invoke("solve", SCENARIO, "--stop-after", "xyz")
    assert r.exit_code == 2 and "did you mean" not in flat(r) and "optimise" in flat(r)


def test_stage_names_match_the_pipeline() -> None:
    from stlctl.cli.common import STAGES
    from stlctl.pipeline import STAGES as PIPELINE_STAGES

    assert STAGES == PIPELINE_STAGES


# --------------------------------------------------------------------------------------------
# --time-limit


@pytest.mark.parametrize("cmd", ["solve", "batch"])
@pytest.mark.parametrize("value", ["-1", "nan"])
def test_negative_or_nan_time_limit_is_refused(cmd: str, value: str) -> None:
    r = invoke(cmd, SCENARIO, "--time-limit", value)
    assert r.exit_code == 2 and "--time-limit" in flat(r)


def test_time_limit_zero_means_no_limit(tmp_path: Path) -> None:
    # with the limit read as 0 s, planning would stop at once ("time limit reached")
    r = invoke("solve", SCENARIO, "--time-limit", "0", "--stop-after", "sample", "-o", tmp_path)
    assert r.exit_code == 0, r.output
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["status"] == "stopped" and rep["stopped_after"] == "sample"


def test_time_limit_option_values() -> None:
    from stlctl.cli.common import _time_limit

    assert _time_limit(None) is None and _time_limit(2.5) == 2.5
    assert _time_limit(0.0) == math.inf


# --------------------------------------------------------------------------------------------
# --set


def test_set_overrides_before_validation(tmp_path: Path) -> None:
    r = invoke(
        "validate",
        SCENARIO,
        "--json",
        "--set",
        "planner.speed_margin=0.8",
        "--set",
        "robot.start=[1, 1, 0]",
        "--set",
        "obstacles[0].box=[1.5, 1.5, 2.5, 2.5]",
        "--set",
        "planner.seed=7",
        "--set",
        "planner.step=",
    )
    assert r.exit_code == 0, r.output
    m = json.loads(r.stdout)["mission"]
    assert m["planner"]["speed_margin"] == 0.8 and m["planner"]["seed"] == 7
    assert m["planner"]["step"] is None
    assert m["robot"]["start"] == [1, 1, 0]
    assert m["obstacles"][0]["box"] == [1.5, 1.5, 2.5, 2.5]
    # the file itself is not touched, and the override makes an invalid file valid
    bad = tmp_path / "bad.yaml"
    bad.write_text(SMALL.replace("tau: 0.5", "tau: -1"))
    assert invoke("validate", bad).exit_code == 2
    assert invoke("validate", bad, "--set", "tau=0.5").exit_code == 0


@pytest.mark.parametrize(
    ("item", "key", "value"),
    [
        ("spec=!p1 U[0,20] p2", "spec", "!p1 U[0,20] p2"),  # was "not YAML (... a tag)"
        ("spec=  F[0,10] p1  ", "spec", "F[0,10] p1"),
        ('spec="F[0,10] p1"', "spec", "F[0,10] p1"),  # one quoted YAML string is unquoted
        ("name=2024", "name", "2024"),  # YAML would read a number
        ("name=1.5e3", "name", "1.5e3"),
        ("name='quoted'", "name", "quoted"),
    ],
)
def test_set_takes_a_string_key_as_written(item: str, key: str, value: str) -> None:
    """issue 20, part 5: a value for a key the table says is a string is not read as YAML."""
    r = invoke("validate", SCENARIO, "--json", "--set", item)
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["mission"][key] == value


def test_set_takes_team_specs_and_map_files_as_written() -> None:
    from stlctl.cli.common import parse_override

    door = ROOT / "missions" / "teams" / "door-swap.yaml"
    r = invoke("validate", door, "--json", "--set", "spec=!r1.west U[0,30] r1.east")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["mission"]["spec"] == "!r1.west U[0,30] r1.east"
    assert parse_override("obstacles[0].occupancy=!map.yml").value == "!map.yml"
    assert parse_override("robots.r1.model=unicycle").value == "unicycle"
    # the other keys are still YAML
    assert parse_override("tau=0.5").value == 0.5 and parse_override("spec=").value is None
    assert parse_override("regions.p1.box=[0, 0, 1, 1]").value == [0, 0, 1, 1]
    assert parse_override("optimizer.ipopt.print_level=0").value == 0


@pytest.mark.parametrize(
    ("item", "fragment"),
    [
        ("planner.speed_margin", "is not KEY=VALUE"),
        ("=3", "is not KEY=VALUE"),
        ("planner..seed=1", "is not a key path"),
        ("tau=[1,", "the value is not YAML"),
    ],
)
def test_set_syntax_errors_exit_2(item: str, fragment: str) -> None:
    r = invoke("validate", SCENARIO, "--set", item)
    assert r.exit_code == 2 and fragment in flat(r) and "--set" in flat(r)
    no_traceback(r)


@pytest.mark.parametrize(
    ("item", "fragment"),
    [
        (
            "planner.speed_marginn=0.8",
            "at 'planner.speed_marginn': unknown key 'speed_marginn'; did you mean 'speed_margin'?",
        ),
        ("planner.speed_margin=7", "at 'planner.speed_margin': expected a value <= 1"),
        ("robot.start.x=1", "'robot.start' is not a mapping, so it has no key 'x'"),
        ("obstacles[9].box=[0, 0, 1, 1]", "'obstacles' has 5 items, no [9]"),
        ("tau[0]=1", "'tau' is not a list"),
        ("obstacles[0].circle.radius=1", "expected exactly one shape key"),
    ],
)
def test_set_errors_name_the_key(item: str, fragment: str) -> None:
    r = invoke("validate", SCENARIO, "--set", item)
    assert r.exit_code == 2, r.output
    assert fragment in flat(r) and f"--set {item}" in flat(r)
    no_traceback(r)


def test_set_in_decompose_and_solve(tmp_path: Path) -> None:
    r = invoke("decompose", SCENARIO, "--json", "--set", "tau=0.2")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["K"] == 300
    r = invoke(
        "solve", SCENARIO, "--set", "name=renamed", "--stop-after", "parse", "-o", tmp_path / "o"
    )
    assert r.exit_code == 0, r.output
    assert "name: renamed" in (tmp_path / "o" / "mission.yaml").read_text()


class FakeEngine:
    """In-process engine: records the jobs, answers with ``reply``."""

    jobs: ClassVar[list[dict[str, Any]]] = []
    reply: ClassVar[dict[str, Any]] = {}
    name = "fake"

    def __init__(self, workers: int) -> None:
        pass

    def results(self, jobs: list[dict[str, Any]]) -> Iterator[tuple[int, dict[str, Any]]]:
        FakeEngine.jobs = list(jobs)
        for j in range(len(jobs)):
            yield j, dict(self.reply)

    def running(self) -> set[int]:
        return set()

    def close(self, *, abort: bool) -> None:
        pass


@pytest.fixture
def fake_engine(monkeypatch: pytest.MonkeyPatch) -> type[FakeEngine]:
    import stlctl.batch

    monkeypatch.setattr(stlctl.batch, "LocalEngine", FakeEngine)
    FakeEngine.jobs = []
    return FakeEngine


def test_batch_set_and_time_limit_zero(tmp_path: Path, fake_engine: type[FakeEngine]) -> None:
    m = tmp_path / "small.yaml"
    m.write_text(SMALL)
    fake_engine.reply = {"status": "infeasible", "reason": "planner_budget", "message": "no"}
    r = invoke(
        "batch", m, "-o", tmp_path / "out", "--set", "planner.speed_margin=0.7",
        "--time-limit", "0", "-q",
    )  # fmt: skip
    assert r.exit_code == 1, r.output
    (job,) = fake_engine.jobs
    assert job["mission"]["planner"]["speed_margin"] == 0.7
    assert job["time_limit"] == math.inf
    r = invoke("batch", m, "-o", tmp_path / "out", "--set", "planner.bogus=1", "-q")
    assert r.exit_code == 2 and "planner.bogus" in r.output and "--set" in r.output


# --------------------------------------------------------------------------------------------
# '-' for stdin


def test_stdin_for_mission_commands(tmp_path: Path) -> None:
    r = invoke("validate", "-", "--json", input=SMALL)
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["file"] == "<stdin>"
    r = invoke("decompose", "-", input=SMALL)
    assert r.exit_code == 0 and "small" in r.stdout
    r = invoke("solve", "-", "--stop-after", "decompose", "-o", tmp_path / "o", input=SMALL)
    assert r.exit_code == 0, r.output
    assert (tmp_path / "o" / "decomposition.json").exists()
    r = invoke("validate", "-", "--set", "tau=0.25", "--json", input=SMALL)
    assert json.loads(r.stdout)["tau"] == 0.25
    # errors name <stdin> with the line
    r = invoke("validate", "-", input=SMALL.replace("tau: 0.5", "tau: fast"))
    assert r.exit_code == 2 and "<stdin>:3 at 'tau'" in r.output
    r = invoke("validate", "-", input="")
    assert r.exit_code == 2 and "<stdin>" in r.output


# --------------------------------------------------------------------------------------------
# internal errors: exit 3


def test_a_bug_in_a_command_is_exit_3(monkeypatch: pytest.MonkeyPatch) -> None:
    import stlctl.cli.mission_cmds as mc

    def broken(*args: object) -> None:
        raise KeyError("oops")

    monkeypatch.setattr(mc, "_print_summary", broken)
    monkeypatch.delenv("STLCTL_DEBUG", raising=False)
    r = invoke("validate", SCENARIO)
    assert r.exit_code == 3
    assert "internal error: KeyError: 'oops'" in r.output and "please report it" in r.output
    assert "STLCTL_DEBUG=1" in r.output
    no_traceback(r)
    monkeypatch.setenv("STLCTL_DEBUG", "1")
    r = invoke("validate", SCENARIO)
    assert isinstance(r.exception, KeyError)


def test_a_bug_outside_a_command_is_exit_3(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import stlctl.cli
    from stlctl.entry import main

    def broken() -> None:
        raise RuntimeError("import-time bug")

    monkeypatch.setattr(stlctl.cli, "app", broken)
    monkeypatch.delenv("STLCTL_DEBUG", raising=False)
    with pytest.raises(SystemExit) as info:
        main()
    assert info.value.code == 3
    assert "internal error: RuntimeError: import-time bug" in capsys.readouterr().err


def test_batch_exits_3_when_a_run_crashed(tmp_path: Path, fake_engine: type[FakeEngine]) -> None:
    m = tmp_path / "small.yaml"
    m.write_text(SMALL)
    fake_engine.reply = {"status": "error", "reason": "crash", "message": "internal error: x"}
    r = invoke("batch", m, "-o", tmp_path / "out", "-q")
    assert r.exit_code == 3, r.output


# --------------------------------------------------------------------------------------------
# umask, start-up, the package


@pytest.fixture
def umask() -> Iterator[Any]:
    old = os.umask(0o022)
    try:
        yield os.umask
    finally:
        os.umask(old)


@pytest.mark.parametrize("mask", [0o022, 0o027])
def test_output_folders_follow_the_umask(
    tmp_path: Path, umask: Any, mask: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    from stlctl import outputs
    from stlctl.outputs import write_folder

    umask(mask)
    out = tmp_path / "o"
    solved = {"a.txt": "x", "report.json": '{"status": "solved"}'}
    write_folder(out, solved, solved=True, mission=None)
    assert stat.S_IMODE(out.stat().st_mode) == 0o777 & ~mask
    assert stat.S_IMODE((out / "a.txt").stat().st_mode) == 0o666 & ~mask
    # a failure beside a solved result (taken as this mission's) goes to last-failure.json,
    # with the same mode
    monkeypatch.setattr(outputs, "_holds_mission", lambda folder, mission: True)
    write_folder(out, {"report.json": '{"status": "infeasible"}'}, solved=False, mission=None)
    assert stat.S_IMODE((out / "last-failure.json").stat().st_mode) == 0o666 & ~mask


def test_help_imports_nothing_heavy() -> None:
    code = (
        "import sys; from stlctl.cli import app; "
        "from typer.testing import CliRunner; CliRunner().invoke(app, ['--help']); "
        "print(sorted(m for m in ('numpy', 'shapely', 'casadi', 'matplotlib', 'yaml', "
        "'stlctl.mission', 'stlctl.pipeline') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    r = invoke("--help")
    assert r.exit_code == 0
    for cmd in ("solve", "check", "decompose", "batch", "validate", "schema"):
        assert cmd in r.stdout


def test_dir_lists_the_api() -> None:
    names = dir(stlctl)
    for name in ("solve", "save", "plot", "load_mission_file", "check_trajectory", "Result"):
        assert name in names
    for name in stlctl.__all__:
        assert getattr(stlctl, name) is not None
    with pytest.raises(AttributeError):
        _ = stlctl.nothing_here


def _small_result() -> Any:
    import math as m_

    import yaml

    from stlctl.errors import Reason, Status
    from stlctl.mission import load_mission
    from stlctl.pipeline import Result

    mission = load_mission(yaml.safe_load(SMALL))
    u = np.array([[2.0, 0.0]] * 20)
    x = [np.array([0.5, 1.0, 0.0])]
    for v, w in u:
        s = x[-1]
        x.append(s + 0.5 * np.array([v * m_.cos(s[2]), v * m_.sin(s[2]), w]))
    t = np.round(np.arange(21) * 0.5, 12)
    return Result(mission, Status.SOLVED, Reason.NONE, "", 0, t=t, states=np.array(x), controls=u)


def test_save_and_plot(tmp_path: Path) -> None:
    res = _small_result()
    out = stlctl.save(res, tmp_path / "r")
    assert out == tmp_path / "r"
    names = {p.name for p in out.iterdir()}
    assert {"report.json", "trajectory.json", "trajectory.csv", "mission.yaml"} <= names
    assert not any(n.endswith(".png") for n in names)
    drawn = stlctl.plot_result(res, out)
    assert sorted(p.name for p in drawn) == ["controls.png", "robustness.png", "trajectory.png"]
    assert all(p.read_bytes()[:4] == b"\x89PNG" for p in drawn)
    assert (out / "report.json").exists()  # drawing leaves the other files alone
    # stlctl.plot is the figures module, a plain module (no class swapped in to call it)
    import types

    import stlctl.plot as plot_module

    assert plot_module is stlctl.plot and callable(plot_module.plot_trajectory)
    assert type(plot_module) is types.ModuleType and type(stlctl) is types.ModuleType


def test_pyproject_license_is_pep_639() -> None:
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert data["project"]["license"] == "MIT"
    assert "setuptools>=77" in data["build-system"]["requires"]


def test_lazy_consoles_work_with_rich_live() -> None:
    """The consoles are made on first use; rich's Live uses them as context managers."""
    from rich.live import Live

    from stlctl.cli.app import stderr

    with Live("working", console=stderr, refresh_per_second=4, transient=True) as live:
        live.update("still working", refresh=True)
    assert stderr.real is stderr.real


@pytest.mark.parametrize(
    "message",
    ["m.yaml:3: region 'g' [bold]x[/bold] :smile: 100% \\", "tab\there\tand\nline\tb",
     "cr\rbell\x07 esc\x1b[31m", "é 中文 " + "long " * 40, "", "  both ends  "],
)  # fmt: skip
def test_plain_lines_are_the_bytes_rich_writes(
    message: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A warning or error on a piped stream before any rich console is made is written
    plain: the same text as through rich (which a terminal, or a console in use, gets)."""
    import io

    from rich.console import Console

    from stlctl.cli.app import _LazyConsole

    monkeypatch.delenv("FORCE_COLOR", raising=False)
    monkeypatch.delenv("TTY_COMPATIBLE", raising=False)
    lazy = _LazyConsole(stderr=True, highlight=False, soft_wrap=True)
    lazy.labelled("warning:", "yellow", message)
    assert lazy._console is None  # no rich
    plain = capsys.readouterr().err
    buf = io.StringIO()
    made = _LazyConsole(file=buf, highlight=False, soft_wrap=True)
    made._console = Console(file=buf, highlight=False, soft_wrap=True)
    made.labelled("warning:", "yellow", message)
    assert plain == buf.getvalue()
    assert plain.startswith("warning: ") and plain.endswith("\n")
