"""Videos of walking patterns and of their MuJoCo simulations (issue 22).

:func:`render` (also :func:`gait.render`) plays a pattern kinematically: every frame sets
the robot's base pose and joints to the plan (linear interpolation between samples, the
base quaternion normalised) and draws it with MuJoCo's off-screen renderer.
:func:`render_simulation` runs :func:`gait.sim.simulate` and draws the simulated robot
instead. Both draw

* the plan's footprints on the floor (left blue, right green; the steps a regeneration
  placed in orange), the sole size of the robot description,
* the reference ZMP (filled yellow dot), the multibody ZMP (blue ring) and, for a
  simulation, the measured CoP (red cross) and the ground reaction force under each sole
  (red arrows, 1 m per body weight),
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

Modules, by concept: ``backend`` (the GL back end, MuJoCo and the encoders' packages, the
errors), ``writer`` (frames into a file), ``shots`` (what each frame shows: a plan or a
recorded simulation), ``scene`` (the MuJoCo scene, camera and projection), ``overlay``
(markers, caption, legend, time bar), ``api`` (the functions below), ``cli`` (``gait
render``, ``gait simulate --video``).
"""
from __future__ import annotations

from .api import frame_times, render, render_simulation
from .backend import RenderError, RenderParameterError, RenderUnavailableError, gl_backend
from .scene import CAMERAS

__all__ = [
    "RenderError",
    "RenderUnavailableError",
    "RenderParameterError",
    "render",
    "render_simulation",
    "frame_times",
    "gl_backend",
    "CAMERAS",
]
