"""Tests of gait.sim, the MuJoCo replay of a pattern.

Two kinds of patterns. ``gait._sim_testing`` builds patterns of gaitbot without the generator
(a standing sway, a foot lift: leg joints from Pinocchio IK, exact velocities and
accelerations, reference ZMP = Pinocchio's multibody ZMP); replaying them with the joints
driven exactly (``ideal``) must reproduce that ZMP as the measured CoP, which checks the
whole chain (model import, state conversions, joint mapping, interpolation, contact,
measurement) against an independent reference. Then a 4-step walk of the generator, filtered
and unfiltered (stage 1 only, ``max_passes=0``), in both modes. The full scenarios run from
``scripts/validate_sim.py`` (results in ``docs/sim.md``).
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("mujoco")
pin = pytest.importorskip("pinocchio")

import gait  # noqa: E402
from gait import _sim_testing as simtest  # noqa: E402
from gait import cli, sim  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "models" / "gaitbot.urdf"
TOML = ROOT / "models" / "gaitbot.toml"


@pytest.fixture(scope="module")
def desc():
    with TOML.open("rb") as f:
        return tomllib.load(f)


@pytest.fixture(scope="module")
def sway(desc):
    # 2 s at 10 ms: waist 2 cm forward, 3 cm left, 1 cm down and back, leaning 0.05 rad.
    return simtest.standing_sway(URDF, desc, duration=2.0, dt=0.01, pitch=0.05)


@pytest.fixture(scope="module")
def ideal(sway, desc):
    return sim.simulate(sway, urdf_path=URDF, description=desc, mode="ideal")


def test_joint_order_matches_pinocchio():
    model = pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())
    assert sim.pinocchio_joint_order(URDF) == list(model.names[2:])


def test_model_matches_pinocchio(desc):
    """Same mass and CoM as Pinocchio in the nominal posture, sole sites at the sole frames."""
    import mujoco

    m = sim.build_model(URDF, desc)
    model = pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())
    data = model.createData()
    q = pin.neutral(model)
    for name, val in desc["nominal"]["joints"].items():
        q[model.joints[model.getJointId(name)].idx_q] = val
    q[0:3] = [0.1, -0.2, 0.9]
    pin.centerOfMass(model, data, q)
    pin.framesForwardKinematics(model, data, q)

    d = mujoco.MjData(m)
    robot = sim._Robot(m, list(model.names[2:]), ("l_sole", "r_sole"))
    robot.set_state(m, d, q, np.zeros(model.nv))
    mujoco.mj_forward(m, d)
    assert mujoco.mj_getTotalmass(m) == pytest.approx(pin.computeTotalMass(model), abs=1e-9)
    np.testing.assert_allclose(d.subtree_com[robot.base_body], data.com[0], atol=1e-9)
    for k, frame in enumerate(("l_sole", "r_sole")):
        np.testing.assert_allclose(d.site_xpos[robot.sites[k]], data.oMf[model.getFrameId(frame)].translation, atol=1e-9)
    # only the two sole boxes collide, and only with the floor
    colliding = [i for i in range(m.ngeom) if m.geom_contype[i] or m.geom_conaffinity[i]]
    assert sorted(m.geom(i).name for i in colliding) == ["floor", "l_sole_contact", "r_sole_contact"]


def test_quintic_interpolation_is_c2_and_exact():
    """Reproduces a quintic exactly, and position, velocity, acceleration are continuous."""
    dt = 0.01
    t = np.arange(6) * dt
    coef = np.array([0.3, -1.0, 2.0, 5.0, -40.0, 100.0])
    p = np.polynomial.Polynomial(coef)
    interp = sim._Quintic(dt, p(t)[:, None], p.deriv(1)(t)[:, None], p.deriv(2)(t)[:, None])
    for tau in (0.0, 0.0123, 0.02, 0.0371, 0.05):
        q, v, a = interp(tau)
        assert q[0] == pytest.approx(p(tau), abs=1e-12)
        assert v[0] == pytest.approx(p.deriv(1)(tau), abs=1e-10)
        assert a[0] == pytest.approx(p.deriv(2)(tau), abs=1e-8)


def test_ideal_cop_follows_the_multibody_zmp(ideal, sway):
    """The measurement chain: CoP within 1 mm RMS of Pinocchio's multibody ZMP (in practice
    a few micrometres), the robot standing, at the planned pose, soles neither slipping
    nor tilting, joints on their references."""
    res = ideal
    assert not res.fell
    err = res.errors["multibody"]["all"]
    assert err["n"] == len(sway.t) - 1
    assert err["rms"] < 1e-3 and err["max"] < 2e-3, res.summary()
    # the sway is not trivial: the ZMP moves ~4 cm and its dynamic part is > 1 cm
    assert np.ptp(sway.zmp_multibody[:, 1]) > 0.03
    assert np.max(np.abs(sway.zmp_multibody[:, :2] - sway.com[:, :2])) > 0.01
    assert res.final_base_position_error < 1e-4
    assert res.final_base_orientation_error < 1e-4
    assert res.foot_slip < 1e-4
    assert res.foot_tilt < 1e-3
    assert res.max_joint_error < 1e-6
    assert set(res.support) == {"double"}
    assert not np.any(np.isnan(res.cop))
    assert "CoP error" in res.summary()


def test_ideal_handles_a_turned_and_shifted_pattern(sway, desc, ideal):
    """The same sway turned by 40 deg about z and moved: base-frame v and a are unchanged,
    the world quantities rotate; the measured CoP must follow the rotated ZMP as well."""
    yaw = math.radians(40.0)
    rz = pin.utils.rpyToMatrix(0.0, 0.0, yaw)
    shift = np.array([0.5, -0.3, 0.0])
    q = sway.q.copy()
    for i in range(len(q)):
        q[i, 0:3] = rz @ sway.q[i, 0:3] + shift
        rot = rz @ pin.Quaternion(sway.q[i, 3:7]).matrix()
        q[i, 3:7] = pin.Quaternion(rot).coeffs()
    zmp = sway.zmp_multibody @ rz[:2, :2].T + shift[:2]
    pat = SimpleNamespace(dt=sway.dt, t=sway.t, q=q, v=sway.v, a=sway.a,
                          zmp_reference=zmp, zmp_multibody=zmp, robot_name="gaitbot")
    res = sim.simulate(pat, urdf_path=URDF, description=desc, mode="ideal")
    assert not res.fell
    assert res.errors["multibody"]["all"]["rms"] < 1e-3, res.summary()
    assert res.final_base_position_error < 1e-4


def test_ideal_single_support_and_contact_changes(desc):
    """Weight shift, right foot lifted 3 cm for 1 s and put down (4 s). Support is derived
    from the sole heights (no phase given). The issue's figures for a walk: 0.2 mm RMS away
    from contact changes and about 3 mm RMS overall; the error is concentrated within 50 ms
    of the lift-off and the touchdown."""
    pat = simtest.lift_right_foot(URDF, desc, with_phase=False)
    assert pat.phase is None
    res = sim.simulate(pat, urdf_path=URDF, description=desc, mode="ideal")
    assert not res.fell
    single = [i for i, s in enumerate(res.support) if s == "left"]
    # lift-off once the sole is 10 um up (bump: ~1.7 % of the 1 s lift), touchdown likewise
    assert abs(pat.t[single[0]] - 1.5) < 0.03 and abs(pat.t[single[-1]] - 2.5) < 0.03
    assert set(res.support) == {"double", "left"}
    e = res.errors["multibody"]
    assert e["single"]["n"] > 90 and e["near"]["n"] > 10
    assert e["away"]["rms"] < 2e-4, res.summary()
    assert e["all"]["rms"] < 3e-3, res.summary()
    assert e["near"]["rms"] > e["away"]["rms"]
    assert res.foot_slip < 1e-4 and res.foot_tilt < 1e-3
    assert res.final_base_position_error < 1e-4
    # the multibody ZMP stays inside the left sole in single support
    zy = pat.zmp_multibody[single, 1]
    assert np.all(np.abs(zy - 0.095) < 0.065)


def test_servo_stands(sway, desc):
    """Servos within the URDF effort limits, feed-forward from inverse dynamics in contact."""
    res = sim.simulate(sway, urdf_path=URDF, description=desc, mode="servo")
    assert not res.fell
    assert res.max_torque_ratio <= 1.0 + 1e-9
    assert res.errors["reference"]["all"]["rms"] < 1e-3, res.summary()


def test_servo_without_feedforward_stands_but_strays(sway, desc, ideal):
    res = sim.simulate(sway, urdf_path=URDF, description=desc, mode="servo", feedforward=False)
    assert not res.fell
    # gravity sag of the servos: the CoP error is far larger than with the ideal drive
    assert res.errors["reference"]["all"]["rms"] > 10 * ideal.errors["reference"]["all"]["rms"]


def test_a_fall_is_detected_and_timed(sway, desc):
    """Servos 200 times too weak (full effort at 10 rad of error), no feed-forward: the
    robot collapses; the simulation stops at the fall and reports its time."""
    import dataclasses

    weak = dataclasses.replace(sim.DEFAULT, servo_full_effort_error=10.0)
    res = sim.simulate(sway, urdf_path=URDF, description=desc, mode="servo", feedforward=False,
                       settings=weak)
    assert res.fell and 0.0 < res.fall_time < sway.t[-1]
    after = sway.t > res.fall_time + sway.dt
    assert np.all(np.isnan(res.cop[after]))
    assert "fell: yes" in res.summary()


def test_phase_inconsistent_with_the_soles_is_a_clear_error(desc):
    pat = simtest.lift_right_foot(URDF, desc, lift_time=0.5, shift_time=0.5, with_phase=True)
    pat.phase = ["right" if p == "left" else p for p in pat.phase]  # the lifted foot as support
    with pytest.raises(sim.SimError, match=r"phase\[\d+\] = 'right' but the right sole is .* above"):
        sim.simulate(pat, urdf_path=URDF, description=desc)


def test_wrong_joint_count_is_a_clear_error(sway, desc):
    bad = SimpleNamespace(dt=sway.dt, t=sway.t, q=sway.q[:, :-1], v=sway.v[:, :-1], a=sway.a[:, :-1],
                          zmp_reference=sway.zmp_reference, zmp_multibody=sway.zmp_multibody)
    with pytest.raises(sim.SimError, match=r"29 joints.*30 joints.*\(201, 37\)"):
        sim.simulate(bad, urdf_path=URDF, description=desc)
    assert issubclass(sim.SimError, ValueError) and issubclass(sim.SimError, gait.ParameterError)
    assert issubclass(sim.SimError, gait.GaitError)


def test_not_a_pattern_is_a_clear_error(desc, sway):
    with pytest.raises(sim.SimError, match="not a pattern"):
        sim.simulate({"q": 1}, urdf_path=URDF, description=desc)
    no_zmp = SimpleNamespace(dt=sway.dt, t=sway.t, q=sway.q, v=sway.v, a=sway.a)
    with pytest.raises(sim.SimError, match="zmp_reference"):
        sim.simulate(no_zmp, urdf_path=URDF, description=desc)
    with pytest.raises(sim.SimError, match="mode"):
        sim.simulate(sway, urdf_path=URDF, description=desc, mode="perfect")


def test_cli_prints_the_table_and_plots(sway, tmp_path, capsys):
    """``gait simulate FILE.npz`` on a pattern saved with ``sim.save_pattern``."""
    pytest.importorskip("matplotlib")
    npz = tmp_path / "sway.npz"
    sim.save_pattern(SimpleNamespace(dt=sway.dt, t=sway.t, q=sway.q, v=sway.v, a=sway.a,
                                     zmp_reference=sway.zmp_reference,
                                     zmp_multibody=sway.zmp_multibody, robot_name="gaitbot"), npz)
    png = tmp_path / "cop.png"
    assert cli.main(["simulate", str(npz), "--mode", "ideal", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "multibody ZMP" in out and "fell: no" in out
    assert png.stat().st_size > 1000
    assert cli.main(["simulate", str(tmp_path / "missing.npz"), "--robot", str(TOML)]) == 2
    assert "pattern file not found" in capsys.readouterr().err
    text = tmp_path / "notes.npz"
    text.write_text("not a pattern")
    assert cli.main(["simulate", str(text)]) == 2
    assert "is not a pattern file" in capsys.readouterr().err
    other = tmp_path / "other.npz"
    np.savez(other, x=np.zeros(3))
    with pytest.raises(sim.SimError, match=r"not a pattern file: it has no dt, t, q, v, a, zmp_reference"):
        sim.load_pattern(other)


# --------------------------------------------------------------------------------------------
# A 4-step walk of the generator, filtered and unfiltered
# --------------------------------------------------------------------------------------------

WALK = dict(steps=4, step_length=0.15, step_width=0.19, apex_velocity=0.082)


@pytest.fixture(scope="module")
def robot():
    return gait.Robot.load("gaitbot")


@pytest.fixture(scope="module")
def walk(robot):
    return gait.Generator(robot).generate(gait.WalkCommand.uniform(**WALK))


@pytest.fixture(scope="module")
def unfiltered(robot):
    """Stage 1 only: the waist on the LIPM CoM (pass 0 of the filter)."""
    return gait.Generator(robot, max_passes=0).generate(gait.WalkCommand.uniform(**WALK))


@pytest.fixture(scope="module")
def walk_ideal(walk):
    return sim.simulate(walk, mode="ideal")  # the robot from the pattern


def test_the_unfiltered_pattern_is_pass_0(walk, unfiltered):
    assert len(unfiltered.passes) == 1 and len(walk.passes) > 2
    np.testing.assert_array_equal(unfiltered.zmp_multibody, walk.zmp_passes[0])
    np.testing.assert_array_equal(unfiltered.zmp_reference, walk.zmp_reference)


def test_ideal_walk_follows_the_reference_zmp(walk, walk_ideal):
    """Measured 0.27 mm RMS away from contact changes, 1.1 mm RMS overall (docs/sim.md)."""
    res = walk_ideal
    assert not res.fell
    e = res.errors["reference"]
    assert e["away"]["rms"] < 1e-3 and e["all"]["rms"] < 5e-3, res.summary()
    assert set(res.support) == {"double", "left", "right"}
    # it ends standing at the planned final pose, at rest
    assert res.final_base_position_error < 1e-4 and res.final_sole_position_error < 1e-4
    assert res.final_base_speed < 1e-3
    assert res.foot_slip < 1e-4 and res.max_joint_error < 1e-6
    assert res.trace["force"].shape == (len(res.trace["t"]), 2, 3)


def test_ideal_unfiltered_walk_is_clearly_worse(unfiltered, walk_ideal):
    """Same settings, the stage-1 pattern: it also stands, but its CoP is ~17 mm RMS off the
    reference (the LIPM ignores the legs' dynamics), 15 times the filtered pattern's."""
    res = sim.simulate(unfiltered, mode="ideal")
    assert not res.fell
    raw, filt = res.errors["reference"], walk_ideal.errors["reference"]
    assert raw["all"]["rms"] > 5 * filt["all"]["rms"] and raw["away"]["rms"] > 10 * filt["away"]["rms"]
    assert raw["all"]["rms"] > 5e-3, res.summary()
    # it follows its own multibody ZMP away from contact changes (the ZMP is dynamically
    # consistent); the error is what the filter removes
    assert res.errors["multibody"]["single"]["rms"] < 1e-3, res.summary()


def test_servo_walk_with_feedforward(walk):
    """Servos within the URDF effort limits with the inverse-dynamics torques: no fall
    (measured 5.7 mm RMS against the reference, base 5 mm off at the end)."""
    res = sim.simulate(walk, mode="servo")
    assert not res.fell, res.summary()
    assert res.max_torque_ratio <= 1.0 + 1e-9
    assert res.errors["reference"]["all"]["rms"] < 0.02, res.summary()
    assert res.final_base_position_error < 0.02


def test_servo_walk_without_feedforward_falls(walk):
    """The same servos without feed-forward sag under gravity and fall during the walk
    (measured at t = 6.4 s, the third step)."""
    res = sim.simulate(walk, mode="servo", feedforward=False)
    assert res.fell and walk.t[0] < res.fall_time < walk.t[-1], res.summary()


def test_a_pattern_of_another_robot_is_a_clear_error(walk, desc, tmp_path):
    other = dict(desc, name="otherbot")
    with pytest.raises(sim.SimError, match=r"pattern is for robot 'gaitbot'.*model is 'otherbot'"):
        sim.simulate(walk, urdf_path=URDF, description=other)
    # same name, another URDF (one link heavier)
    text = URDF.read_text()
    i = text.index('<mass value="')
    j = text.index('"', i + len('<mass value="'))
    heavier = text[:j] + "1" + text[j:]  # appends a digit to the first link's mass
    (tmp_path / "heavy.urdf").write_text(heavier)
    with pytest.raises(sim.SimError, match=r"weighs .* kg but the simulated model .* not the same robot"):
        sim.simulate(walk, urdf_path=tmp_path / "heavy.urdf", description=desc)
    with pytest.raises(sim.SimError, match="not a bundled model name|no bundled model"):
        sim.simulate(walk, robot="nobot")
    with pytest.raises(gait.GaitError, match="not a pattern"):
        sim.simulate(gait.Robot.load("gaitbot"))
