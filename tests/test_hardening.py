"""Hardening (issue 7): bad input is exit 2 with one clear message, statuses, determinism.

Every bad-input case of design §1-§2 and of the issue runs through the real console script
(``stlctl`` next to the test interpreter) in a subprocess: exit code 2, a message that names
the problem (file, key path, line where known), and never a ``Traceback``.  Search outcomes
(IPOPT failing, the RRT budget spent, ``--time-limit``) are ``report.json`` statuses with exit
1; the self-check (design decision 7) never lets a wrong trajectory be reported ``solved``;
the same mission and seed give a byte-identical ``trajectory.json`` in separate processes.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from stlctl.cli import app

from .conftest import DATA, ROOT

STLCTL = Path(sys.executable).with_name("stlctl")
runner = CliRunner()

BASE = """\
name: hx
workspace: {box: [0, 0, 10, 6]}
tau: 0.1
robot:
  start: [0.5, 0.5, 0.0]
  v: [-4, 4]
  omega: [-1, 1]
  radius: 0.0
obstacles:
  - {box: [4, 2, 5, 4]}
  - {polygon: [[7, 3], [8, 3], [7.5, 4]]}
regions:
  p1: {box: [1, 4, 2, 5]}
  p2: {box: [7, 1, 8, 2]}
spec: "F[0,10] p1 & F[10,20] p2"
"""


def variant(old: str, new: str) -> str:
    """``BASE`` with one exact piece replaced (the piece must be there)."""
    assert BASE.count(old) == 1, old
    return BASE.replace(old, new)


def spec(text: str) -> str:
    return variant('spec: "F[0,10] p1 & F[10,20] p2"', f'spec: "{text}"')


def env() -> dict[str, str]:
    e = dict(os.environ)
    e.update(NO_COLOR="1", TERM="dumb", COLUMNS="200", PYTHONWARNINGS="")
    e.pop("STLCTL_DEBUG", None)
    return e


def stlctl(*args: str | Path, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    """Run the real console script (not CliRunner): what a user's shell sees."""
    return subprocess.run(
        [str(STLCTL), *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env(),
    )


# --------------------------------------------------------------------------------------------
# the table: every bad input through the real console script


@dataclass(frozen=True)
class Case:
    """One bad input: the command (``{m}`` = the mission file, ``{t}`` = a trajectory CSV),
    the mission text (``None``: no file written) and the phrases the message must hold."""

    id: str
    args: tuple[str, ...]
    text: str | None
    phrases: tuple[str, ...]
    usage: bool = False  # a command-line usage error (click's message, not ours)


def case(id: str, cmd: str, text: str | None, *phrases: str, usage: bool = False) -> Case:
    return Case(id, tuple(cmd.split()), text, phrases, usage)


CASES = [
    # design §1: unknown keys (with did-you-mean), wrong types, missing keys
    case("unknown-key", "validate {m}", variant("tau: 0.1", "tua: 0.1"),
         "m.yaml:3", "'tua'", "did you mean 'tau'"),
    case("unknown-nested-key", "solve {m}", variant("radius: 0.0", "raduis: 0.0"),
         "m.yaml:8", "robot.raduis", "did you mean 'radius'"),
    case("unknown-option", "decompose {m}", BASE + "planner: {sed: 1}\n",
         "planner.sed", "did you mean 'seed'"),
    case("missing-key", "solve {m}", variant('spec: "F[0,10] p1 & F[10,20] p2"\n', ""),
         "missing required key 'spec'"),
    case("wrong-type", "solve {m}", variant("tau: 0.1", "tau: fast"),
         "m.yaml:3", "'tau'", "a string 'fast'"),
    case("version", "validate {m}", "version: 2\n" + BASE, "'version'", "version 1"),
    case("option-range", "solve {m}", BASE + "planner: {goal_bias: 2}\n",
         "planner.goal_bias", "<= 1"),
    # NaN, infinities, swapped bounds
    case("nan", "solve {m}", variant("tau: 0.1", "tau: .nan"), "'tau'", "finite", "nan"),
    case("inf", "validate {m}", variant("[0.5, 0.5, 0.0]", "[.inf, 0.5, 0.0]"),
         "robot.start[0]", "finite", "inf"),
    case("minus-inf", "solve {m}", variant("box: [0, 0, 10, 6]", "box: [-.inf, 0, 10, 6]"),
         "workspace.box[0]", "finite"),
    case("swapped-v", "solve {m}", variant("v: [-4, 4]", "v: [4, -4]"),
         "m.yaml:6", "robot.v", "swapped"),
    case("swapped-box", "validate {m}",
         variant("p1: {box: [1, 4, 2, 5]}", "p1: {box: [2, 4, 1, 5]}"),
         "regions.p1.box", "xmin < xmax", "swapped"),
    # empty file, a list or scalar instead of a mapping, YAML syntax errors, files
    case("empty-file", "solve {m}", "", "m.yaml", "empty"),
    case("yaml-list", "solve {m}", "- workspace\n- tau\n", "expected a mapping", "got a list"),
    case("yaml-scalar", "validate {m}", "42\n", "expected a mapping", "the integer 42"),
    case("yaml-syntax", "solve {m}", variant("tau: 0.1", "tau: [0.1"),
         "m.yaml:4:", "invalid YAML"),
    case("yaml-duplicate", "solve {m}", variant("tau: 0.1", "tau: 0.1\ntau: 0.2"),
         "m.yaml:4", "duplicate key 'tau'"),
    case("yaml-unsafe-tag", "solve {m}", "a: !!python/object:os.system {}\n",
         "m.yaml:1", "invalid YAML"),
    case("missing-file", "solve {m}", None, "m.yaml", "no such file"),
    case("directory", "solve .", None, "is a directory"),
    # shapes
    case("polygon-2-points", "solve {m}",
         variant("{polygon: [[7, 3], [8, 3], [7.5, 4]]}", "{polygon: [[7, 3], [8, 3]]}"),
         "m.yaml:11", "obstacles[1].polygon", "at least 3 points", "got 2 points"),
    case("polygon-self-crossing", "validate {m}",
         variant("{polygon: [[7, 3], [8, 3], [7.5, 4]]}",
                 "{polygon: [[7, 3], [8, 4], [8, 3], [7, 4]]}"),
         "obstacles[1].polygon", "edges must not cross", "self-intersection"),
    case("polygon-collinear", "solve {m}",
         variant("{polygon: [[7, 3], [8, 3], [7.5, 4]]}", "{polygon: [[7, 3], [8, 3], [9, 3]]}"),
         "obstacles[1].polygon", "non-zero area"),
    case("circle-negative-radius", "solve {m}",
         variant("p2: {box: [7, 1, 8, 2]}", "p2: {circle: {center: [7, 1], radius: -1}}"),
         "regions.p2.circle.radius", "> 0", "got -1"),
    # tau, radius
    case("tau-zero", "solve {m}", variant("tau: 0.1", "tau: 0"), "m.yaml:3", "'tau'", "> 0"),
    case("tau-negative", "validate {m}", variant("tau: 0.1", "tau: -0.1"),
         "'tau'", "> 0", "got -0.1"),
    case("robot-radius-negative", "solve {m}", variant("radius: 0.0", "radius: -0.2"),
         "robot.radius", ">= 0", "got -0.2"),
    # start
    case("start-outside", "solve {m}", variant("[0.5, 0.5, 0.0]", "[11, 0.5, 0.0]"),
         "m.yaml:5", "robot.start", "outside the workspace"),
    case("start-in-obstacle", "validate {m}", variant("[0.5, 0.5, 0.0]", "[4.5, 3, 0.0]"),
         "robot.start", "inside obstacles[0]"),
    case("start-in-grown-obstacle", "solve {m}",
         variant("[0.5, 0.5, 0.0]", "[3.9, 3, 0.0]").replace("radius: 0.0", "radius: 0.2"),
         "robot.start", "inside obstacles[0]", "robot radius"),
    # region names
    case("region-not-identifier", "solve {m}",
         variant("p1: {box: [1, 4, 2, 5]}", "2p: {box: [1, 4, 2, 5]}"),
         "regions.2p", "not an identifier"),
    case("region-keyword", "validate {m}",
         variant("p1: {box: [1, 4, 2, 5]}", "F: {box: [1, 4, 2, 5]}"),
         "regions.F", "STL keyword"),
    # design §2: the spec
    case("spec-syntax", "solve {m}", spec("F[0,10] (p1 & "),
         "m.yaml:15", "'spec'", "STL syntax error at column 15", "^"),
    case("spec-unknown-region", "solve {m}", spec("F[0,10] p1 & F[10,20] p22"),
         "unknown region 'p22'", "did you mean 'p2'", "^"),
    case("spec-reversed-interval", "validate {m}", spec("F[10,0] p1"),
         "'spec'", "lower bound 10 > upper bound 0"),
    case("spec-negative-interval", "solve {m}", spec("F[-1,10] p1"),
         "'spec'", "negative time bound"),
    case("spec-empty-after-rounding", "solve {m}", spec("F[0.01,0.02] p1"),
         "'tau'", "tau = 0.1 s swallows the window [0.01,0.02] of 'F'", "shrinks to nothing"),
    case("spec-instant-after-rounding", "validate {m}", spec("F[0.1,0.15] p1"),
         "'tau'", "swallows the window [0.1,0.15]", "the instant [0.1,0.1]"),
    case("spec-infinite-bound", "validate {m}", spec("F[0,inf] p1"), "'spec'", "finite"),
    case("spec-not-a-string", "solve {m}", spec("").replace('spec: ""', "spec: 42"),
         "'spec'", "the integer 42"),
    case("spec-empty", "solve {m}", spec(""), "'spec'", "non-empty"),
    case("outside-fragment-solve", "solve {m}", spec("F[0,10] p1 & !(p1 U[0,2] p2)"),
         "m.yaml", "no known strengthening", "'!(p1 U[0,2] p2)' (column 16)", "release"),
    case("outside-fragment-decompose", "decompose {m}", spec("(F[0,2] p1) U[0,5] p2"),
         "no known strengthening", "until between temporal formulas"),
    case("horizon-too-long", "solve {m}", spec("F[0,1e12] p1"), "'spec'", "K = ", "at most"),
    # check with a bad mission / trajectory
    case("check-bad-mission", "check {t} --mission {m}", variant("tau: 0.1", "tau: -1"),
         "'tau'", "> 0"),
    case("check-missing-trajectory", "check nope.csv --mission {m}", BASE,
         "nope.csv", "no such file"),
    case("check-device", "check /dev/zero --mission {m}", BASE, "/dev/zero", "is a device"),
    case("check-only-commas", "check commas.csv --mission {m}", BASE,
         "commas.csv", "no header row"),
    # output folders that must not be replaced
    case("out-is-a-file", "solve {m} -o {t}", BASE, "is not a folder"),
    case("out-holds-foreign-files", "solve {m} -o foreign", BASE, "foreign", "did not write"),
    # command-line usage errors (click's messages)
    case("bad-stage", "solve {m} --stop-after nope", BASE, "stop-after", usage=True),
    case("negative-time-limit", "solve {m} --time-limit -1", BASE, "time-limit", usage=True),
    case("seed-not-a-number", "solve {m} --seed abc", BASE, "seed", usage=True),
    case("seed-negative", "solve {m} --seed -1", BASE, "--seed", usage=True),
]  # fmt: skip


def _run_case(c: Case, root: Path) -> subprocess.CompletedProcess:
    d = root / c.id
    d.mkdir()
    if c.text is not None:
        (d / "m.yaml").write_text(c.text, encoding="utf-8")
    (d / "t.csv").write_text("t,x,y\n0,0.5,0.5\n0.1,0.6,0.5\n")
    (d / "commas.csv").write_text(",,\n,\n")
    (d / "foreign").mkdir()
    (d / "foreign" / "thesis.txt").write_text("not an stlctl result\n")
    args = [a.format(m="m.yaml", t="t.csv") for a in c.args]
    return stlctl(*args, cwd=d)


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, subprocess.CompletedProcess]:
    """Every case run once, two at a time (2 cores); ``"root"`` maps to the folder."""
    root = tmp_path_factory.mktemp("bad-input")
    with ThreadPoolExecutor(max_workers=2) as pool:
        results: dict[str, Any] = dict(pool.map(lambda c: (c.id, _run_case(c, root)), CASES))
    results["root"] = root
    return results


