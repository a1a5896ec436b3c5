"""The console-script entry point: Ctrl-C is exit 130 even while the commands import; a bug
anywhere (outside a command body too) is exit 3 with a short message.

It is also the one place for start-up tricks (docs/design.md §7 says what each saves,
measured by ``benchmarks/bench_startup.py``); nothing else in stlctl plays with the
collector, the process's exit or when the drawing process starts:

- :func:`_pause_collector` / :func:`_freeze_collector`: no garbage collection while the
  command line imports, and its objects frozen out of the collector's generations after;
- :func:`_collect_less`: a young generation of :data:`YOUNG_OBJECTS` objects, not 700;
- :func:`_cache_dataclass_code`: the methods :mod:`dataclasses` writes as text for every
  class (``__init__``, ``__eq__``, a frozen class's ``__setattr__``...) compiled once and
  kept beside the bytecode cache, not compiled again at every start;
- :func:`_coerce_without_pydantic`: the command line's values of plain types (``str``,
  ``int``, ``float``, ``bool``, ``Path``, lists of them) coerced without pydantic, which
  Typer would import and build a ``TypeAdapter`` with for every parameter;
- :func:`_start_painter`: the drawing process (:class:`stlctl.plot.Painter`) starts before
  the command line imports, for a ``solve`` with figures;
- :func:`_defer_yaml_printable`: PyYAML's pattern of unprintable characters compiled when
  its pure-Python reader first uses it, not when ``yaml`` is imported;
- :func:`_leave`: the process ends with ``os._exit`` once stdout, stderr and the atexit
  handlers are done, without the interpreter's teardown.

It also ends the process as a Unix tool killed by ``SIGPIPE`` when the reader of stdout or
stderr is gone (``stlctl validate m.yaml | head -1``): exit :data:`EXIT_PIPE`, no message
(:func:`_watch_pipes`).
"""

from __future__ import annotations

import atexit
import builtins
import contextlib
import dataclasses
import gc
import importlib.util
import io
import marshal
import os
import re
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from types import CodeType
from typing import Any, get_args, get_origin


def main() -> None:
    """Run the ``stlctl`` command line (design §5)."""
    # one BLAS thread: the arrays here are small, and thread start-up costs more than it saves
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    _pause_collector()
    _watch_pipes()
    try:
        _run()
    except PipeClosed:  # the reader of stdout/stderr left: the command stopped there
        _leave(EXIT_PIPE)
        sys.exit(EXIT_PIPE)


def _run() -> None:
    """The command line, its exit status and its errors outside a command body."""
    try:
        _cache_dataclass_code()
        _coerce_without_pydantic()
        _start_painter()
        _defer_yaml_printable()
        from stlctl.cli import app

        _freeze_collector()
        _collect_less()
        app()
    except SystemExit as done:  # how every command ends (Typer's standalone mode)
        _leave(done.code)
        _end_if_pipe_closed()
        raise
    except KeyboardInterrupt:  # outside a command body (a body turns it into exit 130 itself)
        sys.exit(130)
    except Exception as exc:  # a bug outside a command body (a body turns it into exit 3)
        if os.environ.get("STLCTL_DEBUG"):
            raise
        from stlctl.cli.app import EXIT_INTERNAL, internal_error

        internal_error(exc)
        sys.exit(EXIT_INTERNAL)
    finally:
        gc.enable()


EXIT_PIPE = 141
"""The exit status when the reader of stdout or stderr is gone: 128 + ``SIGPIPE``, as the
shell reports a tool the signal killed (``head`` closing a pipe early)."""


class PipeClosed(BaseException):
    """Raised by a write to stdout or stderr whose reader is gone (``EPIPE``), once: not an
    ``Exception``, so that no command body takes it for a bug (exit 3) and Rich or Typer do
    not make it an exit 1; it unwinds the command as a Ctrl-C does (the outputs' ``finally``
    removes a half-written folder, files already written stay) up to :func:`main`."""


class _PipeWriter(io.FileIO):
    """A file descriptor (1 or 2, not closed with this object) whose first ``EPIPE`` raises
    :class:`PipeClosed`; every write after it is dropped, as to ``/dev/null``, so that
    cleanup code and the interpreter's last flush write nothing and fail nowhere."""

    closed_pipe = False
    """Whether a write to stdout or stderr met a closed pipe (the exit is then
    :data:`EXIT_PIPE`, however the command ended)."""

    def write(self, data: Any, /) -> int:
        if _PipeWriter.closed_pipe:
            return len(memoryview(data).cast("B"))
        try:
            return super().write(data)  # type: ignore[no-any-return]
        except BrokenPipeError:
            _PipeWriter.closed_pipe = True
            raise PipeClosed from None


