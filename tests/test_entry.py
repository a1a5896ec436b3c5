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


def _stlctl_to_closed_pipe(
    *args: str, read_first: bool = True, **kw: object
) -> subprocess.CompletedProcess[str]:
    """``stlctl ARGS | head -c1`` (``read_first``) or ``| true`` (the reader gone before the
    first write): stdout a one-page pipe (Linux), closed after its first byte is read."""
    import fcntl
    import os

    r, w = os.pipe()
    if read_first and hasattr(fcntl, "F_SETPIPE_SZ"):
        fcntl.fcntl(w, fcntl.F_SETPIPE_SZ, 4096)  # a larger output blocks until we close
    with subprocess.Popen(
        [sys.executable, "-m", "stlctl", *args], stdout=w, stderr=subprocess.PIPE, text=True, **kw
    ) as proc:  # type: ignore[call-overload]
        os.close(w)
        if read_first:
            assert len(os.read(r, 1)) == 1
        os.close(r)
        err = proc.stderr.read()
        proc.wait(timeout=300)
    return subprocess.CompletedProcess(proc.args, proc.returncode, "", err)


def test_a_closed_stdout_pipe_ends_as_sigpipe_would_with_no_message(tmp_path: Path) -> None:
    """Exit 141 (128 + SIGPIPE), nothing on stderr: not exit 1 (``unsolved``, what Rich
    made of it), 3 (a bug) or 120 (Python's failed last flush)."""
    for args, read_first in (
        (("validate", str(SCENARIO)), False),  # Rich's console, the first line
        (("schema",), True),  # one large typer.echo, after a byte was read
        (("validate", str(SCENARIO), "--json"), False),  # typer.echo
        (("check", "--help"), False),  # Typer's own help, outside a command body
    ):
        r = _stlctl_to_closed_pipe(*args, read_first=read_first)
        assert (r.returncode, r.stderr) == (entry.EXIT_PIPE, ""), args
    r = _stlctl_to_closed_pipe("validate", str(SCENARIO), read_first=True)
    assert r.returncode in (0, entry.EXIT_PIPE) and r.stderr == ""  # 410 bytes: may all fit


def test_a_closed_stdout_pipe_keeps_the_outputs_written(tmp_path: Path) -> None:
    """``solve --json | true``: the folder is whole (report.json, trajectory.json), the
    JSON report's write ends it with 141, and stderr has only the progress lines."""
    out = tmp_path / "s3"
    r = _stlctl_to_closed_pipe(
        "solve", str(SCENARIO), "--no-plots", "--json", "-o", str(out), read_first=False
    )
    assert r.returncode == entry.EXIT_PIPE, r.stderr
    assert "error" not in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert json.loads((out / "report.json").read_text())["status"] == "solved"
    traj = json.loads((out / "trajectory.json").read_text())
    assert len(traj["states"]) == len(traj["t"])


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


# A value of every kind the command line may hand a parameter: plain literals (taken by
# entry._PlainCoercion itself) and everything else (handed to Typer's own pydantic coercion).
VALUES: tuple[object, ...] = (
    "3", "-1", "+7", "0", "00012", "1201", "20", " 3", "3 ", "3.0", "3.5", "1e3", "-.5e-3",
    "5.", ".5", "1_000", "0x10", "", " ", "abc", "inf", "-inf", "nan", "1e400", "\u0663",
    "0.04", "60.5", "a/b.yaml", "-", "~/x", 3, 0, -2, 3.5, 10.0, float("nan"), True, False,
    Path("m.yaml"), b"raw", ["a", "b"], ("1", "2"), [], ["x"], [3], None, "9" * 5000,
)  # fmt: skip


def _outcome(coercion: object, value: object, param: object, ctx: object) -> tuple[str, object]:
    try:
        got = coercion.coerce(value, param=param, ctx=ctx)  # type: ignore[attr-defined]
    except Exception as exc:  # the message Typer shows (BadParameter, ...)
        return "error", f"{type(exc).__name__}: {exc}"
    return "value", (type(got), got if got == got else "nan")


