"""Frames into a video file: ``.mp4``, ``.m4v``, ``.mov`` or ``.mkv`` through the ffmpeg
binary of the imageio-ffmpeg wheel, ``.gif`` through Pillow."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, List, Optional, Tuple

import numpy as np

from .._gait import OutputError
from .backend import RenderParameterError, ffmpeg, require_pillow

if TYPE_CHECKING:
    from PIL import Image

#: Video suffixes written through ffmpeg; ``.gif`` is written by Pillow.
FFMPEG_SUFFIXES = (".mp4", ".m4v", ".mov", ".mkv")
SUFFIXES = FFMPEG_SUFFIXES + (".gif",)


def video_format(path: Path) -> str:
    """The suffix of ``path`` in lower case, or a :class:`RenderParameterError` when it is
    not one of :data:`SUFFIXES`."""
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise RenderParameterError(
            f"output {path}: suffix {path.suffix!r} is not a video format written here; "
            f"use one of {', '.join(SUFFIXES)}")
    return suffix


def check_encoder(path: Path) -> None:
    """Raises before anything is rendered when a package that writes ``path`` is missing:
    Pillow (it also draws the captions) and, for a video, imageio-ffmpeg."""
    require_pillow()
    if video_format(path) in FFMPEG_SUFFIXES:
        ffmpeg()


class Writer:
    """Frames (H, W, 3) uint8 of ``size`` (width, height) into ``path`` at ``fps``."""

    def __init__(self, path: Path, fps: float, size: Tuple[int, int]) -> None:
        self.path, self.fps, self.size = path, fps, size
        self.suffix = video_format(path)
        #: frames appended so far
        self.frames = 0
        self._gif: List[Image.Image] = []
        # imageio-ffmpeg's generator: sent frames go to the ffmpeg process
        self._gen: Optional[Any] = None
        if self.suffix == ".gif":
            require_pillow()
        else:
            self._gen = ffmpeg().write_frames(str(path), size, fps=fps, quality=7,
                                              macro_block_size=2, ffmpeg_log_level="error")
            self._gen.send(None)

    def append(self, frame: np.ndarray) -> None:
        if self._gen is None:
            from PIL import Image

            # one adaptive palette per frame (the floor, robot and markers need few colours)
            image = Image.fromarray(frame)
            self._gif.append(image.quantize(colors=96, method=Image.Quantize.FASTOCTREE,
                                            dither=Image.Dither.NONE))
        else:
            try:
                self._gen.send(np.ascontiguousarray(frame))
            except OSError as exc:  # ffmpeg exited: the file cannot be written
                raise OutputError(f"cannot write {self.path}: ffmpeg stopped ({exc})") from exc
        self.frames += 1

    def close(self) -> None:
        try:
            if self._gen is not None:
                self._gen.close()
            elif self._gif:
                # GIF delays are in 1/100 s: fps values that divide 100 play at their speed
                delay = max(2, int(round(100.0 / self.fps))) * 10
                self._gif[0].save(self.path, save_all=True, append_images=self._gif[1:],
                                  duration=delay, loop=0, optimize=False, disposal=1)
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc}") from exc
