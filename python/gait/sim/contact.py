"""The robot in MuJoCo: the index maps between a pattern (Pinocchio's convention) and the
model, the state conversion, the ground reaction per sole and its centre of pressure, and
the planned support per sample."""
from __future__ import annotations

import math
from typing import Any, List, Tuple

import numpy as np

from .model import _mujoco
from .plan import _Plan, _quat_xyzw_to_wxyz, _rot_from_wxyz
from .settings import PHASE_CODES, SimError, SimSettings

class _Robot:
    """Index maps between the pattern (Pinocchio order) and the MuJoCo model."""

    def __init__(self, m: Any, plan_joint_names: List[str], soles: Tuple[str, str]) -> None:
        mujoco = _mujoco()
        self.qadr = np.array([m.jnt_qposadr[m.joint(n).id] for n in plan_joint_names])
        self.dadr = np.array([m.jnt_dofadr[m.joint(n).id] for n in plan_joint_names])
        self.act = np.array([m.actuator(n).id for n in plan_joint_names])
        self.base_q = m.jnt_qposadr[m.joint("base").id]
        self.base_v = m.jnt_dofadr[m.joint("base").id]
        self.base_body = m.jnt_bodyid[m.joint("base").id]
        self.sites = [m.site(s).id for s in soles]
        self.sole_geoms = [m.geom(f"{s}_contact").id for s in soles]
        self.floor = m.geom("floor").id
        self.elliptic = m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
        # URDF efforts (the import stores them as the joints' actuator force ranges)
        self.effort = np.array([m.jnt_actfrcrange[m.joint(n).id, 1] for n in plan_joint_names])
        self.effort[self.effort <= 0] = np.inf
        self.mujoco = mujoco

    def set_state(self, m: Any, d: Any, q: np.ndarray, v: np.ndarray) -> None:
        """Write a pattern state (Pinocchio convention) into MuJoCo's qpos/qvel."""
        b, bv = self.base_q, self.base_v
        d.qpos[b:b + 3] = q[0:3]
        quat = _quat_xyzw_to_wxyz(q[3:7])
        d.qpos[b + 3:b + 7] = quat
        d.qpos[self.qadr] = q[7:]
        rot = _rot_from_wxyz(quat)
        d.qvel[bv:bv + 3] = rot @ v[0:3]  # MuJoCo: linear velocity in the world frame
        d.qvel[bv + 3:bv + 6] = v[3:6]  # angular velocity in the body frame for both
        d.qvel[self.dadr] = v[6:]

    def qacc(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Pattern acceleration -> MuJoCo qacc (free joint linear part in the world frame).

        v_world = R v_base, so d/dt v_world = R (a_base + w x v_base), w in the base frame.
        """
        out = np.zeros(len(v))
        rot = _rot_from_wxyz(_quat_xyzw_to_wxyz(q[3:7]))
        out[0:3] = rot @ (a[0:3] + np.cross(v[3:6], v[0:3]))
        out[3:6] = a[3:6]
        return out

    def contact_wrench(self, m: Any, d: Any, buf: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Ground reaction force and moment about the world origin, per sole (world frame),
        and the number of sole-floor contact points per sole."""
        forces = np.zeros((2, 3))
        moments = np.zeros((2, 3))
        count = np.zeros(2, dtype=int)
        ncon = d.ncon
        if ncon == 0:
            return forces, moments, count
        con = d.contact
        geom = con.geom[:ncon]
        floor_first = geom[:, 0] == self.floor
        other = np.where(floor_first, geom[:, 1], geom[:, 0])
        floor = floor_first | (geom[:, 1] == self.floor)
        side = np.full(ncon, -1)
        side[floor & (other == self.sole_geoms[0])] = 0
        side[floor & (other == self.sole_geoms[1])] = 1
        adr = con.efc_address[:ncon]
        use = (side >= 0) & (adr >= 0)
        if not use.any():
            return forces, moments, count
        if self.elliptic:
            # elliptic cones: the first three constraint rows are the normal and the two
            # tangential forces in the contact frame (what mj_contactForce returns)
            local = d.efc_force[adr[use, None] + np.arange(3)]
        else:
            local = np.zeros((int(use.sum()), 3))
            for j, i in enumerate(np.flatnonzero(use)):
                self.mujoco.mj_contactForce(m, d, int(i), buf)
                local[j] = buf[:3]
        # the force that geom[0] exerts on geom[1], contact frame rows = axes in world; the
        # ground's force on the sole has the sign of "floor first"
        sign = np.where(floor_first[use], 1.0, -1.0)
        frame = con.frame[use].reshape(-1, 3, 3)
        f_world = sign[:, None] * np.einsum("ki,kij->kj", local, frame)
        pos = con.pos[use]
        px, py, pz = pos[:, 0], pos[:, 1], pos[:, 2]
        fx, fy, fz = f_world[:, 0], f_world[:, 1], f_world[:, 2]
        wrench = np.stack([fx, fy, fz, py * fz - pz * fy, pz * fx - px * fz, px * fy - py * fx], axis=1)
        onehot = np.stack([side[use] == 0, side[use] == 1]).astype(float)  # (2, contacts)
        total = onehot @ wrench
        return total[:, :3], total[:, 3:], onehot.sum(axis=1).astype(int)


def _cop_on_ground(force: np.ndarray, moment: np.ndarray) -> np.ndarray:
    """Point on z = 0 about which the horizontal moment of the wrench vanishes (the CoP)."""
    fz = force[..., 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        px = -moment[..., 1] / fz
        py = moment[..., 0] / fz
    return np.stack([px, py], axis=-1)


def _load_share(support: str, sole_pos: Any, zmp: Any) -> Tuple[float, float]:
    if support == "left":
        return (1.0, 0.0)
    if support == "right":
        return (0.0, 1.0)
    if support == "none":
        return (0.0, 0.0)
    left, right = np.asarray(sole_pos[0][:2]), np.asarray(sole_pos[1][:2])
    seg = left - right
    s = float(np.dot(np.asarray(zmp) - right, seg) / max(np.dot(seg, seg), 1e-12))
    s = min(max(s, 0.02), 0.98)  # keep both feet loaded in double support
    return (s, 1.0 - s)


def _planned_support(
    m: Any, plan: _Plan, robot: _Robot, settings: SimSettings
) -> Tuple[List[str], np.ndarray, np.ndarray]:
    """Planned support per sample ('double', 'left', 'right', 'none') and per-sole contact.

    From ``pattern.phase`` if given (checked against the sole heights), else from forward
    kinematics: a sole is in contact when it is flat (within 2 deg) and lower than
    ``settings.contact_height``.
    """
    mujoco = robot.mujoco
    d = mujoco.MjData(m)
    n = len(plan.t)
    pos = np.zeros((n, 2, 3))
    zaxis = np.zeros((n, 2, 3))
    for i in range(n):
        robot.set_state(m, d, plan.q[i], plan.v[i])
        mujoco.mj_kinematics(m, d)
        for k, s in enumerate(robot.sites):
            pos[i, k] = d.site_xpos[s]
            zaxis[i, k] = d.site_xmat[s].reshape(3, 3)[:, 2]
    on = (pos[:, :, 2] < settings.contact_height) & (zaxis[:, :, 2] > math.cos(math.radians(2.0)))
    if plan.phase is not None:
        support = list(plan.phase)
        for i, ph in enumerate(support):
            need = {"left": (0,), "right": (1,), "double": (0, 1)}[ph]
            for k in need:
                if pos[i, k, 2] > 0.005:
                    raise SimError(
                        f"pattern.phase[{i}] = {ph!r} but the {'left' if k == 0 else 'right'} sole is "
                        f"{1e3 * pos[i, k, 2]:.1f} mm above the ground (integer phases read as {PHASE_CODES})"
                    )
    else:
        support = []
        for i in range(n):
            l, r = on[i]
            support.append("double" if l and r else "left" if l else "right" if r else "none")
    in_contact = np.array([[s in ("left", "double"), s in ("right", "double")] for s in support])
    return support, in_contact, pos
