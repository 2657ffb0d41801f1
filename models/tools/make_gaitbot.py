#!/usr/bin/env python3
"""Generate the bundled humanoid `gaitbot`: models/gaitbot.urdf and models/gaitbot.toml.

The robot is described below as plain data (links with one solid primitive each, joints
with their limits). From it this script

1. writes the URDF, computing every link's inertia from its primitive and its mass with the
   formulas for solid homogeneous bodies (no scaling), the centre of mass at the
   primitive's centre, and the same primitive as visual and collision geometry;
2. loads that URDF with Pinocchio and solves for the nominal standing posture: knees bent
   by NOMINAL_KNEE, feet flat, trunk upright, arms slightly out and bent, and the hip pitch
   chosen by bisection so that the whole-body centre of mass lies exactly over the
   midpoint of the two sole centres;
3. writes the description file (TOML) with the resulting joint angles and CoM height.

Frames and signs: x forward, y left, z up. In the zero configuration the robot stands
straight with legs vertical and feet flat. Every joint axis is +x (roll), +y (pitch) or +z
(yaw) on both sides, so a joint angle is a right-handed rotation about that world axis in
the zero posture. Consequences: positive knee = natural flexion, negative hip pitch = thigh
forward, negative ankle pitch = toes up, negative elbow = natural flexion; a left/right
mirror posture has equal pitch angles and opposite roll and yaw angles.

Usage:  python3 models/tools/make_gaitbot.py [--out DIR]
(DIR defaults to the models/ directory that holds this script's tools/ folder.)
Output is deterministic: rerunning reproduces the committed files byte for byte.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

# ---------------------------------------------------------------------------------------
# Design constants (metres, kilograms, radians).

HIP_HALF_WIDTH = 0.095   # lateral offset waist -> hip centre; foot separation = 2x this
HIP_DROP = 0.08          # vertical offset waist origin -> hip centre (hip is below)
THIGH = 0.33             # hip centre -> knee axis
SHANK = 0.33             # knee axis -> ankle centre
ANKLE_HEIGHT = 0.09      # ankle centre above the sole
SOLE_AHEAD = 0.025       # sole centre ahead of the ankle centre
SOLE_LENGTH = 0.22
SOLE_WIDTH = 0.13
FOOT_THICKNESS = 0.05

TRUNK_RISE = 0.10        # waist origin -> trunk yaw/pitch axes
NECK_RISE = 0.36         # trunk pitch axis -> neck yaw axis
NECK_LENGTH = 0.04       # neck yaw -> neck pitch axis
SHOULDER_Y = 0.215       # chest centre line -> shoulder centre
SHOULDER_Z = 0.28        # trunk pitch axis -> shoulder centre
UPPER_ARM = 0.27         # shoulder centre -> elbow axis
FOREARM = 0.25           # elbow axis -> wrist centre

NOMINAL_KNEE = 0.6
NOMINAL_SHOULDER_ROLL = 0.15   # left arm out (right arm: the mirror, -0.15)
NOMINAL_ELBOW = -0.4           # negative = flexion (forearm forward)

FOOT_SEPARATION = 2.0 * HIP_HALF_WIDTH

# ---------------------------------------------------------------------------------------
# Plain data.


@dataclass(frozen=True)
class Shape:
    """A solid primitive in link coordinates: its centre is also the link's CoM.

    kind: "box" (size = (x, y, z) edge lengths), "cylinder" (size = (radius, length),
    axis = the link axis it lies along) or "sphere" (size = (radius,)).
    """

    kind: str
    size: tuple
    centre: tuple = (0.0, 0.0, 0.0)
    axis: str = "z"


@dataclass(frozen=True)
class Link:
    name: str
    mass: float | None       # None: a massless frame link (no inertial, no geometry)
    shape: Shape | None = None
    material: str = "shell"


@dataclass(frozen=True)
class Joint:
    name: str
    parent: str
    child: str
    xyz: tuple               # joint origin in the parent link frame (rpy is always zero)
    axis: str | None = None  # "x", "y", "z"; None for a fixed joint
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0      # N m
    velocity: float = 0.0    # rad/s


def cyl(radius, length, centre=(0.0, 0.0, 0.0), axis="z"):
    return Shape("cylinder", (radius, length), centre, axis)


def box(sx, sy, sz, centre=(0.0, 0.0, 0.0)):
    return Shape("box", (sx, sy, sz), centre)


def sphere(radius, centre=(0.0, 0.0, 0.0)):
    return Shape("sphere", (radius,), centre)


# The left half of the limbs, written once; the right half is its mirror image.
LEFT_LEG = [
    (Joint("l_hip_yaw", "waist", "l_hip_yaw_link", (0.0, HIP_HALF_WIDTH, -HIP_DROP),
           "z", -0.6, 0.8, 100.0, 6.0),
     Link("l_hip_yaw_link", 0.6, cyl(0.035, 0.05, (0.0, 0.0, 0.035)), "joint")),
    (Joint("l_hip_roll", "l_hip_yaw_link", "l_hip_roll_link", (0.0, 0.0, 0.0),
           "x", -0.5, 0.8, 200.0, 6.0),
     Link("l_hip_roll_link", 0.6, cyl(0.03, 0.08, axis="x"), "joint")),
    (Joint("l_hip_pitch", "l_hip_roll_link", "l_thigh", (0.0, 0.0, 0.0),
           "y", -1.8, 1.0, 250.0, 7.0),
     Link("l_thigh", 6.0, cyl(0.07, 0.27, (0.0, 0.0, -0.195)))),
    (Joint("l_knee", "l_thigh", "l_shank", (0.0, 0.0, -THIGH),
           "y", 0.0, 2.4, 300.0, 8.0),
     Link("l_shank", 3.2, cyl(0.05, 0.30, (0.0, 0.0, -0.15)))),
    (Joint("l_ankle_pitch", "l_shank", "l_ankle_link", (0.0, 0.0, -SHANK),
           "y", -1.0, 0.8, 200.0, 8.0),
     Link("l_ankle_link", 0.4, cyl(0.025, 0.06, axis="x"), "joint")),
    (Joint("l_ankle_roll", "l_ankle_link", "l_foot", (0.0, 0.0, 0.0),
           "x", -0.5, 0.5, 120.0, 8.0),
     Link("l_foot", 1.5, box(SOLE_LENGTH, SOLE_WIDTH, FOOT_THICKNESS,
                              (SOLE_AHEAD, 0.0, -ANKLE_HEIGHT + FOOT_THICKNESS / 2)), "sole")),
    (Joint("l_sole_joint", "l_foot", "l_sole", (SOLE_AHEAD, 0.0, -ANKLE_HEIGHT)),
     Link("l_sole", None)),
]

LEFT_ARM = [
    (Joint("l_shoulder_pitch", "chest", "l_shoulder_pitch_link", (0.0, SHOULDER_Y, SHOULDER_Z),
           "y", -3.0, 1.0, 80.0, 6.0),
     Link("l_shoulder_pitch_link", 0.5, cyl(0.04, 0.05, (0.0, -0.02, 0.0), "y"), "joint")),
    (Joint("l_shoulder_roll", "l_shoulder_pitch_link", "l_shoulder_roll_link", (0.0, 0.0, 0.0),
           "x", -0.3, 2.6, 80.0, 6.0),
     Link("l_shoulder_roll_link", 0.5, cyl(0.035, 0.07, axis="x"), "joint")),
    (Joint("l_shoulder_yaw", "l_shoulder_roll_link", "l_upper_arm", (0.0, 0.0, 0.0),
           "z", -1.6, 1.6, 40.0, 6.0),
     Link("l_upper_arm", 2.0, cyl(0.042, 0.22, (0.0, 0.0, -0.16)))),
    (Joint("l_elbow", "l_upper_arm", "l_forearm", (0.0, 0.0, -UPPER_ARM),
           "y", -2.4, 0.0, 40.0, 6.0),
     Link("l_forearm", 1.3, cyl(0.035, 0.22, (0.0, 0.0, -0.11)))),
    (Joint("l_wrist_yaw", "l_forearm", "l_wrist_yaw_link", (0.0, 0.0, -FOREARM),
           "z", -1.6, 1.6, 15.0, 8.0),
     Link("l_wrist_yaw_link", 0.2, cyl(0.03, 0.04, (0.0, 0.0, 0.02)), "joint")),
    (Joint("l_wrist_pitch", "l_wrist_yaw_link", "l_wrist_pitch_link", (0.0, 0.0, 0.0),
           "y", -1.0, 1.0, 15.0, 8.0),
     Link("l_wrist_pitch_link", 0.2, cyl(0.025, 0.05, axis="y"), "joint")),
    (Joint("l_wrist_roll", "l_wrist_pitch_link", "l_palm", (0.0, 0.0, 0.0),
           "x", -0.8, 0.8, 15.0, 8.0),
     Link("l_palm", 0.5, box(0.08, 0.03, 0.10, (0.0, 0.0, -0.07)))),
    (Joint("l_hand_joint", "l_palm", "l_hand", (0.0, 0.0, 0.0)),
     Link("l_hand", None)),
]

TRUNK_AND_HEAD = [
    (Joint("trunk_yaw", "waist", "trunk_yaw_link", (0.0, 0.0, TRUNK_RISE),
           "z", -1.0, 1.0, 150.0, 4.0),
     Link("trunk_yaw_link", 0.8, cyl(0.06, 0.04), "joint")),
    (Joint("trunk_pitch", "trunk_yaw_link", "chest", (0.0, 0.0, 0.0),
           "y", -0.3, 0.5, 200.0, 4.0),
     Link("chest", 15.0, box(0.20, 0.32, 0.30, (0.0, 0.0, 0.19)))),
    (Joint("neck_yaw", "chest", "neck_yaw_link", (0.0, 0.0, NECK_RISE),
           "z", -1.3, 1.3, 10.0, 5.0),
     Link("neck_yaw_link", 0.5, cyl(0.03, 0.05, (0.0, 0.0, 0.02)), "joint")),
    (Joint("neck_pitch", "neck_yaw_link", "head", (0.0, 0.0, NECK_LENGTH),
           "y", -0.6, 0.8, 10.0, 5.0),
     Link("head", 4.0, sphere(0.095, (0.01, 0.0, 0.09)), "head")),
    (Joint("camera_joint", "head", "camera", (0.1, 0.0, 0.09)),
     Link("camera", None)),
]

WAIST = Link("waist", 8.5, box(0.18, 0.28, 0.13, (0.0, 0.0, 0.025)))

MATERIALS = {
    "shell": (0.75, 0.77, 0.80, 1.0),
    "joint": (0.25, 0.27, 0.32, 1.0),
    "sole": (0.15, 0.15, 0.15, 1.0),
    "head": (0.90, 0.91, 0.93, 1.0),
}


def mirror_name(name: str) -> str:
    assert name.startswith("l_"), name
    return "r_" + name[2:]


def mirror(chain):
    """Right-side copy of a left chain: y -> -y; roll and yaw limits negated and swapped."""
    out = []
    for joint, link in chain:
        x, y, z = joint.xyz
        lower, upper = joint.lower, joint.upper
        if joint.axis in ("x", "z"):
            lower, upper = -upper, -lower
        parent = mirror_name(joint.parent) if joint.parent.startswith("l_") else joint.parent
        j = replace(joint, name=mirror_name(joint.name), parent=parent,
                    child=mirror_name(joint.child), xyz=(x, -y, z), lower=lower, upper=upper)
        shape = link.shape
        if shape is not None:
            cx, cy, cz = shape.centre
            shape = replace(shape, centre=(cx, -cy, cz))
        out.append((j, replace(link, name=mirror_name(link.name), shape=shape)))
    return out


def robot():
    """All links and joints, in the order they are written (parents before children)."""
    chains = [LEFT_LEG, mirror(LEFT_LEG), TRUNK_AND_HEAD, LEFT_ARM, mirror(LEFT_ARM)]
    links = [WAIST]
    joints = []
    for chain in chains:
        for joint, link in chain:
            joints.append(joint)
            links.append(link)
    return links, joints


# ---------------------------------------------------------------------------------------
# Inertia of solid primitives (about the centre, in link axes).


def inertia(shape: Shape, mass: float) -> np.ndarray:
    if shape.kind == "box":
        a, b, c = shape.size
        return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    if shape.kind == "cylinder":
        r, length = shape.size
        along = mass * r * r / 2.0
        across = mass * (3.0 * r * r + length * length) / 12.0
        d = [across, across, across]
        d["xyz".index(shape.axis)] = along
        return np.diag(d)
    if shape.kind == "sphere":
        (r,) = shape.size
        return np.eye(3) * (0.4 * mass * r * r)
    raise ValueError(f"unknown primitive {shape.kind!r}")


# ---------------------------------------------------------------------------------------
# URDF text.


def num(x: float) -> str:
    """Shortest text of x rounded to 12 significant digits (no '-0')."""
    return repr(float(f"{float(x):.12g}") + 0.0)


def vec(v) -> str:
    return " ".join(num(x) for x in v)


# Rotation taking a primitive's z axis (URDF cylinders lie along z) onto the link axis.
CYLINDER_RPY = {"x": (0.0, math.pi / 2, 0.0), "y": (math.pi / 2, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}


def geometry_xml(shape: Shape) -> str:
    if shape.kind == "box":
        return f'<box size="{vec(shape.size)}"/>'
    if shape.kind == "cylinder":
        return f'<cylinder radius="{num(shape.size[0])}" length="{num(shape.size[1])}"/>'
    return f'<sphere radius="{num(shape.size[0])}"/>'


def link_xml(link: Link) -> list[str]:
    if link.mass is None:
        return [f'  <link name="{link.name}"/>']
    s = link.shape
    i = inertia(s, link.mass)
    rpy = CYLINDER_RPY[s.axis] if s.kind == "cylinder" else (0.0, 0.0, 0.0)
    origin = f'<origin xyz="{vec(s.centre)}" rpy="{" ".join(repr(a) for a in rpy)}"/>'
    return [
        f'  <link name="{link.name}">',
        "    <inertial>",
        f'      <origin xyz="{vec(s.centre)}" rpy="0 0 0"/>',
        f'      <mass value="{num(link.mass)}"/>',
        f'      <inertia ixx="{num(i[0, 0])}" ixy="0" ixz="0" iyy="{num(i[1, 1])}" iyz="0"'
        f' izz="{num(i[2, 2])}"/>',
        "    </inertial>",
        "    <visual>",
        f"      {origin}",
        f"      <geometry>{geometry_xml(s)}</geometry>",
        f'      <material name="{link.material}"/>',
        "    </visual>",
        "    <collision>",
        f"      {origin}",
        f"      <geometry>{geometry_xml(s)}</geometry>",
        "    </collision>",
        "  </link>",
    ]


AXIS_XYZ = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}


def joint_xml(j: Joint) -> list[str]:
    kind = "fixed" if j.axis is None else "revolute"
    lines = [
        f'  <joint name="{j.name}" type="{kind}">',
        f'    <parent link="{j.parent}"/>',
        f'    <child link="{j.child}"/>',
        f'    <origin xyz="{vec(j.xyz)}" rpy="0 0 0"/>',
    ]
    if j.axis is not None:
        lines += [
            f'    <axis xyz="{AXIS_XYZ[j.axis]}"/>',
            f'    <limit lower="{num(j.lower)}" upper="{num(j.upper)}" effort="{num(j.effort)}"'
            f' velocity="{num(j.velocity)}"/>',
        ]
    lines.append("  </joint>")
    return lines


def urdf_text() -> str:
    links, joints = robot()
    total = sum(l.mass for l in links if l.mass is not None)
    out = [
        '<?xml version="1.0"?>',
        "<!-- gaitbot: the humanoid bundled with gait (WABIAN-2R class).",
        "     Generated by models/tools/make_gaitbot.py; edit that script, not this file.",
        "     x forward, y left, z up; zero configuration = standing straight, feet flat.",
        f"     {len(links)} links, {sum(j.axis is not None for j in joints)} revolute joints,"
        f" total mass {num(total)} kg. -->",
        '<robot name="gaitbot">',
    ]
    for name, rgba in MATERIALS.items():
        out += [f'  <material name="{name}">', f'    <color rgba="{vec(rgba)}"/>', "  </material>"]
    by_child = {j.child: j for j in joints}
    for link in links:
        if link.name in by_child:
            out += joint_xml(by_child[link.name])
        out += link_xml(link)
    out.append("</robot>")
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------------------
# Nominal posture (Pinocchio).

LEGS = ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]
ARMS = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
        "wrist_yaw", "wrist_pitch", "wrist_roll"]


def nominal_joints(hip_pitch: float) -> dict[str, float]:
    ankle = -(hip_pitch + NOMINAL_KNEE)   # thigh + shank + foot pitches sum to zero: flat foot
    return {
        "l_hip_pitch": hip_pitch, "l_knee": NOMINAL_KNEE, "l_ankle_pitch": ankle,
        "r_hip_pitch": hip_pitch, "r_knee": NOMINAL_KNEE, "r_ankle_pitch": ankle,
        "l_shoulder_roll": NOMINAL_SHOULDER_ROLL, "l_elbow": NOMINAL_ELBOW,
        "r_shoulder_roll": -NOMINAL_SHOULDER_ROLL, "r_elbow": NOMINAL_ELBOW,
    }


def stance(pin, model, data, joints: dict[str, float]):
    """CoM and sole placements relative to the sole midpoint, waist orientation identity.

    Returns (q, com, left_sole, right_sole) with q's base translation chosen so that the
    midpoint of the two sole centres is the world origin.
    """
    q = pin.neutral(model)               # base at the origin, identity orientation
    for name, value in joints.items():
        q[model.joints[model.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(model, data, q)
    mid = 0.5 * (data.oMf[model.getFrameId("l_sole")].translation
                 + data.oMf[model.getFrameId("r_sole")].translation)
    q[:3] = -mid
    pin.framesForwardKinematics(model, data, q)
    com = pin.centerOfMass(model, data, q)
    return (q, com, data.oMf[model.getFrameId("l_sole")], data.oMf[model.getFrameId("r_sole")])


def solve_nominal(urdf_path: Path):
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    data = model.createData()

    def com_x(h):
        return stance(pin, model, data, nominal_joints(h))[1][0]

    # CoM x over the sole midpoint, as a function of the hip pitch: bisection on a bracket
    # until the interval cannot shrink further in floating point (deterministic).
    lo, hi = -0.8, 0.2
    f_lo, f_hi = com_x(lo), com_x(hi)
    if not f_lo * f_hi < 0.0:
        raise RuntimeError(f"hip pitch bracket does not straddle the root: {f_lo}, {f_hi}")
    while True:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        f_mid = com_x(mid)
        if f_mid == 0.0:
            lo = hi = mid
            break
        if (f_mid < 0.0) == (f_lo < 0.0):
            lo, f_lo = mid, f_mid
        else:
            hi, f_hi = mid, f_mid
    h = lo if abs(f_lo) <= abs(f_hi) else hi

    joints = nominal_joints(h)
    q, com, left, right = stance(pin, model, data, joints)
    sep = left.translation[1] - right.translation[1]
    checks = {
        "com x": com[0], "com y": com[1],
        "sole x": left.translation[0] - right.translation[0],
        "sole z": left.translation[2] - right.translation[2],
        "foot separation": sep - FOOT_SEPARATION,
        "left sole rotation": np.abs(left.rotation - np.eye(3)).max(),
        "right sole rotation": np.abs(right.rotation - np.eye(3)).max(),
    }
    for what, err in checks.items():
        if abs(err) > 1e-12:
            raise RuntimeError(f"nominal posture: {what} off by {err}")
    head = next(link.shape for _, link in TRUNK_AND_HEAD if link.name == "head")
    top = data.oMf[model.getFrameId("head")].translation[2] + head.centre[2] + head.size[0]
    return {
        "joints": joints,
        "com_height": float(com[2]),
        "waist": q[:3].copy(),
        "mass": pin.computeTotalMass(model),
        "nq_actuated": model.nq - 7,
        "head_top_nominal": float(top),
    }


def toml_text(nominal) -> str:
    def names(prefix, parts):
        return "[" + ", ".join(f'"{prefix}{p}"' for p in parts) + "]"

    lines = [
        "# gaitbot: the humanoid bundled with gait. Generated by models/tools/make_gaitbot.py",
        "# (edit that script, not this file). Lengths in metres, angles in radians.",
        'name = "gaitbot"',
        'urdf = "gaitbot.urdf"          # relative to this file',
        'base_link = "waist"            # the pelvis, root of the URDF',
        "",
        "[feet]",
        'left_sole = "l_sole"           # frame at the centre of the sole, z along the normal',
        'right_sole = "r_sole"',
        f"sole_length = {SOLE_LENGTH!r}             # along the sole frame's x",
        f"sole_width = {SOLE_WIDTH!r}              # along the sole frame's y",
        "",
        "[legs]                         # hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll",
        f"left = {names('l_', LEGS)}",
        f"right = {names('r_', LEGS)}",
        "",
        "[arms]                         # shoulder pitch, roll, yaw, elbow, wrist yaw, pitch, roll",
        f"left = {names('l_', ARMS)}",
        f"right = {names('r_', ARMS)}",
        "",
        "[hands]",
        'left = "l_hand"                # frame at the wrist centre',
        'right = "r_hand"',
        "",
        "[nominal]",
        "# Standing posture: soles flat on z = 0 at y = +/- foot_separation / 2 and the same x,",
        "# waist upright, whole-body CoM exactly above the sole midpoint at com_height.",
        f"foot_separation = {FOOT_SEPARATION!r}",
        f"com_height = {nominal['com_height']!r}",
        "",
        "[nominal.joints]               # joints not listed are zero",
    ]
    for name, value in nominal["joints"].items():
        lines.append(f"{name} = {float(value)!r}")
    lines += [
        "",
        "[limits]                       # footstep bounds for the planner",
        "max_stride = 0.35              # longest step length (sole centre to sole centre, x)",
        "min_step_width = 0.14          # narrowest lateral sole distance (sole width + 1 cm)",
        "max_step_width = 0.30          # widest lateral sole distance",
    ]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    here = Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=here,
                        help="directory to write gaitbot.urdf and gaitbot.toml (default: %(default)s)")
    parser.add_argument("--quiet", action="store_true", help="print no summary")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    urdf_path = args.out / "gaitbot.urdf"
    urdf_path.write_text(urdf_text(), encoding="utf-8")
    nominal = solve_nominal(urdf_path)
    (args.out / "gaitbot.toml").write_text(toml_text(nominal), encoding="utf-8")
    if not args.quiet:
        w = nominal["waist"] + 0.0   # no "-0.000000"
        print(f"wrote {urdf_path} and {args.out / 'gaitbot.toml'}")
        print(f"total mass {nominal['mass']:.3f} kg, {nominal['nq_actuated']} actuated joints")
        print(f"nominal: com_height {nominal['com_height']:.6f} m, waist at "
              f"({w[0]:.6f}, {w[1]:.6f}, {w[2]:.6f}) m from the sole midpoint")
        print(f"nominal: top of the head {nominal['head_top_nominal']:.4f} m above the ground")
        for name, value in nominal["joints"].items():
            print(f"  {name} = {value!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