def _watch_pipes() -> None:
    """Rewrap ``sys.stdout`` and ``sys.stderr`` (same encoding, errors and buffering) over a
    :class:`_PipeWriter` of their descriptor, so that every write, text or through
    ``.buffer``, meets a closed pipe as :class:`PipeClosed`.  Python ignores ``SIGPIPE``
    (so a write gets ``EPIPE``); left alone, Rich turns it into exit 1 (``unsolved``), a
    command body into an internal error (exit 3), the interpreter's last flush into exit
    120.  Only in the ``stlctl`` process, and only for a stream on a descriptor."""
    if not _is_script():
        return
    for name in ("stdout", "stderr"):
        stream = getattr(sys, name)
        try:
            fd = stream.fileno()
            stream.flush()
            raw = _PipeWriter(fd, "wb", closefd=False)
            setattr(
                sys,
                name,
                io.TextIOWrapper(
                    io.BufferedWriter(raw),
                    encoding=stream.encoding,
                    errors=stream.errors,
                    line_buffering=stream.line_buffering,
                    write_through=stream.write_through,
                ),
            )
        except (AttributeError, OSError, ValueError):  # not a file (a test's capture)
            continue


def _flush_std() -> None:
    """Flush stdout and stderr; a closed pipe is only noted (:attr:`_PipeWriter.closed_pipe`)."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(PipeClosed):
            stream.flush()


def _end_if_pipe_closed() -> None:
    """Exit :data:`EXIT_PIPE` if stdout or stderr met a closed pipe, now or at its last
    flush (which the interpreter would otherwise do after ``main``, failing: exit 120)."""
    try:
        _flush_std()
    except (OSError, ValueError):
        return
    if _PipeWriter.closed_pipe:
        sys.exit(EXIT_PIPE)


def _no_trick() -> None:
    """What a trick is replaced with to measure it (``benchmarks/bench_startup.py``)."""


YAML_UNPRINTABLE = "[^\x09\x0a\x0d\x20-\x7e\x85"
"""How ``yaml.reader.Reader.NON_PRINTABLE``'s pattern begins (PyYAML 5-6)."""


class _PatternOnUse:
    """A regular expression compiled on its first use (any attribute: ``search``, ...)."""

    def __init__(self, compile_: Callable[..., Any], pattern: str, flags: int) -> None:
        self._compile, self._pattern, self._flags = compile_, pattern, flags
        self._made: Any = None

    def __getattr__(self, name: str) -> Any:
        if self._made is None:
            self._made = self._compile(self._pattern, self._flags)
        return getattr(self._made, name)


def _defer_yaml_printable() -> None:
    """Import ``yaml`` with its reader's pattern of unprintable characters (a class spanning
    Unicode, ~10 ms to compile) made a :class:`_PatternOnUse`.  Only PyYAML's pure-Python
    reader uses it, and stlctl reads YAML with libyaml (``mission/files.py``,
    ``team/mission.py``), falling back to that reader only for a file libyaml refuses.
    ``re.compile`` is itself again once ``yaml`` is imported; any other pattern compiles as
    always.  Only in the ``stlctl`` process, and only if ``yaml`` is not imported yet."""
    if not _is_script() or "yaml" in sys.modules:
        return
    compile_ = re.compile

    def compile_on_use(pattern: Any, flags: int = 0) -> Any:
        if isinstance(pattern, str) and pattern.startswith(YAML_UNPRINTABLE):
            return _PatternOnUse(compile_, pattern, flags)
        return compile_(pattern, flags)

    re.compile = compile_on_use  # type: ignore[assignment]
    try:
        import yaml  # noqa: F401
    except ImportError:  # pragma: no cover - a dependency
        pass
    finally:
        re.compile = compile_


def _pause_collector() -> None:
    """The collector off while the command line imports (~10^5 long-lived objects, each full
    collection walks them all); :func:`_freeze_collector` turns it back on."""
    gc.disable()


def _freeze_collector() -> None:
    """The objects made so far out of the collector's generations, and the collector back
    on: cycles made later are collected as usual."""
    gc.freeze()
    gc.enable()


YOUNG_OBJECTS = 10_000
"""The collector's first threshold in the ``stlctl`` process (Python's default is 700)."""


def _collect_less() -> None:
    """Collect the young generation after :data:`YOUNG_OBJECTS` new objects, not 700.

    A solve makes ~2 x 10^5 container objects (shapely geometries, small numpy arrays, the
    planner's tuples) and almost no cycles: at 700 the collector ran ~100-300 times a solve
    and found ~50 objects, 20-50 ms CPU; at 10^4 ~5-20 times, ~10-20 ms.  The older
    generations keep their thresholds (10, 10).  Only in the ``stlctl`` process."""
    if _is_script():
        gc.set_threshold(YOUNG_OBJECTS, *gc.get_threshold()[1:])


