"""What the frames show: a pattern played as planned (:class:`Plan`), or a MuJoCo simulation
recorded step by step (:class:`Physics`), as one :class:`Shot` per frame, and what the whole
video shows besides the robot (:class:`Story`)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .. import sim as _sim
from .backend import RenderError, RenderParameterError, mujoco

#: (x, y, yaw, side, placed_by_regeneration) of one stance: m, m, rad, "left" or "right".
Footprint = Tuple[float, float, float, str, bool]


@dataclass
class Shot:
    """What one frame shows (world frame, m, s)."""

    t: float
    qpos: np.ndarray
    phase: str
    zmp_reference: Optional[np.ndarray]
    zmp_multibody: Optional[np.ndarray]
    cop: Optional[np.ndarray] = None
    #: (origin, force in N) per sole in contact.
    forces: Sequence[Tuple[np.ndarray, np.ndarray]] = ()


@dataclass
class Story:
    """What the whole video shows besides the robot."""

    title: str
    robot: str
    t0: float
    t1: float
    footprints: List[Footprint]
    #: m, (length, width) of a sole
    sole: Tuple[float, float]
    connection: Optional[float] = None
    connection_point: Optional[np.ndarray] = None
    fall: Optional[float] = None
    mode: str = "plan"
    #: N, the robot's weight (the force arrows are 1 m per weight)
    weight: float = 1.0
    speed: float = 1.0


class Plan:
    """A pattern's arrays in the visual model's coordinates, sampled at any time."""

    def __init__(self, pattern: Any, stage_model: Any, urdf_path: Path,
                 description: Mapping[str, Any]) -> None:
        self.dt = float(getattr(pattern, "dt"))
        self.t = np.asarray(getattr(pattern, "t"), dtype=float)
        self.q = np.asarray(getattr(pattern, "q"), dtype=float)
        names = list(getattr(pattern, "joint_names", None) or _sim.pinocchio_joint_order(urdf_path))
        n = len(self.t)
        if self.q.ndim != 2 or self.q.shape[1] != 7 + len(names) or len(self.q) != n or n < 2:
            raise RenderParameterError(
                f"pattern.q has shape {self.q.shape} for {len(self.t)} sample times; expected "
                f"(N >= 2, {7 + len(names)}): base pose (7) and the joints {names[:3]}...")
        if not (np.all(np.isfinite(self.q)) and np.isfinite(self.dt) and self.dt > 0):
            raise RenderParameterError("pattern.q or pattern.dt is not finite (or dt <= 0)")
        m = stage_model
        try:
            self.qadr = np.array([m.jnt_qposadr[m.joint(name).id] for name in names])
        except KeyError as exc:
            raise RenderParameterError(f"the pattern's joint {exc} is not a joint of {urdf_path}") from exc
        self.base = int(m.jnt_qposadr[m.joint("base").id])
        self.nq = int(m.nq)
        self.zmp_ref = self._opt(pattern, "zmp_reference")
        self.zmp_mb = self._opt(pattern, "zmp_multibody")
        phase = getattr(pattern, "phase", None)
        self.phase = [str(p) for p in phase] if phase is not None else None
        connection = getattr(pattern, "connection", None)
        self.connection = None if connection is None else float(connection.time)
        feet = description.get("feet", {})
        self.sole = (float(feet.get("sole_length", 0.2)), float(feet.get("sole_width", 0.1)))

    def _opt(self, pattern: Any, name: str) -> Optional[np.ndarray]:
        value = getattr(pattern, name, None)
        if value is None:
            return None
        arr = np.asarray(value, dtype=float)
        return arr if arr.shape == (len(self.t), 2) else None

    def _index(self, t: float) -> Tuple[int, float]:
        x = (t - self.t[0]) / self.dt
        k = int(np.clip(math.floor(x), 0, len(self.t) - 2))
        return k, float(np.clip(x - k, 0.0, 1.0))

    def qpos(self, t: float) -> np.ndarray:
        """MuJoCo qpos at time ``t``: linear between samples, the quaternion normalised."""
        k, a = self._index(t)
        q = (1 - a) * self.q[k] + a * self.q[k + 1]
        quat = q[3:7] / np.linalg.norm(q[3:7])
        out = np.zeros(self.nq)
        b = self.base
        out[b:b + 3] = q[0:3]
        out[b + 3:b + 7] = [quat[3], quat[0], quat[1], quat[2]]  # x y z w -> w x y z
        out[self.qadr] = q[7:]
        return out

    def shot(self, t: float, qpos: Optional[np.ndarray] = None) -> Shot:
        """The frame at ``t``: the planned state (or ``qpos``), the support phase of the
        nearest sample and the ZMPs interpolated."""
        k, a = self._index(t)

        def lerp(arr: Optional[np.ndarray]) -> Optional[np.ndarray]:
            return None if arr is None else (1 - a) * arr[k] + a * arr[k + 1]

        phase = self.phase[k + int(a >= 0.5)] if self.phase else "-"
        return Shot(t, self.qpos(t) if qpos is None else qpos, phase, lerp(self.zmp_ref),
                    lerp(self.zmp_mb))

    def footprints(self, m: Any, d: Any) -> List[Footprint]:
        """Every stance of each sole, from the support phases and the sole frame's pose
        (forward kinematics of the visual model ``m`` in ``d``) in the middle of the stance;
        a stance that begins after the connection of a regeneration is marked new."""
        if self.phase is None:
            return []
        mj = mujoco()
        out: List[Footprint] = []
        for side in ("left", "right"):
            try:
                site = m.site(f"gait_{side}_sole").id
            except KeyError:
                return []
            down = np.array([p in (side, "double") for p in self.phase])
            edges = np.flatnonzero(np.diff(np.r_[0, down.astype(int), 0]))
            for lo, hi in zip(edges[::2], edges[1::2]):
                mid = (lo + hi - 1) // 2
                d.qpos[:] = self.qpos(float(self.t[mid]))
                mj.mj_kinematics(m, d)
                x, y = d.site_xpos[site, :2]
                rot = d.site_xmat[site].reshape(3, 3)
                new = self.connection is not None and bool(self.t[lo] > self.connection + 1e-9)
                out.append((float(x), float(y), math.atan2(rot[1, 0], rot[0, 0]), side, new))
        return out


@dataclass
class Physics:
    """A simulation's states per physics step, recorded while :func:`gait.sim.simulate` ran."""

    result: _sim.SimResult
    t: np.ndarray
    qpos: np.ndarray
    #: joint name -> qpos address in the physics model
    adr: Dict[str, int]

    def step(self, t: float) -> int:
        """The physics step nearest to ``t`` (s)."""
        h = self.t[1] - self.t[0] if len(self.t) > 1 else 1.0
        return int(np.clip(np.round((t - self.t[0]) / h), 0, len(self.t) - 1))

    def visual_qpos(self, k: int, m: Any) -> np.ndarray:
        """The state of step ``k`` in the visual model ``m``'s qpos layout (joints by name)."""
        out = np.zeros(m.nq)
        for j in range(m.njnt):
            name = m.joint(j).name
            if name in self.adr:
                width = 7 if m.jnt_type[j] == 0 else 1  # mjJNT_FREE
                a, b = int(m.jnt_qposadr[j]), self.adr[name]
                out[a:a + width] = self.qpos[k, b:b + width]
        return out

    def shots(self, plan: Plan, times: np.ndarray, m: Any, fall: Optional[float]) -> Iterator[Shot]:
        """The frames at ``times``: the simulated state in the visual model ``m``, the plan's
        ZMPs, and while a sole carries load (and before ``fall``) the measured CoP and the
        ground reaction force under each loaded sole."""
        trace = self.result.trace
        threshold = _sim.DEFAULT.contact_force_threshold
        for t in times:
            k = self.step(float(t))
            shot = plan.shot(float(t), self.visual_qpos(k, m))
            force, moment = trace["force"][k], trace["moment"][k]
            if force.sum(axis=0)[2] > threshold and (fall is None or t < fall):
                shot.cop = ground_cop(force.sum(axis=0), moment.sum(axis=0))
                shot.forces = [(np.r_[ground_cop(f, mo), 0.0], f) for f, mo in zip(force, moment)
                               if f[2] > threshold]
            yield shot


