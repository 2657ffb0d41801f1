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
from typing import Any, Dict, List, Optional, Sequence, Tuple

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


def bump(tau: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``64 s^3 (1-s)^3`` and its first two derivatives: 0 -> 1 (at s = 1/2) -> 0, C2 at rest."""
    s = np.clip(tau, 0.0, 1.0)
    f = 64 * s**3 * (1 - s) ** 3
    df = 64 * (3 * s**2 * (1 - s) ** 3 - 3 * s**3 * (1 - s) ** 2)
    ddf = 64 * (6 * s * (1 - s) ** 3 - 18 * s**2 * (1 - s) ** 2 + 6 * s**3 * (1 - s))
    return f, df, ddf


def multibody_zmp(
    model: Any, data: Any, q: np.ndarray, v: np.ndarray, a: np.ndarray
) -> Tuple[np.ndarray, np.ndarray]:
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


def smoothstep(tau: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``10 s^3 - 15 s^4 + 6 s^5`` and its first two derivatives: 0 -> 1, C2 at rest."""
    s = np.clip(tau, 0.0, 1.0)
    inside = (tau > 0) & (tau < 1)
    f = s**3 * (10 - 15 * s + 6 * s**2)
    df = 30 * s**2 * (1 - s) ** 2 * inside
    ddf = 60 * s * (1 - s) * (1 - 2 * s) * inside
    return f, df, ddf


Curve = Tuple[np.ndarray, np.ndarray, np.ndarray]


def _build(urdf_path: Any, description: Dict[str, Any], t: np.ndarray, waist: Curve,
           pitch: Curve, right_lift: Curve, with_phase: bool) -> SwayPattern:
    """Whole-body pattern: waist offset (x, y, z) and pitch, right sole height over time.

    ``waist``: (f, df, ddf) arrays (n, 3) of the waist offset from the nominal pose and its
    derivatives; ``pitch``: (th, dth, ddth) arrays (n,); ``right_lift``: (z, dz, ddz) arrays
    (n,) of the right sole height (the left sole never moves; both stay flat).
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
    home = [data.oMf[f].copy() for f in sole_ids]

    n = len(t)
    dt = float(t[1] - t[0])
    f, df, ddf = waist
    th, dth, ddth = pitch
    z, dz, ddz = right_lift
    q = np.tile(q0, (n, 1))
    v = np.zeros((n, model.nv))
    a = np.zeros((n, model.nv))
    ey = np.array([0.0, 1.0, 0.0])
    ez = np.array([0.0, 0.0, 1.0])
    zmp = np.zeros((n, 2))
    com = np.zeros((n, 3))
    qi = q0.copy()
    for i in range(n):
        rot = pin.exp3(th[i] * ey)
        q[i, 0:3] = q0[0:3] + f[i]
        q[i, 3:7] = pin.Quaternion(rot).coeffs()  # x y z w
        w = dth[i] * ey  # base frame (a rotation about y keeps y)
        v[i, 0:3] = rot.T @ df[i]
        v[i, 3:6] = w
        a[i, 0:3] = rot.T @ ddf[i] - np.cross(w, v[i, 0:3])
        a[i, 3:6] = ddth[i] * ey
        targets = [home[0], pin.SE3(home[1].rotation, home[1].translation + z[i] * ez)]
        # sole velocity / acceleration wanted, LOCAL frame (flat soles: R = I, no rotation)
        nu = [np.zeros(6), np.r_[dz[i] * ez, np.zeros(3)]]
        alpha = [np.zeros(6), np.r_[ddz[i] * ez, np.zeros(3)]]
        qi[0:7] = q[i, 0:7]
        for k in range(2):
            for _ in range(50):
                pin.framesForwardKinematics(model, data, qi)
                err = pin.log6(data.oMf[sole_ids[k]].actInv(targets[k])).vector
                if np.max(np.abs(err)) < 1e-13:
                    break
                jac = pin.computeFrameJacobian(model, data, qi, sole_ids[k], pin.LOCAL)
                jl = jac[:, leg_v[k]]
                qi[leg_q[k]] += np.linalg.solve(jl.T @ jl + 1e-12 * np.eye(6), jl.T @ err)
            else:
                raise RuntimeError(f"leg IK did not converge at t = {t[i]:.3f}")
        q[i] = qi
        # J_leg qd_leg = nu - J_base v_base, J_leg qdd_leg = alpha - J_base a_base - dJ v
        pin.computeJointJacobians(model, data, qi)
        for k in range(2):
            jac = pin.getFrameJacobian(model, data, sole_ids[k], pin.LOCAL)
            v[i, leg_v[k]] = np.linalg.solve(jac[:, leg_v[k]], nu[k] - jac[:, :6] @ v[i, :6])
        pin.forwardKinematics(model, data, qi, v[i], np.zeros(model.nv))
        for k in range(2):
            drift = pin.getFrameAcceleration(model, data, sole_ids[k], pin.LOCAL).vector
            jac = pin.getFrameJacobian(model, data, sole_ids[k], pin.LOCAL)
            a[i, leg_v[k]] = np.linalg.solve(jac[:, leg_v[k]], alpha[k] - jac[:, :6] @ a[i, :6] - drift)
        zmp[i], com[i] = multibody_zmp(model, data, q[i], v[i], a[i])

    phase = None
    if with_phase:
        phase = ["left" if zi > 0 else "double" for zi in z]
    return SwayPattern(dt=dt, t=t, q=q, v=v, a=a, zmp_reference=zmp.copy(), zmp_multibody=zmp,
                       com=com, phase=phase, robot_name=description.get("name", ""),
                       joint_names=names)


def standing_sway(
    urdf_path: Any,
    description: Dict[str, Any],
    *,
    duration: float = 2.0,
    dt: float = 0.01,
    amplitude: Sequence[float] = (0.02, 0.03, -0.01),
    pitch: float = 0.0,
    with_phase: bool = False,
) -> SwayPattern:
    """Waist offset ``amplitude * bump(t / duration)`` (x, y, z in m) from the nominal pose,
    and waist pitch ``pitch * bump(t / duration)`` (rad, a lean about y); both soles fixed.

    With the pitch the base velocity in the base frame is ``R^T p'`` and its derivative
    ``R^T p'' - w x (R^T p')`` (w the angular velocity, base frame), which exercises the
    conversions to MuJoCo's free joint.
    """
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    f, df, ddf = bump(t / duration)
    amp = np.asarray(amplitude, float)
    waist = (f[:, None] * amp, (df / duration)[:, None] * amp, (ddf / duration**2)[:, None] * amp)
    pitch_traj = (pitch * f, pitch * df / duration, pitch * ddf / duration**2)
    zero = np.zeros(n)
    return _build(urdf_path, description, t, waist, pitch_traj, (zero, zero, zero), with_phase)


def lift_right_foot(
    urdf_path: Any,
    description: Dict[str, Any],
    *,
    dt: float = 0.01,
    shift: float = 0.10,
    shift_time: float = 1.5,
    lift: float = 0.03,
    lift_time: float = 1.0,
    with_phase: bool = True,
) -> SwayPattern:
    """Weight shift onto the left foot, right foot lifted and put down, shift back.

    The waist moves ``shift`` (m) to the left in ``shift_time`` (smoothstep), the right sole
    rises ``lift`` (m) and comes down in ``lift_time`` (``bump``, C2, touching down at rest),
    then the waist moves back. Contact changes: lift-off at ``shift_time`` and touchdown at
    ``shift_time + lift_time``.
    """
    total = 2 * shift_time + lift_time
    n = int(round(total / dt)) + 1
    t = np.arange(n) * dt
    s1, ds1, dds1 = smoothstep(t / shift_time)
    s2, ds2, dds2 = smoothstep((t - shift_time - lift_time) / shift_time)
    y = shift * (s1 - s2)
    dy = shift * (ds1 - ds2) / shift_time
    ddy = shift * (dds1 - dds2) / shift_time**2
    ey = np.array([0.0, 1.0, 0.0])
    waist = (y[:, None] * ey, dy[:, None] * ey, ddy[:, None] * ey)
    tau = (t - shift_time) / lift_time
    b, db, ddb = bump(tau)
    inside = (tau > 0) & (tau < 1)
    lift_traj = (lift * b * inside, lift * db * inside / lift_time, lift * ddb * inside / lift_time**2)
    zero = np.zeros(n)
    return _build(urdf_path, description, t, waist, (zero, zero, zero), lift_traj, with_phase)
