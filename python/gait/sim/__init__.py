"""Physics validation of a walking pattern in MuJoCo (issue 9).

A pattern is replayed on a free-floating MuJoCo model of the robot standing on a stiff
floor, and the centre of pressure (CoP) measured from the foot contact forces is compared
with the pattern's reference ZMP and multibody ZMP. Two ways of driving the joints share
one model and one set of contact settings:

``ideal``
    Every joint follows the plan exactly, as if driven by an unlimited motor: the drive is a
    generalised force on that joint's degree of freedom only, the base stays free and is moved
    by the contact forces alone. See :func:`simulate` for the method (an inertial penalty on
    the joint accelerations with an exact torque feed-forward), tracking error ~1e-8 rad.
``servo``
    Position servos per joint, clamped to the URDF effort limits, optionally with the
    pattern's feed-forward joint torques.

Everything here is pure Python over numpy and MuJoCo, working on duck-typed inputs: a
*pattern* is any object with ``dt``, ``t`` (N,), ``q`` (N, nq), ``v`` (N, nv), ``a`` (N, nv),
``zmp_reference`` (N, 2) and optionally ``zmp_multibody`` (N, 2), ``phase`` (N,),
``tau`` (N, nj), ``joint_names`` and ``robot_name``. ``q``, ``v`` and ``a`` follow the
Pinocchio free-flyer convention of the library:

* ``q = [base position in world (3), base quaternion x y z w (4), joints (nj)]``,
* ``v = [base linear velocity, base angular velocity (both in the BASE frame), joints]``,
* ``a = dv/dt``,

joints in Pinocchio's depth-first URDF order (``pin.buildModelFromUrdf(urdf,
pin.JointModelFreeFlyer()).names[2:]``; :func:`pinocchio_joint_order` reproduces it from the
URDF as MuJoCo reads it). MuJoCo's free joint uses ``qpos = [pos, quat w x y z]`` and ``qvel = [linear
velocity in WORLD, angular velocity in BODY frame]``; joints are mapped by name.

The settings, the measurement and the figures are documented in ``docs/sim.md``.

The package's modules, by concept: ``settings`` (SimSettings, SimError), ``files`` (robot
descriptions, saved patterns), ``model`` (the URDF read through MuJoCo, the MuJoCo model
on a floor), ``plan`` (pattern checks, interpolation between samples), ``contact`` (state
conversion, ground reaction and CoP, planned support), ``drive`` (ideal drive, servos,
settling on the contact), ``playback`` (:func:`simulate`), ``report`` (SimResult).
"""

from __future__ import annotations

from .contact import _cop_on_ground, _load_share, _planned_support, _Robot
from .drive import _IdealDrive, _planned_torques, _servo_gains, _ServoDrive, _settle
from .files import _description_path, _get, load_description, load_pattern, resolve_robot, save_pattern
from .model import _mujoco, build_model, joint_order, pinocchio_joint_order, read_urdf, urdf_robot_name
from .plan import (
    _array,
    _check_pattern,
    _Cubic,
    _grid,
    _phase_name,
    _Plan,
    _quat_xyzw_to_wxyz,
    _Quintic,
    _rot_from_wxyz,
    _table,
)
from .playback import simulate
from .report import SimResult, _stats
from .settings import DEFAULT, GRAVITY, PHASE_CODES, SimError, SimSettings

__all__ = [
    "SimError",
    "SimSettings",
    "DEFAULT",
    "SimResult",
    "build_model",
    "simulate",
    "load_description",
    "resolve_robot",
    "save_pattern",
    "load_pattern",
    "pinocchio_joint_order",
    "read_urdf",
    "joint_order",
    "urdf_robot_name",
    "GRAVITY",
    "PHASE_CODES",
]
