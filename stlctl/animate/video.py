"""Writing the frames: GIF through Pillow, MP4 through ``ffmpeg`` when it is on the PATH, and
:func:`animate`, the whole ``stlctl animate`` command."""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from stlctl.animate.frames import Animator
from stlctl.animate.track import AnimationError, frame_steps, load_track

FORMATS = ("gif", "mp4")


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
