"""simulate(): a pattern replayed in MuJoCo, from its first state to its last sample or a
fall, and the CoP measured per sample against the ZMP."""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Union

import numpy as np

from .contact import _cop_on_ground, _planned_support, _Robot
from .drive import _IdealDrive, _planned_torques, _ServoDrive, _settle
from .files import _get, resolve_robot
from .model import _mujoco, build_model, joint_order, read_urdf
from .plan import _check_pattern, _Cubic, _Quintic, _quat_xyzw_to_wxyz, _table
from .report import SimResult, _stats
from .settings import DEFAULT, SimError, SimSettings

def simulate(
    pattern: Any,
    *,
    robot: Any = None,
    urdf_path: "Union[str, os.PathLike[str], None]" = None,
    description: Optional[Mapping[str, Any]] = None,
    mode: str = "ideal",
    feedforward: bool = True,
    settings: SimSettings = DEFAULT,
) -> SimResult:
    """Replay ``pattern`` on the robot in MuJoCo and measure the CoP.

    ``pattern`` is a :class:`gait.Pattern` or any object with its arrays (module docs). The
    robot is the pattern's own (``pattern.robot``, found among the bundled models by name)
    unless ``robot`` (a ``gait.Robot``, bundled name or description TOML path) or
    ``urdf_path`` with ``description`` name one (:func:`resolve_robot`); a pattern of another
    robot than the one simulated (name, joints or mass) raises :class:`SimError`.

    The simulation starts in the pattern's first state (base pose and velocity, joints) and
    runs to its last sample, or until a fall (base height below ``fall_height_ratio`` of the
    initial, or base tilt above ``fall_tilt``).

    Joint references per physics step come from C2 quintic Hermite interpolation of the
    pattern's (q, v, a) at the ends of each sample interval.

    ``mode="ideal"`` (unlimited motor per joint, base free): see :class:`_IdealDrive`. Each
    joint gets an armature ``A`` and the generalised force ``A a* + tau_prev`` on its own
    degree of freedom, with ``a*`` the deadbeat target that lands it on the reference at the
    next physics step and ``tau_prev`` the physical torque of the previous step; the joints
    track to ~1e-10 rad while the base rows of the dynamics are untouched.

    ``mode="servo"``: per joint ``tau = clamp(tau_ff + kp (q_ref - q) + kd (v_ref - v),
    +-effort)`` with ``kp = effort / settings.servo_full_effort_error`` and ``kd`` critically
    damped on the joint's own inertia (implicit in velocity). ``tau_ff`` is ``pattern.tau``,
    the generator's inverse dynamics in contact (every ``gait.Pattern`` carries it); only an
    array-only pattern without ``tau`` (an older ``.npz``, a synthetic test pattern) has it
    computed here by :func:`_planned_torques` (MuJoCo's inverse dynamics with the same sole
    split, equal to ``pattern.tau`` to 1e-9 N m); ``feedforward=False`` drops it.
    """
    mujoco = _mujoco()
    if mode not in ("ideal", "servo"):
        raise SimError(f"mode must be 'ideal' or 'servo', got {mode!r}")
    if not (hasattr(pattern, "q") and hasattr(pattern, "t")):
        raise SimError(
            f"not a pattern: {type(pattern).__name__} has no 't'/'q' attributes "
            "(expected a gait.Pattern, or dt, t, q, v, a, zmp_reference)"
        )
    urdf_path, description = resolve_robot(pattern, robot, urdf_path, description)
    soles = (str(_get(description, "feet.left_sole")), str(_get(description, "feet.right_sole")))
    urdf_spec = read_urdf(urdf_path)
    pinocchio_order = joint_order(urdf_spec, urdf_path)
    robot_name = str(description.get("name", "")) or str(urdf_spec.modelname)
    pname = getattr(pattern, "robot_name", None)
    if pname and robot_name and str(pname) != robot_name:
        raise SimError(f"the pattern is for robot {str(pname)!r}, but the simulated model is "
                       f"{robot_name!r} ({urdf_path})")
    plan = _check_pattern(pattern, pinocchio_order, robot_name)

    m = build_model(urdf_path, description, settings=settings)
    probot = getattr(pattern, "robot", None)
    pmass = getattr(probot, "mass", None)
    if isinstance(pmass, float):
        mass = float(m.body_subtreemass[0])
        if abs(mass - pmass) > 1e-6 * max(pmass, 1.0):
            raise SimError(f"the pattern's robot {getattr(probot, 'name', '?')!r} weighs {pmass:.6g} kg "
                           f"but the simulated model {robot_name!r} ({urdf_path}) {mass:.6g} kg: "
                           "not the same robot")
    d = mujoco.MjData(m)
    robot = _Robot(m, plan.joint_names, soles)
    # The index maps follow plan.joint_names (pattern.joint_names if given, else Pinocchio's
    # order), so the pattern's joint columns need no permutation.
    support, planned_contact, planned_soles = _planned_support(m, plan, robot, settings)

    interp: Union[_Quintic, _Cubic]
    if settings.interpolation == "quintic":
        interp = _Quintic(plan.dt, plan.q[:, 7:], plan.v[:, 6:], plan.a[:, 6:])
    elif settings.interpolation == "cubic":
        interp = _Cubic(plan.dt, plan.q[:, 7:], plan.v[:, 6:])
    else:
        raise SimError(f"settings.interpolation must be 'quintic' or 'cubic', got {settings.interpolation!r}")
    if settings.cop_window not in ("centred", "instant"):
        raise SimError(f"settings.cop_window must be 'centred' or 'instant', got {settings.cop_window!r}")
    z0 = float(plan.q[0, 2])

    h = m.opt.timestep
    per = plan.dt / h
    if abs(per - round(per)) > 1e-6:
        raise SimError(f"pattern.dt = {plan.dt} s is not a multiple of the physics step {h} s")
    per = int(round(per))
    n = len(plan.t)
    half = per // 2
    # Simulate half a sample past the last one (references continue the last interval's
    # polynomial) so that the last sample has a full, centred averaging window.
    nsteps = (n - 1) * per + half + 1
    t0 = float(plan.t[0])
    q_tab, v_tab = _table(interp, h, nsteps + 1)

    # The initial sink into the floor is found with the joints held exactly (ideal drive),
    # whatever the mode, so that both modes start from the same state.
    drive: Union[_IdealDrive, _ServoDrive]
    if mode == "ideal":
        drive = _IdealDrive(m, d, robot, q_tab, settings)
        sink = _settle(m, d, robot, plan, drive)
    else:
        m2 = build_model(urdf_path, description, settings=settings)
        d2 = mujoco.MjData(m2)
        sink = _settle(m2, d2, robot, plan, _IdealDrive(m2, d2, robot, q_tab, settings))
        tau_ff = None
        if feedforward:
            tau_ff = plan.tau if plan.tau is not None else _planned_torques(m, plan, robot, support)
        drive = _ServoDrive(m, d, robot, q_tab, v_tab, plan, tau_ff, settings)
        robot.set_state(m, d, plan.q[0], plan.v[0])
        d.qpos[robot.base_q + 2] -= sink
        mujoco.mj_forward(m, d)

    # Per physics step records (time t0 + k h).
    force = np.zeros((nsteps, 2, 3))
    moment = np.zeros((nsteps, 2, 3))
    sole_pos = np.zeros((nsteps, 2, 3))
    sole_z = np.zeros((nsteps, 2, 3))
    contacts = np.zeros((nsteps, 2), dtype=int)
    q_rec = np.zeros((nsteps, len(robot.qadr)))
    tau_rec = np.zeros((nsteps, len(robot.qadr)))
    base_rec = np.zeros((nsteps, 7))
    base_now = np.zeros((nsteps, 7))
    buf = np.zeros(6)
    fell, fall_time, valid_steps = False, None, nsteps
    cos_tilt = math.cos(settings.fall_tilt)
    bq = robot.base_q

    sites = robot.sites
    z_fall = settings.fall_height_ratio * z0
    for k in range(nsteps):
        mujoco.mj_step1(m, d)
        _, q_rec[k] = drive.apply(k)
        base_now[k] = d.qpos[bq:bq + 7]
        mujoco.mj_step2(m, d)
        # d.contact, d.efc_force, d.qacc and the site poses are still those of time k h.
        tau_rec[k] = drive.torque()
        force[k], moment[k], contacts[k] = robot.contact_wrench(m, d, buf)
        qb = d.qpos[bq:bq + 7]
        base_rec[k] = qb  # the state at time (k + 1) h
        sole_pos[k] = d.site_xpos[sites]
        sole_z[k] = d.site_xmat[sites][:, 2::3]
        # Fall check on the new state: (R)_zz is the cosine of the base tilt.
        if qb[2] < z_fall or 1.0 - 2.0 * (qb[4] * qb[4] + qb[5] * qb[5]) < cos_tilt or not math.isfinite(qb[2]):
            fell, fall_time, valid_steps = True, t0 + (k + 1) * h, k  # drop the falling step
            break
    joint_err = np.max(np.abs(q_tab[:valid_steps] - q_rec[:valid_steps]), axis=1) if valid_steps else np.zeros(0)
    torque_ratio = np.max(np.abs(tau_rec[:valid_steps]) / robot.effort, axis=1) if valid_steps else np.zeros(0)

    # ---- per-sample measurement: the CoP of the mean ground wrench over
    # [t_i - dt/2, t_i + dt/2] (trapezoid weights; the first sample's window is one-sided).
    cop = np.full((n, 2), np.nan)
    total_f = force.sum(axis=1)
    total_m = moment.sum(axis=1)
    for i in range(n):
        c = i * per
        lo, hi = max(c - half, 0), c + half
        if settings.cop_window == "instant":
            lo = hi = c
        if hi >= valid_steps:
            break
        wts = np.ones(hi - lo + 1)
        if hi > lo:
            if lo == c - half:
                wts[0] = 0.5
            wts[-1] = 0.5
        f = (wts[:, None] * total_f[lo:hi + 1]).sum(axis=0)
        mo = (wts[:, None] * total_m[lo:hi + 1]).sum(axis=0)
        if f[2] > settings.contact_force_threshold:
            cop[i] = _cop_on_ground(f, mo)

    # ---- statistics
    single = np.array([s in ("left", "right") for s in support])
    double = np.array([s == "double" for s in support])
    change_t = [plan.t[i] for i in range(1, n) if np.any(planned_contact[i] != planned_contact[i - 1])]
    near = np.zeros(n, dtype=bool)
    for tc in change_t:
        near |= np.abs(plan.t - tc) <= settings.contact_change_window + 1e-9
    # The first sample has only a one-sided window (the simulation starts there): it is
    # reported in ``cop`` but left out of the statistics.
    centred = np.ones(n, dtype=bool)
    centred[0] = False
    masks = {"all": centred, "single": single & centred, "double": double & centred,
             "away": ~near & centred, "near": near & centred}
    errors: Dict[str, Dict[str, Dict[str, float]]] = {}
    for label, ref in (("reference", plan.zmp_ref), ("multibody", plan.zmp_mb)):
        if ref is None:
            continue
        err = np.linalg.norm(cop - ref, axis=1)
        errors[label] = {key: _stats(err, mk) for key, mk in masks.items()}

    # foot slip and tilt while planned in stance and measured in contact
    slip, tilt = 0.0, 0.0
    stance_steps = np.zeros((nsteps, 2), dtype=bool)
    for k in range(valid_steps):
        i = min(int(round(k / per)), n - 1)
        stance_steps[k] = planned_contact[i] & (force[k, :, 2] > settings.contact_force_threshold)
    for s_i in range(2):
        start = None
        for k in range(valid_steps):
            if stance_steps[k, s_i]:
                if start is None:
                    start = sole_pos[k, s_i, :2].copy()
                slip = max(slip, float(np.linalg.norm(sole_pos[k, s_i, :2] - start)))
                tilt = max(tilt, float(math.acos(min(1.0, max(-1.0, sole_z[k, s_i, 2])))))
            else:
                start = None

    # final base pose against the plan (at the last simulated step)
    # final base pose against the plan: at the last sample, or at the last state before a fall
    if fell:
        k_end = max(valid_steps - 1, 0)
        i_end = min(int(round((k_end + 1) / per)), n - 1)
    else:
        k_end = (n - 1) * per - 1  # base_rec[k] is the state at (k + 1) h
        i_end = n - 1
    base_q = base_rec[k_end] if valid_steps else d.qpos[bq:bq + 7].copy()
    planned_pos = plan.q[i_end, 0:3]
    pos_err = float(np.linalg.norm(base_q[0:3] - planned_pos))
    q_plan = _quat_xyzw_to_wxyz(plan.q[i_end, 3:7])
    dot = abs(float(np.dot(q_plan, base_q[3:7]) / np.linalg.norm(base_q[3:7])))
    ori_err = 2.0 * math.acos(min(1.0, dot))
    # soles at the last simulated step against the plan at the same sample
    k_last = max(min(valid_steps - 1, (n - 1) * per), 0)
    i_last = min(int(round(k_last / per)), n - 1)
    sole_err = float(np.max(np.linalg.norm(sole_pos[k_last] - planned_soles[i_last], axis=1)))
    base_speed = float(np.linalg.norm(d.qvel[robot.base_v:robot.base_v + 3]))

    return SimResult(
        mode=mode,
        feedforward=bool(feedforward) if mode == "servo" else True,
        fell=fell,
        fall_time=fall_time,
        t=plan.t.copy(),
        cop=cop,
        zmp_reference=plan.zmp_ref.copy(),
        zmp_multibody=None if plan.zmp_mb is None else plan.zmp_mb.copy(),
        support=support,
        near_contact_change=near,
        errors=errors,
        final_base_position_error=pos_err,
        final_sole_position_error=sole_err,
        final_base_speed=base_speed,
        final_base_orientation_error=ori_err,
        final_base_position=base_q[0:3],
        planned_base_position=planned_pos.copy(),
        max_joint_error=float(np.max(joint_err[:valid_steps])) if valid_steps else math.nan,
        foot_slip=slip,
        foot_tilt=tilt,
        max_torque_ratio=float(np.max(torque_ratio[:valid_steps])) if valid_steps else math.nan,
        initial_sink=sink,
        robot_name=robot_name,
        settings=settings,
        trace={
            "t": t0 + h * np.arange(valid_steps),
            "force": force[:valid_steps],
            "moment": moment[:valid_steps],
            "contacts": contacts[:valid_steps],
            "sole_position": sole_pos[:valid_steps],
            "sole_normal": sole_z[:valid_steps],
            "base": base_now[:valid_steps],
        },
    )
