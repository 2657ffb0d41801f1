"""Omnidirectional walking (issue 14) against Pinocchio and MuJoCo.

For every bundled turning scenario on gaitbot:

* Pinocchio's forward kinematics of the sole frames from the pattern's ``q`` follows the planned
  feet (position and yaw, 1e-6: the IK solves the sole poses to round-off), the soles stay flat,
  and a sole on the ground neither slides nor turns;
* Pinocchio's ZMP recomputed from ``q, v, a`` (Newton-Euler of the whole robot through
  ``computeCentroidalMomentumTimeVariation``, as in ``test_multibody_pinocchio.py``) is within
  the filter's 1 mm tolerance of the reference at every sample outside the 0.2 s after a join
  (the printed figures say by how much each scenario meets it);
* every joint stays within its URDF limits;
* ``gait.sim``'s ideal playback in MuJoCo (joints driven exactly) does not fall and its CoP
  follows the reference within 1 mm RMS away from contact changes.

The planning checks (no overlap, the circle's closure, the join's C2) are the core's
(``crates/gait-core/tests/turning.rs``).
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]
import pytest

import gait
from _support import pinocchio_zmp

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "models" / "gaitbot.urdf"
TURNING = ["turn_in_place", "circle", "side_step", "walk_and_turn", "regen_turn"]


@pytest.fixture(scope="module")
def model() -> pin.Model:
    return pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())


@pytest.fixture(scope="module")
def patterns() -> dict:
    generator = gait.Generator(gait.Robot.load("gaitbot"))
    return {name: gait.Scenario.load(name).run(generator) for name in TURNING}


def _cases(patterns: dict):
    for name, runs in patterns.items():
        for label, p in runs.items():
            yield f"{name}/{label}", p


def _yaw(rotation: np.ndarray) -> float:
    return math.atan2(rotation[1, 0], rotation[0, 0])


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def test_the_turning_scenarios_are_bundled() -> None:
    assert set(TURNING) <= set(gait.Scenario.bundled())
    circle = gait.Scenario.load("circle").command
    assert len(circle) == 36 and all(s.turn == pytest.approx(math.pi / 18) for s in circle.steps)


def test_pinocchio_fk_of_the_soles_follows_the_planned_feet(patterns, model) -> None:
    data = model.createData()
    frames = [model.getFrameId(name) for name in ("l_sole", "r_sole")]
    for case, p in _cases(patterns):
        feet = (p.left_foot, p.right_foot)
        yaws = (p.left_foot_yaw[:, 0], p.right_foot_yaw[:, 0])
        pos_err = yaw_err = tilt = 0.0
        for k in range(len(p)):
            pin.framesForwardKinematics(model, data, p.q[k])
            for side, frame in enumerate(frames):
                placement = data.oMf[frame]
                pos_err = max(pos_err, float(np.abs(placement.translation - feet[side][k]).max()))
                yaw_err = max(yaw_err, abs(float(_wrap(_yaw(placement.rotation) - yaws[side][k]))))
                tilt = max(tilt, 1.0 - float(placement.rotation[2, 2]))
        print(f"{case}: sole FK vs plan {pos_err:.1e} m, {yaw_err:.1e} rad, tilt {tilt:.1e}")
        assert pos_err < 1e-6 and yaw_err < 1e-6 and tilt < 1e-9, case
        # A foot on the ground stays on its footstep: position and yaw.
        t = p.t
        for f in p.footsteps:
            side = 0 if f.side == "left" else 1
            on = (t >= f.touchdown) & (t <= f.liftoff)
            assert np.abs(feet[side][on] - f.position).max() < 1e-12
            assert np.abs(yaws[side][on] - f.yaw).max() < 1e-12


def test_pinocchio_zmp_from_q_v_a_follows_the_reference(patterns, model) -> None:
    for case, p in _cases(patterns):
        zmp = pinocchio_zmp(model, p)
        keep = np.ones(len(p), dtype=bool)
        if p.connection is not None:
            keep &= ~((p.t >= p.connection.time) & (p.t < p.connection.time + 0.2))
        err = np.linalg.norm(zmp - p.zmp_reference, axis=1)[keep]
        # Our multibody ZMP is Pinocchio's (test_multibody_pinocchio.py) on these states too.
        assert np.abs(zmp - p.zmp_multibody).max() < 1e-6, case
        print(f"{case}: Pinocchio ZMP vs reference max {1e3 * err.max():.3f} mm, "
              f"rms {1e3 * np.sqrt(np.mean(err ** 2)):.3f} mm")
        assert err.max() < 1e-3, case


def test_joints_stay_within_their_urdf_limits(patterns, model) -> None:
    lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    for case, p in _cases(patterns):
        q = p.q[:, 7:]
        assert np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9), case
        # The hips turn: the turning walks use the hip-yaw joints.
        if p.footsteps[-1].yaw != 0.0:
            assert np.abs(q[:, 0]).max() > 0.02, case


def test_pattern_orientations(patterns) -> None:
    """The waist yaw is the base's (q's quaternion, x y z w) and the mean of the feet yaws."""
    p = patterns["walk_and_turn"]["base"]
    quat = p.q[:, 3:7]
    base_yaw = 2.0 * np.arctan2(quat[:, 2], quat[:, 3])
    assert np.abs(quat[:, :2]).max() < 1e-12
    assert np.abs(_wrap(base_yaw - p.waist_yaw[:, 0])).max() < 1e-12
    assert np.abs(p.waist_yaw - 0.5 * (p.left_foot_yaw + p.right_foot_yaw)).max() < 1e-15
    assert p.footsteps[-1].yaw == pytest.approx(math.pi / 4)
    for a in (p.left_foot_yaw, p.right_foot_yaw, p.waist_yaw):
        assert a.shape == (len(p), 3) and not a.flags.writeable
    # Quaternions x y z w: the waist's is the base's in q; the feet's turn the sole frames.
    np.testing.assert_allclose(p.waist_orientation, quat, atol=1e-12)
    for o, yaw in ((p.left_foot_orientation, p.left_foot_yaw), (p.right_foot_orientation, p.right_foot_yaw)):
        assert o.shape == (len(p), 4)
        np.testing.assert_allclose(np.linalg.norm(o, axis=1), 1.0, atol=1e-15)
        np.testing.assert_allclose(2.0 * np.arctan2(o[:, 2], o[:, 3]), yaw[:, 0], atol=1e-12)


@pytest.mark.parametrize("name", TURNING)
def test_ideal_playback_in_mujoco(patterns, name) -> None:
    pytest.importorskip("mujoco")
    from gait import sim

    with (ROOT / "models" / "gaitbot.toml").open("rb") as f:
        desc = tomllib.load(f)
    p = list(patterns[name].values())[-1]
    res = sim.simulate(p, urdf_path=URDF, description=desc, mode="ideal")
    away = res.errors["reference"]["away"]
    print(f"{name}: MuJoCo ideal playback CoP vs reference {1e3 * away['rms']:.3f} mm RMS away "
          f"from contact changes; fell: {res.fell}")
    assert not res.fell
    assert away["rms"] < 1e-3, res.summary()


def test_plots_draw_rotated_footprints(patterns) -> None:
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.patches import Rectangle

    from gait import plot as gait_plot

    p = patterns["walk_and_turn"]["base"]
    fig = gait_plot.overview(p)
    angles = sorted({round(r.get_angle(), 9) for ax in fig.axes for r in ax.patches
                     if isinstance(r, Rectangle)})
    want = sorted({round(math.degrees(f.yaw), 9) for f in p.footsteps})
    assert want[-1] == pytest.approx(45.0) and set(want) <= set(angles), (want, angles)


def test_mcap_footprints_and_support_polygon_turn(patterns, tmp_path) -> None:
    import json
    from collections import defaultdict

    from mcap import reader as mcap_reader  # type: ignore[import-untyped]

    p = patterns["turn_in_place"]["base"]
    path = tmp_path / "turn.mcap"
    p.save_mcap(path)
    scenes = defaultdict(list)
    with open(path, "rb") as f:
        for _, channel, message in mcap_reader.make_reader(f).iter_messages(topics=["/scene"]):
            scenes[channel.topic].append(json.loads(message.data))
    k = len(p) - 1
    entities = {e["id"]: e for e in scenes["/scene"][k]["entities"]}
    for cube, f in zip(entities["footprints"]["cubes"], p.footsteps):
        o = cube["pose"]["orientation"]
        assert abs(o["x"]) < 1e-15 and abs(o["y"]) < 1e-15
        assert 2.0 * math.atan2(o["z"], o["w"]) == pytest.approx(f.yaw, abs=1e-12)
    # At the end both feet stand at 90 degrees: the polygon's edges are turned too.
    pts = np.array([[q["x"], q["y"]] for q in entities["support_polygon"]["lines"][0]["points"]])
    length, width = p.sole_size
    assert np.ptp(pts[:, 1]) == pytest.approx(length, abs=1e-9)


def test_bad_turning_commands_are_parameter_errors() -> None:
    generator = gait.Generator(gait.Robot.load("gaitbot"))

    def walk(turn: float, width: float = 0.19, steps: int = 4) -> gait.WalkCommand:
        step = gait.Step(length=0.02, width=width, apex_velocity=0.018, turn=turn)
        return gait.WalkCommand([step] * steps, first_swing="left")

    with pytest.raises(gait.ParameterError, match=r"step 0: turn = 1.3 is invalid: expected a number in \[-1.2, 1.2\]"):
        generator.generate(walk(1.3))
    with pytest.raises(gait.ParameterError, match=r"step 0: the swing sole where it lands overlaps the stance sole by"):
        generator.generate(walk(-1.0, width=0.14, steps=1))
    with pytest.raises(gait.ParameterError, match="turn = nan is not finite"):
        gait.Step(length=0.02, width=0.19, apex_velocity=0.018, turn=float("nan"))
    with pytest.raises(gait.ParameterError, match="length = -0.1 and apex_velocity = 0.018 contradict"):
        gait.Step(length=-0.1, width=0.19, apex_velocity=0.018, turn=0.1)
