"""Velocity commands and the online walker (issue 15) from Python, against Pinocchio and
MuJoCo.

* A seeded joystick session on gaitbot (velocity commands changing every 1 to 3 s, forward,
  backward and turning, then a stop) runs through ``gait.Walker``: every command takes
  effect, the samples ``advance`` hands out are those of the final pattern, and Pinocchio's
  ZMP recomputed from their ``q, v, a`` is the pattern's multibody ZMP (1e-6 m) and follows
  the reference (the bound and the figure are printed; the filter's 1 mm tolerance is issue
  16's).
* ``gait.sim``'s ideal playback of the session in MuJoCo, and of 20 shorter seeded random
  sessions, does not fall and its CoP follows the reference within 1 mm RMS away from
  contact changes.
* Bad values are ``gait.ParameterError`` naming the keyword, the value and the range.
"""
from __future__ import annotations

import multiprocessing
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


def test_the_pattern_mid_stream_holds_the_walk_so_far() -> None:
    """Right after a command change the new pattern's history (the walk before its
    connection) is still to be copied (``Pattern::history_pending`` in the core);
    ``Walker.pattern()`` copies it first, so its samples before the cursor are those handed
    out, bit for bit."""
    generator = gait.Generator(gait.Robot.load("gaitbot"))
    walker = gait.Walker(generator, gait.VelocityCommand(vx=0.1))
    handed = [walker.advance(150)["q"]]
    cp = walker.set_command(gait.VelocityCommand(vx=0.15, yaw_rate=0.2))
    assert cp.sample >= 150
    p = walker.pattern()
    np.testing.assert_array_equal(p.q[:150], handed[0])
    handed.append(walker.advance(200)["q"])
    np.testing.assert_array_equal(walker.pattern().q[:350], np.concatenate(handed))


def _random_sequence(generator: gait.Generator, seed: int) -> gait.Pattern:
    """A short joystick session: a random start, a new random velocity command every 1 to 3
    s over 5 s (forward and backward, turning either way), then the quickest stop."""
    rng = random.Random(seed)
    walker = gait.Walker(generator, gait.VelocityCommand(vx=rng.uniform(0.05, 0.15)))
    t, change = 0.0, rng.uniform(1.0, 3.0)
    while t < 5.0:
        if t >= change:
            walker.set_command(
                gait.VelocityCommand(vx=rng.uniform(-0.12, 0.18), yaw_rate=rng.uniform(-0.3, 0.3))
            )
            change += rng.uniform(1.0, 3.0)
        walker.advance(10)
        t += 10 * generator.dt
    walker.stop()
    while not walker.finished:
        walker.advance(100)
    return walker.pattern()


def _play_random_sequence(seed: int) -> tuple[bool, float]:
    """Generates and plays back one random sequence: (fell, CoP RMS error away from contact
    changes, m)."""
    from gait import sim

    with (ROOT / "models" / "gaitbot.toml").open("rb") as f:
        desc = tomllib.load(f)
    generator = gait.Generator(gait.Robot.load("gaitbot"), max_duration=60.0)
    res = sim.simulate(_random_sequence(generator, seed), urdf_path=URDF, description=desc, mode="ideal")
    return bool(res.fell), float(res.errors["reference"]["away"]["rms"])


def test_ideal_playback_of_twenty_random_sequences_in_mujoco() -> None:
    """Issue 15: ``gait.sim``'s ideal playback of 20 seeded random velocity sequences through
    the walker, each regenerated at every command change and at every single support: none
    falls, and the measured CoP follows the reference ZMP within 1 mm RMS away from contact
    changes (the physics of the patterns as a whole, joins included; the single session above
    measures 0.5 mm, the regular walk 0.27 mm). Two processes share the 20 playbacks."""
    pytest.importorskip("mujoco")
    seeds = [2026121800 + k for k in range(20)]
    with multiprocessing.get_context("fork").Pool(2) as pool:
        results = pool.map(_play_random_sequence, seeds)
    rms = [r for _, r in results]
    failures = [(seed, fell, r) for seed, (fell, r) in zip(seeds, results) if fell or not r < 1e-3]
    print(f"20 random velocity sequences: MuJoCo ideal CoP vs reference away from contact "
          f"changes, RMS median {1e3 * np.median(rms):.3f} mm, worst {1e3 * max(rms):.3f} mm")
    assert not failures, failures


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
