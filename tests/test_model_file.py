"""Checks on the bundled robot files models/gaitbot.urdf and models/gaitbot.toml.

These test the files themselves with Pinocchio and the standard library only (not the gait
package): the URDF is a physically valid humanoid, and the description's nominal posture
really stands with its centre of mass over the middle of the feet.
"""

from __future__ import annotations

import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

MODELS = Path(__file__).resolve().parent.parent / "models"
URDF = MODELS / "gaitbot.urdf"
TOML = MODELS / "gaitbot.toml"
GENERATOR = MODELS / "tools" / "make_gaitbot.py"

# Inertia checks: principal moments must be positive and obey the triangle inequalities
# up to this relative tolerance (the URDF stores 12 significant digits).
INERTIA_RTOL = 1e-9
POSTURE_TOL = 1e-9     # m, CoM placement
FLAT_TOL = 1e-12       # rotation of the sole frames, and sole placement


@pytest.fixture(scope="module")
def desc():
    with TOML.open("rb") as f:
        return tomllib.load(f)


@pytest.fixture(scope="module")
def tree():
    return ET.parse(URDF).getroot()


@pytest.fixture(scope="module")
def model():
    return pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())


def nominal_stance(model, desc):
    """The nominal configuration with the base placed as the generator does: waist
    orientation identity, base translation such that the midpoint of the sole centres is
    the world origin. Returns (q, data)."""
    data = model.createData()
    q = pin.neutral(model)
    for name, value in desc["nominal"]["joints"].items():
        q[model.joints[model.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(model, data, q)
    left = data.oMf[model.getFrameId(desc["feet"]["left_sole"])].translation
    right = data.oMf[model.getFrameId(desc["feet"]["right_sole"])].translation
    q[:3] = -0.5 * (left + right)
    pin.framesForwardKinematics(model, data, q)
    return q, data


# --- the description file -------------------------------------------------------------


def test_description_keys(desc):
    assert set(desc) == {"name", "urdf", "base_link", "feet", "legs", "arms", "hands",
                         "nominal", "limits"}
    assert set(desc["feet"]) == {"left_sole", "right_sole", "sole_length", "sole_width"}
    assert set(desc["legs"]) == set(desc["arms"]) == set(desc["hands"]) == {"left", "right"}
    assert set(desc["nominal"]) == {"foot_separation", "com_height", "joints"}
    assert set(desc["limits"]) == {"max_stride", "min_step_width", "max_step_width"}
    assert desc["name"] == "gaitbot"
    assert (MODELS / desc["urdf"]).resolve() == URDF
    lim = desc["limits"]
    assert 0 < lim["min_step_width"] < desc["nominal"]["foot_separation"] < lim["max_step_width"]
    # Side by side at the minimum width the soles must not overlap.
    assert lim["min_step_width"] > desc["feet"]["sole_width"]


def test_description_names_exist(desc, model, tree):
    assert tree.get("name") == desc["name"]
    links = {l.get("name") for l in tree.iter("link")}
    parents = {j.find("parent").get("link") for j in tree.iter("joint")}
    children = {j.find("child").get("link") for j in tree.iter("joint")}
    roots = (links | parents) - children
    assert roots == {desc["base_link"]}
    names = {"legs": ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"],
             "arms": ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
                      "wrist_yaw", "wrist_pitch", "wrist_roll"]}
    for group, parts in names.items():
        for side in ("left", "right"):
            assert desc[group][side] == [f"{side[0]}_{p}" for p in parts]
            for joint in desc[group][side]:
                assert model.existJointName(joint), joint
                assert model.joints[model.getJointId(joint)].nq == 1
    for frame in (desc["feet"]["left_sole"], desc["feet"]["right_sole"],
                  desc["hands"]["left"], desc["hands"]["right"]):
        assert model.existFrame(frame), frame
    for joint in desc["nominal"]["joints"]:
        assert model.existJointName(joint), joint


# --- the URDF -------------------------------------------------------------------------


def test_parses_with_mass_and_joints(model):
    assert 55.0 <= pin.computeTotalMass(model) <= 75.0
    actuated = [model.names[i] for i in range(2, model.njoints)]   # 0 universe, 1 base
    assert len(actuated) >= 30
    assert model.nq == 7 + len(actuated) and model.nv == 6 + len(actuated)


def test_revolute_joints_have_limits(tree, model):
    revolute = [j for j in tree.iter("joint") if j.get("type") != "fixed"]
    assert len(revolute) == model.njoints - 2
    for j in revolute:
        assert j.get("type") == "revolute", j.get("name")
        limit = j.find("limit")
        assert limit is not None, j.get("name")
        lower, upper = float(limit.get("lower")), float(limit.get("upper"))
        assert lower < upper, j.get("name")
        assert float(limit.get("velocity")) > 0 and float(limit.get("effort")) > 0
        # Pinocchio read the same limits.
        jm = model.joints[model.getJointId(j.get("name"))]
        assert model.lowerPositionLimit[jm.idx_q] == lower
        assert model.upperPositionLimit[jm.idx_q] == upper
    leg = {j.get("name"): j for j in revolute}
    assert float(leg["l_knee"].find("limit").get("lower")) == 0.0
    assert float(leg["l_knee"].find("limit").get("upper")) >= 2.0
    for name in ("l_hip_pitch", "l_knee", "l_ankle_pitch"):
        assert 50.0 <= float(leg[name].find("limit").get("effort")) <= 300.0


def inertia_matrix(inertial):
    i = inertial.find("inertia")
    g = {k: float(i.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    return np.array([[g["ixx"], g["ixy"], g["ixz"]],
                     [g["ixy"], g["iyy"], g["iyz"]],
                     [g["ixz"], g["iyz"], g["izz"]]])


def test_inertias_physical(tree, model):
    moving = {j.find("child").get("link") for j in tree.iter("joint") if j.get("type") != "fixed"}
    for link in tree.iter("link"):
        inertial = link.find("inertial")
        if inertial is None:
            # Only fixed frame links may be massless.
            assert link.get("name") not in moving, link.get("name")
            continue
        assert float(inertial.find("mass").get("value")) > 0
        moments = np.linalg.eigvalsh(inertia_matrix(inertial))
        scale = moments.max()
        assert moments.min() > 0, link.get("name")
        a, b, c = moments
        for x, y, z in ((a, b, c), (b, c, a), (c, a, b)):
            assert x + y >= z - INERTIA_RTOL * scale, link.get("name")
    # Same check on what Pinocchio built (bodies after merging fixed frames).
    for inertia in model.inertias[1:]:
        moments = np.linalg.eigvalsh(inertia.inertia)
        assert inertia.mass > 0 and moments.min() > 0
        assert 2 * moments.max() <= moments.sum() * (1 + INERTIA_RTOL)


def solid_inertia(geometry, mass):
    """Inertia of a solid primitive about its centre, in its own axes (cylinder along z)."""
    (shape,) = list(geometry)
    if shape.tag == "box":
        a, b, c = map(float, shape.get("size").split())
        return mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    if shape.tag == "cylinder":
        r, h = float(shape.get("radius")), float(shape.get("length"))
        side = mass * (3 * r * r + h * h) / 12
        return np.diag([side, side, mass * r * r / 2])
    if shape.tag == "sphere":
        r = float(shape.get("radius"))
        return 0.4 * mass * r * r * np.eye(3)
    raise AssertionError(f"not a primitive: {shape.tag}")


def xyz_rpy(origin):
    xyz = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
    rpy = np.array([float(v) for v in origin.get("rpy", "0 0 0").split()])
    return xyz, pin.rpy.rpyToMatrix(*rpy)


def test_geometry_primitives_consistent_with_inertia(tree):
    for link in tree.iter("link"):
        shapes = link.findall("visual") + link.findall("collision")
        for s in shapes:
            (g,) = list(s.find("geometry"))
            assert g.tag in ("box", "cylinder", "sphere"), (link.get("name"), g.tag)
        inertial = link.find("inertial")
        if inertial is None:
            assert not shapes
            continue
        # One primitive per link, the same for visual and collision, and the inertia is
        # that of the solid primitive with the link's mass, centred at its centre.
        (visual,), (collision,) = link.findall("visual"), link.findall("collision")
        assert visual.find("origin").attrib == collision.find("origin").attrib
        (vg,), (cg,) = list(visual.find("geometry")), list(collision.find("geometry"))
        assert (vg.tag, vg.attrib) == (cg.tag, cg.attrib), link.get("name")
        mass = float(inertial.find("mass").get("value"))
        centre, rot = xyz_rpy(collision.find("origin"))
        com, com_rot = xyz_rpy(inertial.find("origin"))
        np.testing.assert_allclose(com, centre, atol=1e-12)
        expected = rot @ solid_inertia(collision.find("geometry"), mass) @ rot.T
        got = com_rot @ inertia_matrix(inertial) @ com_rot.T
        np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-12 * expected.max(),
                                   err_msg=link.get("name"))


def test_mass_distribution(tree):
    mass = {l.get("name"): float(l.find("inertial/mass").get("value"))
            for l in tree.iter("link") if l.find("inertial") is not None}
    expected = {"l_thigh": (5.5, 7.5), "l_shank": (2.8, 4.2), "l_foot": (1.0, 2.0),
                "waist": (7.0, 10.5), "chest": (13.0, 20.0), "head": (3.0, 5.0),
                "l_upper_arm": (1.5, 2.5), "l_forearm": (1.0, 1.6), "l_palm": (0.3, 0.8)}
    for name, (lo, hi) in expected.items():
        assert lo <= mass[name] <= hi, name
        other = "r" + name[1:] if name.startswith("l_") else name
        assert mass[other] == mass[name]


def test_kinematic_structure(desc, model):
    """Intersecting hip, ankle, shoulder and wrist axes; left/right mirror symmetry."""
    data = model.createData()
    q = pin.neutral(model)
    pin.framesForwardKinematics(model, data, q)

    def place(name):
        return data.oMi[model.getJointId(name)]

    for side in ("l", "r"):
        for group in (["hip_yaw", "hip_roll", "hip_pitch"], ["ankle_pitch", "ankle_roll"],
                      ["shoulder_pitch", "shoulder_roll", "shoulder_yaw"],
                      ["wrist_yaw", "wrist_pitch", "wrist_roll"]):
            p0 = place(f"{side}_{group[0]}").translation
            for joint in group[1:]:
                np.testing.assert_allclose(place(f"{side}_{joint}").translation, p0, atol=1e-15)
    # Every joint frame is aligned with the world in the zero configuration, and axes are
    # +x for roll, +y for pitch and knee/elbow, +z for yaw.
    axis_of = {"roll": 0, "pitch": 1, "knee": 1, "elbow": 1, "yaw": 2}
    for i in range(2, model.njoints):
        name = model.names[i]
        np.testing.assert_allclose(data.oMi[i].rotation, np.eye(3), atol=1e-15)
        shortname = model.joints[i].shortname()
        expected = "RX RY RZ".split()[next(v for k, v in axis_of.items() if name.endswith(k))]
        assert shortname.endswith(expected), (name, shortname)
    mirror = np.diag([1.0, -1.0, 1.0])
    for frame in model.frames:
        if frame.name.startswith("l_"):
            left = data.oMf[model.getFrameId(frame.name)].translation
            right = data.oMf[model.getFrameId("r_" + frame.name[2:])].translation
            np.testing.assert_allclose(right, mirror @ left, atol=1e-15, err_msg=frame.name)
    # Standing straight: legs vertical, soles flat, sole frames at the soles' bottom.
    for sole in (desc["feet"]["left_sole"], desc["feet"]["right_sole"]):
        np.testing.assert_allclose(data.oMf[model.getFrameId(sole)].rotation, np.eye(3),
                                   atol=FLAT_TOL)


def test_sole_frames_on_foot_bottom(desc, tree):
    joints = {j.find("child").get("link"): j for j in tree.iter("joint")}
    links = {l.get("name"): l for l in tree.iter("link")}
    for sole in (desc["feet"]["left_sole"], desc["feet"]["right_sole"]):
        joint = joints[sole]
        assert joint.get("type") == "fixed"
        assert links[sole].find("inertial") is None
        sole_xyz, sole_rot = xyz_rpy(joint.find("origin"))
        np.testing.assert_allclose(sole_rot, np.eye(3), atol=FLAT_TOL)
        foot = links[joint.find("parent").get("link")]
        box = foot.find("collision/geometry/box")
        assert box is not None
        length, width, height = map(float, box.get("size").split())
        assert length == desc["feet"]["sole_length"] and width == desc["feet"]["sole_width"]
        centre, rot = xyz_rpy(foot.find("collision/origin"))
        np.testing.assert_allclose(rot, np.eye(3), atol=FLAT_TOL)
        bottom_centre = centre - np.array([0.0, 0.0, height / 2])
        np.testing.assert_allclose(sole_xyz, bottom_centre, atol=1e-12)


# --- the nominal posture --------------------------------------------------------------


def test_nominal_posture_stands(desc, model):
    q, data = nominal_stance(model, desc)
    sep = desc["nominal"]["foot_separation"]
    left = data.oMf[model.getFrameId(desc["feet"]["left_sole"])]
    right = data.oMf[model.getFrameId(desc["feet"]["right_sole"])]
    np.testing.assert_allclose(left.translation, [0.0, sep / 2, 0.0], atol=FLAT_TOL)
    np.testing.assert_allclose(right.translation, [0.0, -sep / 2, 0.0], atol=FLAT_TOL)
    np.testing.assert_allclose(left.rotation, np.eye(3), atol=FLAT_TOL)
    np.testing.assert_allclose(right.rotation, np.eye(3), atol=FLAT_TOL)
    com = pin.centerOfMass(model, data, q)
    midpoint = 0.5 * (left.translation + right.translation)
    assert abs(com[0] - midpoint[0]) < POSTURE_TOL
    assert abs(com[1] - midpoint[1]) < POSTURE_TOL
    assert abs(com[2] - desc["nominal"]["com_height"]) < POSTURE_TOL
    # The waist is upright and at a plausible height; the knees are bent.
    assert 0.7 < q[2] < 0.9
    assert 0.7 < desc["nominal"]["com_height"] < 0.95
    joints = desc["nominal"]["joints"]
    assert 0.4 <= joints["l_knee"] == joints["r_knee"] <= 0.8
    for side in ("l", "r"):
        total = joints[f"{side}_hip_pitch"] + joints[f"{side}_knee"] + joints[f"{side}_ankle_pitch"]
        assert abs(total) < 1e-15
    assert joints["l_shoulder_roll"] == -joints["r_shoulder_roll"] > 0


def test_nominal_within_limits(desc, model):
    q, _ = nominal_stance(model, desc)
    assert np.all(q[7:] >= model.lowerPositionLimit[7:])
    assert np.all(q[7:] <= model.upperPositionLimit[7:])
    for name in desc["nominal"]["joints"]:
        i = model.joints[model.getJointId(name)].idx_q
        assert model.lowerPositionLimit[i] < q[i] < model.upperPositionLimit[i], name


def test_hands_clear_the_body_in_nominal(desc, model):
    q, data = nominal_stance(model, desc)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        hand = data.oMf[model.getFrameId(desc["hands"][side])].translation
        hip = data.oMi[model.getJointId(f"{side[0]}_hip_yaw")].translation
        # Wrist further out than the thigh surface (hip centre + thigh radius 0.07 m).
        assert sign * hand[1] > sign * hip[1] + 0.07


# --- the generator --------------------------------------------------------------------


def test_generator_reproduces_files(tmp_path, desc):
    subprocess.run([sys.executable, str(GENERATOR), "--out", str(tmp_path), "--quiet"],
                   check=True, timeout=120)
    assert (tmp_path / "gaitbot.urdf").read_bytes() == URDF.read_bytes()
    # The description holds solved numbers: compare them with a tolerance, in case another
    # machine's floating point differs in the last digit; the text otherwise matches.
    with (tmp_path / "gaitbot.toml").open("rb") as f:
        again = tomllib.load(f)

    def same(a, b, path="toml"):
        assert type(a) is type(b), path
        if isinstance(a, dict):
            assert a.keys() == b.keys(), path
            for k in a:
                same(a[k], b[k], f"{path}.{k}")
        elif isinstance(a, float):
            assert abs(a - b) <= 1e-12, path
        else:
            assert a == b, path

    same(again, desc)