def test_cases_have_unique_ids() -> None:
    assert len({c.id for c in CASES}) == len(CASES)
    assert STLCTL.is_file(), f"console script not found next to {sys.executable}"


@pytest.mark.parametrize("c", CASES, ids=lambda c: c.id)
def test_bad_input_exit_2_one_message_no_traceback(
    c: Case, outcomes: dict[str, subprocess.CompletedProcess]
) -> None:
    r = outcomes[c.id]
    both = r.stdout + r.stderr
    assert r.returncode == 2, both
    assert "Traceback" not in both and "internal error" not in both
    assert r.stdout == "", r.stdout
    if c.usage:
        assert "Error" in r.stderr or "error" in r.stderr.lower()
        assert any(p in r.stderr for p in c.phrases), r.stderr
        return
    assert r.stderr.startswith("error: "), r.stderr
    assert r.stderr.count("error: ") == 1, r.stderr  # one message
    for phrase in c.phrases:
        assert phrase in r.stderr, f"{phrase!r} not in {r.stderr!r}"


def test_output_folder_with_foreign_files_is_left_alone(
    outcomes: dict[str, subprocess.CompletedProcess],
) -> None:
    assert outcomes["out-holds-foreign-files"].returncode == 2
    d = outcomes["root"] / "out-holds-foreign-files"
    assert [p.name for p in (d / "foreign").iterdir()] == ["thesis.txt"]
    assert (d / "foreign" / "thesis.txt").read_text() == "not an stlctl result\n"
    assert not list(d.glob(".foreign.*"))
    assert (d / "t.csv").read_text().startswith("t,x,y")  # -o FILE left that file alone


