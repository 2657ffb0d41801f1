"""What is drawn over each rendered frame (with Pillow), so that a foot or a leg never hides
it: the reference ZMP (filled yellow dot), the multibody ZMP (blue ring), the measured CoP
(red cross) and the ground reaction forces (red arrows, 1 m per body weight), projected
with the frame's camera; the caption (title, robot, mode, time, support phase), the legend,
the banners of a regeneration and a fall, and the time bar along the bottom."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, List, Tuple, Union

import numpy as np

from .. import sim as _sim
from .backend import require_pillow
from .scene import LEFT, NEW, RIGHT, project
from .shots import Shot, Story

if TYPE_CHECKING:
    from PIL import ImageDraw, ImageFont

    Font = Union[ImageFont.FreeTypeFont, ImageFont.ImageFont]

RGB = Tuple[int, int, int]
ZMP_REF, ZMP_MB, COP = (250, 200, 30), (40, 90, 230), (225, 30, 30)
CONNECTION, FALL = (200, 40, 200), (225, 30, 30)
#: Marker radii on the image, in units of :attr:`Painter.unit`.
MARKER_RADIUS = {"ref": 1.6, "mb": 2.6, "cop": 2.0}
#: How long (video seconds) the banner of a regeneration stays.
CONNECTION_BANNER = 2.0
_INK, _HALO = (20, 20, 20, 255), (255, 255, 255, 200)


def _rgb(rgba: Tuple[float, ...]) -> RGB:
    """An RGBA colour in 0..1 (MuJoCo's) as 0..255 RGB."""
    return (int(255 * rgba[0]), int(255 * rgba[1]), int(255 * rgba[2]))


def _font_px(font: Font) -> float:
    """The font's size in pixels (Pillow's bitmap default font has none: about 11)."""
    return float(getattr(font, "size", 11))


class Painter:
    """Draws the 2D overlays of ``story`` on rendered frames of ``size`` (width, height)."""

    def __init__(self, size: Tuple[int, int], story: Story) -> None:
        require_pillow()
        from PIL import ImageFont

        self.size, self.story = size, story
        px = max(10, int(round(size[1] / 30)))
        self.font: Font
        self.small: Font
        try:
            self.font = ImageFont.load_default(size=px)
            self.small = ImageFont.load_default(size=max(8, int(px * 0.75)))
        except TypeError:  # Pillow < 10.1: a fixed bitmap font
            self.font = self.small = ImageFont.load_default()
        #: px, the length that marker sizes and line widths are multiples of
        self.unit = max(2.0, size[1] / 110)

    def paint(self, image: np.ndarray, shot: Shot, glcam: Any) -> np.ndarray:
        """``image`` with the overlays of ``shot``, seen by ``glcam`` (mjvGLCamera)."""
        from PIL import Image, ImageDraw

        img = Image.fromarray(image)
        dr = ImageDraw.Draw(img, "RGBA")
        u = self.unit
        for origin, force in shot.forces:
            tip = origin + force / self.story.weight  # 1 m per body weight
            (x0, y0), (x1, y1) = project(glcam, np.array([origin, tip]), self.size)
            if np.isfinite([x0, y0, x1, y1]).all():
                self._arrow(dr, (x0, y0), (x1, y1), COP, u)
        for value, kind in ((shot.zmp_reference, "ref"), (shot.zmp_multibody, "mb"), (shot.cop, "cop")):
            if value is None or not np.all(np.isfinite(value)):
                continue
            (x, y), = project(glcam, np.array([[value[0], value[1], 0.0]]), self.size)
            if np.isfinite([x, y]).all():
                self._marker(dr, kind, x, y, MARKER_RADIUS[kind] * u)
        self._caption(dr, shot)
        self._legend(dr)
        self._bar(dr, shot.t)
        return np.asarray(img)

    def _marker(self, dr: ImageDraw.ImageDraw, kind: str, x: float, y: float, r: float) -> None:
        """The marker of ``kind`` ("ref", "mb" or "cop") of radius ``r`` px at (x, y)."""
        wide = max(2, int(self.unit / 1.5))
        box = [x - r, y - r, x + r, y + r]
        if kind == "ref":
            dr.ellipse(box, fill=ZMP_REF + (255,), outline=(0, 0, 0, 255),
                       width=max(1, int(self.unit / 3)))
        elif kind == "mb":
            dr.ellipse(box, outline=ZMP_MB + (255,), width=wide)
        else:
            dr.line([x - r, y - r, x + r, y + r], fill=COP + (255,), width=wide)
            dr.line([x - r, y + r, x + r, y - r], fill=COP + (255,), width=wide)

    @staticmethod
    def _arrow(dr: ImageDraw.ImageDraw, a: Tuple[float, float], b: Tuple[float, float],
               rgb: RGB, u: float) -> None:
        dr.line([a, b], fill=rgb + (230,), width=max(2, int(u / 1.5)))
        ang = math.atan2(b[1] - a[1], b[0] - a[0])
        head = 2.5 * u
        pts = [b] + [(b[0] - head * math.cos(ang + s), b[1] - head * math.sin(ang + s))
                     for s in (0.45, -0.45)]
        dr.polygon(pts, fill=rgb + (230,))

    @staticmethod
    def _text(dr: ImageDraw.ImageDraw, xy: Tuple[float, float], text: str, font: Font) -> None:
        """Dark text with a light halo: legible on the floor, the sky and the robot."""
        dr.text(xy, text, font=font, fill=_INK, stroke_width=2, stroke_fill=_HALO)

    def _caption(self, dr: ImageDraw.ImageDraw, shot: Shot) -> None:
        st, u = self.story, self.unit
        speed = "" if st.speed == 1.0 else f"  ({st.speed:g}x)"
        head = [st.title] if st.title else []
        lines = [("  ·  ".join(head + [st.robot, st.mode]), self.font),
                 (f"t = {shot.t:6.2f} s{speed}   support: {shot.phase}", self.small)]
        y = u
        for text, font in lines:
            self._text(dr, (1.5 * u, y), text, font)
            y += 1.25 * _font_px(font)
        if st.connection is not None and st.connection <= shot.t < st.connection + CONNECTION_BANNER * st.speed:
            self._banner(dr, f"regeneration: the new plan joins at t = {st.connection:.2f} s", CONNECTION)
        if st.fall is not None and shot.t >= st.fall:
            fall = _sim.DEFAULT
            self._banner(dr, f"FALL at t = {st.fall:.2f} s (base below {100 * fall.fall_height_ratio:.0f} % "
                         f"height or tilted > {math.degrees(fall.fall_tilt):.0f} deg)", FALL)

    def _legend(self, dr: ImageDraw.ImageDraw) -> None:
        """The legend in the top right corner: a sample of each marker and its name."""
        st, u = self.story, self.unit
        legend: List[Tuple[str, str]] = [("reference ZMP", "ref"), ("multibody ZMP", "mb")]
        if st.mode != "as planned":
            legend += [("measured CoP", "cop"), ("contact force", "force")]
        legend += [("left / right steps", "feet")]
        if any(f[4] for f in st.footprints):
            legend += [("steps of the regeneration", "new")]
        y, r = u, 1.3 * u
        for text, kind in legend:
            x = self.size[0] - dr.textlength(text, font=self.small) - 5 * u
            cx, cy = x - 2.2 * u, y + 0.5 * _font_px(self.small)
            if kind == "force":
                self._arrow(dr, (cx - 1.8 * r, cy), (cx + 1.5 * r, cy), COP, u * 0.7)
            elif kind == "feet":
                for off, c in ((-1.1 * r, LEFT), (1.1 * r, RIGHT)):
                    dr.rectangle([cx + off - 0.8 * r, cy - r, cx + off + 0.8 * r, cy + r],
                                 fill=_rgb(c) + (255,))
            elif kind == "new":
                dr.rectangle([cx - r, cy - r, cx + r, cy + r], fill=_rgb(NEW) + (255,))
            else:
                self._marker(dr, kind, cx, cy, r)
            self._text(dr, (x, y), text, self.small)
            y += 1.35 * _font_px(self.small)

    def _banner(self, dr: ImageDraw.ImageDraw, text: str, rgb: RGB) -> None:
        w, h = self.size
        u = self.unit
        tw = dr.textlength(text, font=self.font)
        x, y = (w - tw) / 2, h * 0.80
        dr.rectangle([x - u, y - 0.4 * u, x + tw + u, y + _font_px(self.font) + 0.8 * u],
                     fill=rgb + (210,))
        dr.text((x, y), text, font=self.font, fill=(255, 255, 255, 255))

    def _bar(self, dr: ImageDraw.ImageDraw, t: float) -> None:
        """The time bar: ``t`` within the video's span, the connection and a fall marked."""
        st, u = self.story, self.unit
        w, h = self.size
        x0, x1, y = 1.5 * u, w - 1.5 * u, h - 1.8 * u
        span = max(st.t1 - st.t0, 1e-9)

        def x_of(time: float) -> float:
            return x0 + (x1 - x0) * min(max((time - st.t0) / span, 0.0), 1.0)

        dr.rectangle([x0, y - 0.5 * u, x1, y + 0.5 * u], fill=(255, 255, 255, 160), outline=(0, 0, 0, 120))
        dr.rectangle([x0, y - 0.5 * u, x_of(t), y + 0.5 * u], fill=(40, 40, 40, 220))
        for time, rgb in ((st.connection, CONNECTION), (st.fall, FALL)):
            if time is not None:
                dr.rectangle([x_of(time) - 0.4 * u, y - 1.3 * u, x_of(time) + 0.4 * u, y + 1.3 * u],
                             fill=rgb + (255,))
