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
URDF text). MuJoCo's free joint uses ``qpos = [pos, quat w x y z]`` and ``qvel = [linear
velocity in WORLD, angular velocity in BODY frame]``; joints are mapped by name.

The settings, the measurement and the figures are documented in ``docs/sim.md``.
"""
from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple

import numpy as np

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
]

GRAVITY = 9.81  # m/s^2, the same as Pinocchio's default model.gravity


try:
    from ._gait import ParameterError as _ParameterError
except ImportError:  # pragma: no cover - the compiled module is not built: duck-typed use only
    _ParameterError = ValueError  # type: ignore[misc,assignment]


class SimError(_ParameterError):  # type: ignore[valid-type,misc]
    """A pattern, robot, description or option that the simulator cannot use (says what was
    expected). A :class:`gait.ParameterError`, hence a :class:`gait.GaitError` and a
    ``ValueError``."""


@dataclass(frozen=True)
class SimSettings:
    """Simulation settings, chosen once and the same for every pattern compared.

    The values and the measurements that led to them are in ``docs/sim.md``.
    """

    #: s, physics step (20 steps per 10 ms pattern sample).
    timestep: float = 0.0005
    #: MuJoCo solver: Newton, run to a tight tolerance.
    iterations: int = 200
    tolerance: float = 1e-12
    ls_iterations: int = 50
    #: Post-processing of friction forces that removes the creep of soft friction.
    noslip_iterations: int = 20
    noslip_tolerance: float = 1e-12
    #: Elliptic friction cones; impratio > 1 makes friction stiffer than the normal direction.
    impratio: float = 10.0
    #: Sole-floor contact: time constant (s) and damping ratio of the constraint, and
    #: impedance (d0, dwidth, width m, midpoint, power). Stiff: 1 ms (= 2 timesteps, the
    #: stiffest MuJoCo accepts), critically damped, d close to 1 (little constraint softness).
    contact_solref: Tuple[float, float] = (0.001, 1.0)
    contact_solimp: Tuple[float, float, float, float, float] = (0.99, 0.999, 0.0005, 0.5, 2.0)
    friction: float = 1.0
    #: Half thickness of the sole boxes (m); their bottom face lies in the sole frame's xy plane.
    sole_half_thickness: float = 0.005
    #: ideal mode: armature added to every joint (kg m^2), the inertial penalty of the drive.
    ideal_armature: float = 1e4
    #: servo mode: kp = effort / servo_full_effort_error (N m/rad), kd critically damped on
    #: the joint's own inertia (diagonal of the mass matrix in the first state).
    servo_full_effort_error: float = 0.05
    servo_damping_ratio: float = 1.0
    #: Fall detection: base height below this fraction of the initial, or base tilt above
    #: this angle (rad).
    fall_height_ratio: float = 0.7
    fall_tilt: float = math.radians(30.0)
    #: Friction cone: elliptic (True) or MuJoCo's default pyramidal.
    elliptic_cone: bool = True
    #: Clamp the servo torques to the URDF effort (False only to show stiff unlimited servos).
    servo_effort_limited: bool = True
    #: Joint reference interpolation between samples: "quintic" (C2, from q, v, a) or
    #: "cubic" (C1, from q, v; only to show what it spoils).
    interpolation: str = "quintic"
    #: CoP per sample: "centred" mean over [t_i - dt/2, t_i + dt/2], or "instant" (the value
    #: at t_i; only to show what it spoils).
    cop_window: str = "centred"
    #: s, samples this close to a lift-off or touchdown are reported as "near contact changes".
    contact_change_window: float = 0.05
    #: m, a planned sole this close to the ground (and flat) is in contact when the pattern has
    #: no ``phase``.
    contact_height: float = 1e-5
    #: N, measured normal force above which a sole counts as touching the floor.
    contact_force_threshold: float = 1.0


DEFAULT = SimSettings()

# gait.Pattern.phase holds the strings 'left', 'right', 'double'; integer codes are accepted
# from other producers of patterns.
PHASE_CODES = {0: "double", 1: "left", 2: "right"}


# --------------------------------------------------------------------------------------------
# Robot files
# --------------------------------------------------------------------------------------------


def load_description(path) -> Tuple[Path, dict]:
    """Read a robot description TOML; returns ``(urdf_path, description)``.

    The URDF path is resolved relative to the TOML file, as ``models/README.md`` specifies.
    """
    try:
        import tomllib
    except ImportError:  # pragma: no cover - Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef]
    path = Path(path)
    with path.open("rb") as f:
        desc = tomllib.load(f)
    if "urdf" not in desc:
        raise SimError(f"{path}: the description has no 'urdf' key; pass urdf_path= and "
                       "description= to simulate this robot")
    return (path.parent / desc["urdf"]).resolve(), desc


def _description_path(robot) -> Path:
    """The description TOML of ``robot``: a ``gait.Robot`` (found among the bundled models by
    its name), a bundled model name, or a path to a TOML."""
    from . import _models

    if isinstance(robot, (str, os.PathLike)):
        try:
            path = _models.resolve_description(robot)
        except Exception as exc:  # gait.ModelNotFoundError, gait.ParameterError
            raise SimError(str(exc)) from exc
        if not path.is_file():
            raise SimError(f"robot description not found: {path}")
        return path
    name = getattr(robot, "name", None)
    if not isinstance(name, str):
        raise SimError(
            f"robot must be a gait.Robot, a bundled model name or a description TOML path, "
            f"got {type(robot).__name__}"
        )
    path = _models.models_dir() / f"{name}.toml"
    if not path.is_file():
        raise SimError(
            f"the robot {name!r} is not a bundled model, so its files are unknown to gait.sim: "
            f"pass robot='path/to/{name}.toml' (the description it was loaded from)"
        )
    return path


def resolve_robot(pattern=None, robot=None, urdf_path=None, description=None) -> Tuple[Path, dict]:
    """The ``(urdf_path, description)`` to simulate, as :func:`simulate` chooses them.

    In order: ``urdf_path`` with ``description`` (a mapping, as read from a description
    TOML); ``robot`` (a ``gait.Robot`` of a bundled model, a bundled model name, or a
    description TOML path); the pattern's own robot (``pattern.robot`` of a ``gait.Pattern``,
    else its ``robot_name``).
    """
    if urdf_path is not None or description is not None:
        if urdf_path is None or description is None:
            raise SimError("give both urdf_path and description, or neither (then robot=...)")
        if not isinstance(description, Mapping):
            raise SimError(f"description must be a mapping (a parsed TOML), got {type(description).__name__}")
        return Path(urdf_path), dict(description)
    if robot is None:
        robot = getattr(pattern, "robot", None)
    if robot is None:
        robot = getattr(pattern, "robot_name", None) or None
    if robot is None:
        raise SimError(
            "no robot: the pattern names none (no 'robot' or 'robot_name'); pass robot= (a "
            "gait.Robot, a bundled model name or a description TOML) or urdf_path= and description="
        )
    return load_description(_description_path(robot))


def save_pattern(pattern, path) -> None:
    """Write the arrays :func:`simulate` reads (``dt, t, q, v, a, zmp_reference`` and, when
    present, ``zmp_multibody, phase, tau, joint_names, robot_name``) to an ``.npz`` file, for
    ``gait simulate FILE.npz`` and :func:`load_pattern`."""
    arrays: Dict[str, Any] = {"dt": np.float64(getattr(pattern, "dt"))}
    for name in ("t", "q", "v", "a", "zmp_reference", "zmp_multibody", "tau"):
        value = getattr(pattern, name, None)
        if value is not None:
            arrays[name] = np.asarray(value, dtype=float)
    for name in ("phase", "joint_names"):
        value = getattr(pattern, name, None)
        if value is not None:
            arrays[name] = np.asarray([str(x) for x in value])
    name = getattr(pattern, "robot_name", None)
    if name:
        arrays["robot_name"] = np.asarray(str(name))
    np.savez(path, **arrays)


def load_pattern(path):
    """A pattern read back from :func:`save_pattern`'s ``.npz`` (a namespace of arrays).

    Raises SimError for a file that is not such a pattern (and OSError if it cannot be read).
    """
    from types import SimpleNamespace

    import zipfile

    path = Path(path)
    if not path.is_file():
        raise SimError(f"pattern file not found: {path}")
    if not zipfile.is_zipfile(path):
        raise SimError(f"{path} is not a pattern file: not an .npz (as written by gait.sim.save_pattern)")
    try:
        with np.load(path, allow_pickle=False) as z:
            fields = {k: z[k] for k in z.files}
    except (ValueError, OSError, EOFError) as exc:
        raise SimError(f"{path} is not a pattern file (an .npz written by gait.sim.save_pattern): {exc}") from exc
    missing = [k for k in ("dt", "t", "q", "v", "a", "zmp_reference") if k not in fields]
    if missing:
        raise SimError(f"{path} is not a pattern file: it has no {', '.join(missing)} "
                       f"(it holds {', '.join(sorted(fields)) or 'nothing'})")
    pat = SimpleNamespace(**fields)
    pat.dt = float(np.asarray(pat.dt))
    if "robot_name" in fields:
        pat.robot_name = str(np.asarray(fields["robot_name"]))
    for name in ("phase", "joint_names"):
        if name in fields:
            setattr(pat, name, [str(x) for x in fields[name]])
    return pat


@dataclass
class _UrdfJoint:
    name: str
    kind: str
    parent: str
    child: str
    effort: float


def _parse_urdf(urdf_path) -> Tuple[str, List[_UrdfJoint]]:
    try:
        root = ET.parse(str(urdf_path)).getroot()
    except (OSError, ET.ParseError) as exc:
        raise SimError(f"cannot read the URDF {urdf_path}: {exc}") from exc
    joints = []
    for j in root.findall("joint"):
        lim = j.find("limit")
        effort = float(lim.get("effort", "inf")) if lim is not None else math.inf
        joints.append(
            _UrdfJoint(j.get("name"), j.get("type"), j.find("parent").get("link"),
                       j.find("child").get("link"), effort)
        )
    return root.get("name", ""), joints


def pinocchio_joint_order(urdf_path) -> List[str]:
    """Names of the moving joints in Pinocchio's depth-first order for this URDF.

    Pinocchio (through urdfdom) visits the child joints of a link sorted by joint name, so
    the order is a depth-first walk from the root with name-sorted children. The tests check
    this against ``pin.buildModelFromUrdf``.
    """
    _, joints = _parse_urdf(urdf_path)
    children: Dict[str, List[_UrdfJoint]] = {}
    child_links = set()
    for j in joints:
        children.setdefault(j.parent, []).append(j)
        child_links.add(j.child)
    roots = [link for link in children if link not in child_links]
    if len(roots) != 1:
        raise SimError(f"{urdf_path}: expected one root link, found {roots}")
    order: List[str] = []

    def visit(link: str) -> None:
        for j in sorted(children.get(link, []), key=lambda jj: jj.name):
            if j.kind not in ("fixed",):
                if j.kind not in ("revolute", "continuous", "prismatic"):
                    raise SimError(f"{urdf_path}: joint {j.name!r} of type {j.kind!r} is not supported")
                order.append(j.name)
            visit(j.child)

    visit(roots[0])
    return order


def _get(desc: Mapping, dotted: str):
    node: Any = desc
    for key in dotted.split("."):
        if not isinstance(node, Mapping) or key not in node:
            raise SimError(f"the robot description has no '{dotted}' key")
        node = node[key]
    return node


# --------------------------------------------------------------------------------------------
# Model
# --------------------------------------------------------------------------------------------


def _mujoco():
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("gait.sim needs MuJoCo: pip install 'gait[sim]'") from exc
    return mujoco


def build_model(urdf_path, description: Mapping, *, settings: SimSettings = DEFAULT):
    """The robot on a floor, as a MuJoCo model.

    * a free joint on the base link (MuJoCo's URDF import fixes the root to the world);
    * a floor plane z = 0 and, per sole, a box of the sole's size whose bottom face lies in
      the sole frame's xy plane (box-plane contacts are the 4 bottom corners, on the sole's
      edge, so any CoP inside the sole can be carried), plus a site ``<sole>`` at the sole
      frame;
    * only sole-floor contacts: every URDF geometry has collisions disabled (no self
      collisions, no shin or hand on the floor);
    * per joint a general actuator ``force = ctrl - kp q - kv qdot`` clamped to the URDF
      effort (used by the servo mode, disabled in the ideal mode), gains from ``settings``;
    * stiff contact and a converged Newton solver (``settings``, ``docs/sim.md``).
    """
    mujoco = _mujoco()
    urdf_path = Path(urdf_path)
    if not urdf_path.is_file():
        raise SimError(f"URDF not found: {urdf_path}")
    base = str(_get(description, "base_link")) if "base_link" in description else None
    soles = (str(_get(description, "feet.left_sole")), str(_get(description, "feet.right_sole")))
    length = float(_get(description, "feet.sole_length"))
    width = float(_get(description, "feet.sole_width"))
    _, ujoints = _parse_urdf(urdf_path)
    effort = {j.name: j.effort for j in ujoints}

    spec = mujoco.MjSpec.from_file(str(urdf_path))
    if base is None:
        base = spec.worldbody.first_body().name
    base_body = spec.body(base)
    if base_body is None:
        raise SimError(f"base link {base!r} not in {urdf_path}")
    base_body.add_freejoint(name="base")

    for g in spec.geoms:
        g.contype = 0
        g.conaffinity = 0

    o = spec.option
    o.timestep = settings.timestep
    o.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    o.solver = mujoco.mjtSolver.mjSOL_NEWTON
    o.iterations = settings.iterations
    o.tolerance = settings.tolerance
    o.ls_iterations = settings.ls_iterations
    o.noslip_iterations = settings.noslip_iterations
    o.noslip_tolerance = settings.noslip_tolerance
    o.cone = mujoco.mjtCone.mjCONE_ELLIPTIC if settings.elliptic_cone else mujoco.mjtCone.mjCONE_PYRAMIDAL
    o.impratio = settings.impratio
    o.gravity = [0.0, 0.0, -GRAVITY]

    contact = dict(
        condim=3,
        friction=[settings.friction, 0.005, 0.0001],
        solref=list(settings.contact_solref),
        solimp=list(settings.contact_solimp),
    )
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05],
        contype=0, conaffinity=1, rgba=[0.8, 0.8, 0.8, 1.0], **contact,
    )
    h = settings.sole_half_thickness
    for sole in soles:
        body = spec.body(sole)
        if body is None:
            raise SimError(f"sole frame {sole!r} is not a link of {urdf_path}")
        body.add_site(name=sole, pos=[0.0, 0.0, 0.0], size=[0.01, 0.01, 0.01])
        body.add_geom(
            name=f"{sole}_contact", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[length / 2, width / 2, h], pos=[0.0, 0.0, h],
            contype=1, conaffinity=0, mass=0.0, density=0.0, rgba=[0.1, 0.1, 0.1, 1.0], **contact,
        )

    # Actuators for the servo mode; their gains are set per joint in simulate().
    for j in spec.joints:
        if j.name == "base" or j.type == mujoco.mjtJoint.mjJNT_FREE:
            continue
        act = spec.add_actuator(name=j.name, target=j.name)
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        act.gainprm[0] = 1.0
        act.ctrllimited = 0
        j.actfrclimited = 0  # the URDF import's joint-level clamp; set by forcerange instead
        e = effort.get(j.name, math.inf)
        if math.isfinite(e) and settings.servo_effort_limited:
            act.forcelimited = 1
            act.forcerange = [-e, e]
    return spec.compile()


# --------------------------------------------------------------------------------------------
# Pattern checks and conversions
# --------------------------------------------------------------------------------------------


def _array(pattern, name: str, shape: Tuple[Optional[int], ...], required: bool = True):
    value = getattr(pattern, name, None)
    if value is None:
        if required:
            raise SimError(f"not a pattern: it has no '{name}' attribute")
        return None
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise SimError(f"pattern.{name} is not numeric: {exc}") from exc
    if arr.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, arr.shape)):
        want = "(" + ", ".join("?" if s is None else str(s) for s in shape) + ")"
        raise SimError(f"pattern.{name} has shape {arr.shape}, expected {want}")
    if not np.all(np.isfinite(arr)):
        raise SimError(f"pattern.{name} has non-finite values")
    return arr


@dataclass
class _Plan:
    dt: float
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    zmp_ref: np.ndarray
    zmp_mb: Optional[np.ndarray]
    tau: Optional[np.ndarray]
    phase: Optional[List[str]]
    joint_names: List[str]


def _check_pattern(pattern, joint_names: List[str], robot: str) -> _Plan:
    if not hasattr(pattern, "q") or not hasattr(pattern, "t"):
        raise SimError(
            f"not a pattern: {type(pattern).__name__} has no 't'/'q' attributes "
            "(expected dt, t, q, v, a, zmp_reference)"
        )
    nj = len(joint_names)
    t = _array(pattern, "t", (None,))
    n = len(t)
    if n < 2:
        raise SimError(f"the pattern has {n} sample(s); at least 2 are needed")
    names = getattr(pattern, "joint_names", None)
    q = _array(pattern, "q", (n, None))
    if q.shape[1] != 7 + nj:
        raise SimError(
            f"pattern.q has {q.shape[1]} columns = 7 base + {q.shape[1] - 7} joints, but the "
            f"model {robot!r} has {nj} joints: expected q of shape ({n}, {7 + nj}) "
            "(base position, quaternion x y z w, joints in Pinocchio order)"
        )
    v = _array(pattern, "v", (n, 6 + nj))
    a = _array(pattern, "a", (n, 6 + nj))
    zr = _array(pattern, "zmp_reference", (n, 2))
    zm = _array(pattern, "zmp_multibody", (n, 2), required=False)
    tau = _array(pattern, "tau", (n, nj), required=False)
    try:
        dt = float(getattr(pattern, "dt"))
    except (AttributeError, TypeError, ValueError) as exc:
        raise SimError("pattern.dt must be a number (s)") from exc
    if not dt > 0 or not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-9):
        raise SimError(f"pattern.t must be uniformly sampled at pattern.dt = {dt}")
    nrm = np.linalg.norm(q[:, 3:7], axis=1)
    if np.any(np.abs(nrm - 1.0) > 1e-6):
        raise SimError("pattern.q[:, 3:7] must be unit quaternions (x, y, z, w)")
    if names is not None:
        names = [str(x) for x in names]
        if sorted(names) != sorted(joint_names):
            missing = sorted(set(joint_names) - set(names))
            extra = sorted(set(names) - set(joint_names))
            raise SimError(f"pattern.joint_names do not match the model: missing {missing}, unknown {extra}")
    else:
        names = list(joint_names)
    phase = getattr(pattern, "phase", None)
    if phase is not None:
        phase = [_phase_name(p) for p in phase]
        if len(phase) != n:
            raise SimError(f"pattern.phase has {len(phase)} entries, expected {n}")
    return _Plan(dt, t, q, v, a, zr, zm, tau, phase, names)


def _phase_name(p) -> str:
    if isinstance(p, (bytes, str)):
        s = p.decode() if isinstance(p, bytes) else p
        s = s.lower()
        for key in ("double", "left", "right"):
            if s.startswith(key) or s == key[0] + "s":
                return key
        raise SimError(f"unknown support phase {p!r}; expected 'left', 'right' or 'double'")
    if hasattr(p, "name"):  # an enum
        return _phase_name(p.name)
    try:
        return PHASE_CODES[int(p)]
    except (KeyError, TypeError, ValueError) as exc:
        raise SimError(f"unknown support phase {p!r}; expected one of {PHASE_CODES}") from exc


def _quat_xyzw_to_wxyz(q):
    return np.array([q[3], q[0], q[1], q[2]])


def _rot_from_wxyz(w):
    a, b, c, d = w
    return np.array([
        [1 - 2 * (c * c + d * d), 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (b * c + a * d), 1 - 2 * (b * b + d * d), 2 * (c * d - a * b)],
        [2 * (b * d - a * c), 2 * (c * d + a * b), 1 - 2 * (b * b + c * c)],
    ])


class _Quintic:
    """C2 piecewise quintic Hermite interpolation of (q, v, a) samples, per column."""

    def __init__(self, dt: float, q: np.ndarray, v: np.ndarray, a: np.ndarray):
        self.dt = dt
        self.n = len(q)
        h = dt
        c0, c1, c2 = q[:-1], h * v[:-1], 0.5 * h * h * a[:-1]
        dp = q[1:] - c0 - c1 - c2
        dv = h * v[1:] - c1 - 2 * c2
        da = h * h * a[1:] - 2 * c2
        c3 = 10 * dp - 4 * dv + 0.5 * da
        c4 = -15 * dp + 7 * dv - da
        c5 = 6 * dp - 3 * dv + 0.5 * da
        self.c = np.stack([c0, c1, c2, c3, c4, c5])  # (6, N-1, ncols)

    def __call__(self, time: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        h = self.dt
        i = min(max(int(math.floor(time / h)), 0), self.n - 2)
        s = time / h - i
        c = self.c[:, i]
        p = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))))
        d1 = c[1] + s * (2 * c[2] + s * (3 * c[3] + s * (4 * c[4] + s * 5 * c[5])))
        d2 = 2 * c[2] + s * (6 * c[3] + s * (12 * c[4] + s * 20 * c[5]))
        return p, d1 / h, d2 / (h * h)


def _grid(dt: float, n: int, h: float, count: int) -> Tuple[np.ndarray, np.ndarray]:
    """Interval index and local coordinate of the times ``k h``, ``k < count`` (past the last
    sample the last interval continues)."""
    per = dt / h
    k = np.arange(count)
    i = np.minimum(np.floor(k / per + 1e-9).astype(int), n - 2)
    return i, (k * h - i * dt) / dt


def _table(interp, h: float, count: int) -> Tuple[np.ndarray, np.ndarray]:
    """Positions and velocities of ``interp`` at the times ``k h``, ``k < count`` (vectorised)."""
    i, s = _grid(interp.dt, interp.n, h, count)
    c = interp.c[:, i]  # (order, count, ncols)
    s = s[:, None]
    p = np.zeros_like(c[0])
    d1 = np.zeros_like(c[0])
    for j in range(len(c) - 1, -1, -1):  # Horner
        p = p * s + c[j]
        if j > 0:
            d1 = d1 * s + j * c[j]
    return p, d1 / interp.dt


class _Cubic:
    """C1 piecewise cubic Hermite interpolation of (q, v) samples (for comparison only)."""

    def __init__(self, dt: float, q: np.ndarray, v: np.ndarray):
        self.dt = dt
        self.n = len(q)
        h = dt
        c0, c1 = q[:-1], h * v[:-1]
        dp = q[1:] - c0 - c1
        dv = h * v[1:] - c1
        self.c = np.stack([c0, c1, 3 * dp - dv, -2 * dp + dv])

    def __call__(self, time: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        h = self.dt
        i = min(max(int(math.floor(time / h)), 0), self.n - 2)
        s = time / h - i
        c = self.c[:, i]
        p = c[0] + s * (c[1] + s * (c[2] + s * c[3]))
        d1 = c[1] + s * (2 * c[2] + s * 3 * c[3])
        d2 = 2 * c[2] + s * 6 * c[3]
        return p, d1 / h, d2 / (h * h)


# --------------------------------------------------------------------------------------------
# Result
# --------------------------------------------------------------------------------------------


def _stats(err: np.ndarray, mask: np.ndarray) -> Dict[str, float]:
    e = err[mask]
    e = e[np.isfinite(e)]
    if len(e) == 0:
        return {"rms": math.nan, "max": math.nan, "n": 0}
    return {"rms": float(np.sqrt(np.mean(e ** 2))), "max": float(np.max(e)), "n": int(len(e))}


@dataclass
class SimResult:
    """What a simulation measured. Lengths in m, angles in rad, times in s.

    ``cop`` is the measured centre of pressure per pattern sample (NaN after a fall or while
    no foot touches), averaged over ``[t_i - dt/2, t_i + dt/2]``. ``errors`` holds RMS/max
    statistics of ``|cop - zmp|`` (horizontal distance) against the reference and the
    multibody ZMP, over all samples and split by support (single/double) and by distance to
    contact changes (near/away).
    """

    mode: str
    feedforward: bool
    fell: bool
    fall_time: Optional[float]
    t: np.ndarray
    cop: np.ndarray
    zmp_reference: np.ndarray
    zmp_multibody: Optional[np.ndarray]
    support: List[str]
    near_contact_change: np.ndarray
    errors: Dict[str, Dict[str, Dict[str, float]]]
    final_base_position_error: float
    #: m, largest distance of a sole from its planned position, at the last sample.
    final_sole_position_error: float
    #: m/s, base speed when the simulation ended.
    final_base_speed: float
    final_base_orientation_error: float
    final_base_position: np.ndarray
    planned_base_position: np.ndarray
    max_joint_error: float
    foot_slip: float
    foot_tilt: float
    max_torque_ratio: float
    initial_sink: float
    robot_name: str = ""
    settings: SimSettings = field(default=DEFAULT, repr=False)
    #: Per physics step up to a fall, at times ``trace["t"]`` (s): ``force`` and ``moment``
    #: (steps, 2, 3), the ground reaction on each sole (left, right) in world axes, the
    #: moment about the world origin; ``contacts`` (steps, 2) the number of sole-floor contact
    #: points; ``sole_position`` and ``sole_normal`` (steps, 2, 3); ``base`` (steps, 7) the
    #: base pose ``[position, quaternion w x y z]`` (MuJoCo order).
    trace: Dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    def summary(self) -> str:
        """A text table of the figures."""
        lines = [
            f"{self.robot_name or 'robot'}: mode {self.mode}"
            + (f" (feed-forward {'on' if self.feedforward else 'off'})" if self.mode == "servo" else "")
            + f", {len(self.t)} samples, {self.t[-1] - self.t[0]:.2f} s",
            f"  fell: {'yes at t = %.3f s' % self.fall_time if self.fell else 'no'}",
            "  CoP error (mm)        reference ZMP        multibody ZMP",
            "                        RMS      max         RMS      max       samples",
        ]
        for key in ("all", "single", "double", "away", "near"):
            ref = self.errors["reference"][key]
            mb = self.errors.get("multibody", {}).get(key, {"rms": math.nan, "max": math.nan})
            lines.append(
                f"  {key:20s} {1e3 * ref['rms']:8.3f} {1e3 * ref['max']:8.3f}    "
                f"{1e3 * mb['rms']:8.3f} {1e3 * mb['max']:8.3f}   {ref['n']:6d}"
            )
        lines += [
            f"  final base position error  {1e3 * self.final_base_position_error:.3f} mm, "
            f"orientation error {math.degrees(self.final_base_orientation_error):.4f} deg, "
            f"speed {1e3 * self.final_base_speed:.3f} mm/s",
            f"  final sole position error  {1e3 * self.final_sole_position_error:.3f} mm",
            f"  max joint tracking error   {self.max_joint_error:.3e} rad",
            f"  foot slip {1e3 * self.foot_slip:.4f} mm, sole tilt {math.degrees(self.foot_tilt):.4f} deg",
            f"  max |torque| / effort      {self.max_torque_ratio:.3f}",
            f"  initial sink into the floor {1e6 * self.initial_sink:.2f} um (soft-contact equilibrium)",
        ]
        return "\n".join(lines)

    def plot(self, path: Optional[str] = None, *, title: Optional[str] = None):
        """Measured CoP against the reference (and multibody) ZMP, x and y against time, and
        the distance between them (mm); double support shaded, a fall marked."""
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True,
                                 gridspec_kw={"height_ratios": [1, 1, 0.8]})
        double = np.array([s == "double" for s in self.support])
        edges = np.flatnonzero(np.diff(np.r_[0, double.astype(int), 0]))
        for ax in axes:
            for lo, hi in zip(edges[::2], edges[1::2]):
                ax.axvspan(self.t[lo], self.t[min(hi, len(self.t) - 1)], color="0.92", lw=0)
        for k, (ax, lab) in enumerate(zip(axes[:2], ("x", "y"))):
            ax.plot(self.t, self.zmp_reference[:, k], color="k", lw=1.2, label="reference ZMP")
            if self.zmp_multibody is not None:
                ax.plot(self.t, self.zmp_multibody[:, k], color="tab:blue", lw=1.0, ls="--",
                        label="multibody ZMP (plan)")
            ax.plot(self.t, self.cop[:, k], color="tab:red", lw=0.9, label="measured CoP")
            ax.set_ylabel(f"{lab} (m)")
        err = 1e3 * np.linalg.norm(self.cop - self.zmp_reference, axis=1)
        axes[2].plot(self.t, err, color="tab:red", lw=0.8, label="|CoP - reference ZMP|")
        if self.zmp_multibody is not None:
            err_mb = 1e3 * np.linalg.norm(self.cop - self.zmp_multibody, axis=1)
            axes[2].plot(self.t, err_mb, color="tab:blue", lw=0.8, alpha=0.8,
                         label="|CoP - multibody ZMP|")
        axes[2].set_ylabel("error (mm)")
        axes[2].set_yscale("symlog", linthresh=1.0)
        axes[2].set_ylim(bottom=0)
        for ax in axes:
            ax.grid(alpha=0.3)
            if self.fell:
                ax.axvline(self.fall_time, color="tab:red", ls=":", lw=1.2)
        axes[0].legend(loc="best", fontsize=8)
        axes[2].legend(loc="upper left", fontsize=8)
        axes[2].set_xlabel("t (s); shaded: double support")
        e = self.errors["reference"]
        head = title or f"{self.robot_name} {self.mode}" + (
            f" (feed-forward {'on' if self.feedforward else 'off'})" if self.mode == "servo" else "")
        fall = f", FELL at {self.fall_time:.2f} s" if self.fell else ""
        axes[0].set_title(f"{head}: CoP - reference ZMP {1e3 * e['all']['rms']:.2f} mm RMS, "
                          f"{1e3 * e['away']['rms']:.2f} mm away from contact changes{fall}", fontsize=10)
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=110, bbox_inches="tight")
            plt.close(fig)
        return fig


# --------------------------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------------------------


class _Robot:
    """Index maps between the pattern (Pinocchio order) and the MuJoCo model."""

    def __init__(self, m, plan_joint_names: List[str], soles: Tuple[str, str]):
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

    def set_state(self, m, d, q, v):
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

    def qacc(self, q, v, a):
        """Pattern acceleration -> MuJoCo qacc (free joint linear part in the world frame).

        v_world = R v_base, so d/dt v_world = R (a_base + w x v_base), w in the base frame.
        """
        out = np.zeros(len(v))
        rot = _rot_from_wxyz(_quat_xyzw_to_wxyz(q[3:7]))
        out[0:3] = rot @ (a[0:3] + np.cross(v[3:6], v[0:3]))
        out[3:6] = a[3:6]
        return out

    def contact_wrench(self, m, d, buf):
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


def _cop_on_ground(force, moment):
    """Point on z = 0 about which the horizontal moment of the wrench vanishes (the CoP)."""
    fz = force[..., 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        px = -moment[..., 1] / fz
        py = moment[..., 0] / fz
    return np.stack([px, py], axis=-1)


def _servo_gains(m, d, robot: _Robot, settings: SimSettings):
    mujoco = robot.mujoco
    mujoco.mj_forward(m, d)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, full)
    inertia = full[robot.dadr, robot.dadr]
    kp = robot.effort / settings.servo_full_effort_error
    kp[~np.isfinite(kp)] = 1e3
    kd = 2.0 * settings.servo_damping_ratio * np.sqrt(kp * inertia)
    return kp, kd


def _planned_torques(m, plan: _Plan, robot: _Robot, support: List[str]):
    """Joint torques of the plan by inverse dynamics in contact (servo feed-forward).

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


