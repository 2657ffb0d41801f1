"""Videos of walking patterns and of their MuJoCo simulations (issue 22).

:func:`render` plays a pattern kinematically: every frame sets the robot's base pose and
joints to the plan (linear interpolation between samples, the base quaternion normalised)
and draws it with MuJoCo's off-screen renderer. :func:`render_simulation` runs
:func:`gait.sim.simulate` and draws the simulated robot instead. Both draw

* the plan's footprints on the floor (left blue, right green; the steps a regeneration
  placed in orange), the sole size of the robot description,
* the reference ZMP (filled yellow dot), the multibody ZMP (blue ring) and, for a
  simulation, the measured CoP (red cross) and the ground reaction force under each sole
  (red arrows, 1 m per ``force_scale`` times the robot's weight),
* a caption (scenario or title, robot, time, support phase) and a time bar along the bottom
  with the connection of a regeneration (magenta) and a fall (red) marked.

The markers are drawn over the image (projected with the frame's camera), so a foot or a
leg never hides them; the footprints are geometry on the floor.

Output: ``.mp4`` (H.264 through the ffmpeg binary of the ``imageio-ffmpeg`` wheel) or
``.gif`` (Pillow). Rendering needs an OpenGL back end that works without a display:
``MUJOCO_GL=egl`` (Mesa's EGL with the llvmpipe software rasteriser) or ``osmesa``; each is
tried in a subprocess first (a failed back end cannot be retried in the same process) and
:class:`RenderUnavailableError` says which were tried and why each failed. The Debian
packages are listed in ``scripts/system-deps.sh``; the Python ones are the ``render`` extra
(``pip install 'gait[render]'``).
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple

import numpy as np

from . import sim as _sim
from ._gait import GaitError, OutputError, ParameterError

__all__ = [
    "RenderError",
    "RenderUnavailableError",
    "RenderParameterError",
    "render",
    "render_simulation",
    "gl_backend",
    "CAMERAS",
]

#: Camera names: ``follow`` a three-quarter view that tracks the walk (the waist path
#: smoothed over ``FOLLOW_SMOOTHING`` s), ``side`` and ``top`` fixed views that frame the
#: whole walk.
CAMERAS = ("follow", "side", "top")
#: s, half width of the moving average of the waist path that the follow camera aims at
#: (longer than a step, so the camera does not sway with the lateral CoM motion).
FOLLOW_SMOOTHING = 0.8
#: GL back ends tried when MUJOCO_GL is not set, in order.
GL_CANDIDATES = ("egl", "osmesa")
#: Video suffixes written through ffmpeg; ``.gif`` is written by Pillow.
FFMPEG_SUFFIXES = (".mp4", ".m4v", ".mov", ".mkv")
INSTALL_HINT = "pip install 'gait[render]' (imageio-ffmpeg, Pillow, mujoco)"
SYSTEM_HINT = ("install Mesa's EGL or OSMesa: sudo bash scripts/system-deps.sh (Debian: libegl1 "
               "libegl-mesa0 libgl1-mesa-dri libopengl0 libosmesa6)")


class RenderError(GaitError):  # type: ignore[misc,valid-type]
    """Rendering failed: a :class:`gait.GaitError`."""


class RenderUnavailableError(RenderError, ImportError):
    """A package or an OpenGL back end that rendering needs is missing; the message names
    what to install (and, for OpenGL, every ``MUJOCO_GL`` value tried and why it failed)."""


class RenderParameterError(RenderError, ParameterError):  # type: ignore[misc,valid-type]
    """An option of :func:`render` out of range (also a :class:`gait.ParameterError` and a
    ``ValueError``)."""


# --------------------------------------------------------------------------------------------
# Dependencies: GL back end and encoder
# --------------------------------------------------------------------------------------------

# Renders one 8 x 8 frame of a one-geom model; exit status 0 when the back end works.
_PROBE = (
    "import mujoco\n"
    "m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom size=\"1\"/></worldbody></mujoco>')\n"
    "d = mujoco.MjData(m)\n"
    "r = mujoco.Renderer(m, 8, 8)\n"
    "r.update_scene(d)\n"
    "assert r.render().shape == (8, 8, 3)\n"
    "r.close()\n"
)
_backend: Optional[str] = None


def _probe(backend: str) -> Optional[str]:
    """None if MuJoCo renders off screen with ``MUJOCO_GL=backend`` (tried in a fresh Python
    process), else the reason it does not (the last line of its error)."""
    env = dict(os.environ, MUJOCO_GL=backend)
    env.pop("PYOPENGL_PLATFORM", None)
    try:
        run = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                             text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"the probe did not finish: {exc}"
    if run.returncode == 0:
        return None
    lines = [ln.strip() for ln in (run.stderr or run.stdout).splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit status {run.returncode}"


def gl_backend() -> str:
    """The ``MUJOCO_GL`` back end used for rendering (probed once per process).

    The value of ``MUJOCO_GL`` if it is set and works, else the first of
    :data:`GL_CANDIDATES` that works. Raises :class:`RenderUnavailableError` naming every
    value tried and why it failed.
    """
    global _backend
    if _backend is not None:
        return _backend
    import importlib.util

    # not imported here: an invalid MUJOCO_GL makes `import mujoco` itself fail
    if importlib.util.find_spec("mujoco") is None:
        raise RenderUnavailableError(f"rendering needs MuJoCo (not installed): {INSTALL_HINT}")
    user = os.environ.get("MUJOCO_GL", "").strip().lower()
    candidates = ([user] if user else []) + [b for b in GL_CANDIDATES if b != user]
    failures = []
    for backend in candidates:
        reason = _probe(backend)
        if reason is None:
            _activate(backend)
            _backend = backend
            return backend
        failures.append(f"MUJOCO_GL={backend}: {reason}")
    raise RenderUnavailableError(
        "no OpenGL back end renders off screen here; tried " + "; ".join(failures)
        + f". To fix it, {SYSTEM_HINT}, or set MUJOCO_GL to a back end that works on this machine"
    )


def _activate(backend: str) -> None:
    """Makes this process render with ``backend``: through MUJOCO_GL if MuJoCo is not imported
    yet, else by replacing the GL context class its renderer was given at import."""
    if "mujoco" not in sys.modules:
        os.environ["MUJOCO_GL"] = backend
        return
    from mujoco.rendering.classic import gl_context

    if getattr(gl_context, "_MUJOCO_GL", None) == backend:
        return
    try:
        if backend == "egl":
            from mujoco.egl import GLContext
        elif backend == "osmesa":
            from mujoco.osmesa import GLContext
        else:
            from mujoco.glfw import GLContext
    except Exception as exc:  # ImportError, or PyOpenGL set up for another platform
        raise RenderUnavailableError(
            f"MuJoCo was imported with MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r} and cannot "
            f"switch to {backend!r} in this process ({exc}); set MUJOCO_GL={backend} before "
            "starting Python") from exc
    gl_context.GLContext = GLContext
    gl_context._MUJOCO_GL = backend


class _Writer:
    """Frames (H, W, 3) uint8 into a video file: ffmpeg (imageio-ffmpeg) or a GIF (Pillow)."""

    def __init__(self, path: Path, fps: float, size: Tuple[int, int]):
        self.path, self.fps, self.size = path, fps, size
        suffix = path.suffix.lower()
        self.frames = 0
        if suffix == ".gif":
            self._pillow()
            self._gif: List[Any] = []
        elif suffix in FFMPEG_SUFFIXES:
            ffmpeg = _import_imageio_ffmpeg()
            try:
                ffmpeg.get_ffmpeg_exe()
            except RuntimeError as exc:
                raise RenderUnavailableError(f"imageio-ffmpeg has no ffmpeg binary ({exc}): "
                                             f"{INSTALL_HINT}") from exc
            self._gen = ffmpeg.write_frames(str(path), size, fps=fps, quality=7, macro_block_size=2,
                                            ffmpeg_log_level="error")
            self._gen.send(None)
        else:
            raise RenderParameterError(
                f"output {path}: suffix {path.suffix!r} is not a video format written here; "
                f"use one of {', '.join(FFMPEG_SUFFIXES + ('.gif',))}")
        self.suffix = suffix

    @staticmethod
    def _pillow():
        try:
            from PIL import Image
        except ImportError as exc:
            raise RenderUnavailableError(f"writing a GIF or a caption needs Pillow ({exc}): "
                                         f"{INSTALL_HINT}") from exc
        return Image

    def append(self, frame: np.ndarray) -> None:
        if self.suffix == ".gif":
            image = self._pillow().fromarray(frame)
            # one adaptive palette per frame (the floor, robot and markers need few colours)
            self._gif.append(image.quantize(colors=96, method=2, dither=0))
        else:
            try:
                self._gen.send(np.ascontiguousarray(frame))
            except OSError as exc:  # ffmpeg exited: the file cannot be written
                raise OutputError(f"cannot write {self.path}: ffmpeg stopped ({exc})") from exc
        self.frames += 1

    def close(self) -> None:
        try:
            if self.suffix == ".gif":
                if self._gif:
                    # GIF delays are in 1/100 s: fps values that divide 100 play at their speed
                    delay = max(2, int(round(100.0 / self.fps))) * 10
                    self._gif[0].save(self.path, save_all=True, append_images=self._gif[1:],
                                      duration=delay, loop=0, optimize=False, disposal=1)
            else:
                self._gen.close()
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc}") from exc


def _import_imageio_ffmpeg():
    try:
        import imageio_ffmpeg
    except ImportError as exc:
        raise RenderUnavailableError(
            f"writing a video needs imageio-ffmpeg, which ships the ffmpeg encoder ({exc}): "
            f"{INSTALL_HINT}") from exc
    return imageio_ffmpeg


# --------------------------------------------------------------------------------------------
# The scene: the robot's visual model, camera, floor geometry
# --------------------------------------------------------------------------------------------

_LEFT, _RIGHT, _NEW = (0.30, 0.55, 0.95, 0.85), (0.25, 0.75, 0.40, 0.85), (1.0, 0.55, 0.10, 0.9)
_ZMP_REF, _ZMP_MB, _COP = (250, 200, 30), (40, 90, 230), (225, 30, 30)
_CONNECTION, _FALL = (200, 40, 200), (225, 30, 30)


def _visual_model(urdf_path: Path, description: dict, size: Tuple[int, int]):
    """The robot with its URDF geometry (gait.sim's physics model discards the visual
    geoms), a free joint named ``base`` on the base link as in :func:`gait.sim.build_model`,
    a checker floor (0.5 m squares), a sun light (no shadows: on llvmpipe they speckle) and
    an off-screen buffer of ``size``."""
    import mujoco

    spec = mujoco.MjSpec.from_file(str(urdf_path))
    spec.compiler.discardvisual = False
    base = str(description.get("base_link") or spec.worldbody.first_body().name)
    if spec.body(base) is None:
        raise RenderParameterError(f"base link {base!r} is not a link of {urdf_path}")
    spec.body(base).add_freejoint(name="base")
    feet = description.get("feet", {})
    for key in ("left_sole", "right_sole"):
        body = spec.body(str(feet.get(key, "")))
        if body is not None:  # a site keeps the sole frame when static bodies are fused
            body.add_site(name=f"gait_{key}", size=[0.005, 0.005, 0.005], group=5)
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, width=64, height=64,
                     rgb1=[0.78, 0.86, 0.95], rgb2=[0.98, 0.98, 1.0])
    spec.add_texture(name="floor", type=mujoco.mjtTexture.mjTEXTURE_2D,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=256, height=256,
                     rgb1=[0.93, 0.93, 0.91], rgb2=[0.85, 0.86, 0.87],
                     mark=mujoco.mjtMark.mjMARK_EDGE, markrgb=[0.62, 0.62, 0.62])
    mat = spec.add_material(name="floor", texrepeat=[1.0, 1.0], texuniform=True, reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05],
                            material="floor", contype=0, conaffinity=0)
    spec.worldbody.add_light(name="sun", type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
                             pos=[0.0, 0.0, 5.0], dir=[0.3, 0.4, -1.0], castshadow=False,
                             diffuse=[0.6, 0.6, 0.6], specular=[0.1, 0.1, 0.1])
    vis = spec.visual
    vis.headlight.ambient = [0.35, 0.35, 0.35]
    vis.headlight.diffuse = [0.35, 0.35, 0.35]
    vis.global_.offwidth, vis.global_.offheight = int(size[0]), int(size[1])
    vis.global_.fovy = 40.0
    for g in spec.geoms:
        g.contype, g.conaffinity = 0, 0
    return spec.compile()


@dataclass
class _Shot:
    """What one frame shows (world frame, m, s)."""

    t: float
    qpos: np.ndarray
    phase: str
    zmp_reference: Optional[np.ndarray]
    zmp_multibody: Optional[np.ndarray]
    cop: Optional[np.ndarray] = None
    #: (origin, force in N) per sole in contact.
    forces: Sequence[Tuple[np.ndarray, np.ndarray]] = ()


@dataclass
class _Story:
    """What the whole video shows besides the robot."""

    title: str
    robot: str
    t0: float
    t1: float
    #: (x, y, yaw, side, placed_by_regeneration)
    footprints: List[Tuple[float, float, float, str, bool]]
    sole: Tuple[float, float]
    connection: Optional[float] = None
    connection_point: Optional[np.ndarray] = None
    fall: Optional[float] = None
    mode: str = "plan"
    weight: float = 1.0
    speed: float = 1.0


def _mat_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0])


class _Camera:
    """The free camera of every frame: ``follow`` aims at the smoothed waist path from a
    three-quarter view; ``side`` and ``top`` frame the footprints and the waist path."""

    def __init__(self, kind: str, times: np.ndarray, base_xy: np.ndarray, height: float,
                 extent: np.ndarray, aspect: float, fovy: float):
        import mujoco

        self.kind, self.times, self.height = kind, times, height
        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        half_v = math.tan(math.radians(fovy) / 2)
        if kind == "follow":
            dt = float(np.median(np.diff(times))) if len(times) > 1 else 1.0
            w = max(1, int(round(FOLLOW_SMOOTHING / dt)))
            pad = np.pad(base_xy, ((w, w), (0, 0)), mode="edge")
            kernel = np.ones(2 * w + 1) / (2 * w + 1)
            self.path = np.stack([np.convolve(pad[:, i], kernel, mode="valid") for i in range(2)], 1)
            self.cam.azimuth, self.cam.elevation = 125.0, -18.0
            self.cam.distance = 0.8 * height / half_v
        else:
            lo, hi = extent[0], extent[1]
            centre = (lo + hi) / 2
            span = hi - lo + 0.6
            self.path = np.tile(centre, (len(times), 1))
            if kind == "side":
                self.cam.azimuth, self.cam.elevation = 90.0, -8.0
                need = max(span[0] / (2 * half_v * aspect), 0.65 * height / half_v)
            else:
                self.cam.azimuth, self.cam.elevation = 90.0, -89.9
                need = max(span[0] / (2 * half_v * aspect), span[1] / (2 * half_v))
            self.cam.distance = 1.1 * need + (span[1] / 2 if kind == "side" else height)

    def at(self, t: float):
        k = int(np.clip(np.searchsorted(self.times, t), 0, len(self.times) - 1))
        x, y = self.path[k]
        z = 0.5 * self.height if self.kind != "top" else 0.0
        self.cam.lookat[:] = [x, y, z]
        return self.cam


class _Stage:
    """The renderer, the robot's visual model and the footprints as floor geometry."""

    def __init__(self, urdf_path: Path, description: dict, size: Tuple[int, int], story: _Story):
        import mujoco

        self.mujoco = mujoco
        self.m = _visual_model(urdf_path, description, size)
        self.d = mujoco.MjData(self.m)
        self.size = size
        self.story = story
        self.renderer = mujoco.Renderer(self.m, int(size[1]), int(size[0]), max_geom=4000)

    def close(self) -> None:
        self.renderer.close()

    def robot_height(self, qpos: np.ndarray) -> float:
        """m, the top of the robot's geometry above the floor in state ``qpos``."""
        self.d.qpos[:] = qpos
        self.mujoco.mj_kinematics(self.m, self.d)
        self.mujoco.mj_camlight(self.m, self.d)
        floor = self.m.geom("floor").id
        top = [self.d.geom_xpos[i, 2] + self.m.geom_rbound[i] for i in range(self.m.ngeom) if i != floor]
        return float(max(top)) if top else 1.0

    def draw(self, shot: _Shot, camera) -> Tuple[np.ndarray, Any]:
        """The rendered image and the scene's GL camera (for projecting overlays)."""
        mujoco = self.mujoco
        self.d.qpos[:] = shot.qpos
        mujoco.mj_kinematics(self.m, self.d)
        mujoco.mj_camlight(self.m, self.d)  # the sun's direction
        r = self.renderer
        r.update_scene(self.d, camera)
        scene = r.scene
        sl, sw = self.story.sole
        for x, y, yaw, side, new in self.story.footprints:
            if scene.ngeom >= scene.maxgeom:
                break
            rgba = _NEW if new else (_LEFT if side == "left" else _RIGHT)
            mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_BOX,
                                np.array([sl / 2, sw / 2, 0.0008]), np.array([x, y, 0.0008]),
                                _mat_z(yaw), np.array(rgba, dtype=np.float32))
            scene.ngeom += 1
        if self.story.connection_point is not None and scene.ngeom < scene.maxgeom:
            cx, cy = self.story.connection_point
            mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_CYLINDER,
                                np.array([0.05, 0.0, 0.002]), np.array([cx, cy, 0.002]),
                                np.eye(3).ravel(), np.array([0.8, 0.15, 0.8, 0.9], dtype=np.float32))
            scene.ngeom += 1
        return r.render(), scene.camera[0]