DATACLASS_CODE_MAX = 4096
"""At most this many compiled methods are kept in the dataclass code cache (a solve uses
about 700): those of this run first, then older ones."""


def _dataclass_code_file() -> Path | None:
    """Where :func:`_cache_dataclass_code` keeps its code: beside ``entry.py``'s own bytecode
    (``__pycache__``, or under ``PYTHONPYCACHEPREFIX``), per interpreter and ``-O`` level."""
    try:
        pyc = Path(importlib.util.cache_from_source(__file__))
    except (NotImplementedError, ValueError):  # no bytecode cache for this interpreter
        return None
    return pyc.with_name(f"{pyc.stem}.dataclasses-opt{sys.flags.optimize}.marshal")


def _cache_dataclass_code() -> None:
    """Compile the text :mod:`dataclasses` generates once, not at every start.

        For every class it decorates, ``dataclasses`` writes its methods as source text and
        ``exec``s it: each compile costs more than the rest of the class (a frozen class of three
        fields, ~3.4 million instructions; a solve makes ~150 of them, stlctl's and its
        libraries').  The ``exec`` the module calls is replaced by one that looks the text up in
        a table of code objects, compiled exactly as ``exec`` would (no inherited ``__future__``
        flags, the interpreter's ``-O``), read from :func:`_dataclass_code_file` and written
        back (whole, by a rename) at exit when this run compiled new text.  Nothing is written
        where Python writes no bytecode (``PYTHONDONTWRITEBYTECODE``); an unreadable file is an
        empty table.  The classes are the same: only the compile is skipped.  Only in the
    ``stlctl`` process itself (not when ``main`` is called from Python).
    """
    where = _dataclass_code_file() if _is_script() else None
    if where is not None and getattr(dataclasses, "exec", None) is None:  # once, in stlctl
        atexit.register(_install_dataclass_code(where))


def _install_dataclass_code(where: Path) -> Callable[[], None]:
    """Install the table of :func:`_cache_dataclass_code` read from ``where``; returns the
    function that writes it back."""
    table: dict[str, CodeType] = {}
    try:
        loaded = marshal.loads(where.read_bytes())
        if isinstance(loaded, dict):
            table = loaded
    except (OSError, EOFError, ValueError, TypeError):
        pass
    used: dict[str, CodeType] = {}
    run = builtins.exec

    def exec_cached(source: Any, globals: Any = None, locals: Any = None, /) -> None:
        if isinstance(source, str):
            code = table.get(source)
            if code is None:
                code = compile(source, "<string>", "exec", dont_inherit=True)
            used[source] = code
            source = code
        run(source, globals, locals)

    dataclasses.exec = exec_cached  # type: ignore[attr-defined]  # the module's global

    def save() -> None:
        if sys.dont_write_bytecode or all(s in table for s in used):
            return
        keep = {**used, **{s: c for s, c in table.items() if s not in used}}
        keep = dict(list(keep.items())[:DATACLASS_CODE_MAX])
        tmp = where.with_name(f"{where.name}.{os.getpid()}.tmp")
        try:
            where.parent.mkdir(parents=True, exist_ok=True)
            tmp.write_bytes(marshal.dumps(keep))
            os.replace(tmp, where)
        except OSError:  # a read-only install: compile again next time
            tmp.unlink(missing_ok=True)

    return save


def _coerce_without_pydantic() -> None:
    """Coerce the command line's values of plain types without pydantic.

    Typer (from 0.2x) coerces every parameter that is not a bare ``bool`` flag through a
    pydantic ``TypeAdapter`` (``typer.core.build_runtime_param``): importing pydantic and
    building the adapters costs ~0.15 s CPU of every command.  Here Typer's builder is
    wrapped: a parameter annotated ``str``, ``int``, ``float``, ``bool`` or ``Path`` (or a
    list of one), with no ``parser``, file type or ``clamp``, gets a :class:`_PlainCoercion`,
    which returns the value only where it is sure of pydantic's answer (a value of that type,
    a plain decimal literal, within ``min``/``max``; a ``Path`` then goes through Typer's own
    path checks) and hands anything else — every value pydantic would reject, so every error
    message — to the parameter Typer builds itself.  Every other parameter is Typer's own.
    Nothing is done under a Typer without this builder (older ones use click's types, no
    pydantic), nor when ``main`` is called from Python (not the ``stlctl`` process).
    """
    if not _is_script():
        return
    try:
        from typer import _coercion, core
    except ImportError:  # an older Typer
        return
    own = getattr(core, "build_runtime_param", None)
    if own is None or own is not getattr(_coercion, "build_runtime_param", None):
        return  # not the builder this wraps (or wrapped already)

    def build(descriptor: Any) -> Any:
        return _PlainCoercion.of(descriptor, own) or own(descriptor)

    core.build_runtime_param = build


