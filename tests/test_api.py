"""The Python API on the bundled model: commands, generator, pattern, and agreement with the
Rust core (same numbers) and with Pinocchio (CoM and multibody ZMP of the pattern)."""
from __future__ import annotations

import inspect
import json
import os
import shutil
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import gait

ROOT = Path(__file__).resolve().parents[1]
SHORT = dict(steps=4, step_length=0.15, step_width=0.19, apex_velocity=0.082)


@pytest.fixture(scope="module")
def robot() -> gait.Robot:
    return gait.Robot.load("gaitbot")


@pytest.fixture(scope="module")
def generator(robot) -> gait.Generator:
    return gait.Generator(robot)


@pytest.fixture(scope="module")
def pattern(generator) -> gait.Pattern:
    return generator.generate(gait.WalkCommand.uniform(**SHORT))


# ------------------------------------------------------------------------------------------
# Commands
# ------------------------------------------------------------------------------------------


def test_uniform_command_is_its_steps() -> None:
    c = gait.WalkCommand.uniform(**SHORT, first_swing="left")
    assert len(c) == 4 and c.first_swing == "left"
    step = gait.Step(length=0.15, width=0.19, apex_velocity=0.082)
    assert c.steps == [step] * 4
    assert c == gait.WalkCommand([step] * 4, first_swing="left")
    assert c != gait.WalkCommand([step] * 4)
    assert repr(c) == (
        "WalkCommand.uniform(steps=4, step_length=0.15, step_width=0.19, apex_velocity=0.082, "
        "first_swing='left')"
    )


def test_step_fields_defaults_and_repr() -> None:
    s = gait.Step(length=-0.2, width=0.18, apex_velocity=-0.05, apex_offset=0.01, lateral_target=0.02)
    assert (s.length, s.width, s.apex_velocity, s.apex_offset, s.lateral_target) == (
        -0.2, 0.18, -0.05, 0.01, 0.02,
    )
    assert s.turn == 0.0
    plain = gait.Step(length=1, width=0, apex_velocity=0)
    assert plain.apex_offset == 0.0 and plain.lateral_target is None
    assert isinstance(plain.length, float)
    assert repr(s) == "Step(length=-0.2, width=0.18, apex_velocity=-0.05, apex_offset=0.01, lateral_target=0.02)"
    turning = gait.Step(length=0.1, width=0.19, apex_velocity=0.08, turn=0.3)
    assert turning.turn == 0.3 and repr(turning).endswith(", turn=0.3)")
    mixed = gait.WalkCommand([s, plain] * 3)
    assert "... 3 more" in repr(mixed) and repr(mixed).startswith("WalkCommand([Step(")


def test_options_are_keyword_only(robot) -> None:
    with pytest.raises(TypeError):
        gait.Step(0.1, 0.2, 0.1)  # type: ignore[misc]
    with pytest.raises(TypeError):
        gait.Generator(robot, 0.01)  # type: ignore[misc]
    with pytest.raises(TypeError):
        gait.WalkCommand([], "left")  # type: ignore[misc]


def test_objects_are_immutable(pattern) -> None:
    for obj, attr in [(pattern, "dt"), (gait.Step(length=0, width=0, apex_velocity=1), "length")]:
        with pytest.raises(AttributeError):
            setattr(obj, attr, 1.0)
    with pytest.raises(ValueError):
        pattern.q[0, 0] = 1.0
    assert np.array(pattern.q).flags.writeable


# ------------------------------------------------------------------------------------------
# Generator
# ------------------------------------------------------------------------------------------


def test_signature_defaults_are_the_generator_defaults(robot) -> None:
    params = inspect.signature(gait.Generator).parameters
    defaults = {k: p.default for k, p in params.items() if k != "robot"}
    assert gait.Generator(robot).config == defaults
    copy = gait.Generator(robot, **{**defaults, "dt": 0.005, "max_passes": 2})
    assert copy.config["dt"] == 0.005 and copy.config["max_passes"] == 2 and copy.dt == 0.005
    assert copy.robot is robot
    assert repr(copy) == "Generator('gaitbot', dt=0.005, tolerance=0.001, max_passes=2, strict=False)"