def _project(glcam, points: np.ndarray, size: Tuple[int, int]) -> np.ndarray:
    """Pixel coordinates (x right, y down) of world ``points`` (n, 3) seen by ``glcam``
    (mjvGLCamera: the pinhole at ``pos`` looking along ``forward``, frustum on the near
    plane); NaN for points behind the camera."""
    pos, fwd, up = (np.asarray(glcam.pos), np.asarray(glcam.forward), np.asarray(glcam.up))
    right = np.cross(fwd, up)
    rel = np.asarray(points, dtype=float) - pos
    depth = rel @ fwd
    near = glcam.frustum_near
    w, h = size
    top, bottom = glcam.frustum_top, glcam.frustum_bottom
    half = glcam.frustum_width or 0.5 * (w / h) * (top - bottom)
    left = glcam.frustum_center - half
    with np.errstate(divide="ignore", invalid="ignore"):
        xn = near * (rel @ right) / depth
        yn = near * (rel @ up) / depth
    px = (xn - left) / (2 * half) * w
    py = (top - yn) / (top - bottom) * h
    out = np.stack([px, py], axis=-1)
    out[depth <= 0] = np.nan
    return out


# --------------------------------------------------------------------------------------------
# Overlays: markers, arrows, caption, time bar
# --------------------------------------------------------------------------------------------


