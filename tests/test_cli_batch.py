"""``stlctl batch`` through Typer's CliRunner (and one real Ctrl-C): statuses, JUnit, JSON,
exit codes, --resume, --plots, the Dask engine (design §5)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from stlctl.cli import app
from tests.dask_cluster import local_cluster

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "batch"
REACH = DATA / "reach.yaml"
PATROL = DATA / "more" / "patrol.yaml"
runner = CliRunner()


def _batch(*args: str | Path):  # type: ignore[no-untyped-def]
    return runner.invoke(app, ["batch", *map(str, args)])


@pytest.fixture(scope="module")
def full(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    """The data folder (solved, infeasible, broken missions), two seeds, -j 2."""
    tmp = tmp_path_factory.mktemp("cli")
    out, junit = tmp / "out", tmp / "reports" / "junit.xml"
    res = _batch(DATA, "-j", "2", "--seeds", "0..1", "-o", out, "--junit", junit, "--json")
    return res, out, junit


def test_batch_statuses_and_exit_1(full) -> None:  # type: ignore[no-untyped-def]
    res, out, _ = full
    assert res.exit_code == 1, res.output
    obj = json.loads(res.stdout)
    got = [(r["mission"], r["seed"], r["status"]) for r in obj["runs"]]
    assert got == [
        ("broken", None, "error"),
        ("patrol", 0, "solved"),
        ("patrol", 1, "solved"),
        ("reach", 0, "solved"),
        ("reach", 1, "solved"),
        ("unreachable", 0, "infeasible"),
        ("unreachable", 1, "infeasible"),
    ]
    assert obj["summary"]["runs"] == 7 and obj["summary"]["exit_code"] == 1
    assert {k: obj["summary"][k] for k in ("solved", "infeasible", "error")} == {
        "solved": 4,
        "infeasible": 2,
        "error": 1,
    }
    assert obj["engine"] == "local" and obj["output"] == str(out)
    broken = obj["runs"][0]
    assert broken["output"] is None and broken["reason"] == "bad_input"
    assert "broken.yaml:6 at 'robot.start'" in broken["message"]
    for r in obj["runs"][1:5]:
        assert r["output"] == str(out / r["mission"] / f"seed-{r['seed']}")
        assert r["length"] > 0 and r["robustness"] >= 0 and r["seconds"] > 0
        rep = json.loads((Path(r["output"]) / "report.json").read_text())
        assert rep["status"] == "solved" and rep["seed"] == r["seed"]
        assert (Path(r["output"]) / "trajectory.json").exists()
        assert not list(Path(r["output"]).glob("*.png"))  # plots are off by default
    for r in obj["runs"][5:]:
        assert r["reason"] == "unreachable" and r["failed_subtasks"] == ["F[0,1] goal"]
        assert json.loads((Path(r["output"]) / "report.json").read_text())["status"] == "infeasible"
    assert sorted(p.name for p in out.iterdir()) == ["patrol", "reach", "unreachable"]


def test_batch_human_output_on_stderr(full) -> None:  # type: ignore[no-untyped-def]
    res, out, _ = full
    err = res.stderr
    assert "infeasible unreachable seed 0" in err and "error broken:" in err
    assert "7 runs: 4 solved, 2 infeasible, 1 error" in err and f"-> {out}/" in err
    assert "Traceback" not in res.output


def test_batch_junit(full) -> None:  # type: ignore[no-untyped-def]
    _, _, junit = full
    root = ET.parse(junit).getroot()
    (suite,) = root.iter("testsuite")
    assert (suite.get("tests"), suite.get("failures"), suite.get("errors")) == ("7", "2", "1")
    cases = {(c.get("classname"), c.get("name")): c for c in suite.iter("testcase")}
    assert set(cases) == {
        ("broken", "load"),
        ("patrol", "seed-0"),
        ("patrol", "seed-1"),
        ("reach", "seed-0"),
        ("reach", "seed-1"),
        ("unreachable", "seed-0"),
        ("unreachable", "seed-1"),
    }
    for key in [("patrol", "seed-0"), ("reach", "seed-1")]:
        assert cases[key].find("failure") is None and cases[key].find("error") is None
    fail = cases[("unreachable", "seed-0")].find("failure")
    assert fail is not None and fail.get("type") == "infeasible.unreachable"
    assert "F[0,1] goal cannot be met" in (fail.get("message") or "")
    err = cases[("broken", "load")].find("error")
    assert err is not None and "robot.start" in (err.get("message") or "")
    assert cases[("broken", "load")].get("file") == str(DATA / "broken.yaml")


def test_batch_all_solved_exits_0_and_resume_skips(tmp_path: Path) -> None:
    out = tmp_path / "out"
    first = _batch(REACH, PATROL, "-j", "2", "-o", out, "--json", "-q")
    assert first.exit_code == 0, first.output
    assert first.stderr == ""  # -q: no table, no summary
    runs = json.loads(first.stdout)["runs"]
    assert [(r["mission"], r["seed"], r["resumed"]) for r in runs] == [
        ("reach", 0, False),
        ("patrol", 0, False),
    ]
    reach = out / "reach" / "seed-0"
    stamp = {p.name: p.stat().st_mtime_ns for p in reach.iterdir()}

    again = _batch(REACH, PATROL, "-j", "2", "-o", out, "--json", "--resume")
    assert again.exit_code == 0, again.output
    obj = json.loads(again.stdout)
    assert [r["resumed"] for r in obj["runs"]] == [True, True]
    assert obj["summary"]["resumed"] == 2 and obj["summary"]["solved"] == 2
    assert obj["runs"][0]["robustness"] == runs[0]["robustness"]
    assert {p.name: p.stat().st_mtime_ns for p in reach.iterdir()} == stamp
    assert "solved (resumed)" in again.stderr

    # a result that no longer passes check is run again (and repaired)
    traj = reach / "trajectory.json"
    good = traj.read_bytes()
    data = json.loads(good)
    data["states"][5][1] += 0.5
    traj.write_text(json.dumps(data))
    third = _batch(REACH, PATROL, "-j", "2", "-o", out, "--json", "--resume")
    assert third.exit_code == 0, third.output
    assert [r["resumed"] for r in json.loads(third.stdout)["runs"]] == [False, True]
    assert traj.read_bytes() == good  # same mission and seed: the same trajectory


def test_batch_plots_on_request(tmp_path: Path) -> None:
    res = _batch(REACH, "-o", tmp_path, "--plots", "-j", "1", "-q")
    assert res.exit_code == 0, res.output
    pngs = sorted(p.name for p in (tmp_path / "reach" / "seed-0").glob("*.png"))
    assert pngs == ["controls.png", "plan.png", "robustness.png", "trajectory.png"]


def test_batch_fragment_error_in_the_worker_is_that_runs_error(tmp_path: Path) -> None:
    m = tmp_path / "nested.yaml"
    m.write_text(REACH.read_text().replace('"F[0,4] goal"', '"(F[0,2] goal) U[0,4] goal"'))
    res = _batch(m, REACH, "-o", tmp_path / "out", "--json", "-j", "2")
    assert res.exit_code == 1, res.output
    runs = json.loads(res.stdout)["runs"]
    assert [r["status"] for r in runs] == ["error", "solved"]
    assert "no known strengthening" in runs[0]["message"]


def test_batch_time_limit_applies_to_each_run(tmp_path: Path) -> None:
    res = _batch(REACH, "--seeds", "0..1", "--time-limit", "1e-6", "-o", tmp_path, "--json", "-q")
    assert res.exit_code == 1, res.output
    runs = json.loads(res.stdout)["runs"]
    assert [(r["status"], r["reason"]) for r in runs] == [("unsolved", "time_limit")] * 2


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["/no/such/mission.yaml"], "/no/such/mission.yaml: no such file or folder"),
        ([str(REACH), "--seeds", "0-3"], "--seeds: cannot read '0-3'"),
        ([str(REACH), "--seeds", "4..2"], "--seeds: 4..2 is empty"),
        ([str(REACH), "-j", "0"], "Invalid value for '-j' / '--jobs'"),
        ([str(ROOT / "stlctl" / "stl")], "no mission files (*.yaml)"),
    ],
)
def test_batch_bad_command_line_exits_2(args: list[str], message: str, tmp_path: Path) -> None:
    res = _batch(*args, "-o", tmp_path)
    assert res.exit_code == 2, res.output
    assert message in res.stderr and "Traceback" not in res.output
    assert list(tmp_path.iterdir()) == []  # nothing ran


def test_batch_without_paths_exits_2() -> None:
    res = _batch()
    assert res.exit_code == 2 and "Missing argument" in res.stderr


def test_batch_scheduler_without_dask_says_how_to_install(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)
    res = _batch(REACH, "--scheduler", "tcp://127.0.0.1:8786", "-o", tmp_path)
    assert res.exit_code == 2
    assert "pip install 'stlctl[dask]'" in res.stderr and "Traceback" not in res.output


@pytest.fixture(scope="module")
def dask_address():  # type: ignore[no-untyped-def]
    with local_cluster() as cluster:
        yield cluster.scheduler_address


def test_batch_on_dask_gives_the_same_results(full, dask_address, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    local, local_out, _ = full
    junit = tmp_path / "junit.xml"
    out = tmp_path / "out"
    res = _batch(
        DATA, "--seeds", "0..1", "-o", out, "--junit", junit, "--json", "--scheduler", dask_address
    )
    assert res.exit_code == 1, res.output
    obj, ref = json.loads(res.stdout), json.loads(local.stdout)
    assert obj["engine"] == "dask"
    keys = ("mission", "seed", "status", "length", "robustness")
    assert [{k: r[k] for k in keys} for r in obj["runs"]] == [
        {k: r[k] for k in keys} for r in ref["runs"]
    ]
    assert {k: v for k, v in obj["summary"].items() if k != "seconds"} == {
        k: v for k, v in ref["summary"].items() if k != "seconds"
    }
    for r in obj["runs"]:
        if r["status"] == "solved":
            rel = Path(r["output"]).relative_to(out)
            assert (out / rel / "trajectory.json").read_bytes() == (
                local_out / rel / "trajectory.json"
            ).read_bytes()
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and (suite.get("failures"), suite.get("errors")) == ("2", "1")
    assert f"Dask at {dask_address}" in res.stderr


# --------------------------------------------------------------------------- a real Ctrl-C


def _session_processes(sid: int) -> list[int]:
    """Live (non-zombie) processes of session ``sid``."""
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as fh:
                fields = fh.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":
            pids.append(int(entry))
    return pids


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_ctrl_c_exits_130_with_whole_folders_and_no_workers_left(tmp_path: Path) -> None:
    out = tmp_path / "out"
    exe = Path(sys.executable).with_name("stlctl")
    cmd = [str(exe), "batch", str(PATROL), "--seeds", "0..39", "-j", "2", "-o", str(out)]
    # a shell may start us with SIGINT ignored, which children inherit: reset it, then exec
    reset = "import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
    reset += "os.execv(sys.argv[1], sys.argv[1:])"
    with subprocess.Popen(
        [sys.executable, "-c", reset, *cmd],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, like a terminal's foreground job
    ) as proc:
        try:
            assert proc.stderr is not None
            first = proc.stderr.readline()
            assert first.startswith("solved patrol seed"), first
            os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C sends: the whole group
            rest = proc.stderr.read()
            assert proc.wait(timeout=20) == 130, rest
        finally:
            if proc.poll() is None:  # pragma: no cover - only when the test fails
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
    assert "interrupted after" in rest and "--resume" in rest and "Traceback" not in rest
    deadline = time.monotonic() + 10
    while _session_processes(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _session_processes(proc.pid) == []  # pool workers and forkserver are gone
    assert not list(out.rglob("*.partial"))
    folders = list((out / "patrol").iterdir())
    assert 1 <= len(folders) < 40
    for folder in folders:
        assert json.loads((folder / "report.json").read_text())["status"] == "solved"


def test_batch_from_a_folder_holding_an_stlctl_folder(tmp_path: Path) -> None:
    """The forkserver runs ``python -c``, which puts the current folder on ``sys.path``: an
    empty ``stlctl/`` there shadowed the package in every worker (ImportError, exit 3)."""
    (tmp_path / "stlctl").mkdir()
    exe = Path(sys.executable).with_name("stlctl")
    cmd = [str(exe), "batch", str(REACH), "--seeds", "0..1", "-j", "2", "-o", "out", "--json"]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    runs = json.loads(proc.stdout)["runs"]
    assert [r["status"] for r in runs] == ["solved", "solved"], runs


WORKER_PACKAGE = """
from concurrent.futures import ProcessPoolExecutor

from stlctl.batch.engines import _mp_context

if __name__ == "__main__":
    with ProcessPoolExecutor(1, mp_context=_mp_context()) as pool:
        print(pool.submit(eval, "__import__('stlctl').__file__").result())
"""


def test_the_workers_import_the_package_not_a_folder_named_stlctl(tmp_path: Path) -> None:
    """Below the CLI: a batch worker's ``stlctl`` is the package, not an ``stlctl/`` folder in
    the current one (the forkserver runs ``python -c``, current folder first on its path; an
    editable install's submodules still import then, so only the package's own names, such
    as ``__version__``, went missing).  The parent is a script in another folder, as the
    console script is, so the current folder reaches the workers only through the server."""
    (tmp_path / "stlctl").mkdir()
    script = tmp_path / "elsewhere" / "probe.py"
    script.parent.mkdir()
    script.write_text(WORKER_PACKAGE)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONSAFEPATH"}
    proc = subprocess.run(
        [sys.executable, str(script)],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    where = proc.stdout.strip().splitlines()[-1]
    assert where.endswith("__init__.py") and not where.startswith(str(tmp_path)), where
