"""The drawing process (:class:`Painter`): started before the solve, forked when it can be, so
that importing matplotlib overlaps the solve; the figures are split over two processes."""

from __future__ import annotations

import atexit
import contextlib
import os
import pickle
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any, BinaryIO

from stlctl.plot.figures import FigureJob, render
from stlctl.plot.options import _DEFAULT_COLOUR_KEYS, FigureOptions, drawing_style

_WORKER_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


WORKER_TIMEOUT = 300.0  # seconds a drawing process may take before it is killed
STOP_GRACE = 1.0  # seconds a drawing process gets to stop on a SIGINT before it is killed


class Painter:
    """A drawing process started before the solve, so that importing matplotlib (~0.3 s)
    overlaps the solve: forked from the caller when it runs a single thread (Python, numpy
    and shapely are then not loaded twice), else a new interpreter.  :meth:`submit` hands it
    the figures, which it draws (split over two forked processes where ``os.fork`` exists)
    into a private folder, and :meth:`fetch` moves a finished file into place.

    Every failure of the process (it did not start, died, timed out, or a figure raised)
    makes :meth:`fetch` return False, and the caller draws that figure itself, so the files
    written never depend on the process.  Use as a context manager: leaving it kills the
    process if it still runs and removes the private folder.
    """

    def __init__(self, proc: subprocess.Popen[bytes] | _Child | None) -> None:
        self._proc = proc
        self._folder: Path | None = None
        self._done: dict[str, str | None] | None = None
        self._submitted = False

    @classmethod
    def start_early(cls) -> None:
        """Start the process now, for a later :meth:`take` (the console script calls this
        before the command line loads, when it is a ``solve`` with figures); stopped at exit
        if nobody takes it."""
        global _EARLY
        if _EARLY is None:
            _EARLY = cls.start()
            atexit.register(_close_early)

    @classmethod
    def take(cls) -> Painter:
        """The process :meth:`start_early` started, else a new one."""
        early = cls.take_early()
        return early if early is not None else cls.start()

    @classmethod
    def take_early(cls) -> Painter | None:
        """The process :meth:`start_early` started, or None."""
        global _EARLY
        early, _EARLY = _EARLY, None
        return early

    @classmethod
    def start(cls) -> Painter:
        """Start the drawing process (a :class:`Painter` that draws nothing if it cannot):
        on Linux, forked from this one when it runs a single thread, so that Python, numpy
        and shapely are not loaded a second time; else a new interpreter."""
        if sys.platform.startswith("linux") and threading.active_count() == 1:
            # (macOS frameworks are not fork-safe: multiprocessing spawns there too)
            child = _Child.fork()
            if child is not None:
                return cls(child)
        root = str(Path(__file__).resolve().parents[2])
        code = f"import sys; sys.path.insert(0, {root!r}); from stlctl.plot.painter import _serve"
        code += "; _serve()"
        if not sys.executable:
            return cls(None)
        try:
            proc = subprocess.Popen(
                [sys.executable, "-c", code],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                env={**os.environ, **_WORKER_ENV},
            )
        except OSError:
            return cls(None)
        return cls(proc)

    def __enter__(self) -> Painter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def submit(self, jobs: Iterable[FigureJob], options: FigureOptions) -> None:
        """Send the figures to draw (once); later calls and a dead process are ignored."""
        if self._proc is None or self._submitted:
            return
        self._submitted = True
        self._folder = Path(tempfile.mkdtemp(prefix="stlctl-figures-"))
        payload = pickle.dumps((str(self._folder), list(jobs), options), protocol=5)
        try:
            assert self._proc.stdin is not None
            _send(self._proc.stdin.fileno(), payload, WORKER_TIMEOUT)
            self._proc.stdin.close()
            self._proc.stdin = None  # communicate() must not flush it again
        except (OSError, ValueError):  # TimeoutError included: a process that does not read
            self._fail()

    def fetch(self, name: str, path: Path) -> bool:
        """Move the drawn file ``name`` (``plan.png``) to ``path``; False when the process
        did not draw it (the caller then draws it)."""
        if self._proc is None or not self._submitted or self._folder is None:
            return False
        if self._done is None:
            try:
                out, _ = self._proc.communicate(timeout=WORKER_TIMEOUT)
                done = pickle.loads(out) if out else None
            except (subprocess.TimeoutExpired, pickle.UnpicklingError, EOFError, ValueError):
                done = None
            if not isinstance(done, dict) or self._proc.returncode != 0:
                self._fail()
                return False
            self._done = done
        stem = name.rsplit(".", 1)[0]
        src = self._folder / name
        if stem not in self._done or self._done[stem] is not None or not src.is_file():
            return False
        shutil.move(str(src), str(path))
        return True

    def _fail(self) -> None:
        self._done = {}
        self._kill()

    def _kill(self) -> None:
        proc = self._proc
        if proc is None:
            return
        if proc.poll() is None:  # Ctrl-C it first: it then reaps its second drawer itself
            with contextlib.suppress(OSError):
                proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=STOP_GRACE)
            except subprocess.TimeoutExpired:
                proc.kill()
        for stream in (proc.stdin, proc.stdout):
            if stream is not None:
                with contextlib.suppress(OSError):
                    stream.close()
        proc.wait()

    def close(self) -> None:
        """Stop the process (if it still runs) and remove the private folder."""
        self._kill()
        self._proc = None
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None


