"""Bad input from Python: every failure is an exception of the gait.GaitError family with a
message saying what was wrong, the interpreter never crashes, and a generator that raised
still generates the same pattern as before."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import gait

VALID = dict(steps=2, step_length=0.15, step_width=0.19, apex_velocity=0.082)


@pytest.fixture(scope="module")
def robot() -> gait.Robot:
    return gait.Robot.load("gaitbot")


@pytest.fixture(scope="module")
def generator(robot) -> gait.Generator:
    return gait.Generator(robot, max_passes=1)


@pytest.fixture(scope="module")
def baseline(generator) -> gait.Pattern:
    return generator.generate(gait.WalkCommand.uniform(**VALID))


# ------------------------------------------------------------------------------------------
# Named cases: the class and the message
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, cls, message",
    [
        (dict(length=math.nan, width=0.19, apex_velocity=0.1), gait.ParameterError, "length = nan is not finite"),
        (dict(length=0.1, width=math.inf, apex_velocity=0.1), gait.ParameterError, "width = inf is not finite"),
        (dict(length="0.1", width=0.19, apex_velocity=0.1), gait.ParameterError, "length must be a real number \\(m\\), got str '0.1'"),
        (dict(length=0.1, width=0.19, apex_velocity=True), gait.ParameterError, "apex_velocity must be a real number"),
        (dict(length=0.1, width=0.19, apex_velocity=[1.0]), gait.ParameterError, "got list"),
        (dict(length=0.1, width=0.19, apex_velocity=0.1, lateral_target=math.nan), gait.ParameterError, "lateral_target"),
    ],
)
def test_bad_steps(kwargs, cls, message) -> None:
    with pytest.raises(cls, match=message):
        gait.Step(**kwargs)


def test_bad_commands() -> None:
    with pytest.raises(gait.ParameterError, match="steps must be a sequence of gait.Step, got int 3"):
        gait.WalkCommand(3)  # type: ignore[arg-type]
    with pytest.raises(gait.ParameterError, match=r"steps\[1\] must be a gait.Step, got float 0.1"):
        gait.WalkCommand([gait.Step(length=0.1, width=0.2, apex_velocity=0.1), 0.1])  # type: ignore[list-item]
    with pytest.raises(gait.ParameterError, match="first_swing must be 'left' or 'right', got str 'up'"):
        gait.WalkCommand([], first_swing="up")  # type: ignore[arg-type]
    with pytest.raises(gait.ParameterError, match="steps = -1 is negative"):
        gait.WalkCommand.uniform(**{**VALID, "steps": -1})
    with pytest.raises(gait.ParameterError, match="steps must be an integer, got float 2.5"):
        gait.WalkCommand.uniform(**{**VALID, "steps": 2.5})
    with pytest.raises(gait.ParameterError, match="unreasonably large"):
        gait.WalkCommand.uniform(**{**VALID, "steps": 10**9})
    assert issubclass(gait.ParameterError, ValueError)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(dt=-0.01), r"dt = -0.01 s is out of range: expected 0.0001 to 0.0282\d* s"),
        (dict(dt=0.0), "dt = 0 s is out of range"),
        (dict(dt=math.nan), "dt = nan is not finite"),
        (dict(dt="fast"), "dt must be a real number \\(s\\), got str 'fast'"),
        (dict(max_passes=101), "max_passes = 101 is invalid"),
        (dict(max_passes=-3), "max_passes = -3 is negative"),
        (dict(max_passes=1.5), "max_passes must be an integer"),
        (dict(max_duration=1e9), r"max_duration = 1000000000 s is out of range: .*at most 100000 samples"),
        (dict(dt=1e-9), "dt = 0.000000001 s is out of range: expected 0.0001 to"),
        (dict(strict="yes"), "strict must be True or False"),
        (dict(r=-1.0), "r"),
        (dict(preview_horizon=-1.0), "horizon"),
        (dict(swing_height=-0.1), "swing_height"),
    ],
)
def test_bad_generator_options(robot, kwargs, message) -> None:
    with pytest.raises(gait.ParameterError, match=message):
        gait.Generator(robot, **kwargs)


def test_bad_generator_arguments(robot, generator, baseline) -> None:
    with pytest.raises(gait.ParameterError, match="robot must be a gait.Robot"):
        gait.Generator("gaitbot")  # type: ignore[arg-type]
    with pytest.raises(gait.ParameterError, match="command must be a gait.WalkCommand, a gait.VelocityCommand or a gait.GoalCommand, got dict"):
        generator.generate({"steps": 2})  # type: ignore[arg-type]
    with pytest.raises(gait.ParameterError, match="no steps"):
        generator.generate(gait.WalkCommand([]))
    with pytest.raises(gait.ParameterError, match="max_steps"):
        generator.generate(gait.WalkCommand.uniform(**{**VALID, "steps": 65}))
    with pytest.raises(gait.ParameterError, match="max_duration"):
        gait.Generator(robot, max_duration=5.0).generate(gait.WalkCommand.uniform(**VALID))
    with pytest.raises(gait.ParameterError, match="step 0: length = -0.15"):
        generator.generate(gait.WalkCommand.uniform(**{**VALID, "step_length": -0.15}))
    _assert_still_works(generator, baseline)


def test_missing_files_and_models(tmp_path) -> None:
    with pytest.raises(gait.ModelNotFoundError, match="no bundled model named 'nobot'"):
        gait.Robot.load("nobot")
    with pytest.raises(gait.ModelNotFoundError) as info:
        gait.Robot.load(tmp_path / "absent.toml")
    assert isinstance(info.value, FileNotFoundError)
    with pytest.raises(gait.ParameterError, match="unknown scenario 'nowhere'"):
        gait.load_scenario("nowhere")
    with pytest.raises(gait.ParameterError, match="a bundled scenario name, got int"):
        gait.load_scenario(3)  # type: ignore[arg-type]
    with pytest.raises(gait.ScenarioNotFoundError) as info:
        gait.load_scenario(tmp_path / "absent.toml")
    assert isinstance(info.value, FileNotFoundError)
    assert "regular" in gait.bundled_scenarios()


def _assert_still_works(generator: gait.Generator, baseline: gait.Pattern) -> None:
    again = generator.generate(gait.WalkCommand.uniform(**VALID))
    np.testing.assert_array_equal(again.q, baseline.q)
    assert [p.max_error for p in again.passes] == [p.max_error for p in baseline.passes]


# ------------------------------------------------------------------------------------------
# Property test: hostile commands never crash and never break the generator
# ------------------------------------------------------------------------------------------

hostile_float = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, 0.15, 0.19, 0.082, -0.082, 0.5, 2.0]),
    st.floats(min_value=-1.0, max_value=1.0),
    st.integers(min_value=-(10**30), max_value=10**30),
)
hostile_value = st.one_of(
    hostile_float,
    st.none(),
    st.booleans(),
    st.text(max_size=4),
    st.lists(st.floats(), max_size=2),
    st.just(object()),
    st.just(np.float64(0.1)),
    st.just(np.array([0.1, 0.2])),
)


@st.composite
def hostile_commands(draw):
    if draw(st.booleans()):
        return gait.WalkCommand.uniform(
            steps=draw(st.one_of(st.integers(-3, 5), hostile_value)),
            step_length=draw(hostile_value),
            step_width=draw(hostile_value),
            apex_velocity=draw(hostile_value),
            first_swing=draw(st.one_of(st.sampled_from(["left", "right", "LEFT", ""]), hostile_value)),
        )
    steps = []
    for _ in range(draw(st.integers(0, 4))):
        fields = dict(
            length=draw(hostile_value),
            width=draw(hostile_value),
            apex_velocity=draw(hostile_value),
        )
        if draw(st.booleans()):
            fields["apex_offset"] = draw(hostile_value)
        if draw(st.booleans()):
            fields["lateral_target"] = draw(hostile_value)
        steps.append(gait.Step(**fields))
    return gait.WalkCommand(steps, first_swing=draw(st.sampled_from(["left", "right"])))


@st.composite
def plausible_commands(draw):
    """Finite values near a real walk, many of them infeasible for the planner or the legs."""
    steps = [
        gait.Step(
            length=draw(st.floats(0.0, 0.45)),
            width=draw(st.floats(0.1, 0.35)),
            apex_velocity=draw(st.floats(-0.05, 0.4)),
            apex_offset=draw(st.sampled_from([0.0, 0.0, 0.02, -0.03])),
        )
        for _ in range(draw(st.integers(1, 3)))
    ]
    return gait.WalkCommand(steps, first_swing=draw(st.sampled_from(["left", "right"])))


@settings(
    max_examples=1000,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(data=st.data())
def test_hostile_inputs_raise_gait_errors_and_leave_the_generator_usable(generator, baseline, data) -> None:
    try:
        command = data.draw(hostile_commands() if data.draw(st.integers(0, 9)) < 7 else plausible_commands())
    except gait.GaitError as exc:
        assert str(exc), "an error without a message"
        event(f"command refused: {type(exc).__name__}")
        return
    try:
        generator.generate(command)
        event("generated")
        return
    except gait.GaitError as exc:
        assert str(exc), "an error without a message"
        event(f"generate raised {type(exc).__name__}")
    _assert_still_works(generator, baseline)
