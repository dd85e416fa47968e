"""An animation of a run: both strips (or the strip's deflection, :mod:`.wall_view`), the drop
between them (every drop of a train, and a note when drops merge or leave), the support's
clamps (:mod:`~bendoframe.results.plots.supports`) and, on top of every frame, nu, V_hat and the clock.

Frames are evenly spaced in time over the whole run (``fps * duration`` of them, the
first at t = 0 and the last at the run's end), each drawn by :func:`.run_figure.draw_channel`
from :meth:`Result.wall`. A GIF is written by pillow (matplotlib's own dependency); an MP4
by the ffmpeg binary that the imageio-ffmpeg package ships (the ``video`` extra).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from bendoframe.extras import needs
from bendoframe.results import drop_paths
from bendoframe.results.atomic_file import replacing
from bendoframe.results.plots.run_figure import draw_channel
from bendoframe.results.plots.supports import draw_supports, x_limits
from bendoframe.results.plots.titles import frame_title
from bendoframe.results.plots.train_marks import EVENT_COLOUR, event_note, is_train
from bendoframe.results.plots.units import axes_for
from bendoframe.results.plots.wall_view import wall_view
from bendoframe.results.result import Result

with needs("bendoframe.results.plots", "plots"):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

FORMATS = (".gif", ".mp4")
#: Frames of 800 x 320 pixels: even sides, as H.264 in yuv420p needs.
SIZE_IN, DPI = (8.0, 3.2), 100
#: A train's merge or departure is noted for this many frames after it (a second at 10 fps).
NOTE_FRAMES = 10


def frame_times(result: Result, fps: float, duration: float) -> np.ndarray:
    """The times of ``round(fps * duration)`` frames (at least two) evenly spaced over the run."""
    count = max(2, round(fps * duration))
    return np.linspace(float(result.t[0]), float(result.t[-1]), count)


def frame_figure(result: Result, window: float, walls: str = "auto") -> tuple[Figure, Callable[[float], None]]:
    """The animation's figure and the function that redraws it as the frame at a time t: the
    strips as ``walls`` asks (:mod:`.wall_view`) with the support's marks, titled with nu, V_hat
    and t. A train's merges and departures are noted for ``window`` (model time) after them."""
    units = axes_for(result)
    view = wall_view(result, units, walls)
    events = drop_paths.events(result) if is_train(result) else []
    fig = Figure(figsize=SIZE_IN, dpi=DPI)
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.16, top=0.88)
    ax = fig.add_subplot()
    ax.set(xlim=x_limits(result, units), ylim=view.limits, xlabel=units.length_label, ylabel=view.label)
    draw_supports(ax, result, units, view)
    title = ax.set_title("", fontsize=11)
    note = ax.text(0.98, 0.92, "", transform=ax.transAxes, fontsize=10, ha="right", va="top", color=EVENT_COLOUR)
    kept = len(ax.lines), len(ax.collections)  # the supports' marks stay; the rest is the frame's

    def show(t: float) -> None:
        for artist in ax.lines[kept[0]:] + ax.collections[kept[1]:]:
            artist.remove()
        draw_channel(ax, result.wall(t), units, view)
        title.set_text(frame_title(result, units, t))
        note.set_text(event_note(events, t, window, units))

    return fig, show


def frames(result: Result, times: np.ndarray, walls: str = "auto"):
    """Each frame as an (height, width, 3) uint8 array: one figure (:func:`frame_figure`)
    redrawn at each time. A train's merges and departures are noted in the frames that follow
    them, for :data:`NOTE_FRAMES` frames."""
    window = NOTE_FRAMES * (times[-1] - times[0]) / max(times.size - 1, 1)
    fig, show = frame_figure(result, window, walls)
    canvas = FigureCanvasAgg(fig)
    for t in times:
        show(float(t))
        canvas.draw()
        yield np.asarray(canvas.buffer_rgba())[:, :, :3].copy()


def animate(result: Result, path: str | Path, fps: float = 10.0, duration: float = 5.0,
            walls: str = "auto") -> Path:
    """Write the animation of ``result`` to ``path`` (``.gif`` or ``.mp4``); returns the path.

    The file is written next to ``path`` under a temporary name and renamed into place with
    the mode a plain ``open`` gives (:func:`~bendoframe.results.atomic_file.replacing`), so a
    reader never sees a half-written animation.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise ValueError(f"{path}: an animation is .gif or .mp4 (by suffix)")
    if not fps > 0 or not duration > 0:
        raise ValueError(f"--fps and --duration must be > 0 (got {fps:g}, {duration:g})")
    if result.profile_t.size == 0:
        raise ValueError("this run kept no wall profiles (run.profiles = 0): nothing to animate")
    writer = _write_mp4 if suffix == ".mp4" else _write_gif
    if suffix == ".mp4":
        _ffmpeg()  # fail before drawing a frame
    times = frame_times(result, fps, duration)
    with replacing(path) as tmp:
        writer(frames(result, times, walls), tmp, fps)
    return path


def _write_gif(images, path: Path, fps: float) -> None:
    with needs("a GIF animation", "plots"):
        from PIL import Image

    pictures = [Image.fromarray(a) for a in images]
    # GIF delays are whole hundredths of a second: a frame shows for round(100 / fps) of them
    delay_ms = 10 * round(100.0 / fps)
    pictures[0].save(path, format="GIF", save_all=True, append_images=pictures[1:],
                     duration=delay_ms, loop=0)


def _ffmpeg():
    with needs("an MP4 animation", "video", instead="or write a .gif"):
        import imageio_ffmpeg
    return imageio_ffmpeg


def _write_mp4(images, path: Path, fps: float) -> None:
    writer = None
    for image in images:
        if writer is None:
            height, width = image.shape[:2]
            writer = _ffmpeg().write_frames(str(path), (width, height), fps=fps, codec="libx264",
                                            pix_fmt_out="yuv420p", macro_block_size=2,
                                            output_params=["-f", "mp4"])
            writer.send(None)
        writer.send(np.ascontiguousarray(image))
    writer.close()