class _Child:
    """A drawing process forked from this one, with the part of the ``subprocess.Popen``
    interface :class:`Painter` uses (``stdin``, ``communicate``, ``poll``, ``kill``,
    ``wait``, ``returncode``)."""

    def __init__(self, pid: int, stdin: BinaryIO, stdout: BinaryIO) -> None:
        self.pid = pid
        self.stdin: BinaryIO | None = stdin
        self.stdout: BinaryIO | None = stdout
        self.returncode: int | None = None

    @classmethod
    def fork(cls) -> _Child | None:
        """Fork a process that runs :func:`_serve` on two pipes (None if fork fails)."""
        try:
            in_r, in_w = os.pipe()
            out_r, out_w = os.pipe()
        except OSError:
            return None
        try:
            pid = os.fork()
        except OSError:
            for fd in (in_r, in_w, out_r, out_w):
                os.close(fd)
            return None
        if pid == 0:  # pragma: no cover - the child (coverage does not follow a fork)
            os.close(in_w)
            os.close(out_r)
            _child_main(in_r, out_w)
        os.close(in_r)
        os.close(out_w)
        return cls(pid, os.fdopen(in_w, "wb"), os.fdopen(out_r, "rb"))

    def poll(self) -> int | None:
        if self.returncode is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                pid, status = self.pid, 0
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        if timeout is not None:
            end = time.monotonic() + timeout
            while self.poll() is None:
                if time.monotonic() >= end:
                    raise subprocess.TimeoutExpired("stlctl drawing process", timeout)
                time.sleep(0.005)
        if self.returncode is None:
            try:
                _, status = os.waitpid(self.pid, 0)
                self.returncode = os.waitstatus_to_exitcode(status)
            except ChildProcessError:
                self.returncode = 0
        return self.returncode

    def send_signal(self, sig: int) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.kill(self.pid, sig)

    def kill(self) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.kill(self.pid, signal.SIGKILL)

    def communicate(self, timeout: float) -> tuple[bytes, None]:
        """Everything the child writes until it closes its end, then its exit; raises
        ``subprocess.TimeoutExpired`` after ``timeout`` seconds."""
        assert self.stdout is not None
        fd = self.stdout.fileno()
        chunks: list[bytes] = []
        end = time.monotonic() + timeout
        while True:
            left = end - time.monotonic()
            ready = select.select([fd], [], [], max(left, 0.0))[0] if left > 0 else []
            if not ready:
                raise subprocess.TimeoutExpired("stlctl drawing process", timeout)
            data = os.read(fd, 1 << 16)
            if not data:
                break
            chunks.append(data)
        self.wait()
        return b"".join(chunks), None


def _send(fd: int, data: bytes, timeout: float) -> None:
    """Write ``data`` to the pipe ``fd`` within ``timeout`` seconds (``TimeoutError`` when
    the reader does not take it: a stuck drawing process must not hang the caller)."""
    os.set_blocking(fd, False)
    view = memoryview(data)
    end = time.monotonic() + timeout
    while view:
        left = end - time.monotonic()
        if left <= 0 or not select.select([], [fd], [], left)[1]:
            raise TimeoutError(f"the drawing process took no input for {timeout:g} s")
        try:
            view = view[os.write(fd, view) :]
        except BlockingIOError:
            continue


def _close_fds_but(*keep: int) -> None:
    """Close every descriptor above 2 but ``keep`` (those open are listed in /proc, so a
    large descriptor limit costs nothing)."""
    try:
        fds = [int(name) for name in os.listdir("/proc/self/fd")]
    except (OSError, ValueError):
        fds = list(range(3, 65536))
    for fd in fds:
        if fd > 2 and fd not in keep:
            with contextlib.suppress(OSError):
                os.close(fd)


def _child_main(fd_in: int, fd_out: int) -> None:  # pragma: no cover - runs in the fork
    """The forked drawing process: its standard streams on /dev/null, :func:`_serve` on the
    pipes, and out with :func:`os._exit` (the parent's atexit handlers and buffers are not
    its own)."""
    code = 1
    try:
        null = os.open(os.devnull, os.O_RDWR)
        for std in (0, 1, 2):
            os.dup2(null, std)
        # no other descriptor of the parent stays open here: a pipe end of another drawing
        # process (or of anything else) held by this one would keep that one from its EOF
        _close_fds_but(fd_in, fd_out)
        with os.fdopen(fd_in, "rb") as fin, os.fdopen(fd_out, "wb") as fout:
            _serve(fin, fout)
        code = 0
    except KeyboardInterrupt:
        code = 130
    except BaseException:
        code = 1
    finally:
        os._exit(code)


