"""The console-script entry point (stlctl.entry): the collector frozen after the imports, and the
quick exit that skips the interpreter's teardown but nothing a command wrote."""

from __future__ import annotations

import gc
import json
import subprocess
import sys
from pathlib import Path

import pytest

from stlctl import entry

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "missions" / "paper-scenario-3.yaml"


def _stlctl(*args: str, **kw: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "stlctl", *args], capture_output=True, text=True, timeout=300, **kw
    )  # type: ignore[call-overload]


def test_in_python_main_leaves_by_system_exit_and_the_collector_on(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Called from Python (here pytest), ``main`` never ends the process itself."""
    monkeypatch.setattr(sys, "argv", ["pytest", "validate", str(SCENARIO)])
    assert not entry._is_script()
    with pytest.raises(SystemExit) as info:
        entry.main()
    assert info.value.code == 0
    assert "ok paper-scenario-3" in capsys.readouterr().out
    assert gc.isenabled()


def test_is_script_knows_the_console_script_and_python_m(monkeypatch: pytest.MonkeyPatch) -> None:
    for argv0, want in (
        ("/x/.venv/bin/stlctl", True),
        (str(Path(entry.__file__).with_name("__main__.py")), True),
        ("/x/pytest/__main__.py", False),
        ("", False),
    ):
        monkeypatch.setattr(sys, "argv", [argv0])
        assert entry._is_script() is want, argv0


def test_leave_returns_for_a_message_code(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(entry, "_is_script", lambda: True)
    entry._leave("a message")  # SystemExit("text"): Python prints it, so the usual exit


def test_whole_process_exit_codes_and_output_survive_the_quick_exit(tmp_path: Path) -> None:
    r = _stlctl("validate", str(SCENARIO))
    assert r.returncode == 0 and r.stdout.startswith("ok paper-scenario-3"), r.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text("spec: [\n")
    r = _stlctl("solve", str(bad))
    assert r.returncode == 2 and "bad.yaml:2:1: invalid YAML" in r.stderr and not r.stdout
    out = tmp_path / "s3"
    r = _stlctl("solve", str(SCENARIO), "--no-plots", "--json", "-o", str(out))
    assert r.returncode == 0, r.stderr
    rep = json.loads(r.stdout)  # the whole report reached the pipe
    assert rep["status"] == "solved"
    assert json.loads((out / "report.json").read_text())["status"] == "solved"
    traj = json.loads((out / "trajectory.json").read_text())
    assert len(traj["states"]) == len(traj["t"]) == rep["K"] + 1
    r = _stlctl("check", str(out / "trajectory.json"), "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["satisfied"] is True


def test_the_cli_needs_no_click_of_its_own(tmp_path: Path) -> None:
    """Typer >= 0.2x no longer installs click: stlctl must not import it (a bare
    ``pip install stlctl`` has none), and usage errors still exit 2."""
    code = (
        "import sys; sys.modules['click'] = None; sys.argv[0] = 'stlctl'\n"
        "from stlctl.cli import app\n"
        "app()"
    )
    run = lambda *a: subprocess.run(  # noqa: E731
        [sys.executable, "-c", code, *a], capture_output=True, text=True, timeout=300
    )
    r = run("validate", str(SCENARIO))
    assert r.returncode == 0 and "ok paper-scenario-3" in r.stdout, r.stderr
    r = run("solve", "--bogus")
    assert r.returncode == 2 and "No such option" in r.stderr


def test_dataclass_code_cache_builds_the_same_classes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The cached ``exec`` of :mod:`dataclasses` gives the code ``exec`` compiles (same
    bytecode and constants, annotations not turned into strings by entry.py's ``__future__``),
    writes its table once, reads it back, and treats a broken file as empty."""
    import dataclasses

    def make() -> type:
        @dataclasses.dataclass(frozen=True)
        class Point:
            x: int
            y: float = 0.5

        return Point

    plain = make()
    where = tmp_path / "cache" / "dc.marshal"
    monkeypatch.setattr(dataclasses, "exec", None, raising=False)
    monkeypatch.setattr(sys, "dont_write_bytecode", False)
    for round_ in range(3):
        save = entry._install_dataclass_code(where)
        cached = make()
        for name in ("__init__", "__eq__", "__setattr__", "__repr__", "__hash__"):
            a, b = getattr(plain, name), getattr(cached, name)
            if hasattr(a, "__wrapped__"):  # __repr__ behind reprlib's recursion guard
                a, b = a.__wrapped__, b.__wrapped__
            assert a.__code__.co_code == b.__code__.co_code, name
            assert a.__code__.co_consts == b.__code__.co_consts, name
        assert cached.__init__.__annotations__ == plain.__init__.__annotations__
        assert cached(1) == cached(1, 0.5) and hash(cached(1)) == hash(cached(1, 0.5))
        with pytest.raises(dataclasses.FrozenInstanceError):
            cached(1).x = 2  # type: ignore[misc]
        before = where.stat().st_mtime_ns if where.exists() else None
        save()
        assert where.exists()
        if round_ == 1:  # nothing new compiled: the file is not rewritten
            assert where.stat().st_mtime_ns == before
        if round_ == 1:
            where.write_bytes(b"not marshal")  # a broken file: an empty table, rewritten


def test_dataclass_code_cache_is_kept_beside_the_bytecode_of_a_script_run(
    tmp_path: Path,
) -> None:
    """A whole ``stlctl`` process writes the table under ``PYTHONPYCACHEPREFIX`` and uses
    it the next time (not rewritten); with ``PYTHONDONTWRITEBYTECODE`` it writes nothing."""
    import os

    env = dict(os.environ, PYTHONPYCACHEPREFIX=str(tmp_path / "pyc"))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    r = _stlctl("validate", str(SCENARIO), env=env)
    assert r.returncode == 0, r.stderr
    files = list((tmp_path / "pyc").rglob("entry.*.dataclasses-opt0.marshal"))
    assert len(files) == 1
    stamp = files[0].stat().st_mtime_ns
    r = _stlctl("validate", str(SCENARIO), env=env)
    assert r.returncode == 0 and files[0].stat().st_mtime_ns == stamp, r.stderr
    env = dict(env, PYTHONDONTWRITEBYTECODE="1", PYTHONPYCACHEPREFIX=str(tmp_path / "none"))
    r = _stlctl("validate", str(SCENARIO), env=env)
    assert r.returncode == 0 and not (tmp_path / "none").exists(), r.stderr
