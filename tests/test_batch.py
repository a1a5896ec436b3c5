"""stlctl.batch: runs, the shared worker function, atomic folders, resume, engines, reports."""

from __future__ import annotations

import json
import os
import shutil
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from stlctl import batch as B
from stlctl.errors import Reason, Status, StlctlWarning
from tests.dask_cluster import local_cluster

DATA = Path(__file__).resolve().parent / "data" / "batch"
REACH = DATA / "reach.yaml"
PATROL = DATA / "more" / "patrol.yaml"
UNREACHABLE = DATA / "unreachable.yaml"
BROKEN = DATA / "broken.yaml"


def _job(path: Path, seed: int | None = 0, **kw: object) -> dict:
    (run,) = B.plan_runs([path], None if seed is None else [seed], "unused")
    return B.make_job(run, **kw)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- seeds and files


@pytest.mark.parametrize(
    ("text", "seeds"),
    [("0..3", [0, 1, 2, 3]), ("5", [5]), ("2..2", [2]), (" 0..2, 7 ,1", [0, 1, 2, 7])],
)
def test_parse_seeds(text: str, seeds: list[int]) -> None:
    assert B.parse_seeds(text) == seeds


@pytest.mark.parametrize("text", ["", "a..b", "1..", "..3", "-1", "1-3", "0...2", "1,,2"])
def test_parse_seeds_rejects_bad_syntax(text: str) -> None:
    with pytest.raises(B.BatchError, match="--seeds: cannot read"):
        B.parse_seeds(text)


def test_parse_seeds_rejects_an_empty_range() -> None:
    with pytest.raises(B.BatchError, match=r"--seeds: 3\.\.1 is empty"):
        B.parse_seeds("3..1")


def test_find_missions_searches_folders_recursively(tmp_path: Path) -> None:
    found = B.find_missions([DATA])
    assert [p.name for p in found] == [
        "broken.yaml",
        "patrol.yaml",
        "reach.yaml",
        "unreachable.yaml",
    ]
    # a file given again (directly and through its folder) runs once; order kept
    again = B.find_missions([REACH, DATA])
    assert again[0] == REACH and len(again) == 4


def test_find_missions_skips_hidden_folders_and_the_output_folder(tmp_path: Path) -> None:
    (tmp_path / "m").mkdir()
    shutil.copy(REACH, tmp_path / "m" / "reach.yaml")
    for sub in (".hidden", "out/batch/reach/seed-0"):
        (tmp_path / sub).mkdir(parents=True)
        shutil.copy(REACH, tmp_path / sub / "mission.yaml")
    found = B.find_missions([tmp_path], exclude=tmp_path / "out" / "batch")
    assert found == [tmp_path / "m" / "reach.yaml"]


def test_find_missions_errors_name_the_path(tmp_path: Path) -> None:
    with pytest.raises(B.BatchError, match="no mission files or folders given"):
        B.find_missions([])
    with pytest.raises(B.BatchError, match=f"{tmp_path / 'nope.yaml'}: no such file or folder"):
        B.find_missions([tmp_path / "nope.yaml"])
    (tmp_path / "empty").mkdir()
    with pytest.raises(B.BatchError, match=r"empty: no mission files \(\*\.yaml\)"):
        B.find_missions([tmp_path / "empty"])


def test_plan_runs_one_run_per_mission_and_seed(tmp_path: Path) -> None:
    runs = B.plan_runs(B.find_missions([DATA]), [3, 4], tmp_path)
    labels = [(r.name, r.seed) for r in runs]
    assert labels == [
        ("broken", None),  # a broken file is one error run, whatever the seeds
        ("patrol", 3),
        ("patrol", 4),
        ("reach", 3),
        ("reach", 4),
        ("unreachable", 3),
        ("unreachable", 4),
    ]
    assert [r.index for r in runs] == list(range(7))
    broken = runs[0]
    assert broken.mission is None and broken.out_dir is None
    assert "robot.start" in (broken.error or "") and "broken.yaml:6" in (broken.error or "")
    assert runs[1].out_dir == tmp_path / "patrol" / "seed-3"
    assert runs[1].mission is not None and runs[1].mission["name"] == "patrol"


def test_plan_runs_default_seed_is_the_missions_own(tmp_path: Path) -> None:
    m = tmp_path / "seeded.yaml"
    m.write_text(REACH.read_text() + "planner: {seed: 42}\n")
    (run,) = B.plan_runs([m], None, tmp_path / "out")
    assert run.seed == 42 and run.out_dir == tmp_path / "out" / "reach" / "seed-42"


