"""What rendering needs besides numpy, and the errors raised when it is missing.

An OpenGL back end that renders without a display (``MUJOCO_GL=egl``: Mesa's EGL with the
llvmpipe software rasteriser, or ``osmesa``), probed in a subprocess because a back end that
fails cannot be retried in the same process, and chosen once per process; MuJoCo imported
under it; the encoders' packages (imageio-ffmpeg with its ffmpeg binary, Pillow). The Debian
packages are listed in ``scripts/system-deps.sh``, the Python ones are the ``render`` extra.
"""
from __future__ import annotations

import importlib
import importlib.util
import os
import subprocess
import sys
from typing import Any, List, Optional

from .._gait import GaitError, ParameterError

#: GL back ends tried when MUJOCO_GL is not set, in order.
GL_CANDIDATES = ("egl", "osmesa")
INSTALL_HINT = "pip install 'gait[render]' (imageio-ffmpeg, Pillow, mujoco)"
SYSTEM_HINT = ("install Mesa's EGL or OSMesa: sudo bash scripts/system-deps.sh (Debian: libegl1 "
               "libegl-mesa0 libgl1-mesa-dri libopengl0 libosmesa6)")


class RenderError(GaitError):
    """Rendering failed: a :class:`gait.GaitError`."""


class RenderUnavailableError(RenderError, ImportError):
    """A package or an OpenGL back end that rendering needs is missing; the message names
    what to install (and, for OpenGL, every ``MUJOCO_GL`` value tried and why it failed)."""


class RenderParameterError(RenderError, ParameterError):
    """An option of :func:`gait.render` out of range (also a :class:`gait.ParameterError`
    and a ``ValueError``)."""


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
    # not imported here: an invalid MUJOCO_GL makes `import mujoco` itself fail
    if importlib.util.find_spec("mujoco") is None:
        raise RenderUnavailableError(f"rendering needs MuJoCo (not installed): {INSTALL_HINT}")
    user = os.environ.get("MUJOCO_GL", "").strip().lower()
    candidates = ([user] if user else []) + [b for b in GL_CANDIDATES if b != user]
    failures: List[str] = []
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
    gl_context: Any = importlib.import_module("mujoco.rendering.classic.gl_context")
    if getattr(gl_context, "_MUJOCO_GL", None) == backend:
        return
    module = {"egl": "mujoco.egl", "osmesa": "mujoco.osmesa"}.get(backend, "mujoco.glfw")
    try:
        context = importlib.import_module(module).GLContext
    except Exception as exc:  # ImportError, or PyOpenGL set up for another platform
        raise RenderUnavailableError(
            f"MuJoCo was imported with MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r} and cannot "
            f"switch to {backend!r} in this process ({exc}); set MUJOCO_GL={backend} before "
            "starting Python") from exc
    gl_context.GLContext = context
    gl_context._MUJOCO_GL = backend


def mujoco() -> Any:
    """The ``mujoco`` module, imported under the back end :func:`gl_backend` chose (MuJoCo
    reads ``MUJOCO_GL`` when it is imported). ``Any``: MuJoCo ships no type information."""
    gl_backend()
    return importlib.import_module("mujoco")


def require(module: str, purpose: str) -> Any:
    """``module`` imported; if it is missing a :class:`RenderUnavailableError` that says
    ``purpose`` and the extra to install."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise RenderUnavailableError(f"{purpose} ({exc}): {INSTALL_HINT}") from exc


def require_pillow() -> None:
    """Raises :class:`RenderUnavailableError` unless Pillow (captions, GIFs) is installed."""
    require("PIL", "writing a GIF or a caption needs Pillow")


def ffmpeg() -> Any:
    """The ``imageio_ffmpeg`` module, its ffmpeg binary found (the wheel ships one), or a
    :class:`RenderUnavailableError` naming what to install."""
    module = require("imageio_ffmpeg", "writing a video needs imageio-ffmpeg, which ships the "
                     "ffmpeg encoder")
    try:
        module.get_ffmpeg_exe()
    except RuntimeError as exc:
        raise RenderUnavailableError(f"imageio-ffmpeg has no ffmpeg binary ({exc}): "
                                     f"{INSTALL_HINT}") from exc
    return module