def simulate_recorded(pattern: Any, **options: Any) -> Physics:
    """:func:`gait.sim.simulate`, recording the full MuJoCo state (base and joints) of every
    physics step, which ``SimResult.trace`` holds only for the base (``trace["base"]``).

    The state is read where ``simulate`` calls ``mujoco.mj_step1``, and the recorded base
    poses are checked to equal ``trace["base"]`` exactly, step for step (a ``qpos`` entry
    in the trace, if gait.sim has one, is used directly instead)."""
    mj = mujoco()
    records: List[np.ndarray] = []
    models: List[Any] = []
    original = mj.mj_step1

    def step1(m: Any, d: Any) -> Any:
        records.append(d.qpos.copy())
        if not models or models[-1] is not m:
            models.append(m)
        return original(m, d)

    mj.mj_step1 = step1
    try:
        result = _sim.simulate(pattern, **options)
    finally:
        mj.mj_step1 = original
    trace = result.trace
    base = np.asarray(trace["base"])
    n = len(base)
    qpos = np.asarray(trace["qpos"]) if "qpos" in trace else None
    if qpos is None and n:
        rec = np.asarray(records)
        for off in (0, 1):  # the step a fall was detected in is not in the trace
            seg = rec[len(rec) - n - off:len(rec) - off]
            if len(seg) == n and np.array_equal(seg[:, 0:7], base):
                qpos = seg
                break
    if qpos is None or not n:
        raise RenderError("could not record the simulated joint positions: the states seen at "
                          "mujoco.mj_step1 do not match SimResult.trace['base'] (gait.sim changed "
                          "how it steps; it should record trace['qpos'])")
    m = models[-1]
    adr = {m.joint(j).name: int(m.jnt_qposadr[j]) for j in range(m.njnt)}
    return Physics(result, np.asarray(trace["t"]), qpos, adr)


def ground_cop(force: np.ndarray, moment: np.ndarray) -> np.ndarray:
    """The point on z = 0 about which the horizontal moment of a ground wrench vanishes
    (``moment`` about the world origin): x = -M_y / F_z, y = M_x / F_z."""
    return np.array([-moment[1] / force[2], moment[0] / force[2]])