class _Painter:
    """Draws the 2D overlays on a rendered frame with Pillow."""

    def __init__(self, size: Tuple[int, int], story: _Story):
        Image = _Writer._pillow()
        from PIL import ImageDraw, ImageFont

        self.Image, self.ImageDraw = Image, ImageDraw
        self.size, self.story = size, story
        px = max(10, int(round(size[1] / 30)))
        try:
            self.font = ImageFont.load_default(size=px)
            self.small = ImageFont.load_default(size=max(8, int(px * 0.75)))
        except TypeError:  # Pillow < 10.1: a fixed bitmap font
            self.font = self.small = ImageFont.load_default()
        self.unit = max(2.0, size[1] / 110)

    def paint(self, image: np.ndarray, shot: _Shot, glcam) -> np.ndarray:
        img = self.Image.fromarray(image)
        dr = self.ImageDraw.Draw(img, "RGBA")
        st, u = self.story, self.unit
        for origin, force in shot.forces:
            tip = origin + force / (st.weight * 1.0)  # 1 m per body weight
            (x0, y0), (x1, y1) = _project(glcam, np.array([origin, tip]), self.size)
            if np.isfinite([x0, y0, x1, y1]).all():
                self._arrow(dr, (x0, y0), (x1, y1), _COP, u)
        for value, kind in ((shot.zmp_reference, "ref"), (shot.zmp_multibody, "mb"), (shot.cop, "cop")):
            if value is None or not np.all(np.isfinite(value)):
                continue
            (x, y), = _project(glcam, np.array([[value[0], value[1], 0.0]]), self.size)
            if not np.isfinite([x, y]).all():
                continue
            if kind == "ref":
                dr.ellipse([x - 1.6 * u, y - 1.6 * u, x + 1.6 * u, y + 1.6 * u], fill=_ZMP_REF + (255,),
                           outline=(0, 0, 0, 255), width=max(1, int(u / 3)))
            elif kind == "mb":
                dr.ellipse([x - 2.6 * u, y - 2.6 * u, x + 2.6 * u, y + 2.6 * u],
                           outline=_ZMP_MB + (255,), width=max(2, int(u / 1.5)))
            else:
                w = max(2, int(u / 1.5))
                dr.line([x - 2 * u, y - 2 * u, x + 2 * u, y + 2 * u], fill=_COP + (255,), width=w)
                dr.line([x - 2 * u, y + 2 * u, x + 2 * u, y - 2 * u], fill=_COP + (255,), width=w)
        self._caption(dr, shot)
        self._bar(dr, shot.t)
        return np.asarray(img)

    @staticmethod
    def _arrow(dr, a, b, rgb, u):
        dr.line([a, b], fill=rgb + (230,), width=max(2, int(u / 1.5)))
        ang = math.atan2(b[1] - a[1], b[0] - a[0])
        head = 2.5 * u
        pts = [b] + [(b[0] - head * math.cos(ang + s), b[1] - head * math.sin(ang + s))
                     for s in (0.45, -0.45)]
        dr.polygon(pts, fill=rgb + (230,))

    def _caption(self, dr, shot: _Shot) -> None:
        st, u = self.story, self.unit
        w, _ = self.size
        speed = "" if st.speed == 1.0 else f"  ({st.speed:g}x)"
        head = [st.title] if st.title else []
        lines = ["  ·  ".join(head + [st.robot, st.mode]),
                 f"t = {shot.t:6.2f} s{speed}   support: {shot.phase}"]
        y = u
        for k, text in enumerate(lines):
            font = self.font if k == 0 else self.small
            dr.text((1.5 * u, y), text, font=font, fill=(20, 20, 20, 255), stroke_width=2,
                    stroke_fill=(255, 255, 255, 200))
            y += 1.25 * font.size if hasattr(font, "size") else 14
        if st.connection is not None and st.connection <= shot.t < st.connection + 2.0 * st.speed:
            self._banner(dr, f"regeneration: the new plan joins at t = {st.connection:.2f} s", _CONNECTION)
        if st.fall is not None and shot.t >= st.fall:
            fall = _sim.DEFAULT
            self._banner(dr, f"FALL at t = {st.fall:.2f} s (base below {100 * fall.fall_height_ratio:.0f} % "
                         f"height or tilted > {math.degrees(fall.fall_tilt):.0f} deg)", _FALL)
        legend = [("reference ZMP", "ref"), ("multibody ZMP", "mb")]
        if st.mode != "as planned":
            legend += [("measured CoP", "cop"), ("contact force", "force")]
        legend += [("left / right steps", "feet")]
        if any(f[4] for f in st.footprints):
            legend += [("steps of the regeneration", "new")]
        y = u
        for text, kind in legend:
            tw = dr.textlength(text, font=self.small)
            x = w - tw - 5 * u
            cx, cy = x - 2.2 * u, y + 0.5 * self.small.size if hasattr(self.small, "size") else y + 6
            r = 1.3 * u
            if kind == "ref":
                dr.ellipse([cx - r, cy - r, cx + r, cy + r], fill=_ZMP_REF + (255,), outline=(0, 0, 0, 255))
            elif kind == "mb":
                dr.ellipse([cx - r, cy - r, cx + r, cy + r], outline=_ZMP_MB + (255,),
                           width=max(2, int(u / 1.5)))
            elif kind == "cop":
                dr.line([cx - r, cy - r, cx + r, cy + r], fill=_COP + (255,), width=2)
                dr.line([cx - r, cy + r, cx + r, cy - r], fill=_COP + (255,), width=2)
            elif kind == "force":
                self._arrow(dr, (cx - 1.8 * r, cy), (cx + 1.5 * r, cy), _COP, u * 0.7)
            elif kind == "feet":
                for off, c in ((-1.1 * r, _LEFT), (1.1 * r, _RIGHT)):
                    rgb = tuple(int(255 * v) for v in c[:3])
                    dr.rectangle([cx + off - 0.8 * r, cy - r, cx + off + 0.8 * r, cy + r], fill=rgb + (255,))
            else:
                rgb = tuple(int(255 * v) for v in _NEW[:3])
                dr.rectangle([cx - r, cy - r, cx + r, cy + r], fill=rgb + (255,))
            dr.text((x, y), text, font=self.small, fill=(20, 20, 20, 255), stroke_width=2,
                    stroke_fill=(255, 255, 255, 200))
            y += 1.35 * (self.small.size if hasattr(self.small, "size") else 11)

    def _banner(self, dr, text: str, rgb) -> None:
        w, h = self.size
        u = self.unit
        tw = dr.textlength(text, font=self.font)
        x, y = (w - tw) / 2, h * 0.80
        fs = self.font.size if hasattr(self.font, "size") else 12
        dr.rectangle([x - u, y - 0.4 * u, x + tw + u, y + fs + 0.8 * u], fill=rgb + (210,))
        dr.text((x, y), text, font=self.font, fill=(255, 255, 255, 255))

    def _bar(self, dr, t: float) -> None:
        st, u = self.story, self.unit
        w, h = self.size
        x0, x1, y = 1.5 * u, w - 1.5 * u, h - 1.8 * u
        span = max(st.t1 - st.t0, 1e-9)

        def x_of(time: float) -> float:
            return x0 + (x1 - x0) * min(max((time - st.t0) / span, 0.0), 1.0)

        dr.rectangle([x0, y - 0.5 * u, x1, y + 0.5 * u], fill=(255, 255, 255, 160), outline=(0, 0, 0, 120))
        dr.rectangle([x0, y - 0.5 * u, x_of(t), y + 0.5 * u], fill=(40, 40, 40, 220))
        for time, rgb in ((st.connection, _CONNECTION), (st.fall, _FALL)):
            if time is not None:
                dr.rectangle([x_of(time) - 0.4 * u, y - 1.3 * u, x_of(time) + 0.4 * u, y + 1.3 * u],
                             fill=rgb + (255,))


