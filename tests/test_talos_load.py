"""``Robot.load("talos")``: the bundled TALOS description takes its URDF from
example-robot-data when that package is installed, and says what to install when it is not."""
from __future__ import annotations

import pytest

import gait
from gait import _models
from _support import talos_urdf


def test_talos_loads_by_name_from_example_robot_data() -> None:
    urdf = talos_urdf()  # skips (or fails under GAIT_REQUIRE_TALOS) without the package
    robot = gait.Robot.load("talos")
    assert robot.name == "talos"
    assert "leg_left_4_joint" in robot.joint_names and "arm_right_7_joint" in robot.joint_names
    # The same file as the one the tests find on sys.path, read through the package record.
    found = _models.find_installed_file("example-robot-data", "talos_data/robots/talos_reduced.urdf")
    assert found is not None and found.samefile(urdf)
    # TALOS's mass in talos_reduced.urdf: about 94 kg (example-robot-data's model); a wrong
    # file (another robot's) would be far from it.
    assert 85.0 < robot.mass < 105.0
    # Loading twice reuses the written description and gives the same robot.
    assert gait.Robot.load("talos").mass == robot.mass
    assert "talos" in gait.bundled_models()


def test_talos_without_the_package_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_models, "find_installed_file", lambda package, tail: None)
    with pytest.raises(gait.ModelNotFoundError) as err:
        gait.Robot.load("talos")
    message = str(err.value)
    assert "pip install example-robot-data" in message
    assert "talos_data/robots/talos_reduced.urdf" in message
    assert "urdf: missing" not in message
    assert isinstance(err.value, FileNotFoundError)


def test_installed_file_lookup_misses_cleanly() -> None:
    assert _models.find_installed_file("no-such-distribution-gait-test", "x.urdf") is None
    assert _models.find_installed_file("numpy", "no/such/file.urdf") is None
