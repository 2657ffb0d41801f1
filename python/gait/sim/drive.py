"""How the joints are driven in MuJoCo: the ideal drive (an unlimited motor per joint), the
position servos within the URDF efforts with their feed-forward torques from inverse
dynamics in contact, and the start on the soft contact's equilibrium."""
from __future__ import annotations

import math
from typing import Any, List, Optional, Tuple

import numpy as np

from .contact import _load_share, _Robot
from .plan import _grid, _Plan
from .settings import SimError, SimSettings

def _servo_gains(m: Any, d: Any, robot: _Robot, settings: SimSettings) -> Tuple[np.ndarray, np.ndarray]:
    mujoco = robot.mujoco
    mujoco.mj_forward(m, d)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, full)
    inertia = full[robot.dadr, robot.dadr]
    kp = robot.effort / settings.servo_full_effort_error
    kp[~np.isfinite(kp)] = 1e3
    kd = 2.0 * settings.servo_damping_ratio * np.sqrt(kp * inertia)
    return kp, kd


def _planned_torques(m: Any, plan: _Plan, robot: _Robot, support: List[str]) -> np.ndarray:
    """Joint torques of the plan by inverse dynamics in contact, for a pattern that does not
    carry ``tau`` (a ``gait.Pattern`` does: the servo reads ``pattern.tau``; the two agree to
    1e-9 N m, ``tests/test_pattern_dynamics.py``).

    Per sample: qfrc = M(q) a + c(q, v) (``mj_inverse`` with constraints disabled), then the
    sole wrenches w (force and moment at each sole frame, world axes) are the weighted
    least-norm solution of the base rows ``J_base^T w = qfrc_base`` over the feet in support,
    each foot weighted by its share of the load (from where the planned ZMP lies between the
    two soles, so the load moves smoothly from foot to foot), and ``tau = qfrc_joints -
    J_joints^T w``. Moments are scaled by 0.1 m in the least-norm problem to balance units.
    """
    mujoco = robot.mujoco
    d = mujoco.MjData(m)
    saved = m.opt.disableflags
    m.opt.disableflags = saved | int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    n = len(plan.t)
    tau = np.zeros((n, len(robot.dadr)))
    jacp = np.zeros((3, m.nv))
    jacr = np.zeros((3, m.nv))
    bv = robot.base_v
    zmp = plan.zmp_mb if plan.zmp_mb is not None else plan.zmp_ref
    try:
        for i in range(n):
            robot.set_state(m, d, plan.q[i], plan.v[i])
            qacc = robot.qacc(plan.q[i], plan.v[i], plan.a[i])
            qacc[robot.dadr] = plan.a[i, 6:]
            d.qacc[:] = qacc
            mujoco.mj_inverse(m, d)
            qfrc = d.qfrc_inverse.copy()
            cols = []
            weights = []
            pos = [d.site_xpos[s].copy() for s in robot.sites]
            share = _load_share(support[i], pos, zmp[i])
            for k, s in enumerate(robot.sites):
                if share[k] <= 0:
                    continue
                mujoco.mj_jacSite(m, d, jacp, jacr, s)
                cols.append(np.vstack([jacp, 0.1 * jacr]).T)  # (nv, 6): force, moment / 0.1
                weights.append(math.sqrt(share[k]))
            if not cols:
                continue
            big = np.hstack([c * w for c, w in zip(cols, weights)])
            u, *_ = np.linalg.lstsq(big[bv:bv + 6], qfrc[bv:bv + 6], rcond=None)
            qfrc_contact = big @ u
            tau[i] = qfrc[robot.dadr] - qfrc_contact[robot.dadr]
    finally:
        m.opt.disableflags = saved
    return tau


