"""The nominal posture as the generator sees it, checked against Pinocchio.

The generator starts every walk in the description's nominal posture with the CoM of the
robot over the midpoint of the soles at the stated LIPM height; these tests compute that with
gait's own kinematics (``Robot.nominal_configuration``, ``Robot.com``, frame placements) and
with Pinocchio on the same URDF. Tolerances: 1e-9 m, the issue's, far above round-off
(~1e-15 m) and far below any modelling error (a wrong joint sign moves the CoM by mm).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]

import gait


def _pin_model():
    urdf = gait.models_dir() / "gaitbot.urdf"
    return pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())


def test_nominal_com_over_the_sole_midpoint_at_the_stated_height() -> None:
    robot = gait.Robot.load("gaitbot")
    q = robot.nominal_configuration
    assert q.shape == (robot.nq,)
    left = robot.frame_placement(q, "l_sole")
    right = robot.frame_placement(q, "r_sole")
    # Soles flat on the ground, symmetric about the origin at the stated separation.
    for sole in (left, right):
        assert np.allclose(sole[:3, :3], np.eye(3), atol=1e-12)
        assert abs(sole[2, 3]) < 1e-12
    assert abs(left[1, 3] - right[1, 3] - robot.foot_separation) < 1e-12
    com = robot.com(q)
    mid = 0.5 * (left[:3, 3] + right[:3, 3])
    assert np.all(np.abs(com[:2] - mid[:2]) < 1e-9), com - mid
    assert abs(com[2] - robot.com_height) < 1e-9


def test_nominal_com_matches_pinocchio() -> None:
    robot = gait.Robot.load("gaitbot")
    model = _pin_model()
    data = model.createData()
    q = robot.nominal_configuration
    assert list(model.names)[2:] == robot.joint_names
    ref = pin.centerOfMass(model, data, q)
    assert np.all(np.abs(robot.com(q) - ref) < 1e-9)
    assert abs(pin.computeTotalMass(model) - robot.mass) < 1e-9 * robot.mass