# --------------------------------------------------------------------------------------------
# accepted with a warning


WARNED = [
    (
        "region-partly-outside",
        variant("p1: {box: [1, 4, 2, 5]}", "p1: {box: [9, 4, 12, 5]}"),
        ("m.yaml:13", "region 'p1' lies partly outside the workspace"),
    ),
    (
        "obstacle-partly-outside",
        variant("- {box: [4, 2, 5, 4]}", "- {box: [4, -1, 5, 4]}"),
        ("m.yaml:10", "obstacles[0] lies partly outside the workspace"),
    ),
    (
        "bound-rounded",
        spec("F[0,10.05] p1 & F[10,20] p2"),
        ("rounded to [0,10]", "Assumption 1"),
    ),
]


@pytest.mark.parametrize(("name", "text", "phrases"), WARNED, ids=[w[0] for w in WARNED])
def test_partly_outside_and_rounding_are_warnings(
    tmp_path: Path, name: str, text: str, phrases: tuple[str, ...]
) -> None:
    (tmp_path / "m.yaml").write_text(text)
    r = stlctl("validate", "m.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr.startswith("warning: ") and "Traceback" not in r.stderr
    for p in phrases:
        assert p in r.stderr, r.stderr
    assert r.stdout.startswith("ok hx")


def test_markup_like_paths_print_verbatim(tmp_path: Path) -> None:
    """A path with ``[/x]`` in a warning or error is text, not rich markup (no MarkupError)."""
    d = tmp_path / "d[/x]" / "e[bold]"
    d.mkdir(parents=True)
    (d / "m.yaml").write_text(WARNED[0][1])
    r = stlctl("validate", d / "m.yaml", cwd=tmp_path)
    assert r.returncode == 0 and "Traceback" not in r.stderr
    assert "d[/x]/e[bold]/m.yaml:13" in r.stderr
    (d / "m.yaml").write_text(variant("tau: 0.1", "tau: 0"))
    r = stlctl("solve", d / "m.yaml", cwd=tmp_path)
    assert r.returncode == 2 and "d[/x]/e[bold]/m.yaml:3" in r.stderr
    r = runner.invoke(app, ["solve", str(ROOT / "missions" / "paper-scenario-1.yaml"), "-o",
                            str(tmp_path / "o[/x]"), "--no-plots"])  # fmt: skip
    assert r.exit_code == 0 and "o[/x]" in r.output


# --------------------------------------------------------------------------------------------
# `check` monitors any STL formula, `solve` refuses what is outside the fragment


@pytest.fixture(scope="module")
def solved_base(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``BASE`` solved once in process (it is feasible): its trajectory.json."""
    d = tmp_path_factory.mktemp("base")
    (d / "m.yaml").write_text(BASE)
    r = runner.invoke(app, ["solve", str(d / "m.yaml"), "-o", str(d / "out"), "--no-plots", "-q"])
    assert r.exit_code == 0, r.output
    return d / "out" / "trajectory.json"


@pytest.mark.parametrize(
    "text",
    [
        "F[0,10] p1 & !(p1 U[0,2] p2)",  # a release: no known strengthening
        "(F[0,2] p1) U[0,5] p2",  # until between temporal formulas
        "G[0,10] F[0,5] (p1 & F[0,1] p2)",  # a patrol of a nested reach
    ],
)
def test_check_still_monitors_what_solve_refuses(
    tmp_path: Path, solved_base: Path, text: str
) -> None:
    (tmp_path / "m.yaml").write_text(spec(text))
    r = stlctl("solve", "m.yaml", "-o", "out", cwd=tmp_path)
    assert r.returncode == 2 and not (tmp_path / "out").exists()
    r = stlctl("check", solved_base, "--mission", "m.yaml", "--json", cwd=tmp_path)
    assert r.returncode in (0, 1), r.stderr
    verdict = json.loads(r.stdout)
    rho = verdict["robustness"]
    assert isinstance(rho, float) and verdict["satisfied"] == (rho >= 0)
    assert (r.returncode == 0) == verdict["satisfied"]


def test_the_base_trajectory_satisfies_an_equivalent_non_fragment_spec(
    tmp_path: Path, solved_base: Path
) -> None:
    """A spec outside the fragment that BASE's trajectory satisfies: check says exit 0."""
    (tmp_path / "m.yaml").write_text(spec("(F[0,10] p1 | G[0,1] p2) & !G[0,20] !p2"))
    r = stlctl("check", solved_base, "--mission", "m.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "satisfied" in r.stdout


# --------------------------------------------------------------------------------------------
# search outcomes are statuses (exit 1), never a traceback


def _solve(path: Path, out: Path, *extra: str) -> tuple[int, dict, str]:
    r = runner.invoke(app, ["solve", str(path), "-o", str(out), "--no-plots", *extra])
    report = json.loads((out / "report.json").read_text())
    return r.exit_code, report, r.output


def test_ipopt_failure_is_status_optimiser_failed(tmp_path: Path) -> None:
    m = tmp_path / "m.yaml"
    m.write_text(BASE + "planner: {replans: 1}\noptimizer: {max_iter: 1}\n")
    code, rep, out = _solve(m, tmp_path / "out")
    assert code == 1, out
    assert rep["status"] == "unsolved" and rep["reason"] == "optimiser_failed"
    assert "Maximum_Iterations_Exceeded" in rep["message"]
    assert rep["optimiser"]["iterations"] == 1
    assert rep["attempts"]["plans"] == 2  # replans: 1 -> two plans, then the status
    assert not (tmp_path / "out" / "trajectory.json").exists()
    assert "optimiser_failed" in out


@pytest.mark.parametrize("limit", ["1e-6", "0.001"])  # 0 means no limit
def test_time_limit_is_status_time_limit(tmp_path: Path, limit: str) -> None:
    code, rep, out = _solve(
        ROOT / "missions" / "paper-scenario-1.yaml", tmp_path / "o", "--time-limit", limit
    )
    assert code == 1, out
    assert rep["status"] == "unsolved" and rep["reason"] == "time_limit"
    assert "time limit" in rep["message"]


def test_rrt_budget_is_status_planner_budget(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import stlctl.planner.local as local

    # the trees alone (the direct way, planner/direct.py, needs no tree and plans this one)
    monkeypatch.setattr(local, "direct_way", lambda *a, **k: (None, False))
    m = tmp_path / "m.yaml"
    m.write_text(BASE + "planner: {tree_budget: 1, attempts: 2, backtracks: 0}\n")
    code, rep, out = _solve(m, tmp_path / "out")
    assert code == 1, out
    assert rep["status"] == "unsolved" and rep["reason"] == "planner_budget"
    assert rep["failed_local_task"] == 1 and rep["failed_subtasks"] == ["F[0,10] p1"]
    assert "local task 1" in rep["message"]


def test_unreachable_goal_is_planner_budget_with_json(tmp_path: Path) -> None:
    r = runner.invoke(
        app,
        ["solve", str(DATA / "infeasible-out-of-reach.yaml"), "-o", str(tmp_path / "o"), "--json",
         "--time-limit", "3"],
    )  # fmt: skip
    assert r.exit_code == 1
    rep = json.loads(r.stdout)
    assert rep["status"] == "infeasible" and rep["reason"] == "unreachable"
    assert rep == {
        **json.loads((tmp_path / "o" / "report.json").read_text()),
        "seconds": rep["seconds"],
    }


def test_self_check_refuses_a_wrong_trajectory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """An optimiser that claims success for a trajectory violating the spec (the robot stays
    at its start): decision 7 -> never ``solved``, reason ``self_check_failed``, exit 1."""
    import stlctl.optimise as optimise_mod
    import stlctl.pipeline

    real = optimise_mod.optimise

    def lying(
        problem: optimise_mod.OptimiseProblem, deadline: Any = None
    ) -> optimise_mod.OptimiseResult:
        res = real(problem, deadline)
        K = problem.K
        states = np.repeat(np.asarray(problem.start, dtype=float)[None, :], K + 1, axis=0)
        return dataclasses.replace(
            res, success=True, states=states, controls=np.zeros((K, 2)), return_status="Lie"
        )

    monkeypatch.setattr(stlctl.pipeline, "optimise", lying)
    m = tmp_path / "m.yaml"
    m.write_text(BASE + "planner: {replans: 1}\n")
    code, rep, out = _solve(m, tmp_path / "out")
    assert code == 1, out
    assert rep["status"] == "unsolved" and rep["reason"] == "self_check_failed"
    assert rep["robustness"] < 0 and "self-check failed" in rep["message"]
    traj = tmp_path / "out" / "trajectory.json"
    if traj.exists():  # the rejected trajectory, kept for debugging: check agrees it is wrong
        r = runner.invoke(app, ["check", str(traj), "--json"])
        assert r.exit_code == 1 and json.loads(r.stdout)["satisfied"] is False


def test_a_crash_is_one_line_exit_3_and_a_report(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A bug inside the pipeline: no traceback, ``internal error`` and exit 3, and report.json
    still says why (status ``error``, reason ``crash``)."""
    import stlctl.pipeline as pipeline_mod

    def broken(*args: object, **kwargs: object) -> None:
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(pipeline_mod, "solve", broken)
    monkeypatch.delenv("STLCTL_DEBUG", raising=False)
    (tmp_path / "m.yaml").write_text(BASE)
    r = runner.invoke(app, ["solve", str(tmp_path / "m.yaml"), "-o", str(tmp_path / "o")])
    assert r.exit_code == 3, r.output
    assert "internal error: ZeroDivisionError: boom" in r.output
    assert "Traceback" not in r.output
    rep = json.loads((tmp_path / "o" / "report.json").read_text())
    assert rep["status"] == "error" and rep["reason"] == "crash" and "boom" in rep["message"]
    monkeypatch.setenv("STLCTL_DEBUG", "1")
    r = runner.invoke(app, ["solve", str(tmp_path / "m.yaml"), "-o", str(tmp_path / "o")])
    assert isinstance(r.exception, ZeroDivisionError)


# --------------------------------------------------------------------------------------------
# determinism (design decision 8)


def test_same_seed_byte_identical_across_processes(tmp_path: Path) -> None:
    """Separate processes (different hash seeds) with the same seed — once from the mission's
    planner.seed, once from --seed — give identical bytes; another seed another trajectory."""
    text = (ROOT / "missions" / "paper-scenario-3.yaml").read_text()
    (tmp_path / "m.yaml").write_text(text + "planner: {seed: 7}\n")
    runs = {}
    for name, seed, hashseed in (("a", None, "1"), ("b", "7", "2"), ("c", "8", "1")):
        e = {**env(), "PYTHONHASHSEED": hashseed}
        args = [str(STLCTL), "solve", "m.yaml", "-o", name, "--no-plots", "-q"]
        r = subprocess.run(
            args + ([] if seed is None else ["--seed", seed]),
            cwd=tmp_path, capture_output=True, text=True, timeout=120, env=e,
        )  # fmt: skip
        assert r.returncode == 0, r.stderr
        runs[name] = tmp_path / name
    for f in ("trajectory.json", "plan.json", "decomposition.json", "mission.yaml"):
        assert (runs["a"] / f).read_bytes() == (runs["b"] / f).read_bytes(), f
    traj = (runs["a"] / "trajectory.json").read_bytes()
    assert traj != (runs["c"] / "trajectory.json").read_bytes()
    assert re.search(rb'"format": "stlctl.trajectory/1"', traj)
    ra, rb = (json.loads((runs[n] / "report.json").read_text()) for n in "ab")
    for rep in (ra, rb):
        rep.pop("seconds")
        rep["optimiser"].pop("build_seconds")
        rep["optimiser"].pop("solve_seconds")
    assert ra == rb and ra["seed"] == 7


# --------------------------------------------------------------------------------------------
# bugs in files this suite may not touch (pipeline.py, sample.py, optimise.py): strict xfails


def _api_mission(spec_text: str) -> Any:
    from stlctl.mission import load_mission

    return load_mission(
        {
            "workspace": {"box": [0, 0, 10, 6]},
            "tau": 0.1,
            "robot": {"start": [0.5, 0.5, 0.0]},
            "regions": {"p1": {"box": [1, 4, 2, 5]}},
            "spec": spec_text,
        }
    )


def test_python_api_solve_huge_horizon_is_a_named_error_or_status() -> None:
    from stlctl.errors import StlctlError
    from stlctl.pipeline import solve

    try:
        res = solve(_api_mission("F[0,1e12] p1"), time_limit=2)
    except StlctlError:
        return
    assert res.status.value in ("unsolved", "error")


def test_python_api_time_limit_for_long_horizons_is_a_status() -> None:
    """K = 10000 and a 1 s limit: a status, never an exception (the deadline's bookkeeping is
    tested with a fake clock in tests/test_pipeline.py)."""
    from stlctl.pipeline import solve

    res = solve(_api_mission("F[0,1000] p1"), time_limit=1.0)
    assert res.status.value == "solved" or res.reason.value == "time_limit"
    assert res.seconds["total"] > 0


def test_time_limit_names_the_subtasks_of_the_local_task(tmp_path: Path) -> None:
    code, rep, _ = _solve(ROOT / "missions" / "paper-scenario-1.yaml", tmp_path / "o",
                          "--time-limit", "1e-6")  # fmt: skip
    assert code == 1 and rep["reason"] == "time_limit"
    decomposition = json.loads((tmp_path / "o" / "decomposition.json").read_text())
    task = decomposition["local_tasks"][rep["failed_local_task"] - 1]
    assert rep["failed_subtasks"] and set(rep["failed_subtasks"]) <= set(task["subtasks"])


def test_mission_file_that_is_a_device_is_refused() -> None:
    """In a subprocess with a 2 GiB address-space limit, so the bug cannot eat the machine."""
    script = (
        "import resource, sys\n"
        "resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))\n"
        "from stlctl.errors import MissionError\n"
        "from stlctl.mission import load_mission_file\n"
        "try:\n"
        "    load_mission_file('/dev/zero')\n"
        "except MissionError as exc:\n"
        "    print('named:', exc)\n"
        "    sys.exit(0)\n"
        "except MemoryError:\n"
        "    print('MemoryError')\n"
        "    sys.exit(3)\n"
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "/dev/zero" in r.stdout, r.stdout + r.stderr[-500:]
