"""The pattern's joint torques and sole wrenches against Pinocchio's RNEA (an independent
implementation) over the whole regular walk of the paper, on gaitbot and TALOS.

For every sample, ``pinocchio.rnea(model, data, q, v, a, fext)`` with the pattern's two sole
wrenches as external forces must give the pattern's ``tau`` on the actuated joints, and zero on
the free-flyer (the wrenches carry the whole robot: they sum to the total contact wrench).
Pinocchio takes each external force in the local frame of the joint whose body carries it; the
pattern's wrench is in world axes about the sole frame's origin ``o``, so it is moved to the
world origin (``n_O = n + o x f``) and then into the joint frame (``oMi.actInv``).

Tolerance 1e-9 N m: the torques are of order 1e2 N m and both sides are double precision
recursions over ~30 bodies, so round-off is ~1e-12; a wrong wrench, frame or sign is off by
1e-3 N m or more.

Then the contact properties the Python user relies on: normal forces non-negative, the swing
foot's wrench zero, each loaded foot's CoP inside its sole, and no effort limit exceeded on the
regular walk (with the limits read from the URDF by Pinocchio).
"""

from __future__ import annotations

from pathlib import Path
from typing import Tuple

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]
import pytest

import gait
from _support import talos_urdf

REPO = Path(__file__).resolve().parent.parent
TOLERANCE = 1e-9
SOLES = {"gaitbot": ("l_sole", "r_sole"), "talos": ("left_sole_link", "right_sole_link")}


@pytest.fixture(scope="module", params=["gaitbot", "talos"])
def walk(request: pytest.FixtureRequest) -> Tuple[str, gait.Pattern, pin.Model]:
    if request.param == "talos":
        urdf = talos_urdf()
    else:
        urdf = REPO / "models" / "gaitbot.urdf"
    robot = gait.Robot.load(request.param)
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    pattern = gait.Generator(robot).generate(gait.WalkCommand.uniform(
        steps=14, step_length=0.15, step_width=0.19, apex_velocity=0.082
    ))
    return request.param, pattern, model


def test_torques_match_pinocchio_rnea_with_the_sole_wrenches(walk) -> None:
    name, pattern, model = walk
    data = model.createData()
    assert list(model.names)[2:] == pattern.joint_names
    frames = [model.getFrameId(s) for s in SOLES[name]]
    joints = [model.frames[f].parentJoint for f in frames]
    q, v, a, tau = pattern.q, pattern.v, pattern.a, pattern.tau
    wrenches = (pattern.left_wrench, pattern.right_wrench)
    worst, worst_base = 0.0, 0.0
    for k in range(len(pattern)):
        pin.framesForwardKinematics(model, data, q[k])
        fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            fext.append(pin.Force.Zero())
        for side in range(2):
            w = wrenches[side][k]
            o = data.oMf[frames[side]].translation
            about_origin = pin.Force(w[:3], w[3:] + np.cross(o, w[:3]))
            local = data.oMi[joints[side]].actInv(about_origin)
            fext[joints[side]] = fext[joints[side]] + local
        ref = pin.rnea(model, data, q[k], v[k], a[k], fext)
        worst = max(worst, float(np.abs(ref[6:] - tau[k]).max()))
        worst_base = max(worst_base, float(np.abs(ref[:6]).max()))
    print(f"{name}: |tau - rnea| <= {worst:.2e} N m, base {worst_base:.2e} over {len(pattern)}")
    assert worst < TOLERANCE
    # The free-flyer needs nothing: the sole wrenches carry the robot (forces ~1e3 N).
    assert worst_base < TOLERANCE
    # The torques are not trivially zero: the stance knee holds a good part of the weight.
    assert np.abs(tau).max() > 10.0


def test_contact_properties_and_effort(walk) -> None:
    name, pattern, model = walk
    left, right = pattern.left_wrench, pattern.right_wrench
    phase = pattern.phase
    assert left.shape == right.shape == (len(pattern), 6)
    assert pattern.tau.shape == (len(pattern), model.nv - 6)
    assert (left[:, 2] >= 0).all() and (right[:, 2] >= 0).all()
    assert (left[phase == "right"] == 0).all() and (right[phase == "left"] == 0).all()
    # The two carry the weight on average (the CoM starts and ends at rest).
    mass = sum(i.mass for i in model.inertias)
    mean = float((left[:, 2] + right[:, 2]).mean())
    assert abs(mean - mass * 9.81) < 1e-3 * mass * 9.81
    length, width = pattern.sole_size
    for cop, foot, wrench in (
        (pattern.left_cop, pattern.left_foot, left),
        (pattern.right_cop, pattern.right_foot, right),
    ):
        loaded = wrench[:, 2] > 0
        # Soles stay unyawed on the regular walk: the sole axes are the world's.
        d = np.abs(cop[loaded, :2] - foot[loaded, :2])
        assert (d[:, 0] <= length / 2 + 1e-9).all() and (d[:, 1] <= width / 2 + 1e-9).all()
    limits = model.effortLimit[6:]
    assert (np.abs(pattern.tau) <= limits).all()
    assert not pattern.effort_exceeded and pattern.effort_excesses == []


def test_the_arrays_are_read_only_views(walk) -> None:
    _, pattern, _ = walk
    for name in ("tau", "left_wrench", "right_wrench", "left_cop", "right_cop"):
        array = getattr(pattern, name)
        assert array is getattr(pattern, name)
        assert not array.flags.writeable
        assert array.dtype == np.float64


def test_the_torque_figure(walk, tmp_path) -> None:
    pytest.importorskip("matplotlib")
    import gait.plot

    name, pattern, _ = walk
    path = tmp_path / f"{name}.png"
    fig = gait.plot.torques(pattern, path=str(path))
    top, bottom = fig.axes
    # Twelve leg joints against their limits; the two normal forces, their sum and m g.
    assert len(top.lines) == 12 + 2 and len(bottom.lines) == 4
    assert "no effort limit exceeded" in top.get_title()
    assert path.stat().st_size > 10_000


def test_torques_equal_mujoco_inverse_dynamics_with_the_same_split() -> None:
    """MuJoCo (another independent implementation) agrees: ``gait.sim``'s own inverse dynamics
    in contact (``mj_inverse``, the sole wrenches as the weighted least-norm solution with the
    same shares) gives the pattern's torques on the gaitbot walk, single and double support
    (1e-9 N m as above). This is the feed-forward the servo playback used before it read
    ``pattern.tau``, so the playback is unchanged (``docs/sim.md``)."""
    pytest.importorskip("mujoco")
    from gait import sim
    from gait.sim import contact, drive, files, model as smodel, plan as splan
    from gait.sim.playback import _planned_support

    robot = gait.Robot.load("gaitbot")
    p = gait.Generator(robot).generate(
        gait.WalkCommand.uniform(steps=4, step_length=0.15, step_width=0.19, apex_velocity=0.082)
    )
    urdf, desc = files.resolve_robot(p, None, None, None)
    m = smodel.build_model(urdf, desc)
    plan = splan._check_pattern(p, list(p.joint_names), p.robot_name)
    soles = (str(files._get(desc, "feet.left_sole")), str(files._get(desc, "feet.right_sole")))
    r = contact._Robot(m, plan.joint_names, soles)
    support, _, _ = _planned_support(m, plan, r, sim.DEFAULT)
    reference = drive._planned_torques(m, plan, r, support)
    assert (np.asarray(support) == p.phase).all()
    assert np.abs(reference - p.tau).max() < TOLERANCE