def test_strict_generator_raises_convergence_error_and_stays_usable(robot) -> None:
    g = gait.Generator(robot, tolerance=1e-9, max_passes=1, strict=True)
    with pytest.raises(gait.ConvergenceError, match="did not converge"):
        g.generate(gait.WalkCommand.uniform(**SHORT))
    relaxed = gait.Generator(robot, tolerance=1.0, max_passes=1, strict=True)
    assert relaxed.generate(gait.WalkCommand.uniform(**SHORT)).converged


def test_generation_is_deterministic_and_threads_agree(robot, pattern) -> None:
    results = {}

    def run(k: int) -> None:
        results[k] = gait.Generator(robot).generate(gait.WalkCommand.uniform(**SHORT))

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for p in results.values():
        np.testing.assert_array_equal(p.q, pattern.q)
        np.testing.assert_array_equal(p.zmp_passes, pattern.zmp_passes)


def test_one_generator_shared_by_threads_serialises_calls(generator, pattern) -> None:
    out = []
    threads = [
        threading.Thread(target=lambda: out.append(generator.generate(gait.WalkCommand.uniform(**SHORT))))
        for _ in range(2)
    ]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(out) == 2
    for p in out:
        np.testing.assert_array_equal(p.a, pattern.a)


# ------------------------------------------------------------------------------------------
# Pattern
# ------------------------------------------------------------------------------------------


def test_pattern_arrays_have_documented_shapes(robot, pattern) -> None:
    n = len(pattern)
    assert n > 100
    f64 = np.dtype(np.float64)
    shapes = {
        "t": (n,), "q": (n, robot.nq), "v": (n, robot.nv), "a": (n, robot.nv),
        "com": (n, 3), "waist": (n, 3), "waist_velocity": (n, 3), "waist_acceleration": (n, 3),
        "left_foot": (n, 3), "right_foot": (n, 3), "left_hand": (n, 3), "right_hand": (n, 3),
        "zmp_reference": (n, 2), "zmp_multibody": (n, 2),
        "zmp_passes": (len(pattern.passes), n, 2),
    }
    for name, shape in shapes.items():
        arr = getattr(pattern, name)
        assert isinstance(arr, np.ndarray) and arr.dtype == f64 and arr.shape == shape, name
        assert not arr.flags.writeable, name
        assert np.all(np.isfinite(arr)), name
        assert getattr(pattern, name) is arr  # one copy, made once
    assert pattern.phase.shape == (n,) and set(pattern.phase) <= {"left", "right", "double"}
    assert pattern.dt == 0.01 and pattern.robot_name == "gaitbot"
    assert pattern.joint_names == robot.joint_names and pattern.sole_size == robot.sole_size
    np.testing.assert_allclose(np.diff(pattern.t), pattern.dt, rtol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(pattern.q[:, 3:7], axis=1), 1.0, atol=1e-12)
    assert repr(pattern).startswith(f"Pattern('gaitbot', {n} samples at 10 ms = ")


def test_pass_statistics_are_those_of_the_per_pass_zmp(pattern) -> None:
    ref = pattern.zmp_reference
    assert len(pattern.passes) >= 2
    for k, stats in enumerate(pattern.passes):
        err = np.linalg.norm(pattern.zmp_passes[k] - ref, axis=1)
        assert stats.max_error == pytest.approx(err.max(), rel=1e-12)
        assert stats.rms_error == pytest.approx(np.sqrt(np.mean(err**2)), rel=1e-9)
    np.testing.assert_array_equal(pattern.zmp_passes[-1], pattern.zmp_multibody)
    assert pattern.converged == (pattern.passes[-1].max_error < 1e-3)
    assert pattern.passes[-1].max_error < pattern.passes[0].max_error
    assert isinstance(pattern.passes[0], gait.PassStats) and "max_error=" in repr(pattern.passes[0])


