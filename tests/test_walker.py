"""Velocity commands and the online walker (issue 15) from Python, against Pinocchio and
MuJoCo.

* A seeded joystick session on gaitbot (velocity commands changing every 1 to 3 s, forward,
  backward and turning, then a stop) runs through ``gait.Walker``: every command takes
  effect, the samples ``advance`` hands out are those of the final pattern, and Pinocchio's
  ZMP recomputed from their ``q, v, a`` is the pattern's multibody ZMP (1e-6 m) and follows
  the reference (the bound and the figure are printed; the filter's 1 mm tolerance is issue
  16's).
* ``gait.sim``'s ideal playback of the session in MuJoCo does not fall and its CoP follows
  the reference within 1 mm RMS away from contact changes.
* Bad values are ``gait.ParameterError`` naming the keyword, the value and the range.
"""
from __future__ import annotations

import random
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin  # type: ignore[import-untyped]
import pytest

import gait
from _support import pinocchio_zmp

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "models" / "gaitbot.urdf"
# The bounds on Pinocchio's ZMP error (m): outside the joins 2 mm and in the 0.2 s after a
# join 6 mm, where the regular walk's filter reaches 0.9 mm and a single regeneration's join
# the paper's 3 mm; the session regenerates at every step, and the filter's convergence off
# the regular walk is issue 16's (measured figures are printed).
BOUND_OUTSIDE = 2e-3
BOUND_JOIN = 6e-3


@pytest.fixture(scope="module")
def session() -> tuple[gait.Pattern, dict, int]:
    generator = gait.Generator(gait.Robot.load("gaitbot"), max_duration=60.0)
    rng = random.Random(2026121715)
    walker = gait.Walker(generator, gait.VelocityCommand(vx=0.1))
    handed: dict[str, list] = {"q": [], "v": [], "a": []}
    t, change, changes = 0.0, 2.0, 0
    while t < 20.0:
        if t >= change:
            cmd = gait.VelocityCommand(vx=rng.uniform(-0.12, 0.18), yaw_rate=rng.uniform(-0.3, 0.3))
            cp = walker.set_command(cmd)
            assert t - 1e-9 <= cp.time < t + 1.5
            changes += 1
            change += rng.uniform(1.0, 3.0)
        s = walker.advance(10)
        for key in handed:
            handed[key].append(s[key])
        t += 10 * generator.dt
    walker.stop()
    while not walker.finished:
        s = walker.advance(100)
        for key in handed:
            handed[key].append(s[key])
    handed_arrays = {k: np.concatenate(v) for k, v in handed.items()}
    handed_arrays["connections"] = np.array(walker.connections)
    return walker.pattern(), handed_arrays, changes


def test_the_walker_hands_out_the_final_pattern(session) -> None:
    p, handed, changes = session
    assert changes >= 6
    for key in ("q", "v", "a"):
        np.testing.assert_array_equal(handed[key], getattr(p, key))
    # It ends standing, as the regular walk does.
    assert np.abs(p.v[-1]).max() < 1e-3


def test_pinocchio_zmp_of_the_session(session) -> None:
    p, handed, _ = session
    model = pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())
    zmp = pinocchio_zmp(model, p)
    assert np.abs(zmp - p.zmp_multibody).max() < 1e-6
    err = np.linalg.norm(zmp - p.zmp_reference, axis=1)
    join = np.zeros(len(p), dtype=bool)
    for k in handed["connections"]:
        join[k:k + int(round(0.2 / (p.t[1] - p.t[0])))] = True
    outside, inside = err[~join], err[join]
    print(f"joystick session: {len(p)} samples, {len(handed['connections'])} joins; Pinocchio "
          f"ZMP vs reference outside 0.2 s after a join max {1e3 * outside.max():.3f} mm, "
          f"rms {1e3 * np.sqrt(np.mean(outside ** 2)):.3f} mm; in the join windows max "
          f"{1e3 * inside.max():.3f} mm")
    assert outside.max() < BOUND_OUTSIDE and inside.max() < BOUND_JOIN


def test_ideal_playback_of_the_session_in_mujoco(session) -> None:
    pytest.importorskip("mujoco")
    from gait import sim

    p, _, _ = session
    with (ROOT / "models" / "gaitbot.toml").open("rb") as f:
        desc = tomllib.load(f)
    res = sim.simulate(p, urdf_path=URDF, description=desc, mode="ideal")
    away = res.errors["reference"]["away"]
    print(f"joystick session: MuJoCo ideal playback CoP vs reference {1e3 * away['rms']:.3f} mm "
          f"RMS away from contact changes; fell: {res.fell}")
    assert not res.fell
    assert away["rms"] < 1e-3, res.summary()


def test_velocity_commands_report_their_adjustments() -> None:
    generator = gait.Generator(gait.Robot.load("gaitbot"))
    p = generator.generate(gait.VelocityCommand(vx=1.0, yaw_rate=0.1, steps=4))
    fields = [a.field for a in p.adjustments]
    assert "vx" in fields, p.adjustments
    vx = next(a for a in p.adjustments if a.field == "vx")
    assert vx.asked == 1.0 and vx.applied < 0.35 and "max_stride" in vx.reason


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"vx": float("nan")}, "VelocityCommand: vx = nan is not finite; expected a finite number (m/s)"),
        ({"vy": 0.1}, "VelocityCommand: vy = 0.1 is invalid: expected a number in [0, 0] "
                      "(side stepping is not planned yet)"),
        ({"step_time": 3.0}, "VelocityCommand: step_time = 3 is invalid: expected a number in [0.5, 2]"),
        ({"steps": 0}, "VelocityCommand: steps = 0 is invalid: expected a number in [1, 64]"),
    ],
)
def test_bad_velocity_commands_name_the_keyword(kwargs, message) -> None:
    with pytest.raises(gait.ParameterError) as e:
        gait.VelocityCommand(**kwargs)
    assert str(e.value) == message