class _IdealDrive:
    """Unlimited motor per joint: an inertial penalty with an exact torque feed-forward.

    Every joint has an armature ``A`` and receives the generalised force
    ``A a* + tau_prev``. Its equation of motion reads ``(M_jj + A) qacc_j + ... = A a* +
    tau_prev``, i.e. ``qacc_j = a* + (tau_prev - tau) / (A + M_jj)`` where ``tau`` is the
    torque the motion needs now: the joints follow ``a*`` up to the one-step change of
    torque over ``A``, while the base rows of the dynamics (no armature, no drive) are
    untouched. The physical torque is ``tau = A a* + tau_prev - A qacc_j`` (the armature is a
    numerical device and is removed from it). ``a*`` is the deadbeat target of the
    semi-implicit step ``v' = v + h a``, ``q' = q + h v'``: ``a* = (q_ref(t + h) - q - h v) /
    h^2`` lands each joint on its reference at the next step.
    """

    def __init__(self, m: Any, d: Any, robot: _Robot, q_ref: np.ndarray, settings: SimSettings) -> None:
        mujoco = robot.mujoco
        self.m, self.d, self.robot = m, d, robot
        self.q_ref = q_ref  # (steps + 1, nj): the references at every physics step
        self.A = settings.ideal_armature
        self.h = m.opt.timestep
        m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_ACTUATION)
        m.dof_armature[robot.dadr] = self.A
        mujoco.mj_setConst(m, d)
        self.tau = np.zeros(len(robot.dadr))

    def apply(self, k: int) -> Tuple[np.ndarray, np.ndarray]:
        """Drive physics step ``k`` (time ``k h``); returns the reference and the joints."""
        d, r, h = self.d, self.robot, self.h
        q_j = d.qpos[r.qadr]
        a_star = (self.q_ref[k + 1] - q_j - h * d.qvel[r.dadr]) / (h * h)
        d.qfrc_applied[r.dadr] = self.A * a_star + self.tau
        return self.q_ref[k], q_j

    def torque(self) -> np.ndarray:
        """Physical joint torque of the last forward pass; becomes the next feed-forward."""
        r = self.robot
        self.tau = self.d.qfrc_applied[r.dadr] - self.A * self.d.qacc[r.dadr]
        return self.tau


class _ServoDrive:
    """Position servo per joint within the URDF effort: the model's general actuators give
    ``clamp(ctrl - kp q - kd qdot, +-effort)`` (kd implicit under ``implicitfast``), with
    ``ctrl = tau_ff + kp q_ref + kd v_ref``; ``tau_ff`` linearly interpolated between samples.
    """

    def __init__(self, m: Any, d: Any, robot: _Robot, q_ref: np.ndarray, v_ref: np.ndarray,
                 plan: _Plan, tau_ff: Optional[np.ndarray], settings: SimSettings) -> None:
        self.m, self.d, self.robot = m, d, robot
        robot.set_state(m, d, plan.q[0], plan.v[0])
        self.kp, self.kd = _servo_gains(m, d, robot, settings)
        m.actuator_biasprm[robot.act, 0] = 0.0
        m.actuator_biasprm[robot.act, 1] = -self.kp
        m.actuator_biasprm[robot.act, 2] = -self.kd
        self.q_ref = q_ref
        # ctrl per physics step: feed-forward (linear between samples, held after the last)
        # plus the servo's reference terms
        ctrl = self.kp * q_ref + self.kd * v_ref
        if tau_ff is not None:
            i, s = _grid(plan.dt, len(plan.t), m.opt.timestep, len(q_ref))
            s = np.minimum(s, 1.0)[:, None]
            ctrl = ctrl + (1 - s) * tau_ff[i] + s * tau_ff[i + 1]
        self.ctrl = ctrl

    def apply(self, k: int) -> Tuple[np.ndarray, np.ndarray]:
        self.d.ctrl[self.robot.act] = self.ctrl[k]
        return self.q_ref[k], self.d.qpos[self.robot.qadr]

    def torque(self) -> np.ndarray:
        force: np.ndarray = self.d.actuator_force[self.robot.act]
        return force


def _settle(m: Any, d: Any, robot: _Robot, plan: _Plan, drive: _IdealDrive) -> float:
    """Start on the soft contact's equilibrium: lower the base until its vertical
    acceleration is the planned one (bisection on the sink depth), the joints held by the
    ideal drive. Leaves ``d`` in that state and returns the depth (m).

    A soft contact carries load only with some penetration; starting at zero penetration
    would drop the robot onto the floor and ring the contact.
    """
    mujoco = robot.mujoco
    robot.set_state(m, d, plan.q[0], plan.v[0])
    target = robot.qacc(plan.q[0], plan.v[0], plan.a[0])[2]
    bq, bv = robot.base_q, robot.base_v
    z = float(plan.q[0, 2])

    def residual(depth: float, passes: int = 3) -> float:
        d.qpos[bq + 2] = z - depth
        for _ in range(passes):  # converge the ideal drive's torque estimate at this depth
            drive.apply(0)
            mujoco.mj_forward(m, d)
            drive.torque()
        return float(d.qacc[bv + 2] - target)

    lo, hi = 0.0, 1e-7
    if residual(lo) >= 0:
        return 0.0  # nothing on the ground (or already pushed up): start as planned
    while residual(hi) < 0:
        lo, hi = hi, 2 * hi
        if hi > 0.01:
            raise SimError("the first state does not stand on the floor (no support within 10 mm)")
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if residual(mid) < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12:
            break
    depth = 0.5 * (lo + hi)
    residual(depth, passes=6)
    return depth