def _load_share(support: str, sole_pos, zmp) -> Tuple[float, float]:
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


def _planned_support(m, plan: _Plan, robot: _Robot, settings: SimSettings):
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

    def __init__(self, m, d, robot: _Robot, q_ref: np.ndarray, settings: SimSettings):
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

    def __init__(self, m, d, robot: _Robot, q_ref: np.ndarray, v_ref: np.ndarray, plan: _Plan,
                 tau_ff, settings):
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
        return self.d.actuator_force[self.robot.act]


def _settle(m, d, robot: _Robot, plan: _Plan, drive: _IdealDrive) -> float:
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


def simulate(
    pattern,
    *,
    robot=None,
    urdf_path=None,
    description: Optional[Mapping] = None,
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
    damped on the joint's own inertia (implicit in velocity). ``tau_ff`` is ``pattern.tau``
    if present, else computed by :func:`_planned_torques`; ``feedforward=False`` drops it.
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
    joint_order = pinocchio_joint_order(urdf_path)
    robot_name = str(description.get("name", "")) or _parse_urdf(urdf_path)[0]
    pname = getattr(pattern, "robot_name", None)
    if pname and robot_name and str(pname) != robot_name:
        raise SimError(f"the pattern is for robot {str(pname)!r}, but the simulated model is "
                       f"{robot_name!r} ({urdf_path})")
    plan = _check_pattern(pattern, joint_order, robot_name)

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
