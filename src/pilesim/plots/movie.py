"""A discharge as a movie: the grains frame by frame, the blocking arch in colour once it forms, the
time and the grains-out counter on every frame.  GIF through Pillow (no ffmpeg needed), MP4 through
ffmpeg where it is installed."""

from __future__ import annotations

import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from ..io import atomic_write  # noqa: E402
from .figures import STYLE  # noqa: E402

MAX_FRAMES = 240  # longer discharges are shown with a stride, so the file stays small


def movie(frames, output: str | Path, fps: int = 12, dpi: int = 90) -> int:
    """Draw ``frames`` (pilesim.export.Frame) into ``output`` (.gif or .mp4); returns the frames drawn."""
    output = Path(output)
    if output.suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)
    elif output.suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise RuntimeError(f"{output}: an MP4 needs ffmpeg, which is not installed; ask for a .gif instead")
        writer = animation.FFMpegWriter(fps=fps)
    else:
        raise ValueError(f"{output}: choose a .gif or an .mp4 file name")
    if not frames:
        raise ValueError("no frames to draw")
    shown = frames[:: max(1, int(np.ceil(len(frames) / MAX_FRAMES)))]
    if shown[-1] is not frames[-1]:
        shown.append(frames[-1])  # always end on the final state
    first = frames[0]
    length, hole = first.length, first.hole_width
    top = max(float(np.max(first.y + 0.5 * first.d)) if first.n else 1.0, 1.0)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 6.4 * (top + 2.5) / (length + 2)))
        ax.set_aspect("equal")
        ax.set_xlim(-length / 2 - 1, length / 2 + 1)
        ax.set_ylim(-1.5, top + 1.0)
        ax.set_yticks([])
        ax.plot([-length / 2, -hole / 2], [0, 0], color="k", lw=1.2)
        ax.plot([hole / 2, length / 2], [0, 0], color="k", lw=1.2)
        drawn = []
        label = ax.text(0.01, 0.98, "", transform=ax.transAxes, va="top", fontsize=8)
        ax.set_title(f"L = {length:g}, w = {hole:g}", fontsize=9)

        def draw(frame):
            while drawn:
                drawn.pop().remove()
            arch = np.isin(frame.ids, frame.arch) if frame.arch is not None else np.zeros(frame.n, bool)
            colours = np.where(arch[:, None], [[0.84, 0.15, 0.16, 1.0]], [[0.55, 0.55, 0.55, 1.0]])
            grains = EllipseCollection(
                frame.d,
                frame.d,
                np.zeros(frame.n),
                units="xy",
                offsets=np.column_stack([frame.x, frame.y]),
                offset_transform=ax.transData,
                facecolors=colours,
                edgecolors="none",
            )
            ax.add_collection(grains)
            drawn.append(grains)
            text = f"t = {frame.time:7.1f}   grains out: {frame.left_through_hole}"
            label.set_text(text + ("   blocking arch" if frame.arch is not None else ""))
            return grains, label

        anim = animation.FuncAnimation(fig, draw, frames=shown, blit=False)
        atomic_write(output, lambda tmp: anim.save(tmp, writer=writer, dpi=dpi), suffix=output.suffix)
        plt.close(fig)
    return len(shown)
