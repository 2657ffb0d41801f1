"""The scene MuJoCo draws: the robot's visual model on a checker floor, the footprints and
the connection of a regeneration as floor geometry, the camera of every frame, and the
projection of world points into the image (for the overlays)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping, Tuple

import numpy as np

from .backend import RenderParameterError, mujoco
from .shots import Shot, Story

#: RGBA of the footprints: left, right, and a step the regeneration placed.
LEFT, RIGHT, NEW = (0.30, 0.55, 0.95, 0.85), (0.25, 0.75, 0.40, 0.85), (1.0, 0.55, 0.10, 0.9)
#: RGBA of the disc that marks where a regeneration's new plan joins.
CONNECTION_DISC = (0.8, 0.15, 0.8, 0.9)
#: Camera names: ``follow`` a three-quarter view that tracks the walk (the waist path
#: smoothed over ``FOLLOW_SMOOTHING`` s), ``side`` and ``top`` fixed views that frame the
#: whole walk.
CAMERAS = ("follow", "side", "top")
#: s, half width of the moving average of the waist path that the follow camera aims at
#: (longer than a step, so the camera does not sway with the lateral CoM motion).
FOLLOW_SMOOTHING = 0.8


def visual_model(urdf_path: Path, description: Mapping[str, Any], size: Tuple[int, int]) -> Any:
    """The robot with its URDF geometry (gait.sim's physics model discards the visual
    geoms), a free joint named ``base`` on the base link as in :func:`gait.sim.build_model`,
    a checker floor (0.5 m squares), a sun light (no shadows: on llvmpipe they speckle) and
    an off-screen buffer of ``size``."""
    mj = mujoco()
    spec = mj.MjSpec.from_file(str(urdf_path))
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
    spec.add_texture(name="sky", type=mj.mjtTexture.mjTEXTURE_SKYBOX,
                     builtin=mj.mjtBuiltin.mjBUILTIN_GRADIENT, width=64, height=64,
                     rgb1=[0.78, 0.86, 0.95], rgb2=[0.98, 0.98, 1.0])
    spec.add_texture(name="floor", type=mj.mjtTexture.mjTEXTURE_2D,
                     builtin=mj.mjtBuiltin.mjBUILTIN_CHECKER, width=256, height=256,
                     rgb1=[0.93, 0.93, 0.91], rgb2=[0.85, 0.86, 0.87],
                     mark=mj.mjtMark.mjMARK_EDGE, markrgb=[0.62, 0.62, 0.62])
    mat = spec.add_material(name="floor", texrepeat=[1.0, 1.0], texuniform=True, reflectance=0.0)
    mat.textures[mj.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    spec.worldbody.add_geom(name="floor", type=mj.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05],
                            material="floor", contype=0, conaffinity=0)
    spec.worldbody.add_light(name="sun", type=mj.mjtLightType.mjLIGHT_DIRECTIONAL,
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


def _mat_z(yaw: float) -> np.ndarray:
    """The rotation by ``yaw`` (rad) about z, row-major as MuJoCo's 9-vectors."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0])


class Camera:
    """The free camera of every frame: ``follow`` aims at the smoothed waist path from a
    three-quarter view; ``side`` and ``top`` frame the footprints and the waist path.

    ``times`` (s) and ``base_xy`` (m) the waist path, ``height`` (m) the robot's,
    ``extent`` the (min, max) corners of what a fixed view frames, ``aspect`` width over
    height, ``fovy`` the vertical field of view (deg)."""

    def __init__(self, kind: str, times: np.ndarray, base_xy: np.ndarray, height: float,
                 extent: np.ndarray, aspect: float, fovy: float) -> None:
        mj = mujoco()
        self.kind, self.times, self.height = kind, times, height
        self.cam = mj.MjvCamera()
        self.cam.type = mj.mjtCamera.mjCAMERA_FREE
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

    def at(self, t: float) -> Any:
        """The MjvCamera aimed for time ``t`` (s)."""
        k = int(np.clip(np.searchsorted(self.times, t), 0, len(self.times) - 1))
        x, y = self.path[k]
        z = 0.5 * self.height if self.kind != "top" else 0.0
        self.cam.lookat[:] = [x, y, z]
        return self.cam


class Stage:
    """The renderer, the robot's visual model (``m``, ``d``) and the footprints as floor
    geometry."""

    def __init__(self, urdf_path: Path, description: Mapping[str, Any], size: Tuple[int, int],
                 story: Story) -> None:
        self.mujoco = mujoco()
        self.m = visual_model(urdf_path, description, size)
        self.d = self.mujoco.MjData(self.m)
        self.size = size
        self.story = story
        self.renderer = self.mujoco.Renderer(self.m, int(size[1]), int(size[0]), max_geom=4000)

    def close(self) -> None:
        self.renderer.close()

    def dim_for_top_view(self) -> None:
        """A narrow view from far away (nearly orthographic), lit less: seen from above the
        floor faces both lights and would saturate."""
        self.m.vis.global_.fovy = 12.0
        self.m.vis.headlight.diffuse[:] = 0.15
        self.m.light_diffuse[:] = 0.45

    def robot_height(self, qpos: np.ndarray) -> float:
        """m, the top of the robot's geometry above the floor in state ``qpos``."""
        self.d.qpos[:] = qpos
        self.mujoco.mj_kinematics(self.m, self.d)
        self.mujoco.mj_camlight(self.m, self.d)
        floor = self.m.geom("floor").id
        top = [self.d.geom_xpos[i, 2] + self.m.geom_rbound[i] for i in range(self.m.ngeom) if i != floor]
        return float(max(top)) if top else 1.0

    def draw(self, shot: Shot, camera: Any) -> Tuple[np.ndarray, Any]:
        """The rendered image and the scene's GL camera (for projecting overlays)."""
        mj = self.mujoco
        self.d.qpos[:] = shot.qpos
        mj.mj_kinematics(self.m, self.d)
        mj.mj_camlight(self.m, self.d)  # the sun's direction
        r = self.renderer
        r.update_scene(self.d, camera)
        scene = r.scene
        sl, sw = self.story.sole
        for x, y, yaw, side, new in self.story.footprints:
            if scene.ngeom >= scene.maxgeom:
                break
            rgba = NEW if new else (LEFT if side == "left" else RIGHT)
            mj.mjv_initGeom(scene.geoms[scene.ngeom], mj.mjtGeom.mjGEOM_BOX,
                            np.array([sl / 2, sw / 2, 0.0008]), np.array([x, y, 0.0008]),
                            _mat_z(yaw), np.array(rgba, dtype=np.float32))
            scene.ngeom += 1
        if self.story.connection_point is not None and scene.ngeom < scene.maxgeom:
            cx, cy = self.story.connection_point
            mj.mjv_initGeom(scene.geoms[scene.ngeom], mj.mjtGeom.mjGEOM_CYLINDER,
                            np.array([0.05, 0.0, 0.002]), np.array([cx, cy, 0.002]),
                            np.eye(3).ravel(), np.array(CONNECTION_DISC, dtype=np.float32))
            scene.ngeom += 1
        return r.render(), scene.camera[0]


def project(glcam: Any, points: np.ndarray, size: Tuple[int, int]) -> np.ndarray:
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
