"""The robot on a floor as a MuJoCo model, and the URDF read through MuJoCo's own importer
(no URDF parser here): the link tree, the moving joints, their effort limits.

The URDF is given to MuJoCo with a ``<mujoco><compiler .../></mujoco>`` extension (MuJoCo's
documented way to pass compiler options in a URDF) that keeps every link as a body
(``fusestatic="false"``): the sole frames and hands are links joined by fixed joints, and
the joint order of Pinocchio is a walk over the full link tree.
"""
from __future__ import annotations

import math
import os
import re
from pathlib import Path
from typing import Any, List, Mapping

from .files import _get
from .settings import DEFAULT, GRAVITY, SimError, SimSettings

#: Compiler options given to MuJoCo's URDF import: every link a body (no fusion of fixed
#: joints), meshes relative to the URDF's directory, angles in radians as URDF has them.
_COMPILER = '<mujoco><compiler fusestatic="false" angle="radian" meshdir="{meshdir}"/></mujoco>'


def _mujoco() -> Any:
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("gait.sim needs MuJoCo: pip install 'gait[sim]'") from exc
    return mujoco


def read_urdf(urdf_path: "str | os.PathLike[str]") -> Any:
    """The URDF as a MuJoCo ``MjSpec`` (not compiled), every link a body.

    Raises SimError for a file that cannot be read or that MuJoCo's importer refuses, with
    MuJoCo's message. A URDF that carries its own ``<mujoco>`` element is read as it is.
    """
    mujoco = _mujoco()
    path = Path(urdf_path)
    if not path.is_file():
        raise SimError(f"URDF not found: {path}")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SimError(f"cannot read the URDF {path}: {exc}") from exc
    opening = re.search(r"<robot\b[^>]*>", text)
    if opening is None:
        raise SimError(f"{path} is not a URDF: it has no <robot> element")
    if "<mujoco" not in text:
        meshdir = str(path.resolve().parent).replace("&", "&amp;").replace('"', "&quot;")
        end = opening.end()
        text = text[:end] + _COMPILER.format(meshdir=meshdir) + text[end:]
    try:
        return mujoco.MjSpec.from_string(text)
    except ValueError as exc:
        raise SimError(f"MuJoCo cannot import the URDF {path}: {exc}") from exc


def _moving_joint(body: Any, urdf_path: object) -> "str | None":
    """The name of the moving joint that attaches ``body`` to its parent (``None`` for a fixed
    joint, which MuJoCo's import drops)."""
    mujoco = _mujoco()
    joints = list(body.joints)
    if not joints:
        return None
    kinds = (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)
    if len(joints) > 1 or joints[0].type not in kinds:
        raise SimError(f"{urdf_path}: joint {joints[0].name!r} of link {body.name!r} is not a "
                       "revolute, continuous or prismatic joint")
    return str(joints[0].name)


def joint_order(spec: Any, urdf_path: object = "the URDF") -> List[str]:
    """Names of the moving joints of ``spec`` (from :func:`read_urdf`) in Pinocchio's
    depth-first order.

    Pinocchio (through urdfdom) visits the child joints of a link sorted by joint name: a
    depth-first walk from the root link with name-sorted children. MuJoCo's import drops
    the names of fixed joints, so a fixed child is placed by its link's name instead; the
    order differs from Pinocchio's only where a link has a fixed child with moving joints
    below it and the fixed joint's name sorts elsewhere than its link's among the siblings
    (the tests compare with ``pin.buildModelFromUrdf``; patterns name their joints, and
    ``simulate`` uses ``pattern.joint_names`` when they are given).
    """
    roots = list(spec.worldbody.bodies)
    if len(roots) != 1:
        raise SimError(f"{urdf_path}: expected one root link, found {[b.name for b in roots]}")
    order: List[str] = []

    def visit(body: Any) -> None:
        keyed = []
        for child in body.bodies:
            name = _moving_joint(child, urdf_path)
            keyed.append((name if name is not None else str(child.name), name, child))
        for _, name, child in sorted(keyed, key=lambda entry: entry[0]):
            if name is not None:
                order.append(name)
            visit(child)

    visit(roots[0])
    return order


def pinocchio_joint_order(urdf_path: "str | os.PathLike[str]") -> List[str]:
    """Names of the moving joints in Pinocchio's depth-first order for this URDF (read
    through MuJoCo, :func:`joint_order`)."""
    return joint_order(read_urdf(urdf_path), urdf_path)


def urdf_robot_name(urdf_path: "str | os.PathLike[str]") -> str:
    """The ``name`` of the URDF's ``<robot>`` element, as MuJoCo reads it."""
    return str(read_urdf(urdf_path).modelname)


def build_model(
    urdf_path: "str | os.PathLike[str]",
    description: Mapping[str, Any],
    *,
    settings: SimSettings = DEFAULT,
) -> Any:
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
    base = str(_get(description, "base_link")) if "base_link" in description else None
    soles = (str(_get(description, "feet.left_sole")), str(_get(description, "feet.right_sole")))
    length = float(_get(description, "feet.sole_length"))
    width = float(_get(description, "feet.sole_width"))
    spec = read_urdf(urdf_path)
    # Fixed links fused into their moving parent when compiled, as MuJoCo's URDF import does
    # by default (read_urdf keeps them for the link tree): fewer bodies, the same physics.
    spec.compiler.fusestatic = True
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
        # The URDF import stores <limit effort> as the joint's actuator force range; the
        # clamp moves to the actuator's forcerange.
        e = float(j.actfrcrange[1]) if j.actfrclimited != mujoco.mjtLimited.mjLIMITED_FALSE else math.inf
        e = e if e > 0 else math.inf
        j.actfrclimited = 0
        if math.isfinite(e) and settings.servo_effort_limited:
            act.forcelimited = 1
            act.forcerange = [-e, e]
    return spec.compile()
