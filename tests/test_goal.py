"""Goal commands (issue 15) from Python, against Pinocchio.

* ``gait.GoalCommand`` patterns on gaitbot, from standing and set on a ``gait.Walker`` while
  it walks, end standing on the goal: Pinocchio's forward kinematics of the last ``q`` puts
  the two sole frames' mid-point within 1 cm and their mean heading within 1 degree of the
  goal (an independent check of the generator's own footsteps).
* Pinocchio's ZMP recomputed from the pattern's ``q, v, a`` is the pattern's multibody ZMP
  (1e-6 m) and follows the reference within 2 mm (outside 0.2 s after a join; the filter's
  1 mm tolerance is issue 16's, the figures are printed).
* Bad values are ``gait.ParameterError`` naming the keyword, the value and the range.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]
import pytest

import gait
from _support import pinocchio_zmp

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "models" / "gaitbot.urdf"
# Pinocchio's ZMP against the reference (m): the velocity commands' bound (test_walker.py).
BOUND = 2e-3
GOALS = [(1.5, 0.8, 1.0), (-0.6, 0.2, -2.0), (0.0, 0.0, 1.2), (3.0, -2.0, 3.0)]


@pytest.fixture(scope="module")
def model():
    return pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())


@pytest.fixture(scope="module")
def generator():
    return gait.Generator(gait.Robot.load("gaitbot"), max_duration=60.0)


def final_pose(model, q: np.ndarray) -> tuple[float, float, float]:
    """The sole frames' mid-point and mean heading at ``q`` by Pinocchio's kinematics."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    soles = [data.oMf[model.getFrameId(name)] for name in ("l_sole", "r_sole")]
    mid = 0.5 * (soles[0].translation + soles[1].translation)
    yaws = [math.atan2(s.rotation[1, 0], s.rotation[0, 0]) for s in soles]
    mean = math.atan2(sum(math.sin(y) for y in yaws), sum(math.cos(y) for y in yaws))
    return float(mid[0]), float(mid[1]), mean


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def check_goal(model, p: gait.Pattern, goal: tuple[float, float, float], joins: list[int]) -> str:
    x, y, yaw = final_pose(model, p.q[-1])
    miss, yaw_miss = math.hypot(goal[0] - x, goal[1] - y), abs(wrap(goal[2] - yaw))
    assert miss < 0.01 and yaw_miss < math.radians(1.0), (goal, (x, y, yaw))
    zmp = pinocchio_zmp(model, p)
    assert np.abs(zmp - p.zmp_multibody).max() < 1e-6
    err = np.linalg.norm(zmp - p.zmp_reference, axis=1)
    away = np.ones(len(p), dtype=bool)
    for k in joins:
        away[k:k + int(round(0.2 / (p.t[1] - p.t[0])))] = False
    assert err[away].max() < BOUND
    return (f"goal {goal}: {len(p.footsteps) - 4} steps, Pinocchio's soles miss {1e3 * miss:.3f} mm "
            f"{math.degrees(yaw_miss):.2e} deg; ZMP vs reference max {1e3 * err[away].max():.3f} mm, "
            f"rms {1e3 * np.sqrt(np.mean(err[away] ** 2)):.3f} mm; {len(p.adjustments)} adjustments")


@pytest.mark.parametrize("goal", GOALS)
def test_goals_from_standing(model, generator, goal) -> None:
    p = generator.generate(gait.GoalCommand(x=goal[0], y=goal[1], yaw=goal[2]))
    print(check_goal(model, p, goal, []))


def test_a_goal_set_while_walking(model, generator) -> None:
    walker = gait.Walker(generator, gait.VelocityCommand(vx=0.15, yaw_rate=0.1))
    walker.advance(250)
    goal = (1.0, -1.0, -1.5)
    cp = walker.set_command(gait.GoalCommand(x=goal[0], y=goal[1], yaw=goal[2]))
    assert cp.time >= 2.5 - 1e-9
    while not walker.finished:
        walker.advance(100)
    print(check_goal(model, walker.pattern(), goal, list(walker.connections)))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"x": float("nan")}, "GoalCommand: x = nan is not finite; expected a finite number (m)"),
        ({"x": 12.0}, "GoalCommand: x = 12 is invalid: expected a number in [-10, 10]"),
        ({"x": 8.0, "y": 7.0}, f"GoalCommand: hypot(x, y) = {math.hypot(8.0, 7.0)!r} is invalid: "
                               "expected a number in [0, 10] (the goal's distance from the world origin, m)"),
        ({"yaw": 7.0}, "GoalCommand: yaw = 7 is invalid: expected a number in "
                       "[-6.283185307179586, 6.283185307179586]"),
        ({"max_speed": 0.0}, "GoalCommand: max_speed = 0 is invalid: expected a number in [0.001, inf) (m/s)"),
    ],
)
def test_bad_goals_name_the_keyword(kwargs, message) -> None:
    with pytest.raises(gait.ParameterError) as e:
        gait.GoalCommand(**kwargs)
    assert str(e.value) == message


def test_the_goal_command_reads_back() -> None:
    g = gait.GoalCommand(x=1.0, y=-2.0, yaw=0.5, max_speed=0.1)
    assert (g.x, g.y, g.yaw, g.step_time, g.max_speed, g.first_swing) == (1.0, -2.0, 0.5, 1.07, 0.1, "left")
    assert g == gait.GoalCommand(x=1.0, y=-2.0, yaw=0.5, max_speed=0.1)
    assert gait.GoalCommand(x=1.0).max_speed is None
    assert "GoalCommand(x=1, y=-2, yaw=0.5" in repr(g)