# --------------------------------------------------------------------------------------------
# What the frames show: a pattern played as planned, or a simulation
# --------------------------------------------------------------------------------------------


class _Plan:
    """A pattern's arrays in the visual model's coordinates, sampled at any time."""

    def __init__(self, pattern, stage_model, urdf_path: Path, description: dict):
        self.dt = float(getattr(pattern, "dt"))
        self.t = np.asarray(getattr(pattern, "t"), dtype=float)
        self.q = np.asarray(getattr(pattern, "q"), dtype=float)
        names = list(getattr(pattern, "joint_names", None) or _sim.pinocchio_joint_order(urdf_path))
        n = len(self.t)
        if self.q.ndim != 2 or self.q.shape[1] != 7 + len(names) or len(self.q) != n or n < 2:
            raise RenderParameterError(
                f"pattern.q has shape {self.q.shape} for {len(self.t)} sample times; expected "
                f"(N >= 2, {7 + len(names)}): base pose (7) and the joints {names[:3]}...")
        if not (np.all(np.isfinite(self.q)) and np.isfinite(self.dt) and self.dt > 0):
            raise RenderParameterError("pattern.q or pattern.dt is not finite (or dt <= 0)")
        m = stage_model
        try:
            self.qadr = np.array([m.jnt_qposadr[m.joint(n).id] for n in names])
        except KeyError as exc:
            raise RenderParameterError(f"the pattern's joint {exc} is not a joint of {urdf_path}") from exc
        self.base = int(m.jnt_qposadr[m.joint("base").id])
        self.nq = m.nq
        self.zmp_ref = self._opt(pattern, "zmp_reference")
        self.zmp_mb = self._opt(pattern, "zmp_multibody")
        phase = getattr(pattern, "phase", None)
        self.phase = [str(p) for p in phase] if phase is not None else None
        connection = getattr(pattern, "connection", None)
        self.connection = None if connection is None else float(connection.time)
        feet = description.get("feet", {})
        self.soles = (str(feet.get("left_sole", "")), str(feet.get("right_sole", "")))
        self.sole = (float(feet.get("sole_length", 0.2)), float(feet.get("sole_width", 0.1)))

    def _opt(self, pattern, name: str) -> Optional[np.ndarray]:
        value = getattr(pattern, name, None)
        if value is None:
            return None
        arr = np.asarray(value, dtype=float)
        return arr if arr.shape == (len(self.t), 2) else None

    def _index(self, t: float) -> Tuple[int, float]:
        x = (t - self.t[0]) / self.dt
        k = int(np.clip(math.floor(x), 0, len(self.t) - 2))
        return k, float(np.clip(x - k, 0.0, 1.0))

    def qpos(self, t: float) -> np.ndarray:
        """MuJoCo qpos at time ``t``: linear between samples, the quaternion normalised."""
        k, a = self._index(t)
        q = (1 - a) * self.q[k] + a * self.q[k + 1]
        quat = q[3:7] / np.linalg.norm(q[3:7])
        out = np.zeros(self.nq)
        b = self.base
        out[b:b + 3] = q[0:3]
        out[b + 3:b + 7] = [quat[3], quat[0], quat[1], quat[2]]
        out[self.qadr] = q[7:]
        return out

    def shot(self, t: float, qpos: Optional[np.ndarray] = None) -> _Shot:
        k, a = self._index(t)

        def lerp(arr):
            return None if arr is None else (1 - a) * arr[k] + a * arr[k + 1]

        phase = self.phase[k + int(a >= 0.5)] if self.phase else "-"
        return _Shot(t, self.qpos(t) if qpos is None else qpos, phase, lerp(self.zmp_ref), lerp(self.zmp_mb))

    def footprints(self, stage: _Stage) -> List[Tuple[float, float, float, str, bool]]:
        """(x, y, yaw, side, new) of every stance of each sole, from the support phases and
        the sole frame's pose (forward kinematics) in the middle of the stance; ``new``: the
        stance begins after the connection of a regeneration."""
        if self.phase is None:
            return []
        out = []
        for side in ("left", "right"):
            try:
                site = stage.m.site(f"gait_{side}_sole").id
            except KeyError:
                return []
            down = np.array([p in (side, "double") for p in self.phase])
            edges = np.flatnonzero(np.diff(np.r_[0, down.astype(int), 0]))
            for lo, hi in zip(edges[::2], edges[1::2]):
                mid = (lo + hi - 1) // 2
                stage.d.qpos[:] = self.qpos(float(self.t[mid]))
                stage.mujoco.mj_kinematics(stage.m, stage.d)
                x, y = stage.d.site_xpos[site, :2]
                rot = stage.d.site_xmat[site].reshape(3, 3)
                new = self.connection is not None and self.t[lo] > self.connection + 1e-9
                out.append((float(x), float(y), math.atan2(rot[1, 0], rot[0, 0]), side, new))
        return out


