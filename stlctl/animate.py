"""An animation of a solved mission: the robot moving over the map (design §4 outputs).

Reads a ``solve`` output folder (``trajectory.json`` with its embedded mission; ``plan.json``
for the planned waypoints Γ when present) and draws, frame by frame, the robot's footprint
disc and heading, its trail, a clock, and the regions: dim while no sub-task names them,
lit while a sub-task naming them is active (inside its ATI, §2.2) and not yet satisfied,
green once every sub-task naming them is satisfied.  A sub-task counts as satisfied from
the first step at which the trajectory so far settles it (:func:`satisfied_at`).

Frames are drawn with blitting: the static map is rendered once, each frame restores it and
draws only the moving artists.  GIF through Pillow; MP4 through ``ffmpeg`` when it is on the
PATH.  Time runs at ``speed`` x real time, sampled at ``fps``: frames skip steps.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from stlctl.errors import StlctlError
from stlctl.mission import Mission

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

FORMATS = ("gif", "mp4")
MAX_FRAMES = 20_000
_LIT_ALPHA, _DIM_ALPHA, _DONE_ALPHA = 0.5, 0.12, 0.45
_DONE_COLOUR = "#2ca02c"


class AnimationError(StlctlError):
    """A bad animate request: no trajectory in the folder, an unknown format, no ffmpeg."""


@dataclass(frozen=True)
class Track:
    """What the animation shows: the mission, ``t`` ``(N,)``, ``states`` ``(N, 3)``, the
    planned positions Γ ``(M, 2)`` (or None) and one :class:`TaskState` per sub-task."""

    mission: Mission
    t: np.ndarray
    states: np.ndarray
    planned: np.ndarray | None
    tasks: tuple[TaskState, ...]


@dataclass(frozen=True)
class TaskState:
    """A sub-task of eq. (4c) for the animation: its text, the regions it names, its ATI
    ``[start, end]`` in steps, and the step from which it is satisfied (None: never)."""

    text: str
    regions: frozenset[str]
    start: int
    end: int
    done: int | None


def _atoms(f: Any) -> set[str]:
    from stlctl.stl.ast import Atom

    if isinstance(f, Atom):
        return {f.name}
    out: set[str] = set()
    for c in getattr(f, "children", ()) or ():
        out |= _atoms(c)
    for attr in ("child", "left", "right"):
        sub = getattr(f, attr, None)
        if sub is not None:
            out |= _atoms(sub)
    return out


def satisfied_at(sub: Any, rho_phi: np.ndarray) -> int | None:
    """The first step at which the trajectory settles sub-task ``sub`` (a
    :class:`stlctl.stl.fragment.SubTask`, times in steps), from its state formula's
    robustness ``rho_phi`` at every step; None if it does not.

    ``F[a,b] φ``: the first k in [a, b] with φ; ``G[a,b] φ``: b, if φ holds on all of
    [a, b]; ``F[a,b] G[c,d] φ``: k + d for the first k in [a, b] with φ on [k+c, k+d];
    ``G[a,b] F[c,d] φ``: b + d, if every k in [a, b] sees φ within [k+c, k+d];
    ``φ1 U[c,d] φ2``: the first k in [c, d] with φ2.
    """
    from stlctl.stl.fragment import Kind
    from stlctl.stl.robustness import sliding_max, sliding_min

    n = len(rho_phi)
    a, b = sub.I
    ok = rho_phi >= 0
    if sub.kind == Kind.F:
        ks = np.flatnonzero(ok[a : min(b, n - 1) + 1])
        return int(a + ks[0]) if len(ks) else None
    if sub.kind == Kind.G:
        return b if b < n and bool(ok[a : b + 1].all()) else None
    c, d = sub.I2
    if sub.kind == Kind.U:  # φ2 first met in the until window (φ1 is the planner's business)
        ks = np.flatnonzero(ok[c : min(d, n - 1) + 1])
        return int(c + ks[0]) if len(ks) else None
    if sub.kind == Kind.FG:
        held = sliding_min(rho_phi, c, d) >= 0
        ks = np.flatnonzero(held[a : min(b, n - 1) + 1])
        k = int(a + ks[0]) + d if len(ks) else None
        return k if k is not None and k < n else None
    seen = sliding_max(rho_phi, c, d) >= 0  # G F
    return b + d if b + d < n and bool(seen[a : b + 1].all()) else None


def _planned_subtasks(mission: Mission) -> list[Any]:
    """The sub-tasks ``solve`` plans first: the spec's own, or its first strengthening's."""
    from stlctl.errors import FragmentError
    from stlctl.stl.schedule import Unschedulable
    from stlctl.stl.strengthen import strengthenings

    try:
        return list(next(iter(strengthenings(mission.formula, mission.tau))).subtasks)
    except (FragmentError, Unschedulable, StopIteration):
        return []


def task_states(mission: Mission, states: np.ndarray) -> tuple[TaskState, ...]:
    """The sub-tasks of ``mission`` (the planning fragment, eq. 4) with their ATIs and the
    steps at which ``states`` satisfies them."""
    from stlctl.stl.robustness import atom_signals_from_regions, robustness_signal

    atom = atom_signals_from_regions(mission.regions, np.asarray(states)[:, :2])
    n = len(states)
    out = []
    for sub in _planned_subtasks(mission):
        rho = robustness_signal(sub.phi, atom, n, mission.tau)
        lo, hi = sub.ati
        out.append(
            TaskState(
                text=str(sub),
                regions=frozenset(_atoms(sub.phi)),
                start=int(lo),
                end=int(hi),
                done=satisfied_at(sub, rho),
            )
        )
    return tuple(out)


def load_track(folder: Path | str) -> Track:
    """Read a ``solve`` output folder into a :class:`Track` (named errors when it is not one)."""
    from stlctl.check import load_trajectory

    folder = Path(folder)
    if not folder.is_dir():
        raise AnimationError(f"{folder}: not a folder; expected the output folder of stlctl solve")
    traj = folder / "trajectory.json"
    if not traj.is_file():
        hint = (
            " (the run did not solve: only rejected-trajectory.json is there)"
            if (folder / "rejected-trajectory.json").is_file()
            else ""
        )
        raise AnimationError(
            f"{folder}: no trajectory.json{hint}; run 'stlctl solve MISSION -o {folder}' first"
        )
    mission, t, states, _ = load_trajectory(traj)
    if states.shape[1] < 3:
        states = np.c_[states, np.zeros(len(states))]
    planned = None
    plan = folder / "plan.json"
    if plan.is_file():
        try:
            wp = np.asarray(json.loads(plan.read_text()).get("waypoints", []), dtype=float)
            if wp.ndim == 2 and wp.shape[1] == 3:
                planned = wp[:, 1:3]
        except (OSError, ValueError, TypeError):
            planned = None  # the plan is decoration; the trajectory is what is shown
    return Track(mission, t, states, planned, task_states(mission, states))


def frame_steps(t: np.ndarray, fps: float, speed: float) -> np.ndarray:
    """The trajectory step shown by each frame: time runs ``speed`` x real, ``fps`` frames a
    second; the last frame shows the last step."""
    if fps <= 0 or speed <= 0:
        raise AnimationError(f"fps and speed must be positive, got fps={fps:g}, speed={speed:g}")
    duration = float(t[-1] - t[0])
    n = max(1, math.floor(duration / speed * fps) + 1)
    if n > MAX_FRAMES:
        raise AnimationError(
            f"{n} frames at fps={fps:g}, speed={speed:g}: at most {MAX_FRAMES}; "
            "lower --fps or raise --speed"
        )
    times = t[0] + np.arange(n) * speed / fps
    ks = np.clip(np.searchsorted(t, times - 1e-9), 0, len(t) - 1)
    if ks[-1] != len(t) - 1:
        ks = np.append(ks, len(t) - 1)
    return ks


class Animator:
    """The figure and its moving artists; :meth:`frames` yields RGB arrays (H, W, 3)."""

    def __init__(self, track: Track, *, width: int = 640, dpi: int = 100) -> None:
        self.track = track
        self.fig, self.ax, ext = _frame(track.mission, width, dpi)
        self.canvas = self.fig.canvas
        self.colours, self.regions = _draw_static(self.ax, track)
        W, H = self.fig.get_size_inches()
        m = track.mission
        self.fig.text(
            0.1 / W, 1 - 0.12 / H, m.name, ha="left", va="top", fontsize=11, fontweight="bold"
        )
        self.fig.text(
            1 - 0.1 / W,
            1 - 0.14 / H,
            "lit: sub-task active   green: satisfied",
            ha="right",
            va="top",
            fontsize=7,
            color="0.35",
        )
        self._add_moving(max(float(m.robot.radius), 0.018 * ext), dpi)
        self._segs = np.stack([track.states[:-1, :2], track.states[1:, :2]], axis=1)
        self._mid_t = 0.5 * (track.t[:-1] + track.t[1:])
        self._background: Any = None
        self._bg_state: tuple[Any, ...] = ()
        self._bg_k = 0

    def _add_moving(self, radius: float, dpi: int) -> None:
        """The moving artists: the trail, the robot disc, its heading, the clock."""
        from matplotlib.collections import LineCollection
        from matplotlib.font_manager import FontProperties, findfont
        from matplotlib.patches import Circle
        from PIL import ImageFont

        from stlctl import plot

        track, ax = self.track, self.ax
        W, H = self.fig.get_size_inches()
        self.trail = LineCollection([], cmap=plot.CMAP, linewidths=2.0, zorder=4)
        self.trail.set_capstyle("round")
        self.trail.set_clim(float(track.t[0]), float(max(track.t[-1], track.t[0] + 1e-9)))
        ax.add_collection(self.trail)
        self.radius = radius
        self.robot = Circle(
            (0, 0),
            radius,
            facecolor="#ffdd57",
            edgecolor="black",
            linewidth=1.0,
            zorder=7,
            animated=True,
        )
        ax.add_patch(self.robot)
        (self.heading,) = ax.plot(
            [], [], color="black", linewidth=1.6, zorder=8, solid_capstyle="round", animated=True
        )
        # the clock is drawn by Pillow on each frame: ~50x cheaper than a matplotlib text
        self.clock_font = ImageFont.truetype(findfont(FontProperties()), size=round(9 * dpi / 72))
        self.clock_xy = (round(0.1 * dpi), round(0.335 * dpi))
        self.count = self.fig.text(
            1.2 / W, 1 - 0.34 / H, "", ha="left", va="top", fontsize=9, color="0.2"
        )

    def _region_style(self, name: str, k: int) -> tuple[str, float, float]:
        """(face colour, alpha, edge width) of a region at step k."""
        named = [s for s in self.track.tasks if name in s.regions]
        active = [s for s in named if s.start <= k <= s.end and (s.done is None or k < s.done)]
        if active:
            return self.colours[name], _LIT_ALPHA, 2.4
        if named and all(s.done is not None and s.done <= k for s in named):
            return _DONE_COLOUR, _DONE_ALPHA, 1.6
        return self.colours[name], _DIM_ALPHA, 0.8

    def _state(self, k: int) -> tuple[Any, ...]:
        """Everything drawn in the background that changes with k, except the trail."""
        done = sum(s.done is not None and s.done <= k for s in self.track.tasks)
        return (done, *(self._region_style(name, k) for name in self.regions))

    def draw(self, k: int) -> np.ndarray:
        """The frame at step k as an RGB array.

        The background (map, regions in their current state, the trail so far) is kept as a
        bitmap: a frame adds the trail's new segments to it and draws the robot and the
        clock on top; only when a region changes state is it drawn again in full.
        """
        from matplotlib.collections import LineCollection

        tr = self.track
        canvas = self.canvas
        state = self._state(k)
        if self._background is None or state != self._bg_state or k < self._bg_k:
            for name, patch in self.regions.items():
                face, alpha, lw = self._region_style(name, k)
                patch.set_facecolor(face)
                patch.set_alpha(alpha)
                patch.set_linewidth(lw)
                patch.set_animated(False)
            self.trail.set_segments(self._segs[:k])
            self.trail.set_array(self._mid_t[:k])
            self.trail.set_animated(False)
            self.count.set_text(f"sub-tasks satisfied {state[0]}/{len(tr.tasks)}")
            canvas.draw()
            self._bg_state, self._bg_k = state, k
        else:
            canvas.restore_region(self._background)
            if k > self._bg_k:
                new = LineCollection(
                    self._segs[self._bg_k : k], cmap=self.trail.get_cmap(), linewidths=2.0
                )
                new.set_array(self._mid_t[self._bg_k : k])
                new.set_clim(*self.trail.get_clim())
                new.set_capstyle("round")
                new.set_transform(self.ax.transData)
                new.set_clip_box(self.ax.bbox)
                new.figure = self.fig
                self.ax.draw_artist(new)
                self._bg_k = k
        self._background = canvas.copy_from_bbox(self.fig.bbox)
        x, y, th = (float(v) for v in tr.states[k, :3])
        self.robot.center = (x, y)
        self.ax.draw_artist(self.robot)
        L = 2.2 * self.radius
        self.heading.set_data([x, x + L * math.cos(th)], [y, y + L * math.sin(th)])
        self.ax.draw_artist(self.heading)
        from PIL import Image, ImageDraw

        img = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3])
        ImageDraw.Draw(img).text(
            self.clock_xy, f"t = {tr.t[k]:.1f} s", fill=(0, 0, 0), font=self.clock_font
        )
        return np.asarray(img)

    def frames(self, ks: np.ndarray) -> Iterator[np.ndarray]:
        for k in ks:
            yield self.draw(int(k))


def _frame(m: Mission, width: int, dpi: int) -> tuple[Figure, Any, float]:
    """The animation's figure (even pixel sizes, for yuv420p video) on its Agg canvas, its
    map axes over the workspace, and the workspace's extent."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    xmin, ymin, xmax, ymax = m.workspace.geom.bounds
    ext = max(xmax - xmin, ymax - ymin, 1e-9)
    pad = 0.02 * ext
    aspect = (ymax - ymin + 2 * pad) / max(xmax - xmin + 2 * pad, 1e-9)
    map_w = width / dpi - 0.2
    map_h = map_w * aspect
    top, bottom = 0.45, 0.12
    h_px = round((map_h + top + bottom) * dpi)
    h_px += h_px % 2
    width += width % 2
    fig = Figure(figsize=(width / dpi, h_px / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    W, H = width / dpi, h_px / dpi
    ax = fig.add_axes((0.1 / W, bottom / H, map_w / W, map_h / H))
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal", adjustable="box")
    ax.set_axis_off()
    return fig, ax, ext


def _draw_static(ax: Any, track: Track) -> tuple[dict[str, str], dict[str, Any]]:
    """Workspace, obstacles, regions with their names, the planned path Γ; returns the
    region colours and the region patches (restyled as sub-tasks start and finish)."""
    from stlctl import plot

    m = track.mission
    ws = plot._shape_patch(m.workspace, facecolor="white", edgecolor="black", linewidth=1.2)
    if ws is not None:
        ax.add_patch(ws)
    for shape in m.obstacles:
        p = plot._shape_patch(shape, facecolor="0.55", edgecolor="0.25", linewidth=0.7)
        if p is not None:
            ax.add_patch(p)
    colours = plot._region_colours(m)
    regions: dict[str, Any] = {}
    for name, shape in m.regions.items():
        p = plot._shape_patch(
            shape, facecolor=colours[name], edgecolor=colours[name], alpha=_DIM_ALPHA
        )
        if p is not None:
            ax.add_patch(p)
            regions[name] = p
        c = shape.geom.representative_point()
        ax.text(
            c.x,
            c.y,
            name,
            ha="center",
            va="center",
            fontsize=8,
            fontweight="bold",
            color=colours[name],
            zorder=6,
        )
    if track.planned is not None and len(track.planned) > 1:
        ax.plot(*track.planned.T, color="0.6", linewidth=0.8, linestyle=":", zorder=2)
    return colours, regions


def palette_image(anim: Animator, ks: np.ndarray, samples: int = 6) -> Any:
    """A Pillow palette image for the whole animation: quantised from a few frames spread
    over it (regions dim, lit and green) and a strip of the trail's colour map, so colours
    that appear late are not mapped to the first frame's."""
    from matplotlib import colormaps
    from PIL import Image

    from stlctl import plot

    picks = np.unique(ks[np.linspace(0, len(ks) - 1, min(samples, len(ks))).round().astype(int)])
    rows = [anim.draw(int(k)) for k in picks]
    w = rows[0].shape[1]
    strip = (colormaps[plot.CMAP](np.linspace(0, 1, w))[:, :3] * 255).astype(np.uint8)
    rows.append(np.repeat(strip[None, :, :], 24, axis=0))
    return Image.fromarray(np.vstack(rows)).quantize(colors=192, method=Image.Quantize.MEDIANCUT)


def _write_gif(frames: Iterator[np.ndarray], path: Path, fps: float, palette: Any) -> int:
    from PIL import Image

    images = [
        Image.fromarray(rgb).quantize(palette=palette, dither=Image.Dither.NONE) for rgb in frames
    ]
    if not images:
        raise AnimationError("no frames to write")
    images[0].save(
        path,
        format="GIF",
        save_all=True,
        append_images=images[1:],
        duration=max(20, round(1000.0 / fps)),
        loop=0,
        optimize=False,
        disposal=1,
    )
    return len(images)


def _write_mp4(frames: Iterator[np.ndarray], path: Path, fps: float, ffmpeg: str) -> int:
    first = next(frames, None)
    if first is None:
        raise AnimationError("no frames to write")
    h, w = first.shape[:2]
    cmd = [
        ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
        "-s", f"{w}x{h}", "-r", f"{fps:g}", "-i", "-", "-an", "-vcodec", "libx264",
        "-pix_fmt", "yuv420p", "-f", "mp4", str(path),
    ]  # fmt: skip
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    n = 0
    try:
        assert proc.stdin is not None
        for rgb in (first, *frames):
            proc.stdin.write(np.ascontiguousarray(rgb, dtype=np.uint8).tobytes())
            n += 1
        proc.stdin.close()
        err = proc.stderr.read() if proc.stderr is not None else b""
        code = proc.wait()
    except BrokenPipeError:
        err = proc.stderr.read() if proc.stderr is not None else b""
        code = proc.wait()
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    finally:
        if proc.stderr is not None:
            proc.stderr.close()
    if code != 0:
        msg = err.decode(errors="replace").strip().splitlines()
        raise AnimationError(
            f"ffmpeg failed writing {path} (exit {code})" + (f": {msg[-1]}" if msg else "")
        )
    return n


def output_format(path: Path) -> str:
    """``gif`` or ``mp4`` from the file name (an :class:`AnimationError` otherwise)."""
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise AnimationError(
            f"{path}: cannot tell the animation format from '{path.suffix or '(no suffix)'}'; "
            "expected a file name ending in .gif or .mp4"
        )
    return fmt


def animate(
    folder: Path | str,
    out: Path | str | None = None,
    *,
    fps: float = 10.0,
    speed: float = 1.0,
    width: int = 640,
) -> tuple[Path, int]:
    """Render the animation of a ``solve`` output folder to ``out`` (default
    ``folder/animation.gif``); returns the file and the number of frames."""
    folder = Path(folder)
    path = Path(out) if out is not None else folder / "animation.gif"
    fmt = output_format(path)
    ffmpeg = None
    if fmt == "mp4":
        ffmpeg = shutil.which("ffmpeg")
        if ffmpeg is None:
            raise AnimationError(
                f"{path}: writing MP4 needs ffmpeg, which is not on the PATH; install it "
                "(apt install ffmpeg) or write a GIF (-o animation.gif)"
            )
    if not 64 <= width <= 4096:
        raise AnimationError(f"width {width}: expected 64 .. 4096 pixels")
    track = load_track(folder)
    ks = frame_steps(track.t, fps, speed)
    if not path.parent.is_dir():
        raise AnimationError(f"{path}: the folder {path.parent} does not exist")
    anim = Animator(track, width=width)
    tmp = path.with_name(f".{path.name}.partial")
    try:
        if fmt == "gif":
            n = _write_gif(anim.frames(ks), tmp, fps, palette_image(anim, ks))
        else:
            assert ffmpeg is not None
            n = _write_mp4(anim.frames(ks), tmp, fps, ffmpeg)
        tmp.replace(path)
    except OSError as exc:
        raise AnimationError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        tmp.unlink(missing_ok=True)
    return path, n


__all__ = [
    "AnimationError",
    "Animator",
    "TaskState",
    "Track",
    "animate",
    "frame_steps",
    "load_track",
    "output_format",
    "satisfied_at",
    "task_states",
]