def test_skipping_pass_0_marks_it_not_computed(robot, pattern) -> None:
    # The real-time setting: pass 0 is not evaluated, so its statistics and ZMP are NaN
    # (not numbers that could be mistaken for a measurement); pass 1 does not depend on it
    # and is the same bit for bit, and the filtered pattern still follows the reference.
    fast = gait.Generator(robot, evaluate_unfiltered=False)
    assert fast.config["evaluate_unfiltered"] is False
    p = fast.generate(gait.WalkCommand.uniform(**SHORT))
    assert np.isnan(p.passes[0].max_error) and np.isnan(p.passes[0].rms_error)
    assert np.isnan(p.zmp_passes[0]).all()
    assert p.passes[1] == pattern.passes[1]
    np.testing.assert_array_equal(p.zmp_passes[1], pattern.zmp_passes[1])
    assert p.passes[-1].max_error < 3e-3
    assert np.isfinite(p.q).all() and np.isfinite(p.zmp_multibody).all()
    # The figures say so instead of drawing or printing NaN.
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from gait import plot as gait_plot

    fig = gait_plot.overview(p)
    assert "unfiltered not evaluated" in fig.axes[0].get_title()
    assert "unfiltered not evaluated" in repr(p) and "nan" not in repr(p)


def test_thinned_pass_1_keeps_the_two_pass_result(robot) -> None:
    # Pass 1 evaluated every 30 ms: the final pass is still evaluated at every sample, so its
    # error is exact, and stays within the paper's 3 mm after two passes (Rust measures the
    # change: 0.07 mm on the regular walk). A spacing out of range, or one that would thin
    # the last pass, is a ParameterError naming the parameter.
    fast = gait.Generator(robot, max_passes=2, evaluate_unfiltered=False, intermediate_spacing=0.03)
    assert fast.config["intermediate_spacing"] == 0.03
    p = fast.generate(gait.WalkCommand.uniform(**SHORT))
    assert len(p.passes) == 3 and p.passes[-1].max_error < 3e-3
    assert np.isfinite(p.q).all() and np.isfinite(p.zmp_passes[1]).all()
    for bad in [dict(intermediate_spacing=-0.01), dict(intermediate_spacing=0.5), dict(intermediate_spacing=0.03, max_passes=1)]:
        with pytest.raises(gait.ParameterError, match="intermediate_spacing"):
            gait.Generator(robot, **bad)


def test_footsteps_phases_and_feet_agree(pattern) -> None:
    steps = pattern.footsteps
    assert len(steps) == 4 + 4  # two standing feet, the command's steps, capture and closing
    assert {s.side for s in steps[:2]} == {"left", "right"}
    assert [s.side for s in steps[2:]] == ["right", "left"] * 3  # right foot swings first
    assert all(isinstance(s, gait.Footstep) and s.position.shape == (3,) for s in steps)
    t = pattern.t
    for s in steps:
        foot = pattern.left_foot if s.side == "left" else pattern.right_foot
        on = (t >= s.touchdown + 1e-9) & (t <= s.liftoff - 1e-9)
        assert on.any()
        np.testing.assert_allclose(foot[on], np.broadcast_to(s.position, foot[on].shape), atol=1e-12)
    lifted_left = pattern.left_foot[:, 2] > 1e-6
    lifted_right = pattern.right_foot[:, 2] > 1e-6
    assert np.all(pattern.phase[lifted_left] == "right")
    assert np.all(pattern.phase[lifted_right] == "left")
    assert pattern.phase[0] == "double" and pattern.phase[-1] == "double"