@dataclass
class _Physics:
    """A simulation's states per physics step, recorded while :func:`gait.sim.simulate` ran."""

    result: Any
    t: np.ndarray
    qpos: np.ndarray
    #: joint name -> qpos address in the physics model
    adr: Dict[str, int]

    def step(self, t: float) -> int:
        h = self.t[1] - self.t[0] if len(self.t) > 1 else 1.0
        return int(np.clip(np.round((t - self.t[0]) / h), 0, len(self.t) - 1))

    def visual_qpos(self, k: int, m) -> np.ndarray:
        """The state of step ``k`` in the visual model ``m``'s qpos layout (joints by name)."""
        out = np.zeros(m.nq)
        for j in range(m.njnt):
            name = m.joint(j).name
            if name in self.adr:
                width = 7 if m.jnt_type[j] == 0 else 1  # mjJNT_FREE
                a, b = int(m.jnt_qposadr[j]), self.adr[name]
                out[a:a + width] = self.qpos[k, b:b + width]
        return out


def _simulate_recorded(pattern, **options) -> _Physics:
    """:func:`gait.sim.simulate`, recording the full MuJoCo state (base and joints) of every
    physics step, which ``SimResult.trace`` holds only for the base (``trace["base"]``).

    The state is read where ``simulate`` calls ``mujoco.mj_step1``, and the recorded base
    poses are checked to equal ``trace["base"]`` exactly, step for step (a ``qpos`` entry
    in the trace, if gait.sim has one, is used directly instead)."""
    import mujoco

    records: List[np.ndarray] = []
    models: List[Any] = []
    original = mujoco.mj_step1

    def step1(m, d):
        records.append(d.qpos.copy())
        if not models or models[-1] is not m:
            models.append(m)
        return original(m, d)

    mujoco.mj_step1 = step1
    try:
        result = _sim.simulate(pattern, **options)
    finally:
        mujoco.mj_step1 = original
    trace = result.trace
    base = np.asarray(trace["base"])
    n = len(base)
    qpos = np.asarray(trace["qpos"]) if "qpos" in trace else None
    if qpos is None and n:
        rec = np.asarray(records)
        for off in (0, 1):  # the step a fall was detected in is not in the trace
            seg = rec[len(rec) - n - off:len(rec) - off]
            if len(seg) == n and np.array_equal(seg[:, 0:7], base):
                qpos = seg
                break
    if qpos is None or not n:
        raise RenderError("could not record the simulated joint positions: the states seen at "
                          "mujoco.mj_step1 do not match SimResult.trace['base'] (gait.sim changed "
                          "how it steps; it should record trace['qpos'])")
    m = models[-1]
    adr = {m.joint(j).name: int(m.jnt_qposadr[j]) for j in range(m.njnt)}
    return _Physics(result, np.asarray(trace["t"]), qpos, adr)


