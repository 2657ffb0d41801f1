"""gait.sim reads URDFs through MuJoCo's importer (no parser of its own): the joint order it
derives from MuJoCo's link tree is Pinocchio's on every robot of example-robot-data (24
URDFs: humanoids, quadrupeds, arms, drones), and a file MuJoCo refuses is a SimError."""
from __future__ import annotations

from pathlib import Path
from typing import List

import pytest

pytest.importorskip("mujoco")
pin = pytest.importorskip("pinocchio")

from gait import sim  # noqa: E402
from _support import talos_urdf  # noqa: E402


def example_robot_urdfs() -> List[Path]:
    robots = talos_urdf().parents[2]  # .../example-robot-data/robots
    return sorted(robots.glob("*/robots/*.urdf"))


def test_joint_order_matches_pinocchio_on_example_robot_data() -> None:
    urdfs = example_robot_urdfs()
    assert len(urdfs) >= 10, urdfs
    for urdf in urdfs:
        expected = list(pin.buildModelFromUrdf(str(urdf)).names[1:])
        assert sim.pinocchio_joint_order(urdf) == expected, urdf.name


def test_robot_name_from_mujoco() -> None:
    assert sim.urdf_robot_name(talos_urdf()) == "talos"


def test_unreadable_urdfs_are_sim_errors(tmp_path: Path) -> None:
    with pytest.raises(sim.SimError, match="URDF not found"):
        sim.read_urdf(tmp_path / "none.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>")
    with pytest.raises(sim.SimError, match="MuJoCo cannot import the URDF"):
        sim.read_urdf(bad)
    html = tmp_path / "page.urdf"
    html.write_text("<html><body/></html>")
    with pytest.raises(sim.SimError, match="no <robot> element"):
        sim.read_urdf(html)
