"""Videos of patterns and simulations (gait.render, gait.video; issue 22).

The frames are read back from the encoded files (H.264 through imageio-ffmpeg, GIF through
Pillow), so the encoder is part of what is tested. The robot's pixels are found by rendering
the same video a second time with the robot's geometry invisible (alpha 0) and differencing:
what differs is the robot (the footprints, markers and caption are the same in both).
"""
from __future__ import annotations

import sys
from types import SimpleNamespace

import numpy as np
import pytest

import gait
import gait.video
from gait.video import backend, scene

imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
Image = pytest.importorskip("PIL.Image")

W, H = 192, 108  # low resolution keeps a 1 s render at about a second


@pytest.fixture(scope="module")
def walk():
    """A 4-step walk of gaitbot (12 s); at t = 3..4 s it is in full stride."""
    robot = gait.Robot.load("gaitbot")
    command = gait.WalkCommand.uniform(steps=4, step_length=0.15, step_width=0.19, apex_velocity=0.082)
    return gait.Generator(robot).generate(command)


@pytest.fixture(scope="module")
def leaning():
    """A 1.6 s standing pattern of gaitbot that leans the waist 16 cm forward over the toes
    (and 6 cm down): in MuJoCo it tips over."""
    simtest = pytest.importorskip("gait._sim_testing")
    pytest.importorskip("pinocchio")
    urdf, desc = gait.sim.resolve_robot(robot="gaitbot")
    return simtest.standing_sway(urdf, desc, duration=1.6, amplitude=(0.16, 0.0, -0.06))


def read_video(path) -> np.ndarray:
    if str(path).endswith(".gif"):
        im = Image.open(path)
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB")))
        return np.array(frames)
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    return np.array([np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in gen])


def invisible_robot(monkeypatch):
    """Renders with every geom but the floor at alpha 0 (MuJoCo then draws nothing of it)."""
    original = scene.visual_model

    def model(*args, **kwargs):
        m = original(*args, **kwargs)
        floor = m.geom("floor").id
        for i in range(m.ngeom):
            if i != floor:
                m.geom_rgba[i, 3] = 0.0
        return m

    monkeypatch.setattr(scene, "visual_model", model)


