"""The public functions: :func:`render` (a pattern played as planned) and
:func:`render_simulation` (a MuJoCo simulation of it), and :func:`frame_times`, the times
their frames show."""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Mapping, Optional, Tuple, Union

import numpy as np

from .. import sim as _sim
from .._gait import OutputError
from .backend import RenderParameterError, gl_backend
from .overlay import Painter
from .scene import CAMERAS, Camera, Stage
from .shots import Plan, Shot, Story, simulate_recorded
from .writer import Writer, check_encoder, video_format

PathLike = Union[str, "os.PathLike[str]"]


def _check_options(path: PathLike, fps: float, size: Tuple[int, int], camera: str,
                   speed: float) -> Tuple[Path, float, Tuple[int, int]]:
    """The output path, fps and (width, height) checked, or the error naming the option."""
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
    video_format(path)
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


def _span(plan: Plan, start: Optional[float], stop: Optional[float]) -> Tuple[float, float]:
    t0, t1 = float(plan.t[0]), float(plan.t[-1])
    a = t0 if start is None else float(start)
    b = t1 if stop is None else float(stop)
    if not (t0 - 1e-9 <= a < b <= t1 + 1e-9):
        raise RenderParameterError(f"start = {start!r}, stop = {stop!r}: expected "
                                   f"{t0:g} <= start < stop <= {t1:g} s (the pattern's times)")
    return a, b


@dataclass
class _Take:
    """Everything a video is made with, checked and built before the first frame."""

    path: Path
    fps: float
    size: Tuple[int, int]
    stage: Stage
    plan: Plan
    story: Story
    camera: Camera

    def film(self, shots: Iterator[Shot]) -> int:
        """Draws, paints and writes ``shots``; returns the number of frames written."""
        painter = Painter(self.size, self.story)
        writer = Writer(self.path, self.fps, self.size)
        for shot in shots:
            image, glcam = self.stage.draw(shot, self.camera.at(shot.t))
            writer.append(painter.paint(image, shot, glcam))
        writer.close()
        return writer.frames


def _setup(pattern: Any, path: PathLike, fps: float, size: Tuple[int, int], camera: str,
           speed: float, where: Mapping[str, Any], start: Optional[float], stop: Optional[float],
           title: Optional[str], mode: str) -> _Take:
    """The options checked, the packages and GL back end found, the robot resolved (``where``:
    robot, urdf_path, description) and the scene built. The caller closes the stage."""
    path, fps, size = _check_options(path, fps, size, camera, speed)
    gl_backend()
    check_encoder(path)
    try:
        urdf_path, description = _sim.resolve_robot(pattern, **where)
    except _sim.SimError as exc:
        raise RenderParameterError(str(exc)) from exc
    story = Story(title=title or "",
                  robot=str(description.get("name", "")) or urdf_path.stem, t0=0.0, t1=0.0,
                  footprints=[], sole=(0.2, 0.1), mode=mode, speed=float(speed))
    stage = Stage(urdf_path, description, size, story)
    if camera == "top":
        stage.dim_for_top_view()
    try:
        plan = Plan(pattern, stage.m, urdf_path, description)
        story.t0, story.t1 = _span(plan, start, stop)
        story.sole = plan.sole
        story.footprints = plan.footprints(stage.m, stage.d)
        story.connection = plan.connection
        if plan.connection is not None:
            story.connection_point = plan.qpos(plan.connection)[plan.base:plan.base + 2]
        story.weight = float(stage.m.body_subtreemass[0]) * _sim.GRAVITY
        base_xy = plan.q[:, 0:2]
        feet = np.array([f[:2] for f in story.footprints]) if story.footprints else base_xy
        pts = np.vstack([base_xy, feet])
        height = stage.robot_height(plan.qpos(plan.t[0]))
        cam = Camera(camera, plan.t, base_xy, height, np.array([pts.min(0), pts.max(0)]),
                     size[0] / size[1], stage.m.vis.global_.fovy)
        return _Take(path, fps, size, stage, plan, story, cam)
    except BaseException:
        stage.close()
        raise


def render(pattern: Any, path: PathLike, *, fps: float = 30, size: Tuple[int, int] = (960, 540),
           camera: str = "follow", robot: Any = None, urdf_path: Optional[PathLike] = None,
           description: Optional[Mapping[str, Any]] = None, title: Optional[str] = None,
           start: Optional[float] = None, stop: Optional[float] = None, speed: float = 1.0) -> int:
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
    take = _setup(pattern, path, fps, size, camera, speed, where, start, stop, title, "as planned")
    try:
        times = frame_times(take.story.t0, take.story.t1, take.fps, speed)
        return take.film(take.plan.shot(float(t)) for t in times)
    finally:
        take.stage.close()


def render_simulation(pattern: Any, path: PathLike, *, mode: str = "ideal",
                      feedforward: bool = True, fps: float = 30,
                      size: Tuple[int, int] = (960, 540), camera: str = "follow", robot: Any = None,
                      urdf_path: Optional[PathLike] = None,
                      description: Optional[Mapping[str, Any]] = None, title: Optional[str] = None,
                      speed: float = 1.0, hold: float = 1.0) -> _sim.SimResult:
    """Simulate ``pattern`` in MuJoCo (:func:`gait.sim.simulate` with ``mode`` and
    ``feedforward``) and write a video of the simulated robot to ``path``, with the measured
    CoP, the ground reaction force under each sole in contact, and a fall as it happens: the
    simulation ends when the fall is detected, and the last state is shown ``hold`` more
    seconds under a banner. Other options as :func:`render`. Returns the
    :class:`gait.sim.SimResult`.
    """
    label = f"MuJoCo {mode}" + (f", feed-forward {'on' if feedforward else 'off'}" if mode == "servo" else "")
    where = dict(robot=robot, urdf_path=urdf_path, description=description)
    take = _setup(pattern, path, fps, size, camera, speed, where, None, None, title, label)
    try:
        run = simulate_recorded(pattern, mode=mode, feedforward=feedforward, **where)
        result = run.result
        story = take.story
        if result.fall_time is not None:  # set exactly when result.fell
            story.fall = float(result.fall_time)
            story.t1 = story.fall + hold  # may outlast the pattern
        times = frame_times(story.t0, story.t1, take.fps, speed)
        take.film(run.shots(take.plan, times, take.stage.m, story.fall))
        return result
    finally:
        take.stage.close()