def _ground_cop(force: np.ndarray, moment: np.ndarray) -> np.ndarray:
    """The point on z = 0 about which the horizontal moment of a ground wrench vanishes
    (``moment`` about the world origin): x = -M_y / F_z, y = M_x / F_z."""
    return np.array([-moment[1] / force[2], moment[0] / force[2]])


# --------------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------------


def _check_options(path, fps, size, camera, speed) -> Tuple[Path, float, Tuple[int, int]]:
    path = Path(path)
    if not (isinstance(fps, (int, float)) and 1 <= fps <= 120):
        raise RenderParameterError(f"fps = {fps!r} is out of range; expected 1 to 120 frames per second")
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError) as exc:
        raise RenderParameterError(f"size = {size!r} is not (width, height) in pixels") from exc
    if not (16 <= w <= 3840 and 16 <= h <= 2160):
        raise RenderParameterError(f"size = {size!r} is out of range; expected width 16 to 3840 "
                                   "and height 16 to 2160 pixels")
    if path.suffix.lower() not in FFMPEG_SUFFIXES + (".gif",):
        raise RenderParameterError(
            f"output {path}: suffix {path.suffix!r} is not a video format written here; "
            f"use one of {', '.join(FFMPEG_SUFFIXES + ('.gif',))}")
    if not path.parent.is_dir():
        raise OutputError(f"cannot write {path}: the directory {path.parent} does not exist")
    if camera not in CAMERAS:
        raise RenderParameterError(f"camera = {camera!r}; expected one of {', '.join(CAMERAS)}")
    if not (isinstance(speed, (int, float)) and 0.05 <= speed <= 20):
        raise RenderParameterError(f"speed = {speed!r} is out of range; expected 0.05 to 20 (1: real time)")
    return path, float(fps), (w, h)


def frame_times(t0: float, t1: float, fps: float, speed: float = 1.0) -> np.ndarray:
    """Times (s) shown by the frames of a video of ``[t0, t1]``: ``t0 + i speed / fps`` for
    every ``i >= 0`` that stays within ``t1`` (both ends included when they fall on the grid;
    a 1 s pattern at 30 fps gives 31 frames)."""
    n = int(math.floor((t1 - t0) * fps / speed + 1e-9)) + 1
    return t0 + np.arange(max(n, 1)) * speed / fps


