"""A test pattern for :mod:`gait.sim` built without the generator: a standing sway.

Both soles stay flat on the floor at y = +-foot_separation/2 (the nominal placement) while
the waist moves smoothly forwards, sideways and down and back again, upright, with the arms,
trunk and neck at the nominal posture. The 6 joints of each leg come from a damped Newton
inverse kinematics on Pinocchio; velocities and accelerations are exact (not finite
differences): with both soles fixed, ``J_leg qd_leg = -J_base v_base`` and ``J_leg qdd_leg =
-(J_base a_base + dJ v)``. The reference ZMP is the multibody ZMP of the planned motion
(Pinocchio's centroidal momentum rate). Needs Pinocchio; imported only by tests and scripts.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

GRAVITY = 9.81


@dataclass
class SwayPattern:
    """Duck-typed pattern with the attributes :func:`gait.sim.simulate` reads."""

    dt: float
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    zmp_reference: np.ndarray
    zmp_multibody: np.ndarray
    com: np.ndarray
    phase: Optional[List[str]] = None
    robot_name: str = "gaitbot"
    joint_names: List[str] = field(default_factory=list)


def bump(tau: np.ndarray):
    """``64 s^3 (1-s)^3`` and its first two derivatives: 0 -> 1 (at s = 1/2) -> 0, C2 at rest."""
    s = np.clip(tau, 0.0, 1.0)
    f = 64 * s**3 * (1 - s) ** 3
    df = 64 * (3 * s**2 * (1 - s) ** 3 - 3 * s**3 * (1 - s) ** 2)
    ddf = 64 * (6 * s * (1 - s) ** 3 - 18 * s**2 * (1 - s) ** 2 + 6 * s**3 * (1 - s))
    return f, df, ddf


def multibody_zmp(model, data, q, v, a):
    """ZMP on z = 0 of the planned motion (the contact wrench that the motion needs).

    With the centroidal momentum rate (dP, dL_g) about the CoM c and total mass m, the
    contact force is F = dP - m g and its moment about the CoM is dL_g. A point p on z = 0
    has zero horizontal moment when ``dL_g + (c - p) x F`` has zero x and y components:
    ``p_x = c_x - (dL_y + c_z F_x) / F_z`` and ``p_y = c_y + (dL_x - c_z F_y) / F_z``.
    """
    import pinocchio as pin

    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    c = data.com[0]
    dh = data.dhg
    mass = data.mass[0]
    force = dh.linear - mass * model.gravity.linear
    dl = dh.angular
    px = c[0] - (dl[1] + c[2] * force[0]) / force[2]
    py = c[1] + (dl[0] - c[2] * force[1]) / force[2]
    return np.array([px, py]), c.copy()


def standing_sway(
    urdf_path,
    description: dict,
    *,
    duration: float = 2.0,
    dt: float = 0.01,
    amplitude=(0.02, 0.03, -0.01),
    pitch: float = 0.0,
    with_phase: bool = False,
) -> SwayPattern:
    """Waist offset ``amplitude * bump(t / duration)`` (x, y, z in m) from the nominal pose,
    and waist pitch ``pitch * bump(t / duration)`` (rad, a lean about y).

    With the pitch the base velocity in the base frame is ``R^T p'`` and its derivative
    ``R^T p'' - w x (R^T p')`` (w the angular velocity, base frame), which exercises the
    conversions to MuJoCo's free joint.
    """
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    data = model.createData()
    names = list(model.names[2:])
    nominal = description.get("nominal", {}).get("joints", {})
    q0 = pin.neutral(model)
    for name, val in nominal.items():
        q0[model.joints[model.getJointId(name)].idx_q] = val
    legs = [description["legs"]["left"], description["legs"]["right"]]
    soles = [description["feet"]["left_sole"], description["feet"]["right_sole"]]
    sole_ids = [model.getFrameId(s) for s in soles]
    leg_q = [[model.joints[model.getJointId(j)].idx_q for j in leg] for leg in legs]
    leg_v = [[model.joints[model.getJointId(j)].idx_v for j in leg] for leg in legs]

    # Nominal base placement: sole midpoint at the origin.
    pin.framesForwardKinematics(model, data, q0)
    mid = 0.5 * (data.oMf[sole_ids[0]].translation + data.oMf[sole_ids[1]].translation)
    q0[0:3] -= mid
    pin.framesForwardKinematics(model, data, q0)
    targets = [data.oMf[f].copy() for f in sole_ids]

    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    f, df, ddf = bump(t / duration)
    amp = np.asarray(amplitude, float)
    q = np.tile(q0, (n, 1))
    v = np.zeros((n, model.nv))
    a = np.zeros((n, model.nv))
    q[:, 0:3] += f[:, None] * amp
    pd = (df / duration)[:, None] * amp  # world-frame velocity and acceleration of the waist
    pdd = (ddf / duration**2)[:, None] * amp
    ey = np.array([0.0, 1.0, 0.0])
    for i in range(n):
        th, dth, ddth = pitch * f[i], pitch * df[i] / duration, pitch * ddf[i] / duration**2
        rot = pin.exp3(th * ey)
        q[i, 3:7] = pin.Quaternion(rot).coeffs()  # x y z w
        w = dth * ey  # base frame (a rotation about y keeps y)
        v[i, 0:3] = rot.T @ pd[i]
        v[i, 3:6] = w
        a[i, 0:3] = rot.T @ pdd[i] - np.cross(w, v[i, 0:3])
        a[i, 3:6] = ddth * ey

    zmp = np.zeros((n, 2))
    com = np.zeros((n, 3))
    qi = q0.copy()
    jac = np.zeros((6, model.nv))
    for i in range(n):
        qi[0:7] = q[i, 0:7]
        for k in range(2):
            for _ in range(50):
                pin.framesForwardKinematics(model, data, qi)
                err = pin.log6(data.oMf[sole_ids[k]].actInv(targets[k])).vector
                if np.max(np.abs(err)) < 1e-13:
                    break
                jac = pin.computeFrameJacobian(model, data, qi, sole_ids[k], pin.LOCAL)
                jl = jac[:, leg_v[k]]
                dq = np.linalg.solve(jl.T @ jl + 1e-12 * np.eye(6), jl.T @ err)
                qi[leg_q[k]] += dq
            else:
                raise RuntimeError(f"leg IK did not converge at t = {t[i]:.3f}")
        q[i] = qi
        # velocities and accelerations with both soles fixed
        pin.computeJointJacobians(model, data, qi)
        pin.forwardKinematics(model, data, qi, v[i], np.zeros(model.nv))
        for k in range(2):
            jac = pin.getFrameJacobian(model, data, sole_ids[k], pin.LOCAL)
            jl = jac[:, leg_v[k]]
            v[i, leg_v[k]] = np.linalg.solve(jl, -jac[:, :6] @ v[i, :6])
        pin.forwardKinematics(model, data, qi, v[i], np.zeros(model.nv))
        for k in range(2):
            drift = pin.getFrameAcceleration(model, data, sole_ids[k], pin.LOCAL).vector
            jac = pin.getFrameJacobian(model, data, sole_ids[k], pin.LOCAL)
            jl = jac[:, leg_v[k]]
            a[i, leg_v[k]] = np.linalg.solve(jl, -(jac[:, :6] @ a[i, :6] + drift))
        zmp[i], com[i] = multibody_zmp(model, data, q[i], v[i], a[i])

    phase = ["double"] * n if with_phase else None
    return SwayPattern(dt=dt, t=t, q=q, v=v, a=a, zmp_reference=zmp.copy(), zmp_multibody=zmp,
                       com=com, phase=phase, robot_name=description.get("name", ""),
                       joint_names=names)
