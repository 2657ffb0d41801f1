"""gait.Robot: the bundled model and TALOS against Pinocchio, and bad input raising the right
gait errors (never a PanicException)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any, Callable, Dict, Optional

import pinocchio as pin  # type: ignore[import-untyped]
import pytest

import gait
from _support import talos_urdf

REPO = Path(__file__).resolve().parent.parent
MODELS = REPO / "models"
MASS_RTOL = 1e-9


def talos_kwargs() -> Dict[str, Any]:
    return dict(
        base_link="base_link",
        left_sole="left_sole_link",
        right_sole="right_sole_link",
        sole_length=0.2,
        sole_width=0.1,
        left_leg=[f"leg_left_{k}_joint" for k in range(1, 7)],
        right_leg=[f"leg_right_{k}_joint" for k in range(1, 7)],
        left_arm=[f"arm_left_{k}_joint" for k in range(1, 8)],
        right_arm=[f"arm_right_{k}_joint" for k in range(1, 8)],
        left_hand="gripper_left_base_link",
        right_hand="gripper_right_base_link",
        foot_separation=0.2,
        com_height=0.857659,  # this posture's CoM height, standing (checked to 1 mm)
        nominal_joints={"leg_left_4_joint": 0.6, "leg_right_4_joint": 0.6},
        max_stride=0.3,
        min_step_width=0.15,
        max_step_width=0.35,
    )


def pinocchio_model(urdf: Path) -> pin.Model:
    return pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())


# ---- the bundled model ----


def test_bundled_model_loads_by_name() -> None:
    robot = gait.Robot.load("gaitbot")
    assert robot.name == "gaitbot"
    assert 55.0 <= robot.mass <= 75.0
    assert len(robot.joint_names) >= 30
    assert robot.nq == 7 + len(robot.joint_names)
    assert robot.nv == 6 + len(robot.joint_names)
    assert robot.sole_size == (0.22, 0.13)
    assert robot.foot_separation == 0.19
    assert 0.5 < robot.com_height < 1.0
    assert "gaitbot" in gait.bundled_models()
    text = repr(robot)
    assert text.startswith("Robot('gaitbot', mass=")
    assert f"{len(robot.joint_names)} joints" in text and "com_height=" in text


def test_bundled_model_loads_from_another_directory(tmp_path: Path) -> None:
    code = "import gait; r = gait.Robot.load('gaitbot'); print(r.mass)"
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    assert abs(float(out.stdout) - gait.Robot.load("gaitbot").mass) < 1e-12


def test_load_by_path_equals_load_by_name() -> None:
    by_path = gait.Robot.load(MODELS / "gaitbot.toml")
    by_name = gait.Robot.load("gaitbot")
    assert by_path.joint_names == by_name.joint_names
    assert by_path.mass == by_name.mass


def test_bundled_model_matches_pinocchio() -> None:
    robot = gait.Robot.load("gaitbot")
    model = pinocchio_model(gait.models_dir() / "gaitbot.urdf")
    assert math.isclose(robot.mass, pin.computeTotalMass(model), rel_tol=MASS_RTOL)
    assert robot.joint_names == list(model.names)[2:]
    assert (robot.nq, robot.nv) == (model.nq, model.nv)


def test_bundled_files_are_the_repository_files() -> None:
    for name in ("gaitbot.urdf", "gaitbot.toml"):
        assert (gait.models_dir() / name).read_bytes() == (MODELS / name).read_bytes()


# ---- TALOS ----


def test_talos_matches_pinocchio() -> None:
    urdf = talos_urdf()
    robot = gait.Robot.from_urdf(urdf, **talos_kwargs())
    model = pinocchio_model(urdf)
    assert math.isclose(robot.mass, pin.computeTotalMass(model), rel_tol=MASS_RTOL)
    assert robot.joint_names == list(model.names)[2:]
    assert (robot.nq, robot.nv) == (model.nq, model.nv) == (39, 38)
    assert robot.name == "talos_reduced"
    assert gait.Robot.from_urdf(urdf, name="talos", **talos_kwargs()).name == "talos"


# ---- bad input ----


def test_missing_description_file(tmp_path: Path) -> None:
    missing = tmp_path / "robot.toml"
    with pytest.raises(gait.ModelNotFoundError, match="robot.toml") as info:
        gait.Robot.load(missing)
    assert isinstance(info.value, FileNotFoundError)
    assert isinstance(info.value, gait.GaitError)


def test_unknown_bundled_name() -> None:
    with pytest.raises(gait.ModelNotFoundError, match="no_such_robot"):
        gait.Robot.load("no_such_robot")


def test_missing_urdf_file() -> None:
    with pytest.raises(FileNotFoundError, match="nowhere.urdf"):
        gait.Robot.from_urdf("/nonexistent/nowhere.urdf", **talos_kwargs())


def _copy_gaitbot(
    tmp_path: Path,
    urdf_edit: Optional[Callable[[str], str]] = None,
    toml_edit: Optional[Callable[[str], str]] = None,
) -> Path:
    urdf = (MODELS / "gaitbot.urdf").read_text()
    toml = (MODELS / "gaitbot.toml").read_text()
    (tmp_path / "gaitbot.urdf").write_text(urdf_edit(urdf) if urdf_edit else urdf)
    (tmp_path / "gaitbot.toml").write_text(toml_edit(toml) if toml_edit else toml)
    return tmp_path / "gaitbot.toml"


def _expect_invalid(path: Path, *names: str) -> gait.InvalidModelError:
    with pytest.raises(gait.InvalidModelError) as info:
        gait.Robot.load(path)
    assert isinstance(info.value, ValueError)
    assert isinstance(info.value, gait.ModelError)
    for name in names:
        assert name in str(info.value), (name, str(info.value))
    return info.value


def test_malformed_xml(tmp_path: Path) -> None:
    path = _copy_gaitbot(tmp_path, urdf_edit=lambda s: s[: len(s) // 2])
    _expect_invalid(path, "gaitbot.urdf")


def test_malformed_toml(tmp_path: Path) -> None:
    path = _copy_gaitbot(tmp_path, toml_edit=lambda s: s + "\nbogus_key = 1\n")
    _expect_invalid(path, "gaitbot.toml", "bogus_key")


def test_unknown_leg_joint(tmp_path: Path) -> None:
    path = _copy_gaitbot(tmp_path, toml_edit=lambda s: s.replace('"l_knee", ', '"l_kne", ', 1))
    _expect_invalid(path, "l_kne", "legs.left")


def test_unknown_sole_frame(tmp_path: Path) -> None:
    path = _copy_gaitbot(
        tmp_path, toml_edit=lambda s: s.replace('right_sole = "r_sole"', 'right_sole = "r_toe"')
    )
    _expect_invalid(path, "r_toe", "feet.right_sole")


def test_unknown_base_link(tmp_path: Path) -> None:
    path = _copy_gaitbot(
        tmp_path, toml_edit=lambda s: s.replace('base_link = "waist"', 'base_link = "pelvis"')
    )
    _expect_invalid(path, "pelvis")


def test_leg_not_a_serial_chain(tmp_path: Path) -> None:
    path = _copy_gaitbot(
        tmp_path, toml_edit=lambda s: s.replace('"l_knee", "l_ankle_pitch"', '"l_ankle_pitch", "l_knee"')
    )
    _expect_invalid(path, "left leg", "l_ankle_pitch")


def test_non_positive_mass(tmp_path: Path) -> None:
    import re

    def negate_first_mass(s: str) -> str:
        return re.sub(r'<mass value="([0-9.]+)"', r'<mass value="-\1"', s, count=1)

    path = _copy_gaitbot(tmp_path, urdf_edit=negate_first_mass)
    _expect_invalid(path, "waist", "mass")


def test_invalid_inertia(tmp_path: Path) -> None:
    import re

    def break_first_inertia(s: str) -> str:
        return re.sub(r'izz="[0-9.e-]+"', 'izz="100"', s, count=1)

    path = _copy_gaitbot(tmp_path, urdf_edit=break_first_inertia)
    _expect_invalid(path, "waist", "triangle")


def test_nan_in_a_joint_origin(tmp_path: Path) -> None:
    def nan_knee(s: str) -> str:
        start = s.index('<joint name="l_knee"')
        i = s.index('xyz="', start) + len('xyz="')
        return s[:i] + "nan " + s[i:].split(" ", 1)[1]

    path = _copy_gaitbot(tmp_path, urdf_edit=nan_knee)
    _expect_invalid(path, "l_knee", "origin xyz")


def test_nan_in_the_description() -> None:
    urdf = talos_urdf()
    with pytest.raises(gait.InvalidModelError, match="com_height"):
        gait.Robot.from_urdf(urdf, **{**talos_kwargs(), "com_height": float("nan")})


def test_non_positive_sole_size() -> None:
    urdf = talos_urdf()
    with pytest.raises(ValueError, match="sole_length"):
        gait.Robot.from_urdf(urdf, **{**talos_kwargs(), "sole_length": -0.2})


def test_nominal_joint_out_of_limits() -> None:
    urdf = talos_urdf()
    kwargs = {**talos_kwargs(), "nominal_joints": {"leg_left_4_joint": 10.0}}
    with pytest.raises(gait.InvalidModelError, match="leg_left_4_joint"):
        gait.Robot.from_urdf(urdf, **kwargs)


def test_missing_keyword() -> None:
    kwargs = talos_kwargs()
    del kwargs["com_height"], kwargs["left_sole"]
    with pytest.raises(gait.ParameterError, match="com_height") as info:
        gait.Robot.from_urdf(talos_urdf(), **kwargs)
    assert "left_sole" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_unknown_keyword() -> None:
    with pytest.raises(gait.ParameterError, match="sole_lenght"):
        gait.Robot.from_urdf(talos_urdf(), sole_lenght=0.2, **talos_kwargs())  # type: ignore[call-arg]


def test_mistyped_keyword() -> None:
    with pytest.raises(gait.ParameterError, match="left_leg"):
        gait.Robot.from_urdf(talos_urdf(), **{**talos_kwargs(), "left_leg": 3})


def test_one_hand_only() -> None:
    kwargs = talos_kwargs()
    del kwargs["right_hand"]
    with pytest.raises(gait.ParameterError, match="right_hand"):
        gait.Robot.from_urdf(talos_urdf(), **kwargs)


def test_wrong_path_type() -> None:
    with pytest.raises(gait.ParameterError):
        gait.Robot.load(42)  # type: ignore[arg-type]


def test_robot_is_frozen() -> None:
    robot = gait.Robot.load("gaitbot")
    with pytest.raises(AttributeError):
        robot.mass = 1.0  # type: ignore[misc]


def test_stubs_match_the_module(tmp_path: Path) -> None:
    # mypy is a test extra. Run from an empty folder: from site-packages itself mypy would take
    # its neighbours (typing_extensions.py, ...) for user modules shadowing the library.
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "gait._gait"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stdout + out.stderr

