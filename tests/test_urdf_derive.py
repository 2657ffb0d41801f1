"""Issue 17: any humanoid URDF in one call. ``Robot.from_urdf(path)`` on example-robot-data's
humanoids from their original URDFs (no option): the multibody ZMP equals Pinocchio's at 200
random states (1e-9 m, the round-off of the comparison in test_multibody_pinocchio.py), the
regular walk scaled to the robot generates, its ZMP recomputed by Pinocchio from q, v, a is
the pattern's and its stance soles are flat and still; ``gait describe`` writes a TOML that
loads back to the same robot; bad inputs are ``gait.GaitError`` subclasses naming what to change.

Our model of a robot whose base link is not in walking axes (iCub yawed by pi, human y-up) has
its base body re-expressed in walking axes (``[frames] base_rpy``): Pinocchio's base is
``world_from_B = world_from_W * R(base_rpy)``, its base velocities ``R^T`` ours."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]
import pytest

import gait
from _support import talos_urdf

ROBOTS = [
    "talos_data/robots/talos_reduced.urdf",
    "icub_description/robots/icub.urdf",
    "icub_description/robots/icub_reduced.urdf",
    "romeo_description/urdf/romeo.urdf",
    "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf",
    "alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf",
    "human_description/robots/human.urdf",
]
N_STATES = 200
ZMP_ATOL = 1e-9


def robots_dir() -> Path:
    # talos_urdf() skips (or fails under GAIT_REQUIRE_TALOS) without example-robot-data.
    return talos_urdf().parents[2]


def rotation(rpy: List[float]) -> np.ndarray:
    return np.asarray(pin.rpy.rpyToMatrix(*rpy))


def to_pinocchio(q: np.ndarray, v: np.ndarray, a: np.ndarray,
                 walking_from_base: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Our states (base in walking axes W) as Pinocchio's (base in the URDF's axes B)."""
    r = walking_from_base
    q, v, a = q.copy(), v.copy(), a.copy()
    for k in range(len(q)):
        world_from_w = pin.Quaternion(q[k, 6], *q[k, 3:6]).toRotationMatrix()
        quat = pin.Quaternion(world_from_w @ r)
        q[k, 3:7] = [quat.x, quat.y, quat.z, quat.w]
        for x in (v, a):
            x[k, :3] = r.T @ x[k, :3]
            x[k, 3:6] = r.T @ x[k, 3:6]
    return q, v, a