def test_plan_runs_gives_missions_with_one_name_distinct_folders(tmp_path: Path) -> None:
    other = tmp_path / "copy.yaml"
    shutil.copy(REACH, other)
    with pytest.warns(StlctlWarning, match="mission name 'reach' is also used by"):
        runs = B.plan_runs([REACH, other], [0], tmp_path / "out")
    assert [r.out_dir for r in runs] == [
        tmp_path / "out" / "reach" / "seed-0",
        tmp_path / "out" / "reach-2" / "seed-0",
    ]


def test_plan_runs_keeps_load_warnings(tmp_path: Path) -> None:
    m = tmp_path / "rounded.yaml"
    m.write_text(REACH.read_text().replace('"F[0,4] goal"', '"F[0,3.9] goal"'))
    (run,) = B.plan_runs([m], [0], tmp_path)  # recorded, not raised (filterwarnings=error)
    assert run.mission is not None
    assert any("3.9" in w for w in run.warnings), run.warnings


# --------------------------------------------------------------------------- the worker


def test_run_one_solves_and_returns_the_folder_as_data() -> None:
    from stlctl.mission import load_mission_file
    from stlctl.outputs import files_for
    from stlctl.pipeline import solve

    job = _job(REACH, 1)
    json.dumps(job)  # jobs are plain data
    res = B.run_one(job)
    assert res["status"] == "solved" and res["reason"] == "none" and res["seed"] == 1
    assert res["robustness"] >= 0.05 - 1e-6  # optimizer.margin (decision 5)
    assert res["length"] > 4.0 and res["seconds"] > 0
    assert set(res["files"]) == {
        "mission.yaml",
        "decomposition.json",
        "plan.json",
        "trajectory.json",
        "trajectory.csv",
        "report.json",
    }
    assert json.loads(res["files"]["report.json"])["status"] == "solved"
    assert res["report"]["seed"] == 1
    # the mission went out as a dict and came back: same trajectory as solving the file
    direct = files_for(solve(load_mission_file(REACH), seed=1), plots=False)
    assert res["files"]["trajectory.json"] == direct["trajectory.json"]
    assert res["files"]["plan.json"] == direct["plan.json"]


def test_run_one_infeasible_keeps_the_reason() -> None:
    res = B.run_one(_job(UNREACHABLE))
    assert res["status"] == "infeasible" and res["reason"] == "unreachable"
    assert res["failed_subtasks"] == ["F[0,1] goal"]
    assert "report.json" in res["files"] and "trajectory.json" not in res["files"]


def test_run_one_draws_plots_as_png_bytes() -> None:
    res = B.run_one(_job(REACH, plots=True))
    for name in ("plan.png", "controls.png", "trajectory.png"):
        assert isinstance(res["files"][name], bytes) and res["files"][name][:4] == b"\x89PNG"


def test_run_one_spec_outside_the_fragment_is_bad_input(tmp_path: Path) -> None:
    m = tmp_path / "nested.yaml"
    m.write_text(REACH.read_text().replace('"F[0,4] goal"', '"(F[0,2] goal) U[0,4] goal"'))
    res = B.run_one(_job(m))
    assert res["status"] == "error" and res["reason"] == "bad_input"
    assert res["message"].startswith(f"{m} at 'spec': no known strengthening")
    assert "until between temporal formulas" in res["message"] and res["files"] == {}


def test_run_one_turns_a_crash_into_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    import stlctl.pipeline

    def boom(*a: object, **k: object) -> None:
        raise RuntimeError("solver exploded")

    monkeypatch.setattr(stlctl.pipeline, "solve", boom)
    res = B.run_one(_job(REACH))
    assert res["status"] == "error" and res["reason"] == "crash"
    assert res["message"].startswith("RuntimeError: solver exploded")


def test_run_one_rejects_a_job_that_is_not_one() -> None:
    res = B.run_one({"mission": {}})
    assert res["status"] == "error" and res["reason"] == "bad_input"
    assert "stlctl.batch.job/1" in res["message"]


# --------------------------------------------------------------------------- folders


def test_write_files_is_whole_and_replaces_a_folder_of_no_known_mission(tmp_path: Path) -> None:
    out = tmp_path / "o" / "seed-0"
    where = B.write_files(
        out, {"a.txt": "A", "b.bin": b"\x00\x01", "report.json": "{}"}, solved=True, mission=None
    )
    assert where == out / "report.json"
    assert (out / "a.txt").read_text() == "A" and (out / "b.bin").read_bytes() == b"\x00\x01"
    (out / "report.json").write_text('{"status": "solved"}')  # solved, but of which mission?
    failed = {"report.json": '{"status": "infeasible"}'}
    where = B.write_files(out, failed, solved=False, mission=None)
    assert where == out / "report.json" and sorted(p.name for p in out.iterdir()) == ["report.json"]
    assert json.loads(where.read_text())["status"] == "infeasible"
    B.write_files(out, {"c.txt": "C", "report.json": "{}"}, solved=True, mission=None)
    assert sorted(p.name for p in out.iterdir()) == ["c.txt", "report.json"]
    assert [p.name for p in out.parent.iterdir()] == ["seed-0"]