def test_one_second_render_frames_not_blank_and_robot_moves(walk, tmp_path, monkeypatch):
    """1 s of the walk at 10 fps from the fixed side camera: 11 frames (t = 3.0, 3.1, ...,
    4.0 s); every frame has contrast; the robot's pixels (the difference from the same video
    without the robot) cover a similar area in the first and last frame and their centroid
    moves right, the walking direction (+x) in the side view, by more than 4 px: the waist
    advances about 0.15 m in that second, 8 px at this scale, and a still robot would shift
    less than a pixel (compression noise)."""
    path = tmp_path / "walk.mp4"
    n = gait.render(walk, path, fps=10, size=(W, H), camera="side", start=3.0, stop=4.0)
    assert n == 11
    frames = read_video(path)
    assert frames.shape == (11, H, W, 3)
    for f in frames:
        assert f.std() > 20, "a blank frame"
        assert len(np.unique(f.reshape(-1, 3) // 16, axis=0)) > 20

    cameras = []
    with monkeypatch.context() as mp:
        invisible_robot(mp)
        draw = scene.Stage.draw

        def keep_camera(self, shot, camera):
            image, glcam = draw(self, shot, camera)
            fields = ("pos", "forward", "up", "frustum_near", "frustum_top", "frustum_bottom",
                      "frustum_center", "frustum_width")  # copied: the scene's camera is reused
            cameras.append((shot.qpos[0:3].copy(), SimpleNamespace(
                **{f: np.array(getattr(glcam, f)) for f in fields})))
            return image, glcam

        mp.setattr(scene.Stage, "draw", keep_camera)
        gait.render(walk, tmp_path / "empty.mp4", fps=10, size=(W, H), camera="side", start=3.0, stop=4.0)
    empty = read_video(tmp_path / "empty.mp4")
    assert empty.shape == frames.shape
    masks = np.abs(frames.astype(int) - empty.astype(int)).max(axis=3) > 40
    first, last = masks[0], masks[-1]
    area0, area1 = first.sum(), last.sum()
    assert area0 > 100 and area1 > 100, "the robot is not in the frame"
    assert 0.6 < area1 / area0 < 1.6, "not the same robot in both frames"
    cx0 = np.argwhere(first)[:, 1].mean()
    cx1 = np.argwhere(last)[:, 1].mean()
    advance = walk.q[400, 0] - walk.q[300, 0]
    assert advance > 0.1
    assert cx1 - cx0 > 4.0, f"robot centroid moved {cx1 - cx0:.1f} px"
    # The overlays' projection agrees with MuJoCo's rendering: the waist (the base origin,
    # inside the pelvis box) projects onto robot pixels in the first and the last frame.
    for k, mask in ((0, first), (len(cameras) - 1, last)):
        waist, glcam = cameras[k]
        (x, y), (xa, ya) = scene.project(glcam, np.array([waist, waist + [0.5, 0.0, 0.0]]), (W, H))
        i, j = int(round(y)), int(round(x))
        assert mask[i - 1:i + 2, j - 1:j + 2].any(), f"waist at ({x:.1f}, {y:.1f}) px, off the robot"
        i, j = int(round(ya)), int(round(xa))  # half a metre ahead of the waist: floor
        assert not mask[i - 1:i + 2, j - 1:j + 2].any()


def test_follow_camera_keeps_the_robot_in_frame_and_gif(walk, tmp_path):
    """The follow camera and a GIF through the CLI: 0.5 s at 10 fps gives 6 frames, and the
    robot (dark joints and soles: pixels darker than anything on the lit floor or in the sky)
    stays near the middle of the frame while it walks."""
    path = tmp_path / "walk.gif"
    from gait import cli

    assert cli.main(["render", "regular", "-o", str(path), "--fps", "10", "--size", f"{W}x{H}",
                     "--start", "4", "--stop", "4.5"]) == 0
    frames = read_video(path)
    assert len(frames) == 6
    for f in frames:
        body = f[H // 4: H - H // 8].max(axis=2) < 90
        assert body.sum() > 30
        cx = np.argwhere(body)[:, 1].mean()
        assert W * 0.25 < cx < W * 0.75


def test_simulation_video_shows_the_fall(leaning, tmp_path):
    """A standing pattern that leans the waist 16 cm forward over the toes: in MuJoCo (ideal
    mode) the robot tips over and the fall is detected (~1.24 s); the video ends 0.5 s after
    it (``hold``), shows the contact-force arrows while a sole carries load and the red fall
    banner at the end."""
    path = tmp_path / "fall.mp4"
    result = gait.video.render_simulation(leaning, path, fps=10, size=(W, H), camera="side",
                                          robot="gaitbot", hold=0.5)
    assert result.fell and 0.8 < result.fall_time < 1.6
    frames = read_video(path)
    expected = gait.video.frame_times(0.0, result.fall_time + 0.5, 10)
    assert len(frames) == len(expected)

    def red(f):  # the arrows, CoP cross and fall banner colour (225, 30, 30)
        return ((f[..., 0] > 170) & (f[..., 1] < 90) & (f[..., 2] < 90)).sum()

    assert red(frames[2]) > 10  # t = 0.2 s: standing, forces on both soles
    assert red(frames[-1]) > 300  # the banner


def test_gait_simulate_video_from_a_saved_pattern(leaning, tmp_path, capsys):
    """``gait simulate FILE.npz --video x.gif``: the leaning pattern saved with
    gait.sim.save_pattern, simulated (exit status 1: it falls) and filmed through the CLI;
    the GIF ends 1 s after the fall the summary prints (the default ``hold``)."""
    from gait import cli

    gait.sim.save_pattern(leaning, tmp_path / "lean.npz")
    video = tmp_path / "lean.gif"
    assert cli.main(["simulate", str(tmp_path / "lean.npz"), "--video", str(video), "--fps", "10",
                     "--size", f"{W}x{H}", "--camera", "side"]) == 1
    frames = read_video(video)
    out = capsys.readouterr().out
    fall = float(out.split("fell: yes at t = ")[1].split()[0])
    assert len(frames) == len(gait.video.frame_times(0.0, fall + 1.0, 10))


def test_missing_encoder_names_the_package(walk, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import raises ImportError
    match = r"imageio-ffmpeg.*pip install 'gait\[render\]'"
    with pytest.raises(gait.RenderUnavailableError, match=match) as err:
        gait.render(walk, tmp_path / "x.mp4", size=(W, H), start=3.0, stop=3.1)
    assert isinstance(err.value, gait.GaitError) and isinstance(err.value, ImportError)
    assert not (tmp_path / "x.mp4").exists()
    monkeypatch.setitem(sys.modules, "PIL", None)
    with pytest.raises(gait.RenderUnavailableError, match="Pillow"):
        gait.render(walk, tmp_path / "x.gif", size=(W, H), start=3.0, stop=3.1)


def test_missing_gl_backend_says_what_was_tried(walk, tmp_path, monkeypatch):
    """Every back end failing (the probe monkeypatched): the error names each MUJOCO_GL value
    tried, in order (the user's first), why it failed, and what to install."""
    reasons = {"egl": "OSError: libEGL.so.1: cannot open shared object file",
               "osmesa": "OpenGL.error.NullFunctionError: OSMesaCreateContextExt",
               "glfw": "mujoco.FatalError: gladLoadGL error"}
    monkeypatch.setattr(backend, "_probe", lambda name: reasons[name])
    monkeypatch.setattr(backend, "_backend", None)
    monkeypatch.setenv("MUJOCO_GL", "glfw")
    with pytest.raises(gait.RenderUnavailableError) as err:
        gait.render(walk, tmp_path / "x.mp4", size=(W, H))
    text = str(err.value)
    assert text.index("MUJOCO_GL=glfw") < text.index("MUJOCO_GL=egl") < text.index("MUJOCO_GL=osmesa")
    for reason in reasons.values():
        assert reason in text
    assert "scripts/system-deps.sh" in text and "libegl1" in text and "libosmesa6" in text
    assert isinstance(err.value, gait.GaitError)


def test_probe_reports_a_back_end_that_cannot_work():
    """The probe itself, in a subprocess: a MUJOCO_GL value MuJoCo rejects gives its reason;
    the back end in use passes."""
    assert "MUJOCO_GL" in backend._probe("nonsense")
    assert backend._probe(gait.video.gl_backend()) is None


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"camera": "front"}, r"camera = 'front'; expected one of follow, side, top"),
        ({"fps": 0}, r"fps = 0 is out of range; expected 1 to 120"),
        ({"size": (8, 8)}, r"size = \(8, 8\) is out of range; expected width 16 to 3840"),
        ({"speed": 0.0}, r"speed = 0.0 is out of range"),
        ({"start": 5.0, "stop": 4.0}, r"start = 5.0, stop = 4.0: expected 0 <= start < stop <= 11.98"),
    ],
)
def test_bad_options_are_parameter_errors(walk, tmp_path, kwargs, match):
    with pytest.raises(gait.RenderParameterError, match=match) as err:
        gait.render(walk, tmp_path / "x.mp4", **kwargs)
    assert isinstance(err.value, gait.ParameterError) and isinstance(err.value, ValueError)


def test_unknown_suffix(walk, tmp_path):
    with pytest.raises(gait.RenderParameterError, match=r"suffix '.avi'.*\.mp4.*\.gif"):
        gait.render(walk, tmp_path / "x.avi")


def test_unwritable_output_is_an_output_error(walk, tmp_path):
    with pytest.raises(gait.OutputError, match="does not exist") as err:
        gait.render(walk, tmp_path / "missing" / "x.mp4")
    assert isinstance(err.value, OSError)


def test_missing_mujoco_names_the_extra(walk, tmp_path, monkeypatch):
    import importlib.util

    find_spec = importlib.util.find_spec
    def no_mujoco(name, *args):
        return None if name == "mujoco" else find_spec(name, *args)

    monkeypatch.setattr(importlib.util, "find_spec", no_mujoco)
    monkeypatch.setattr(backend, "_backend", None)
    with pytest.raises(gait.RenderUnavailableError, match=r"needs MuJoCo.*gait\[render\]"):
        gait.render(walk, tmp_path / "x.mp4")