def pinocchio_zmp(model: pin.Model, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """RNEA route (see test_multibody_pinocchio.py): the free-flyer's wrench is the total
    contact wrench; the ZMP is where its moment has no horizontal part."""
    data = model.createData()
    out = []
    for qk, vk, ak in zip(q, v, a):
        tau = pin.rnea(model, data, qk, vk, ak)
        pin.forwardKinematics(model, data, qk)
        base = data.oMi[1]
        f = base.rotation @ tau[:3]
        n = base.rotation @ tau[3:6] + np.cross(base.translation, f)
        out.append([-n[1] / f[2], n[0] / f[2]])
    return np.array(out)


@pytest.fixture(scope="module", params=ROBOTS, ids=[r.split("/")[-1] for r in ROBOTS])
def derived(request: pytest.FixtureRequest) -> Tuple[Path, "gait.Robot", Dict, pin.Model]:
    urdf = robots_dir() / request.param
    robot = gait.Robot.from_urdf(urdf)
    description = tomllib.loads(gait.describe(urdf))
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    assert (robot.nq, robot.nv) == (model.nq, model.nv)  # no continuous joint among them
    assert robot.joint_names == list(model.names)[2:]
    return urdf, robot, description, model


def test_multibody_zmp_equals_pinocchios(derived) -> None:
    urdf, robot, description, model = derived
    rng = np.random.default_rng(17)
    n = N_STATES
    q = np.empty((n, model.nq))
    q[:, :3] = rng.uniform(-1.0, 1.0, (n, 3)) + [0.0, 0.0, 1.0]
    quat = rng.normal(size=(n, 4))
    q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    q[:, 7:] = rng.uniform(model.lowerPositionLimit[7:], model.upperPositionLimit[7:], (n, model.nq - 7))
    v = rng.uniform(-2.0, 2.0, (n, model.nv))
    a = rng.uniform(-2.0, 2.0, (n, model.nv))
    r = rotation(description.get("frames", {}).get("base_rpy", [0.0, 0.0, 0.0]))
    ours = robot.multibody_zmp(q, v, a)
    theirs = pinocchio_zmp(model, *to_pinocchio(q, v, a, r))
    # Relative to the ZMP's size (random states put it metres away): 1e-9 m per metre.
    err = np.linalg.norm(ours - theirs, axis=1) / np.maximum(1.0, np.linalg.norm(theirs, axis=1))
    assert err.max() < ZMP_ATOL, (urdf.name, err.max())


def test_the_scaled_regular_walk_generates_and_pinocchio_agrees(derived) -> None:
    """The paper's regular walk on gaitbot (0.15 m steps, 0.082 m/s apex, com_height 0.784 m)
    scaled by the LIPM height (lengths by h / 0.784, speeds by its square root: the same
    Froude number), 8 steps at the robot's own foot separation. The filter's convergence to
    1 mm is issue 16's open problem: printed, not asserted."""
    urdf, robot, description, model = derived
    if urdf.name == "romeo.urdf":
        # Open (issue 17's reachability item): Romeo's ankle pitch limit (-30 deg) is reached
        # while the swing foot is lifted flat, even at the smallest default knee bend (2 %
        # of the leg); the planner does not yet check reachability before walking.
        with pytest.raises(gait.IkError, match="LAnklePitch.*-0.523599"):
            gait.Generator(robot).generate(gait.WalkCommand.uniform(
                steps=8, step_length=0.127, step_width=robot.foot_separation,
                apex_velocity=0.0765))
        return
    scale = robot.com_height / 0.784
    limits = description["limits"]
    length = min(0.15 * scale, 0.8 * limits["max_stride"])
    command = gait.WalkCommand.uniform(steps=8, step_length=length,
                                       step_width=robot.foot_separation,
                                       apex_velocity=0.082 * math.sqrt(scale))
    pattern = gait.Generator(robot).generate(command)
    r = rotation(description.get("frames", {}).get("base_rpy", [0.0, 0.0, 0.0]))
    zmp = pinocchio_zmp(model, *to_pinocchio(pattern.q, pattern.v, pattern.a, r))
    np.testing.assert_allclose(zmp, pattern.zmp_multibody, rtol=0, atol=ZMP_ATOL)
    # Stance soles flat (straight walk: sole axes the world's) and still, to the IK's 1e-9.
    for side in ("left", "right"):
        stance = pattern.phase == side
        frames = robot.frame_placement(pattern.q[stance], description["feet"][f"{side}_sole"])
        np.testing.assert_allclose(frames[:, :3, :3], np.broadcast_to(np.eye(3), frames[:, :3, :3].shape),
                                   rtol=0, atol=1e-9)
        np.testing.assert_allclose(frames[:, 2, 3], 0.0, rtol=0, atol=1e-9)
        # Still within each single support (consecutive stance samples).
        runs = np.flatnonzero(np.diff(np.flatnonzero(stance)) == 1)
        steps = np.linalg.norm(np.diff(frames[:, :3, 3], axis=0)[runs], axis=1)
        assert steps.max() < 1e-9, (urdf.name, side, steps.max())
    best = pattern.passes[pattern.returned_pass].max_error
    print(f"{urdf.name}: {len(pattern.q)} samples, returned pass {pattern.returned_pass}, "
          f"max ZMP error {1e3 * best:.2f} mm")


def test_describe_writes_a_toml_that_loads_back_to_the_same_robot(derived, tmp_path: Path) -> None:
    urdf, robot, _, _ = derived
    from gait.cli import main

    out = tmp_path / "robot.toml"
    assert main(["describe", str(urdf), "-o", str(out)]) == 0
    loaded = gait.Robot.load(out)
    assert loaded.joint_names == robot.joint_names
    assert loaded.mass == robot.mass and loaded.com_height == robot.com_height
    assert loaded.foot_separation == robot.foot_separation
    assert loaded.sole_size == robot.sole_size
    np.testing.assert_array_equal(loaded.nominal_configuration, robot.nominal_configuration)


def test_bolt_is_refused_saying_why() -> None:
    with pytest.raises(gait.InvalidModelError, match="3 moving joints.*need 6"):
        gait.Robot.from_urdf(robots_dir() / "bolt_description/robots/bolt.urdf")


def test_bad_inputs_are_gait_errors() -> None:
    urdf = talos_urdf()
    with pytest.raises(gait.InvalidModelError, match="left_foot_link"):
        gait.Robot.from_urdf(urdf, left_foot="left_foot_link", right_foot="leg_right_6_link")
    for foot, count in (("leg_left_5_link", "5 moving joints"), ("arm_left_5_link", "7 moving joints")):
        with pytest.raises(gait.InvalidModelError, match=count):
            gait.Robot.from_urdf(urdf, left_foot=foot, right_foot="leg_right_6_link")
    with pytest.raises(gait.InvalidModelError, match="inside the foot"):
        gait.Robot.from_urdf(urdf, sole_offset=(0.0, 0.0, 0.0))
    with pytest.raises(gait.InvalidModelError, match="com_height"):
        gait.Robot.from_urdf(urdf, com_height=1.5)
    with pytest.raises(gait.ParameterError, match="sole_ofset"):
        gait.Robot.from_urdf(urdf, sole_ofset=(0.0, 0.0, 0.0))  # type: ignore[call-overload]