def test_plain_coercion_answers_as_typer_does_for_every_parameter() -> None:
    """entry._coerce_without_pydantic: for every parameter of every command and each value,
    the same value (and type) or the same error as Typer's own coercion."""
    import typer.main
    from typer import _coercion
    from typer._click import Context

    from stlctl.cli import app

    own_builder = _coercion.build_runtime_param
    root = typer.main.get_command(app)
    ctx = Context(root)
    commands = [root, *(root.get_command(ctx, n) for n in root.list_commands(ctx))]  # type: ignore[attr-defined]
    compared = plain = 0
    for cmd in commands:
        ctx = Context(cmd)
        for param in cmd.params:
            desc = param.type_descriptor  # type: ignore[attr-defined]
            fast = entry._PlainCoercion.of(desc, own_builder)
            assert fast is not None, (cmd.name, param.name, desc.validation_annotation)
            own = own_builder(desc)
            for value in VALUES:
                want = _outcome(own, value, param, ctx)
                got = _outcome(fast, value, param, ctx)
                assert got == want, (cmd.name, param.name, value, got, want)
                compared += 1
            plain += 1
    assert plain > 40 and compared > 40 * len(VALUES)


def test_plain_coercion_hands_on_what_it_is_not_sure_of() -> None:
    """Only plain literals within the bounds are taken without Typer's own coercion."""
    import typer.main
    from typer import _coercion
    from typer._click import Context

    from stlctl.cli import app

    root = typer.main.get_command(app)
    solve = root.get_command(Context(root), "solve")  # type: ignore[attr-defined]
    seed = next(p for p in solve.params if p.name == "seed")
    built: list[object] = []

    def own(desc: object) -> object:
        built.append(desc)
        return _coercion.build_runtime_param(desc)  # type: ignore[arg-type]

    fast = entry._PlainCoercion.of(seed.type_descriptor, own)  # type: ignore[attr-defined]
    ctx = Context(solve)
    assert fast is not None and fast.coerce("12", seed, ctx) == 12 and not built
    assert fast.coerce("3.0", seed, ctx) == 3 and len(built) == 1  # pydantic's lax int
    with pytest.raises(Exception, match="greater than or equal to 0"):
        fast.coerce("-1", seed, ctx)


def test_plain_coercion_is_only_for_the_stlctl_process(monkeypatch: pytest.MonkeyPatch) -> None:
    from typer import _coercion, core

    monkeypatch.setattr(sys, "argv", ["pytest"])
    entry._coerce_without_pydantic()
    assert core.build_runtime_param is _coercion.build_runtime_param
    monkeypatch.setattr(sys, "argv", ["/x/.venv/bin/stlctl"])
    monkeypatch.setattr(core, "build_runtime_param", core.build_runtime_param)
    entry._coerce_without_pydantic()
    wrapped = core.build_runtime_param
    assert wrapped is not _coercion.build_runtime_param
    entry._coerce_without_pydantic()  # once: not wrapped twice
    assert core.build_runtime_param is wrapped


def test_usage_errors_of_a_whole_process_are_typer_own(tmp_path: Path) -> None:
    r = _stlctl("solve", str(SCENARIO), "--seed", "abc", "-o", str(tmp_path / "o"))
    assert r.returncode == 2 and "Invalid value for '--seed'" in r.stderr
    assert "valid integer" in r.stderr
    r = _stlctl("solve", str(SCENARIO), "--dpi", "5", "-o", str(tmp_path / "o"))
    assert r.returncode == 2 and "greater than or equal to 20" in r.stderr
    assert not (tmp_path / "o").exists()


def test_the_young_generation_is_larger_only_in_the_stlctl_process(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    before = gc.get_threshold()
    try:
        monkeypatch.setattr(sys, "argv", ["pytest"])
        entry._collect_less()
        assert gc.get_threshold() == before
        monkeypatch.setattr(sys, "argv", ["/x/.venv/bin/stlctl"])
        entry._collect_less()
        assert gc.get_threshold() == (entry.YOUNG_OBJECTS, *before[1:])
    finally:
        gc.set_threshold(*before)


def test_the_yaml_reader_pattern_is_compiled_on_use_with_the_same_answers(tmp_path: Path) -> None:
    """In the stlctl process PyYAML's unprintable-character pattern waits for its first use
    (only PyYAML's own reader, for a file libyaml refuses, asks it); its answers and the
    message of a file with a control character are the same."""
    code = (
        "import sys; sys.argv = ['stlctl']; import re, stlctl.entry as e; "
        "e._defer_yaml_printable(); import yaml.reader as r; "
        "p = r.Reader.NON_PRINTABLE; print(type(p).__name__, re.compile is e.re.compile, "
        "p.search('ok\\x07').start(), p.search('plain text é') is None)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["_PatternOnUse", "True", "2", "True"]
    bad = tmp_path / "bell.yaml"
    bad.write_text("workspace: {box: [0, 0, 1, 1]}\ntau: 0.1\nname: \x07\n")
    r = _stlctl("validate", str(bad))
    assert r.returncode == 2 and "special characters are not allowed" in r.stderr, r.stderr