_INT = re.compile(r"[+-]?[0-9]+", re.ASCII)
_FLOAT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)
_NOT_SURE = object()


class _PlainCoercion:
    """The coercion of one parameter of a plain type (:func:`_coerce_without_pydantic`):
    ``coerce(value, param, ctx)`` as Typer's own ``RuntimeParam``, which it builds (and
    imports pydantic for) only for a value it is not sure of."""

    def __init__(self, descriptor: Any, item: type, many: bool, own: Callable[[Any], Any]):
        self._descriptor, self._item, self._many, self._own = descriptor, item, many, own
        self._typer: Any = None

    @classmethod
    def of(cls, descriptor: Any, own: Callable[[Any], Any]) -> _PlainCoercion | None:
        """The plain coercion of a parameter, or ``None`` when it is not of a plain type."""
        info, ann = descriptor.parameter_info, descriptor.validation_annotation
        if descriptor.file_annotation is not None or info.parser is not None or info.clamp:
            return None
        many = get_origin(ann) is list and len(get_args(ann)) == 1
        item = get_args(ann)[0] if many else ann
        if item not in (str, int, float, bool, Path) or info.path_type not in (None, Path):
            return None
        return cls(descriptor, item, many, own)

    def coerce(self, value: Any, param: Any, ctx: Any) -> Any:
        multi = param.multiple or param.nargs == -1
        if value is None:  # as Typer's RuntimeParam.coerce
            return () if multi else None
        if not (multi and isinstance(value, str)):
            if self._many:
                items = value if isinstance(value, list | tuple) else [value]
                done = [self._one(v, param, ctx) for v in items]
                if all(d is not _NOT_SURE for d in done):
                    return done
            else:
                done = self._one(value, param, ctx)
                if done is not _NOT_SURE:
                    return done
        if self._typer is None:
            self._typer = self._own(self._descriptor)
        return self._typer.coerce(value, param=param, ctx=ctx)

    def _one(self, value: Any, param: Any, ctx: Any) -> Any:
        item, info = self._item, self._descriptor.parameter_info
        if item is str or item is bool:  # a flag's default None is coerced too
            return value if type(value) is item else _NOT_SURE
        if item is Path:
            if isinstance(value, str):
                value = Path(value)  # what pydantic makes of a string
            if not isinstance(value, Path):
                return _NOT_SURE
            from typer._param_types import coerce_cli_path

            return coerce_cli_path(value, info, path_type=Path, param=param, ctx=ctx)
        literal = isinstance(value, str) and (_INT if item is int else _FLOAT).fullmatch(value)
        if not (literal or type(value) is int or (item is float and type(value) is float)):
            return _NOT_SURE
        try:
            number = item(value)
        except ValueError:  # more digits than int() takes from a string
            return _NOT_SURE
        if (info.min is not None and not number >= info.min) or (
            info.max is not None and not number <= info.max
        ):
            return _NOT_SURE  # pydantic's message says which bound
        return number


def _start_painter() -> None:
    """Start the drawing process now, for a ``solve`` with figures, so that its matplotlib
    import overlaps the command line's imports (``solve`` takes it, or starts one itself)."""
    if sys.argv[1:2] == ["solve"] and not {"--no-plots", "--help", "-h"} & set(sys.argv):
        from stlctl.plot import Painter

        Painter.start_early()


def _leave(code: object) -> None:
    """End the process now, with ``code``, when nothing else runs in it: stdout and stderr
    flushed, the atexit handlers run, but not the interpreter's teardown of every module and
    object (CasADi, IPOPT, numpy, shapely loaded).  Returns, for the usual exit, when this is
    not the ``stlctl`` process itself (``main`` called from Python), another thread runs, the
    code is not an exit status, or flushing fails otherwise than on a closed pipe.  A write
    to stdout or stderr that met a closed pipe, before or here, makes the code
    :data:`EXIT_PIPE`."""
    if not isinstance(code, int | None) or threading.active_count() != 1 or not _is_script():
        return
    try:
        _flush_std()
    except (OSError, ValueError):
        return
    atexit._run_exitfuncs()  # the drawing process's cleanup, multiprocessing's joins
    with contextlib.suppress(OSError, ValueError):
        _flush_std()
    os._exit(EXIT_PIPE if _PipeWriter.closed_pipe else code or 0)


def _is_script() -> bool:
    """Whether this process is the ``stlctl`` console script or ``python -m stlctl``."""
    argv0 = Path(sys.argv[0]) if sys.argv and sys.argv[0] else None
    if argv0 is None:
        return False
    if argv0.name in ("stlctl", "stlctl.exe", "stlctl-script.py"):
        return True
    try:
        return argv0.resolve() == Path(__file__).with_name("__main__.py").resolve()
    except OSError:
        return False