_EARLY: Painter | None = None


def _close_early() -> None:
    global _EARLY
    if _EARLY is not None:
        _EARLY.close()
        _EARLY = None


_WARM_MODULES = (
    "matplotlib.backends.backend_agg",
    "matplotlib.collections",
    "matplotlib.colorbar",
    "matplotlib.figure",
    "matplotlib.legend",
    "matplotlib.patches",
    "matplotlib.quiver",
    "PIL.PngImagePlugin",
    "stlctl.check",  # the robustness figure's monitor
    "stlctl.stl.robustness",
)
"""What the figures import on first use (~0.3 s): imported by :func:`_warm_up` before the
second drawer forks, so that it is paid once, while the solve runs."""


def _warm_up() -> None:
    """Import what drawing needs and load the fonts before the work arrives."""
    import importlib

    for name in _WARM_MODULES:
        importlib.import_module(name)
    from PIL import Image

    Image.preinit()  # the image plugins Pillow loads on its first save
    from matplotlib.font_manager import FontProperties, findfont, get_font

    for weight in ("normal", "bold"):  # bold: the region names
        get_font(findfont(FontProperties(weight=weight)))


def _keep_drawing_style() -> None:
    """:func:`drawing_style` for good: the drawing process draws only stlctl's figures."""
    import matplotlib

    with drawing_style():
        style = {k: matplotlib.rcParams[k] for k in _DEFAULT_COLOUR_KEYS}
    matplotlib.rcParams.update(style)


_WEIGHT = {"plan": 2.0, "trajectory": 2.0}  # map figures cost about twice the others


def _split(jobs: list[FigureJob]) -> tuple[list[FigureJob], list[FigureJob]]:
    """Two groups of about equal drawing cost (greedy, heaviest first)."""
    a: list[FigureJob] = []
    b: list[FigureJob] = []
    wa = wb = 0.0
    for job in sorted(jobs, key=lambda j: -_WEIGHT.get(j.stem, 1.0)):
        w = _WEIGHT.get(job.stem, 1.0)
        if wa <= wb:
            a.append(job)
            wa += w
        else:
            b.append(job)
            wb += w
    return a, b


def _draw_jobs(jobs: list[FigureJob], folder: Path, options: FigureOptions) -> dict[str, Any]:
    done: dict[str, Any] = {}
    for job in jobs:
        try:
            render(job, folder, options)
            done[job.stem] = None
        except Exception as exc:  # reported; the parent draws this one itself
            done[job.stem] = f"{type(exc).__name__}: {exc}"
    return done


def _draw_split(jobs: list[FigureJob], folder: Path, options: FigureOptions) -> dict[str, Any]:
    """Draw ``jobs`` here and in a forked second drawer (:func:`_split`); the second drawer
    is reaped whatever happens here (a Ctrl-C included), so none is left behind."""
    if not hasattr(os, "fork") or len(jobs) < 2:
        return _draw_jobs(jobs, folder, options)
    mine, theirs = _split(jobs)
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the second drawer: its outcome goes back by the pipe
        os.close(r)
        code = 0
        try:
            with os.fdopen(w, "wb") as fh:
                pickle.dump(_draw_jobs(theirs, folder, options), fh)
        except BaseException:
            code = 1
        os._exit(code)
    os.close(w)
    reaped = False
    try:
        done = _draw_jobs(mine, folder, options)
        with os.fdopen(r, "rb") as fh:
            raw = fh.read()
        os.waitpid(pid, 0)
        reaped = True
    finally:
        if not reaped:  # (a second Ctrl-C must not cut this short)
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
    try:
        done.update(pickle.loads(raw))
    except (pickle.UnpicklingError, EOFError):
        done.update({j.stem: "the second drawing process failed" for j in theirs})
    return done


def _serve(stdin: BinaryIO | None = None, stdout: BinaryIO | None = None) -> None:
    """The drawing process of :class:`Painter`: warm up, read one pickled
    ``(folder, jobs, options)`` from ``stdin``, draw, write the pickled outcome per figure
    to ``stdout`` (default: the process's own)."""
    fin = stdin if stdin is not None else sys.stdin.buffer
    fout = stdout if stdout is not None else sys.stdout.buffer
    try:
        _warm_up()
        _keep_drawing_style()
        data = fin.read()
        if not data:
            return
        folder_s, jobs, options = pickle.loads(data)
        done = _draw_split(jobs, Path(folder_s), options)
        fout.write(pickle.dumps(done))
        fout.flush()
    except KeyboardInterrupt:
        os._exit(130)