def _span(plan: _Plan, start, stop) -> Tuple[float, float]:
    t0, t1 = float(plan.t[0]), float(plan.t[-1])
    a = t0 if start is None else float(start)
    b = t1 if stop is None else float(stop)
    if not (t0 - 1e-9 <= a < b <= t1 + 1e-9):
        raise RenderParameterError(f"start = {start!r}, stop = {stop!r}: expected "
                                   f"{t0:g} <= start < stop <= {t1:g} s (the pattern's times)")
    return a, b


def _film(stage: _Stage, painter: _Painter, camera: _Camera, shots: Iterator[_Shot],
          writer: _Writer) -> int:
    for shot in shots:
        image, glcam = stage.draw(shot, camera.at(shot.t))
        writer.append(painter.paint(image, shot, glcam))
    writer.close()
    return writer.frames


def _setup(pattern, path, fps, size, camera, speed, where, start, stop, title, mode):
    path, fps, size = _check_options(path, fps, size, camera, speed)
    gl_backend()
    if path.suffix.lower() in FFMPEG_SUFFIXES:
        _import_imageio_ffmpeg()
    _Writer._pillow()
    try:
        urdf_path, description = _sim.resolve_robot(pattern, **where)
    except _sim.SimError as exc:
        raise RenderParameterError(str(exc)) from exc
    story = _Story(title=title or "",
                   robot=str(description.get("name", "")) or urdf_path.stem, t0=0.0, t1=0.0,
                   footprints=[], sole=(0.2, 0.1), mode=mode, speed=float(speed))
    stage = _Stage(urdf_path, description, size, story)
    if camera == "top":
        # a narrow view from far away (nearly orthographic), lit less: seen from above the
        # floor faces both lights and would saturate
        stage.m.vis.global_.fovy = 12.0
        stage.m.vis.headlight.diffuse[:] = 0.15
        stage.m.light_diffuse[:] = 0.45
    try:
        plan = _Plan(pattern, stage.m, urdf_path, description)
        story.t0, story.t1 = _span(plan, start, stop)
        story.sole = plan.sole
        story.footprints = plan.footprints(stage)
        story.connection = plan.connection
        if plan.connection is not None:
            story.connection_point = plan.qpos(plan.connection)[plan.base:plan.base + 2]
        story.weight = float(stage.m.body_subtreemass[0]) * _sim.GRAVITY
        base_xy = plan.q[:, 0:2]
        feet = np.array([f[:2] for f in story.footprints]) if story.footprints else base_xy
        pts = np.vstack([base_xy, feet])
        height = stage.robot_height(plan.qpos(plan.t[0]))
        cam = _Camera(camera, plan.t, base_xy, height, np.array([pts.min(0), pts.max(0)]),
                      size[0] / size[1], stage.m.vis.global_.fovy)
        return path, fps, size, stage, plan, story, cam
    except BaseException:
        stage.close()
        raise


def render(pattern, path, *, fps: float = 30, size: Tuple[int, int] = (960, 540),
           camera: str = "follow", robot=None, urdf_path=None, description=None,
           title: Optional[str] = None, start: Optional[float] = None,
           stop: Optional[float] = None, speed: float = 1.0) -> int:
    """Write a video of ``pattern`` played as planned (base and joints of every sample, no
    physics) to ``path`` (``.mp4``, ``.m4v``, ``.mov``, ``.mkv`` or ``.gif``).

    ``pattern`` is a :class:`gait.Pattern` or a pattern read with :func:`gait.sim.load_pattern`;
    its robot is found as :func:`gait.sim.resolve_robot` does (``robot``, or ``urdf_path``
    with ``description``, override it).
    ``fps`` frames per second of video (a GIF stores delays in 1/100 s, so 10, 20, 25 or 50
    play at their speed), ``size`` (width, height) in pixels, ``camera`` one of
    :data:`CAMERAS`, ``title`` the caption's first word (default the robot's name; the CLI
    gives the scenario's), ``start``/``stop`` the times (s) shown (default the whole
    pattern), ``speed`` pattern seconds per video second. Frames show the times
    :func:`frame_times` gives. Returns the number of frames written.

    Raises :class:`RenderUnavailableError` when Pillow, imageio-ffmpeg (for a video) or a
    working OpenGL back end is missing, :class:`RenderParameterError` for an option out of
    range.
    """
    where = dict(robot=robot, urdf_path=urdf_path, description=description)
    path, fps, size, stage, plan, story, cam = _setup(
        pattern, path, fps, size, camera, speed, where, start, stop, title, "as planned")
    try:
        painter = _Painter(size, story)
        writer = _Writer(path, fps, size)
        times = frame_times(story.t0, story.t1, fps, speed)
        return _film(stage, painter, cam, (plan.shot(float(t)) for t in times), writer)
    finally:
        stage.close()


def render_simulation(pattern, path, *, mode: str = "ideal", feedforward: bool = True,
                      fps: float = 30, size: Tuple[int, int] = (960, 540), camera: str = "follow",
                      robot=None, urdf_path=None, description=None,
                      title: Optional[str] = None, speed: float = 1.0, hold: float = 1.0):
    """Simulate ``pattern`` in MuJoCo (:func:`gait.sim.simulate` with ``mode`` and
    ``feedforward``) and write a video of the simulated robot to ``path``, with the measured
    CoP, the ground reaction force under each sole in contact, and a fall as it happens: the
    simulation ends when the fall is detected, and the last state is shown ``hold`` more
    seconds under a banner. Other options as :func:`render`. Returns the
    :class:`gait.sim.SimResult`.
    """
    label = f"MuJoCo {mode}" + (f", feed-forward {'on' if feedforward else 'off'}" if mode == "servo" else "")
    where = dict(robot=robot, urdf_path=urdf_path, description=description)
    path, fps, size, stage, plan, story, cam = _setup(
        pattern, path, fps, size, camera, speed, where, None, None, title, label)
    try:
        run = _simulate_recorded(pattern, mode=mode, feedforward=feedforward, **where)
        result = run.result
        trace = result.trace
        threshold = _sim.DEFAULT.contact_force_threshold
        if result.fell:
            story.fall = float(result.fall_time)
        end = story.t1 if not result.fell else story.fall + hold  # may outlast the pattern
        story.t1 = end
        times = frame_times(story.t0, end, fps, speed)
        m = stage.m

        def shots() -> Iterator[_Shot]:
            for t in times:
                k = run.step(float(t))
                shot = plan.shot(float(t), run.visual_qpos(k, m))
                force, moment = trace["force"][k], trace["moment"][k]
                total_f, total_m = force.sum(axis=0), moment.sum(axis=0)
                if total_f[2] > threshold and (story.fall is None or t < story.fall):
                    shot.cop = _ground_cop(total_f, total_m)
                    shot.forces = [(np.r_[_ground_cop(f, mo), 0.0], f) for f, mo in zip(force, moment)
                                   if f[2] > threshold]
                yield shot

        painter = _Painter(size, story)
        writer = _Writer(path, fps, size)
        _film(stage, painter, cam, shots(), writer)
        return result
    finally:
        stage.close()