def test_com_and_zmp_agree_with_pinocchio(robot, pattern) -> None:
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromUrdf(str(gait.models_dir() / "gaitbot.urdf"), pin.JointModelFreeFlyer())
    data = model.createData()
    assert list(model.names[2:]) == pattern.joint_names
    for k in range(0, len(pattern), 7):
        q, v, a = pattern.q[k], pattern.v[k], pattern.a[k]
        np.testing.assert_allclose(pin.centerOfMass(model, data, q), pattern.com[k], atol=1e-10)
        pin.rnea(model, data, q, v, a)
        wrench = data.oMi[1].act(data.f[1])  # the base wrench, about the world origin
        f, n = wrench.linear, wrench.angular
        zmp = np.array([-n[1] / f[2], n[0] / f[2]])
        np.testing.assert_allclose(zmp, pattern.zmp_multibody[k], atol=1e-9)


def _rust_example() -> Path | None:
    exe = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "examples" / "pattern_json"
    if exe.exists():
        return exe
    if shutil.which("cargo") is None:
        return None
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "gait-core", "--example", "pattern_json"],
        cwd=ROOT, check=True,
    )
    return exe if exe.exists() else None


def test_python_and_rust_give_identical_patterns(robot) -> None:
    exe = _rust_example()
    if exe is None:
        pytest.skip("cargo is not available to build the Rust example")
    cmd = dict(steps=3, step_length=0.12, step_width=0.2, apex_velocity=0.1, first_swing="left")
    out = subprocess.run(
        [str(exe), str(ROOT / "models" / "gaitbot.toml"), "3", "0.12", "0.2", "0.1", "left", "2"],
        capture_output=True, text=True, check=True,
    )
    rust = json.loads(out.stdout)
    p = gait.Generator(robot, max_passes=2).generate(gait.WalkCommand.uniform(**cmd))
    for name in ["t", "com", "waist", "left_foot", "right_hand", "zmp_reference", "zmp_multibody"]:
        np.testing.assert_array_equal(getattr(p, name), np.array(rust[name]), err_msg=name)
    np.testing.assert_array_equal(p.q, np.array(rust["q"]).reshape(len(p), -1))
    np.testing.assert_array_equal(p.v, np.array(rust["v"]).reshape(len(p), -1))
    np.testing.assert_array_equal(p.a, np.array(rust["a"]).reshape(len(p), -1))
    np.testing.assert_array_equal(p.zmp_passes, np.array(rust["zmp_passes"]).reshape(-1, len(p), 2))
    assert [[s.max_error, s.rms_error] for s in p.passes] == rust["passes"]
    assert p.converged == rust["converged"]
    assert [
        {"side": f.side, "position": f.position.tolist(), "touchdown": f.touchdown, "liftoff": f.liftoff}
        for f in p.footsteps
    ] == rust["footsteps"]


@pytest.mark.parametrize("turn", [float("nan"), float("inf"), -float("inf")])
def test_step_turn_not_finite_is_named(turn: float) -> None:
    with pytest.raises(gait.ParameterError, match=r"Step: turn = .* is not finite; expected a finite number \(rad\)"):
        gait.Step(length=0.1, width=0.19, apex_velocity=0.08, turn=turn)


@pytest.mark.parametrize("turn", [1.6, -2.0])
def test_step_turn_out_of_range_names_turn_and_the_range(turn: float) -> None:
    """A step turns at most a quarter turn (pi/2, the core's MAX_TURN) either way."""
    with pytest.raises(gait.ParameterError, match=r"turn = .* expected a number in \[-1.5707963267948966, 1.5707963267948966\]"):
        gait.Step(length=0.1, width=0.19, apex_velocity=0.08, turn=turn)


def test_step_length_and_apex_velocity_signs_must_agree() -> None:
    """A forward length with a backward apex (and the reverse) contradicts: both named."""
    for length, v in ((0.15, -0.08), (-0.15, 0.08)):
        with pytest.raises(gait.ParameterError, match=rf"length = {length} and apex_velocity = {v} contradict"):
            gait.Step(length=length, width=0.19, apex_velocity=v)
    gait.Step(length=-0.15, width=0.19, apex_velocity=-0.08)
    gait.Step(length=0.0, width=0.19, apex_velocity=-0.08)
