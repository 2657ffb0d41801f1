"""The multibody algorithms against Pinocchio (an independent implementation) on TALOS and the
bundled gaitbot, at 1000 random states each: CoM, centroidal momentum rate, every frame
placement, and the multibody ZMP. Then bad input: typed exceptions, never a panic.

Reference ZMP. Pinocchio has no ZMP function; we build it from two of its algorithms.

1. Centroidal route: ``pin.computeCentroidalMomentumTimeVariation`` gives the CoM ``c`` and
   ``dh_G = (dP/dt, dL_G/dt)`` (world axes, about the CoM). Newton and Euler for the whole
   robot give the total contact wrench: ``f = dP/dt - m g`` and, about the CoM,
   ``n_G = dL_G/dt`` (gravity acts at the CoM), so about the world origin
   ``n_O = n_G + c x f``.
2. RNEA route: ``pin.rnea(q, v, a)[:6]`` is the wrench the free-flyer joint must supply, i.e.
   the total external (contact) wrench, expressed in the base frame at the base origin:
   ``f = R f_b`` and ``n_O = R n_b + p x f`` with ``(p, R)`` the base placement.

The ZMP on the plane ``z = 0`` is where the moment of the contact wrench has no horizontal
part: ``n_O - z x f`` with ``z = (p_x, p_y, 0)`` gives ``p_x = -n_y / f_z``,
``p_y = n_x / f_z``. The two routes must agree with each other (a check of the derivation) and
with ours.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Dict, Tuple

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]
import pytest

import gait
from _support import talos_urdf

REPO = Path(__file__).resolve().parent.parent
N_STATES = 1000
RTOL = 1e-9


def talos_robot(urdf: Path) -> "gait.Robot":
    return gait.Robot.from_urdf(
        urdf,
        base_link="base_link",
        left_sole="left_sole_link",
        right_sole="right_sole_link",
        sole_length=0.2,
        sole_width=0.1,
        left_leg=[f"leg_left_{k}_joint" for k in range(1, 7)],
        right_leg=[f"leg_right_{k}_joint" for k in range(1, 7)],
        foot_separation=0.2,
        com_height=0.857659,  # this posture's CoM height, standing (checked to 1 mm)
        nominal_joints={"leg_left_4_joint": 0.6, "leg_right_4_joint": 0.6},
        max_stride=0.3,
        min_step_width=0.15,
        max_step_width=0.35,
    )


@pytest.fixture(scope="module", params=["talos", "gaitbot"])
def robots(request: pytest.FixtureRequest) -> Tuple[str, "gait.Robot", pin.Model]:
    if request.param == "talos":
        urdf = talos_urdf()
        robot = talos_robot(urdf)
    else:
        urdf = REPO / "models" / "gaitbot.urdf"
        robot = gait.Robot.load("gaitbot")
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    return request.param, robot, model


def random_states(
    model: pin.Model, n: int, seed: int = 0
) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = np.empty((n, model.nq))
    q[:, :3] = rng.uniform(-1.0, 1.0, (n, 3)) + np.array([0.0, 0.0, 1.0])
    quat = rng.normal(size=(n, 4))
    q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    q[:, 7:] = rng.uniform(lo, hi, (n, model.nq - 7))
    v = rng.uniform(-2.0, 2.0, (n, model.nv))
    a = rng.uniform(-2.0, 2.0, (n, model.nv))
    return q, v, a


def zmp_of(force: np.ndarray, moment: np.ndarray) -> np.ndarray:
    return np.array([-moment[1] / force[2], moment[0] / force[2]])


def pinocchio_reference(
    model: pin.Model, q: np.ndarray, v: np.ndarray, a: np.ndarray
) -> Dict[str, np.ndarray]:
    data = model.createData()
    mass = pin.computeTotalMass(model)
    g = model.gravity.linear
    out: Dict[str, list] = {"com": [], "dhg": [], "zmp": [], "zmp_rnea": []}
    for qk, vk, ak in zip(q, v, a):
        pin.computeCentroidalMomentumTimeVariation(model, data, qk, vk, ak)
        c = data.com[0].copy()
        dhg = data.dhg.vector.copy()
        f = dhg[:3] - mass * g
        n_o = dhg[3:] + np.cross(c, f)
        out["com"].append(c)
        out["dhg"].append(dhg)
        out["zmp"].append(zmp_of(f, n_o))
        tau = pin.rnea(model, data, qk, vk, ak)
        base = data.oMi[1]
        f_w = base.rotation @ tau[:3]
        n_w = base.rotation @ tau[3:6] + np.cross(base.translation, f_w)
        out["zmp_rnea"].append(zmp_of(f_w, n_w))
    return {k: np.array(val) for k, val in out.items()}


def max_rel_error(ours: np.ndarray, ref: np.ndarray) -> float:
    """Largest ``|ours - ref| / max(1, |ref|)`` over the rows (norms over the last axes)."""
    ours = ours.reshape(len(ours), -1)
    ref = ref.reshape(len(ref), -1)
    err = np.linalg.norm(ours - ref, axis=1)
    scale = np.maximum(1.0, np.linalg.norm(ref, axis=1))
    return float(np.max(err / scale))


def test_joint_order_matches_pinocchio(robots) -> None:
    _, robot, model = robots
    assert robot.nq == model.nq and robot.nv == model.nv
    assert robot.joint_names == list(model.names)[2:]


def test_com_momentum_rate_and_zmp_match_pinocchio(robots) -> None:
    name, robot, model = robots
    q, v, a = random_states(model, N_STATES, seed=1)
    ref = pinocchio_reference(model, q, v, a)
    # The two Pinocchio routes agree: the derivation of the reference is right.
    assert max_rel_error(ref["zmp"], ref["zmp_rnea"]) < RTOL
    errors = {
        "com": max_rel_error(robot.com(q), ref["com"]),
        "dhg": max_rel_error(robot.centroidal_momentum_rate(q, v, a), ref["dhg"]),
        "zmp": max_rel_error(robot.multibody_zmp(q, v, a), ref["zmp"]),
    }
    # Single-state calls agree with the batch.
    for k in range(0, N_STATES, 97):
        np.testing.assert_array_equal(
            robot.multibody_zmp(q[k], v[k], a[k]), robot.multibody_zmp(q, v, a)[k]
        )
        np.testing.assert_array_equal(robot.com(q[k]), robot.com(q[k : k + 1])[0])
    print(f"\n{name}: max relative errors vs Pinocchio over {N_STATES} states: {errors}")
    for key, err in errors.items():
        assert err < RTOL, f"{name} {key}: {err}"


def test_every_frame_placement_matches_pinocchio(robots) -> None:
    name, robot, model = robots
    data = model.createData()
    q, _, _ = random_states(model, N_STATES, seed=2)
    names = robot.frame_names
    ids = [model.getFrameId(n, pin.FrameType.BODY) for n in names]
    assert all(i < model.nframes for i in ids), "every frame is a Pinocchio body frame"
    worst = 0.0
    for qk in q:
        ours = robot.frame_placements(qk)
        pin.framesForwardKinematics(model, data, qk)
        ref = np.array([data.oMf[i].homogeneous for i in ids])
        worst = max(worst, max_rel_error(ours, ref))
    # The single-frame method, batched.
    sole = "l_sole" if name == "gaitbot" else "left_sole_link"
    batch = robot.frame_placement(q, sole)
    sole_id = model.getFrameId(sole, pin.FrameType.BODY)
    ref = []
    for qk in q:
        pin.framesForwardKinematics(model, data, qk)
        ref.append(data.oMf[sole_id].homogeneous)
    worst = max(worst, max_rel_error(batch, np.array(ref)))
    print(f"\n{name}: max relative error of {len(names)} frame placements: {worst:.2e}")
    assert worst < RTOL


# ---- bad input ----


@pytest.fixture(scope="module")
def gaitbot() -> "gait.Robot":
    return gait.Robot.load("gaitbot")


def standing(robot: "gait.Robot") -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    q = np.zeros(robot.nq)
    q[2] = 0.8
    q[6] = 1.0
    return q, np.zeros(robot.nv), np.zeros(robot.nv)


def test_bad_shapes_are_parameter_errors(gaitbot) -> None:
    q, v, a = standing(gaitbot)
    with pytest.raises(gait.ParameterError, match=r"q has shape \[36\], expected \(37,\)"):
        gaitbot.multibody_zmp(q[:-1], v, a)
    with pytest.raises(gait.ParameterError, match="v has shape"):
        gaitbot.multibody_zmp(q, v[:3], a)
    with pytest.raises(gait.ParameterError, match="same number of rows"):
        gaitbot.multibody_zmp(np.stack([q, q]), np.stack([v] * 3), np.stack([a] * 3))
    with pytest.raises(gait.ParameterError, match="same number of rows"):
        gaitbot.multibody_zmp(np.stack([q, q]), v, a)
    with pytest.raises(gait.ParameterError):
        gaitbot.com(np.zeros((2, 3, 37)))
    with pytest.raises(gait.ParameterError, match="one configuration"):
        gaitbot.frame_placements(np.stack([q, q]))


def test_bad_values_are_parameter_errors(gaitbot) -> None:
    q, v, a = standing(gaitbot)
    bad = q.copy()
    bad[10] = np.nan
    with pytest.raises(gait.ParameterError, match=r"q\[10\] is not finite"):
        gaitbot.com(bad)
    badv = v.copy()
    badv[3] = np.inf
    with pytest.raises(gait.ParameterError, match=r"v\[3\] is not finite"):
        gaitbot.multibody_zmp(q, badv, a)
    unnormalised = q.copy()
    unnormalised[6] = 1.1
    with pytest.raises(gait.ParameterError, match="quaternion"):
        gaitbot.centroidal_momentum_rate(unnormalised, v, a)
    nearly = q.copy()
    nearly[6] = 1.0 + 1e-8  # within the 1e-6 tolerance: normalised
    np.testing.assert_allclose(gaitbot.com(nearly), gaitbot.com(q), atol=1e-15)
    falling = a.copy()
    falling[2] = -12.0  # faster than free fall: the ground would have to pull
    with pytest.raises(gait.ParameterError, match="no ZMP"):
        gaitbot.multibody_zmp(q, v, falling)
    # In a batch, the message names the sample.
    qs = np.stack([q, q, unnormalised])
    with pytest.raises(gait.ParameterError, match="sample 2"):
        gaitbot.multibody_zmp(qs, np.stack([v] * 3), np.stack([a] * 3))
    with pytest.raises(gait.ParameterError, match="unknown frame 'no_such_frame'"):
        gaitbot.frame_placement(q, "no_such_frame")


def test_bad_dtypes_are_parameter_errors(gaitbot) -> None:
    q, v, a = standing(gaitbot)
    with pytest.raises(gait.ParameterError, match="dtype complex128"):
        gaitbot.com(q.astype(complex))
    with pytest.raises(gait.ParameterError):
        gaitbot.com(np.array(["x"] * gaitbot.nq))
    with pytest.raises(gait.ParameterError):
        gaitbot.com("not an array")
    with pytest.raises(gait.ParameterError):
        gaitbot.com(None)
    # Lists, integer and float32 arrays are converted.
    assert gaitbot.com(list(q)).shape == (3,)
    qi = np.zeros(gaitbot.nq, dtype=np.int64)
    qi[6] = 1
    assert gaitbot.com(qi).shape == (3,)
    assert gaitbot.com(q.astype(np.float32)).shape == (3,)
    # Non-contiguous views are fine.
    big = np.zeros((2, 2 * gaitbot.nq))
    big[:, ::2] = q
    np.testing.assert_array_equal(gaitbot.com(big[:, ::2]), np.stack([gaitbot.com(q)] * 2))