# --------------------------------------------------------------------------------------------
# Command line: `gait render` and `gait simulate --video`
# --------------------------------------------------------------------------------------------


def _size(text: str) -> Tuple[int, int]:
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        import argparse

        raise argparse.ArgumentTypeError(f"--size {text!r}: expected WIDTHxHEIGHT in pixels, e.g. 960x540")


def _video_options(p, video_flag: str) -> None:
    p.add_argument("--fps", type=float, default=30.0, help=f"frames per second of the {video_flag} "
                   "(default 30; for a GIF 10, 20 or 25 play at their speed)")
    p.add_argument("--size", type=_size, default=(960, 540), help="WIDTHxHEIGHT in pixels (default 960x540)")
    p.add_argument("--camera", choices=CAMERAS, default="follow",
                   help="follow: a three-quarter view tracking the walk; side, top: fixed views of "
                   "the whole walk")
    p.add_argument("--speed", type=float, default=1.0, help="pattern seconds per video second (default 1)")


def add_cli(subparsers, simulate_parser=None) -> None:
    """Adds ``gait render`` to the ``gait`` command's subparsers and the ``--video`` options
    to its ``simulate`` parser (``simulate_parser``; then :func:`simulate_command` runs it)."""
    r = subparsers.add_parser(
        "render", help="write a video (MP4 or GIF) of a pattern played as planned",
        description="Generate a scenario (its final pattern, or --pattern LABEL) or read a pattern "
        "saved with gait.sim.save_pattern, and write a video of the robot playing it as planned, "
        "with the footprints, the reference and multibody ZMP and the connection of a regeneration.")
    r.add_argument("pattern", help="a scenario name (see `gait scenarios`), a scenario TOML, or a "
                   "pattern FILE.npz")
    r.add_argument("-o", "--output", required=True, help="the video: .mp4, .m4v, .mov, .mkv or .gif")
    r.add_argument("--robot", help="robot description (bundled name or TOML path); default gaitbot, "
                   "or the robot a FILE.npz names")
    r.add_argument("--dt", type=float, default=0.01, help="sampling period of a generated pattern (s)")
    r.add_argument("--label", help="which pattern of the scenario (default its last)")
    r.add_argument("--start", type=float, help="first time shown (s)")
    r.add_argument("--stop", type=float, help="last time shown (s)")
    _video_options(r, "video")
    r.set_defaults(func=_cmd_render)
    if simulate_parser is not None:
        simulate_parser.add_argument("--video", help="also write a video of the simulation (.mp4, .gif, "
                                     "...): the measured CoP, contact forces and a fall as it happens")
        _video_options(simulate_parser, "--video")


def load_for_cli(source: str, robot: Optional[str], dt: float, label: Optional[str] = None,
                 max_passes: Optional[int] = None):
    """``(pattern, robot, title)`` of a CLI argument: a pattern ``.npz`` or a scenario (its
    pattern ``label``, default the last)."""
    import gait

    if source.endswith(".npz"):
        pattern = _sim.load_pattern(source)
        return pattern, robot or getattr(pattern, "robot_name", None) or "gaitbot", Path(source).stem
    robot_model = gait.Robot.load(robot or "gaitbot")
    kwargs: Dict[str, Any] = {} if max_passes is None else {"max_passes": max_passes}
    scenario = gait.load_scenario(source)
    patterns = scenario.run(gait.Generator(robot_model, dt=dt, **kwargs))
    if label is None:
        label = list(patterns)[-1]
    if label not in patterns:
        raise RenderParameterError(f"--label {label!r}: the scenario {scenario.name!r} has the "
                                   f"patterns {', '.join(patterns)}")
    own = label in (list(patterns)[0], scenario.name)
    title = scenario.name if own else f"{scenario.name}: {label}"
    return patterns[label], robot or robot_model, title


def _cmd_render(args) -> int:
    pattern, robot, title = load_for_cli(str(args.pattern), args.robot, args.dt, args.label)
    Path(args.output).expanduser().resolve().parent.mkdir(parents=True, exist_ok=True)
    n = render(pattern, args.output, fps=args.fps, size=args.size, camera=args.camera, robot=robot,
               title=title, start=args.start, stop=args.stop, speed=args.speed)
    size = Path(args.output).stat().st_size
    print(f"wrote {args.output}: {n} frames at {args.fps:g} fps, {args.size[0]}x{args.size[1]}, "
          f"{size / 1e6:.2f} MB (MUJOCO_GL={gl_backend()})")
    return 0


def simulate_command(args, pattern, robot, label: str):
    """What ``gait simulate`` runs: :func:`gait.sim.simulate`, or with ``--video``
    :func:`render_simulation` (the same simulation, and the video). Returns the SimResult."""
    options = dict(robot=robot, mode=args.mode, feedforward=not args.no_feedforward)
    if not getattr(args, "video", None):
        return _sim.simulate(pattern, **options)
    Path(args.video).expanduser().resolve().parent.mkdir(parents=True, exist_ok=True)
    stem = Path(str(args.pattern)).stem
    title = stem if label in ("base", stem, str(args.pattern)) else f"{stem}: {label}"
    result = render_simulation(pattern, args.video, fps=args.fps, size=args.size, camera=args.camera,
                               title=title, speed=args.speed, **options)
    print(f"wrote {args.video} ({Path(args.video).stat().st_size / 1e6:.2f} MB, MUJOCO_GL={gl_backend()})")
    return result