def test_write_files_interrupted_leaves_nothing_that_looks_complete(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real = Path.write_text
    calls = []

    def flaky(self: Path, text: str, *a: object, **k: object) -> int:
        calls.append(self.name)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(self, text, *a, **k)  # type: ignore[arg-type]

    monkeypatch.setattr(Path, "write_text", flaky)
    out = tmp_path / "seed-0"
    with pytest.raises(KeyboardInterrupt):
        B.write_files(out, {"a": "1", "b": "2", "report.json": "{}"}, solved=True, mission=None)
    assert list(tmp_path.iterdir()) == []  # no destination, no staging folder


# --------------------------------------------------------------------------- resume


@pytest.fixture(scope="module")
def solved_reach(tmp_path_factory: pytest.TempPathFactory) -> tuple[B.Run, dict]:
    out = tmp_path_factory.mktemp("resume")
    (run,) = B.plan_runs([REACH], [0], out)
    res = B.run_one(B.make_job(run))
    assert run.out_dir is not None
    B.write_files(run.out_dir, res["files"], solved=True, mission=run.mission)
    return run, res


def _copy_folder(run: B.Run, tmp_path: Path) -> Path:
    assert run.out_dir is not None
    dst = tmp_path / "seed-0"
    shutil.copytree(run.out_dir, dst)
    return dst


def test_completed_accepts_a_verified_result(solved_reach: tuple[B.Run, dict]) -> None:
    run, res = solved_reach
    assert run.mission is not None
    report = B.completed(run.out_dir, run.mission, 0)  # type: ignore[arg-type]
    assert report is not None and report["status"] == "solved"
    assert report["robustness"] == res["robustness"]


def test_completed_refuses_other_seeds_missions_and_failures(
    solved_reach: tuple[B.Run, dict], tmp_path: Path
) -> None:
    run, _ = solved_reach
    assert run.mission is not None and run.out_dir is not None
    assert B.completed(run.out_dir, run.mission, 1) is None  # another seed
    other = json.loads(json.dumps(run.mission))
    other["regions"]["goal"] = {"box": [4.6, 2.4, 5.6, 3.4]}
    assert B.completed(run.out_dir, other, 0) is None  # the mission file changed since
    assert B.completed(tmp_path / "missing", run.mission, 0) is None

    folder = _copy_folder(run, tmp_path)
    rep = json.loads((folder / "report.json").read_text())
    (folder / "report.json").write_text(json.dumps({**rep, "status": "infeasible"}))
    assert B.completed(folder, run.mission, 0) is None


def test_a_failure_keeps_a_solved_folder_only_of_its_own_mission(
    solved_reach: tuple[B.Run, dict], tmp_path: Path
) -> None:
    """issue 20, part 4: the comparison ``--resume`` makes (the embedded mission) decides."""
    run, _ = solved_reach
    assert run.mission is not None
    folder = _copy_folder(run, tmp_path)
    failed = {"mission.yaml": "name: reach\n", "report.json": '{"status": "infeasible"}'}
    where = B.write_files(folder, failed, solved=False, mission=run.mission)
    assert where == folder / "last-failure.json" and (folder / "trajectory.json").is_file()
    assert json.loads((folder / "report.json").read_text())["status"] == "solved"
    other = json.loads(json.dumps(run.mission))
    other["regions"]["goal"] = {"box": [4.6, 2.4, 5.6, 3.4]}
    where = B.write_files(folder, failed, solved=False, mission=other)
    assert where == folder / "report.json"
    assert sorted(p.name for p in folder.iterdir()) == ["mission.yaml", "report.json"]


def test_completed_rechecks_the_trajectory(
    solved_reach: tuple[B.Run, dict], tmp_path: Path
) -> None:
    run, _ = solved_reach
    assert run.mission is not None
    folder = _copy_folder(run, tmp_path)
    traj = json.loads((folder / "trajectory.json").read_text())
    traj["states"][-1][0] = 0.5  # the last state jumps away from the goal: breaks eq. (23)
    (folder / "trajectory.json").write_text(json.dumps(traj))
    assert B.completed(folder, run.mission, 0) is None
    (folder / "trajectory.json").write_text("{not json")
    assert B.completed(folder, run.mission, 0) is None
    (folder / "trajectory.json").unlink()
    assert B.completed(folder, run.mission, 0) is None


# --------------------------------------------------------------------------- reports


def _outcome(name: str, seed: int | None, status: Status, reason: str = "none", **kw: object):
    run = B.Run(0, Path(f"{name}.yaml"), name, seed, None, None, None)
    return B.Outcome(run, status, reason, kw.pop("message", status.value), **kw)  # type: ignore[arg-type]


def test_junit_xml_has_one_testcase_per_run() -> None:
    outs = [
        _outcome("a", 0, Status.SOLVED, seconds=0.5, output=Path("out/a/seed-0")),
        _outcome("a", 1, Status.INFEASIBLE, "planner_budget", message="local task 1 failed"),
        _outcome("b", None, Status.ERROR, "bad_input", message="b.yaml:3 at 'tau': <bad> & \x1b"),
        _outcome("c", 0, Status.ERROR, "crash", message="RuntimeError: x\n  trace line"),
    ]
    root = ET.fromstring(B.junit_xml(outs, seconds=2.0))
    assert root.tag == "testsuites"
    (suite,) = root.findall("testsuite")
    assert suite.get("tests") == "4" and suite.get("failures") == "1" and suite.get("errors") == "2"
    assert suite.get("time") == "2.000"
    cases = suite.findall("testcase")
    assert [(c.get("classname"), c.get("name")) for c in cases] == [
        ("a", "seed-0"),
        ("a", "seed-1"),
        ("b", "load"),
        ("c", "seed-0"),
    ]
    assert cases[0].find("failure") is None and cases[0].find("error") is None
    assert cases[0].get("time") == "0.500"
    fail = cases[1].find("failure")
    assert fail is not None and fail.get("type") == "infeasible.planner_budget"
    assert fail.get("message") == "local task 1 failed"
    err = cases[2].find("error")
    assert err is not None and err.get("type") == "error.bad_input"
    assert err.get("message") == "b.yaml:3 at 'tau': <bad> & ?"  # escaped, control char gone
    crash = cases[3].find("error")
    assert crash is not None and crash.get("message") == "RuntimeError: x"
    assert "trace line" in (crash.text or "")


def test_summary_json_and_exit_code() -> None:
    solved = _outcome("a", 0, Status.SOLVED, seconds=0.2, length=3.0, robustness=0.05)
    resumed = _outcome("a", 1, Status.SOLVED, resumed=True)
    bad = _outcome("b", None, Status.ERROR, "bad_input")
    assert B.exit_code([solved, resumed]) == 0 and B.exit_code([solved, bad]) == 1
    obj = B.batch_json([solved, resumed, bad], seconds=1.5)
    json.dumps(obj, allow_nan=False)
    assert obj["summary"] == {
        "runs": 3,
        "solved": 2,
        "infeasible": 0,
        "unsolved": 0,
        "error": 1,
        "passed": 2,
        "failed": 1,
        "resumed": 1,
        "seconds": 1.5,
        "exit_code": 1,
    }
    first = obj["runs"][0]
    assert {k: first[k] for k in ("mission", "seed", "status", "seconds", "length")} == {
        "mission": "a",
        "seed": 0,
        "status": "solved",
        "seconds": 0.2,
        "length": 3.0,
    }
    assert first["robustness"] == 0.05 and first["output"] is None
    assert obj["runs"][2]["seed"] is None and obj["runs"][2]["reason"] == "bad_input"


# --------------------------------------------------------------------------- engines


@pytest.fixture(scope="module")
def local_batch(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[B.Outcome]]:
    out = tmp_path_factory.mktemp("local")
    outs = B.run_batch([DATA], seeds=[0, 1], out_dir=out, jobs=2)
    return out, outs


def test_local_engine_statuses(local_batch: tuple[Path, list[B.Outcome]]) -> None:
    out, outs = local_batch
    got = [(o.run.name, o.run.seed, o.status) for o in outs]
    assert got == [
        ("broken", None, Status.ERROR),
        ("patrol", 0, Status.SOLVED),
        ("patrol", 1, Status.SOLVED),
        ("reach", 0, Status.SOLVED),
        ("reach", 1, Status.SOLVED),
        ("unreachable", 0, Status.INFEASIBLE),
        ("unreachable", 1, Status.INFEASIBLE),
    ]
    assert outs[0].reason == Reason.BAD_INPUT.value and outs[0].output is None
    assert "robot.start" in outs[0].message
    for o in outs[1:]:
        assert o.output == out / o.run.name / f"seed-{o.run.seed}"
        rep = json.loads((o.output / "report.json").read_text())
        assert rep["status"] == o.status.value and rep["seed"] == o.run.seed
    assert outs[5].reason == "unreachable" and outs[5].failed_subtasks == ("F[0,1] goal",)
    assert not list(out.rglob("*.partial"))


def test_local_engine_matches_run_one_in_process(local_batch: tuple[Path, list[B.Outcome]]) -> None:
    out, _ = local_batch
    res = B.run_one(_job(PATROL, 1))
    assert (out / "patrol" / "seed-1" / "trajectory.json").read_text() == res["files"][
        "trajectory.json"
    ]


def test_resume_skips_complete_runs(local_batch: tuple[Path, list[B.Outcome]]) -> None:
    out, _ = local_batch
    before = (out / "reach" / "seed-0" / "report.json").stat().st_mtime_ns
    runs = [r for r in B.plan_runs([REACH, UNREACHABLE], [0], out)]

    class NoEngine:
        name = "none"

        def __init__(self) -> None:
            self.jobs: list[dict] = []

        def results(self, jobs):  # type: ignore[no-untyped-def]
            self.jobs = list(jobs)
            for i, job in enumerate(jobs):
                yield i, B.run_one(job)

        def running(self) -> set[int]:
            return set()

        def close(self, *, abort: bool) -> None:
            pass

    engine = NoEngine()
    outs = B.Batch(runs, engine, resume=True).run()
    assert [o.resumed for o in outs] == [True, False]  # the infeasible one runs again
    assert [j["source"] for j in engine.jobs] == [str(UNREACHABLE)]
    assert outs[0].status == Status.SOLVED and outs[0].output == out / "reach" / "seed-0"
    assert outs[0].length is not None and outs[0].robustness is not None
    assert (out / "reach" / "seed-0" / "report.json").stat().st_mtime_ns == before


def test_ctrl_c_stops_the_pool_and_leaves_whole_folders(tmp_path: Path) -> None:
    runs = B.plan_runs([PATROL], list(range(8)), tmp_path)
    engine = B.LocalEngine(2)
    pids: list[int] = []

    def interrupt(o: B.Outcome) -> None:
        assert engine._pool is not None
        pids.extend(p.pid for p in (engine._pool._processes or {}).values())
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        B.Batch(runs, engine).run(interrupt)
    assert engine._pool is None and pids
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and any(_alive(p) for p in pids):
        time.sleep(0.05)
    assert not any(_alive(p) for p in pids)
    assert not list(tmp_path.rglob("*.partial"))
    for folder in (tmp_path / "patrol").iterdir():
        assert (folder / "report.json").exists()


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False
    except OSError:  # pragma: no cover - no /proc
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        return True


def test_local_engine_needs_a_worker() -> None:
    with pytest.raises(B.BatchError, match="-j must be at least 1"):
        B.LocalEngine(0)


def test_dask_missing_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(B.BatchError, match=r"pip install 'stlctl\[dask\]'"):
        B.DaskEngine("tcp://127.0.0.1:1")


def test_dask_without_a_scheduler_is_a_batch_error() -> None:
    pytest.importorskip("distributed")
    with pytest.raises(B.BatchError, match="cannot connect to the Dask scheduler at"):
        B.DaskEngine("tcp://127.0.0.1:9", timeout=0.5)


@pytest.fixture(scope="module")
def dask_cluster():  # type: ignore[no-untyped-def]
    with local_cluster() as cluster:
        yield cluster


def test_dask_engine_gives_the_same_results(
    dask_cluster, local_batch: tuple[Path, list[B.Outcome]], tmp_path: Path
) -> None:  # type: ignore[no-untyped-def]
    local_out, local = local_batch
    outs = B.run_batch(
        [DATA], seeds=[0, 1], out_dir=tmp_path, scheduler=dask_cluster.scheduler_address
    )
    assert [(o.run.name, o.run.seed, o.status, o.reason) for o in outs] == [
        (o.run.name, o.run.seed, o.status, o.reason) for o in local
    ]
    compared = 0
    for o in outs:
        if o.output is None:
            continue
        rel = o.output.relative_to(tmp_path)
        a = sorted(p.name for p in o.output.iterdir())
        assert a == sorted(p.name for p in (local_out / rel).iterdir())
        if o.solved:
            assert (o.output / "trajectory.json").read_bytes() == (
                local_out / rel / "trajectory.json"
            ).read_bytes()
            compared += 1
    assert compared == 4
